// Scaled Jacobian (Verdict's definition) on hexes whose value is known in closed form.
#include "hexdual/quality.hpp"

#include "hexdual/hex_tables.hpp"

#include "meshes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>

using namespace hexdual;

namespace {
std::array<Vec3, 8> unit_cube() {
    return {
        {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}};
}

using Offset = std::uniform_real_distribution<double>;

// p moved by a random offset in each coordinate (x, then y, then z).
Vec3 shifted(Vec3 p, std::mt19937& rng, Offset& offset) {
    const double dx = offset(rng), dy = offset(rng), dz = offset(rng);
    return {p.x + dx, p.y + dy, p.z + dz};
}

// The unit cube with every corner shifted.
std::array<Vec3, 8> jittered_cube(std::mt19937& rng, Offset& offset) {
    auto c = unit_cube();
    for (auto& p : c)
        p = shifted(p, rng, offset);
    return c;
}
} // namespace

TEST(ScaledJacobian, CubeIsOneAndScaleDoesNotMatter) {
    EXPECT_DOUBLE_EQ(scaled_jacobian(unit_cube()).value(), 1.0);
    auto c = unit_cube();
    for (auto& p : c)
        p = Vec3{3 * p.x, 0.5 * p.y, 7 * p.z};
    EXPECT_DOUBLE_EQ(scaled_jacobian(c).value(), 1.0);
}

TEST(ScaledJacobian, ShearedCubeIsOneOverSqrtOnePlusShearSquared) {
    for (double s : {0.25, 1.0, 3.0}) {
        auto c = unit_cube();
        for (int k = 4; k < 8; ++k)
            c[k].x += s;
        EXPECT_NEAR(scaled_jacobian(c).value(), 1 / std::sqrt(1 + s * s), 1e-15) << s;
    }
}

TEST(ScaledJacobian, InvertedCornerIsNegative) {
    auto c = unit_cube();
    c[6] = {0.2, 0.2, 0.2};
    EXPECT_LT(scaled_jacobian(c).value(), 0);
    EXPECT_LT(min_corner_jacobian(c), 0);
}

TEST(ScaledJacobian, ZeroLengthEdgeIsDegenerateNotAHugeNumber) {
    auto c = unit_cube();
    c[1] = c[0];
    EXPECT_FALSE(scaled_jacobian(c).has_value());
}

TEST(QualityStats, MinMeanAndDegenerateHexesOfAMesh) {
    const auto st0 = scaled_jacobian_stats(make_grid(3, 1, 1));
    EXPECT_EQ(st0.min, 1.0);
    EXPECT_EQ(st0.mean, 1.0);
    EXPECT_TRUE(st0.degenerate.empty());

    HexMesh d = make_grid(3, 1, 1);
    d.points[1] = d.points[0]; // hex 0 loses its edge 0-1
    const auto st = scaled_jacobian_stats(d);
    EXPECT_EQ(st.degenerate, std::vector<Index>{0});
    EXPECT_EQ(st.measured, 2);

    HexMesh s = make_grid(2, 1, 1);
    s.points[2 + 3 * 0 + 6].x += 1; // node (2,0,1): top of the x+ side of hex 1
    s.points[2 + 3 * 1 + 6].x += 1; // node (2,1,1)
    const auto ss = scaled_jacobian_stats(s);
    EXPECT_EQ(ss.worst_hex, 1);
    EXPECT_LT(ss.min, 1.0);
    EXPECT_GT(ss.mean, ss.min);
    const auto all = scaled_jacobians(s);
    EXPECT_EQ(all[0], 1.0);
    EXPECT_EQ(all[1], ss.min);
}

// hex_jacobians takes the smallest corner determinant on its way through the frames; it must be
// min_corner_jacobian's, inverted hexes included.
TEST(HexJacobians, SmallestCornerDeterminantIsMinCornerJacobians) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> jitter(-0.6, 0.6);
    int inverted = 0;
    for (int n = 0; n < 2000; ++n) {
        const auto c = jittered_cube(rng, jitter);
        const HexJacobians j = hex_jacobians(c);
        EXPECT_EQ(j.min_corner, min_corner_jacobian(c)) << n;
        inverted += j.min_corner <= 0;
    }
    EXPECT_GT(inverted, 100); // the jitter does invert hexes: both signs are compared
    auto d = unit_cube();
    d[1] = d[0];
    EXPECT_FALSE(hex_jacobians(d).scaled.has_value());
    EXPECT_EQ(hex_jacobians(d).min_corner, 0.0);
}

// Wherever one corner goes, the hex's scaled Jacobian stays at or below the bound from the four
// frames away from it; and the bound is reached: it is the hex's value when its worst frame is
// one of those four.
TEST(ScaledJacobianAwayFrom, BoundsEveryMoveOfThatCorner) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> jitter(-0.3, 0.3), far(-2, 2);
    int reached = 0;
    for (int n = 0; n < 500; ++n) {
        const auto c = jittered_cube(rng, jitter);
        const int k = n % 8;
        const double bound = scaled_jacobian_away_from(c, k);
        const double now = scaled_jacobian(c).value_or(-1);
        EXPECT_LE(now, bound + 1e-15) << n;
        reached += now == bound;
        for (int m = 0; m < 20; ++m) {
            auto moved = c;
            moved[k] = shifted(moved[k], rng, far);
            EXPECT_LE(scaled_jacobian(moved).value_or(-1), bound + 1e-15) << n << " " << m;
        }
    }
    EXPECT_GT(reached, 50); // often the worst frame is away from the corner: the bound is tight
    auto d = unit_cube();
    d[6] = d[7]; // edge 6-7 collapsed: the frames at 6 and 7, both away from corner 0, degenerate
    EXPECT_EQ(scaled_jacobian_away_from(d, 0), -1.0);
    EXPECT_DOUBLE_EQ(scaled_jacobian_away_from(unit_cube(), 3), 1.0);
}

// MovingCorner::at(x) is hex_jacobians() of the hex with that corner at x, and away() is
// scaled_jacobian_away_from(), bit for bit, for every corner and for positions near and far
// (inverted and degenerate ones included).
TEST(MovingCorner, IsHexJacobiansOfTheMovedHexBitForBit) {
    std::mt19937 rng(13);
    std::uniform_real_distribution<double> jitter(-0.3, 0.3), far(-1.5, 1.5);
    int inverted = 0;
    for (int n = 0; n < 400; ++n) {
        const auto c = jittered_cube(rng, jitter);
        const int k = n % 8;
        const MovingCorner moving(c, k);
        EXPECT_EQ(moving.away(), scaled_jacobian_away_from(c, k)) << n;
        for (int m = 0; m < 10; ++m) {
            auto moved = c;
            moved[k] = shifted(c[k], rng, far);
            const HexJacobians want = hex_jacobians(moved), got = moving.at(moved[k]);
            ASSERT_EQ(got.scaled.has_value(), want.scaled.has_value()) << n << " " << m;
            if (want.scaled) {
                EXPECT_EQ(*got.scaled, *want.scaled) << n << " " << m;
            }
            EXPECT_EQ(got.min_corner, want.min_corner) << n << " " << m;
            inverted += want.min_corner <= 0;
        }
        // Back where it was: the hex as it is.
        EXPECT_EQ(moving.at(c[k]).scaled, hex_jacobians(c).scaled) << n;
    }
    EXPECT_GT(inverted, 100); // far moves invert the hex: both signs are compared
    auto d = unit_cube();
    const MovingCorner onto(d, 1);
    EXPECT_FALSE(onto.at(d[0]).scaled.has_value()); // corner 1 onto corner 0: degenerate
    d[6] = d[7]; // the frames at 6 and 7, both away from corner 0, degenerate
    EXPECT_EQ(MovingCorner(d, 0).away(), -1.0);
}

// Two positions of the moving corner at once (a smoother's central differences): each lane is
// at() of its position alone, bit for bit; a degenerate kept frame counts in both lanes.
TEST(MovingCorner, AtTwoPositionsIsAtEachBitForBit) {
    std::mt19937 rng(14);
    std::uniform_real_distribution<double> jitter(-0.3, 0.3), far(-1.5, 1.5);
    auto same = [](double x, double y) {
        return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y);
    };
    int inverted = 0, degenerate = 0;
    for (int n = 0; n < 400; ++n) {
        auto c = jittered_cube(rng, jitter);
        const int k = n % 8;
        if (n % 41 == 7) // a kept frame degenerate: corner j's, which does not hold corner k
            for (int j = 0; j < 8; ++j) {
                const auto& f = hex::corner_frames[j];
                if (j != k && std::find(f.begin(), f.end(), k) == f.end()) {
                    c[f[0]] = c[j];
                    break;
                }
            }
        const MovingCorner moving(c, k);
        for (int m = 0; m < 5; ++m) {
            const Vec3 x0 = shifted(c[k], rng, far), x1 = shifted(c[k], rng, far);
            const auto two = moving.at(x0, x1);
            const std::array<HexJacobians, 2> alone{moving.at(x0), moving.at(x1)};
            for (int l = 0; l < 2; ++l) {
                EXPECT_TRUE(same(two[l].min_corner, alone[l].min_corner)) << n << " " << m;
                ASSERT_EQ(two[l].scaled.has_value(), alone[l].scaled.has_value()) << n << " " << m;
                if (alone[l].scaled) {
                    EXPECT_TRUE(same(*two[l].scaled, *alone[l].scaled)) << n << " " << m;
                }
                inverted += alone[l].min_corner <= 0;
                degenerate += !alone[l].scaled;
            }
        }
    }
    auto d = unit_cube();
    d[6] = d[7]; // frames away from corner 0 degenerate: every position is
    const auto two = MovingCorner(d, 0).at(d[0], Vec3{0.1, 0.1, 0.1});
    EXPECT_FALSE(two[0].scaled.has_value());
    EXPECT_FALSE(two[1].scaled.has_value());
    EXPECT_GT(inverted, 100);
    EXPECT_GT(degenerate, 0);
}

// The batch measures two hexes per instruction; each must come out exactly as scaled_jacobian()
// gives it alone: the same bits, inverted and degenerate hexes included, in either lane, and for
// the odd one at the end.
TEST(ScaledJacobians, InBatchesAreScaledJacobianBitForBit) {
    std::mt19937 rng(11);
    Offset jitter(-0.6, 0.6);
    HexMesh m;
    for (int n = 0; n < 1001; ++n) { // (odd: the last hex is measured alone)
        auto c = jittered_cube(rng, jitter);
        if (n % 97 == 3)
            c[6] = c[5]; // a zero-length edge: degenerate
        if (n % 89 == 5)
            c[3] = c[7] = c[0]; // two at once, the worst frame not the first degenerate one
        Hex h;
        for (int i = 0; i < 8; ++i) {
            h[i] = m.num_points();
            m.points.push_back(c[i]);
        }
        m.add_hex(h);
    }
    std::vector<Index> ids(static_cast<std::size_t>(m.num_hexes()));
    for (std::size_t i = 0; i < ids.size(); ++i) // every other hex first, then the rest: the
        ids[i] = static_cast<Index>(i < 501 ? 2 * i : 2 * (i - 501) + 1); // lanes get new pairs
    std::vector<double> batch(ids.size());
    scaled_jacobians(m, ids, batch);
    int inverted = 0, degenerate = 0;
    for (std::size_t i = 0; i < ids.size(); ++i) {
        const auto q = scaled_jacobian(m.corners(ids[i]));
        if (!q) {
            EXPECT_TRUE(std::isnan(batch[i])) << "hex " << ids[i];
            ++degenerate;
            continue;
        }
        EXPECT_EQ(std::bit_cast<std::uint64_t>(*q), std::bit_cast<std::uint64_t>(batch[i]))
            << "hex " << ids[i] << ": " << *q << " alone, " << batch[i] << " in the batch";
        inverted += *q <= 0;
    }
    EXPECT_EQ(degenerate, 11 + 12); // n % 97 == 3, n % 89 == 5
    EXPECT_GT(inverted, 50);        // both signs are compared
    // The whole mesh's statistics go through the batch too.
    const auto all = scaled_jacobians(m);
    const auto st = scaled_jacobian_stats(m);
    double low = 2;
    for (Index h = 0; h < m.num_hexes(); ++h)
        if (const auto q = scaled_jacobian(m.corners(h))) {
            EXPECT_EQ(std::bit_cast<std::uint64_t>(*q), std::bit_cast<std::uint64_t>(all[h]));
            low = std::min(low, *q);
        } else {
            EXPECT_TRUE(std::isnan(all[h]));
        }
    EXPECT_EQ(st.min, low);
    EXPECT_EQ(st.degenerate.size(), 23u);
    EXPECT_EQ(st.measured, 1001 - 23);
    std::vector<double> too_small(3);
    EXPECT_THROW(scaled_jacobians(m, ids, too_small), std::invalid_argument);
}

// Two hexes at once (what a smoother's guard asks of a node's hexes): each lane is hex_jacobians()
// of its hex alone, bit for bit, the smallest corner determinant as well as the scaled Jacobian,
// with inverted and degenerate hexes in either lane.
TEST(HexJacobians, InPairsAreHexJacobiansBitForBit) {
    std::mt19937 rng(12);
    Offset jitter(-0.6, 0.6);
    std::vector<std::array<Vec3, 8>> hexes;
    for (int n = 0; n < 400; ++n) {
        auto c = jittered_cube(rng, jitter);
        if (n % 37 == 4)
            c[2] = c[1]; // degenerate
        hexes.push_back(c);
    }
    auto same = [](double x, double y) {
        return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y);
    };
    int inverted = 0, degenerate = 0;
    for (std::size_t i = 0; i + 1 < hexes.size(); ++i) { // each hex in both lanes
        const auto pair = hex_jacobians(hexes[i], hexes[i + 1]);
        for (std::size_t l = 0; l < 2; ++l) {
            const HexJacobians alone = hex_jacobians(hexes[i + l]);
            EXPECT_TRUE(same(alone.min_corner, pair[l].min_corner))
                << "hex " << i + l << ": " << alone.min_corner << " alone, " << pair[l].min_corner
                << " in lane " << l;
            ASSERT_EQ(alone.scaled.has_value(), pair[l].scaled.has_value()) << "hex " << i + l;
            if (alone.scaled) {
                EXPECT_TRUE(same(*alone.scaled, *pair[l].scaled))
                    << "hex " << i + l << ": " << *alone.scaled << " alone, " << *pair[l].scaled
                    << " in lane " << l;
            }
            if (l == 0) {
                degenerate += !alone.scaled;
                inverted += alone.min_corner <= 0;
            }
        }
    }
    EXPECT_EQ(degenerate, 11); // n % 37 == 4 below 399
    EXPECT_GT(inverted, 20);   // both signs are compared
}
