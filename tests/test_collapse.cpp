// Column collapse (paper Section 2.1, Figure 8).
#include "hexdual/ops/collapse.hpp"
#include "hexdual/ops/inflate.hpp"

#include "ops_support.hpp"

using namespace hexdual;
using namespace hexdual::testing;

TEST(Collapse, Figure8AnInteriorColumnOfHHexesGoesAwayAndTheSheetCountStays) {
    const Index nx = 3, ny = 3, nz = 4; // the z-column at (1, 1): h = nz hexes
    EditableMesh m(make_grid(nx, ny, nz));
    const auto before = snapshot(m);
    const Quad q = {grid_node(nx, ny, 1, 1, 0), grid_node(nx, ny, 2, 1, 0),
                    grid_node(nx, ny, 2, 2, 0), grid_node(nx, ny, 1, 2, 0)};
    const auto r = ops::collapse_column(m, q, q[0], q[2]);
    ASSERT_TRUE(r) << r.refusal->reason;
    const auto after = snapshot(m);
    EXPECT_VALID(after);
    EXPECT_EQ(after.hexes, before.hexes - nz);
    EXPECT_EQ(after.sheets, before.sheets);
    EXPECT_EQ(after.nodes, before.nodes - (nz + 1));
    EXPECT_NEAR(after.volume, before.volume, 1e-9);
    // The x-sheet (x = 1..2) and the y-sheet (y = 1..2) that crossed in the column no longer
    // share a hex, and each lost the column's hexes.
    const Topology t(after.mesh);
    const auto& map = after.numbering.node;
    const Sheet xs = sheet_from_edge(
        t, t.find_edge(map[grid_node(nx, ny, 1, 0, 0)], map[grid_node(nx, ny, 2, 0, 0)]));
    const Sheet ys = sheet_from_edge(
        t, t.find_edge(map[grid_node(nx, ny, 0, 1, 0)], map[grid_node(nx, ny, 0, 2, 0)]));
    std::vector<Index> common;
    std::set_intersection(xs.hexes.begin(), xs.hexes.end(), ys.hexes.begin(), ys.hexes.end(),
                          std::back_inserter(common));
    EXPECT_TRUE(common.empty());
    EXPECT_EQ(xs.hexes.size() + ys.hexes.size(), 2u * (nx * nz) - 2u * nz);
}

TEST(Collapse, TheMergeMustBeADiagonalOfTheQuad) {
    const Index n = 3;
    EditableMesh m(make_grid(n, n, 2));
    const Quad q = {grid_node(n, n, 1, 1, 0), grid_node(n, n, 2, 1, 0), grid_node(n, n, 2, 2, 0),
                    grid_node(n, n, 1, 2, 0)};
    const auto r = ops::collapse_column(m, q, q[0], q[1]);
    ASSERT_FALSE(r);
    EXPECT_NE(r.refusal->reason.find("not a diagonal"), std::string::npos);
}

TEST(Collapse, MergingNodesOnConflictingEntitiesIsRefused) {
    // A 1 x 1 x 2 column: its quads' diagonals join corners and curves of the box.
    EditableMesh m(make_grid(1, 1, 2));
    const Quad q = {0, 1, 3, 2};
    const auto r = ops::collapse_column(m, q, 0, 3);
    ASSERT_FALSE(r);
    EXPECT_NE(r.refusal->reason.find("neither entity contains the other"), std::string::npos)
        << r.refusal->reason;
}

TEST(Collapse, ASecondCollapseThatWouldMakeADoubletIsRefused) {
    // After collapsing the centre column of a 3 x 3 x 1 grid, node (2,1) has three hexes.
    // Collapsing the column of hex (1,0) along the diagonal that misses (2,1) would leave the
    // other two hexes at (2,1) sharing two faces.
    const Index n = 3;
    EditableMesh m(make_grid(n, n, 1));
    const Quad centre = {grid_node(n, n, 1, 1, 0), grid_node(n, n, 2, 1, 0),
                         grid_node(n, n, 2, 2, 0), grid_node(n, n, 1, 2, 0)};
    ASSERT_TRUE(ops::collapse_column(m, centre, centre[0], centre[2]));
    const Index merged = centre[0]; // the smaller id represents the merged pair
    const Quad q = {grid_node(n, n, 1, 0, 0), grid_node(n, n, 2, 0, 0), grid_node(n, n, 2, 1, 0),
                    merged};
    const auto why = ops::check_collapse(m, q, q[1], q[3]);
    ASSERT_TRUE(why);
    EXPECT_NE(why->reason.find("doublet"), std::string::npos) << why->reason;
    EXPECT_EQ(why->elements.size(), 2u) << why->reason;
    EXPECT_VALID(snapshot(m));
}

TEST(Collapse, ASelfIntersectingColumnIsRefused) {
    // Figure 9c's self-intersecting sheet makes self-intersecting columns: the column along the
    // new sheet passes through the crossing hex twice.
    const Index n = 6;
    EditableMesh m(make_grid(n, n, 1));
    const std::vector<Quad> quads = figure9(n);
    ASSERT_TRUE(ops::inflate_sheet(m, quads));
    const auto s = snapshot(m);
    const Topology t(s.mesh);
    const ColumnSet cols = all_columns(t);
    Index q = -1;
    for (Index i = 0; i < t.num_quads() && q < 0; ++i)
        if (cols.self_intersecting[cols.quad_column[i]])
            q = i;
    ASSERT_GE(q, 0);
    // Nothing was removed, so compacting kept every id.
    const Quad nodes = t.quad_nodes(q);
    const auto why = ops::check_collapse(m, nodes, nodes[0], nodes[2]);
    ASSERT_TRUE(why);
    EXPECT_NE(why->reason.find("self-intersecting"), std::string::npos) << why->reason;
}
