// Constrained smoothing: surface nodes stay on their original surface, curve nodes on their
// curve, vertices fixed, and no accepted move lowers the region's minimum scaled Jacobian.
#include "hexdual/smooth.hpp"

#include "meshes.hpp"
#include "ops_support.hpp"

#include <cmath>

using namespace hexdual;
using namespace hexdual::testing;

TEST(Smooth, APerturbedGridGetsBetterAndKeepsItsBoundaryExactly) {
    const Index n = 4;
    HexMesh g = make_grid(n, n, n);
    const HexMesh original = g;
    // Move interior nodes only, so the boundary stays the box.
    unsigned seed = 3;
    auto rnd = [&] {
        seed = seed * 1103515245u + 12345u;
        return (double((seed >> 8) & 0xffff) / 65535.0 - 0.5) * 0.5;
    };
    for (Index k = 1; k < n; ++k)
        for (Index j = 1; j < n; ++j)
            for (Index i = 1; i < n; ++i) {
                auto& p = g.points[grid_node(n, n, i, j, k)];
                p = p + Vec3{rnd(), rnd(), rnd()};
            }
    EditableMesh m(g);
    const auto rep = smooth_all(m);
    EXPECT_GT(rep.min_after, rep.min_before);
    EXPECT_GT(rep.moves, 0);
    const auto s = snapshot(m);
    EXPECT_VALID(s);
    EXPECT_NEAR(s.volume, 64.0, 1e-9);
    for (Index v = 0; v < m.num_nodes(); ++v) {
        const Entity e = m.entity(v);
        const Vec3 p = m.point(v), o = original.points[v];
        if (e.dim == Dim::vertex) {
            EXPECT_EQ(p, o);
        }
        // Every boundary node keeps the coordinates that put it on its faces of the box.
        if (e.dim != Dim::volume) {
            int on_faces = 0;
            for (double c : {p.x, p.y, p.z})
                on_faces += (std::abs(c) < 1e-12 || std::abs(c - n) < 1e-12);
            EXPECT_EQ(on_faces, 3 - static_cast<int>(e.dim)) << "node " << v;
        }
    }
}

TEST(Smooth, AnInvertedHexIsUntangled) {
    const Index n = 3;
    HexMesh g = make_grid(n, n, n);
    // Push one interior node through the opposite face of its hexes.
    g.points[grid_node(n, n, 1, 1, 1)] = {2.3, 2.2, 2.4};
    EditableMesh m(g);
    const auto rep = smooth_all(m);
    EXPECT_GT(rep.inverted_before, 0);
    EXPECT_EQ(rep.inverted_after, 0);
    EXPECT_VALID(snapshot(m));
}

TEST(Smooth, NoAcceptedMoveLowersTheMinimum) {
    // A twisted ring: curved, with poor hexes; smoothing must not make its worst hex worse.
    EditableMesh m(test::make_twisted_ring(3, 1, 16));
    const auto rep = smooth_all(m, SmoothOptions{2});
    EXPECT_GE(rep.min_after, rep.min_before);
}
