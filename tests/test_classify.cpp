// classify(): geometric associativity of every node, from file tags or from a feature angle.
#include "hexdual/classify.hpp"

#include "meshes.hpp"

#include <gtest/gtest.h>

using namespace hexdual;

namespace {
Index node_id(Index nx, Index ny, Index i, Index j, Index k) {
    return i + (nx + 1) * (j + (ny + 1) * k);
}
} // namespace

class BoxClassification : public ::testing::TestWithParam<bool> {};

// With the file's six tags or from the 30 degree feature angle alone, a box has 6 surfaces,
// 12 curves and 8 vertices, and each node is owned by the entity its position says.
TEST_P(BoxClassification, SixSurfacesTwelveCurvesEightVertices) {
    HexMesh m = make_grid(3, 4, 2);
    if (!GetParam())
        m.surface_quads.clear();
    const Topology t(m);
    const Classification c = classify(m, t);
    EXPECT_EQ(c.surface_ids.size(), 6u);
    EXPECT_EQ(c.curves.size(), 12u);
    EXPECT_EQ(c.vertex_node.size(), 8u);
    EXPECT_EQ(c.node[node_id(3, 4, 0, 0, 0)].dim, Dim::vertex);
    EXPECT_EQ(c.node[node_id(3, 4, 1, 0, 0)].dim, Dim::curve);
    EXPECT_EQ(c.node[node_id(3, 4, 1, 1, 0)].dim, Dim::surface);
    EXPECT_EQ(c.node[node_id(3, 4, 1, 1, 1)].dim, Dim::volume);
    for (const auto& curve : c.curves)
        EXPECT_NE(curve.surfaces[0], curve.surfaces[1]);
    Index boundary = 0;
    for (auto s : c.quad_surface)
        boundary += s >= 0;
    EXPECT_EQ(boundary, 2 * (3 * 4 + 4 * 2 + 3 * 2));
}

INSTANTIATE_TEST_SUITE_P(TaggedOrNot, BoxClassification, ::testing::Bool());

TEST(Classify, FileTagsKeepTheirIdsAndNames) {
    const HexMesh m = make_grid(2, 2, 2);
    const Topology t(m);
    const Classification c = classify(m, t);
    EXPECT_EQ(c.surface_ids, (std::vector<std::int32_t>{1, 2, 3, 4, 5, 6}));
    EXPECT_EQ(c.surface_names.at(5), "zmin");
    EXPECT_EQ(c.node[node_id(2, 2, 1, 1, 0)], (Entity{Dim::surface, 5}));
}

TEST(Classify, ContainmentFollowsTheGeometry) {
    const HexMesh m = make_grid(2, 2, 2);
    const Topology t(m);
    const Classification c = classify(m, t);
    const Entity corner = c.node[node_id(2, 2, 0, 0, 0)];
    const Entity edge_x = c.node[node_id(2, 2, 1, 0, 0)]; // on the curve y=0, z=0
    const Entity zmin = c.node[node_id(2, 2, 1, 1, 0)];
    const Entity xmax = c.node[node_id(2, 2, 2, 1, 1)];
    const Entity inside = c.node[node_id(2, 2, 1, 1, 1)];
    EXPECT_TRUE(c.contains(inside, corner));
    EXPECT_TRUE(c.contains(zmin, edge_x));
    EXPECT_TRUE(c.contains(edge_x, corner));
    EXPECT_TRUE(c.contains(zmin, corner));
    EXPECT_FALSE(c.contains(xmax, edge_x)); // x=2 does not hold the curve at x in (0,2), y=z=0
    EXPECT_FALSE(c.compatible(zmin, xmax)); // two surfaces: neither contains the other
    const Entity far_corner = c.node[node_id(2, 2, 2, 2, 2)];
    EXPECT_FALSE(c.compatible(corner, far_corner));
    EXPECT_FALSE(c.contains(edge_x, far_corner));
}

TEST(Classify, GentleBendStaysOneSurfaceSharpBendMakesTwo) {
    // Bend the top face of a 4x1x1 strip along x at its middle by `angle` degrees.
    auto top_surfaces = [](double angle) {
        HexMesh m = make_grid(4, 1, 1);
        m.surface_quads.clear();
        const double slope = std::tan(angle * std::numbers::pi / 180);
        for (auto& p : m.points)
            if (p.x > 2)
                p.z += (p.x - 2) * slope;
        const Topology t(m);
        return classify(m, t).surface_ids.size();
    };
    EXPECT_EQ(top_surfaces(10), 6u);
    EXPECT_EQ(top_surfaces(45), 8u); // top and bottom each split in two
}
