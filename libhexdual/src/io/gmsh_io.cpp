// .msh (Gmsh 2.2 and 4.1) written through the Gmsh API: each block a physical volume, each
// surface a physical surface holding 4-node quads; nodes and hexes numbered 1..n in mesh order.
// (Reading is hexdual's own, msh_native.cpp.) This file is the module libhexdual_io_gmsh.so
// (see formats.hpp): write_gmsh is what it exports.
#include "formats.hpp"

#include <gmsh.h>

#include <algorithm>
#include <array>
#include <map>
#include <mutex>
#include <numeric>

namespace hexdual::io::detail {

namespace {

constexpr int gmsh_quad4 = 3, gmsh_hex8 = 5;

// The Gmsh API is one global state: initialise it once, serialise every use.
std::mutex& gmsh_mutex() {
    static std::mutex m;
    return m;
}

bool& gmsh_running() {
    static bool running = false;
    return running;
}

void ensure_gmsh() {
    if (gmsh_running())
        return;
    gmsh::initialize(0, nullptr, false);
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::option::setNumber("General.Verbosity", 0);
    gmsh_running() = true;
}

// After a call that failed, Gmsh (4.8) is not to be trusted with the next: after a file it could
// not open, it read every later one as an empty model for as long as the process ran. So it is
// finalised, and the next use initialises it again.
void restart_gmsh() {
    try {
        gmsh::clear();
        gmsh::finalize();
    } catch (...) {
    }
    gmsh_running() = false;
}

std::string last_gmsh_error(const std::string& fallback) {
    std::string err;
    try {
        gmsh::logger::getLastError(err);
    } catch (...) {
    }
    return err.empty() ? fallback : err;
}

// (Gmsh's 8-node quadrangle lists its edges (0,1), (1,2), (2,3), (3,0), as MidEdgeNodes does;
// its 20-node hexahedron's are in gmsh_hex20_edges.)
constexpr int gmsh_hex20 = 17, gmsh_quad8 = 16;

void write_gmsh(const HexMesh& mesh, const std::filesystem::path& file, double version,
                const MidEdgeNodes* mid) {
    std::lock_guard lock(gmsh_mutex());
    ensure_gmsh();
    gmsh::clear();
    try {
        gmsh::model::add("hexmatch");
        // Gmsh renumbers elements entity by entity when it writes MSH 2.2, so every run of
        // consecutive hexes with one block id gets a volume entity of its own, in mesh order;
        // each block's physical group gathers its runs. Surfaces get one entity each.
        std::vector<std::pair<std::int32_t, std::pair<Index, Index>>> runs; // block, [from, to)
        for (Index h = 0; h < mesh.num_hexes(); ++h)
            if (runs.empty() || runs.back().first != mesh.block[h])
                runs.push_back({mesh.block[h], {h, h + 1}});
            else
                runs.back().second.second = h + 1;
        std::map<std::int32_t, std::vector<int>> block_entities;
        for (std::size_t r = 0; r < runs.size(); ++r) {
            const int ent = static_cast<int>(r) + 1;
            gmsh::model::addDiscreteEntity(3, ent);
            block_entities[runs[r].first].push_back(ent);
        }
        std::vector<std::size_t> tags(mesh.points.size() + (mid ? mid->points.size() : 0));
        std::iota(tags.begin(), tags.end(), std::size_t{1});
        std::vector<double> xyz;
        xyz.reserve(3 * tags.size());
        for (const auto& p : mesh.points)
            xyz.insert(xyz.end(), {p.x, p.y, p.z});
        if (mid)
            for (const auto& p : mid->points)
                xyz.insert(xyz.end(), {p.x, p.y, p.z});
        gmsh::model::mesh::addNodes(3, 1, tags, xyz);
        for (std::size_t r = 0; r < runs.size(); ++r) {
            std::vector<std::size_t> et, en;
            for (Index h = runs[r].second.first; h < runs[r].second.second; ++h) {
                et.push_back(static_cast<std::size_t>(h) + 1);
                for (Index v : mesh.hexes[h])
                    en.push_back(static_cast<std::size_t>(v) + 1);
                if (mid)
                    for (int e : gmsh_hex20_edges)
                        en.push_back(static_cast<std::size_t>(mid->hexes[h][e]) + 1);
            }
            gmsh::model::mesh::addElementsByType(static_cast<int>(r) + 1,
                                                 mid ? gmsh_hex20 : gmsh_hex8, et, en);
        }
        int next_phys = 1;
        for (const auto& [b, ents] : block_entities) {
            // Physical tags must be positive: a block id <= 0 gets the next free tag.
            const int phys = b > 0 ? b : next_phys;
            next_phys = std::max(next_phys, phys + 1);
            gmsh::model::addPhysicalGroup(3, ents, phys);
            if (auto it = mesh.block_names.find(b); it != mesh.block_names.end())
                gmsh::model::setPhysicalName(3, phys, it->second);
        }
        std::map<std::int32_t, int> surface_entity;
        for (const auto& sq : mesh.surface_quads)
            surface_entity.try_emplace(sq.surface, 0);
        int next_entity = 1;
        for (auto& [s, ent] : surface_entity) {
            ent = next_entity++;
            gmsh::model::addDiscreteEntity(2, ent);
        }
        std::size_t element_tag = mesh.hexes.size() + 1;
        next_phys = 1;
        for (const auto& [s, ent] : surface_entity) {
            std::vector<std::size_t> et, en;
            for (std::size_t q = 0; q < mesh.surface_quads.size(); ++q) {
                const SurfaceQuad& sq = mesh.surface_quads[q];
                if (sq.surface != s)
                    continue;
                et.push_back(element_tag++);
                for (Index v : sq.nodes)
                    en.push_back(static_cast<std::size_t>(v) + 1);
                if (mid)
                    for (Index v : mid->quads[q])
                        en.push_back(static_cast<std::size_t>(v) + 1);
            }
            gmsh::model::mesh::addElementsByType(ent, mid ? gmsh_quad8 : gmsh_quad4, et, en);
            const int phys = s > 0 ? s : next_phys;
            next_phys = std::max(next_phys, phys + 1);
            gmsh::model::addPhysicalGroup(2, {ent}, phys);
            if (auto it = mesh.surface_names.find(s); it != mesh.surface_names.end())
                gmsh::model::setPhysicalName(2, phys, it->second);
        }
        gmsh::option::setNumber("Mesh.MshFileVersion", version);
        gmsh::option::setNumber("Mesh.Binary", 1); // exact coordinates
        gmsh::option::setNumber("Mesh.SaveAll", 0);
        gmsh::write(file.string());
    } catch (...) {
        const std::string why = last_gmsh_error("write error");
        restart_gmsh();
        throw InputError("Gmsh could not write " + file.string() + " (" + why + ")");
    }
    gmsh::clear();
}

} // namespace

} // namespace hexdual::io::detail

extern "C" __attribute__((visibility("default"))) const hexdual::io::detail::MshModule*
hexdual_io_gmsh_module() {
    static const hexdual::io::detail::MshModule module{&hexdual::io::detail::write_gmsh};
    return &module;
}
