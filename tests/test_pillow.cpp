// Pillowing (paper Section 2.1, Figure 6).
#include "hexdual/ops/extract.hpp"
#include "hexdual/ops/pillow.hpp"

#include "ops_support.hpp"

#include <cmath>
#include <numeric>

using namespace hexdual;
using namespace hexdual::testing;

namespace {
std::vector<Index> block(Index nx, Index ny, Index i0, Index i1, Index j0, Index j1, Index k0,
                         Index k1) {
    std::vector<Index> out;
    for (Index k = k0; k < k1; ++k)
        for (Index j = j0; j < j1; ++j)
            for (Index i = i0; i < i1; ++i)
                out.push_back(grid_hex(nx, ny, i, j, k));
    return out;
}
} // namespace

struct CornerBlock {
    Index a, b, c;
};
class PillowCorner : public ::testing::TestWithParam<CornerBlock> {};

TEST_P(PillowCorner, ACornerBlockAgainstThreeBoundaryFacesGetsABPlusBCPlusACHexes) {
    const auto [a, b, c] = GetParam();
    const Index nx = 4, ny = 4, nz = 4;
    EditableMesh m(make_grid(nx, ny, nz));
    const auto before = snapshot(m);
    const auto r = ops::pillow(m, block(nx, ny, 0, a, 0, b, 0, c));
    ASSERT_TRUE(r) << r.refusal->reason;
    const auto after = snapshot(m);
    EXPECT_VALID(after);
    EXPECT_EQ(after.hexes, before.hexes + a * b + b * c + a * c);
    EXPECT_EQ(after.sheets, before.sheets + 1);
    EXPECT_EQ(after.nodes, before.nodes + (a + 1) * (b + 1) + (b + 1) * (c + 1) +
                               (a + 1) * (c + 1) - (a + 1) - (b + 1) - (c + 1) + 1);
    EXPECT_NEAR(after.volume, before.volume, 1e-9);
    const Sheet pillow = sheet_after(after, r.sheet_edge);
    EXPECT_EQ(static_cast<Index>(pillow.hexes.size()), a * b + b * c + a * c);
    EXPECT_FALSE(pillow.closed); // it ends on the three boundary faces in new chords
    EXPECT_FALSE(pillow.self_intersecting);
    EXPECT_FALSE(pillow.self_touching);
    EXPECT_GT(r.quality.min_after, 0.2);
    EXPECT_EQ(nodes_off_their_entity(m, {4, 4, 4}), 0);
}

INSTANTIATE_TEST_SUITE_P(Blocks, PillowCorner,
                         ::testing::Values(CornerBlock{1, 1, 1}, CornerBlock{2, 2, 2},
                                           CornerBlock{3, 2, 1}));

TEST(Pillow, Figure6FiveHexesInAPlusInsideAGridGetAClosedPillow) {
    // The plus of five hexes in the middle z-layer of a 3 x 3 x 3 grid, fully inside the mesh:
    // every face of the set is interior, so the pillow sheet is closed.
    const Index n = 5;
    EditableMesh m(make_grid(n, n, 3));
    const auto before = snapshot(m);
    std::vector<Index> plus = {grid_hex(n, n, 2, 2, 1), grid_hex(n, n, 1, 2, 1),
                               grid_hex(n, n, 3, 2, 1), grid_hex(n, n, 2, 1, 1),
                               grid_hex(n, n, 2, 3, 1)};
    const auto r = ops::pillow(m, plus);
    ASSERT_TRUE(r) << r.refusal->reason;
    const auto after = snapshot(m);
    EXPECT_VALID(after);
    // Faces of the plus: 5 * 6 minus 2 * 4 shared = 22.
    EXPECT_EQ(after.hexes, before.hexes + 22);
    EXPECT_EQ(after.sheets, before.sheets + 1);
    EXPECT_TRUE(sheet_after(after, r.sheet_edge).closed);
    EXPECT_NEAR(after.volume, before.volume, 1e-9);
}

TEST(Pillow, ExtractingThePillowGivesBackTheMesh) {
    const Index n = 4;
    EditableMesh m(make_grid(n, n, n));
    const auto before = snapshot(m);
    const auto r = ops::pillow(m, block(n, n, 1, 3, 0, 2, 1, 2));
    ASSERT_TRUE(r);
    const auto x = ops::extract_sheet(m, r.sheet_edge[0], r.sheet_edge[1]);
    ASSERT_TRUE(x) << x.refusal->reason;
    const auto after = snapshot(m);
    EXPECT_VALID(after);
    EXPECT_EQ(hex_set(after.mesh), hex_set(before.mesh));
}

TEST(Pillow, HexesJoinedOnlyByAnEdgeAreRefusedWithTheirIds) {
    const Index n = 3;
    EditableMesh m(make_grid(n, n, 1));
    const Index h0 = grid_hex(n, n, 0, 0, 0), h1 = grid_hex(n, n, 1, 1, 0);
    const auto r = ops::pillow(m, {h0, h1});
    ASSERT_FALSE(r);
    EXPECT_NE(r.refusal->reason.find("joined only by edge"), std::string::npos)
        << r.refusal->reason;
    EXPECT_EQ(r.refusal->elements, (std::vector<Index>{h0, h1}));
    EXPECT_EQ(snapshot(m).hexes, n * n);
}

TEST(Pillow, HexesJoinedOnlyByANodeAreRefusedWithTheirIds) {
    const Index n = 3;
    EditableMesh m(make_grid(n, n, n));
    const Index h0 = grid_hex(n, n, 0, 0, 0), h1 = grid_hex(n, n, 1, 1, 1);
    const auto r = ops::pillow(m, {h0, h1});
    ASSERT_FALSE(r);
    EXPECT_NE(r.refusal->reason.find("not well connected at node"), std::string::npos)
        << r.refusal->reason;
    EXPECT_EQ(r.refusal->elements, (std::vector<Index>{h0, h1}));
}

TEST(Pillow, TheWholeMeshHasNothingToPillowAgainst) {
    EditableMesh m(make_grid(2, 1, 1));
    EXPECT_TRUE(ops::check_pillow(m, {0, 1}));
    EXPECT_TRUE(ops::check_pillow(m, {}));
    EXPECT_TRUE(ops::check_pillow(m, {7}));
    EXPECT_FALSE(ops::check_pillow(m, {0}));
}

// Boundary pillowing: the shrink set's faces on chosen surfaces are pillowed too.
namespace {
// The id of the surface that the face of hex (i, j, k) towards +y lies on, on an n x n x n grid.
std::int32_t surface_towards_y(const EditableMesh& m, Index n, Index i, Index k) {
    const Index j = n; // the nodes on y = n
    return m.quad_surface({grid_node(n, n, i, j, k), grid_node(n, n, i + 1, j, k),
                           grid_node(n, n, i + 1, j, k + 1), grid_node(n, n, i, j, k + 1)});
}
// How many of the hexes `hs` have a face with all four nodes on the plane y = y0.
int hexes_with_a_face_on_y(const EditableMesh& m, const std::vector<Index>& hs, double y0) {
    int n = 0;
    for (Index h : hs) {
        bool any = false;
        for (int f = 0; f < 6; ++f) {
            bool all = true;
            for (Index v : m.face_nodes(h, f))
                all = all && std::abs(m.point(v).y - y0) < 1e-9;
            any = any || all;
        }
        n += any;
    }
    return n;
}
} // namespace

TEST(PillowBoundary, TheWholeMeshAlongEverySurfaceGetsAClosedSheetUnderTheBoundary) {
    // Every hex of a 4 x 4 x 4 grid, pillowed along all six sides (Mitchell and Tautges'
    // boundary pillow): one new hex per boundary quad, a copy of every boundary node inside, and
    // no hex of the grid touches the boundary any more.
    const Index n = 4;
    EditableMesh m(make_grid(n, n, n));
    const auto before = snapshot(m);
    std::vector<Index> all(static_cast<std::size_t>(n * n * n));
    std::iota(all.begin(), all.end(), 0);
    const auto r = ops::pillow_boundary(m, all, m.classification().surface_ids);
    ASSERT_TRUE(r) << r.refusal->reason;
    const auto after = snapshot(m);
    EXPECT_VALID(after);
    EXPECT_EQ(after.hexes, before.hexes + 6 * n * n);
    EXPECT_EQ(after.nodes, before.nodes + 6 * (n + 1) * (n + 1) - 12 * (n + 1) + 8);
    EXPECT_EQ(after.sheets, before.sheets + 1);
    EXPECT_TRUE(sheet_after(after, r.sheet_edge).closed);
    EXPECT_NEAR(after.volume, before.volume, 1e-9);
    for (Index h : all)
        for (int f = 0; f < 6; ++f)
            EXPECT_EQ(m.face_hex_count(m.face_nodes(h, f)), 2) << "hex " << h << " face " << f;
    EXPECT_EQ(nodes_off_their_entity(m, {4, 4, 4}), 0);
    EXPECT_GT(r.quality.min_after, 0.2);
}

TEST(PillowBoundary, ASlabAlongOneSideGetsASheetThatTurnsAlongItAndStaysInside) {
    // The middle two z-layers of a 4 x 4 x 4 grid, pillowed along the side y = 4: the sheet runs
    // over the slab's top (16 quads), down along the side (4 x 2) and back under its bottom (16),
    // ending on the sides x = 0, x = 4 and y = 0. The slab's hexes no longer touch y = 4; the
    // new hexes take their place there.
    const Index n = 4;
    EditableMesh m(make_grid(n, n, n));
    const auto before = snapshot(m);
    const std::vector<Index> slab = block(n, n, 0, n, 0, n, 1, 3);
    const std::int32_t side = surface_towards_y(m, n, 0, 1);
    ASSERT_EQ(hexes_with_a_face_on_y(m, slab, 4.0), 2 * n);
    const auto r = ops::pillow_boundary(m, slab, {side});
    ASSERT_TRUE(r) << r.refusal->reason;
    const auto after = snapshot(m);
    EXPECT_VALID(after);
    EXPECT_EQ(after.hexes, before.hexes + 2 * n * n + 2 * n);
    // Copies of the nodes of the slab's top and bottom faces, and of the row between them on y = 4.
    EXPECT_EQ(after.nodes, before.nodes + 2 * (n + 1) * (n + 1) + (n + 1));
    EXPECT_EQ(after.sheets, before.sheets + 1);
    const Sheet s = sheet_after(after, r.sheet_edge);
    EXPECT_EQ(static_cast<Index>(s.hexes.size()), 2 * n * n + 2 * n);
    EXPECT_FALSE(s.closed);
    EXPECT_NEAR(after.volume, before.volume, 1e-9);
    EXPECT_EQ(hexes_with_a_face_on_y(m, slab, 4.0), 0);
    EXPECT_EQ(hexes_with_a_face_on_y(m, r.created_hexes, 4.0), 2 * n);
    EXPECT_EQ(nodes_off_their_entity(m, {4, 4, 4}), 0);
    EXPECT_GT(r.quality.min_after, 0.2);
}

TEST(PillowBoundary, NoSurfaceIsAnOrdinaryPillowAndAnUnknownOneIsRefused) {
    const Index n = 4;
    EditableMesh plain(make_grid(n, n, n)), along(make_grid(n, n, n));
    const std::vector<Index> slab = block(n, n, 0, n, 0, n, 1, 3);
    ASSERT_TRUE(ops::pillow(plain, slab));
    ASSERT_TRUE(ops::pillow_boundary(along, slab, {}));
    EXPECT_EQ(hex_set(snapshot(plain).mesh), hex_set(snapshot(along).mesh));
    const auto bad = ops::check_pillow_boundary(along, slab, {99});
    ASSERT_TRUE(bad);
    EXPECT_NE(bad->reason.find("surface 99 is not a boundary surface"), std::string::npos)
        << bad->reason;
}

TEST(Pillow, WherePillowAndRingMeetAtACurveTheNodesThereStayOnTheCurve) {
    // A 4 x 4 x 2 grid, boundary-pillowed along its four sides: a ring of hexes under them, and
    // at each vertical curve two ring hexes that meet in a face through the curve, one against
    // each side. The shrink set is the row y < 1 with the ring hexes on y = 0, so the pillow
    // runs between the two ring hexes at the curves x = 0 and x = 4 (y = 0). The nodes on those
    // curves stay where they are, in the hexes against x = 0 (x = 4); through the pillow's new
    // hexes they are also against y = 0, so they stay on the curve and the corners stay
    // vertices: every node lies on its entity, and every boundary face on one surface.
    const Index n = 4, nz = 2;
    EditableMesh m(make_grid(n, n, nz));
    auto surface_of = [&](Index i0, Index j0, Index i1, Index j1) {
        return m.quad_surface({grid_node(n, n, i0, j0, 0), grid_node(n, n, i1, j1, 0),
                               grid_node(n, n, i1, j1, 1), grid_node(n, n, i0, j0, 1)});
    };
    const std::vector<std::int32_t> sides = {surface_of(0, 0, 0, 1), surface_of(n, 0, n, 1),
                                             surface_of(0, 0, 1, 0), surface_of(0, n, 1, n)};
    std::vector<Index> all(static_cast<std::size_t>(n * n * nz));
    std::iota(all.begin(), all.end(), 0);
    const auto ring = ops::pillow_boundary(m, all, sides);
    ASSERT_TRUE(ring) << ring.refusal->reason;
    ASSERT_EQ(nodes_off_their_entity(m, {4, 4, 2}), 0);
    std::vector<Index> row = block(n, n, 0, n, 0, 1, 0, nz);
    for (Index h : ring.created_hexes)
        if (hexes_with_a_face_on_y(m, {h}, 0.0) == 1)
            row.push_back(h);
    ASSERT_EQ(static_cast<Index>(row.size()), 2 * n * nz);
    const auto before = snapshot(m);
    const auto r = ops::pillow(m, row);
    ASSERT_TRUE(r) << r.refusal->reason;
    const auto after = snapshot(m);
    EXPECT_VALID(after);
    // A new hex per quad of the set: the row's faces towards +y (n per layer), and at each end
    // the face between the row's end hex and the ring hex against x = 0 (x = 4), and the face
    // between the two ring hexes there (one each per layer).
    EXPECT_EQ(after.hexes, before.hexes + n * nz + 4 * nz);
    // A copy of each node of the set: (n + 1) x (nz + 1) on the faces towards +y, and 2 x (nz + 1)
    // more at each end.
    EXPECT_EQ(after.nodes, before.nodes + (n + 1 + 4) * (nz + 1));
    EXPECT_EQ(after.sheets, before.sheets + 1);
    EXPECT_NEAR(after.volume, before.volume, 1e-9);
    EXPECT_EQ(nodes_off_their_entity(m, {4, 4, 2}), 0);
    int off_a_surface = 0;
    for (Index h = 0; h < m.num_hex_slots(); ++h)
        if (m.alive(h))
            for (int f = 0; f < 6; ++f)
                if (const Quad q = m.face_nodes(h, f);
                    m.face_hex_count(q) == 1 && m.quad_surface(q) < 0)
                    ++off_a_surface;
    EXPECT_EQ(off_a_surface, 0);
}

// Pillows planned together (plan_pillow, on the mesh as it was) and done one after the other
// give exactly the mesh of planning and doing each in turn, as long as PillowsDone says the
// later plans are still good.
TEST(PillowPlan, ShrinkSetsApartPlannedTogetherGiveTheMeshOfPillowingThemInTurn) {
    const Index n = 8;
    // Two columns two layers deep under the top, with a column of hexes between them.
    const auto left = block(n, n, 1, 3, 1, 2, 2, 4), right = block(n, n, 5, 7, 1, 2, 2, 4);
    EditableMesh in_turn(make_grid(n, n, 4));
    ASSERT_TRUE(ops::pillow(in_turn, left, unsmoothed()));
    ASSERT_TRUE(ops::pillow(in_turn, right, unsmoothed()));

    EditableMesh together(make_grid(n, n, 4));
    const auto first = ops::plan_pillow(together, left);
    const auto second = ops::plan_pillow(together, right);
    ops::PillowsDone done;
    EXPECT_TRUE(done.still_good(together, first));
    const auto r = ops::pillow(together, first, unsmoothed());
    ASSERT_TRUE(r) << r.refusal->reason;
    done.record(together, r);
    EXPECT_TRUE(done.still_good(together, second));
    const auto r2 = ops::pillow(together, second, unsmoothed());
    ASSERT_TRUE(r2) << r2.refusal->reason;

    const auto a = snapshot(in_turn), b = snapshot(together);
    EXPECT_VALID(b);
    // Each column has 14 faces against the rest: 2 + 2 across x, 4 + 4 across y, 2 below.
    EXPECT_EQ(b.hexes, n * n * 4 + 2 * 14);
    EXPECT_EQ(b.sheets, a.sheets);
    // Node for node and hex for hex: the second pillow's new nodes are numbered after the
    // first's although it was planned before them.
    EXPECT_TRUE(a.mesh.points == b.mesh.points);
    EXPECT_TRUE(a.mesh.hexes == b.mesh.hexes);
}

TEST(PillowPlan, APlanNextToAPillowDoneIsNoLongerGoodAndPlannedAgainWorks) {
    const Index n = 8;
    // Two columns that share the edge between them: the first pillow copies its nodes.
    const auto left = block(n, n, 1, 3, 1, 2, 2, 4), next = block(n, n, 3, 5, 1, 2, 2, 4);
    EditableMesh m(make_grid(n, n, 4));
    const auto first = ops::plan_pillow(m, left);
    const auto second = ops::plan_pillow(m, next);
    ops::PillowsDone done;
    const auto r = ops::pillow(m, first, unsmoothed());
    ASSERT_TRUE(r) << r.refusal->reason;
    done.record(m, r);
    EXPECT_FALSE(done.still_good(m, second));
    const auto r2 = ops::pillow(m, ops::plan_pillow(m, next), unsmoothed());
    ASSERT_TRUE(r2) << r2.refusal->reason;
    const auto after = snapshot(m);
    EXPECT_VALID(after);
    EXPECT_EQ(after.sheets, snapshot(EditableMesh(make_grid(n, n, 4))).sheets + 2);
}
