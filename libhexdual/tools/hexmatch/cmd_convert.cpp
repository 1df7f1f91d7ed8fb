// hexmatch convert IN OUT: any supported format to any other, keeping node order, coordinates,
// blocks and surfaces.
#include "commands.hpp"

#include "hexdual/io.hpp"

#include <iostream>
#include <memory>

namespace hexmatch {

namespace {
struct ConvertArgs {
    std::string in, out;
    InputOptions input;
    OutputOptions output;
};
} // namespace

Action add_convert(CLI::App& app) {
    auto args = std::make_shared<ConvertArgs>();
    auto* cmd =
        app.add_subcommand("convert", "Convert a hex mesh between formats (chosen by extension). "
                                      "The output is written to a temporary file and renamed.");
    cmd->add_option("IN", args->in, "input mesh")->required();
    cmd->add_option("OUT", args->out, "output mesh")->required();
    add_input_options(cmd, args->input);
    add_output_options(cmd, args->output);
    return [args] {
        hexdual::io::check_output(args->out);
        hexdual::CurvedEdges curved;
        const auto mesh = read_input(args->in, args->input, &curved);
        const auto written =
            hexdual::io::write(mesh, args->out, write_options(args->output, nullptr, &curved));
        note_straightened(written);
        if (args->output.quadratic) {
            const std::size_t mid = written.mid_edge_nodes;
            std::cerr << "wrote " << args->out << ": " << mesh.num_points() + mid << " nodes ("
                      << mesh.num_points() << " corners, " << mid << " mid-edge), "
                      << mesh.num_hexes() << " 20-node hexes, " << mesh.surface_quads.size()
                      << " 8-node surface quads\n";
            return Exit::ok;
        }
        std::cerr << "wrote " << args->out << ": " << mesh.num_points() << " nodes, "
                  << mesh.num_hexes() << " hexes, " << mesh.surface_quads.size()
                  << " surface quads\n";
        return Exit::ok;
    };
}

} // namespace hexmatch
