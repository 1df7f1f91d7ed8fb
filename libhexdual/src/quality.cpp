#include "hexdual/quality.hpp"

#include "hexdual/hex_tables.hpp"

#include <cmath>
#include <limits>

namespace hexdual {

namespace {

constexpr double degenerate_length_sq = 1e-30; // Verdict's VERDICT_DBL_MIN

// One frame's scaled determinant det / sqrt(L), L = |a|^2 |b|^2 |c|^2, kept as (det, L) so that
// frames compare without square roots: s_i < s_j  <=>  sign(d_i) d_i^2 L_j < sign(d_j) d_j^2 L_i,
// since t -> sign(t) t^2 is increasing. Only the winning frame is divided out at the end.
struct Frame {
    double det, lengths;
    bool degenerate;
};

inline Frame frame(Vec3 a, Vec3 b, Vec3 c) {
    const double la = dot(a, a), lb = dot(b, b), lc = dot(c, c);
    return {determinant(a, b, c), la * lb * lc,
            la <= degenerate_length_sq || lb <= degenerate_length_sq || lc <= degenerate_length_sq};
}

inline bool smaller(const Frame& x, const Frame& y) {
    const double sx = x.det < 0 ? -x.det * x.det : x.det * x.det;
    const double sy = y.det < 0 ? -y.det * y.det : y.det * y.det;
    return sx * y.lengths < sy * x.lengths;
}

} // namespace

namespace {

// The centre frame and the eight corner frames; the smallest scaled one, and the smallest corner
// determinant on the way (the same determinants min_corner_jacobian computes). `corner(k)` gives
// corner k's frame: computed, or kept from before (MovingCorner), in the same order either way.
template <class CornerFrame>
HexJacobians jacobians_of(const std::array<Vec3, 8>& p, CornerFrame&& corner) {
    // Centre frame: each principal axis is the sum of the four parallel edges of its class.
    std::array<Vec3, 3> axis{};
    for (int e = 0; e < 12; ++e)
        axis[hex::edge_class(e)] =
            axis[hex::edge_class(e)] + (p[hex::edges[e][1]] - p[hex::edges[e][0]]);
    Frame worst = frame(axis[0], axis[1], axis[2]);
    bool degenerate = worst.degenerate;
    double low = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 8; ++k) {
        const Frame fr = corner(k);
        degenerate |= fr.degenerate;
        low = std::min(low, fr.det);
        if (smaller(fr, worst))
            worst = fr;
    }
    if (degenerate)
        return {std::nullopt, low};
    return {worst.det / std::sqrt(worst.lengths), low};
}

inline Frame corner_frame(const std::array<Vec3, 8>& p, int k) {
    const auto& f = hex::corner_frames[k];
    return frame(p[f[0]] - p[k], p[f[1]] - p[k], p[f[2]] - p[k]);
}

} // namespace

HexJacobians hex_jacobians(const std::array<Vec3, 8>& p) {
    return jacobians_of(p, [&p](int k) { return corner_frame(p, k); });
}

MovingCorner::MovingCorner(const std::array<Vec3, 8>& p, int corner) : p_(p), corner_(corner) {
    for (int k = 0; k < 8; ++k) {
        const auto& f = hex::corner_frames[k];
        moves_[k] = k == corner || f[0] == corner || f[1] == corner || f[2] == corner;
        if (moves_[k])
            continue;
        const Frame fr = corner_frame(p, k);
        fixed_[k] = {fr.det, fr.lengths, fr.degenerate};
    }
}

double MovingCorner::away() const {
    double low = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 8; ++k) {
        if (moves_[k])
            continue;
        if (fixed_[k].degenerate)
            return -1.0;
        low = std::min(low, fixed_[k].det / std::sqrt(fixed_[k].lengths));
    }
    return low;
}

// hex_jacobians() step for step, the fixed frames taken as they were computed.
HexJacobians MovingCorner::at(Vec3 x) const {
    std::array<Vec3, 8> p = p_;
    p[corner_] = x;
    return jacobians_of(p, [&](int k) {
        return moves_[k] ? corner_frame(p, k)
                         : Frame{fixed_[k].det, fixed_[k].lengths, fixed_[k].degenerate};
    });
}

std::optional<double> scaled_jacobian(const std::array<Vec3, 8>& p) {
    return hex_jacobians(p).scaled;
}

double scaled_jacobian_away_from(const std::array<Vec3, 8>& p, int corner) {
    double low = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 8; ++k) {
        const auto& f = hex::corner_frames[k];
        if (k == corner || f[0] == corner || f[1] == corner || f[2] == corner)
            continue;
        const Frame fr = frame(p[f[0]] - p[k], p[f[1]] - p[k], p[f[2]] - p[k]);
        if (fr.degenerate)
            return -1.0;
        low = std::min(low, fr.det / std::sqrt(fr.lengths));
    }
    return low;
}

double min_corner_jacobian(const std::array<Vec3, 8>& p) {
    double worst = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 8; ++k) {
        const auto& f = hex::corner_frames[k];
        worst = std::min(worst, determinant(p[f[0]] - p[k], p[f[1]] - p[k], p[f[2]] - p[k]));
    }
    return worst;
}

QualityStats scaled_jacobian_stats(const HexMesh& mesh) {
    QualityStats st;
    double sum = 0;
    st.min = std::numeric_limits<double>::infinity();
    for (Index h = 0; h < mesh.num_hexes(); ++h) {
        const auto q = scaled_jacobian(mesh.corners(h));
        if (!q) {
            st.degenerate.push_back(h);
            continue;
        }
        sum += *q;
        ++st.measured;
        if (*q < st.min) {
            st.min = *q;
            st.worst_hex = h;
        }
    }
    if (st.measured == 0)
        st.min = 0;
    else
        st.mean = sum / st.measured;
    return st;
}

std::vector<double> scaled_jacobians(const HexMesh& mesh) {
    std::vector<double> r(mesh.hexes.size());
    for (Index h = 0; h < mesh.num_hexes(); ++h)
        r[h] = scaled_jacobian(mesh.corners(h)).value_or(std::numeric_limits<double>::quiet_NaN());
    return r;
}

} // namespace hexdual

namespace hexdual {

double hex_volume(const std::array<Vec3, 8>& c) {
    const double g[2] = {0.5 - 0.5 / std::sqrt(3.0), 0.5 + 0.5 / std::sqrt(3.0)};
    double vol = 0;
    for (double u : g)
        for (double v : g)
            for (double w : g) {
                // d/du, d/dv, d/dw of the trilinear map at (u, v, w).
                const Vec3 du = (1 - v) * (1 - w) * (c[1] - c[0]) + v * (1 - w) * (c[2] - c[3]) +
                                (1 - v) * w * (c[5] - c[4]) + v * w * (c[6] - c[7]);
                const Vec3 dv = (1 - u) * (1 - w) * (c[3] - c[0]) + u * (1 - w) * (c[2] - c[1]) +
                                (1 - u) * w * (c[7] - c[4]) + u * w * (c[6] - c[5]);
                const Vec3 dw = (1 - u) * (1 - v) * (c[4] - c[0]) + u * (1 - v) * (c[5] - c[1]) +
                                u * v * (c[6] - c[2]) + (1 - u) * v * (c[7] - c[3]);
                vol += determinant(du, dv, dw) / 8.0;
            }
    return vol;
}

double mesh_volume(const HexMesh& mesh) {
    double v = 0;
    for (Index h = 0; h < mesh.num_hexes(); ++h)
        v += hex_volume(mesh.corners(h));
    return v;
}

} // namespace hexdual
