// hexmatch extract IN -o OUT --edge N1,N2: remove the sheet through an edge (Section 2.1, Fig. 5).
#include "op_common.hpp"

#include "hexdual/ops/extract.hpp"

#include <memory>

namespace hexmatch {

Action add_extract(CLI::App& app) {
    struct Args : OpArgs {
        std::string edge;
    };
    auto args = std::make_shared<Args>();
    auto* cmd =
        app.add_subcommand("extract", "Remove the dual sheet through an edge (paper Fig. 5)");
    cmd->footer(
        "Collapses every edge of the sheet through --edge, so its hexes disappear (paper Section "
        "2.1, Figure 5). Refused (exit 3, no output) when merged nodes would leave their surface "
        "or curve, when a doublet or a degenerate hex would result, or when a hex stays inverted "
        "after smoothing.\nExample: hexmatch extract part.exo -o thinner.exo --edge 118,119");
    add_op_options(cmd, *args);
    cmd->add_option("--edge", args->edge,
                    "N1,N2: the two nodes of one edge of the sheet (0-based node ids)")
        ->required();
    return [args] {
        return run_op("extract", *args, [&](hexdual::EditableMesh& m, const hexdual::OpOptions& o) {
            const auto e = parse_ids(args->edge, 2, "--edge");
            check_nodes(m, e, "--edge");
            if (m.hexes_of_edge(e[0], e[1]).empty())
                throw hexdual::InputError("--edge " + args->edge +
                                          ": these nodes are not joined by an edge of the mesh");
            return hexdual::ops::extract_sheet(m, e[0], e[1], o);
        });
    };
}

} // namespace hexmatch
