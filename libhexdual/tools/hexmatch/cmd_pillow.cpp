// hexmatch pillow IN -o OUT --hexes FILE: insert a sheet around a shrink set (Section 2.1, Fig. 6).
#include "op_common.hpp"

#include "hexdual/ops/pillow.hpp"

#include <algorithm>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace hexmatch {

namespace {

// --boundary's surfaces: ids or names of the mesh's boundary surfaces, or "all".
std::vector<std::int32_t> boundary_surfaces(const hexdual::EditableMesh& m,
                                            const std::string& given) {
    const auto& cls = m.classification();
    if (given == "all")
        return cls.surface_ids;
    auto known = [&] {
        std::string list;
        for (const std::int32_t id : cls.surface_ids) {
            list += (list.empty() ? "" : ", ") + std::to_string(id);
            if (const auto it = cls.surface_names.find(id); it != cls.surface_names.end())
                list += " (" + it->second + ")";
        }
        return list;
    };
    std::vector<std::int32_t> out;
    std::stringstream items(given);
    for (std::string item; std::getline(items, item, ',');) {
        std::optional<std::int32_t> found;
        if (const auto id = parse_id(item);
            id && std::binary_search(cls.surface_ids.begin(), cls.surface_ids.end(), *id))
            found = static_cast<std::int32_t>(*id);
        for (const auto& [id, name] : cls.surface_names)
            if (!found && name == item)
                found = id;
        if (!found)
            throw hexdual::InputError("--boundary: the mesh has no boundary surface '" + item +
                                      "'; its surfaces are " + known() +
                                      ". Give ids or names of these, or all.");
        out.push_back(*found);
    }
    return out;
}

} // namespace

Action add_pillow(CLI::App& app) {
    struct Args : OpArgs {
        std::string hexes, boundary;
    };
    auto args = std::make_shared<Args>();
    auto* cmd =
        app.add_subcommand("pillow", "Insert a sheet around a shrink set of hexes (paper Fig. 6)");
    cmd->footer(
        "Inserts one new sheet between the shrink set and the rest of the mesh: one new hex per "
        "separating face (paper Section 2.1, Figure 6). Faces on the mesh boundary get none, so "
        "the sheet ends there in new chords; copies of boundary nodes stay on their surface or "
        "curve. Refused (exit 3) when hexes of the set meet only by an edge or a node; the message "
        "lists them.\n\nWith --boundary, the set's faces on those surfaces get a new hex each "
        "too (boundary pillowing): the sheet runs along the surface inside the set, whose hexes "
        "then no longer touch it, and turns into the mesh where the set's faces there end. It is "
        "the remedy for a hex with two faces on one surface (flat against it, which no node move "
        "can shape): pillow it, or a set around it, along that surface.\n"
        "Example: hexmatch pillow part.vtu -o pillowed.vtu --hexes corner.txt\n"
        "Example: hexmatch pillow part.vtu -o pillowed.vtu --hexes flat.txt --boundary 3");
    add_op_options(cmd, *args);
    cmd->add_option("--hexes", args->hexes,
                    "FILE of hex ids (0-based, counting hexahedra in file order), whitespace "
                    "separated; # starts a comment")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--boundary", args->boundary,
                    "also pillow the set's faces on these boundary surfaces: ids or names, comma "
                    "separated, or all (hexmatch info lists them)");
    return [args] {
        return run_op("pillow", *args, [&](hexdual::EditableMesh& m, const hexdual::OpOptions& o) {
            const auto ids = read_ids(args->hexes);
            if (ids.empty())
                throw hexdual::InputError(args->hexes + ": no hex ids in the file");
            for (auto h : ids)
                if (h >= m.num_hex_slots())
                    throw hexdual::InputError(args->hexes + ": hex " + std::to_string(h) +
                                              " does not exist; the mesh has " +
                                              std::to_string(m.num_hex_slots()) +
                                              " hexes, numbered from 0");
            if (args->boundary.empty())
                return hexdual::ops::pillow(m, ids, o);
            return hexdual::ops::pillow_boundary(m, ids, boundary_surfaces(m, args->boundary), o);
        });
    };
}

} // namespace hexmatch
