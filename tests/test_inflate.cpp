// Sheet inflation (paper Section 3, Figures 9 and 10), on grids one hex thick in z: every quad
// set below is a set of vertical faces, drawn as segments in the xy-plane, so its boundary lies on
// the top and bottom surfaces (and the sides where a segment reaches them).
#include "hexdual/ops/extract.hpp"
#include "hexdual/ops/inflate.hpp"

#include "ops_support.hpp"

using namespace hexdual;
using namespace hexdual::testing;

namespace {

ops::InflateOptions nme(ops::NmeOption o) {
    ops::InflateOptions opt;
    opt.all = o;
    return opt;
}

struct Inflated {
    Snapshot before, after, restored;
    EditResult result;
    Sheet sheet;
};

Inflated inflate_and_extract(Index n, const std::vector<Quad>& quads,
                             const ops::InflateOptions& opt) {
    Inflated out;
    EditableMesh m(make_grid(n, n, 1));
    out.before = snapshot(m);
    out.result = ops::inflate_sheet(m, quads, opt);
    EXPECT_TRUE(out.result) << out.result.refusal->reason;
    if (!out.result)
        return out;
    out.after = snapshot(m);
    EXPECT_EQ(nodes_off_their_entity(m, {double(n), double(n), 1}), 0);
    out.sheet = sheet_after(out.after, out.result.sheet_edge);
    const auto x = ops::extract_sheet(m, out.result.sheet_edge[0], out.result.sheet_edge[1]);
    EXPECT_TRUE(x) << x.refusal->reason;
    out.restored = snapshot(m);
    return out;
}

// The box keeps its volume, and extracting the new sheet gives back the very hexes of before.
void expect_volume_kept_and_extraction_restores(const Inflated& r) {
    EXPECT_NEAR(r.after.volume, r.before.volume, 1e-9);
    EXPECT_VALID(r.restored);
    EXPECT_EQ(hex_set(r.restored.mesh), hex_set(r.before.mesh));
}

} // namespace

TEST(Inflate, AFullInteriorLayerOfNxNyQuadsGivesNxNyHexesAndOneSheet) {
    const Index nx = 3, ny = 4, nz = 3;
    EditableMesh m(make_grid(nx, ny, nz));
    const auto before = snapshot(m);
    std::vector<Quad> layer;
    for (Index j = 0; j < ny; ++j)
        for (Index i = 0; i < nx; ++i)
            layer.push_back({grid_node(nx, ny, i, j, 1), grid_node(nx, ny, i + 1, j, 1),
                             grid_node(nx, ny, i + 1, j + 1, 1), grid_node(nx, ny, i, j + 1, 1)});
    const auto r = ops::inflate_sheet(m, layer);
    ASSERT_TRUE(r) << r.refusal->reason;
    const auto after = snapshot(m);
    EXPECT_VALID(after);
    EXPECT_EQ(after.hexes, before.hexes + nx * ny);
    EXPECT_EQ(after.sheets, before.sheets + 1);
    EXPECT_EQ(after.nodes, before.nodes + (nx + 1) * (ny + 1));
    EXPECT_NEAR(after.volume, before.volume, 1e-9);
    const auto x = ops::extract_sheet(m, r.sheet_edge[0], r.sheet_edge[1]);
    ASSERT_TRUE(x) << x.refusal->reason;
    const auto restored = snapshot(m);
    EXPECT_VALID(restored);
    EXPECT_EQ(hex_set(restored.mesh), hex_set(before.mesh));
}

TEST(Inflate, Figure9FindsOne4NMEset) {
    const auto sets = ops::find_nme_sets(figure9(6));
    ASSERT_EQ(sets.size(), 1u);
    EXPECT_EQ(sets[0].quads_per_edge, 4);
    EXPECT_EQ(sets[0].edges.size(), 1u);
}

TEST(Inflate, Figure9cThe4NMEsetInflatesAsASelfIntersectingSheet) {
    const Index n = 6;
    const auto quads = figure9(n);
    const auto r = inflate_and_extract(n, quads, nme(ops::NmeOption::self_intersect));
    EXPECT_VALID(r.after);
    // One hex per quad and one where the sheet crosses itself.
    EXPECT_EQ(r.after.hexes, r.before.hexes + static_cast<Index>(quads.size()) + 1);
    EXPECT_EQ(r.after.sheets, r.before.sheets + 1);
    EXPECT_TRUE(r.sheet.self_intersecting);
    EXPECT_FALSE(r.sheet.self_touching);
    EXPECT_EQ(static_cast<Index>(r.sheet.hexes.size()), static_cast<Index>(quads.size()) + 1);
    expect_volume_kept_and_extraction_restores(r);
}

TEST(Inflate, Figure9dThe4NMEsetInflatesAsASelfTouchingSheet) {
    const Index n = 6;
    const auto quads = figure9(n);
    const auto r = inflate_and_extract(n, quads, nme(ops::NmeOption::self_touch));
    EXPECT_VALID(r.after);
    EXPECT_EQ(r.after.hexes, r.before.hexes + static_cast<Index>(quads.size()));
    EXPECT_EQ(r.after.sheets, r.before.sheets + 1);
    EXPECT_FALSE(r.sheet.self_intersecting);
    EXPECT_TRUE(r.sheet.self_touching);
    expect_volume_kept_and_extraction_restores(r);
}

TEST(Inflate, Figure10FindsTwo3NMEsets) {
    const auto sets = ops::find_nme_sets(figure10(8));
    ASSERT_EQ(sets.size(), 2u);
    EXPECT_EQ(sets[0].quads_per_edge, 3);
    EXPECT_EQ(sets[1].quads_per_edge, 3);
}

TEST(Inflate, Figure10cThe3NMEsetsInflateAsASelfTouchingSheetWithTheBarDoubled) {
    const Index n = 8;
    const auto quads = figure10(n);
    const auto r = inflate_and_extract(n, quads, nme(ops::NmeOption::self_touch));
    EXPECT_VALID(r.after);
    // The two bar quads between the 3NMEsets are doubled: two hexes each.
    EXPECT_EQ(r.after.hexes, r.before.hexes + static_cast<Index>(quads.size()) + 2);
    EXPECT_EQ(r.after.sheets, r.before.sheets + 1);
    EXPECT_FALSE(r.sheet.self_intersecting);
    EXPECT_TRUE(r.sheet.self_touching);
    expect_volume_kept_and_extraction_restores(r);
}

TEST(Inflate, Figure10dThe3NMEsetsInflateSelfTouchingAndSelfIntersecting) {
    const Index n = 8;
    const auto quads = figure10(n);
    const auto r = inflate_and_extract(n, quads, nme(ops::NmeOption::both));
    EXPECT_VALID(r.after);
    // As 10c, plus one crossing hex on each 3NMEset.
    EXPECT_EQ(r.after.hexes, r.before.hexes + static_cast<Index>(quads.size()) + 2 + 2);
    EXPECT_EQ(r.after.sheets, r.before.sheets + 1);
    EXPECT_TRUE(r.sheet.self_intersecting);
    EXPECT_TRUE(r.sheet.self_touching);
    expect_volume_kept_and_extraction_restores(r);
}

TEST(Inflate, A3NMEsetPairedWithTheBoundaryDoublesTheStripToTheBoundary) {
    // A loop with a stem to the boundary: the stem is doubled, the sheet is one balloon.
    const Index n = 6;
    std::vector<Quad> quads;
    add_path(quads, n, {{2, 2}, {4, 2}, {4, 4}, {2, 4}, {2, 2}});
    add_path(quads, n, {{3, 2}, {3, 0}});
    const auto r = inflate_and_extract(n, quads, {});
    EXPECT_VALID(r.after);
    EXPECT_EQ(r.after.hexes, r.before.hexes + static_cast<Index>(quads.size()) + 2);
    EXPECT_TRUE(r.sheet.self_touching);
    EXPECT_FALSE(r.sheet.self_intersecting);
    EXPECT_EQ(hex_set(r.restored.mesh), hex_set(r.before.mesh));
}

TEST(Inflate, ATWhoseArmsReachTheBoundaryInflatesButAStubInsideTheMeshIsRefused) {
    // A T whose three arms reach the boundary: its 3NMEset pairs with the boundary. A T whose
    // stem stops inside the mesh has a set boundary inside the mesh: refused.
    const Index n = 4;
    EditableMesh m(make_grid(n, n, 1));
    std::vector<Quad> t;
    add_path(t, n, {{0, 2}, {4, 2}});
    add_path(t, n, {{2, 2}, {2, 0}});
    EXPECT_FALSE(ops::check_inflate(m, t));
    auto r_t = ops::inflate_sheet(m, t);
    ASSERT_TRUE(r_t) << r_t.refusal->reason;
    const auto s_t = snapshot(m);
    EXPECT_VALID(s_t);
    EXPECT_EQ(s_t.hexes, n * n + static_cast<Index>(t.size()) + 2); // one arm doubled
    // A T has four ends on the boundary (its doubled arm counts twice), so it inflates into two
    // sheets that touch each other along the doubled arm; neither touches itself.
    EXPECT_EQ(s_t.sheets, 2 * n + 1 + 2);
    const Sheet st = sheet_after(s_t, r_t.sheet_edge);
    EXPECT_EQ(st.hexes.size(), 4u);
    EXPECT_FALSE(st.self_touching);
    std::vector<Quad> stub;
    add_path(stub, n, {{0, 2}, {4, 2}});
    add_path(stub, n, {{2, 2}, {2, 1}});
    EditableMesh m2(make_grid(n, n, 1));
    const auto r = ops::check_inflate(m2, stub);
    ASSERT_TRUE(r);
    EXPECT_NE(r->reason.find("inside of the mesh"), std::string::npos) << r->reason;
}

TEST(Inflate, BoundaryQuadsCannotBeInflated) {
    EditableMesh m(make_grid(2, 2, 1));
    const auto r = ops::check_inflate(m, {{0, 1, 4, 3}});
    ASSERT_TRUE(r);
    EXPECT_NE(r->reason.find("on the mesh boundary"), std::string::npos) << r->reason;
}

TEST(Inflate, TheWrongOptionForAnNMEsetKindIsRefused) {
    EditableMesh m(make_grid(6, 6, 1));
    EXPECT_TRUE(ops::check_inflate(m, figure9(6), nme(ops::NmeOption::both)));
    EditableMesh m10(make_grid(8, 8, 1));
    EXPECT_TRUE(ops::check_inflate(m10, figure10(8), nme(ops::NmeOption::self_intersect)));
}
