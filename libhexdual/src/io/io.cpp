#include "formats.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <new>
#include <optional>
#include <stdexcept>

namespace hexdual::io {

namespace fs = std::filesystem;

const char* supported_extensions() {
    return ".vtu, .vtk, .msh, .exo, .e";
}

Format format_of(const fs::path& file) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    if (ext == ".vtu")
        return Format::vtu;
    if (ext == ".vtk")
        return Format::vtk;
    if (ext == ".msh")
        return Format::msh;
    if (ext == ".exo" || ext == ".e" || ext == ".ex2" || ext == ".g")
        return Format::exodus;
    throw InputError(file.string() + ": unknown file type '" + ext + "'; use one of " +
                     supported_extensions());
}

namespace {

// A mesh whose quadratic hexes the reader took on their corner nodes: refused, or (with
// Quadratic::corners) rid of the nodes no hex uses (drop_unused_nodes).
void linear_on_corners(HexMesh& mesh, ReadReport& rep, const ReadOptions& options,
                       const fs::path& file) {
    std::string what;
    for (const auto& [name, count] : rep.quadratic_hexes)
        what += (what.empty() ? "" : ", ") + std::to_string(count) + " " + name;
    if (options.quadratic == Quadratic::refuse)
        throw InputError(file.string() + ": the mesh holds quadratic hexahedra (" + what +
                         "); hexmatch works on linear 8-node hexes. Rerun with --linear to read "
                         "each on its 8 corner nodes, its other nodes dropped (library: "
                         "io::ReadOptions::quadratic = Quadratic::corners)");
    const Dropped dropped = drop_unused_nodes(mesh);
    rep.warnings.push_back(
        "read " + what + " as linear hexes on their corner nodes; " +
        std::to_string(dropped.nodes) + " nodes no hex uses were dropped" +
        (dropped.surface_quads > 0
             ? ", and " + std::to_string(dropped.surface_quads) + " surface quads on such nodes"
             : std::string()));
}

} // namespace

HexMesh read(const fs::path& file, ReadReport* report, const ReadOptions& options) {
    const Format format = format_of(file);
    std::error_code ec;
    if (!fs::exists(file, ec))
        throw InputError(file.string() + ": no such file");
    if (!fs::is_regular_file(file, ec))
        throw InputError(file.string() + ": not a regular file");
    if (std::ifstream probe(file, std::ios::binary); !probe)
        throw InputError(file.string() + ": cannot be opened for reading (check permissions)");
    if (fs::file_size(file, ec) == 0)
        throw InputError(file.string() + ": the file is empty");
    ReadReport local;
    ReadReport& rep = report ? *report : local;
    HexMesh mesh;
    try {
        switch (format) {
        case Format::vtu:
        case Format::vtk:
            mesh = detail::read_vtk(file, format, rep);
            break;
        case Format::msh:
            mesh = detail::read_msh_native(file, rep);
            break;
        case Format::exodus:
            mesh = detail::read_exodus(file, rep);
            break;
        }
        if (mesh.hexes.empty())
            throw InputError("the file holds no hexahedra");
        check_indices(mesh);
    } catch (const InputError& e) {
        throw InputError(file.string() + ": " + e.what());
    } catch (const std::bad_alloc&) {
        throw InputError(file.string() + ": the file declares more data than fits in memory "
                                         "(a corrupt or hostile header?)");
    } catch (const std::length_error&) {
        // A reader library sized a container from a damaged count (VTK's XML parser does).
        throw InputError(file.string() + ": the file declares a size no container can hold "
                                         "(a corrupt or hostile header?)");
    }
    if (!rep.quadratic_hexes.empty())
        linear_on_corners(mesh, rep, options, file);
    if (options.mirrored == Mirrored::refuse) {
        if (const auto m = mirrored_hexes(mesh); !m.empty()) {
            throw InputError(file.string() + ": " + std::to_string(m.size()) + " of " +
                             std::to_string(mesh.num_hexes()) +
                             " hexes are mirrored (corners listed in reversed order: all eight "
                             "corner Jacobians negative): hex " +
                             id_list(m) +
                             ". Rerun with --fix-orientation to re-orient them (library: "
                             "io::ReadOptions::mirrored = Mirrored::fix).");
        }
        return mesh;
    }
    if (options.mirrored == Mirrored::keep)
        return mesh;
    rep.reoriented_hexes = fix_mirrored_hexes(mesh);
    if (!rep.reoriented_hexes.empty())
        rep.warnings.push_back(std::to_string(rep.reoriented_hexes.size()) +
                               " mirrored hexes were re-oriented (corner order reversed)");
    return mesh;
}

WriteReport write(const HexMesh& mesh, const fs::path& file, const WriteOptions& options) {
    const Format format = format_of(file);
    if (options.msh_version != 2.2 && options.msh_version != 4.1)
        throw InputError("Gmsh format version must be 2.2 or 4.1");
    check_indices(mesh);
    detail::AtomicFile out(file);
    std::optional<MidEdgeNodes> mid;
    if (options.quadratic)
        mid = mid_edge_nodes(mesh, options.curved);
    const MidEdgeNodes* m = mid ? &*mid : nullptr;
    switch (format) {
    case Format::vtu:
    case Format::vtk:
        detail::write_vtk(mesh, out.temp(), format, options.ahead, m);
        break;
    case Format::msh:
        detail::write_msh(mesh, out.temp(), options.msh_version, m);
        break;
    case Format::exodus:
        detail::write_exodus(mesh, out.temp(), m);
        break;
    }
    out.commit();
    WriteReport r;
    if (m) {
        r.mid_edge_nodes = m->points.size();
        r.straightened = m->straightened;
    }
    return r;
}

WriteReport write(const HexMesh& first, const HexMesh& rest, const fs::path& file,
                  const WriteOptions& options) {
    if (format_of(file) != Format::vtu || options.quadratic)
        return write(joined(first, rest), file, options);
    if (options.msh_version != 2.2 && options.msh_version != 4.1)
        throw InputError("Gmsh format version must be 2.2 or 4.1");
    check_indices(first);
    check_indices(rest, first.num_points());
    detail::AtomicFile out(file);
    detail::write_vtu_native(&first, rest, out.temp(), options.ahead);
    out.commit();
    return {};
}

} // namespace hexdual::io
