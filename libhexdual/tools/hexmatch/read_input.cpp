// How every subcommand reads its input (mirrored hexes are refused unless --fix-orientation is
// given, quadratic hexes unless --linear is, and what the reader noticed is printed as notes)
// and writes its output.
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
                  "the mesh; the output is linear unless --quadratic is given");
}

void add_output_options(CLI::App* cmd, OutputOptions& options) {
    cmd->add_option("--msh-version", options.msh_version, "Gmsh format version to write")
        ->default_val(4.1)
        ->check(CLI::IsMember({2.2, 4.1}));
    cmd->add_flag("--quadratic", options.quadratic,
                  "write 20-node hexes (and 8-node surface quads), each edge's node at the "
                  "middle of the straight edge, for quadratic elements (Abaqus C3D20, ANSYS "
                  "SOLID186); the corner nodes keep their ids, the mid-edge nodes follow them. "
                  "Where the input had 20- or 27-node hexes (read with --linear), an edge whose "
                  "corners are still where they were gets its node back where it was (a curved "
                  "edge stays curved)");
}

void note_straightened(const hexdual::io::WriteReport& written) {
    if (written.straightened > 0)
        std::cerr << "hexmatch: note: " << written.straightened
                  << " curved mid-edge nodes were written at the middle of their edge: kept "
                     "curved, they would have folded a hex whose other corners matching moved\n";
}

hexdual::io::WriteOptions write_options(const OutputOptions& options,
                                        const hexdual::io::WriteAhead* ahead,
                                        const hexdual::CurvedEdges* curved) {
    hexdual::io::WriteOptions w;
    w.msh_version = options.msh_version;
    w.ahead = ahead;
    w.quadratic = options.quadratic;
    w.curved = curved;
    return w;
}

hexdual::HexMesh read_input(const std::string& file, const InputOptions& input,
                            hexdual::CurvedEdges* curved) {
    hexdual::io::ReadReport rep;
    hexdual::io::ReadOptions options;
    options.mirrored =
        input.fix_orientation ? hexdual::io::Mirrored::fix : hexdual::io::Mirrored::refuse;
    options.quadratic =
        input.linear ? hexdual::io::Quadratic::corners : hexdual::io::Quadratic::refuse;
    hexdual::HexMesh mesh = hexdual::io::read(file, &rep, options);
    if (curved)
        curved->merge(rep.curved_edges);
    // (One write per note: hexmatch match reads its two inputs at once.)
    for (const auto& w : rep.warnings)
        std::cerr << ("hexmatch: note: " + file + ": " + w + "\n");
    return mesh;
}

} // namespace hexmatch
