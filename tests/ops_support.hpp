// What every operator test checks after the operation: the mesh compacts to a valid all-hex mesh
// (validate() finds nothing), and its counts, sheets and volume, measured by the static kernel
// (Topology, all_sheets) independently of the editor that made the change.
#pragma once

#include "hexdual/dual.hpp"
#include "hexdual/edit.hpp"
#include "hexdual/quality.hpp"
#include "hexdual/topology.hpp"
#include "hexdual/validate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace hexdual::testing {

struct Snapshot {
    HexMesh mesh;
    EditableMesh::Numbering numbering;
    Index hexes = 0, nodes = 0, sheets = 0, self_intersecting = 0, self_touching = 0;
    std::vector<Problem> problems;
    double volume = 0;
};

inline Snapshot snapshot(const EditableMesh& m) {
    Snapshot s;
    s.mesh = m.compact(&s.numbering);
    const Topology t(s.mesh);
    s.hexes = s.mesh.num_hexes();
    s.nodes = s.mesh.num_points();
    const SheetSet sheets = all_sheets(t);
    s.sheets = sheets.count;
    s.self_intersecting = sheets.num_self_intersecting();
    s.self_touching = sheets.num_self_touching();
    s.problems = validate(s.mesh, t);
    s.volume = mesh_volume(s.mesh);
    return s;
}

inline std::string problems_text(const Snapshot& s) {
    std::string out;
    for (std::size_t i = 0; i < s.problems.size() && i < 5; ++i)
        out += s.problems[i].message + "\n";
    return out;
}

// The sheet through an editor edge, found again in the compacted mesh by the static kernel.
inline Sheet sheet_after(const Snapshot& s, std::array<Index, 2> editor_edge) {
    const Topology t(s.mesh);
    const Index e = t.find_edge(s.numbering.node[editor_edge[0]], s.numbering.node[editor_edge[1]]);
    EXPECT_GE(e, 0);
    return e >= 0 ? sheet_from_edge(t, e) : Sheet{};
}

// Hexes as sorted node tuples, in sorted order: two meshes with the same node ids and the same
// set of hexes compare equal whatever order the hexes are in.
inline std::vector<Hex> hex_set(const HexMesh& m) {
    std::vector<Hex> out(m.hexes.begin(), m.hexes.end());
    for (auto& h : out)
        std::sort(h.begin(), h.end());
    std::sort(out.begin(), out.end());
    return out;
}

// On a box [0,size]: every node on a surface lies on one face plane, on a curve on two, on a
// vertex on three; volume nodes lie strictly inside. Returns how many nodes break that.
inline int nodes_off_their_entity(const EditableMesh& m, Vec3 size) {
    int bad = 0;
    for (Index v = 0; v < m.num_nodes(); ++v) {
        if (m.hexes_of_node(v).empty())
            continue;
        const Vec3 p = m.point(v);
        int planes = 0;
        const double c[3] = {p.x, p.y, p.z}, s[3] = {size.x, size.y, size.z};
        for (int d = 0; d < 3; ++d)
            planes += (std::abs(c[d]) < 1e-9 || std::abs(c[d] - s[d]) < 1e-9);
        if (planes != 3 - static_cast<int>(m.entity(v).dim))
            ++bad;
    }
    return bad;
}

inline OpOptions unsmoothed() {
    OpOptions o;
    o.smooth = false;
    return o;
}

inline Index grid_node(Index nx, Index ny, Index i, Index j, Index k) {
    return i + (nx + 1) * (j + (ny + 1) * k);
}
inline Index grid_hex(Index nx, Index ny, Index i, Index j, Index k) {
    return i + nx * (j + ny * k);
}

// Quad sets on an n x n x 1 grid, drawn as polylines of grid points in the xy-plane: each
// segment stands for the vertical faces under it, so the set's boundary lies on the top and
// bottom surfaces (and on the sides where a polyline reaches them).
inline void add_path(std::vector<Quad>& quads, Index n, std::vector<std::array<Index, 2>> pts) {
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
        const auto [x0, y0] = pts[i];
        const auto [x1, y1] = pts[i + 1];
        const Index dx = (x1 > x0) - (x1 < x0), dy = (y1 > y0) - (y1 < y0);
        for (Index x = x0, y = y0; x != x1 || y != y1; x += dx, y += dy)
            quads.push_back({grid_node(n, n, x, y, 0), grid_node(n, n, x + dx, y + dy, 0),
                             grid_node(n, n, x + dx, y + dy, 1), grid_node(n, n, x, y, 1)});
    }
}

// Figure 9: the quad set crosses itself along one vertical edge (a 4NMEset): a square loop
// around cells [2,4] x [2,4] whose sides at the corner (2,2) run on to the boundary.
inline std::vector<Quad> figure9(Index n) {
    std::vector<Quad> q;
    add_path(q, n, {{0, 2}, {4, 2}, {4, 4}, {2, 4}, {2, 0}});
    return q;
}

// Figure 10: two square loops joined by a bar; the bar meets each loop in a 3NMEset.
inline std::vector<Quad> figure10(Index n) {
    std::vector<Quad> q;
    add_path(q, n, {{1, 1}, {3, 1}, {3, 3}, {1, 3}, {1, 1}});
    add_path(q, n, {{5, 1}, {7, 1}, {7, 3}, {5, 3}, {5, 1}});
    add_path(q, n, {{3, 2}, {5, 2}});
    return q;
}

} // namespace hexdual::testing

#define EXPECT_VALID(snap) EXPECT_TRUE((snap).problems.empty()) << problems_text(snap)
