// An independent check of 20-node hexes for the tests: the least Jacobian determinant from the
// serendipity shape functions, differentiated numerically (the library's
// least_jacobian_quadratic differentiates them by hand).
#pragma once

#include "hexdual/mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace hexdual::testing_support {

// The least Jacobian determinant of a 20-node (serendipity) hex over its 27 Gauss points and
// its 8 corners, the nodes in VTK's order (corners, then the edges of quadratic_hex_edges):
// positive when the curved element is valid. Written here from the shape functions, apart from
// the library.
inline double least_jacobian_20(const std::array<Vec3, 20>& x) {
    static const int c[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
    auto position = [&](double u, double v, double w) {
        Vec3 p{0, 0, 0};
        for (int k = 0; k < 20; ++k) {
            double n;
            if (k < 8) {
                const double a = u * c[k][0], b = v * c[k][1], d = w * c[k][2];
                n = (1 + a) * (1 + b) * (1 + d) * (a + b + d - 2) / 8;
            } else {
                const auto [i, j] = quadratic_hex_edges[k - 8];
                double m[3], q = 1;
                for (int t = 0; t < 3; ++t)
                    m[t] = (c[i][t] + c[j][t]) / 2.0; // 0 along the edge, +-1 across it
                for (int t = 0; t < 3; ++t) {
                    const double s = t == 0 ? u : t == 1 ? v : w;
                    q *= m[t] == 0 ? 1 - s * s : 1 + s * m[t];
                }
                n = q / 4;
            }
            p = p + n * x[k];
        }
        return p;
    };
    const double g = std::sqrt(0.6), h = 1e-6;
    std::vector<std::array<double, 3>> at;
    for (const double u : {-g, 0.0, g})
        for (const double v : {-g, 0.0, g})
            for (const double w : {-g, 0.0, g})
                at.push_back({u, v, w});
    for (const auto& k : c)
        at.push_back({double(k[0]), double(k[1]), double(k[2])});
    double least = 1e300;
    for (const auto& [u, v, w] : at) {
        // (central differences; at a corner, one-sided inwards)
        auto diff = [&](int t) {
            const double s = t == 0 ? u : t == 1 ? v : w;
            const double lo = std::max(-1.0, s - h), hi = std::min(1.0, s + h);
            const Vec3 a = t == 0   ? position(lo, v, w)
                           : t == 1 ? position(u, lo, w)
                                    : position(u, v, lo);
            const Vec3 b = t == 0   ? position(hi, v, w)
                           : t == 1 ? position(u, hi, w)
                                    : position(u, v, hi);
            return (1 / (hi - lo)) * (b - a);
        };
        least = std::min(least, dot(diff(0), cross(diff(1), diff(2))));
    }
    return least;
}

} // namespace hexdual::testing_support
