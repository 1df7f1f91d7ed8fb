// Sheets and columns (paper Section 2) on grids, where they are the grid's layers and stacks,
// and on twisted hex rings, whose one twisted sheet self-intersects or self-touches.
#include "hexdual/dual.hpp"

#include "meshes.hpp"

#include <gtest/gtest.h>

#include <algorithm>

using namespace hexdual;

class GridDual : public ::testing::TestWithParam<std::array<Index, 3>> {};

TEST_P(GridDual, SheetsAreNxPlusNyPlusNzAndColumnsThePairProducts) {
    const auto [nx, ny, nz] = GetParam();
    const HexMesh m = make_grid(nx, ny, nz);
    const Topology t(m);
    const SheetSet s = all_sheets(t);
    EXPECT_EQ(s.count, nx + ny + nz);
    EXPECT_EQ(s.num_self_intersecting(), 0);
    EXPECT_EQ(s.num_self_touching(), 0);
    EXPECT_EQ(std::count(s.closed.begin(), s.closed.end(), 1), 0);
    const ColumnSet c = all_columns(t);
    EXPECT_EQ(c.count, nx * ny + ny * nz + nx * nz);
    EXPECT_EQ(std::count(c.self_intersecting.begin(), c.self_intersecting.end(), 1), 0);
}

INSTANTIATE_TEST_SUITE_P(Sizes, GridDual,
                         ::testing::Values(std::array<Index, 3>{1, 1, 1},
                                           std::array<Index, 3>{2, 3, 4},
                                           std::array<Index, 3>{7, 1, 5}));

TEST(Sheet, FromAnXEdgeIsTheLayerOfHexesBetweenTwoXPlanes) {
    const Index nx = 4, ny = 3, nz = 2;
    const HexMesh m = make_grid(nx, ny, nz);
    const Topology t(m);
    const Index e = t.find_edge(1, 2); // x from 1 to 2 at y = z = 0
    const Sheet s = sheet_from_edge(t, e);
    EXPECT_EQ(static_cast<Index>(s.edges.size()), (ny + 1) * (nz + 1));
    EXPECT_EQ(static_cast<Index>(s.hexes.size()), ny * nz);
    for (Index h : s.hexes)
        EXPECT_DOUBLE_EQ(m.points[m.hexes[h][0]].x, 1.0);
    EXPECT_FALSE(s.closed);
    EXPECT_FALSE(s.self_intersecting);
    EXPECT_FALSE(s.self_touching);
}

TEST(Sheet, FromEdgeAgreesWithAllSheets) {
    HexMesh m = make_grid(3, 3, 2);
    const Topology t(m);
    const SheetSet all = all_sheets(t);
    for (Index e = 0; e < t.num_edges(); e += 7) {
        const Sheet s = sheet_from_edge(t, e);
        for (Index f : s.edges)
            EXPECT_EQ(all.edge_sheet[f], all.edge_sheet[e]);
        EXPECT_EQ(static_cast<std::ptrdiff_t>(s.edges.size()),
                  std::count(all.edge_sheet.begin(), all.edge_sheet.end(), all.edge_sheet[e]));
    }
}

TEST(Column, FromAZFaceIsTheStackAboveIt) {
    const Index nz = 5;
    const HexMesh m = make_grid(2, 2, nz);
    const Topology t(m);
    const Index q = t.hex_quads(0)[4]; // z-low face of hex 0, on the boundary
    const Column c = column_from_quad(t, q);
    EXPECT_EQ(static_cast<Index>(c.hexes.size()), nz);
    EXPECT_EQ(static_cast<Index>(c.quads.size()), nz + 1);
    EXPECT_FALSE(c.closed);
    EXPECT_FALSE(c.self_intersecting);
}

TEST(Sheet, QuarterTwistedRingHasOneSelfIntersectingSheet) {
    const int slices = 12;
    const HexMesh m = test::make_twisted_ring(1, 1, slices);
    const Topology t(m);
    const SheetSet s = all_sheets(t);
    // One sheet per slice (the edges along the ring) plus the twisted cross-section sheet.
    EXPECT_EQ(s.count, slices + 1);
    EXPECT_EQ(s.num_self_intersecting(), 1);
    EXPECT_EQ(s.num_self_touching(), 0);
    const Index cross_edge = t.hex_edges(0)[0];
    const Sheet twisted = sheet_from_edge(t, cross_edge);
    EXPECT_TRUE(twisted.self_intersecting);
    EXPECT_FALSE(twisted.self_touching);
    EXPECT_EQ(static_cast<Index>(twisted.hexes.size()), slices);
}

TEST(Sheet, UntwistedRingHasNoSelfIntersection) {
    const int slices = 12;
    const HexMesh m = test::make_twisted_ring(1, 0, slices);
    const Topology t(m);
    const SheetSet s = all_sheets(t);
    EXPECT_EQ(s.count, slices + 2);
    EXPECT_EQ(s.num_self_intersecting(), 0);
    // The ring's closed column runs through every slice.
    const Column ring = column_from_quad(t, t.hex_quads(0)[4]);
    EXPECT_TRUE(ring.closed);
    EXPECT_EQ(static_cast<Index>(ring.hexes.size()), slices);
}

TEST(Sheet, HalfTwistedWideRingHasOneSelfTouchingSheet) {
    const int slices = 16;
    const HexMesh m = test::make_twisted_ring(2, 2, slices);
    const Topology t(m);
    const SheetSet s = all_sheets(t);
    // Per slice one sheet; one sheet of the vertical section edges; the two halves' horizontal
    // edges joined by the half turn into one sheet touching itself at the middle nodes.
    EXPECT_EQ(s.count, slices + 2);
    EXPECT_EQ(s.num_self_touching(), 1);
    EXPECT_EQ(s.num_self_intersecting(), 0);
    const Index e =
        static_cast<Index>(std::find_if(s.edge_sheet.begin(), s.edge_sheet.end(),
                                        [&](Index sheet) { return s.self_touching[sheet] != 0; }) -
                           s.edge_sheet.begin());
    const Sheet horizontal = sheet_from_edge(t, e);
    EXPECT_TRUE(horizontal.self_touching);
    EXPECT_FALSE(horizontal.self_intersecting);
    EXPECT_EQ(static_cast<Index>(horizontal.hexes.size()), 2 * slices);
    const HexMesh straight = test::make_twisted_ring(2, 0, slices);
    const Topology ts(straight);
    EXPECT_EQ(all_sheets(ts).count, slices + 3);
    EXPECT_EQ(all_sheets(ts).num_self_touching(), 0);
}
