// What the operator subcommands (extract, pillow, dice, collapse, inflate, smooth) share: read
// the input, run one operation on an EditableMesh, refuse with exit 3 and no output, or write
// the result (temporary file + rename) and report counts before and after (--json on stdout).
#pragma once

#include "commands.hpp"

#include "hexdual/edit.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace hexmatch {

struct OpArgs {
    std::string in, out;
    bool json = false;
    bool no_smooth = false;
    InputOptions input;
    OutputOptions output;
};

// Adds IN, -o OUT, --json, --no-smooth and --msh-version to cmd.
void add_op_options(CLI::App* cmd, OpArgs& args);

// The operation gets the editable mesh and the options it should pass to the operator.
using Operation =
    std::function<hexdual::EditResult(hexdual::EditableMesh&, const hexdual::OpOptions&)>;

int run_op(const std::string& name, const OpArgs& args, const Operation& op);

// "N1,N2[,...]" -> ids; InputError (exit 2) naming the option when malformed.
std::vector<hexdual::Index> parse_ids(const std::string& text, std::size_t count,
                                      const std::string& option);
// Checks node ids against the mesh; InputError naming the option and the valid range.
void check_nodes(const hexdual::EditableMesh& mesh, const std::vector<hexdual::Index>& ids,
                 const std::string& option);
// One non-negative id; nullopt if `token` is not one.
std::optional<hexdual::Index> parse_id(const std::string& token);
// The ids on each non-empty line of a file (whitespace separated, # starts a comment);
// InputError naming the file and line of anything that is not an id.
struct IdLine {
    int number = 0;
    std::vector<hexdual::Index> ids;
};
std::vector<IdLine> read_id_lines(const std::string& file);
// All of them, in order.
std::vector<hexdual::Index> read_ids(const std::string& file);

} // namespace hexmatch
