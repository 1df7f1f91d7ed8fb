#include "hexdual/classify.hpp"

#include "hexdual/detail/disjoint_sets.hpp"
#include "hexdual/edit.hpp" // detail::QuadTable

#include <algorithm>
#include <numbers>
#include <numeric>

namespace hexdual {

bool Classification::on_surface(Entity e, std::int32_t s) const {
    switch (e.dim) {
    case Dim::surface:
        return e.id == s;
    case Dim::curve:
        return curves[e.id].surfaces[0] == s || curves[e.id].surfaces[1] == s;
    case Dim::vertex: {
        const auto& vs = vertex_surfaces[e.id];
        return std::find(vs.begin(), vs.end(), s) != vs.end();
    }
    case Dim::volume:
        break;
    }
    return false;
}

bool Classification::contains(Entity outer, Entity inner) const {
    if (outer == inner || outer.dim == Dim::volume)
        return true;
    if (static_cast<int>(outer.dim) <= static_cast<int>(inner.dim))
        return false;
    if (outer.dim == Dim::surface) {
        if (inner.dim == Dim::curve) {
            const auto& s = curves[inner.id].surfaces;
            return s[0] == outer.id || s[1] == outer.id;
        }
        const auto& vs = vertex_surfaces[inner.id];
        return std::find(vs.begin(), vs.end(), outer.id) != vs.end();
    }
    const auto& vc = vertex_curves[inner.id]; // outer is a curve, inner a vertex
    return std::find(vc.begin(), vc.end(), outer.id) != vc.end();
}

namespace {

Vec3 quad_normal(const HexMesh& mesh, const Quad& q) {
    const Vec3 n =
        cross(mesh.points[q[2]] - mesh.points[q[0]], mesh.points[q[3]] - mesh.points[q[1]]);
    const double len = norm(n);
    return len > 0 ? (1 / len) * n : n;
}

// Boundary quads on each side of every boundary edge (two on a manifold boundary).
std::vector<std::array<Index, 2>> boundary_edge_quads(const Topology& topo) {
    std::vector<std::array<Index, 2>> r(static_cast<std::size_t>(topo.num_edges()), {-1, -1});
    for (Index q = 0; q < topo.num_quads(); ++q)
        if (topo.is_boundary_quad(q))
            for (Index e : topo.quad_edges(q))
                (r[e][0] < 0 ? r[e][0] : r[e][1]) = q;
    return r;
}

using detail::DisjointSets;

// Surfaces: the file's tags, then feature-angle regions over the quads it left untagged.
void assign_surfaces(const HexMesh& mesh, const Topology& topo, double cos_feature,
                     const std::vector<std::array<Index, 2>>& edge_quads, Classification& c) {
    c.quad_surface.assign(static_cast<std::size_t>(topo.num_quads()), -1);
    std::vector<bool> tagged(c.quad_surface.size(), false);
    std::int32_t next_id = 1;
    // The tags are looked up among the boundary quads by their nodes, in a hash table (the
    // lowest-numbered of quads with the same nodes, as a search of them sorted would find),
    // where Topology::find_quad() would compare the quads of every hex at a node.
    detail::QuadTable boundary;
    if (!mesh.surface_quads.empty()) {
        std::size_t n = 0;
        for (Index q = 0; q < topo.num_quads(); ++q)
            n += topo.is_boundary_quad(q) ? 1 : 0;
        boundary.reserve(n);
        for (Index q = 0; q < topo.num_quads(); ++q)
            if (topo.is_boundary_quad(q))
                boundary.emplace(QuadKey(topo.quad_nodes(q)), q);
    }
    for (const auto& sq : mesh.surface_quads) {
        if (const std::int32_t* q = boundary.find(QuadKey(sq.nodes))) {
            c.quad_surface[*q] = sq.surface;
            tagged[*q] = true;
        }
        next_id = std::max(next_id, sq.surface + 1);
    }
    DisjointSets regions(c.quad_surface.size());
    for (Index e = 0; e < topo.num_edges(); ++e) {
        const auto [a, b] = edge_quads[e];
        if (a < 0 || b < 0 || tagged[a] || tagged[b])
            continue;
        const double cosang =
            dot(quad_normal(mesh, topo.quad_nodes(a)), quad_normal(mesh, topo.quad_nodes(b)));
        if (cosang >= cos_feature)
            regions.unite(a, b);
    }
    std::map<Index, std::int32_t> region_id;
    for (Index q = 0; q < topo.num_quads(); ++q)
        if (topo.is_boundary_quad(q) && !tagged[q]) {
            auto [it, fresh] = region_id.try_emplace(regions.find(q), next_id);
            if (fresh)
                c.surface_names[next_id++] = "";
            c.quad_surface[q] = it->second;
        }
    for (const auto& [id, name] : mesh.surface_names)
        c.surface_names[id] = name;
    for (Index q = 0; q < topo.num_quads(); ++q)
        if (c.quad_surface[q] >= 0)
            c.surface_ids.push_back(c.quad_surface[q]);
    std::sort(c.surface_ids.begin(), c.surface_ids.end());
    c.surface_ids.erase(std::unique(c.surface_ids.begin(), c.surface_ids.end()),
                        c.surface_ids.end());
    for (auto id : c.surface_ids)
        c.surface_names.try_emplace(id, "");
    std::erase_if(c.surface_names, [&](const auto& kv) {
        return !std::binary_search(c.surface_ids.begin(), c.surface_ids.end(), kv.first);
    });
}

} // namespace

Classification classify(const HexMesh& mesh, const Topology& topo, const ClassifyOptions& opt) {
    Classification c;
    const double cos_feature = std::cos(opt.feature_angle_deg * std::numbers::pi / 180.0);
    const auto edge_quads = boundary_edge_quads(topo);
    assign_surfaces(mesh, topo, cos_feature, edge_quads, c);

    // Surfaces at each node.
    const Index N = topo.num_nodes();
    std::vector<std::vector<std::int32_t>> node_surfaces(static_cast<std::size_t>(N));
    for (Index q = 0; q < topo.num_quads(); ++q)
        if (c.quad_surface[q] >= 0)
            for (Index v : topo.quad_nodes(q)) {
                auto& s = node_surfaces[v];
                if (std::find(s.begin(), s.end(), c.quad_surface[q]) == s.end())
                    s.push_back(c.quad_surface[q]);
            }

    // Curve edges: boundary edges between two different surfaces (or not two-sided).
    std::vector<Index> curve_edges;
    std::vector<std::vector<Index>> node_curve_edges(static_cast<std::size_t>(N));
    for (Index e = 0; e < topo.num_edges(); ++e) {
        const auto [a, b] = edge_quads[e];
        if (a < 0)
            continue;
        if (b >= 0 && c.quad_surface[a] == c.quad_surface[b])
            continue;
        curve_edges.push_back(e);
        for (Index v : topo.edge_nodes(e))
            node_curve_edges[v].push_back(e);
    }

    // Vertices: three or more surfaces, curve ends and branches, sharp turns.
    c.node.assign(static_cast<std::size_t>(N), Entity{});
    std::vector<bool> is_vertex(static_cast<std::size_t>(N), false);
    for (Index v = 0; v < N; ++v) {
        const auto& ce = node_curve_edges[v];
        bool vertex =
            node_surfaces[v].size() >= 3 || (node_surfaces[v].size() == 2 && ce.size() != 2);
        if (!vertex && ce.size() == 2) {
            auto other = [&](Index e) {
                const auto& en = topo.edge_nodes(e);
                return en[0] == v ? en[1] : en[0];
            };
            const Vec3 d0 = mesh.points[other(ce[0])] - mesh.points[v];
            const Vec3 d1 = mesh.points[v] - mesh.points[other(ce[1])];
            const double n0 = norm(d0), n1 = norm(d1);
            vertex = n0 > 0 && n1 > 0 && dot(d0, d1) / (n0 * n1) < cos_feature;
        }
        if (vertex) {
            is_vertex[v] = true;
            c.node[v] = {Dim::vertex, static_cast<std::int32_t>(c.vertex_node.size())};
            c.vertex_node.push_back(v);
            auto s = node_surfaces[v];
            std::sort(s.begin(), s.end());
            c.vertex_surfaces.push_back(std::move(s));
        } else if (node_surfaces[v].size() == 1) {
            c.node[v] = {Dim::surface, node_surfaces[v][0]};
        }
    }

    // Curves: curve edges joined through non-vertex nodes.
    std::vector<Index> edge_slot(static_cast<std::size_t>(topo.num_edges()), -1);
    for (std::size_t i = 0; i < curve_edges.size(); ++i)
        edge_slot[curve_edges[i]] = static_cast<Index>(i);
    DisjointSets curve_sets(curve_edges.size());
    for (Index v = 0; v < N; ++v)
        if (!is_vertex[v])
            for (std::size_t k = 1; k < node_curve_edges[v].size(); ++k)
                curve_sets.unite(edge_slot[node_curve_edges[v][0]],
                                 edge_slot[node_curve_edges[v][k]]);
    std::map<Index, Index> curve_of_root;
    c.vertex_curves.assign(c.vertex_node.size(), {});
    for (std::size_t i = 0; i < curve_edges.size(); ++i) {
        const Index e = curve_edges[i];
        auto [it, fresh] = curve_of_root.try_emplace(curve_sets.find(static_cast<Index>(i)),
                                                     static_cast<Index>(c.curves.size()));
        if (fresh) {
            const auto [a, b] = edge_quads[e];
            std::array<std::int32_t, 2> s{c.quad_surface[a], b >= 0 ? c.quad_surface[b] : -1};
            std::sort(s.begin(), s.end());
            c.curves.push_back({s, {}});
        }
        const Index curve = it->second;
        c.curves[curve].edges.push_back(e);
        for (Index v : topo.edge_nodes(e)) {
            if (is_vertex[v]) {
                auto& vc = c.vertex_curves[c.node[v].id];
                if (std::find(vc.begin(), vc.end(), curve) == vc.end())
                    vc.push_back(curve);
            } else {
                c.node[v] = {Dim::curve, curve};
            }
        }
    }
    return c;
}

} // namespace hexdual
