// hexmatch subcommands: each adds itself to the app and returns the action to run when chosen.
#pragma once

#include "hexdual/io.hpp"

#include <CLI/CLI.hpp>

#include <functional>

namespace hexmatch {

// Exit codes (DESIGN.md "Errors").
// cannot_match also covers a refused operator: nothing was written.
enum Exit : int { ok = 0, internal_error = 1, bad_input = 2, cannot_match = 3 };

using Action = std::function<int()>;

// How a subcommand reads its meshes.
struct InputOptions {
    bool fix_orientation = false; // re-orient mirrored hexes instead of refusing the mesh
    bool linear = false;          // quadratic hexes read on their corner nodes
};
// Adds --fix-orientation and --linear to a subcommand that reads meshes.
void add_input_options(CLI::App* cmd, InputOptions& options);
// Reads a mesh: mirrored hexes refused (exit 2) unless fix_orientation, quadratic hexes unless
// linear; notes on stderr. `curved`, if given, gets the curved edges of its quadratic hexes
// (for a 20-node write).
hexdual::HexMesh read_input(const std::string& file, const InputOptions& options,
                            hexdual::CurvedEdges* curved = nullptr);

// How a subcommand writes its mesh.
struct OutputOptions {
    double msh_version = 4.1;
    bool quadratic = false; // 20-node hexes, mid-edge nodes at the middle of each edge
};
// Adds --msh-version and --quadratic to a subcommand that writes a mesh.
void add_output_options(CLI::App* cmd, OutputOptions& options);
hexdual::io::WriteOptions write_options(const OutputOptions& options,
                                        const hexdual::io::WriteAhead* ahead = nullptr,
                                        const hexdual::CurvedEdges* curved = nullptr);

// A note on stderr if a 20-node write put curved nodes at the middle of their edges.
void note_straightened(const hexdual::io::WriteReport& written);

Action add_info(CLI::App& app);
Action add_convert(CLI::App& app);
Action add_extract(CLI::App& app);
Action add_pillow(CLI::App& app);
Action add_dice(CLI::App& app);
Action add_collapse(CLI::App& app);
Action add_inflate(CLI::App& app);
Action add_smooth(CLI::App& app);
Action add_match(CLI::App& app);

} // namespace hexmatch
