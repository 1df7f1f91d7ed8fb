// Hex Sheets: the sheets of a hex mesh (paper Section 2), for colouring like the paper's
// figures. Each hex lies on three sheets, one per class of its parallel edges, so the cell array
// `sheet` has three components (the sheet of the hex's i, j and k edges; equal components where a
// sheet crosses itself). `self_intersecting` is 1 on the hexes where a sheet crosses itself,
// `self_touching` 1 on hexes of a self-touching sheet. With SheetId >= 0 only that sheet's hexes
// are output. Field data: `sheets` (the count) and, per sheet id, `sheet_closed`,
// `sheet_self_intersecting` and `sheet_self_touching`.
#pragma once

#include "HexMatchFiltersModule.h"

#include <vtkUnstructuredGridAlgorithm.h>

class HEXMATCHFILTERS_EXPORT vtkHexSheets : public vtkUnstructuredGridAlgorithm {
public:
    static vtkHexSheets* New();
    vtkTypeMacro(vtkHexSheets, vtkUnstructuredGridAlgorithm);
    void PrintSelf(ostream& os, vtkIndent indent) override;

    // -1: every hex; otherwise only the hexes of this sheet.
    vtkSetClampMacro(SheetId, int, -1, VTK_INT_MAX);
    vtkGetMacro(SheetId, int);

protected:
    vtkHexSheets() = default;
    ~vtkHexSheets() override = default;
    int FillInputPortInformation(int port, vtkInformation* info) override;
    int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
    vtkHexSheets(const vtkHexSheets&) = delete;
    void operator=(const vtkHexSheets&) = delete;

    int SheetId = -1;
};
