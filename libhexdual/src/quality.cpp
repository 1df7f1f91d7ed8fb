#include "hexdual/quality.hpp"

#include "hexdual/hex_tables.hpp"

#include <cmath>
#include <limits>
#include <numeric>
#include <span>
#include <stdexcept>
#include <string>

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

namespace {

// Two hexes at once, one per lane of a 16-byte vector (SSE2, which every x86-64 has; other
// targets split it): the operations of frame(), smaller() and jacobians_of() in their order, so
// that each lane's result is the scalar one bit for bit. (IEEE operations give the same result
// one lane at a time; quality.cpp is compiled without contraction into fused multiply-adds.)
using D2 = double __attribute__((vector_size(16)));
using M2 = long long __attribute__((vector_size(16))); // per lane: all ones (true) or zero

inline D2 pick(M2 m, D2 a, D2 b) { // a where m is true, else b
    return reinterpret_cast<D2>((m & reinterpret_cast<M2>(a)) | (~m & reinterpret_cast<M2>(b)));
}

struct P2 {
    D2 x, y, z;
};
inline P2 operator-(const P2& a, const P2& b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline P2 operator+(const P2& a, const P2& b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}

struct Frame2 {
    D2 det, lengths;
    M2 degenerate;
};

inline Frame2 frame2(const P2& a, const P2& b, const P2& c) {
    const D2 la = a.x * a.x + a.y * a.y + a.z * a.z;
    const D2 lb = b.x * b.x + b.y * b.y + b.z * b.z;
    const D2 lc = c.x * c.x + c.y * c.y + c.z * c.z;
    // determinant(a, b, c) = dot(a, cross(b, c))
    const D2 cx = b.y * c.z - b.z * c.y, cy = b.z * c.x - b.x * c.z, cz = b.x * c.y - b.y * c.x;
    const D2 tiny = D2{} + degenerate_length_sq;
    return {a.x * cx + a.y * cy + a.z * cz, la * lb * lc,
            (la <= tiny) | (lb <= tiny) | (lc <= tiny)};
}

inline M2 smaller2(const Frame2& x, const Frame2& y) {
    const D2 zero{};
    const D2 sx = pick(x.det < zero, -x.det * x.det, x.det * x.det);
    const D2 sy = pick(y.det < zero, -y.det * y.det, y.det * y.det);
    return sx * y.lengths < sy * x.lengths;
}

// Corner k's frame of both hexes (corner_frame(), lane by lane).
inline Frame2 corner_frame2(const std::array<P2, 8>& p, int k) {
    const auto& f = hex::corner_frames[k];
    return frame2(p[f[0]] - p[k], p[f[1]] - p[k], p[f[2]] - p[k]);
}

// The frames of two hexes, one per lane: the worst scaled frame, whether one is degenerate, and
// the smallest corner determinant (jacobians_of(), lane by lane).
struct Worst2 {
    Frame2 worst;
    M2 degenerate;
    D2 low;
};

// `corner(k)`: corner k's frames, computed or kept (MovingCorner), as in jacobians_of().
template <class CornerFrame2>
inline Worst2 worst_pair(const std::array<P2, 8>& p, CornerFrame2&& corner) {
    std::array<P2, 3> axis{};
    for (int e = 0; e < 12; ++e)
        axis[hex::edge_class(e)] =
            axis[hex::edge_class(e)] + (p[hex::edges[e][1]] - p[hex::edges[e][0]]);
    Worst2 r{frame2(axis[0], axis[1], axis[2]), {}, D2{} + std::numeric_limits<double>::infinity()};
    r.degenerate = r.worst.degenerate;
    for (int k = 0; k < 8; ++k) {
        const Frame2 fr = corner(k);
        r.degenerate |= fr.degenerate;
        r.low = pick(fr.det < r.low, fr.det, r.low); // std::min(low, det)
        const M2 s = smaller2(fr, r.worst);
        r.worst.det = pick(s, fr.det, r.worst.det);
        r.worst.lengths = pick(s, fr.lengths, r.worst.lengths);
    }
    return r;
}

inline Worst2 worst_pair(const std::array<P2, 8>& p) {
    return worst_pair(p, [&p](int k) { return corner_frame2(p, k); });
}

std::array<HexJacobians, 2> unpack(const Worst2& w) {
    std::array<HexJacobians, 2> r;
    for (int l = 0; l < 2; ++l) {
        r[l].min_corner = w.low[l];
        if (!w.degenerate[l])
            r[l].scaled = w.worst.det[l] / std::sqrt(w.worst.lengths[l]);
    }
    return r;
}

// scaled_jacobian() of hexes h0 and h1 into out[0] and out[1], NaN for a degenerate one.
void scaled_pair(const Vec3* points, const Hex& h0, const Hex& h1, double* out) {
    std::array<P2, 8> p;
    for (int i = 0; i < 8; ++i) {
        const Vec3 &u = points[h0[i]], &v = points[h1[i]];
        p[i] = {D2{u.x, v.x}, D2{u.y, v.y}, D2{u.z, v.z}};
    }
    const Worst2 w = worst_pair(p);
    for (int l = 0; l < 2; ++l)
        out[l] = w.degenerate[l] ? std::numeric_limits<double>::quiet_NaN()
                                 : w.worst.det[l] / std::sqrt(w.worst.lengths[l]);
}

} // namespace

std::array<HexJacobians, 2> hex_jacobians(const std::array<Vec3, 8>& c0,
                                          const std::array<Vec3, 8>& c1) {
    std::array<P2, 8> p;
    for (int i = 0; i < 8; ++i)
        p[i] = {D2{c0[i].x, c1[i].x}, D2{c0[i].y, c1[i].y}, D2{c0[i].z, c1[i].z}};
    return unpack(worst_pair(p));
}

std::array<HexJacobians, 2> MovingCorner::at(Vec3 x0, Vec3 x1) const {
    std::array<P2, 8> p;
    for (int i = 0; i < 8; ++i)
        p[i] = {D2{p_[i].x, p_[i].x}, D2{p_[i].y, p_[i].y}, D2{p_[i].z, p_[i].z}};
    p[corner_] = {D2{x0.x, x1.x}, D2{x0.y, x1.y}, D2{x0.z, x1.z}};
    return unpack(worst_pair(p, [&](int k) {
        if (moves_[k])
            return corner_frame2(p, k);
        const M2 degenerate = M2{} - (fixed_[k].degenerate ? 1 : 0); // (all ones when true)
        // (Copied into both lanes: 0 + x would turn a -0 into +0.)
        const Fixed& fx = fixed_[k];
        return Frame2{D2{fx.det, fx.det}, D2{fx.lengths, fx.lengths}, degenerate};
    }));
}

void scaled_jacobians(const HexMesh& mesh, std::span<const Index> hexes, std::span<double> out) {
    if (out.size() < hexes.size())
        throw std::invalid_argument("scaled_jacobians: room for " + std::to_string(out.size()) +
                                    " values, for " + std::to_string(hexes.size()) + " hexes");
    const std::size_t n = hexes.size();
    const Vec3* points = mesh.points.data();
    std::size_t i = 0;
    for (; i + 2 <= n; i += 2)
        scaled_pair(points, mesh.hexes[hexes[i]], mesh.hexes[hexes[i + 1]], out.data() + i);
    if (i < n) { // the last one, in both lanes
        double q[2];
        scaled_pair(points, mesh.hexes[hexes[i]], mesh.hexes[hexes[i]], q);
        out[i] = q[0];
    }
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

namespace {

// f(h, q) for every hex h of the mesh, in order, q its scaled Jacobian (NaN if degenerate):
// measured a batch at a time.
template <class F>
void each_scaled_jacobian(const HexMesh& mesh, F&& f) {
    constexpr Index batch = 512;
    std::array<Index, batch> ids;
    std::array<double, batch> q;
    for (Index first = 0; first < mesh.num_hexes(); first += batch) {
        const Index n = std::min(batch, mesh.num_hexes() - first);
        std::iota(ids.begin(), ids.begin() + n, first);
        scaled_jacobians(mesh, std::span(ids.data(), static_cast<std::size_t>(n)), q);
        for (Index k = 0; k < n; ++k)
            f(first + k, q[static_cast<std::size_t>(k)]);
    }
}

} // namespace

QualityStats scaled_jacobian_stats(const HexMesh& mesh) {
    QualityStats st;
    double sum = 0;
    st.min = std::numeric_limits<double>::infinity();
    each_scaled_jacobian(mesh, [&](Index h, double q) {
        if (std::isnan(q)) {
            st.degenerate.push_back(h);
            return;
        }
        sum += q;
        ++st.measured;
        if (q < st.min) {
            st.min = q;
            st.worst_hex = h;
        }
    });
    if (st.measured == 0)
        st.min = 0;
    else
        st.mean = sum / st.measured;
    return st;
}

std::vector<double> scaled_jacobians(const HexMesh& mesh) {
    std::vector<double> r(mesh.hexes.size());
    each_scaled_jacobian(mesh, [&](Index h, double q) { r[static_cast<std::size_t>(h)] = q; });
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
