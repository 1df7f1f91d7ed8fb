// hexmatch pillow IN -o OUT --hexes FILE: insert a sheet around a shrink set (Section 2.1, Fig. 6).
#include "op_common.hpp"

#include "hexdual/ops/pillow.hpp"

#include <memory>

namespace hexmatch {

Action add_pillow(CLI::App& app) {
    struct Args : OpArgs {
        std::string hexes;
    };
    auto args = std::make_shared<Args>();
    auto* cmd =
        app.add_subcommand("pillow", "Insert a sheet around a shrink set of hexes (paper Fig. 6)");
    cmd->footer(
        "Inserts one new sheet between the shrink set and the rest of the mesh: one new hex per "
        "separating face (paper Section 2.1, Figure 6). Faces on the mesh boundary get none, so "
        "the sheet ends there in new chords; copies of boundary nodes stay on their surface or "
        "curve. Refused (exit 3) when hexes of the set meet only by an edge or a node; the message "
        "lists them.\nExample: hexmatch pillow part.vtu -o pillowed.vtu --hexes corner.txt");
    add_op_options(cmd, *args);
    cmd->add_option("--hexes", args->hexes,
                    "FILE of hex ids (0-based, counting hexahedra in file order), whitespace "
                    "separated; # starts a comment")
        ->required()
        ->check(CLI::ExistingFile);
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
            return hexdual::ops::pillow(m, ids, o);
        });
    };
}

} // namespace hexmatch
