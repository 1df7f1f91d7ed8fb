// hexmatch inflate IN -o OUT --quads FILE [--nme ...]: sheet inflation (paper Section 3).
#include "op_common.hpp"

#include "hexdual/ops/inflate.hpp"

#include <map>
#include <memory>

namespace hexmatch {

namespace {

std::vector<hexdual::Quad> read_quads(const std::string& file) {
    std::vector<hexdual::Quad> quads;
    for (const auto& line : read_id_lines(file)) {
        const auto& v = line.ids;
        if (v.size() != 4)
            throw hexdual::InputError(file + ":" + std::to_string(line.number) +
                                      ": expected the 4 node ids of one quad, got " +
                                      std::to_string(v.size()));
        quads.push_back({v[0], v[1], v[2], v[3]});
    }
    if (quads.empty())
        throw hexdual::InputError(file + ": no quads in the file");
    return quads;
}

} // namespace

Action add_inflate(CLI::App& app) {
    struct Args : OpArgs {
        std::string quads;
        std::string nme;
    };
    auto args = std::make_shared<Args>();
    auto* cmd = app.add_subcommand(
        "inflate", "Inflate a quad set into a new sheet (paper Sec. 3, Figs. 9-10)");
    cmd->footer(
        "Sheet inflation (paper Section 3): a continuous set of interior quads whose boundary lies "
        "on the mesh boundary becomes a new sheet. A manifold set inflates like a pillow. Where "
        "three or four quads of the set share edges (3NMEsets, 4NMEsets), --nme chooses the sheet: "
        "4NMEsets self-intersect (default) or self-touch; 3NMEsets self-touch (default) or both "
        "self-touch and self-intersect. 3NMEsets must pair up, or pair with the boundary, through "
        "a strip of quads; that strip gets two hexes per quad.\nExample: hexmatch inflate part.vtu "
        "-o out.vtu --quads cross.txt --nme self-touch");
    add_op_options(cmd, *args);
    cmd->add_option("--quads", args->quads,
                    "FILE with one quad per line: its 4 node ids (0-based); # starts a comment")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--nme", args->nme,
                    "how every non-manifold edge set inflates: self-intersect (4NMEsets), "
                    "self-touch (either kind) or both (3NMEsets)")
        ->check(CLI::IsMember({"self-intersect", "self-touch", "both"}));
    return [args] {
        return run_op("inflate", *args, [&](hexdual::EditableMesh& m, const hexdual::OpOptions& o) {
            const auto quads = read_quads(args->quads);
            for (const auto& q : quads) {
                check_nodes(m, {q.begin(), q.end()}, args->quads);
                if (m.hexes_of_face(q).empty())
                    throw hexdual::InputError(args->quads + ": " + std::to_string(q[0]) + " " +
                                              std::to_string(q[1]) + " " + std::to_string(q[2]) +
                                              " " + std::to_string(q[3]) +
                                              " is not a quad of the mesh");
            }
            hexdual::ops::InflateOptions opt;
            static const std::map<std::string, hexdual::ops::NmeOption> names = {
                {"self-intersect", hexdual::ops::NmeOption::self_intersect},
                {"self-touch", hexdual::ops::NmeOption::self_touch},
                {"both", hexdual::ops::NmeOption::both}};
            if (!args->nme.empty())
                opt.all = names.at(args->nme);
            return hexdual::ops::inflate_sheet(m, quads, opt, o);
        });
    };
}

} // namespace hexmatch
