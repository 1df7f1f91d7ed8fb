// Our scaled Jacobian against VTK's vtkMeshQuality (Verdict) on randomly perturbed hexes, with
// double-precision points: the two must agree to 1e-12 on every hex.
#include "hexdual/quality.hpp"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkMeshQuality.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>

#include <gtest/gtest.h>

#include <random>

using namespace hexdual;

TEST(ScaledJacobianVsVtk, AgreesOnTwoThousandPerturbedHexesTo1e12) {
    const int n = 2000;
    std::mt19937 rng(2024);
    std::uniform_real_distribution<double> jitter(-0.35, 0.35), scale(0.2, 5.0);
    const std::array<Vec3, 8> cube = {
        {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}};
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    vtkNew<vtkUnstructuredGrid> grid;
    std::vector<std::array<Vec3, 8>> hexes;
    for (int h = 0; h < n; ++h) {
        const double sx = scale(rng), sy = scale(rng), sz = scale(rng);
        std::array<Vec3, 8> c;
        vtkIdType ids[8];
        for (int k = 0; k < 8; ++k) {
            c[k] = {sx * (cube[k].x + jitter(rng)), sy * (cube[k].y + jitter(rng)),
                    sz * (cube[k].z + jitter(rng))};
            ids[k] = points->InsertNextPoint(c[k].x, c[k].y, c[k].z);
        }
        grid->InsertNextCell(VTK_HEXAHEDRON, 8, ids);
        hexes.push_back(c);
    }
    grid->SetPoints(points);
    vtkNew<vtkMeshQuality> quality;
    quality->SetInputData(grid);
    quality->SetHexQualityMeasureToScaledJacobian();
    quality->Update();
    vtkDataArray* q = quality->GetOutput()->GetCellData()->GetArray("Quality");
    ASSERT_NE(q, nullptr);
    int inverted = 0;
    for (int h = 0; h < n; ++h) {
        const double ours = scaled_jacobian(hexes[h]).value();
        EXPECT_NEAR(ours, q->GetTuple1(h), 1e-12) << "hex " << h;
        inverted += ours <= 0;
    }
    // The perturbation is strong enough that the comparison covers inverted hexes too.
    EXPECT_GT(inverted, 0);
    EXPECT_LT(inverted, n);
}

TEST(ScaledJacobianVsVtk, VerdictsSentinelIsOurDegenerate) {
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    std::array<Vec3, 8> c = {
        {{0, 0, 0}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}};
    vtkIdType ids[8];
    for (int k = 0; k < 8; ++k)
        ids[k] = points->InsertNextPoint(c[k].x, c[k].y, c[k].z);
    vtkNew<vtkUnstructuredGrid> grid;
    grid->SetPoints(points);
    grid->InsertNextCell(VTK_HEXAHEDRON, 8, ids);
    vtkNew<vtkMeshQuality> quality;
    quality->SetInputData(grid);
    quality->SetHexQualityMeasureToScaledJacobian();
    quality->Update();
    EXPECT_GE(quality->GetOutput()->GetCellData()->GetArray("Quality")->GetTuple1(0), 1e29);
    EXPECT_FALSE(scaled_jacobian(c).has_value());
}
