// Sheet extraction (paper Section 2.1, Figure 5) on structured grids.
#include "hexdual/ops/extract.hpp"
#include "hexdual/ops/pillow.hpp"

#include "ops_support.hpp"

using namespace hexdual;
using namespace hexdual::testing;

TEST(Extract, Figure5ASheetOfSHexesGoesAwayWithItsHexesAndNothingElse) {
    const Index nx = 4, ny = 3, nz = 2;
    EditableMesh m(make_grid(nx, ny, nz));
    const auto before = snapshot(m);
    // The x-sheet between the planes x = 1 and x = 2: s = ny * nz hexes.
    const auto r = ops::extract_sheet(m, grid_node(nx, ny, 1, 0, 0), grid_node(nx, ny, 2, 0, 0));
    ASSERT_TRUE(r) << r.refusal->reason;
    const auto after = snapshot(m);
    EXPECT_VALID(after);
    EXPECT_EQ(after.hexes, before.hexes - ny * nz);
    EXPECT_EQ(after.sheets, before.sheets - 1);
    EXPECT_EQ(after.nodes, before.nodes - (ny + 1) * (nz + 1));
    EXPECT_EQ(static_cast<Index>(r.removed_hexes.size()), ny * nz);
    EXPECT_NEAR(after.volume, before.volume, 1e-9);
}

TEST(Extract, WithoutSmoothingTheMergedNodesSitAtTheMidpoint) {
    const Index nx = 3, ny = 1, nz = 1;
    EditableMesh m(make_grid(nx, ny, nz));
    const auto r =
        ops::extract_sheet(m, grid_node(nx, ny, 1, 0, 0), grid_node(nx, ny, 2, 0, 0), unsmoothed());
    ASSERT_TRUE(r);
    const Index kept = grid_node(nx, ny, 1, 0, 0);
    EXPECT_DOUBLE_EQ(m.point(kept).x, 1.5);
    EXPECT_TRUE(m.hexes_of_node(grid_node(nx, ny, 2, 0, 0)).empty());
    EXPECT_VALID(snapshot(m));
}

TEST(Extract, ASheetWhoseTwoSidesLieOnDifferentSurfacesIsRefusedAndNothingChanges) {
    // One layer thick in z: the z-sheet's edges join surface z- (5) to surface z+ (6).
    const Index nx = 3, ny = 2, nz = 1;
    EditableMesh m(make_grid(nx, ny, nz));
    const auto before = snapshot(m);
    const auto r = ops::extract_sheet(m, grid_node(nx, ny, 1, 1, 0), grid_node(nx, ny, 1, 1, 1));
    ASSERT_FALSE(r);
    EXPECT_NE(r.refusal->reason.find("surface 5"), std::string::npos) << r.refusal->reason;
    EXPECT_NE(r.refusal->reason.find("surface 6"), std::string::npos) << r.refusal->reason;
    EXPECT_TRUE(ops::check_extract(m, grid_node(nx, ny, 1, 1, 0), grid_node(nx, ny, 1, 1, 1)));
    const auto after = snapshot(m);
    EXPECT_EQ(hex_set(after.mesh), hex_set(before.mesh));
    EXPECT_EQ(after.mesh.points, before.mesh.points);
}

TEST(Extract, TheLastSheetBetweenTwoOppositeSurfacesCannotGo) {
    // 2 x 1 x 1: the left x-sheet can be extracted (x = 1 nodes merge onto surface x-), but then
    // the only x-sheet left joins x- to x+ and is refused.
    const Index nx = 2, ny = 1, nz = 1;
    EditableMesh m(make_grid(nx, ny, nz));
    EXPECT_FALSE(ops::check_extract(m, grid_node(nx, ny, 0, 0, 0), grid_node(nx, ny, 1, 0, 0)));
    auto r = ops::extract_sheet(m, grid_node(nx, ny, 0, 0, 0), grid_node(nx, ny, 1, 0, 0));
    ASSERT_TRUE(r) << r.refusal->reason;
    const auto s = snapshot(m);
    EXPECT_VALID(s);
    EXPECT_EQ(s.hexes, 1);
    EXPECT_TRUE(ops::check_extract(m, grid_node(nx, ny, 0, 0, 0), grid_node(nx, ny, 2, 0, 0)));
}

TEST(Extract, TheMergedNodeSitsOnTheMoreConstrainedEntity) {
    // Extracting the x-sheet next to surface x- merges interior x = 1 nodes into x- nodes: the
    // merged node stays exactly on x = 0.
    const Index nx = 3, ny = 2, nz = 2;
    EditableMesh m(make_grid(nx, ny, nz));
    const auto r =
        ops::extract_sheet(m, grid_node(nx, ny, 0, 1, 1), grid_node(nx, ny, 1, 1, 1), unsmoothed());
    ASSERT_TRUE(r);
    EXPECT_DOUBLE_EQ(m.point(grid_node(nx, ny, 0, 1, 1)).x, 0.0);
    EXPECT_EQ(m.entity(grid_node(nx, ny, 0, 1, 1)).dim, Dim::surface);
    const auto s = snapshot(m);
    EXPECT_VALID(s);
    EXPECT_EQ(s.hexes, (nx - 1) * ny * nz);
}

TEST(Extract, NodesThatAreNotAnEdgeAreAnErrorNotAnExtraction) {
    EditableMesh m(make_grid(2, 2, 2));
    const auto r = ops::extract_sheet(m, 0, 4);
    ASSERT_FALSE(r);
    EXPECT_NE(r.refusal->reason.find("not joined by an edge"), std::string::npos);
}

TEST(Extract, ASheetWhoseRemovalMakesADoubletIsRefused) {
    // Pillow the hex at (0,0,1) of a 2 x 2 x 3 grid, then extract the z-sheet just above it:
    // the pillow's hexes on the inner side faces would end up sharing two faces.
    const Index nx = 2, ny = 2, nz = 3;
    EditableMesh m(make_grid(nx, ny, nz));
    ASSERT_TRUE(ops::pillow(m, {grid_hex(nx, ny, 0, 0, 1)}));
    const auto before = snapshot(m);
    const auto r = ops::extract_sheet(m, grid_node(nx, ny, 1, 0, 1), grid_node(nx, ny, 1, 0, 2));
    ASSERT_FALSE(r);
    EXPECT_NE(r.refusal->reason.find("share two faces (a doublet"), std::string::npos)
        << r.refusal->reason;
    EXPECT_EQ(r.refusal->elements.size(), 2u);
    const auto after = snapshot(m);
    EXPECT_VALID(after);
    EXPECT_EQ(hex_set(after.mesh), hex_set(before.mesh));
}
