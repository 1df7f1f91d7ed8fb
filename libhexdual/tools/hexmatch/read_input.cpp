// How every subcommand reads its input: mirrored hexes are refused unless --fix-orientation is
// given, quadratic hexes unless --linear is, and what the reader noticed is printed as notes.
#include "commands.hpp"

#include <iostream>

namespace hexmatch {

void add_input_options(CLI::App* cmd, InputOptions& options) {
    cmd->add_flag("--fix-orientation", options.fix_orientation,
                  "re-orient mirrored hexes (all eight corner Jacobians negative: corners listed "
                  "in reversed order) instead of refusing the mesh; hexes that are only partly "
                  "inverted are still refused");
    cmd->add_flag("--linear", options.linear,
                  "read quadratic hexes (20 or 27 nodes: Gmsh Hexahedron 20/27, VTK "
                  "QuadraticHexahedron, Exodus HEX20/HEX27) as linear hexes on their 8 corner "
                  "nodes, dropping the mid-edge, mid-face and centre nodes, instead of refusing "
                  "the mesh; the output is linear");
}

hexdual::HexMesh read_input(const std::string& file, const InputOptions& input) {
    hexdual::io::ReadReport rep;
    hexdual::io::ReadOptions options;
    options.mirrored =
        input.fix_orientation ? hexdual::io::Mirrored::fix : hexdual::io::Mirrored::refuse;
    options.quadratic =
        input.linear ? hexdual::io::Quadratic::corners : hexdual::io::Quadratic::refuse;
    hexdual::HexMesh mesh = hexdual::io::read(file, &rep, options);
    // (One write per note: hexmatch match reads its two inputs at once.)
    for (const auto& w : rep.warnings)
        std::cerr << ("hexmatch: note: " + file + ": " + w + "\n");
    return mesh;
}

} // namespace hexmatch
