// validate(): each invariant of a valid all-hex mesh, broken one at a time on a small grid.
#include "hexdual/validate.hpp"

#include "hexdual/hex_tables.hpp"
#include "meshes.hpp"

#include <limits>

#include <gtest/gtest.h>

using namespace hexdual;

namespace {
std::vector<Problem> problems_of(const HexMesh& m) {
    const Topology t(m);
    return validate(m, t);
}
testing::AssertionResult has(const std::vector<Problem>& ps, ProblemKind kind, Index element) {
    for (const auto& p : ps)
        if (p.kind == kind && p.element == element)
            return testing::AssertionSuccess();
    std::string all;
    for (const auto& p : ps)
        all += "\n  " + p.message;
    return testing::AssertionFailure()
           << "no " << to_string(kind) << " for element " << element << "; problems:" << all;
}
} // namespace

TEST(Validate, StructuredGridIsValid) {
    EXPECT_TRUE(problems_of(make_grid(3, 2, 2)).empty());
}

TEST(Validate, PerturbedGridIsStillValid) {
    HexMesh m = make_grid(4, 4, 4);
    test::perturb(m, 0.15);
    EXPECT_TRUE(problems_of(m).empty());
}

TEST(Validate, NodePushedThroughItsHexIsInverted) {
    HexMesh m = make_grid(1, 1, 1);
    m.points[6] = {0.2, 0.2, 0.2}; // the top far corner pulled past the centre
    const auto ps = problems_of(m);
    ASSERT_EQ(ps.size(), 1u);
    EXPECT_TRUE(has(ps, ProblemKind::inverted_hex, 0));
}

TEST(Validate, MirroredHexIsReportedAsSuchAndFixable) {
    HexMesh m = make_grid(2, 1, 1);
    const Hex h = m.hexes[1];
    for (int i = 0; i < 8; ++i)
        m.hexes[1][i] = h[hex::mirror[i]];
    EXPECT_TRUE(has(problems_of(m), ProblemKind::mirrored_hex, 1));
    EXPECT_EQ(fix_mirrored_hexes(m), std::vector<Index>{1});
    EXPECT_TRUE(problems_of(m).empty());
}

TEST(Validate, CoincidentNodesMakeADegenerateEdge) {
    HexMesh m = make_grid(2, 1, 1);
    m.points[2] = m.points[1]; // (2,0,0) moved onto (1,0,0): the edge 1-2 of hex 1 collapses
    const auto ps = problems_of(m);
    EXPECT_TRUE(has(ps, ProblemKind::degenerate_edge, 1));
}

TEST(Validate, ThirdHexOnOneFaceIsOverfull) {
    HexMesh m = make_grid(2, 1, 1);
    const Topology before(m);
    const Index shared = before.hex_quads(0)[1];
    // A third hex on the shared face x = 1, reaching out in +z (geometrically odd, but the
    // topology is what is checked).
    const Quad f = before.quad_nodes(shared);
    const Index base = m.num_points();
    for (Index v : f)
        m.points.push_back(m.points[v] + Vec3{0.5, 0, 2});
    m.add_hex({f[0], f[1], f[2], f[3], base, base + 1, base + 2, base + 3});
    const auto ps = problems_of(m);
    bool found = false;
    for (const auto& p : ps)
        found |= p.kind == ProblemKind::overfull_face;
    EXPECT_TRUE(found);
}

TEST(Validate, SameEightNodesTwiceIsADuplicate) {
    HexMesh m = make_grid(2, 1, 1);
    m.add_hex(m.hexes[0]);
    EXPECT_TRUE(has(problems_of(m), ProblemKind::duplicate_hex, 2));
}

TEST(Validate, NodeOfNoHexIsUnused) {
    HexMesh m = make_grid(1, 1, 1);
    m.points.push_back({5, 5, 5});
    const auto ps = problems_of(m);
    ASSERT_EQ(ps.size(), 1u);
    EXPECT_TRUE(has(ps, ProblemKind::unused_node, 8));
}

TEST(Validate, EveryProblemIsReportedNotJustTheFirst) {
    HexMesh m = make_grid(3, 1, 1);
    m.points.push_back({9, 9, 9});
    m.points.push_back({9, 9, 8});
    const auto ps = problems_of(m);
    EXPECT_TRUE(has(ps, ProblemKind::unused_node, 16));
    EXPECT_TRUE(has(ps, ProblemKind::unused_node, 17));
}

TEST(CheckIndices, NamesTheHexAndTheNode) {
    HexMesh m = make_grid(1, 1, 1);
    m.hexes[0][5] = 42;
    try {
        check_indices(m);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("hex 0 refers to node 42"), std::string::npos);
    }
}

TEST(CheckIndices, RejectsNonFiniteCoordinates) {
    HexMesh m = make_grid(1, 1, 1);
    m.points[3].y = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(check_indices(m), InputError);
    m.points[3].y = std::numeric_limits<double>::infinity();
    EXPECT_THROW(check_indices(m), InputError);
}

// drop_unused_nodes: what reading quadratic hexes on their corners leaves (io --linear, the
// plugin's Linear) is made a mesh of used nodes only, in their order, and valid.
TEST(DropUnusedNodes, KeepsTheUsedNodesInOrderAndRenumbersHexesAndQuads) {
    HexMesh m = make_grid(2, 1, 1); // 12 nodes
    const HexMesh want = m;
    // Unused nodes before, between and after the used ones: 0 is new, used ones shift by one.
    m.points.insert(m.points.begin(), Vec3{9, 9, 9});
    m.points.insert(m.points.begin() + 5, Vec3{8, 8, 8}); // (after the old node 3)
    m.points.push_back({7, 7, 7});
    for (Hex& h : m.hexes)
        for (Index& v : h)
            v = v + 1 + (v >= 4 ? 1 : 0);
    for (SurfaceQuad& q : m.surface_quads)
        for (Index& v : q.nodes)
            v = v + 1 + (v >= 4 ? 1 : 0);
    const std::size_t quads = m.surface_quads.size();
    m.surface_quads.push_back({{0, 5, 14, 1}, 9}); // on dropped nodes
    const Dropped d = drop_unused_nodes(m);
    EXPECT_EQ(d.nodes, 3);
    EXPECT_EQ(d.surface_quads, 1u);
    ASSERT_EQ(m.num_points(), want.num_points());
    for (Index v = 0; v < want.num_points(); ++v)
        EXPECT_EQ(m.points[v].x, want.points[v].x) << v;
    for (Index h = 0; h < want.num_hexes(); ++h)
        EXPECT_EQ(m.hexes[h], want.hexes[h]) << h;
    ASSERT_EQ(m.surface_quads.size(), quads);
    for (std::size_t q = 0; q < quads; ++q)
        EXPECT_EQ(m.surface_quads[q].nodes, want.surface_quads[q].nodes) << q;
    EXPECT_TRUE(problems_of(m).empty());
}
