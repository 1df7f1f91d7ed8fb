// The local numbering every other file relies on, checked on the unit cube.
#include "hexdual/hex_tables.hpp"
#include "hexdual/mesh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

using namespace hexdual;

namespace {
const std::array<Vec3, 8> cube = {
    {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}};
const Vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
} // namespace

TEST(HexTables, EdgesOfAClassAreParallelToTheirAxisAndDisjoint) {
    for (int e = 0; e < 12; ++e) {
        const Vec3 d = cube[hex::edges[e][1]] - cube[hex::edges[e][0]];
        EXPECT_EQ(d, axes[hex::edge_class(e)]) << "edge " << e;
    }
    for (int c = 0; c < 3; ++c) {
        std::set<int> nodes;
        for (int i = 4 * c; i < 4 * c + 4; ++i)
            nodes.insert({hex::edges[i][0], hex::edges[i][1]});
        EXPECT_EQ(nodes.size(), 8u) << "the four edges of class " << c << " share a node";
    }
}

TEST(HexTables, FacesPointOutwardAndOppositeFacesAreDisjoint) {
    const Vec3 centre{0.5, 0.5, 0.5};
    for (int f = 0; f < 6; ++f) {
        const auto& q = hex::faces[f];
        const Vec3 n = cross(cube[q[1]] - cube[q[0]], cube[q[2]] - cube[q[1]]);
        EXPECT_GT(dot(n, cube[q[0]] - centre), 0) << "face " << f << " points inward";
        EXPECT_EQ(std::abs(dot(n, axes[hex::face_axis(f)])), 1.0) << "face " << f;
        std::set<int> both(q.begin(), q.end());
        both.insert(hex::faces[hex::opposite_face(f)].begin(),
                    hex::faces[hex::opposite_face(f)].end());
        EXPECT_EQ(both.size(), 8u);
    }
}

TEST(HexTables, FaceEdgesJoinConsecutiveFaceCornersAndAreNotOfTheFaceAxis) {
    for (int f = 0; f < 6; ++f)
        for (int i = 0; i < 4; ++i) {
            const auto e = hex::edges[hex::face_edges[f][i]];
            const std::set<int> ends{e[0], e[1]};
            EXPECT_EQ(ends, (std::set<int>{hex::faces[f][i], hex::faces[f][(i + 1) % 4]}));
            EXPECT_NE(hex::edge_class(hex::face_edges[f][i]), hex::face_axis(f));
        }
}

TEST(HexTables, CornerFramesAreRightHandedUnitFramesOfTheCube) {
    for (int k = 0; k < 8; ++k) {
        const auto& f = hex::corner_frames[k];
        EXPECT_EQ(determinant(cube[f[0]] - cube[k], cube[f[1]] - cube[k], cube[f[2]] - cube[k]),
                  1.0)
            << "corner " << k;
    }
}

TEST(HexTables, MirrorReversesOrientation) {
    std::array<Vec3, 8> m;
    for (int i = 0; i < 8; ++i)
        m[i] = cube[hex::mirror[i]];
    for (int k = 0; k < 8; ++k) {
        const auto& f = hex::corner_frames[k];
        EXPECT_EQ(determinant(m[f[0]] - m[k], m[f[1]] - m[k], m[f[2]] - m[k]), -1.0);
    }
}
