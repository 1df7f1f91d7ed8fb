// Constrained smoothing: surface nodes stay on their original surface, curve nodes on their
// curve, vertices fixed, and no accepted move lowers the region's minimum scaled Jacobian.
#include "hexdual/ops/pillow.hpp"
#include "hexdual/smooth.hpp"

#include "meshes.hpp"
#include "ops_support.hpp"

#include <cmath>

using namespace hexdual;
using namespace hexdual::testing;

namespace {
// An n^3 grid whose interior nodes are moved at random by up to a quarter of an edge.
HexMesh perturbed_grid(Index n, unsigned seed) {
    HexMesh g = make_grid(n, n, n);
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
    return g;
}
} // namespace

TEST(Smooth, APerturbedGridGetsBetterAndKeepsItsBoundaryExactly) {
    const Index n = 4;
    const HexMesh original = make_grid(n, n, n);
    // Interior nodes only are moved, so the boundary stays the box.
    const HexMesh g = perturbed_grid(n, 3);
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

TEST(Smooth, StopsOnceTheWorstHexHasSettled) {
    // A perturbed grid keeps accepting small Laplacian moves long after its worst hex has
    // stopped improving; with patience, smoothing stops there, and what it did until then is
    // exactly what the same number of rounds does without patience.
    const HexMesh g = perturbed_grid(6, 11);
    EditableMesh patient(g), plain(g), endless(g);
    SmoothOptions p;
    p.iterations = 60;
    p.patience = 2;
    const auto rp = smooth_all(patient, p);
    EXPECT_LT(rp.rounds, 60);
    SmoothOptions same;
    same.iterations = rp.rounds;
    same.patience = 0;
    const auto rs = smooth_all(plain, same);
    EXPECT_EQ(rs.rounds, rp.rounds);
    EXPECT_EQ(rs.moves, rp.moves);
    EXPECT_EQ(rs.min_after, rp.min_after);
    SmoothOptions all = p;
    all.patience = 0;
    const auto ra = smooth_all(endless, all);
    EXPECT_GT(ra.rounds, rp.rounds);
    EXPECT_GT(ra.moves, rp.moves);
    // The rounds it saved would have raised the worst hex by less than 1e-4 each.
    EXPECT_LT(ra.min_after, rp.min_after + 1e-4 * (ra.rounds - rp.rounds));
    EXPECT_VALID(snapshot(patient));
}

TEST(Smooth, FocusOptimisesOnlyNearTheWorstHexes) {
    // The optimisation pass moves only nodes whose worst hex is within `focus` of the region's
    // minimum; with a focus of 2 (scaled Jacobians lie in [-1, 1]) every node is offered. Both
    // raise the minimum; the focused run does so with fewer moves.
    const HexMesh g = perturbed_grid(6, 11);
    EditableMesh focused(g), everywhere(g);
    SmoothOptions f;
    f.iterations = 6;
    f.patience = 0;
    SmoothOptions all = f;
    all.focus = 2;
    const auto rf = smooth_all(focused, f);
    const auto ra = smooth_all(everywhere, all);
    EXPECT_GT(rf.min_after, rf.min_before);
    EXPECT_GT(ra.min_after, ra.min_before);
    EXPECT_LT(rf.moves, ra.moves);
    EXPECT_VALID(snapshot(focused));
}

namespace {
std::vector<Index> every_node(const EditableMesh& m) {
    std::vector<Index> all(static_cast<std::size_t>(m.num_nodes()));
    for (Index v = 0; v < m.num_nodes(); ++v)
        all[v] = v;
    return all;
}
} // namespace

TEST(Smooth, TheTwoHalvesOfASplitShareNoHex) {
    const EditableMesh m(perturbed_grid(20, 5));
    const auto split = detail::smoothing_split(m, every_node(m));
    // Every node but the grid's eight corners (geometric vertices) is in exactly one list.
    std::vector<int> in(static_cast<std::size_t>(m.num_nodes()), -1);
    std::size_t listed = 0;
    for (int part = 0; part < 3; ++part)
        for (Index v : part < 2 ? split.half[part] : split.seam) {
            EXPECT_EQ(in[v], -1) << "node " << v << " is listed twice";
            in[v] = part;
            ++listed;
        }
    EXPECT_EQ(listed, static_cast<std::size_t>(m.num_nodes()) - 8);
    for (Index h = 0; h < m.num_hex_slots(); ++h) {
        bool has[2] = {false, false};
        for (Index v : m.hex(h))
            if (in[v] == 0 || in[v] == 1)
                has[in[v]] = true;
        EXPECT_FALSE(has[0] && has[1]) << "hex " << h << " has nodes of both halves";
    }
    // Halves of about half each (21^3 nodes); the seam is the thin slab between them.
    EXPECT_GT(split.half[0].size(), 3500u);
    EXPECT_GT(split.half[1].size(), 3500u);
    EXPECT_LT(split.seam.size(), split.half[0].size() / 2);
}

TEST(Smooth, OnTwoThreadsItSmoothsAsOneThreadWouldWithTheSeamLast) {
    const HexMesh g = perturbed_grid(10, 7);
    EditableMesh two(g), one(g);
    const auto all = every_node(two);
    const auto split = detail::smoothing_split(two, all);
    SmoothOptions split_options;
    split_options.threads = 2;
    split_options.split_from = 1;
    const auto r2 = smooth(two, all, split_options);
    std::vector<Index> order = split.half[0];
    order.insert(order.end(), split.half[1].begin(), split.half[1].end());
    order.insert(order.end(), split.seam.begin(), split.seam.end());
    const auto r1 = smooth(one, order);
    EXPECT_GT(r2.moves, 100);
    EXPECT_EQ(r2.moves, r1.moves);
    EXPECT_EQ(r2.min_after, r1.min_after);
    Index differ = 0;
    for (Index v = 0; v < two.num_nodes(); ++v)
        differ += two.point(v) == one.point(v) ? 0 : 1;
    EXPECT_EQ(differ, 0);
    EXPECT_VALID(snapshot(two));
}

TEST(Smooth, InsideAnEditItRunsOnOneThreadInTheOrderGiven) {
    // Every move of an edit is journalled in order, so an edit is never split.
    const HexMesh g = perturbed_grid(10, 9);
    EditableMesh two(g), one(g);
    const auto all = every_node(two);
    SmoothOptions split_options;
    split_options.threads = 2;
    split_options.split_from = 1;
    two.begin_edit();
    const auto r2 = smooth(two, all, split_options);
    const auto r1 = smooth(one, all);
    EXPECT_GT(r2.moves, 100);
    EXPECT_EQ(r2.moves, r1.moves);
    for (Index v = 0; v < two.num_nodes(); ++v)
        ASSERT_EQ(two.point(v), one.point(v)) << "node " << v;
    two.rollback();
    for (Index v = 0; v < two.num_nodes(); ++v)
        ASSERT_EQ(two.point(v), g.points[v]) << "node " << v;
}

namespace {
// An n x n x nz grid whose top face's inner nodes (i, j) were moved by shift(i, j) (as a
// match's snap moves an interface), and the nodes of the layers under it but the bottom one.
struct Sheared {
    EditableMesh mesh;
    std::unordered_map<Index, Vec3> disp;
    std::vector<Index> below;
};
template <class Shift>
Sheared sheared(Index n, Index nz, Shift shift) {
    Sheared s{EditableMesh(make_grid(n, n, nz)), {}, {}};
    for (Index j = 1; j < n; ++j)
        for (Index i = 1; i < n; ++i) {
            const Index v = grid_node(n, n, i, j, nz);
            const Vec3 d = shift(i, j);
            s.mesh.move_node(v, s.mesh.point(v) + d);
            s.disp[v] = d;
        }
    for (Index k = 1; k < nz; ++k)
        for (Index j = 0; j <= n; ++j)
            for (Index i = 0; i <= n; ++i)
                s.below.push_back(grid_node(n, n, i, j, k));
    return s;
}
// The smallest scaled Jacobian of the mesh's hexes, measured afresh.
double worst_hex(const EditableMesh& m) {
    double mn = 2;
    for (Index h = 0; h < m.num_hex_slots(); ++h)
        if (m.alive(h))
            mn = std::min(mn, *scaled_jacobian(m.corners(h)));
    return mn;
}
// A 4x4x4 grid, its top face's inner nodes all moved by `shift`.
Sheared sheared(Vec3 shift) {
    return sheared(4, 4, [shift](Index, Index) { return shift; });
}
} // namespace

TEST(Smooth, TheCarryTakesTheInterfaceMoveDownTheLayersFadingWithDepth) {
    Sheared s = sheared({0.3, 0, 0});
    const Sheared untouched = sheared({0.3, 0, 0});
    SmoothOptions o;
    o.iterations = 0; // the carry alone
    o.carry = &s.disp;
    const SmoothReport r = smooth(s.mesh, s.below, o);
    // Under the middle of the moved face: every layer follows in x, less the deeper it is.
    double last = 0.3;
    for (Index k = 3; k >= 1; --k) {
        const Index v = grid_node(4, 4, 2, 2, k);
        const Vec3 d = s.mesh.point(v) - untouched.mesh.point(v);
        EXPECT_GT(d.x, 0) << "layer " << k;
        EXPECT_LT(d.x, last) << "layer " << k;
        EXPECT_NEAR(d.y, 0, 1e-12);
        EXPECT_NEAR(d.z, 0, 1e-12);
        last = d.x;
    }
    // Side-face nodes slide along their face; the bottom layer and the corners stay.
    for (Index i = 0; i <= 4; ++i) {
        EXPECT_EQ(s.mesh.point(grid_node(4, 4, i, 0, 0)),
                  untouched.mesh.point(grid_node(4, 4, i, 0, 0)));
        EXPECT_NEAR(s.mesh.point(grid_node(4, 4, i, 0, 2)).y, 0, 1e-12);
    }
    const Vec3 corner = s.mesh.point(grid_node(4, 4, 0, 0, 2));
    EXPECT_NEAR(corner.x, 0, 1e-12);
    EXPECT_NEAR(corner.y, 0, 1e-12);
    // The sheared hexes under the face are better for it.
    EXPECT_GT(r.min_before, 0); // (measured after the carry)
    SmoothOptions plain = o;
    plain.carry = nullptr;
    Sheared t = sheared({0.3, 0, 0});
    EXPECT_GT(r.min_before, smooth(t.mesh, t.below, plain).min_before);
}

TEST(Smooth, ACarryThatWouldFoldAThinLayerSpreadsByDistanceInstead) {
    // A thin layer (0.005 of an edge, as a sheet diced into several can be) a layer under the
    // face, whose inner nodes moved by half an edge. Spread by edges, the displacement steps
    // across the thin layer as across any other, which folds it (a scaled Jacobian below 0.1):
    // that carry is not kept. Spread by distance, both sides of the thin layer move nearly
    // alike, and the carry is kept.
    auto thin = [] {
        Sheared s = sheared({0.5, 0, 0});
        for (Index j = 0; j <= 4; ++j)
            for (Index i = 0; i <= 4; ++i) {
                const Index v = grid_node(4, 4, i, j, 2);
                s.mesh.move_node(v, s.mesh.point(v) + Vec3{0, 0, 0.995});
            }
        return s;
    };
    Sheared s = thin();
    const Sheared untouched = thin();
    SmoothOptions o;
    o.iterations = 0;
    o.carry = &s.disp;
    const SmoothReport r = smooth(s.mesh, s.below, o);
    for (Index j = 1; j < 4; ++j)
        for (Index i = 1; i < 4; ++i) {
            const Index over = grid_node(4, 4, i, j, 3), under = grid_node(4, 4, i, j, 2);
            const double dx_over = s.mesh.point(over).x - untouched.mesh.point(over).x;
            const double dx_under = s.mesh.point(under).x - untouched.mesh.point(under).x;
            EXPECT_GT(dx_over, 0) << "node " << i << ", " << j;
            EXPECT_LT(dx_over, 0.5) << "node " << i << ", " << j;
            EXPECT_NEAR(dx_under, dx_over, 0.1 * 0.5) << "node " << i << ", " << j;
        }
    SmoothOptions plain = o;
    plain.carry = nullptr;
    Sheared t = thin();
    EXPECT_GT(r.min_before, smooth(t.mesh, t.below, plain).min_before);
    // On two threads, exactly the same.
    Sheared two = thin();
    SmoothOptions split = o;
    split.carry = &two.disp;
    split.threads = 2;
    split.split_from = 1;
    smooth(two.mesh, two.below, split);
    for (Index v : s.below)
        EXPECT_EQ(two.mesh.point(v), s.mesh.point(v)) << "node " << v;
}

TEST(Smooth, ACarryThatWouldLowerTheWorstHexIsUndone) {
    // The displacement handed over says the face's inner nodes moved by most of an edge, but
    // they did not: carried down, it would shear the layers under the face, so it is undone.
    Sheared s = sheared({0, 0, 0});
    for (auto& [v, d] : s.disp)
        d = {0.9, 0, 0};
    std::vector<Vec3> was;
    for (Index w : s.below)
        was.push_back(s.mesh.point(w));
    SmoothOptions o;
    o.iterations = 0;
    o.carry = &s.disp;
    const SmoothReport r = smooth(s.mesh, s.below, o);
    for (std::size_t i = 0; i < s.below.size(); ++i)
        EXPECT_EQ(s.mesh.point(s.below[i]), was[i]) << "node " << s.below[i];
    EXPECT_EQ(r.min_before, 1.0);
}

TEST(Smooth, TheCarryOnTwoThreadsIsExactlyTheCarryOnOne) {
    Sheared one = sheared({0.3, 0.1, 0});
    Sheared two = sheared({0.3, 0.1, 0});
    SmoothOptions o;
    o.iterations = 0;
    o.carry = &one.disp;
    smooth(one.mesh, one.below, o);
    o.carry = &two.disp;
    o.threads = 2;
    o.split_from = 1; // (this small region is split too)
    smooth(two.mesh, two.below, o);
    const Sheared still = sheared({0, 0, 0});
    Index moved = 0;
    for (Index v : one.below) {
        EXPECT_EQ(two.mesh.point(v), one.mesh.point(v)) << "node " << v;
        moved += one.mesh.point(v) == still.mesh.point(v) ? 0 : 1;
    }
    EXPECT_GT(moved, 20);
}

namespace {
// An 8 x 8 x 6 grid whose top face's inner nodes moved in x by up to 2.3 edges (a bump, fading
// to the face's sides), as a match's snap moves an interface where chords were paired loosely;
// with a layer 0.01 thick (a diced sheet) between nodes k = 2 and 3, if `thin`. The region is
// every layer but the top and bottom ones.
Sheared bumped(bool thin) {
    const Index n = 8;
    const double pi = std::acos(-1.0);
    Sheared s = sheared(n, 6, [&](Index i, Index j) {
        return Vec3{2.3 * std::sin(pi * double(i) / n) * std::sin(pi * double(j) / n), 0, 0};
    });
    if (thin)
        for (Index j = 0; j <= n; ++j)
            for (Index i = 0; i <= n; ++i) {
                const Index v = grid_node(n, n, i, j, 3);
                s.mesh.move_node(v, s.mesh.point(v) - Vec3{0, 0, 0.99});
            }
    return s;
}
} // namespace

TEST(Smooth, APoorResultIsSmoothedAgainFromTheCarryThatWasUndone) {
    // Spread by edges, the bump's carry steps across the thin layer as across any other and
    // lowers the worst hex, so it is undone; smoothed without it, the region ends at about 0.70.
    // Below retry_below, the rounds run again from where the carry put the nodes, and
    // that ends higher: it is kept.
    SmoothOptions o;
    o.iterations = 10;
    o.relax_sweeps = 0; // (the other second start: next test)
    Sheared once = bumped(true);
    o.carry = &once.disp;
    const SmoothReport first = smooth(once.mesh, once.below, o);
    EXPECT_FALSE(first.carried_again);
    ASSERT_LT(first.min_after, 0.72);
    ASSERT_GT(first.min_after, 0);

    Sheared twice = bumped(true);
    o.carry = &twice.disp;
    o.retry_below = 0.9;
    const SmoothReport again = smooth(twice.mesh, twice.below, o);
    EXPECT_TRUE(again.carried_again);
    EXPECT_GT(again.min_after, first.min_after + 0.03);
    EXPECT_EQ(again.inverted_after, 0);
    EXPECT_EQ(again.min_before, first.min_before); // the region as the first run found it
    EXPECT_GT(again.rounds, first.rounds);
    EXPECT_GT(again.moves, first.moves);
    EXPECT_EQ(worst_hex(twice.mesh), again.min_after);

    // A result at or above the bar is not smoothed again: the nodes end as without the bar.
    Sheared above = bumped(true);
    o.carry = &above.disp;
    o.retry_below = first.min_after;
    EXPECT_FALSE(smooth(above.mesh, above.below, o).carried_again);
    for (Index v : once.below)
        EXPECT_EQ(above.mesh.point(v), once.mesh.point(v)) << "node " << v;

    // Without the thin layer the carry is kept, and there is nothing to run again.
    Sheared plain = bumped(false);
    o.carry = &plain.disp;
    o.retry_below = 1;
    EXPECT_FALSE(smooth(plain.mesh, plain.below, o).carried_again);

    // Split on two threads (whose passes take the seam's nodes last): the same, from the
    // same carry.
    o.threads = 2;
    o.split_from = 1;
    Sheared two_once = bumped(true), two = bumped(true);
    o.carry = &two_once.disp;
    o.retry_below = 0;
    const SmoothReport split_first = smooth(two_once.mesh, two_once.below, o);
    o.carry = &two.disp;
    o.retry_below = 0.9;
    const SmoothReport split_again = smooth(two.mesh, two.below, o);
    EXPECT_TRUE(split_again.carried_again);
    EXPECT_GT(split_again.min_after, split_first.min_after + 0.03);
}

TEST(Smooth, APoorResultIsSmoothedAgainAfterLaplacianSweeps) {
    // The bump moved the top face of an 8 x 8 x 4 grid by up to 1.5 edges, and nothing is
    // carried: the guarded passes, one node at a time, stop at 0.83, where no single node's
    // move raises its worst hex. Below retry_below, plain Laplacian sweeps move the columns
    // together and the guarded rounds after them end higher: that is kept.
    const double pi = std::acos(-1.0);
    auto bump = [pi](Index i, Index j) {
        return Vec3{1.5 * std::sin(pi * double(i) / 8) * std::sin(pi * double(j) / 8), 0, 0};
    };
    SmoothOptions o;
    o.iterations = 10;
    Sheared once = sheared(8, 4, bump);
    const SmoothReport first = smooth(once.mesh, once.below, o);
    EXPECT_FALSE(first.relaxed);
    ASSERT_LT(first.min_after, 0.85);

    Sheared twice = sheared(8, 4, bump);
    o.retry_below = 0.9;
    const SmoothReport again = smooth(twice.mesh, twice.below, o);
    EXPECT_TRUE(again.relaxed);
    EXPECT_FALSE(again.carried_again); // (nothing was carried)
    EXPECT_GT(again.min_after, first.min_after + 0.02);
    EXPECT_EQ(again.inverted_after, 0);
    EXPECT_EQ(again.min_before, first.min_before);
    EXPECT_EQ(worst_hex(twice.mesh), again.min_after);
    // The nodes of the side x = 0 stayed on it.
    for (Index k = 1; k < 4; ++k)
        for (Index j = 0; j <= 8; ++j)
            EXPECT_EQ(twice.mesh.point(grid_node(8, 8, 0, j, k)).x, 0.0) << j << ", " << k;

    // No sweeps: the same as without the bar.
    Sheared none = sheared(8, 4, bump);
    o.relax_sweeps = 0;
    EXPECT_FALSE(smooth(none.mesh, none.below, o).relaxed);
    for (Index v : once.below)
        EXPECT_EQ(none.mesh.point(v), once.mesh.point(v)) << "node " << v;
}

TEST(Smooth, WorstHexesInRowsAreSmoothedAgainAroundThemOnly) {
    // A strip pillow, as matching inserts two chords where dicing would leave the region: the
    // hexes of an 8 x 8 x 4 grid two columns wide (3 < x < 5) and two layers deep get a new
    // sheet, left where the pillow put it. Its corner hexes along the strip are rows of equal
    // hexes at 1/sqrt(2), each node's worst set by corners it does not move: no guarded move
    // raises any of them, and the rounds stop at once.
    auto strip_pillowed = [] {
        EditableMesh m(make_grid(8, 8, 4));
        std::vector<Index> shrink;
        for (Index h = 0; h < m.num_hex_slots(); ++h) {
            Vec3 c{0, 0, 0};
            for (const Vec3& p : m.corners(h))
                c = c + 0.125 * p;
            if (c.x > 3 && c.x < 5 && c.z > 2)
                shrink.push_back(h);
        }
        EXPECT_EQ(shrink.size(), 32u);
        OpOptions no_smoothing;
        no_smoothing.smooth = false;
        EXPECT_TRUE(ops::pillow(m, shrink, no_smoothing));
        return m;
    };
    // The nodes of the top two layers, z >= 2 (the strip's and those beside it).
    auto top = [](const EditableMesh& m) {
        std::vector<Index> nodes;
        for (Index v = 0; v < m.num_nodes(); ++v)
            if (m.point(v).z >= 2 - 1e-12)
                nodes.push_back(v);
        return nodes;
    };
    EditableMesh plain = strip_pillowed();
    const Snapshot pillowed = snapshot(plain);
    // The sheet's walls at x = 3 and 5 and its floor at z = 2: 16 + 16 + 16 new hexes.
    EXPECT_EQ(pillowed.hexes, 256 + 48);
    const SmoothReport stalled = smooth(plain, top(plain));
    EXPECT_NEAR(stalled.min_before, 1 / std::sqrt(2.0), 1e-9);
    EXPECT_EQ(stalled.min_after, stalled.min_before);
    EXPECT_EQ(stalled.patches, 0);

    // Around the worst hexes only: their nodes swept, then they and two rings of edges around
    // them smoothed again by the guarded rounds; kept as the minimum rises.
    EditableMesh patched = strip_pillowed();
    const auto nodes = top(patched);
    SmoothOptions o;
    o.patch_below = 1;
    const SmoothReport again = smooth(patched, nodes, o);
    EXPECT_GE(again.patches, 1);
    EXPECT_GT(again.min_after, 0.8);
    EXPECT_EQ(again.inverted_after, 0);
    EXPECT_EQ(worst_hex(patched), again.min_after);
    // Nothing below the region moved, and the mesh is as valid and holds as much as before.
    for (Index v = 0; v < patched.num_nodes(); ++v) {
        if (plain.point(v).z < 2 - 1e-12) {
            EXPECT_EQ(patched.point(v), plain.point(v)) << "node " << v;
        }
    }
    const Snapshot after = snapshot(patched);
    EXPECT_TRUE(after.problems.empty()) << problems_text(after);
    EXPECT_EQ(after.hexes, pillowed.hexes);
    EXPECT_NEAR(after.volume, 8 * 8 * 4, 1e-9);

    // Too many worst hexes for a patch (more than patch_nodes, and than the region's share):
    // nothing is done.
    EditableMesh crowded = strip_pillowed();
    o.patch_nodes = 10;
    o.patch_share = 1000;
    const SmoothReport none = smooth(crowded, top(crowded), o);
    EXPECT_EQ(none.patches, 0);
    EXPECT_EQ(none.min_after, stalled.min_after);
}
