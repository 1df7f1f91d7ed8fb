// Interface Chords: the dual of a boundary surface, as polylines (paper Section 2, "Dual on the
// Boundary"; Figures 13, 14). With one input, the chords of its surface `SurfaceA` (-1: of every
// surface), each with cell arrays `chord` (its index on its surface), `surface`, `side` (1),
// `closed` and `sheet` (the sheet it belongs to). With a second input, the chords of the two
// interface surfaces (found as Match Interface finds them, unless named) and how matching pairs
// them before any operation: `side` 1 for A and 2 for B, `paired` (1 or 0), `partner` (the
// paired chord of the other side, -1 if none) and `strict` (paired within delta, Definition 1).
#pragma once

#include "HexMatchFiltersModule.h"

#include <vtkPolyDataAlgorithm.h>

class HEXMATCHFILTERS_EXPORT vtkHexInterfaceChords : public vtkPolyDataAlgorithm {
public:
    static vtkHexInterfaceChords* New();
    vtkTypeMacro(vtkHexInterfaceChords, vtkPolyDataAlgorithm);
    void PrintSelf(ostream& os, vtkIndent indent) override;

    // Surface ids (CellEntityIds of the boundary quads); -1: every surface with one input, the
    // interface found automatically with two.
    vtkSetMacro(SurfaceA, int);
    vtkGetMacro(SurfaceA, int);
    vtkSetMacro(SurfaceB, int);
    vtkGetMacro(SurfaceB, int);
    // Chord equality tolerance of Definition 1 (0: 0.2 h) and of the relaxed pairing (0: 0.75 h).
    vtkSetClampMacro(Delta, double, 0.0, VTK_DOUBLE_MAX);
    vtkGetMacro(Delta, double);
    vtkSetClampMacro(Gamma, double, 0.0, VTK_DOUBLE_MAX);
    vtkGetMacro(Gamma, double);

protected:
    vtkHexInterfaceChords();
    ~vtkHexInterfaceChords() override = default;
    int FillInputPortInformation(int port, vtkInformation* info) override;
    int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
    vtkHexInterfaceChords(const vtkHexInterfaceChords&) = delete;
    void operator=(const vtkHexInterfaceChords&) = delete;

    int SurfaceA = -1;
    int SurfaceB = -1;
    double Delta = 0;
    double Gamma = 0;
};
