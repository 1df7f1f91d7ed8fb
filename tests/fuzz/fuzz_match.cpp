// libFuzzer target for match_interface (issue #6): the bytes choose two small mapped blocks that
// share a face (sizes, depths, which side may change, how far the nodes are moved, the seed),
// and the result must be a valid conforming mesh, or a MatchError / InputError refusal. A
// result that is not conforming, has an inverted hex or loses volume is a bug: the target
// aborts, and libFuzzer keeps the input.
#include "hexdual/match.hpp"
#include "hexdual/quality.hpp"
#include "hexdual/topology.hpp"
#include "hexdual/validate.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>

using namespace hexdual;

namespace {

struct Bytes {
    const std::uint8_t* p;
    std::size_t n, at = 0;
    unsigned next(unsigned lo, unsigned hi) { // in [lo, hi]
        const unsigned v = at < n ? p[at++] : 0;
        return lo + v % (hi - lo + 1);
    }
};

HexMesh block(Index nx, Index ny, Index nz, double z0, double dz, std::int32_t id) {
    HexMesh m = make_grid(nx, ny, nz, {4.0 / nx, 4.0 / ny, dz}, {0, 0, z0});
    for (auto& b : m.block)
        b = id;
    return m;
}

// Moves every node that is not on the block's boundary by up to `amount` of a cell, so that
// no hex inverts: interior nodes only, and less than half a cell.
void perturb(HexMesh& m, double amount, unsigned seed, double cell) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> d(-amount * cell, amount * cell);
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (const auto& p : m.points) {
        const double c[3] = {p.x, p.y, p.z};
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], c[k]);
            hi[k] = std::max(hi[k], c[k]);
        }
    }
    for (auto& p : m.points) {
        const double c[3] = {p.x, p.y, p.z};
        bool inside = true;
        for (int k = 0; k < 3; ++k)
            inside = inside && c[k] > lo[k] + 1e-9 && c[k] < hi[k] - 1e-9;
        if (inside)
            p = p + Vec3{d(rng), d(rng), d(rng)};
    }
}

double volume(const HexMesh& m) {
    // Exact for hexes with planar faces, close otherwise: the sum of 6 tetrahedra per hex.
    static const int tets[6][4] = {{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6},
                                   {0, 7, 4, 6}, {0, 4, 5, 6}, {0, 5, 1, 6}};
    double v = 0;
    for (Index h = 0; h < m.num_hexes(); ++h) {
        const auto c = m.corners(h);
        for (const auto& t : tets)
            v += determinant(c[t[1]] - c[t[0]], c[t[2]] - c[t[0]], c[t[3]] - c[t[0]]) / 6;
    }
    return v;
}

[[noreturn]] void bug(const char* what) {
    std::fprintf(stderr, "fuzz_match: %s\n", what);
    std::abort();
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    Bytes in{data, size};
    const Index ax = in.next(2, 9), ay = in.next(2, 9), az = in.next(1, 4);
    const Index bx = in.next(2, 9), by = in.next(2, 9), bz = in.next(1, 4);
    const unsigned which = in.next(0, 2);
    const double amount = 0.05 * in.next(0, 6); // up to 0.3 of a cell
    const unsigned seed = in.next(0, 255);
    HexMesh a = block(ax, ay, az, -1.0 * az, 1.0, 1);
    HexMesh b = block(bx, by, bz, 0, 1.0, 2);
    perturb(a, amount, seed, 4.0 / std::max(ax, ay));
    perturb(b, amount, seed + 1, 4.0 / std::max(bx, by));
    MatchOptions o;
    o.modify = which == 0 ? Modify::a : which == 1 ? Modify::b : Modify::both;
    o.surface_a = "zmax";
    o.surface_b = "zmin";
    o.max_operations = 64;
    const double v0 = volume(a) + volume(b);
    MatchResult r;
    try {
        r = match_interface(a, b, o);
    } catch (const MatchError&) {
        return 0; // refused, with the unpaired chords: allowed
    } catch (const InputError&) {
        return 0;
    }
    if (!r.report.conforming)
        bug("a result that is not conforming was returned");
    const Topology topo(r.mesh);
    for (const Problem& p : validate(r.mesh, topo))
        if (p.kind != ProblemKind::mirrored_hex) {
            std::fprintf(stderr, "fuzz_match: %s\n", p.message.c_str());
            bug("the matched mesh is invalid");
        }
    // The interface is gone: the merged block's boundary is the outer box only.
    for (Index q : topo.boundary_quads()) {
        const Quad n = topo.quad_nodes(q);
        bool on_interface = true;
        for (Index v : n)
            on_interface = on_interface && std::abs(r.mesh.points[v].z) < 1e-9;
        const bool at_side = [&] {
            for (Index v : n) {
                const Vec3 p = r.mesh.points[v];
                if (p.x > 1e-9 && p.x < 4 - 1e-9 && p.y > 1e-9 && p.y < 4 - 1e-9)
                    return false;
            }
            return true;
        }();
        if (on_interface && !at_side)
            bug("a boundary quad remains on the interface");
    }
    const double v1 = volume(r.mesh);
    if (std::abs(v1 - v0) > 1e-6 * v0)
        bug("the volume of A plus B was not preserved");
    return 0;
}
