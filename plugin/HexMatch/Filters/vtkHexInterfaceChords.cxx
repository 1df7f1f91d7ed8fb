// Interface Chords (vtkHexInterfaceChords.h).
#include "vtkHexInterfaceChords.h"

#include "hex_grid.h"

#include "hexdual/classify.hpp"
#include "hexdual/dual.hpp"
#include "hexdual/match.hpp"
#include "hexdual/match_report.hpp"
#include "hexdual/surface.hpp"
#include "hexdual/topology.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>

vtkStandardNewMacro(vtkHexInterfaceChords);

vtkHexInterfaceChords::vtkHexInterfaceChords() {
    this->SetNumberOfInputPorts(2);
    this->SetNumberOfOutputPorts(1);
}

void vtkHexInterfaceChords::PrintSelf(ostream& os, vtkIndent indent) {
    this->Superclass::PrintSelf(os, indent);
    os << indent << "SurfaceA: " << this->SurfaceA << "\n"
       << indent << "SurfaceB: " << this->SurfaceB << "\n"
       << indent << "Delta: " << this->Delta << "\n"
       << indent << "Gamma: " << this->Gamma << "\n";
}

int vtkHexInterfaceChords::FillInputPortInformation(int port, vtkInformation* info) {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
    if (port == 1)
        info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
    return 1;
}

namespace {

using hexdual::Index;
using hexdual::Vec3;

// Polylines and their cell arrays.
struct Lines {
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> lines;
    vtkNew<vtkIntArray> chord, surface, side, sheet, partner;
    vtkNew<vtkUnsignedCharArray> closed, paired, strict;

    Lines() {
        points->SetDataTypeToDouble();
        chord->SetName("chord");
        surface->SetName("surface");
        side->SetName("side");
        sheet->SetName("sheet");
        partner->SetName("partner");
        closed->SetName("closed");
        paired->SetName("paired");
        strict->SetName("strict");
    }
    void add(const std::vector<Vec3>& polyline) {
        lines->InsertNextCell(static_cast<vtkIdType>(polyline.size()));
        for (const Vec3& p : polyline)
            lines->InsertCellPoint(points->InsertNextPoint(p.x, p.y, p.z));
    }
    void finish(vtkPolyData* out, bool pairs) {
        out->SetPoints(points);
        out->SetLines(lines);
        vtkCellData* cd = out->GetCellData();
        cd->AddArray(chord);
        cd->AddArray(surface);
        cd->AddArray(side);
        cd->AddArray(closed);
        if (pairs) {
            cd->AddArray(paired);
            cd->AddArray(partner);
            cd->AddArray(strict);
        } else {
            cd->AddArray(sheet);
        }
        out->GetCellData()->SetActiveScalars(pairs ? "paired" : "chord");
    }
};

} // namespace

int vtkHexInterfaceChords::RequestData(vtkInformation*, vtkInformationVector** inputs,
                                       vtkInformationVector* outputs) {
    using namespace hexdual;
    auto* out = vtkPolyData::GetData(outputs, 0);
    const bool two = inputs[1]->GetNumberOfInformationObjects() > 0 &&
                     vtkUnstructuredGrid::GetData(inputs[1], 0) != nullptr;
    try {
        // (quadratic hexes on their corners: the chords are those of the corners' quads)
        const HexMesh a = hexmatch_plugin::to_hex_mesh(vtkUnstructuredGrid::GetData(inputs[0], 0),
                                                       two ? "InputA" : "Input", /*linear=*/true);
        Lines L;
        if (!two) {
            const Topology topo(a);
            const Classification cls = classify(a, topo);
            const SheetSet sheets = all_sheets(topo);
            if (this->SurfaceA >= 0 && !std::binary_search(cls.surface_ids.begin(),
                                                           cls.surface_ids.end(), this->SurfaceA)) {
                std::string ids;
                for (const std::int32_t s : cls.surface_ids)
                    ids += (ids.empty() ? "" : ", ") + std::to_string(s);
                throw InputError("surface " + std::to_string(this->SurfaceA) +
                                 " is not a boundary surface of the input (its surfaces: " + ids +
                                 "); set SurfaceA to one of them, or to -1 for all");
            }
            for (const std::int32_t s : cls.surface_ids) {
                if (this->SurfaceA >= 0 && s != this->SurfaceA)
                    continue;
                const SurfaceMesh sm = surface_mesh(a, topo, cls, s);
                const std::vector<Chord> chords = surface_chords(sm, a, topo, &sheets);
                for (std::size_t i = 0; i < chords.size(); ++i) {
                    L.add(chords[i].polyline);
                    L.chord->InsertNextValue(static_cast<int>(i));
                    L.surface->InsertNextValue(s);
                    L.side->InsertNextValue(1);
                    L.closed->InsertNextValue(chords[i].closed ? 1 : 0);
                    L.sheet->InsertNextValue(chords[i].sheet);
                }
            }
            L.finish(out, false);
            return 1;
        }
        const HexMesh b =
            hexmatch_plugin::to_hex_mesh(vtkUnstructuredGrid::GetData(inputs[1], 0), "InputB",
                                         /*linear=*/true);
        MatchOptions o;
        o.delta = this->Delta;
        o.gamma = this->Gamma;
        if (this->SurfaceA >= 0)
            o.surface_a = std::to_string(this->SurfaceA);
        if (this->SurfaceB >= 0)
            o.surface_b = std::to_string(this->SurfaceB);
        const InterfaceChords ic = interface_chords(a, b, o);
        for (int s = 0; s < 2; ++s) {
            const auto& list = s == 0 ? ic.a : ic.b;
            for (std::size_t i = 0; i < list.size(); ++i) {
                L.add(list[i].polyline);
                L.chord->InsertNextValue(static_cast<int>(i));
                L.surface->InsertNextValue(s == 0 ? ic.surface_a : ic.surface_b);
                L.side->InsertNextValue(s + 1);
                L.closed->InsertNextValue(list[i].closed ? 1 : 0);
                L.paired->InsertNextValue(list[i].partner >= 0 ? 1 : 0);
                L.partner->InsertNextValue(list[i].partner);
                L.strict->InsertNextValue(list[i].strict ? 1 : 0);
            }
        }
        L.finish(out, true);
        vtkNew<vtkDoubleArray> tol;
        tol->SetName("tolerances"); // delta, gamma, beta
        tol->SetNumberOfComponents(3);
        tol->InsertNextTuple3(ic.delta, ic.gamma, ic.beta);
        out->GetFieldData()->AddArray(tol);
        return 1;
    } catch (const MatchError& e) {
        vtkErrorMacro(<< "Interface Chords: " << failure_text(e, " (A is InputA, B InputB)", ""));
    } catch (const std::exception& e) {
        vtkErrorMacro(<< "Interface Chords: error: " << e.what());
    }
    out->Initialize();
    return 0;
}
