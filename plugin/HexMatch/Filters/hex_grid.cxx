// vtkUnstructuredGrid <-> HexMesh (hex_grid.h).
#include "hex_grid.h"

#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCellTypes.h>
#include <vtkDataArray.h>
#include <vtkDataSet.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>

#include <map>

namespace hexmatch_plugin {

using hexdual::Index;

namespace {

void read_names(vtkFieldData* fd, const char* name, std::map<std::int32_t, std::string>& out) {
    auto* arr = fd ? vtkStringArray::SafeDownCast(fd->GetAbstractArray(name)) : nullptr;
    if (!arr)
        return;
    for (vtkIdType i = 0; i < arr->GetNumberOfValues(); ++i) {
        const std::string v = arr->GetValue(i);
        const auto colon = v.find(':');
        if (colon == std::string::npos || colon == 0)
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

std::int32_t value(vtkDataArray* a, vtkIdType c, std::int32_t fallback) {
    return a ? static_cast<std::int32_t>(a->GetComponent(c, 0)) : fallback;
}

} // namespace

hexdual::HexMesh to_hex_mesh(vtkDataSet* grid, const std::string& what, bool linear,
                             hexdual::CurvedEdges* curved) {
    if (!grid)
        throw hexdual::InputError(what + " is not connected: give Match Interface two hex meshes");
    hexdual::HexMesh mesh;
    const vtkIdType np = grid->GetNumberOfPoints();
    mesh.points.resize(static_cast<std::size_t>(np));
    for (vtkIdType i = 0; i < np; ++i) {
        double p[3];
        grid->GetPoint(i, p);
        mesh.points[i] = {p[0], p[1], p[2]};
    }
    vtkDataArray* entity = grid->GetCellData()->GetArray("CellEntityIds");
    vtkDataArray* block = grid->GetCellData()->GetArray("block");
    if (!block)
        block = entity;
    std::map<int, vtkIdType> others; // cell type -> count
    vtkIdType first_other = -1;
    vtkNew<vtkIdList> ids;
    vtkIdType quadratic = 0;
    for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) {
        int type = grid->GetCellType(c);
        vtkIdType nodes = type == VTK_QUAD ? 4 : 8; // as the cell must have
        // Quadratic cells list their corner nodes first, as the linear ones do.
        if (linear) {
            if (type == VTK_QUADRATIC_HEXAHEDRON || type == VTK_TRIQUADRATIC_HEXAHEDRON) {
                nodes = type == VTK_QUADRATIC_HEXAHEDRON ? 20 : 27;
                type = VTK_HEXAHEDRON;
                ++quadratic;
            } else if (type == VTK_QUADRATIC_QUAD || type == VTK_BIQUADRATIC_QUAD) {
                nodes = type == VTK_QUADRATIC_QUAD ? 8 : 9;
                type = VTK_QUAD;
            }
        }
        if (type != VTK_HEXAHEDRON && type != VTK_VOXEL && type != VTK_QUAD) {
            // Vertices and lines (a mesh's feature edges, say) are harmless; volumes and faces of
            // other kinds mean this is not an all-hex mesh.
            if (vtkCellTypes::GetDimension(static_cast<unsigned char>(type)) >= 2) {
                ++others[type];
                if (first_other < 0)
                    first_other = c;
            }
            continue;
        }
        grid->GetCellPoints(c, ids);
        auto id = [&](int k) { return static_cast<Index>(ids->GetId(k)); };
        if (type == VTK_QUAD) {
            if (ids->GetNumberOfIds() == nodes)
                mesh.surface_quads.push_back({{id(0), id(1), id(2), id(3)}, value(entity, c, 1)});
            continue;
        }
        if (ids->GetNumberOfIds() != nodes)
            continue;
        hexdual::Hex h;
        for (int k = 0; k < 8; ++k)
            h[k] = id(k);
        if (type == VTK_VOXEL)
            h = {id(0), id(1), id(3), id(2), id(4), id(5), id(7), id(6)};
        mesh.add_hex(h, value(block, c, 1));
        // (VTK lists a quadratic hex's mid-edge nodes as hexdual::quadratic_hex_edges.)
        for (int e = 0; curved && nodes >= 20 && e < 12; ++e)
            curved->note(mesh.points[h[hexdual::quadratic_hex_edges[e][0]]],
                         mesh.points[h[hexdual::quadratic_hex_edges[e][1]]],
                         mesh.points[id(8 + e)]);
    }
    if (!others.empty()) {
        std::string kinds;
        vtkIdType total = 0;
        for (const auto& [type, n] : others) {
            kinds += (kinds.empty() ? "" : ", ") + std::to_string(n) + " " +
                     vtkCellTypes::GetClassNameFromTypeId(type);
            total += n;
        }
        throw hexdual::InputError(
            what + " is not an all-hex mesh: it has " + std::to_string(total) +
            " cells that are neither hexahedra nor boundary quads (" + kinds +
            "; the first is cell " + std::to_string(first_other) +
            "). Give Match Interface hexahedral meshes only." +
            (others.count(VTK_QUADRATIC_HEXAHEDRON) || others.count(VTK_TRIQUADRATIC_HEXAHEDRON)
                 ? " For quadratic hexes, turn Linear on (Match Interface's advanced "
                   "properties), or run `hexmatch convert --linear IN OUT`: either takes them "
                   "on their corner nodes."
                 : ""));
    }
    if (mesh.hexes.empty())
        throw hexdual::InputError(what + " has no hexahedra (" +
                                  std::to_string(grid->GetNumberOfCells()) +
                                  " cells): give Match Interface two hex meshes");
    if (quadratic > 0)
        (void)hexdual::drop_unused_nodes(mesh);
    read_names(grid->GetFieldData(), "BlockNames", mesh.block_names);
    read_names(grid->GetFieldData(), "SurfaceNames", mesh.surface_names);
    try {
        hexdual::check_indices(mesh);
    } catch (const hexdual::InputError& e) {
        throw hexdual::InputError(what + ": " + e.what());
    }
    return mesh;
}

void to_grid(const hexdual::HexMesh& mesh, vtkUnstructuredGrid* out, bool quadratic,
             const hexdual::CurvedEdges* curved) {
    hexdual::MidEdgeNodes mid;
    if (quadratic)
        mid = hexdual::mid_edge_nodes(mesh, curved);
    vtkNew<vtkDoubleArray> coords;
    coords->SetNumberOfComponents(3);
    coords->SetNumberOfTuples(mesh.num_points() + static_cast<vtkIdType>(mid.points.size()));
    for (Index i = 0; i < mesh.num_points(); ++i) {
        const hexdual::Vec3& p = mesh.points[i];
        coords->SetTypedTuple(i, &p.x);
    }
    for (std::size_t i = 0; i < mid.points.size(); ++i)
        coords->SetTypedTuple(mesh.num_points() + static_cast<vtkIdType>(i), &mid.points[i].x);
    vtkNew<vtkPoints> points;
    points->SetData(coords);
    out->SetPoints(points);
    out->Allocate(mesh.num_hexes());
    vtkNew<vtkIntArray> entity;
    entity->SetName("CellEntityIds");
    entity->SetNumberOfValues(mesh.num_hexes());
    for (Index h = 0; h < mesh.num_hexes(); ++h) {
        vtkIdType ids[20];
        for (int k = 0; k < 8; ++k)
            ids[k] = mesh.hexes[h][k];
        for (int e = 0; quadratic && e < 12; ++e)
            ids[8 + e] = mid.hexes[h][e];
        if (quadratic)
            out->InsertNextCell(VTK_QUADRATIC_HEXAHEDRON, 20, ids);
        else
            out->InsertNextCell(VTK_HEXAHEDRON, 8, ids);
        entity->SetValue(h, mesh.block[h]);
    }
    out->GetCellData()->AddArray(entity);
    add_names(out->GetFieldData(), "BlockNames", mesh.block_names);
    add_names(out->GetFieldData(), "SurfaceNames", mesh.surface_names);
}

} // namespace hexmatch_plugin
