// The words and numbers a matching run reports, in one place, so that the CLI, the ParaView
// plugin and a user's program say exactly the same thing.
#pragma once
#include "hexdual/match.hpp"

#include <string>
#include <utility>
#include <vector>

namespace hexdual {

using StepSeconds = std::vector<std::pair<std::string, double>>;

// The report as a JSON object (the CLI's --report file): counts and quality before and after,
// the interface, tolerances, the operations in order, unmatched chords, and seconds per step.
// `seconds` and `total` are the caller's (they may include reading and writing files).
std::string report_json(const MatchReport& report, const std::vector<MatchOperation>& operations,
                        const StepSeconds& seconds, double total, int indent = 2);

// The summary table of a successful run: interface, chords, operations, elements and minimum
// scaled Jacobian before and after. Each line starts with two spaces and ends with a newline.
std::string report_text(const MatchReport& report);

// What to tell the user when matching failed: the reason (with `sides`, e.g. " (A is a.msh, B
// b.msh)", appended), then up to 20 unmatched chords, then what was not written and what to try.
std::string failure_text(const MatchError& error, const std::string& sides,
                         const std::string& nothing_written = "No output was written.");

} // namespace hexdual
