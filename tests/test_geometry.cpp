// BoundaryGeometry: projection back to the original surfaces, curves and vertices (CGAL AABB
// trees), and Definition 1's chord equality through point-to-polyline distances.
#include "hexdual/geometry.hpp"

#include "meshes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

using namespace hexdual;

namespace {
struct Box {
    HexMesh mesh = make_grid(4, 3, 2);
    Topology topo{mesh};
    Classification cls = classify(mesh, topo);
    BoundaryGeometry geo{mesh, topo, cls};
};
void expect_near(Vec3 a, Vec3 b, double tol = 1e-12) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}
} // namespace

TEST(BoundaryGeometry, PointAboveAFaceProjectsOntoItsPlane) {
    const Box b;
    expect_near(b.geo.project_to_surface(5, {1.3, 2.2, 0.7}), {1.3, 2.2, 0.0}); // zmin
    expect_near(b.geo.project_to_surface(2, {3.1, 0.4, 1.9}), {4.0, 0.4, 1.9}); // xmax
    EXPECT_NEAR(b.geo.distance_to_surface(5, {1.3, 2.2, 0.7}), 0.7, 1e-12);
}

TEST(BoundaryGeometry, PointBeyondAFaceProjectsToItsBorder) {
    const Box b;
    expect_near(b.geo.project_to_surface(5, {-1.0, 1.5, 0.3}), {0.0, 1.5, 0.0});
}

TEST(BoundaryGeometry, CurveAndVertexNodesGoBackToTheirEntity) {
    const Box b;
    const Index on_curve = 1; // node (1,0,0): on the curve between ymin and zmin
    const Entity curve = b.cls.node[on_curve];
    ASSERT_EQ(curve.dim, Dim::curve);
    expect_near(b.geo.project(curve, {2.5, 0.3, 0.2}), {2.5, 0.0, 0.0});
    const Entity corner = b.cls.node[0];
    ASSERT_EQ(corner.dim, Dim::vertex);
    expect_near(b.geo.project(corner, {0.4, 0.1, 0.2}), {0.0, 0.0, 0.0});
    const Vec3 inside{1.5, 1.5, 1.0};
    expect_near(b.geo.project({Dim::volume, 0}, inside), inside);
}

TEST(BoundaryGeometry, IsFrozenAtConstructionWhateverHappensToTheMesh) {
    Box b;
    for (auto& p : b.mesh.points)
        p.z += 10; // the mesh moves; its original boundary does not
    expect_near(b.geo.project_to_surface(5, {1.0, 1.0, 3.0}), {1.0, 1.0, 0.0});
}

TEST(BoundaryGeometry, CurvedWallProjectionIsWithinTheFacetingError) {
    const int slices = 48;
    const double radius = 6; // inner wall of the ring at radius - 0.5, outer at + 0.5
    const HexMesh m = test::make_twisted_ring(1, 0, slices, radius);
    const Topology t(m);
    const Classification c = classify(m, t);
    const BoundaryGeometry g(m, t, c);
    // Find the outer wall: the surface whose first quad lies farthest from the axis.
    std::int32_t outer = -1;
    double best = 0;
    for (Index q = 0; q < t.num_quads(); ++q)
        if (c.quad_surface[q] >= 0) {
            const Vec3 p = m.points[t.quad_nodes(q)[0]];
            const double r = std::hypot(p.x, p.y);
            bool all_out = true;
            for (Index v : t.quad_nodes(q))
                all_out = all_out && std::hypot(m.points[v].x, m.points[v].y) > radius;
            if (all_out && r > best)
                best = r, outer = c.quad_surface[q];
        }
    ASSERT_GE(outer, 0);
    const double r_out = radius + 0.5;
    const double sagitta = r_out * (1 - std::cos(std::numbers::pi / slices));
    for (double angle : {0.1, 1.0, 2.5, 4.0}) {
        const Vec3 p{(r_out + 0.3) * std::cos(angle), (r_out + 0.3) * std::sin(angle), 0.1};
        const Vec3 q = g.project_to_surface(outer, p);
        EXPECT_NEAR(std::hypot(q.x, q.y), r_out, sagitta + 1e-12);
        EXPECT_NEAR(q.z, 0.1, 1e-12);
    }
}

// A hinted projection starts its search from a point of the entity (where the node was) and
// must end at the closest point all the same: on the faceted wall of a ring, for points
// around it, hinted from a node of the wall that is far from the answer.
TEST(BoundaryGeometry, AHintedProjectionFindsTheSameClosestPoint) {
    // (Cross-section 2 x 1: its corner nodes lie on curves, its middle nodes on surfaces.)
    const HexMesh m = test::make_twisted_ring(2, 0, 48, 6);
    const Topology t(m);
    const Classification c = classify(m, t);
    const BoundaryGeometry g(m, t, c);
    int on_surfaces = 0, on_curves = 0;
    for (Index v = 0; v < static_cast<Index>(m.points.size()); v += 5) {
        const Entity e = c.node[v];
        if (e.dim != Dim::surface && e.dim != Dim::curve)
            continue;
        const Vec3 hint = m.points[v];
        for (double angle : {0.3, 1.7, 3.1, 5.0}) {
            const Vec3 p{6.8 * std::cos(angle), 6.8 * std::sin(angle), 0.7};
            const Vec3 plain = g.project(e, p), hinted = g.project(e, p, hint);
            EXPECT_NEAR(norm(hinted - plain), 0.0, 1e-12) << "node " << v << " at " << angle;
            ++(e.dim == Dim::surface ? on_surfaces : on_curves);
        }
    }
    EXPECT_GT(on_surfaces, 20);
    EXPECT_GT(on_curves, 20);
}

TEST(PolylineDistance, DistancesToAnLShapedPolyline) {
    const PolylineDistance d({{0, 0, 0}, {2, 0, 0}, {2, 3, 0}});
    EXPECT_DOUBLE_EQ(d.distance({1, 1, 0}), 1.0);
    EXPECT_DOUBLE_EQ(d.distance({3, 1, 0}), 1.0);
    EXPECT_DOUBLE_EQ(d.distance({-3, -4, 0}), 5.0);
    expect_near(d.closest_point({2.5, 2, 1}), {2, 2, 0});
    const PolylineDistance point({{1, 1, 1}});
    EXPECT_DOUBLE_EQ(point.distance({1, 1, 3}), 2.0);
}

// A hint only changes where the search starts: far off, on the line, or the last answer, the
// distance is the unhinted one, and the hint comes back as the closest point.
TEST(PolylineDistance, HintedDistanceIsTheDistanceWhateverTheHint) {
    std::vector<Vec3> zigzag;
    for (int i = 0; i <= 40; ++i)
        zigzag.push_back({0.1 * i, (i % 2) * 0.3, std::sin(0.2 * i)});
    const PolylineDistance d(zigzag);
    Vec3 walked = zigzag.front();
    for (int k = 0; k < 200; ++k) {
        const Vec3 p{0.02 * k - 0.5, 0.5 * std::cos(0.3 * k), 0.4 * std::sin(0.7 * k)};
        const double exact = d.distance(p);
        for (Vec3 hint : {Vec3{50, -20, 7}, zigzag[(k * 7) % zigzag.size()], walked}) {
            EXPECT_NEAR(d.distance(p, hint), exact, 1e-12) << k;
            EXPECT_NEAR(norm(hint - d.closest_point(p)), 0, 1e-9) << k;
        }
        d.distance(p, walked);
    }
    const PolylineDistance point({{1, 2, 3}});
    Vec3 h{0, 0, 0};
    EXPECT_DOUBLE_EQ(point.distance({1, 2, 7}, h), 4.0);
    EXPECT_EQ(h, (Vec3{1, 2, 3}));
}

namespace {

// farthest() walks a polyline's points and cuts searches short where one segment is already no
// farther than the largest distance so far; its answer is still the largest distance() of the
// points, to the last bit. Walked here: a chord beside a straight one (every point as far, the
// case that cuts most searches), a U-turn whose nearest segment jumps from one leg to the other
// (the walk along the polyline would stop at the wrong leg), a wavy chord, and a one-point
// polyline; and each stops at the first point at `stop` or farther.
TEST(PolylineDistance, FarthestIsTheLargestDistanceOfThePointsWalked) {
    std::vector<Vec3> straight, beside, u_turn, wavy, across;
    for (int i = 0; i <= 50; ++i) {
        straight.push_back({0.02 * i, 0, 0});
        beside.push_back({0.02 * i + 0.003, 0.007, 0});
        wavy.push_back({0.02 * i, 0.05 * std::sin(0.4 * i), 0.01 * std::cos(0.9 * i)});
    }
    for (int i = 0; i <= 20; ++i)
        u_turn.push_back({0.05 * i, 0, 0});
    for (int i = 20; i >= 0; --i)
        u_turn.push_back({0.05 * i, 0.3, 0});
    for (int i = 0; i <= 30; ++i) // (from y = -0.2, nearest the U's lower leg, to 0.5, its upper)
        across.push_back({0.5 + 0.01 * i, -0.2 + 0.7 * i / 30.0, 0});
    const std::vector<Vec3> one{{0.4, 0.1, 0}};
    using Line = const std::vector<Vec3>*;
    auto largest = [](const PolylineDistance& d, const std::vector<Vec3>& pts) {
        double g = 0;
        for (const Vec3& p : pts)
            g = std::max(g, d.distance(p));
        return g;
    };
    const double inf = std::numeric_limits<double>::infinity();
    for (Line line : std::initializer_list<Line>{&straight, &u_turn, &wavy, &one}) {
        const PolylineDistance d(*line);
        for (Line pts : std::initializer_list<Line>{&beside, &wavy, &across, &straight, &one}) {
            const double g = largest(d, *pts);
            EXPECT_EQ(d.farthest(*pts, 0, inf), g);
            EXPECT_EQ(d.farthest(*pts, 2 * g + 1, inf), 2 * g + 1); // (a larger start stands)
            // Stopped at the first point that reaches `stop`: that point's distance.
            const double stop = 0.5 * g;
            double first = -1;
            for (const Vec3& p : *pts)
                if (const double x = d.distance(p); x >= stop) {
                    first = x;
                    break;
                }
            if (g > 0) {
                EXPECT_EQ(d.farthest(*pts, 0, stop), first);
            }
        }
        EXPECT_EQ(d.farthest(std::vector<Vec3>{}, 0.25, inf), 0.25);
    }
    // The U-turn: the points across it are nearest the upper leg at the end, 0.2 from it at
    // most (the first point, below the lower leg, is 0.2 from it).
    EXPECT_NEAR(PolylineDistance(u_turn).farthest(across, 0, inf), 0.2, 1e-12);
}
// A wavy 12x12 quad sheet: its points and quads.
std::pair<std::vector<Vec3>, std::vector<Quad>> wavy_sheet() {
    const int n = 12;
    std::vector<Vec3> pts;
    std::vector<Quad> quads;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
            pts.push_back({0.1 * i, 0.1 * j, 0.05 * std::sin(i) * std::cos(0.7 * j)});
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const Index v = j * (n + 1) + i;
            quads.push_back({v, v + 1, v + n + 2, v + n + 1});
        }
    return {pts, quads};
}
} // namespace

// A wavy 12x12 quad sheet queried from points around it: a walked set, with any hint or none,
// gives every distance the set built for queries anywhere gives.
TEST(QuadSetDistance, AWalkedSetGivesTheSameDistancesWithAnyHint) {
    const auto [pts, quads] = wavy_sheet();
    const QuadSetDistance anywhere(pts, quads);
    const QuadSetDistance walked(pts, quads, QuadSetDistance::Queries::walked);
    Vec3 last = pts.front();
    for (int k = 0; k < 300; ++k) {
        const Vec3 p{0.005 * k - 0.1, 0.6 + 0.7 * std::cos(0.3 * k), 0.3 * std::sin(0.9 * k)};
        const double exact = anywhere.distance(p);
        EXPECT_NEAR(walked.distance(p), exact, 1e-12) << k;
        EXPECT_NEAR(norm(walked.closest_point(p) - anywhere.closest_point(p)), 0, 1e-9) << k;
        for (Vec3 hint : {Vec3{40, -9, 3}, pts[(k * 13) % pts.size()], last}) {
            EXPECT_NEAR(walked.distance(p, hint), exact, 1e-12) << k;
            EXPECT_NEAR(norm(hint - anywhere.closest_point(p)), 0, 1e-9) << k;
        }
        walked.distance(p, last);
    }
    const QuadSetDistance none({}, {}, QuadSetDistance::Queries::walked);
    Vec3 h{1, 2, 3};
    EXPECT_EQ(none.distance({0, 0, 0}, h), std::numeric_limits<double>::infinity());
}

// The same wavy sheet: a point is within r of it exactly when its distance is at most r (away
// from the threshold, where the two computations may round differently), for radii from far
// below to far above the distances; an empty set has nothing within any radius.
TEST(QuadSetDistance, WithinIsTheDistanceComparedWithTheRadius) {
    const auto [pts, quads] = wavy_sheet();
    const QuadSetDistance walked(pts, quads, QuadSetDistance::Queries::walked);
    int inside = 0, outside = 0;
    for (int k = 0; k < 300; ++k) {
        const Vec3 p{0.005 * k - 0.1, 0.6 + 0.7 * std::cos(0.3 * k), 0.3 * std::sin(0.9 * k)};
        const double d = walked.distance(p);
        for (double r : {0.001, 0.01, 0.05, 0.1, 0.2, 0.5, 2.0}) {
            if (std::abs(d - r) < 1e-9)
                continue;
            EXPECT_EQ(walked.within(p, r), d <= r)
                << "point " << k << ", distance " << d << ", radius " << r;
            (d <= r ? inside : outside)++;
        }
    }
    EXPECT_GT(inside, 100); // both answers are exercised
    EXPECT_GT(outside, 100);
    const QuadSetDistance none({}, {}, QuadSetDistance::Queries::walked);
    EXPECT_FALSE(none.within({0, 0, 0}, 1e9));
}

TEST(ChordsEqual, Definition1AllowsDifferentVertexCounts) {
    // Fig. 12: two chords with different numbers of dual vertices, overlaid within delta.
    std::vector<Vec3> a, b;
    for (int i = 0; i <= 16; ++i)
        a.push_back({i / 16.0 * 10, 0.0, 0});
    for (int i = 0; i <= 15; ++i)
        b.push_back({i / 15.0 * 10, 0.04 * std::sin(i), 0});
    EXPECT_TRUE(chords_equal(a, b, 0.05));
    EXPECT_TRUE(chords_equal(b, a, 0.05));
    EXPECT_FALSE(chords_equal(a, b, 0.03));
    // A chord that stops half way is not equal, even though all its vertices are close.
    std::vector<Vec3> half(a.begin(), a.begin() + 9);
    EXPECT_FALSE(chords_equal(a, half, 0.05));
}
