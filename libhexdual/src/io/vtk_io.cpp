// Legacy .vtk written through VTK (binary). Hexes are VTK_HEXAHEDRON cells; VTK_QUAD cells tag
// boundary surfaces with their CellEntityIds value, as Gmsh writes them. Block names and
// surface names travel as field-data string arrays "id:name". Both formats are read by
// hexdual's own parsers (vtu_native.cpp, legacy_vtk.cpp).
#include "formats.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellTypes.h> // class names of cell types
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkObject.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTypeInt32Array.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridWriter.h>

#include <array>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

namespace hexdual::io::detail {

namespace {

// Collects VTK's error events instead of letting it print them.
class ErrorCollector : public vtkCommand {
public:
    static ErrorCollector* New() { return new ErrorCollector; }
    void Execute(vtkObject*, unsigned long, void* data) override {
        if (message.empty() && data)
            message = static_cast<const char*>(data);
    }
    std::string message;
};

// VTK's error text is "ERROR: In file, line N\nvtkClass (0x...): what went wrong\n": keep the last.
std::string first_line(const std::string& s) {
    std::string line, last;
    for (char ch : s + "\n") {
        if (ch != '\n') {
            line += ch;
            continue;
        }
        if (!line.empty())
            last = line;
        line.clear();
    }
    if (const auto p = last.find("): "); p != std::string::npos)
        last = last.substr(p + 3);
    return last;
}

// Errors reach the user through InputError, never through VTK's own console output.
class SilentOutputWindow : public vtkOutputWindow {
public:
    static SilentOutputWindow* New();
    vtkTypeMacro(SilentOutputWindow, vtkOutputWindow) void DisplayText(const char*) override {}
};
vtkStandardNewMacro(SilentOutputWindow);

void silence_vtk() {
    [[maybe_unused]] static const bool done = [] {
        vtkNew<SilentOutputWindow> window;
        vtkOutputWindow::SetInstance(window);
        vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
        return true;
    }();
}

void add_names(vtkFieldData* fd, const char* name, const std::map<std::int32_t, std::string>& in) {
    if (in.empty())
        return;
    vtkNew<vtkStringArray> arr;
    arr->SetName(name);
    for (const auto& [id, n] : in)
        arr->InsertNextValue(std::to_string(id) + ":" + n);
    fd->AddArray(arr);
}

// Offsets and connectivity of all cells, hexes first, in 32- or 64-bit storage; with `mid`,
// each cell's corners and then its mid-edge nodes.
template <class Array>
vtkSmartPointer<vtkCellArray> cell_array(const HexMesh& mesh, const MidEdgeNodes* mid) {
    const vtkIdType nh = mesh.num_hexes();
    const vtkIdType nq = static_cast<vtkIdType>(mesh.surface_quads.size());
    vtkNew<Array> offsets, conn;
    offsets->SetNumberOfValues(nh + nq + 1);
    conn->SetNumberOfValues(mid ? 20 * nh + 8 * nq : 8 * nh + 4 * nq);
    auto* o = offsets->GetPointer(0);
    auto* ids = conn->GetPointer(0);
    vtkIdType at = 0, c = 0;
    for (Index h = 0; h < nh; ++h) {
        o[c++] = static_cast<typename Array::ValueType>(at);
        for (Index v : mesh.hexes[h])
            ids[at++] = v;
        if (mid)
            for (Index v : mid->hexes[h])
                ids[at++] = v;
    }
    for (std::size_t q = 0; q < mesh.surface_quads.size(); ++q) {
        o[c++] = static_cast<typename Array::ValueType>(at);
        for (Index v : mesh.surface_quads[q].nodes)
            ids[at++] = v;
        if (mid)
            for (Index v : mid->quads[q])
                ids[at++] = v;
    }
    o[c] = static_cast<typename Array::ValueType>(at);
    auto cells = vtkSmartPointer<vtkCellArray>::New();
    cells->SetData(offsets, conn);
    return cells;
}

// A grid viewing the mesh's coordinates in place (Vec3 is VTK's x,y,z layout): valid while
// `mesh` lives, and only ever read (by the writers). With `mid`, of quadratic cells, the
// coordinates copied.
vtkSmartPointer<vtkUnstructuredGrid> to_grid(const HexMesh& mesh, const MidEdgeNodes* mid) {
    static_assert(sizeof(Vec3) == 3 * sizeof(double));
    auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
    vtkNew<vtkDoubleArray> coords;
    coords->SetNumberOfComponents(3);
    if (mid) {
        coords->SetNumberOfTuples(mesh.num_points() + static_cast<vtkIdType>(mid->points.size()));
        vtkIdType i = 0;
        for (const Array<Vec3>* pts : {&mesh.points, &mid->points})
            for (const Vec3& p : *pts)
                coords->SetTypedTuple(i++, &p.x);
    } else {
        coords->SetArray(const_cast<double*>(&mesh.points.data()->x), 3 * mesh.num_points(), 1);
    }
    vtkNew<vtkPoints> points;
    points->SetData(coords);
    grid->SetPoints(points);

    const vtkIdType nh = mesh.num_hexes();
    const vtkIdType nq = static_cast<vtkIdType>(mesh.surface_quads.size());
    vtkNew<vtkUnsignedCharArray> types;
    types->SetNumberOfValues(nh + nq);
    vtkNew<vtkIntArray> entity;
    entity->SetName("CellEntityIds");
    entity->SetNumberOfValues(nh + nq);
    for (vtkIdType c = 0; c < nh; ++c) {
        types->SetValue(c, mid ? VTK_QUADRATIC_HEXAHEDRON : VTK_HEXAHEDRON);
        entity->SetValue(c, mesh.block[c]);
    }
    for (vtkIdType q = 0; q < nq; ++q) {
        types->SetValue(nh + q, mid ? VTK_QUADRATIC_QUAD : VTK_QUAD);
        entity->SetValue(nh + q, mesh.surface_quads[q].surface);
    }
    const bool fits32 = 20 * nh + 8 * nq < std::numeric_limits<std::int32_t>::max();
    grid->SetCells(types, fits32 ? cell_array<vtkTypeInt32Array>(mesh, mid)
                                 : cell_array<vtkTypeInt64Array>(mesh, mid));
    grid->GetCellData()->AddArray(entity);
    add_names(grid->GetFieldData(), "BlockNames", mesh.block_names);
    add_names(grid->GetFieldData(), "SurfaceNames", mesh.surface_names);
    return grid;
}

} // namespace

int vtk_cell_dimension(long long type) {
    // VTK's cell type ids (vtkCellType.h) and their dimension; -1 where VTK defines none.
    static constexpr std::array<signed char, 82> dim = {
        -1, 0,  0,  1,  1,  2,  2,  2,  2, 2, 3, 3, 3, 3, 3, 3, 3, -1, -1, -1, -1, // 0-20
        1,  2,  2,  3,  3,  3,  3,  2,  3, 2, 3, 3, 3, 2, 1, 2, 3,                 // 21-37
        -1, -1, -1, 3,  3,                                                         // 38-42
        -1, -1, -1, -1, -1, -1, -1, -1,                                            // 43-50
        1,  2,  2,  2,  3,  3,                                                     // 51-56
        -1, -1, -1,                                                                // 57-59
        1,  2,  2,  2,  3,  3,  3,  3,                                             // 60-67
        1,  2,  2,  3,  3,  3,  3,                                                 // 68-74 Lagrange
        1,  2,  2,  3,  3,  3,  3};                                                // 75-81 Bezier
    return type >= 0 && type < static_cast<long long>(dim.size())
               ? dim[static_cast<std::size_t>(type)]
               : -1;
}

void tally_vtk_cells(const std::map<int, long long>& unsupported,
                     const std::map<int, long long>& skipped, ReadReport& report) {
    for (const auto& [type, count] : skipped)
        if (vtk_cell_dimension(type) < 0)
            throw InputError("the file holds " + std::to_string(count) + " cell(s) of type " +
                             std::to_string(type) +
                             ", which VTK does not define (a damaged file?)");
    std::map<std::string, long long> by_name;
    for (const auto& [type, count] : unsupported)
        by_name[vtk_cell_name(type)] += count;
    refuse_non_hex(by_name);
    for (const auto& [type, count] : skipped)
        report.warnings.push_back("skipped " + std::to_string(count) + " " + vtk_cell_name(type) +
                                  " cells");
}

std::string vtk_cell_name(int vtk_type) {
    const char* name = vtkCellTypes::GetClassNameFromTypeId(vtk_type);
    std::string s = name ? name : "cell type " + std::to_string(vtk_type);
    if (s.rfind("vtk", 0) == 0)
        s = s.substr(3);
    return s;
}

HexMesh read_vtk(const std::filesystem::path& file, Format format, ReadReport& report) {
    // Neither is VTK's reader: fuzzing showed both crashing on damaged files.
    if (format == Format::vtu)
        return read_vtu_native(file, report);
    return read_legacy_vtk(file, report);
}

void write_vtk(const HexMesh& mesh, const std::filesystem::path& file, Format format,
               const WriteAhead* ahead, const MidEdgeNodes* mid) {
    if (format == Format::vtu)
        return write_vtu_native(mesh, file, ahead, mid);
    silence_vtk();
    auto grid = to_grid(mesh, mid);
    vtkNew<ErrorCollector> errors;
    vtkNew<vtkUnstructuredGridWriter> writer;
    writer->AddObserver(vtkCommand::ErrorEvent, errors);
    writer->SetFileName(file.c_str());
    writer->SetInputData(grid);
    writer->SetFileTypeToBinary();
    if (!writer->Write() || !errors->message.empty())
        throw InputError("cannot write " + file.string() + ": " + first_line(errors->message));
}

} // namespace hexdual::io::detail
