#include "interface.hpp"

#include "hexdual/hex_tables.hpp"

#include <algorithm>
#include <deque>
#include <limits>

namespace hexdual::match {

namespace {

// The three faces of a hex at each corner, in face order.
constexpr std::array<std::array<int, 3>, 8> corner_faces = [] {
    std::array<std::array<int, 3>, 8> t{};
    for (int c = 0; c < 8; ++c) {
        int n = 0;
        for (int f = 0; f < 6; ++f)
            for (int k = 0; k < 4; ++k)
                if (hex::faces[f][k] == c)
                    t[c][n++] = f;
    }
    return t;
}();

Vec3 midpoint(Vec3 a, Vec3 b) {
    return 0.5 * (a + b);
}

Vec3 centroid(const EditableMesh& m, const Quad& q) {
    return 0.25 * (m.point(q[0]) + m.point(q[1]) + m.point(q[2]) + m.point(q[3]));
}

int position(const Quad& q, Index v) {
    for (int k = 0; k < 4; ++k)
        if (q[k] == v)
            return k;
    return -1;
}

// The local edge k of q (q[k], q[k+1]) that joins a and b, -1 if none.
int local_edge(const Quad& q, Index a, Index b) {
    for (int k = 0; k < 4; ++k) {
        const Index u = q[k], w = q[(k + 1) % 4];
        if ((u == a && w == b) || (u == b && w == a))
            return k;
    }
    return -1;
}

// Per interface quad, the quad across each of its edges (edge k: nodes k, k + 1), -1 on the
// boundary: InterfaceMesh::edge_quads' other quad, at hand without a search.
using Across = std::vector<std::array<int, 4>>;

void find_chords(const EditableMesh& m, InterfaceMesh& I, const Across& across) {
    const int n = static_cast<int>(I.quads.size());
    std::vector<std::array<char, 2>> visited(n, {0, 0});
    auto segment_of = [&](Index a, Index b) {
        auto it = I.edge_segment.find(edge_key(a, b));
        return it == I.edge_segment.end() ? -1 : it->second;
    };
    // Walks from quad qi entered through its local edge k; stops at the boundary or when the
    // chord comes back to where it started.
    auto walk = [&](int qi, int k, bool open) {
        IChord c;
        c.closed = !open;
        const Quad& q0 = I.quads[qi];
        if (open) {
            c.polyline.push_back(midpoint(m.point(q0[k]), m.point(q0[(k + 1) % 4])));
            c.edges.push_back({q0[k], q0[(k + 1) % 4]});
            c.segment[0] = segment_of(q0[k], q0[(k + 1) % 4]);
        }
        for (;;) {
            visited[qi][k % 2] = 1;
            const Quad& q = I.quads[qi];
            c.quads.push_back(qi);
            c.polyline.push_back(centroid(m, q));
            const int k2 = (k + 2) % 4;
            const Index a = q[k2], b = q[(k2 + 1) % 4];
            c.edges.push_back({a, b});
            const int next = across[qi][k2];
            if (next < 0) {
                c.polyline.push_back(midpoint(m.point(a), m.point(b)));
                c.segment[1] = segment_of(a, b);
                break;
            }
            const int kn = local_edge(I.quads[next], a, b);
            if (visited[next][kn % 2]) {
                if (!open)
                    c.polyline.push_back(c.polyline.front());
                break;
            }
            qi = next;
            k = kn;
        }
        I.chords.push_back(std::move(c));
    };
    for (int qi = 0; qi < n; ++qi)
        for (int k = 0; k < 4; ++k)
            if (!visited[qi][k % 2] && across[qi][k] < 0)
                walk(qi, k, true);
    for (int qi = 0; qi < n; ++qi)
        for (int k = 0; k < 2; ++k)
            if (!visited[qi][k])
                walk(qi, k, false);
}

void find_loops(const EditableMesh& m, InterfaceMesh& I, const Across& across) {
    std::unordered_map<Index, Index> next;
    for (std::size_t qi = 0; qi < I.quads.size(); ++qi)
        for (int k = 0; k < 4; ++k)
            if (across[qi][k] < 0)
                next[I.quads[qi][k]] = I.quads[qi][(k + 1) % 4];
    std::vector<Index> starts;
    for (const auto& [v, w] : next)
        starts.push_back(v);
    std::sort(starts.begin(), starts.end());
    for (Index s : starts) {
        if (I.boundary_node.count(s))
            continue;
        std::vector<Index> loop;
        Index v = s;
        while (!I.boundary_node.count(v)) {
            I.boundary_node[v] = static_cast<int>(I.loops.size());
            loop.push_back(v);
            auto it = next.find(v);
            if (it == next.end())
                break;
            v = it->second;
        }
        I.loops.push_back(std::move(loop));
    }
    for (std::size_t l = 0; l < I.loops.size(); ++l) {
        auto loop = I.loops[l];
        std::vector<std::size_t> at;
        for (std::size_t i = 0; i < loop.size(); ++i)
            if (m.entity(loop[i]).dim == Dim::vertex) {
                at.push_back(i);
                I.corners.push_back(loop[i]);
            }
        if (at.empty()) {
            auto seg = loop;
            seg.push_back(loop.front());
            I.segments.push_back(std::move(seg));
            I.segment_loop.push_back(static_cast<int>(l));
        } else {
            for (std::size_t c = 0; c < at.size(); ++c) {
                std::vector<Index> seg;
                const std::size_t from = at[c], to = at[(c + 1) % at.size()];
                std::size_t i = from;
                do {
                    seg.push_back(loop[i]);
                    i = (i + 1) % loop.size();
                } while (i != to);
                seg.push_back(loop[to]);
                I.segments.push_back(std::move(seg));
                I.segment_loop.push_back(static_cast<int>(l));
            }
        }
    }
    for (std::size_t s = 0; s < I.segments.size(); ++s)
        for (std::size_t i = 1; i < I.segments[s].size(); ++i)
            I.edge_segment[edge_key(I.segments[s][i - 1], I.segments[s][i])] = static_cast<int>(s);
}

} // namespace

bool InterfaceMesh::is_boundary_edge(Index a, Index b) const {
    auto it = edge_quads.find(edge_key(a, b));
    return it != edge_quads.end() && it->second[1] < 0;
}

bool on_surface(const EditableMesh& mesh, Index v, std::int32_t s) {
    return mesh.classification().on_surface(mesh.entity(v), s);
}

InterfaceMesh build_interface(const EditableMesh& mesh, std::int32_t surface) {
    InterfaceMesh I;
    I.surface = surface;
    // Each face is taken up at its smallest node, the first of its nodes the scan reaches, so
    // it is seen once without remembering which faces have been.
    std::vector<char> on(static_cast<std::size_t>(mesh.num_nodes()), 0); // nodes with hexes on it
    for (Index v = 0; v < mesh.num_nodes(); ++v)
        on[v] = !mesh.hexes_of_node(v).empty() && on_surface(mesh, v, surface);
    for (Index v = 0; v < mesh.num_nodes(); ++v) {
        if (!on[v])
            continue;
        for (Index h : mesh.hexes_of_node(v))
            for (const int f : corner_faces[static_cast<std::size_t>(mesh.local_corner(h, v))]) {
                const Quad q = mesh.face_nodes(h, f);
                if (*std::min_element(q.begin(), q.end()) != v ||
                    !(on[q[0]] && on[q[1]] && on[q[2]] && on[q[3]]))
                    continue;
                if (mesh.face_hex_count(q) != 1 || mesh.quad_surface(q) != surface)
                    continue;
                I.quads.push_back(q);
                I.hexes.push_back(h);
            }
    }
    double length = 0;
    std::vector<char> used(static_cast<std::size_t>(mesh.num_nodes()), 0);
    Across across(I.quads.size(), {-1, -1, -1, -1});
    I.edge_quads.reserve(2 * I.quads.size() + 16); // (an edge for every two quad sides or so)
    for (int qi = 0; qi < static_cast<int>(I.quads.size()); ++qi)
        for (int k = 0; k < 4; ++k) {
            const Index a = I.quads[qi][k], b = I.quads[qi][(k + 1) % 4];
            auto [it, fresh] = I.edge_quads.try_emplace(edge_key(a, b), std::array<int, 2>{qi, -1});
            if (!fresh) {
                // (As edge_quads keeps them: the first quad, and the last one to come.)
                const int first = it->second[0];
                it->second[1] = qi;
                across[qi][k] = first;
                across[first][local_edge(I.quads[first], a, b)] = qi;
            } else {
                length += norm(mesh.point(a) - mesh.point(b));
            }
            used[a] = 1;
        }
    for (Index v = 0; v < mesh.num_nodes(); ++v)
        if (used[v])
            I.nodes.push_back(v);
    if (!I.edge_quads.empty())
        I.mean_edge = length / static_cast<double>(I.edge_quads.size());
    find_loops(mesh, I, across);
    find_chords(mesh, I, across);
    return I;
}

std::optional<std::unordered_map<Index, Index>> identical(const EditableMesh& ma,
                                                          const InterfaceMesh& a,
                                                          const EditableMesh& mb,
                                                          const InterfaceMesh& b) {
    if (a.quads.size() != b.quads.size() || a.nodes.size() != b.nodes.size() || a.quads.empty())
        return std::nullopt;
    // The start: a corner of a and the corner of b nearest it; without corners, a boundary
    // node (or, on a closed surface, any node) and the nearest of the same kind in b.
    const Index ca = !a.corners.empty() ? a.corners.front()
                     : !a.loops.empty() ? a.loops.front().front()
                                        : a.nodes.front();
    Index cb = -1;
    double best = std::numeric_limits<double>::infinity();
    auto consider = [&](Index v) {
        const double d = norm(mb.point(v) - ma.point(ca));
        if (d < best) {
            best = d;
            cb = v;
        }
    };
    if (!b.corners.empty()) {
        for (Index v : b.corners)
            consider(v);
    } else if (!b.loops.empty()) {
        for (const auto& loop : b.loops)
            for (Index v : loop)
                consider(v);
    } else {
        for (Index v : b.nodes)
            consider(v);
    }
    if (cb < 0)
        return std::nullopt;

    const int n = static_cast<int>(a.quads.size());
    auto other = [](const InterfaceMesh& I, int qi, Index u, Index w) {
        const auto& qs = I.edge_quads.at(edge_key(u, w));
        return qs[0] == qi ? qs[1] : qs[0];
    };
    // Quad qa of a maps to qb of b with a.quads[qa][k] <-> b.quads[qb][(off - k) mod 4].
    auto walk = [&](int qa0, int qb0, int off0) -> std::optional<std::unordered_map<Index, Index>> {
        std::vector<int> qmap(n, -1), qoff(n, 0), used(n, -1);
        std::unordered_map<Index, Index> nmap, rmap;
        std::deque<std::array<int, 3>> queue{{qa0, qb0, off0}};
        int mapped = 0;
        while (!queue.empty()) {
            // (Plain variables: clang 14 cannot capture structured bindings in a lambda.)
            const int qa = queue.front()[0], qb = queue.front()[1], off = queue.front()[2];
            queue.pop_front();
            if (qmap[qa] >= 0) {
                if (qmap[qa] != qb || qoff[qa] != off)
                    return std::nullopt;
                continue;
            }
            if (used[qb] >= 0)
                return std::nullopt;
            qmap[qa] = qb;
            qoff[qa] = off;
            used[qb] = qa;
            ++mapped;
            const Quad& A = a.quads[qa];
            const Quad& B = b.quads[qb];
            auto bnode = [&](int k) { return B[((off - k) % 4 + 4) % 4]; };
            for (int k = 0; k < 4; ++k) {
                auto [it, fresh] = nmap.try_emplace(A[k], bnode(k));
                if (!fresh && it->second != bnode(k))
                    return std::nullopt;
                auto [jt, rfresh] = rmap.try_emplace(bnode(k), A[k]);
                if (!rfresh && jt->second != A[k])
                    return std::nullopt;
            }
            for (int k = 0; k < 4; ++k) {
                const Index u = A[k], w = A[(k + 1) % 4];
                const Index bu = bnode(k), bw = bnode(k + 1);
                if (!b.edge_quads.count(edge_key(bu, bw)))
                    return std::nullopt;
                const int na = other(a, qa, u, w), nb = other(b, qb, bu, bw);
                if ((na < 0) != (nb < 0))
                    return std::nullopt;
                if (na < 0)
                    continue;
                const int p = position(a.quads[na], u), r = position(b.quads[nb], bu);
                queue.push_back({na, nb, (r + p) % 4});
            }
        }
        if (mapped != n)
            return std::nullopt;
        return nmap;
    };
    std::optional<std::unordered_map<Index, Index>> result;
    double result_gap = std::numeric_limits<double>::infinity();
    for (int qa = 0; qa < n; ++qa) {
        const int pa = position(a.quads[qa], ca);
        if (pa < 0)
            continue;
        for (int qb = 0; qb < n; ++qb) {
            const int pb = position(b.quads[qb], cb);
            if (pb < 0)
                continue;
            auto map = walk(qa, qb, (pa + pb) % 4);
            if (!map)
                continue;
            double gap = 0;
            for (const auto& [u, w] : *map)
                gap = std::max(gap, norm(ma.point(u) - mb.point(w)));
            if (gap < result_gap) {
                result_gap = gap;
                result = std::move(map);
            }
        }
    }
    return result;
}

} // namespace hexdual::match
