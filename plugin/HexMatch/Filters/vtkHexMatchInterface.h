// Match Interface: the ParaView face of hexdual::match_interface (paper Section 4). Two hex
// meshes A and B whose touching surfaces do not match go in; one conforming all-hex mesh comes
// out, with cell arrays `block` (1 from A, 2 from B), `ScaledJacobian` and `Modified` (1 for the
// hexes matching created or changed), `CellEntityIds` (the files' block ids), and the report as
// field data (`MatchReport`, JSON; `MatchReportText`, the CLI's table). A refusal is an error
// with the CLI's text, and an empty output.
#pragma once

#include "HexMatchFiltersModule.h"

#include <vtkUnstructuredGridAlgorithm.h>

class HEXMATCHFILTERS_EXPORT vtkHexMatchInterface : public vtkUnstructuredGridAlgorithm {
public:
    static vtkHexMatchInterface* New();
    vtkTypeMacro(vtkHexMatchInterface, vtkUnstructuredGridAlgorithm);
    void PrintSelf(ostream& os, vtkIndent indent) override;

    // Which sides may change: 0 both, 1 only A, 2 only B (the CLI's --modify).
    vtkSetClampMacro(Modify, int, 0, 2);
    vtkGetMacro(Modify, int);
    // Layers of hexes the changes reach, at first (--depth).
    vtkSetClampMacro(Depth, int, 1, 1000);
    vtkGetMacro(Depth, int);
    // When the interface cannot be matched at Depth, the depth is doubled up to this (--max-depth);
    // 0: no limit, until the side that changes is changed through.
    vtkSetClampMacro(MaxDepth, int, 0, 1000);
    vtkGetMacro(MaxDepth, int);
    // Try again when the interface cannot be matched as asked: with Both, with only one side
    // changing (a paved one against a mapped one, else the finer); then deeper, up to MaxDepth
    // (off: the CLI's --no-retry).
    vtkSetMacro(Retry, vtkTypeBool);
    vtkGetMacro(Retry, vtkTypeBool);
    vtkBooleanMacro(Retry, vtkTypeBool);
    // A result whose minimum scaled Jacobian is below this does not end the retries
    // (--acceptable-quality).
    vtkSetClampMacro(AcceptableQuality, double, 0.0, 1.0);
    vtkGetMacro(AcceptableQuality, double);
    // Tolerances as lengths; 0 derives them from the interface's mean edge length h.
    vtkSetClampMacro(Delta, double, 0.0, VTK_DOUBLE_MAX);
    vtkGetMacro(Delta, double);
    vtkSetClampMacro(Gamma, double, 0.0, VTK_DOUBLE_MAX);
    vtkGetMacro(Gamma, double);
    vtkSetClampMacro(Beta, double, 0.0, VTK_DOUBLE_MAX);
    vtkGetMacro(Beta, double);
    // Smooth the changed layers after the operations (the CLI's default; --no-smooth turns off).
    vtkSetMacro(Smooth, vtkTypeBool);
    vtkGetMacro(Smooth, vtkTypeBool);
    vtkBooleanMacro(Smooth, vtkTypeBool);
    // Re-orient mirrored hexes (corners listed in reversed order) instead of refusing them (the
    // CLI's --fix-orientation).
    vtkSetMacro(FixOrientation, vtkTypeBool);
    vtkGetMacro(FixOrientation, vtkTypeBool);
    vtkBooleanMacro(FixOrientation, vtkTypeBool);
    // Take quadratic hexes (20 or 27 nodes) on their corner nodes instead of refusing them (the
    // CLI's --linear); the output is linear unless Quadratic is on.
    vtkSetMacro(Linear, vtkTypeBool);
    vtkGetMacro(Linear, vtkTypeBool);
    vtkBooleanMacro(Linear, vtkTypeBool);
    // Output 20-node hexes, a node at the middle of each edge (the CLI's --quadratic).
    vtkSetMacro(Quadratic, vtkTypeBool);
    vtkGetMacro(Quadratic, vtkTypeBool);
    vtkBooleanMacro(Quadratic, vtkTypeBool);

protected:
    vtkHexMatchInterface();
    ~vtkHexMatchInterface() override = default;
    int FillInputPortInformation(int port, vtkInformation* info) override;
    int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
    vtkHexMatchInterface(const vtkHexMatchInterface&) = delete;
    void operator=(const vtkHexMatchInterface&) = delete;

    int Modify = 0;
    int Depth = 2;
    int MaxDepth = 0;
    vtkTypeBool Retry = 1;
    double AcceptableQuality = 0.3;
    double Delta = 0;
    double Gamma = 0;
    double Beta = 0;
    vtkTypeBool Smooth = 1;
    vtkTypeBool FixOrientation = 0;
    vtkTypeBool Linear = 0;
    vtkTypeBool Quadratic = 0;
};
