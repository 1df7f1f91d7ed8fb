// Edit cost follows the edit, not the mesh (issue: the dual operators): the same operation on
// the same-sized region of a 10k-hex and a 1M-hex grid. Each benchmark times the operator alone
// (including smoothing of its changed region); the inverse operation that restores the mesh
// between iterations, and resetting the region's node positions, run with the clock stopped.
#include "hexdual/edit.hpp"
#include "hexdual/ops/dice.hpp"
#include "hexdual/ops/extract.hpp"
#include "hexdual/ops/pillow.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <map>
#include <memory>

using namespace hexdual;

namespace {

struct Grid {
    Index nx, ny, nz;
    std::unique_ptr<EditableMesh> mesh;
    HexMesh original;
    Index node(Index i, Index j, Index k) const { return i + (nx + 1) * (j + (ny + 1) * k); }
    Index hex(Index i, Index j, Index k) const { return i + nx * (j + ny * k); }
    // Put the nodes with indices in the box back where the grid had them.
    void reset(Index i0, Index i1, Index j0, Index j1, Index k0, Index k1) {
        for (Index k = std::max<Index>(k0, 0); k <= std::min(k1, nz); ++k)
            for (Index j = std::max<Index>(j0, 0); j <= std::min(j1, ny); ++j)
                for (Index i = std::max<Index>(i0, 0); i <= std::min(i1, nx); ++i)
                    mesh->move_node(node(i, j, k), original.points[node(i, j, k)]);
    }
};

Grid& grid(Index nx, Index ny, Index nz) {
    static std::map<std::array<Index, 3>, Grid> cache;
    auto [it, fresh] = cache.try_emplace({nx, ny, nz});
    if (fresh) {
        it->second = {nx, ny, nz, nullptr, make_grid(nx, ny, nz)};
        it->second.mesh = std::make_unique<EditableMesh>(it->second.original);
    }
    return it->second;
}

template <class F>
double seconds(F&& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Pillow a 10 x 10 x 10 corner block (1,000 hexes; 300 new hexes).
void BM_Pillow1000(benchmark::State& state) {
    const Index n = static_cast<Index>(state.range(0));
    Grid& g = grid(n, n, n);
    std::vector<Index> block;
    for (Index k = 0; k < 10; ++k)
        for (Index j = 0; j < 10; ++j)
            for (Index i = 0; i < 10; ++i)
                block.push_back(g.hex(i, j, k));
    for (auto _ : state) {
        EditResult r;
        state.SetIterationTime(seconds([&] { r = ops::pillow(*g.mesh, block); }));
        if (!r) {
            state.SkipWithError(r.refusal->reason.c_str());
            break;
        }
        const auto x = ops::extract_sheet(*g.mesh, r.sheet_edge[0], r.sheet_edge[1]);
        if (!x) {
            state.SkipWithError(x.refusal->reason.c_str());
            break;
        }
        g.reset(0, 12, 0, 12, 0, 12);
    }
    state.counters["hexes"] = static_cast<double>(g.mesh->num_live_hexes());
}

// Dice the x-sheet at x = nx/2 (40 x 25 = 1,000 hexes) into two.
void BM_Dice1000(benchmark::State& state) {
    const Index nx = static_cast<Index>(state.range(0));
    Grid& g = grid(nx, 40, 25);
    const Index i = nx / 2;
    for (auto _ : state) {
        EditResult r;
        state.SetIterationTime(seconds(
            [&] { r = ops::dice_sheet(*g.mesh, g.node(i, 0, 0), g.node(i + 1, 0, 0), 2); }));
        if (!r) {
            state.SkipWithError(r.refusal->reason.c_str());
            break;
        }
        const auto x = ops::extract_sheet(*g.mesh, r.sheet_edge[0], r.sheet_edge[1]);
        if (!x) {
            state.SkipWithError(x.refusal->reason.c_str());
            break;
        }
        g.reset(i - 2, i + 3, 0, 40, 0, 25);
    }
    state.counters["hexes"] = static_cast<double>(g.mesh->num_live_hexes());
}

// Extract a 1,000-hex x-sheet (made by dicing, so that the mesh can be restored).
void BM_Extract1000(benchmark::State& state) {
    const Index nx = static_cast<Index>(state.range(0));
    Grid& g = grid(nx, 40, 25);
    const Index i = nx / 2;
    for (auto _ : state) {
        const auto r = ops::dice_sheet(*g.mesh, g.node(i, 0, 0), g.node(i + 1, 0, 0), 2);
        if (!r) {
            state.SkipWithError(r.refusal->reason.c_str());
            break;
        }
        EditResult x;
        state.SetIterationTime(
            seconds([&] { x = ops::extract_sheet(*g.mesh, r.sheet_edge[0], r.sheet_edge[1]); }));
        if (!x) {
            state.SkipWithError(x.refusal->reason.c_str());
            break;
        }
        g.reset(i - 2, i + 3, 0, 40, 0, 25);
    }
    state.counters["hexes"] = static_cast<double>(g.mesh->num_live_hexes());
}

} // namespace

// 22^3 = 10,648 hexes and 100^3 = 1,000,000.
BENCHMARK(BM_Pillow1000)->Arg(22)->Arg(100)->UseManualTime()->Unit(benchmark::kMillisecond);
// 10 x 40 x 25 = 10,000 hexes and 1000 x 40 x 25 = 1,000,000.
BENCHMARK(BM_Dice1000)->Arg(10)->Arg(1000)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Extract1000)->Arg(10)->Arg(1000)->UseManualTime()->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
