// How every subcommand reads its input: mirrored hexes are refused unless --fix-orientation is
// given, and what the reader noticed is printed as notes.
#include "commands.hpp"

#include <iostream>

namespace hexmatch {

void add_fix_orientation(CLI::App* cmd, bool& flag) {
    cmd->add_flag("--fix-orientation", flag,
                  "re-orient mirrored hexes (all eight corner Jacobians negative: corners listed "
                  "in reversed order) instead of refusing the mesh; hexes that are only partly "
                  "inverted are still refused");
}

hexdual::HexMesh read_input(const std::string& file, bool fix_orientation) {
    hexdual::io::ReadReport rep;
    hexdual::io::ReadOptions options;
    options.mirrored = fix_orientation ? hexdual::io::Mirrored::fix : hexdual::io::Mirrored::refuse;
    hexdual::HexMesh mesh = hexdual::io::read(file, &rep, options);
    // (One write per note: hexmatch match reads its two inputs at once.)
    for (const auto& w : rep.warnings)
        std::cerr << ("hexmatch: note: " + file + ": " + w + "\n");
    return mesh;
}

} // namespace hexmatch
