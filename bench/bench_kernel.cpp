// Issue #2 goals on a 100x100x100 structured mesh (1M hexes), single thread:
// topology + all sheets + all columns <= 0.5 s; scaled Jacobian of every hex <= 0.1 s, measured
// next to VTK's vtkMeshQuality; mesh + topology <= 400 bytes per hex.
#include "hexdual/dual.hpp"
#include "hexdual/quality.hpp"
#include "hexdual/topology.hpp"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkMeshQuality.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>

#include <benchmark/benchmark.h>

#include <random>

using namespace hexdual;

namespace {

const HexMesh& grid(Index n) {
    static std::map<Index, HexMesh> cache;
    auto [it, fresh] = cache.try_emplace(n);
    if (fresh) {
        it->second = make_grid(n, n, n);
        std::mt19937 rng(1);
        std::uniform_real_distribution<double> d(-0.2, 0.2);
        for (auto& p : it->second.points)
            p = p + Vec3{d(rng), d(rng), d(rng)};
    }
    return it->second;
}

void BM_TopologySheetsColumns(benchmark::State& state) {
    const HexMesh& m = grid(static_cast<Index>(state.range(0)));
    std::size_t bytes = 0;
    for (auto _ : state) {
        const Topology t(m);
        const SheetSet s = all_sheets(t);
        const ColumnSet c = all_columns(t);
        benchmark::DoNotOptimize(s.count + c.count);
        bytes = t.memory_bytes();
    }
    const double mesh_bytes =
        static_cast<double>(m.points.size() * sizeof(Vec3) + m.hexes.size() * sizeof(Hex) +
                            m.block.size() * sizeof(std::int32_t));
    state.counters["bytes_per_hex"] = (mesh_bytes + static_cast<double>(bytes)) / m.num_hexes();
    state.counters["hexes"] = m.num_hexes();
}
BENCHMARK(BM_TopologySheetsColumns)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond);

void BM_Topology(benchmark::State& state) {
    const HexMesh& m = grid(static_cast<Index>(state.range(0)));
    for (auto _ : state) {
        const Topology t(m);
        benchmark::DoNotOptimize(t.num_edges());
    }
}
BENCHMARK(BM_Topology)->Arg(100)->Unit(benchmark::kMillisecond);

void BM_AllSheets(benchmark::State& state) {
    const HexMesh& m = grid(static_cast<Index>(state.range(0)));
    const Topology t(m);
    for (auto _ : state)
        benchmark::DoNotOptimize(all_sheets(t).count);
}
BENCHMARK(BM_AllSheets)->Arg(100)->Unit(benchmark::kMillisecond);

void BM_AllColumns(benchmark::State& state) {
    const HexMesh& m = grid(static_cast<Index>(state.range(0)));
    const Topology t(m);
    for (auto _ : state)
        benchmark::DoNotOptimize(all_columns(t).count);
}
BENCHMARK(BM_AllColumns)->Arg(100)->Unit(benchmark::kMillisecond);

void BM_ScaledJacobianAllHexes(benchmark::State& state) {
    const HexMesh& m = grid(static_cast<Index>(state.range(0)));
    for (auto _ : state) {
        const QualityStats q = scaled_jacobian_stats(m);
        benchmark::DoNotOptimize(q.min);
    }
}
BENCHMARK(BM_ScaledJacobianAllHexes)->Arg(100)->Unit(benchmark::kMillisecond);

void BM_VtkMeshQualityAllHexes(benchmark::State& state) {
    const HexMesh& m = grid(static_cast<Index>(state.range(0)));
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    points->SetNumberOfPoints(m.num_points());
    for (Index i = 0; i < m.num_points(); ++i)
        points->SetPoint(i, m.points[i].x, m.points[i].y, m.points[i].z);
    vtkNew<vtkUnstructuredGrid> ug;
    ug->SetPoints(points);
    ug->AllocateExact(m.num_hexes(), 8 * m.num_hexes());
    for (const auto& h : m.hexes) {
        vtkIdType ids[8];
        for (int k = 0; k < 8; ++k)
            ids[k] = h[k];
        ug->InsertNextCell(VTK_HEXAHEDRON, 8, ids);
    }
    for (auto _ : state) {
        vtkNew<vtkMeshQuality> q;
        q->SetInputData(ug);
        q->SetHexQualityMeasureToScaledJacobian();
        q->Update();
        benchmark::DoNotOptimize(q->GetOutput()->GetCellData()->GetArray("Quality"));
    }
}
BENCHMARK(BM_VtkMeshQualityAllHexes)->Arg(100)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
