// Topology: unique edges and quads with their incidences, on structured grids whose counts are
// known in closed form.
#include "hexdual/topology.hpp"

#include "hexdual/hex_tables.hpp"
#include "meshes.hpp"

#include <gtest/gtest.h>

#include <algorithm>

using namespace hexdual;

namespace {
struct GridCounts {
    Index edges, quads, boundary_quads;
};
GridCounts grid_counts(Index nx, Index ny, Index nz) {
    return {nx * (ny + 1) * (nz + 1) + (nx + 1) * ny * (nz + 1) + (nx + 1) * (ny + 1) * nz,
            (nx + 1) * ny * nz + nx * (ny + 1) * nz + nx * ny * (nz + 1),
            2 * (nx * ny + ny * nz + nx * nz)};
}
} // namespace

class GridTopology : public ::testing::TestWithParam<std::array<Index, 3>> {};

TEST_P(GridTopology, CountsMatchTheClosedForm) {
    const auto [nx, ny, nz] = GetParam();
    const HexMesh m = make_grid(nx, ny, nz);
    const Topology t(m);
    const auto want = grid_counts(nx, ny, nz);
    EXPECT_EQ(t.num_edges(), want.edges);
    EXPECT_EQ(t.num_quads(), want.quads);
    EXPECT_EQ(static_cast<Index>(t.boundary_quads().size()), want.boundary_quads);
    EXPECT_TRUE(t.overfull_quads().empty());
}

INSTANTIATE_TEST_SUITE_P(Sizes, GridTopology,
                         ::testing::Values(std::array<Index, 3>{1, 1, 1},
                                           std::array<Index, 3>{3, 2, 1},
                                           std::array<Index, 3>{4, 5, 6}));

TEST(Topology, IncidencesAreMutuallyConsistent) {
    const HexMesh m = make_grid(3, 3, 3);
    const Topology t(m);
    for (Index h = 0; h < t.num_hexes(); ++h) {
        for (int i = 0; i < 12; ++i) {
            const Index e = t.hex_edges(h)[i];
            const auto range = t.edge_hexes(e);
            EXPECT_NE(std::find(range.begin(), range.end(), HexSlot{h, i}), range.end());
            auto en = t.edge_nodes(e);
            std::array<Index, 2> want{m.hexes[h][hex::edges[i][0]], m.hexes[h][hex::edges[i][1]]};
            std::sort(want.begin(), want.end());
            EXPECT_EQ(en, want);
        }
        for (int f = 0; f < 6; ++f) {
            const Index q = t.hex_quads(h)[f];
            const auto qh = t.quad_hexes(q);
            EXPECT_TRUE(qh[0] == (HexSlot{h, f}) || qh[1] == (HexSlot{h, f}));
        }
        for (int c = 0; c < 8; ++c) {
            const auto range = t.node_hexes(m.hexes[h][c]);
            EXPECT_NE(std::find(range.begin(), range.end(), HexSlot{h, c}), range.end());
        }
    }
}

TEST(Topology, InteriorEdgeHasFourHexesAndInteriorNodeEight) {
    const HexMesh m = make_grid(2, 2, 2);
    const Topology t(m);
    const Index centre = 1 + 3 * (1 + 3 * 1);
    EXPECT_EQ(t.node_hexes(centre).size(), 8u);
    const Index e = t.find_edge(centre, centre + 1);
    ASSERT_GE(e, 0);
    EXPECT_EQ(t.edge_hexes(e).size(), 4u);
    EXPECT_EQ(t.find_edge(0, centre), -1);
}

TEST(Topology, BoundaryQuadsAreOrientedOutward) {
    const HexMesh m = make_grid(2, 3, 2);
    const Topology t(m);
    const Vec3 centre{1, 1.5, 1};
    for (Index q : t.boundary_quads()) {
        const Quad n = t.quad_nodes(q);
        const Vec3 normal = cross(m.points[n[1]] - m.points[n[0]], m.points[n[2]] - m.points[n[1]]);
        EXPECT_GT(dot(normal, m.points[n[0]] - centre), 0) << "quad " << q;
    }
}

TEST(Topology, FindQuadIgnoresNodeOrder) {
    const HexMesh m = make_grid(2, 1, 1);
    const Topology t(m);
    const Index q = t.hex_quads(0)[1]; // the face shared by the two hexes
    Quad n = t.quad_nodes(q);
    std::reverse(n.begin(), n.end());
    EXPECT_EQ(t.find_quad(n), q);
    EXPECT_FALSE(t.is_boundary_quad(q));
    EXPECT_EQ(t.find_quad({0, 1, 2, 4}), -1);
}

TEST(Topology, RejectsNodeIndexOutOfRange) {
    HexMesh m = make_grid(1, 1, 1);
    m.hexes[0][3] = 99;
    EXPECT_THROW(Topology{m}, InputError);
}

TEST(Topology, MeshPlusTopologyStaysUnder400BytesPerHex) {
    const HexMesh m = make_grid(30, 30, 30);
    const Topology t(m);
    const std::size_t mesh_bytes = m.points.capacity() * sizeof(Vec3) +
                                   m.hexes.capacity() * sizeof(Hex) +
                                   m.block.capacity() * sizeof(std::int32_t);
    EXPECT_LT(static_cast<double>(mesh_bytes + t.memory_bytes()) / m.num_hexes(), 400.0);
}
