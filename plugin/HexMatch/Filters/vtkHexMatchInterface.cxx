// Match Interface (vtkHexMatchInterface.h).
#include "vtkHexMatchInterface.h"

#include "hex_grid.h"

#include "hexdual/match.hpp"
#include "hexdual/match_report.hpp"
#include "hexdual/quality.hpp"

#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include <chrono>

vtkStandardNewMacro(vtkHexMatchInterface);

vtkHexMatchInterface::vtkHexMatchInterface() {
    this->SetNumberOfInputPorts(2);
    this->SetNumberOfOutputPorts(1);
}

void vtkHexMatchInterface::PrintSelf(ostream& os, vtkIndent indent) {
    this->Superclass::PrintSelf(os, indent);
    os << indent << "Modify: " << this->Modify << "\n"
       << indent << "Depth: " << this->Depth << "\n"
       << indent << "MaxDepth: " << this->MaxDepth << "\n"
       << indent << "Retry: " << this->Retry << "\n"
       << indent << "AcceptableQuality: " << this->AcceptableQuality << "\n"
       << indent << "Delta: " << this->Delta << "\n"
       << indent << "Gamma: " << this->Gamma << "\n"
       << indent << "Beta: " << this->Beta << "\n"
       << indent << "Smooth: " << this->Smooth << "\n"
       << indent << "FixOrientation: " << this->FixOrientation << "\n"
       << indent << "Linear: " << this->Linear << "\n"
       << indent << "Quadratic: " << this->Quadratic << "\n";
}

int vtkHexMatchInterface::FillInputPortInformation(int, vtkInformation* info) {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
    return 1;
}

namespace {

// What the CLI appends to the library's messages to say which input is A and which is B.
const char* const sides = " (A is InputA, B InputB)";

} // namespace

int vtkHexMatchInterface::RequestData(vtkInformation*, vtkInformationVector** inputs,
                                      vtkInformationVector* outputs) {
    auto* out = vtkUnstructuredGrid::GetData(outputs, 0);
    using namespace hexdual;
    const auto t0 = std::chrono::steady_clock::now();
    try {
        // (Curved edges of quadratic inputs, kept for a quadratic output, as the CLI keeps them.)
        CurvedEdges curved;
        CurvedEdges* keep = this->Quadratic ? &curved : nullptr;
        HexMesh a = hexmatch_plugin::to_hex_mesh(vtkUnstructuredGrid::GetData(inputs[0], 0),
                                                 "InputA", this->Linear != 0, keep);
        HexMesh b = hexmatch_plugin::to_hex_mesh(vtkUnstructuredGrid::GetData(inputs[1], 0),
                                                 "InputB", this->Linear != 0, keep);
        if (this->FixOrientation) {
            fix_mirrored_hexes(a);
            fix_mirrored_hexes(b);
        }
        MatchOptions o;
        o.modify = this->Modify == 1 ? Modify::a : this->Modify == 2 ? Modify::b : Modify::both;
        o.depth = this->Depth;
        o.max_depth = this->Retry ? this->MaxDepth : this->Depth;
        o.one_side_on_failure = this->Retry != 0;
        o.relax_gamma_on_failure = this->Retry != 0;
        o.stop_fruitless_dice_on_failure = this->Retry != 0;
        o.acceptable_quality = this->AcceptableQuality;
        o.delta = this->Delta;
        o.gamma = this->Gamma;
        o.beta = this->Beta;
        o.smooth = this->Smooth != 0;
        o.progress = [this](const std::string& step, double f) {
            this->SetProgressText(step.c_str());
            this->UpdateProgress(f);
        };
        const MatchResult r = match_interface(a, b, o);
        const double total =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

        hexmatch_plugin::to_grid(r.mesh, out, this->Quadratic != 0, &curved);
        const vtkIdType n = r.mesh.num_hexes();
        vtkNew<vtkIntArray> side;
        side->SetName("block");
        side->SetNumberOfValues(n);
        vtkNew<vtkDoubleArray> sj;
        sj->SetName("ScaledJacobian");
        sj->SetNumberOfValues(n);
        vtkNew<vtkUnsignedCharArray> modified;
        modified->SetName("Modified");
        modified->SetNumberOfValues(n);
        for (vtkIdType h = 0; h < n; ++h) {
            side->SetValue(h, r.origin[h] == 'A' ? 1 : 2);
            sj->SetValue(h, scaled_jacobian(r.mesh.corners(static_cast<Index>(h))).value_or(-1));
            modified->SetValue(h, r.modified[h]);
        }
        out->GetCellData()->AddArray(side);
        out->GetCellData()->AddArray(sj);
        out->GetCellData()->AddArray(modified);
        out->GetCellData()->SetActiveScalars("Modified");
        vtkNew<vtkStringArray> json, text;
        json->SetName("MatchReport");
        json->InsertNextValue(report_json(r.report, r.operations, r.report.seconds, total));
        text->SetName("MatchReportText");
        text->InsertNextValue(report_text(r.report));
        out->GetFieldData()->AddArray(json);
        out->GetFieldData()->AddArray(text);
        return 1;
    } catch (const MatchError& e) {
        vtkErrorMacro(<< "Match Interface: " << failure_text(e, sides));
    } catch (const InputError& e) {
        vtkErrorMacro(<< "Match Interface: error: " << e.what() << sides);
    } catch (const std::exception& e) {
        vtkErrorMacro(<< "Match Interface: internal error: " << e.what()
                      << ". Please report it with the two inputs.");
    }
    out->Initialize();
    return 0;
}
