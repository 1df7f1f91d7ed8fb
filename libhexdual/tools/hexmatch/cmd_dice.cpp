// hexmatch dice IN -o OUT --edge N1,N2 [--copies K]: split a sheet into K (Section 2.1, Fig. 7).
#include "op_common.hpp"

#include "hexdual/ops/dice.hpp"

#include <memory>

namespace hexmatch {

Action add_dice(CLI::App& app) {
    struct Args : OpArgs {
        std::string edge;
        int copies = 2;
    };
    auto args = std::make_shared<Args>();
    auto* cmd = app.add_subcommand("dice", "Split a sheet into K parallel sheets (paper Fig. 7)");
    cmd->footer("Splits each edge of the sheet through --edge into K (paper Section 2.1, Figure "
                "7): adds (K-1) hexes per hex of the sheet, placed by each hex's trilinear map; "
                "new boundary nodes stay on their curve or surface.\nExample: hexmatch dice "
                "part.msh -o finer.msh --edge 4,5 --copies 3");
    add_op_options(cmd, *args);
    cmd->add_option("--edge", args->edge, "N1,N2: the two nodes of one edge of the sheet")
        ->required();
    cmd->add_option("--copies", args->copies, "K, the number of sheets to make of it")
        ->default_val(2)
        ->check(CLI::Range(2, 64));
    return [args] {
        return run_op("dice", *args, [&](hexdual::EditableMesh& m, const hexdual::OpOptions& o) {
            const auto e = parse_ids(args->edge, 2, "--edge");
            check_nodes(m, e, "--edge");
            if (m.hexes_of_edge(e[0], e[1]).empty())
                throw hexdual::InputError("--edge " + args->edge +
                                          ": these nodes are not joined by an edge of the mesh");
            return hexdual::ops::dice_sheet(m, e[0], e[1], args->copies, o);
        });
    };
}

} // namespace hexmatch
