#include "hexdual/surface.hpp"

#include <algorithm>
#include <unordered_map>

namespace hexdual {

SurfaceMesh surface_mesh(const HexMesh& mesh, const Topology& topo, const Classification& cls,
                         std::int32_t surface) {
    SurfaceMesh sm;
    sm.surface = surface;
    std::unordered_map<Index, PolyMesh::VertexHandle> vertex_of;
    auto vertex = [&](Index n) {
        auto [it, fresh] = vertex_of.try_emplace(n);
        if (fresh) {
            const Vec3& p = mesh.points[n];
            it->second = sm.poly.add_vertex(PolyMesh::Point(p.x, p.y, p.z));
            sm.node.push_back(n);
        }
        return it->second;
    };
    for (Index q = 0; q < topo.num_quads(); ++q) {
        if (cls.quad_surface[q] != surface)
            continue;
        const Quad nodes = topo.quad_nodes(q);
        std::vector<PolyMesh::VertexHandle> vs;
        for (Index n : nodes)
            vs.push_back(vertex(n));
        if (sm.poly.add_face(vs).is_valid())
            sm.quad.push_back(q);
        else
            sm.rejected_quads.push_back(q);
    }
    return sm;
}

namespace {

Vec3 point(const PolyMesh& pm, PolyMesh::VertexHandle v) {
    const auto& p = pm.point(v);
    return {p[0], p[1], p[2]};
}

Vec3 centroid(const PolyMesh& pm, PolyMesh::FaceHandle f) {
    Vec3 c;
    int n = 0;
    for (auto v : pm.fv_range(f)) {
        c = c + point(pm, v);
        ++n;
    }
    return (1.0 / n) * c;
}

Vec3 midpoint(const PolyMesh& pm, PolyMesh::HalfedgeHandle h) {
    return 0.5 * (point(pm, pm.from_vertex_handle(h)) + point(pm, pm.to_vertex_handle(h)));
}

// From halfedge h into its face, the halfedge leaving the face through the opposite edge and
// entering the next quad (invalid at the surface's boundary).
PolyMesh::HalfedgeHandle cross_quad(const PolyMesh& pm, PolyMesh::HalfedgeHandle h) {
    return pm.opposite_halfedge_handle(pm.next_halfedge_handle(pm.next_halfedge_handle(h)));
}

} // namespace

std::vector<Chord> surface_chords(const SurfaceMesh& sm, const HexMesh& /*mesh*/,
                                  const Topology& topo, const SheetSet* sheets) {
    const PolyMesh& pm = sm.poly;
    std::vector<char> done(pm.n_edges(), 0);
    std::vector<Chord> chords;
    auto mesh_edge = [&](PolyMesh::HalfedgeHandle h) {
        return topo.find_edge(sm.node[pm.from_vertex_handle(h).idx()],
                              sm.node[pm.to_vertex_handle(h).idx()]);
    };
    for (auto e : pm.edges()) {
        if (done[e.idx()])
            continue;
        // Walk to one end (or all the way round), then traverse the chord from there.
        PolyMesh::HalfedgeHandle start = pm.halfedge_handle(e, 0);
        bool closed = false;
        for (auto h = start; !pm.is_boundary(h);) {
            h = cross_quad(pm, h);
            if (h == start) {
                closed = true;
                break;
            }
            if (pm.is_boundary(h)) { // reached an end: begin there, walking back in
                start = pm.opposite_halfedge_handle(h);
                break;
            }
        }
        if (!closed && pm.is_boundary(start))
            start = pm.opposite_halfedge_handle(start);
        Chord c;
        c.surface = sm.surface;
        c.closed = closed;
        if (!closed)
            c.polyline.push_back(midpoint(pm, start));
        std::unordered_map<int, int> face_visits;
        for (auto h = start;;) {
            done[pm.edge_handle(h).idx()] = 1;
            c.edges.push_back(mesh_edge(h));
            if (pm.is_boundary(h)) // left the surface through the far end edge
                break;
            const auto f = pm.face_handle(h);
            c.quads.push_back(sm.quad[f.idx()]);
            c.polyline.push_back(centroid(pm, f));
            c.self_intersecting |= ++face_visits[f.idx()] > 1;
            const auto next = cross_quad(pm, h);
            if (next == start)
                break;
            if (pm.is_boundary(next)) {
                done[pm.edge_handle(next).idx()] = 1;
                c.edges.push_back(mesh_edge(next));
                c.polyline.push_back(midpoint(pm, next));
                break;
            }
            h = next;
        }
        if (closed)
            c.polyline.push_back(c.polyline.front());
        if (sheets && !c.edges.empty() && c.edges.front() >= 0)
            c.sheet = sheets->edge_sheet[c.edges.front()];
        chords.push_back(std::move(c));
    }
    return chords;
}

} // namespace hexdual
