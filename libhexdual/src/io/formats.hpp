// Internal: one reader and writer per format. Readers fill a HexMesh in file order and throw
// InputError (without the file name, which io::read adds); writers write exactly `file`.
#pragma once

#include "hexdual/io.hpp"

#include <array>
#include <map>
#include <optional>
#include <string>

namespace hexdual::io::detail {

// The edge (of quadratic_hex_edges) of each mid-edge node of a 20- or 27-node hex, as each
// format lists them (nodes 8 to 19): VTK as quadratic_hex_edges; Gmsh (0,1), (0,3), (0,4),
// (1,2), (1,5), (2,3), (2,6), (3,7), (4,5), (4,7), (5,6), (6,7); Exodus II the bottom four,
// then the vertical ones (0,4) ... (3,7), then the top (4,5) ... (7,4).
constexpr std::array<int, 12> vtk_hex20_edges = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
constexpr std::array<int, 12> gmsh_hex20_edges = {0, 3, 8, 1, 9, 2, 10, 11, 4, 7, 5, 6};
constexpr std::array<int, 12> exodus_hex20_edges = {0, 1, 2, 3, 8, 9, 10, 11, 4, 5, 6, 7};

// Notes in report.curved_edges the mid-edge nodes of the quadratic hex h (its corners) that lie
// off their edge's middle: file_mids[i] is the node the file lists 8 + i, on edge order[i].
// (Inline: the Exodus module, which links hexdual_core only, uses it too.)
inline void note_curved_edges(ReadReport& report, const Array<Vec3>& points, const Hex& h,
                              const std::array<Index, 12>& file_mids,
                              const std::array<int, 12>& order) {
    for (int i = 0; i < 12; ++i) {
        const Vec3& a = points[h[quadratic_hex_edges[order[i]][0]]];
        const Vec3& b = points[h[quadratic_hex_edges[order[i]][1]]];
        report.curved_edges.note(a, b, points[file_mids[i]]);
    }
}

HexMesh read_vtk(const std::filesystem::path& file, Format format, ReadReport& report);
// `mid`, if given, makes the hexes 20-node ones and the quads 8-node ones (every writer).
void write_vtk(const HexMesh& mesh, const std::filesystem::path& file, Format format,
               const WriteAhead* ahead = nullptr, const MidEdgeNodes* mid = nullptr);

// .vtu, every layout VTK writes, parsed by hexdual itself (vtu_native.cpp).
HexMesh read_vtu_native(const std::filesystem::path& file, ReadReport& report);
void write_vtu_native(const HexMesh& mesh, const std::filesystem::path& file,
                      const WriteAhead* ahead = nullptr, const MidEdgeNodes* mid = nullptr);
// The mesh of first's nodes, hexes and blocks followed by mesh's (io::write(first, rest));
// `mid` only without `first`.
void write_vtu_native(const HexMesh* first, const HexMesh& mesh, const std::filesystem::path& file,
                      const WriteAhead* ahead, const MidEdgeNodes* mid = nullptr);

// Legacy .vtk, parsed by hexdual itself (legacy_vtk.cpp).
HexMesh read_legacy_vtk(const std::filesystem::path& file, ReadReport& report);

// .msh 2.2 and 4.1, parsed by hexdual itself (msh_native.cpp); written through Gmsh.
HexMesh read_msh_native(const std::filesystem::path& file, ReadReport& report);

// .msh is written through the Gmsh API, whose library brings some 90 others (OpenCASCADE, FLTK,
// MPI, ...), and Exodus II goes through exodusII and netCDF, which bring HDF5 and more: loading
// them at start-up took 0.15 s of every hexmatch command. So gmsh_io.cpp and exodus_io.cpp are
// modules of their own, libhexdual_io_gmsh.so and libhexdual_io_exodus.so, next to
// libhexdual_io.so, which these three load the first time a file of theirs is written (or, for
// Exodus, read) (modules.cpp). (Built into hexdual_io instead when the libraries are static:
// HEXDUAL_IO_MODULES_BUILTIN.)
void write_msh(const HexMesh& mesh, const std::filesystem::path& file, double version,
               const MidEdgeNodes* mid);

HexMesh read_exodus(const std::filesystem::path& file, ReadReport& report);
void write_exodus(const HexMesh& mesh, const std::filesystem::path& file, const MidEdgeNodes* mid);

// What the modules export, by the C names hexdual_io_gmsh_module and hexdual_io_exodus_module
// (declared below, outside the namespace).
struct MshModule {
    void (*write)(const HexMesh& mesh, const std::filesystem::path& file, double version,
                  const MidEdgeNodes* mid);
};
struct ExodusModule {
    HexMesh (*read)(const std::filesystem::path& file, ReadReport& report);
    void (*write)(const HexMesh& mesh, const std::filesystem::path& file, const MidEdgeNodes* mid);
};

// A temporary path in the folder of `target`, with the same extension (writers choose their
// format by it), removed on destruction unless commit() renamed it onto the target.
class AtomicFile {
public:
    explicit AtomicFile(const std::filesystem::path& target);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;
    const std::filesystem::path& temp() const { return temp_; }
    void commit();

private:
    std::filesystem::path target_, temp_;
    std::string temp_name_; // what the signal handler unlinks (see clean_up_on_signals)
    int slot_ = -1;
    bool committed_ = false;
};

std::string vtk_cell_name(int vtk_type);

// VTK's quadratic hexes and quads (corner nodes first, as in the linear ones), and how many
// nodes each has; 0 for any other type.
inline int vtk_quadratic_hex_nodes(long long type) {
    return type == 25 ? 20 : type == 29 ? 27 : 0; // QuadraticHexahedron, TriQuadraticHexahedron
}
inline int vtk_quadratic_quad_nodes(long long type) {
    return type == 23 ? 8 : type == 28 ? 9 : 0; // QuadraticQuad, BiQuadraticQuad
}

// The dimension of a VTK cell type (0 to 3), or -1 for an id VTK does not define. (Not VTK's
// vtkCellTypes::GetDimension, which builds a cell and logs an error for an unknown id.)
int vtk_cell_dimension(long long type);

// Throws the InputError for volume cells that are not linear hexes, by type name and count;
// returns when `counts` is empty. (Inline: the Gmsh and Exodus modules, which do not
// link hexdual_io, need it too.)
inline void refuse_non_hex(const std::map<std::string, long long>& counts) {
    if (counts.empty())
        return;
    std::string what;
    for (const auto& [name, count] : counts)
        what += (what.empty() ? "" : ", ") + std::to_string(count) + " " + name;
    throw InputError("the mesh holds volume cells that are not linear hexahedra (" + what +
                     "); hexmatch works on all-hex meshes only: convert or remove them");
}

// For the VTK readers: refuses the non-hex volume cells counted by VTK type, and notes the
// lower-dimensional cells that were skipped.
void tally_vtk_cells(const std::map<int, long long>& unsupported,
                     const std::map<int, long long>& skipped, ReadReport& report);

} // namespace hexdual::io::detail

// Each module's one export (gmsh_io.cpp, exodus_io.cpp): its table.
extern "C" const hexdual::io::detail::MshModule* hexdual_io_gmsh_module();
extern "C" const hexdual::io::detail::ExodusModule* hexdual_io_exodus_module();
