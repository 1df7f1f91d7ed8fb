// Issue #4 goal: matching a 1M-hex block against a 250k-hex block (a 100x100 against a 70x70
// mapped interface) costs at most twice reading and writing the same files, and the matching
// itself does not grow with the blocks' depth (only `depth` + 3 layers of the side that changes,
// and one of the side that does not, are ever cut out).
#include "hexdual/io.hpp"
#include "hexdual/match.hpp"

#include <benchmark/benchmark.h>

#include <filesystem>
#include <future>
#include <memory>
#include <sstream>

using namespace hexdual;
namespace fs = std::filesystem;

namespace {

// A: n x n x depth_a unit-square columns below z = 0; B: m x m x depth_b above it.
struct Files {
    fs::path a, b, out;
};

Files blocks(Index n, Index depth_a, Index m, Index depth_b) {
    // (std::ostringstream, not operator+: GCC 12 warns falsely about string concatenation.)
    std::ostringstream tag;
    tag << n << 'x' << depth_a << '-' << m << 'x' << depth_b << ".vtu";
    const fs::path dir = fs::temp_directory_path();
    Files f{dir / ("hexmatch-bench-a-" + tag.str()), dir / ("hexmatch-bench-b-" + tag.str()),
            dir / ("hexmatch-bench-out-" + tag.str())};
    if (!fs::exists(f.a))
        io::write(
            make_grid(n, n, depth_a, {1.0 / n, 1.0 / n, 1.0 / n}, {0, 0, -double(depth_a) / n}),
            f.a);
    if (!fs::exists(f.b)) {
        HexMesh b = make_grid(m, m, depth_b, {1.0 / m, 1.0 / m, 1.0 / m});
        for (auto& blk : b.block)
            blk = 2;
        io::write(b, f.b);
    }
    return f;
}

MatchOptions options() {
    MatchOptions o;
    o.modify = Modify::b; // the 1M-hex block stays as it is, like the I-beam of Section 5.2
    o.surface_a = std::to_string(6); // z high (to_string: GCC 12 warns falsely on = "6")
    o.surface_b = std::to_string(5); // z low
    return o;
}

void read_write(benchmark::State& state, const Files& f) {
    for (auto _ : state) {
        const HexMesh a = io::read(f.a);
        const HexMesh b = io::read(f.b);
        io::write(a, f.out);
        io::write(b, f.out);
    }
}

void match_files(benchmark::State& state, const Files& f) {
    for (auto _ : state) {
        // As hexmatch match does: B read on a second thread while A is, and B's own matching
        // work done there (prepare_b) while A is still being read; the .vtu blocks of A (which
        // may not change, and comes first in the output as it was) compressed while the match
        // runs; A is not copied into the result, and the write joins the two.
        MatchOptions o = options();
        HexMesh b;
        auto read_b = std::async(std::launch::async, [&] {
            b = io::read(f.b);
            return prepare_b(b, o);
        });
        const HexMesh a = io::read(f.a);
        PreparedSide b_ready = read_b.get();
        auto ahead =
            std::async(std::launch::async, [&a] { return std::make_unique<io::WriteAhead>(a); });
        o.copy_kept_side = false;
        const MatchResult r = match_interface(a, b, o, std::move(b_ready));
        const auto made = ahead.get();
        io::write(*r.left_out, r.mesh, f.out, {4.1, made.get()});
        state.counters["ops"] = r.report.operations.at("dice") + r.report.operations.at("pillow") +
                                r.report.operations.at("extract");
        state.counters["matching_s"] = r.report.seconds_total;
    }
}

void BM_ReadWrite_1M_250k(benchmark::State& state) {
    read_write(state, blocks(100, 100, 70, 51));
}
BENCHMARK(BM_ReadWrite_1M_250k)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_Match_1M_250k(benchmark::State& state) {
    match_files(state, blocks(100, 100, 70, 51));
}
BENCHMARK(BM_Match_1M_250k)->Unit(benchmark::kMillisecond)->Iterations(1);

// The same interface with blocks a tenth as deep: the matching time should not change.
void BM_Match_shallow(benchmark::State& state) {
    match_files(state, blocks(100, 10, 70, 6));
}
BENCHMARK(BM_Match_shallow)->Unit(benchmark::kMillisecond)->Iterations(1);

// A thin plate (B, 100 x 100 x 4, changing) against a finer face (A, 140 x 140 x 6): B's sheets
// stay within the region it may change, so its 40 + 40 missing chords come from dicing. On two
// mapped faces every planned dice is done in one round; one dice per round of pairing took 80
// rounds.
void BM_Match_thin_plate(benchmark::State& state) {
    match_files(state, blocks(140, 6, 100, 4));
}
BENCHMARK(BM_Match_thin_plate)->Unit(benchmark::kMillisecond)->Iterations(1);

// The other way round: the finer face (B, 140 x 140 x 6) changing gives up its 40 + 40 extra
// chords to a coarser one that stays (A, 100 x 100 x 4). At depth 2 it would give up more chords
// than its region has layers, a layer sheet each (Figure 17), so that attempt stops at once; at
// depth 4 it is changed through, and the sheets go whole, all in one round. (Before both, 78 s
// in the first attempt and 80 rounds of pairing in the second.)
void BM_Match_thinning(benchmark::State& state) {
    match_files(state, blocks(100, 4, 140, 6));
}
BENCHMARK(BM_Match_thinning)->Unit(benchmark::kMillisecond)->Iterations(1);

} // namespace

BENCHMARK_MAIN();
