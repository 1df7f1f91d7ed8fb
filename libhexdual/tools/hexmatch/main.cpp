// hexmatch: make non-conforming hex-to-hex interfaces conforming (Staten, Shepherd, Shimada).
#include "commands.hpp"

#include "hexdual/io.hpp"
#include "hexdual/mesh.hpp"

#include <iostream>
#include <map>

int main(int argc, char** argv) {
    // Ctrl-C or a kill while an output is written leaves no temporary file behind.
    hexdual::io::clean_up_on_signals();
    CLI::App app{
        "hexmatch — inspect, convert and match hexahedral meshes.\n"
        "Formats by extension: .vtu .vtk .msh (Gmsh 2.2/4.1) .exo .e (Exodus II).\n"
        "Quadratic (20- and 27-node) hexes are read on their corners with --linear; --quadratic "
        "writes 20-node ones.\n"
        "Node and hex ids are 0-based, in the order of the file (hex ids count hexahedra).\n"
        "Exit codes: 0 success, 2 bad usage or invalid input, 3 interface cannot be "
        "matched or operation refused (nothing written), 1 internal error.",
        "hexmatch"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "hexmatch 0.1.0");
    std::map<const CLI::App*, hexmatch::Action> actions;
    auto add = [&](hexmatch::Action (*adder)(CLI::App&)) {
        auto action = adder(app);
        actions[app.get_subcommands({}).back()] = std::move(action);
    };
    add(hexmatch::add_match);
    add(hexmatch::add_info);
    add(hexmatch::add_convert);
    add(hexmatch::add_extract);
    add(hexmatch::add_pillow);
    add(hexmatch::add_dice);
    add(hexmatch::add_collapse);
    add(hexmatch::add_inflate);
    add(hexmatch::add_smooth);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        std::cerr << "Run 'hexmatch --help' or 'hexmatch SUBCOMMAND --help' for usage.\n";
        return hexmatch::bad_input;
    }
    try {
        for (auto* sub : app.get_subcommands())
            return actions.at(sub)();
        return hexmatch::bad_input;
    } catch (const hexdual::InputError& e) {
        std::cerr << "hexmatch: error: " << e.what() << "\n";
        return hexmatch::bad_input;
    } catch (const std::exception& e) {
        std::cerr << "hexmatch: internal error: " << e.what()
                  << "\nPlease report this with the input file.\n";
        return hexmatch::internal_error;
    }
}
