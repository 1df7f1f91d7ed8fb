// Issue #2 goal: reading and writing a 1M-hex .vtu no slower than VTK itself. Ours is VTK's
// reader/writer plus the conversion to and from HexMesh, so the ratio shows that conversion's cost.
#include "hexdual/io.hpp"

#include <vtkNew.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <benchmark/benchmark.h>

#include <filesystem>

using namespace hexdual;
namespace fs = std::filesystem;

namespace {

const fs::path& sample_file() {
    static const fs::path file = [] {
        const fs::path f = fs::temp_directory_path() / "hexdual-bench-100.vtu";
        io::write(make_grid(100, 100, 100), f);
        return f;
    }();
    return file;
}

void BM_ReadVtu_hexdual(benchmark::State& state) {
    for (auto _ : state) {
        const HexMesh m = io::read(sample_file());
        benchmark::DoNotOptimize(m.hexes.data());
    }
}
BENCHMARK(BM_ReadVtu_hexdual)->Unit(benchmark::kMillisecond);

void BM_ReadVtu_VTK(benchmark::State& state) {
    for (auto _ : state) {
        vtkNew<vtkXMLUnstructuredGridReader> r;
        r->SetFileName(sample_file().c_str());
        r->Update();
        benchmark::DoNotOptimize(r->GetOutput()->GetNumberOfCells());
    }
}
BENCHMARK(BM_ReadVtu_VTK)->Unit(benchmark::kMillisecond);

void BM_WriteVtu_hexdual(benchmark::State& state) {
    const HexMesh m = io::read(sample_file());
    const fs::path out = fs::temp_directory_path() / "hexdual-bench-out.vtu";
    for (auto _ : state)
        io::write(m, out);
    fs::remove(out);
}
BENCHMARK(BM_WriteVtu_hexdual)->Unit(benchmark::kMillisecond);

// 20-node hexes (--quadratic): the mid-edge nodes of the million hexes (3,060,300 edges), and
// the .vtu write with them.
void BM_MidEdgeNodes(benchmark::State& state) {
    const HexMesh m = io::read(sample_file());
    for (auto _ : state) {
        const MidEdgeNodes mid = mid_edge_nodes(m);
        benchmark::DoNotOptimize(mid.points.data());
    }
}
BENCHMARK(BM_MidEdgeNodes)->Unit(benchmark::kMillisecond);

void BM_WriteVtuQuadratic_hexdual(benchmark::State& state) {
    const HexMesh m = io::read(sample_file());
    const fs::path out = fs::temp_directory_path() / "hexdual-bench-out-quadratic.vtu";
    io::WriteOptions w;
    w.quadratic = true;
    for (auto _ : state)
        io::write(m, out, w);
    fs::remove(out);
}
BENCHMARK(BM_WriteVtuQuadratic_hexdual)->Unit(benchmark::kMillisecond);

void BM_WriteVtu_VTK(benchmark::State& state) {
    vtkNew<vtkXMLUnstructuredGridReader> r;
    r->SetFileName(sample_file().c_str());
    r->Update();
    const fs::path out = fs::temp_directory_path() / "hexdual-bench-out-vtk.vtu";
    for (auto _ : state) {
        vtkNew<vtkXMLUnstructuredGridWriter> w;
        w->SetInputData(r->GetOutput());
        w->SetFileName(out.c_str());
        w->SetDataModeToAppended();
        w->EncodeAppendedDataOff();
        w->SetCompressorTypeToLZ4(); // the same settings hexdual writes with
        w->Write();
    }
    fs::remove(out);
}
BENCHMARK(BM_WriteVtu_VTK)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
