// Small named meshes for the tests, built in code so each test states exactly what it starts from.
#pragma once

#include "hexdual/mesh.hpp"

#include <cmath>
#include <numbers>
#include <random>

namespace hexdual::test {

// A ring of `slices` hex slices around the z axis whose cross-section (w x 1 hexes, w = 1 or 2)
// turns by `quarter_turns` * 90 degrees on the way round. Gluing the last slice to the first
// with a quarter turn of a 1x1 section joins its two cross-section edge classes into one
// self-intersecting sheet; a half turn of a 1x2 section joins the two halves' horizontal edges
// into one sheet that touches itself at the middle nodes.
inline HexMesh make_twisted_ring(int w, int quarter_turns, int slices, double radius = 6) {
    HexMesh m;
    const int nu = w + 1, nv = 2;
    auto node = [&](int i, int j, int k) {
        if (k == slices) {                // slice `slices` is slice 0 seen after the twist
            if (quarter_turns % 4 == 1) { // (u,v) -> (-v,u); square sections only
                const int ni = 1 - j, nj = i;
                i = ni, j = nj;
            } else if (quarter_turns % 4 == 2) { // (u,v) -> (-u,-v)
                i = w - i, j = 1 - j;
            }
            k = 0;
        }
        return static_cast<Index>(i + nu * (j + nv * k));
    };
    for (int k = 0; k < slices; ++k) {
        const double phi = 2 * std::numbers::pi * k / slices;
        const double theta = quarter_turns * (std::numbers::pi / 2) * k / slices;
        for (int j = 0; j < nv; ++j)
            for (int i = 0; i < nu; ++i) {
                const double u = i - 0.5 * w, v = j - 0.5;
                const double ru = std::cos(theta) * u - std::sin(theta) * v;
                const double rv = std::sin(theta) * u + std::cos(theta) * v;
                m.points.push_back(
                    {(radius + ru) * std::cos(phi), (radius + ru) * std::sin(phi), rv});
            }
    }
    for (int k = 0; k < slices; ++k)
        for (int i = 0; i < w; ++i)
            m.add_hex({node(i, 0, k), node(i + 1, 0, k), node(i + 1, 1, k), node(i, 1, k),
                       node(i, 0, k + 1), node(i + 1, 0, k + 1), node(i + 1, 1, k + 1),
                       node(i, 1, k + 1)});
    fix_mirrored_hexes(m);
    return m;
}

// Moves every node by a uniform random offset in [-amount, amount]^3 (seeded, repeatable).
inline void perturb(HexMesh& m, double amount, unsigned seed = 7) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> d(-amount, amount);
    for (auto& p : m.points)
        p = p + Vec3{d(rng), d(rng), d(rng)};
}

} // namespace hexdual::test
