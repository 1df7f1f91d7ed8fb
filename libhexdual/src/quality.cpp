#include "hexdual/quality.hpp"

#include "hexdual/hex_tables.hpp"

#include <limits>

namespace hexdual {

namespace {

constexpr double degenerate_length_sq = 1e-30; // Verdict's VERDICT_DBL_MIN

// det(a,b,c) / (|a||b||c|), or nullopt when a frame vector is (nearly) zero.
std::optional<double> scaled_det(Vec3 a, Vec3 b, Vec3 c) {
    const double la = dot(a, a), lb = dot(b, b), lc = dot(c, c);
    if (la <= degenerate_length_sq || lb <= degenerate_length_sq || lc <= degenerate_length_sq)
        return std::nullopt;
    return determinant(a, b, c) / std::sqrt(la * lb * lc);
}

} // namespace

std::optional<double> scaled_jacobian(const std::array<Vec3, 8>& p) {
    // Centre frame: each principal axis is the sum of the four parallel edges of its class.
    std::array<Vec3, 3> axis{};
    for (int e = 0; e < 12; ++e)
        axis[hex::edge_class(e)] =
            axis[hex::edge_class(e)] + (p[hex::edges[e][1]] - p[hex::edges[e][0]]);
    auto worst = scaled_det(axis[0], axis[1], axis[2]);
    if (!worst)
        return std::nullopt;
    for (int k = 0; k < 8; ++k) {
        const auto& f = hex::corner_frames[k];
        const auto s = scaled_det(p[f[0]] - p[k], p[f[1]] - p[k], p[f[2]] - p[k]);
        if (!s)
            return std::nullopt;
        if (*s < *worst)
            worst = s;
    }
    return worst;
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
