// hexmatch collapse IN -o OUT --face N1,N2,N3,N4 --merge N1,N3: collapse the column through a
// quad (Section 2.1, Figure 8).
#include "op_common.hpp"

#include "hexdual/ops/collapse.hpp"

#include <memory>

namespace hexmatch {

Action add_collapse(CLI::App& app) {
    struct Args : OpArgs {
        std::string face, merge;
    };
    auto args = std::make_shared<Args>();
    auto* cmd =
        app.add_subcommand("collapse", "Collapse the dual column through a quad (paper Fig. 8)");
    cmd->footer("In every quad of the column through --face, merges the pair of opposite nodes "
                "that continues the --merge diagonal (paper Section 2.1, Figure 8); the column's "
                "hexes disappear and its two sheets no longer cross. Refused (exit 3) for "
                "self-intersecting columns, merges that break geometric associativity, and merges "
                "that make doublets.\nExample: hexmatch collapse part.vtu -o out.vtu --face "
                "10,11,15,14 --merge 10,15");
    add_op_options(cmd, *args);
    cmd->add_option("--face", args->face, "N1,N2,N3,N4: the four nodes of one quad of the column")
        ->required();
    cmd->add_option("--merge", args->merge, "N1,N3: two opposite nodes of that quad to merge")
        ->required();
    return [args] {
        return run_op("collapse", *args,
                      [&](hexdual::EditableMesh& m, const hexdual::OpOptions& o) {
                          const auto f = parse_ids(args->face, 4, "--face");
                          const auto d = parse_ids(args->merge, 2, "--merge");
                          check_nodes(m, f, "--face");
                          check_nodes(m, d, "--merge");
                          const hexdual::Quad q{f[0], f[1], f[2], f[3]};
                          if (m.hexes_of_face(q).empty())
                              throw hexdual::InputError("--face " + args->face +
                                                        ": these nodes are not a quad of the mesh");
                          return hexdual::ops::collapse_column(m, q, d[0], d[1], o);
                      });
    };
}

} // namespace hexmatch
