// .msh (Gmsh 2.2 and 4.1) through the Gmsh API. A block is a physical volume (else a volume
// entity), a surface a physical surface (else a surface entity) holding 4-node quads. Nodes and
// hexes keep their file order: readers sort by tag, the writer numbers them 1..n.
// This file is the module libhexdual_io_gmsh.so (see formats.hpp): read_gmsh and write_gmsh
// are what it exports.
#include "formats.hpp"

#include <gmsh.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <numeric>
#include <sstream>

namespace hexdual::io::detail {

namespace {

constexpr int gmsh_quad4 = 3, gmsh_hex8 = 5;

// The Gmsh API is one global state: initialise it once, serialise every use.
std::mutex& gmsh_mutex() {
    static std::mutex m;
    return m;
}

void ensure_gmsh() {
    static bool initialised = false;
    if (initialised)
        return;
    gmsh::initialize(0, nullptr, false);
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::option::setNumber("General.Verbosity", 0);
    initialised = true;
}

std::string last_gmsh_error(const std::string& fallback) {
    std::string err;
    try {
        gmsh::logger::getLastError(err);
    } catch (...) {
    }
    return err.empty() ? fallback : err;
}

// The physical tag of an entity, or its own tag when it is in no physical group.
int group_of(int dim, int tag, std::map<std::int32_t, std::string>& names) {
    std::vector<int> groups;
    gmsh::model::getPhysicalGroupsForEntity(dim, tag, groups);
    if (groups.empty())
        return tag;
    std::string name;
    gmsh::model::getPhysicalName(dim, groups.front(), name);
    if (!name.empty())
        names[groups.front()] = name;
    return groups.front();
}

HexMesh read_model(ReadReport& report) {
    HexMesh mesh;
    std::vector<std::size_t> node_tags;
    std::vector<double> coords, params;
    gmsh::model::mesh::getNodes(node_tags, coords, params, -1, -1, false, false);
    std::vector<std::size_t> order(node_tags.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return node_tags[a] < node_tags[b]; });
    std::map<std::size_t, Index> index_of;
    mesh.points.resize(node_tags.size());
    for (std::size_t i = 0; i < order.size(); ++i) {
        const std::size_t k = order[i];
        index_of[node_tags[k]] = static_cast<Index>(i);
        mesh.points[i] = {coords[3 * k], coords[3 * k + 1], coords[3 * k + 2]};
    }
    auto node = [&](std::size_t tag) {
        const auto it = index_of.find(tag);
        if (it == index_of.end())
            throw InputError("an element refers to node tag " + std::to_string(tag) +
                             ", which the file does not define");
        return it->second;
    };

    struct TaggedHex {
        std::size_t tag;
        Hex nodes;
        std::int32_t block;
    };
    std::vector<TaggedHex> hexes;
    std::map<std::string, long long> unsupported;
    gmsh::vectorpair volumes, surfaces;
    gmsh::model::getEntities(volumes, 3);
    for (const auto& [dim, tag] : volumes) {
        const int block = group_of(dim, tag, mesh.block_names);
        std::vector<int> types;
        std::vector<std::vector<std::size_t>> etags, enodes;
        gmsh::model::mesh::getElements(types, etags, enodes, dim, tag);
        for (std::size_t t = 0; t < types.size(); ++t) {
            if (types[t] != gmsh_hex8) {
                std::string name;
                int d, order_, nn, np;
                std::vector<double> lc;
                gmsh::model::mesh::getElementProperties(types[t], name, d, order_, nn, lc, np);
                unsupported[name] += static_cast<long long>(etags[t].size());
                continue;
            }
            for (std::size_t e = 0; e < etags[t].size(); ++e) {
                TaggedHex h{etags[t][e], {}, block};
                for (int k = 0; k < 8; ++k)
                    h.nodes[k] = node(enodes[t][8 * e + k]);
                hexes.push_back(h);
            }
        }
    }
    refuse_non_hex(unsupported);
    std::sort(hexes.begin(), hexes.end(),
              [](const TaggedHex& a, const TaggedHex& b) { return a.tag < b.tag; });
    for (const auto& h : hexes)
        mesh.add_hex(h.nodes, h.block);

    gmsh::model::getEntities(surfaces, 2);
    for (const auto& [dim, tag] : surfaces) {
        const int surface = group_of(dim, tag, mesh.surface_names);
        std::vector<int> types;
        std::vector<std::vector<std::size_t>> etags, enodes;
        gmsh::model::mesh::getElements(types, etags, enodes, dim, tag);
        for (std::size_t t = 0; t < types.size(); ++t) {
            if (types[t] != gmsh_quad4) {
                report.warnings.push_back("skipped " + std::to_string(etags[t].size()) +
                                          " non-quad elements on surface " +
                                          std::to_string(surface));
                continue;
            }
            for (std::size_t e = 0; e < etags[t].size(); ++e)
                mesh.surface_quads.push_back(
                    {{node(enodes[t][4 * e]), node(enodes[t][4 * e + 1]),
                      node(enodes[t][4 * e + 2]), node(enodes[t][4 * e + 3])},
                     surface});
        }
    }
    return mesh;
}

// Gmsh sizes its arrays by the counts a section header declares before reading a single entry,
// so a tiny file declaring two billion nodes makes it allocate 32 GB. The counts of $Nodes and
// $Elements (ASCII in 2.2 and in ASCII 4.1; four size_t in binary 4.1) are checked against the
// file size first: every entry takes at least one byte.
void check_declared_counts(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    const auto size = static_cast<unsigned long long>(text.size());
    bool binary41 = false;
    if (const auto f = text.find("$MeshFormat"); f != std::string::npos) {
        std::istringstream line(text.substr(f + 11, 64));
        double version = 0;
        int type = 0;
        line >> version >> type;
        binary41 = version >= 4 && type == 1;
    }
    for (const char* section : {"$Nodes", "$Elements"}) {
        const std::string tag = std::string(section) + "\n";
        const auto at = text.find(tag);
        if (at == std::string::npos)
            continue;
        const std::size_t from = at + tag.size();
        std::vector<unsigned long long> counts; // 2.2: n; 4.1: blocks, n, min tag, max tag
        if (binary41) {
            for (int k = 0; k < 4 && from + 8 * (k + 1) <= text.size(); ++k) {
                unsigned long long v = 0;
                std::memcpy(&v, text.data() + from + 8 * k, 8);
                counts.push_back(v);
            }
        } else {
            std::istringstream line(text.substr(from, 128));
            std::string first;
            std::getline(line, first);
            std::istringstream words(first);
            long double v = 0;
            while (words >> v && counts.size() < 4)
                counts.push_back(v < 0         ? ~0ULL
                                 : v > 1.8e19L ? ~0ULL
                                               : static_cast<unsigned long long>(v));
        }
        const std::size_t n = counts.size() == 1 ? 0 : 1; // which one is the entry count
        for (std::size_t k = 0; k < counts.size() && k < 2; ++k)
            if (counts[k] > size)
                throw InputError(std::string(section) + " declares " + std::to_string(counts[k]) +
                                 (k == n ? " entries" : " entity blocks") + " in a file of " +
                                 std::to_string(size) + " bytes (a corrupt or hostile header)");
        if (counts.size() == 4 && counts[3] > 64 * size + 100000000ULL)
            throw InputError(std::string(section) + " declares tags up to " +
                             std::to_string(counts[3]) + " in a file of " + std::to_string(size) +
                             " bytes (a corrupt or hostile header)");
    }
}

HexMesh read_gmsh(const std::filesystem::path& file, ReadReport& report) {
    check_declared_counts(file);
    std::lock_guard lock(gmsh_mutex());
    ensure_gmsh();
    gmsh::clear();
    try {
        gmsh::open(file.string());
    } catch (...) {
        gmsh::clear();
        throw InputError("not a readable Gmsh mesh (" + last_gmsh_error("parse error") + ")");
    }
    try {
        HexMesh mesh = read_model(report);
        gmsh::clear();
        return mesh;
    } catch (const InputError&) {
        gmsh::clear();
        throw;
    } catch (...) {
        gmsh::clear();
        throw InputError("not a readable Gmsh mesh (" + last_gmsh_error("bad content") + ")");
    }
}

void write_gmsh(const HexMesh& mesh, const std::filesystem::path& file, double version) {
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
        std::vector<std::size_t> tags(mesh.points.size());
        std::iota(tags.begin(), tags.end(), std::size_t{1});
        std::vector<double> xyz;
        xyz.reserve(3 * mesh.points.size());
        for (const auto& p : mesh.points)
            xyz.insert(xyz.end(), {p.x, p.y, p.z});
        gmsh::model::mesh::addNodes(3, 1, tags, xyz);
        for (std::size_t r = 0; r < runs.size(); ++r) {
            std::vector<std::size_t> et, en;
            for (Index h = runs[r].second.first; h < runs[r].second.second; ++h) {
                et.push_back(static_cast<std::size_t>(h) + 1);
                for (Index v : mesh.hexes[h])
                    en.push_back(static_cast<std::size_t>(v) + 1);
            }
            gmsh::model::mesh::addElementsByType(static_cast<int>(r) + 1, gmsh_hex8, et, en);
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
            for (const auto& sq : mesh.surface_quads) {
                if (sq.surface != s)
                    continue;
                et.push_back(element_tag++);
                for (Index v : sq.nodes)
                    en.push_back(static_cast<std::size_t>(v) + 1);
            }
            gmsh::model::mesh::addElementsByType(ent, gmsh_quad4, et, en);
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
        gmsh::clear();
        throw InputError("Gmsh could not write " + file.string() + " (" +
                         last_gmsh_error("write error") + ")");
    }
    gmsh::clear();
}

} // namespace

} // namespace hexdual::io::detail

extern "C" __attribute__((visibility("default"))) const hexdual::io::detail::MshModule*
hexdual_io_gmsh_module() {
    static const hexdual::io::detail::MshModule module{&hexdual::io::detail::read_gmsh,
                                                       &hexdual::io::detail::write_gmsh};
    return &module;
}
