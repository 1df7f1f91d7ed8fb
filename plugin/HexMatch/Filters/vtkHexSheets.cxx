// Hex Sheets (vtkHexSheets.h).
#include "vtkHexSheets.h"

#include "hex_grid.h"

#include "hexdual/dual.hpp"
#include "hexdual/hex_tables.hpp"
#include "hexdual/topology.hpp"

#include <vtkCellData.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

vtkStandardNewMacro(vtkHexSheets);

void vtkHexSheets::PrintSelf(ostream& os, vtkIndent indent) {
    this->Superclass::PrintSelf(os, indent);
    os << indent << "SheetId: " << this->SheetId << "\n";
}

int vtkHexSheets::FillInputPortInformation(int, vtkInformation* info) {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
    return 1;
}

namespace {

template <class T>
vtkNew<vtkUnsignedCharArray> per_sheet(const char* name, const T& flags) {
    vtkNew<vtkUnsignedCharArray> a;
    a->SetName(name);
    a->SetNumberOfValues(static_cast<vtkIdType>(flags.size()));
    for (std::size_t s = 0; s < flags.size(); ++s)
        a->SetValue(static_cast<vtkIdType>(s), flags[s] ? 1 : 0);
    return a;
}

} // namespace

int vtkHexSheets::RequestData(vtkInformation*, vtkInformationVector** inputs,
                              vtkInformationVector* outputs) {
    using namespace hexdual;
    auto* out = vtkUnstructuredGrid::GetData(outputs, 0);
    try {
        // (quadratic hexes on their corners, which alone make the dual, as hexmatch info does)
        HexMesh mesh = hexmatch_plugin::to_hex_mesh(vtkUnstructuredGrid::GetData(inputs[0], 0),
                                                    "Input", /*linear=*/true);
        const Topology topo(mesh);
        this->UpdateProgress(0.3);
        const SheetSet sheets = all_sheets(topo);
        this->UpdateProgress(0.8);
        if (this->SheetId >= sheets.count) {
            vtkErrorMacro(<< "Hex Sheets: SheetId " << this->SheetId
                          << " does not exist: the mesh has " << sheets.count
                          << " sheets (ids 0 to " << sheets.count - 1 << ")");
            out->Initialize();
            return 0;
        }
        // The hexes to output, and each one's three sheets.
        std::vector<std::array<Index, 3>> of(mesh.num_hexes());
        HexMesh kept =
            this->SheetId < 0 ? HexMesh{} : HexMesh{mesh.points, {}, {}, {}, mesh.block_names, {}};
        std::vector<Index> keep;
        for (Index h = 0; h < mesh.num_hexes(); ++h) {
            for (int e = 0; e < 12; e += 1)
                of[h][hex::edge_class(e)] = sheets.edge_sheet[topo.hex_edges(h)[e]];
            if (this->SheetId < 0 || of[h][0] == this->SheetId || of[h][1] == this->SheetId ||
                of[h][2] == this->SheetId)
                keep.push_back(h);
        }
        if (this->SheetId >= 0) {
            for (Index h : keep)
                kept.add_hex(mesh.hexes[h], mesh.block[h]);
            mesh = std::move(kept);
        }
        hexmatch_plugin::to_grid(mesh, out);
        const auto n = static_cast<vtkIdType>(keep.size());
        vtkNew<vtkIntArray> sheet;
        sheet->SetName("sheet");
        sheet->SetNumberOfComponents(3);
        sheet->SetComponentName(0, "i");
        sheet->SetComponentName(1, "j");
        sheet->SetComponentName(2, "k");
        sheet->SetNumberOfTuples(n);
        vtkNew<vtkUnsignedCharArray> crossing, touching;
        crossing->SetName("self_intersecting");
        crossing->SetNumberOfValues(n);
        touching->SetName("self_touching");
        touching->SetNumberOfValues(n);
        for (vtkIdType i = 0; i < n; ++i) {
            const auto& s = of[keep[i]];
            for (int c = 0; c < 3; ++c)
                sheet->SetTypedComponent(i, c, s[c]);
            // Where a sheet crosses itself, one hex holds two of its edge classes.
            crossing->SetValue(i, s[0] == s[1] || s[1] == s[2] || s[0] == s[2] ? 1 : 0);
            touching->SetValue(i, sheets.self_touching[s[0]] || sheets.self_touching[s[1]] ||
                                          sheets.self_touching[s[2]]
                                      ? 1
                                      : 0);
        }
        out->GetCellData()->AddArray(sheet);
        out->GetCellData()->AddArray(crossing);
        out->GetCellData()->AddArray(touching);
        out->GetCellData()->SetActiveScalars("sheet");
        vtkNew<vtkIntArray> count;
        count->SetName("sheets");
        count->InsertNextValue(sheets.count);
        out->GetFieldData()->AddArray(count);
        out->GetFieldData()->AddArray(per_sheet("sheet_closed", sheets.closed));
        out->GetFieldData()->AddArray(
            per_sheet("sheet_self_intersecting", sheets.self_intersecting));
        out->GetFieldData()->AddArray(per_sheet("sheet_self_touching", sheets.self_touching));
        return 1;
    } catch (const std::exception& e) {
        vtkErrorMacro(<< "Hex Sheets: error: " << e.what());
    }
    out->Initialize();
    return 0;
}
