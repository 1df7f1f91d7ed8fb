// hexmatch subcommands: each adds itself to the app and returns the action to run when chosen.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace hexmatch {

// Exit codes (DESIGN.md "Errors").
enum Exit : int { ok = 0, internal_error = 1, bad_input = 2, cannot_match = 3 };

using Action = std::function<int()>;

Action add_info(CLI::App& app);
Action add_convert(CLI::App& app);

} // namespace hexmatch
