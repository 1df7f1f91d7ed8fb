// Dicing (paper Section 2.1, Figure 7).
#include "hexdual/ops/dice.hpp"
#include "hexdual/ops/extract.hpp"

#include "ops_support.hpp"

using namespace hexdual;
using namespace hexdual::testing;

class DiceGrid : public ::testing::TestWithParam<int> {};

TEST_P(DiceGrid, ASheetOfSHexesIntoKGivesSTimesKMinusOneHexesAndKMinusOneSheets) {
    const int k = GetParam();
    const Index nx = 4, ny = 3, nz = 2, s = nx * nz; // the y-sheet between y = 1 and y = 2
    EditableMesh m(make_grid(nx, ny, nz));
    const auto before = snapshot(m);
    const auto r = ops::dice_sheet(m, grid_node(nx, ny, 0, 1, 0), grid_node(nx, ny, 0, 2, 0), k);
    ASSERT_TRUE(r) << r.refusal->reason;
    const auto after = snapshot(m);
    EXPECT_VALID(after);
    EXPECT_EQ(after.hexes, before.hexes + s * (k - 1));
    EXPECT_EQ(after.sheets, before.sheets + (k - 1));
    EXPECT_EQ(after.nodes, before.nodes + (nx + 1) * (nz + 1) * (k - 1));
    EXPECT_EQ(static_cast<Index>(r.created_hexes.size()), s * (k - 1));
    EXPECT_NEAR(after.volume, before.volume, 1e-9);
    // The new sheet is a copy of the old: s hexes, open, not self-intersecting.
    const Sheet added = sheet_after(after, r.sheet_edge);
    EXPECT_EQ(static_cast<Index>(added.hexes.size()), s);
    EXPECT_FALSE(added.self_intersecting);
    EXPECT_EQ(nodes_off_their_entity(m, {4, 3, 2}), 0);
}

INSTANTIATE_TEST_SUITE_P(Copies, DiceGrid, ::testing::Values(2, 3, 5));

TEST(Dice, Figure7NewBoundaryNodesStayOnTheirCurveAndSurface) {
    const Index nx = 2, ny = 2, nz = 2;
    EditableMesh m(make_grid(nx, ny, nz));
    const auto r =
        ops::dice_sheet(m, grid_node(nx, ny, 0, 0, 0), grid_node(nx, ny, 1, 0, 0), 3, unsmoothed());
    ASSERT_TRUE(r);
    int on_curve = 0, on_surface = 0, inside = 0;
    for (Index v : r.created_nodes) {
        const Entity e = m.entity(v);
        on_curve += e.dim == Dim::curve;
        on_surface += e.dim == Dim::surface;
        inside += e.dim == Dim::volume;
        EXPECT_NEAR(m.point(v).x, m.point(v).x < 0.5 ? 1.0 / 3 : 2.0 / 3, 1e-12);
    }
    // Each of the 9 diced edges gets 2 nodes: 4 edges on curves, 4 on surfaces, 1 inside.
    EXPECT_EQ(on_curve, 8);
    EXPECT_EQ(on_surface, 8);
    EXPECT_EQ(inside, 2);
    const auto s = snapshot(m);
    EXPECT_VALID(s);
    EXPECT_EQ(s.hexes, 8 + 2 * 4);
}

TEST(Dice, DicingThenExtractingTheCopyGivesBackTheGrid) {
    const Index nx = 3, ny = 3, nz = 3;
    EditableMesh m(make_grid(nx, ny, nz));
    const auto before = snapshot(m);
    auto r = ops::dice_sheet(m, grid_node(nx, ny, 0, 0, 1), grid_node(nx, ny, 0, 0, 2), 2);
    ASSERT_TRUE(r);
    auto x = ops::extract_sheet(m, r.sheet_edge[0], r.sheet_edge[1]);
    ASSERT_TRUE(x) << x.refusal->reason;
    const auto after = snapshot(m);
    EXPECT_VALID(after);
    EXPECT_EQ(hex_set(after.mesh), hex_set(before.mesh));
}

TEST(Dice, FewerThanTwoCopiesIsRefused) {
    EditableMesh m(make_grid(2, 2, 2));
    EXPECT_TRUE(ops::check_dice(m, 0, 1, 1));
    EXPECT_FALSE(ops::dice_sheet(m, 0, 1, 1));
    EXPECT_FALSE(ops::check_dice(m, 0, 1, 2));
}
