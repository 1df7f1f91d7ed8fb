// .vtu and legacy .vtk through VTK. Hexes are VTK_HEXAHEDRON cells (VTK_VOXEL is converted);
// VTK_QUAD cells tag boundary surfaces with their CellEntityIds value, as Gmsh writes them.
// Block names and surface names travel as field-data string arrays "id:name".
#include "formats.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellTypes.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkLZ4DataCompressor.h>
#include <vtkLZMADataCompressor.h>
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
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>
#include <vtkZLibDataCompressor.h>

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

void read_names(vtkFieldData* fd, const char* name, std::map<std::int32_t, std::string>& out) {
    auto* arr = fd ? vtkStringArray::SafeDownCast(fd->GetAbstractArray(name)) : nullptr;
    if (!arr)
        return;
    for (vtkIdType i = 0; i < arr->GetNumberOfValues(); ++i) {
        const std::string v = arr->GetValue(i);
        const auto colon = v.find(':');
        if (colon == std::string::npos)
            continue;
        try {
            out[std::stoi(v.substr(0, colon))] = v.substr(colon + 1);
        } catch (const std::exception&) {
            // a malformed entry only loses a name
        }
    }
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

// Reads a cell data array's value for cell c, fast for the usual int arrays.
struct CellValues {
    vtkDataArray* array = nullptr;
    const int* ints = nullptr;
    explicit CellValues(vtkDataArray* a) : array(a) {
        if (auto* ia = vtkIntArray::SafeDownCast(a); ia && ia->GetNumberOfComponents() == 1)
            ints = ia->GetPointer(0);
    }
    explicit operator bool() const { return array != nullptr; }
    std::int32_t operator()(vtkIdType c) const {
        return ints ? ints[c] : static_cast<std::int32_t>(array->GetComponent(c, 0));
    }
};

// Walks the grid's offsets and connectivity arrays directly (32- or 64-bit storage).
template <class Offsets, class Connectivity>
HexMesh cells_from_arrays(vtkUnstructuredGrid* grid, Offsets* off, Connectivity* conn,
                          ReadReport& report) {
    HexMesh mesh;
    const vtkIdType np = grid->GetNumberOfPoints();
    mesh.points.resize(static_cast<std::size_t>(np));
    vtkDataArray* pts = grid->GetPoints() ? grid->GetPoints()->GetData() : nullptr;
    if (auto* d = vtkDoubleArray::SafeDownCast(pts); d && d->GetNumberOfComponents() == 3) {
        const double* p = d->GetPointer(0);
        for (vtkIdType i = 0; i < np; ++i)
            mesh.points[i] = {p[3 * i], p[3 * i + 1], p[3 * i + 2]};
    } else {
        for (vtkIdType i = 0; i < np; ++i) {
            double p[3];
            grid->GetPoint(i, p);
            mesh.points[i] = {p[0], p[1], p[2]};
        }
    }
    const CellValues entity(grid->GetCellData()->GetArray("CellEntityIds"));
    const CellValues block_array(grid->GetCellData()->GetArray("block"));
    const CellValues& block = block_array ? block_array : entity;
    const unsigned char* types = grid->GetCellTypesArray()->GetPointer(0);
    std::map<int, long long> unsupported, skipped;
    const vtkIdType nc = grid->GetNumberOfCells();
    mesh.hexes.reserve(static_cast<std::size_t>(nc));
    mesh.block.reserve(static_cast<std::size_t>(nc));
    const auto* o = off->GetPointer(0);
    const auto* ids = conn->GetPointer(0);
    for (vtkIdType c = 0; c < nc; ++c) {
        const int type = types[c];
        const vtkIdType first = static_cast<vtkIdType>(o[c]);
        const vtkIdType n = static_cast<vtkIdType>(o[c + 1]) - first;
        auto id_at = [&](int k) { return static_cast<Index>(ids[first + k]); };
        if ((type == VTK_HEXAHEDRON || type == VTK_VOXEL) && n == 8) {
            Hex h;
            for (int k = 0; k < 8; ++k)
                h[k] = id_at(k);
            if (type == VTK_VOXEL)
                h = {id_at(0), id_at(1), id_at(3), id_at(2),
                     id_at(4), id_at(5), id_at(7), id_at(6)};
            mesh.add_hex(h, block ? block(c) : 1);
        } else if (type == VTK_QUAD && n == 4) {
            mesh.surface_quads.push_back(
                {{id_at(0), id_at(1), id_at(2), id_at(3)}, entity ? entity(c) : 1});
        } else if (vtkCellTypes::GetDimension(static_cast<unsigned char>(type)) == 3 ||
                   type == VTK_HEXAHEDRON) {
            ++unsupported[type];
        } else {
            ++skipped[type];
        }
    }
    tally_vtk_cells(unsupported, skipped, report);
    read_names(grid->GetFieldData(), "BlockNames", mesh.block_names);
    read_names(grid->GetFieldData(), "SurfaceNames", mesh.surface_names);
    return mesh;
}

HexMesh from_grid(vtkUnstructuredGrid* grid, ReadReport& report) {
    vtkCellArray* cells = grid->GetCells();
    if (!cells || grid->GetNumberOfCells() == 0)
        return {};
    if (!cells->IsValid())
        throw InputError("the cell array is inconsistent (offsets do not match connectivity)");
    if (!grid->GetCellTypesArray() ||
        grid->GetCellTypesArray()->GetNumberOfValues() != grid->GetNumberOfCells())
        throw InputError("the file has a different number of cell types than cells");
    if (cells->IsStorage64Bit())
        return cells_from_arrays(grid, cells->GetOffsetsArray64(), cells->GetConnectivityArray64(),
                                 report);
    return cells_from_arrays(grid, cells->GetOffsetsArray32(), cells->GetConnectivityArray32(),
                             report);
}

// Offsets and connectivity of all cells, hexes first, in 32- or 64-bit storage.
template <class Array>
vtkSmartPointer<vtkCellArray> cell_array(const HexMesh& mesh) {
    const vtkIdType nh = mesh.num_hexes();
    const vtkIdType nq = static_cast<vtkIdType>(mesh.surface_quads.size());
    vtkNew<Array> offsets, conn;
    offsets->SetNumberOfValues(nh + nq + 1);
    conn->SetNumberOfValues(8 * nh + 4 * nq);
    auto* o = offsets->GetPointer(0);
    auto* ids = conn->GetPointer(0);
    vtkIdType at = 0, c = 0;
    for (const auto& h : mesh.hexes) {
        o[c++] = static_cast<typename Array::ValueType>(at);
        for (Index v : h)
            ids[at++] = v;
    }
    for (const auto& sq : mesh.surface_quads) {
        o[c++] = static_cast<typename Array::ValueType>(at);
        for (Index v : sq.nodes)
            ids[at++] = v;
    }
    o[c] = static_cast<typename Array::ValueType>(at);
    auto cells = vtkSmartPointer<vtkCellArray>::New();
    cells->SetData(offsets, conn);
    return cells;
}

// A grid viewing the mesh's coordinates in place (Vec3 is VTK's x,y,z layout): valid while
// `mesh` lives, and only ever read (by the writers).
vtkSmartPointer<vtkUnstructuredGrid> to_grid(const HexMesh& mesh) {
    static_assert(sizeof(Vec3) == 3 * sizeof(double));
    auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
    vtkNew<vtkDoubleArray> coords;
    coords->SetNumberOfComponents(3);
    coords->SetArray(const_cast<double*>(&mesh.points.data()->x), 3 * mesh.num_points(), 1);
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
        types->SetValue(c, VTK_HEXAHEDRON);
        entity->SetValue(c, mesh.block[c]);
    }
    for (vtkIdType q = 0; q < nq; ++q) {
        types->SetValue(nh + q, VTK_QUAD);
        entity->SetValue(nh + q, mesh.surface_quads[q].surface);
    }
    const bool fits32 = 8 * nh + 4 * nq < std::numeric_limits<std::int32_t>::max();
    grid->SetCells(types, fits32 ? cell_array<vtkTypeInt32Array>(mesh)
                                 : cell_array<vtkTypeInt64Array>(mesh));
    grid->GetCellData()->AddArray(entity);
    add_names(grid->GetFieldData(), "BlockNames", mesh.block_names);
    add_names(grid->GetFieldData(), "SurfaceNames", mesh.surface_names);
    return grid;
}

template <class Reader>
vtkUnstructuredGrid* run_reader(Reader* reader, ErrorCollector* errors) {
    reader->AddObserver(vtkCommand::ErrorEvent, errors);
    reader->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, errors);
    reader->Update();
    if (!errors->message.empty())
        throw InputError("not a readable VTK file (" + first_line(errors->message) + ")");
    auto* grid = reader->GetOutput();
    if (!grid)
        throw InputError("not a readable VTK unstructured grid");
    return grid;
}

// Words [start, start + n) of a DataArray as integers, read by VTK's own parser (which bounds
// what it reads by what the file holds); fewer when the array is shorter or not integral.
std::vector<long long> read_words(vtkXMLDataParser* parser, vtkXMLDataElement* array,
                                  long long start, long long n) {
    int type = 0;
    if (!array->GetWordTypeAttribute("type", type))
        return {};
    const std::size_t width = parser->GetWordTypeSize(type);
    if (width == 0 || width > 8 || n <= 0)
        return {};
    std::vector<unsigned char> buffer(static_cast<std::size_t>(n) * width);
    const char* format = array->GetAttribute("format");
    std::size_t got = 0;
    if (format && std::strcmp(format, "appended") == 0) {
        long long offset = 0;
        if (!array->GetScalarAttribute("offset", offset))
            return {};
        got = parser->ReadAppendedData(offset, buffer.data(), static_cast<vtkTypeUInt64>(start),
                                       static_cast<std::size_t>(n), type);
    } else {
        const bool ascii = format && std::strcmp(format, "ascii") == 0;
        got = parser->ReadInlineData(array, ascii, buffer.data(), static_cast<vtkTypeUInt64>(start),
                                     static_cast<std::size_t>(n), type);
    }
    std::vector<long long> out(got);
    auto convert = [&](auto sample) {
        using T = decltype(sample);
        for (std::size_t k = 0; k < got; ++k) {
            T v;
            std::memcpy(&v, buffer.data() + k * sizeof(T), sizeof(T));
            out[k] = static_cast<long long>(v);
        }
    };
    switch (type) {
    case VTK_TYPE_INT8:
        convert(std::int8_t{});
        break;
    case VTK_TYPE_UINT8:
        convert(std::uint8_t{});
        break;
    case VTK_TYPE_INT16:
        convert(std::int16_t{});
        break;
    case VTK_TYPE_UINT16:
        convert(std::uint16_t{});
        break;
    case VTK_TYPE_INT32:
        convert(std::int32_t{});
        break;
    case VTK_TYPE_UINT32:
        convert(std::uint32_t{});
        break;
    case VTK_TYPE_INT64:
        convert(std::int64_t{});
        break;
    case VTK_TYPE_UINT64: // a value above 2^63 becomes negative, and is refused as such
        convert(std::int64_t{});
        break;
    default:
        return {}; // offsets that are not integers: the reader refuses them
    }
    return out;
}

// VTK's XML reader sizes each piece's connectivity array from the piece's last cell offset and
// allocates it unchecked: one damaged offset in a one-cell ASCII file made it allocate
// terabytes and abort the process. So, before a file goes to that reader, each piece's offsets
// (NumberOfCells of them, a count already checked against the file size) are read with VTK's
// own parser, and must rise from 0 with the connectivity array holding as many ids as the last
// one says (read as the one id at that index: nothing is allocated for the rest).
void check_cell_offsets(const std::filesystem::path& file) {
    // The parser reads inline and appended data from this stream after parsing the tags.
    std::ifstream stream(file, std::ios::binary);
    vtkNew<vtkXMLDataParser> parser;
    parser->SetStream(&stream);
    if (!stream || !parser->Parse())
        return; // the reader says what is wrong
    vtkXMLDataElement* root = parser->GetRootElement();
    vtkXMLDataElement* grid = root ? root->FindNestedElementWithName("UnstructuredGrid") : nullptr;
    if (!grid)
        return;
    if (const char* c = root->GetAttribute("compressor")) {
        vtkSmartPointer<vtkDataCompressor> compressor;
        if (std::strcmp(c, "vtkZLibDataCompressor") == 0)
            compressor = vtkSmartPointer<vtkZLibDataCompressor>::New();
        else if (std::strcmp(c, "vtkLZ4DataCompressor") == 0)
            compressor = vtkSmartPointer<vtkLZ4DataCompressor>::New();
        else if (std::strcmp(c, "vtkLZMADataCompressor") == 0)
            compressor = vtkSmartPointer<vtkLZMADataCompressor>::New();
        parser->SetCompressor(compressor);
    }
    int piece = -1;
    for (int i = 0; i < grid->GetNumberOfNestedElements(); ++i) {
        vtkXMLDataElement* p = grid->GetNestedElement(i);
        if (!p->GetName() || std::strcmp(p->GetName(), "Piece") != 0)
            continue;
        ++piece;
        long long cells = 0;
        vtkXMLDataElement* c = p->FindNestedElementWithName("Cells");
        if (!c || !p->GetScalarAttribute("NumberOfCells", cells) || cells <= 0)
            continue;
        vtkXMLDataElement* offsets =
            c->FindNestedElementWithNameAndAttribute("DataArray", "Name", "offsets");
        vtkXMLDataElement* conn =
            c->FindNestedElementWithNameAndAttribute("DataArray", "Name", "connectivity");
        if (!offsets || !conn)
            continue;
        const std::vector<long long> off = read_words(parser, offsets, 0, cells);
        if (static_cast<long long>(off.size()) < cells)
            continue; // a short or non-integral offsets array: the reader refuses it
        const std::string where = "piece " + std::to_string(piece) + ", cell ";
        for (std::size_t k = 0; k < off.size(); ++k)
            if (off[k] < (k ? off[k - 1] : 0))
                throw InputError(where + std::to_string(k) + ": its cell offset " +
                                 std::to_string(off[k]) + " is below the one before it (" +
                                 std::to_string(k ? off[k - 1] : 0) +
                                 "); the offsets array is damaged");
        if (off.back() > 0 && read_words(parser, conn, off.back() - 1, 1).size() != 1)
            throw InputError(where + std::to_string(off.size() - 1) + ": the cell offsets claim " +
                             std::to_string(off.back()) +
                             " connectivity entries, but the connectivity array holds fewer; the "
                             "file is damaged");
    }
}

} // namespace

void tally_vtk_cells(const std::map<int, long long>& unsupported,
                     const std::map<int, long long>& skipped, ReadReport& report) {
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
    silence_vtk();
    vtkNew<ErrorCollector> errors;
    if (format == Format::vtu) {
        if (auto mesh = read_vtu_native(file, report))
            return std::move(*mesh);
        vtkNew<vtkXMLUnstructuredGridReader> reader;
        if (!reader->CanReadFile(file.c_str()))
            throw InputError("not a VTK XML unstructured grid (.vtu) file");
        check_cell_offsets(file);
        reader->SetFileName(file.c_str());
        return from_grid(run_reader(reader.Get(), errors), report);
    }
    return read_legacy_vtk(file, report); // not VTK's reader: it crashes on damaged files
}

void write_vtk(const HexMesh& mesh, const std::filesystem::path& file, Format format) {
    if (format == Format::vtu)
        return write_vtu_native(mesh, file);
    silence_vtk();
    auto grid = to_grid(mesh);
    vtkNew<ErrorCollector> errors;
    int ok = 0;
    if (format == Format::vtu) {
        vtkNew<vtkXMLUnstructuredGridWriter> writer;
        writer->AddObserver(vtkCommand::ErrorEvent, errors);
        writer->SetFileName(file.c_str());
        writer->SetInputData(grid);
        writer->SetDataModeToAppended();
        writer->EncodeAppendedDataOff();
        writer->SetCompressorTypeToLZ4(); // several times faster than zlib; VTK >= 8 reads it
        ok = writer->Write();
    } else {
        vtkNew<vtkUnstructuredGridWriter> writer;
        writer->AddObserver(vtkCommand::ErrorEvent, errors);
        writer->SetFileName(file.c_str());
        writer->SetInputData(grid);
        writer->SetFileTypeToBinary();
        ok = writer->Write();
    }
    if (!ok || !errors->message.empty())
        throw InputError("cannot write " + file.string() + ": " + first_line(errors->message));
}

} // namespace hexdual::io::detail
