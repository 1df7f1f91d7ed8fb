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
    double msh_version = 4.1;
    InputOptions input;
};
} // namespace

Action add_convert(CLI::App& app) {
    auto args = std::make_shared<ConvertArgs>();
    auto* cmd =
        app.add_subcommand("convert", "Convert a hex mesh between formats (chosen by extension). "
                                      "The output is written to a temporary file and renamed.");
    cmd->add_option("IN", args->in, "input mesh")->required();
    cmd->add_option("OUT", args->out, "output mesh")->required();
    cmd->add_option("--msh-version", args->msh_version, "Gmsh format version to write")
        ->default_val(4.1)
        ->check(CLI::IsMember({2.2, 4.1}));
    add_input_options(cmd, args->input);
    return [args] {
        hexdual::io::check_output(args->out);
        const auto mesh = read_input(args->in, args->input);
        hexdual::io::write(mesh, args->out, {args->msh_version});
        std::cerr << "wrote " << args->out << ": " << mesh.num_points() << " nodes, "
                  << mesh.num_hexes() << " hexes, " << mesh.surface_quads.size()
                  << " surface quads\n";
        return Exit::ok;
    };
}

} // namespace hexmatch
