#include "hexdual/dual.hpp"

#include "hexdual/detail/disjoint_sets.hpp"
#include "hexdual/hex_tables.hpp"

#include <algorithm>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

namespace hexdual {

namespace {

using detail::DisjointSets;

bool edges_share_hex(const Topology& topo, Index e1, Index e2) {
    for (HexSlot s : topo.edge_hexes(e1))
        for (Index e : topo.hex_edges(s.hex))
            if (e == e2)
                return true;
    return false;
}

bool is_boundary_edge(const Topology& topo, Index e) {
    for (HexSlot s : topo.edge_hexes(e))
        for (int f = 0; f < 6; ++f) {
            const auto& fe = hex::face_edges[f];
            if (std::find(fe.begin(), fe.end(), s.local) != fe.end() &&
                topo.is_boundary_quad(topo.hex_quads(s.hex)[f]))
                return true;
        }
    return false;
}

template <class T>
std::vector<T> sorted(const std::unordered_set<T>& s) {
    std::vector<T> v(s.begin(), s.end());
    std::sort(v.begin(), v.end());
    return v;
}

} // namespace

Sheet sheet_from_edge(const Topology& topo, Index edge) {
    std::unordered_set<Index> edges{edge};
    std::unordered_map<Index, unsigned> hex_classes; // bit k: class k of the hex is in the sheet
    std::vector<Index> stack{edge};
    while (!stack.empty()) {
        const Index e = stack.back();
        stack.pop_back();
        for (HexSlot s : topo.edge_hexes(e)) {
            const int cls = hex::edge_class(s.local);
            unsigned& mask = hex_classes[s.hex];
            if (mask & (1u << cls))
                continue;
            mask |= 1u << cls;
            for (int i = 4 * cls; i < 4 * cls + 4; ++i)
                if (const Index p = topo.hex_edges(s.hex)[i]; edges.insert(p).second)
                    stack.push_back(p);
        }
    }
    Sheet sheet;
    sheet.edges = sorted(edges);
    for (const auto& [h, mask] : hex_classes) {
        sheet.hexes.push_back(h);
        sheet.self_intersecting |= (mask & (mask - 1)) != 0;
    }
    std::sort(sheet.hexes.begin(), sheet.hexes.end());
    std::unordered_map<Index, std::vector<Index>> node_edges;
    for (Index e : sheet.edges) {
        sheet.closed = sheet.closed && !is_boundary_edge(topo, e);
        for (Index v : topo.edge_nodes(e))
            node_edges[v].push_back(e);
    }
    for (const auto& [v, es] : node_edges)
        for (std::size_t i = 0; i < es.size() && !sheet.self_touching; ++i)
            for (std::size_t j = i + 1; j < es.size() && !sheet.self_touching; ++j)
                sheet.self_touching = !edges_share_hex(topo, es[i], es[j]);
    return sheet;
}

Index SheetSet::num_self_intersecting() const {
    return static_cast<Index>(std::count(self_intersecting.begin(), self_intersecting.end(), 1));
}
Index SheetSet::num_self_touching() const {
    return static_cast<Index>(std::count(self_touching.begin(), self_touching.end(), 1));
}

SheetSet all_sheets(const Topology& topo) {
    DisjointSets sets(static_cast<std::size_t>(topo.num_edges()));
    for (Index h = 0; h < topo.num_hexes(); ++h) {
        const auto& he = topo.hex_edges(h);
        for (int c = 0; c < 3; ++c)
            for (int i = 1; i < 4; ++i)
                sets.unite(he[4 * c], he[4 * c + i]);
    }
    SheetSet r;
    r.count = sets.label(r.edge_sheet);
    r.closed.assign(static_cast<std::size_t>(r.count), 1);
    r.self_intersecting.assign(static_cast<std::size_t>(r.count), 0);
    r.self_touching.assign(static_cast<std::size_t>(r.count), 0);
    detail::Buffer<std::array<Index, 3>> hex_sheets(static_cast<std::size_t>(topo.num_hexes()));
    for (Index h = 0; h < topo.num_hexes(); ++h) {
        const auto& he = topo.hex_edges(h);
        const Index s0 = r.edge_sheet[he[0]], s1 = r.edge_sheet[he[4]], s2 = r.edge_sheet[he[8]];
        hex_sheets[h] = {s0, s1, s2};
        if (s0 == s1 || s0 == s2)
            r.self_intersecting[s0] = 1;
        if (s1 == s2)
            r.self_intersecting[s1] = 1;
    }
    for (Index q = 0; q < topo.num_quads(); ++q)
        if (topo.is_boundary_quad(q))
            for (Index e : topo.quad_edges(q))
                r.closed[r.edge_sheet[e]] = 0;
    // Self-touching: two edges of one sheet at a node that share no hex. A node holds two edges
    // of one sheet exactly when fewer distinct sheets than edges meet there; the distinct sheets
    // are those of the three classes of each hex at the node. Only such nodes get the exact
    // pairwise check.
    const Index N = topo.num_nodes();
    detail::Buffer<std::uint8_t> degree(static_cast<std::size_t>(N), 0);
    for (Index e = 0; e < topo.num_edges(); ++e)
        for (Index v : topo.edge_nodes(e))
            degree[v] = static_cast<std::uint8_t>(std::min(255, degree[v] + 1));
    std::vector<Index> seen;
    for (Index v = 0; v < N; ++v) {
        seen.clear();
        for (HexSlot s : topo.node_hexes(v))
            for (const Index sheet : hex_sheets[s.hex])
                if (std::find(seen.begin(), seen.end(), sheet) == seen.end())
                    seen.push_back(sheet);
        if (seen.size() >= degree[v])
            continue;
        std::vector<Index> at_v; // the distinct edges at v
        for (HexSlot s : topo.node_hexes(v))
            for (Index e : topo.hex_edges(s.hex))
                if ((topo.edge_nodes(e)[0] == v || topo.edge_nodes(e)[1] == v) &&
                    std::find(at_v.begin(), at_v.end(), e) == at_v.end())
                    at_v.push_back(e);
        for (std::size_t i = 0; i < at_v.size(); ++i)
            for (std::size_t j = i + 1; j < at_v.size(); ++j) {
                const Index sheet = r.edge_sheet[at_v[i]];
                if (sheet == r.edge_sheet[at_v[j]] && !r.self_touching[sheet] &&
                    !edges_share_hex(topo, at_v[i], at_v[j]))
                    r.self_touching[sheet] = 1;
            }
    }
    return r;
}

Column column_from_quad(const Topology& topo, Index quad) {
    std::unordered_set<Index> quads{quad};
    std::unordered_map<Index, unsigned> hex_pairs; // bit k: face pair k of the hex is in it
    std::vector<Index> stack{quad};
    while (!stack.empty()) {
        const Index q = stack.back();
        stack.pop_back();
        for (HexSlot s : topo.quad_hexes(q)) {
            if (s.hex < 0)
                continue;
            unsigned& mask = hex_pairs[s.hex];
            mask |= 1u << hex::face_axis(s.local);
            if (const Index o = topo.hex_quads(s.hex)[hex::opposite_face(s.local)];
                quads.insert(o).second)
                stack.push_back(o);
        }
    }
    Column col;
    col.quads = sorted(quads);
    for (const auto& [h, mask] : hex_pairs) {
        col.hexes.push_back(h);
        col.self_intersecting |= (mask & (mask - 1)) != 0;
    }
    std::sort(col.hexes.begin(), col.hexes.end());
    for (Index q : col.quads)
        col.closed = col.closed && !topo.is_boundary_quad(q);
    return col;
}

ColumnSet all_columns(const Topology& topo) {
    DisjointSets sets(static_cast<std::size_t>(topo.num_quads()));
    for (Index h = 0; h < topo.num_hexes(); ++h) {
        const auto& hq = topo.hex_quads(h);
        for (int k = 0; k < 3; ++k)
            sets.unite(hq[2 * k], hq[2 * k + 1]);
    }
    ColumnSet r;
    r.count = sets.label(r.quad_column);
    r.self_intersecting.assign(static_cast<std::size_t>(r.count), 0);
    for (Index h = 0; h < topo.num_hexes(); ++h) {
        const auto& hq = topo.hex_quads(h);
        const Index c0 = r.quad_column[hq[0]], c1 = r.quad_column[hq[2]], c2 = r.quad_column[hq[4]];
        if (c0 == c1 || c0 == c2)
            r.self_intersecting[c0] = 1;
        if (c1 == c2)
            r.self_intersecting[c1] = 1;
    }
    return r;
}

} // namespace hexdual
