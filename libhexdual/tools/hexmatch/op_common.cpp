#include "op_common.hpp"

#include "hexdual/dual.hpp"
#include "hexdual/io.hpp"
#include "hexdual/quality.hpp"
#include "hexdual/topology.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>

namespace hexmatch {

using namespace hexdual;

void add_op_options(CLI::App* cmd, OpArgs& args) {
    cmd->add_option("IN", args.in, "input mesh (.vtu .vtk .msh .exo .e); never modified")
        ->required();
    cmd->add_option("-o,--output", args.out, "output mesh; written to a temporary file and renamed")
        ->required();
    cmd->add_flag("--json", args.json,
                  "print counts before and after and the ids of what was created, as JSON on "
                  "stdout");
    cmd->add_flag("--no-smooth", args.no_smooth,
                  "do not smooth the changed region afterwards (new nodes stay where the "
                  "operator put them)");
    add_input_options(cmd, args.input);
    add_output_options(cmd, args.output);
}

namespace {

struct Counts {
    Index nodes = 0, hexes = 0, sheets = 0, self_intersecting = 0, self_touching = 0;
    double min_sj = 0;
};

Counts count(const HexMesh& m) {
    Counts c;
    c.nodes = m.num_points();
    c.hexes = m.num_hexes();
    const Topology t(m);
    const SheetSet s = all_sheets(t);
    c.sheets = s.count;
    c.self_intersecting = s.num_self_intersecting();
    c.self_touching = s.num_self_touching();
    c.min_sj = scaled_jacobian_stats(m).min;
    return c;
}

nlohmann::json to_json(const Counts& c) {
    return {{"nodes", c.nodes},
            {"hexes", c.hexes},
            {"sheets", c.sheets},
            {"self_intersecting_sheets", c.self_intersecting},
            {"self_touching_sheets", c.self_touching},
            {"min_scaled_jacobian", c.min_sj}};
}

std::vector<Index> renumber(const std::vector<Index>& ids, const std::vector<Index>& map) {
    std::vector<Index> out;
    for (Index v : ids)
        if (v >= 0 && v < static_cast<Index>(map.size()) && map[v] >= 0)
            out.push_back(map[v]);
    return out;
}

} // namespace

int run_op(const std::string& name, const OpArgs& args, const Operation& op) {
    const auto t0 = std::chrono::steady_clock::now();
    io::check_output(args.out);
    CurvedEdges curved;
    HexMesh input = read_input(args.in, args.input, &curved);
    const Counts before = count(input);
    EditableMesh mesh(std::move(input));
    OpOptions options;
    options.smooth = !args.no_smooth;
    options.patch_below = 1;
    EditResult r = op(mesh, options);
    if (r.refusal) {
        std::cerr << "hexmatch " << name << ": refused: " << r.refusal->reason << "\n"
                  << "No output was written; " << args.in << " is unchanged.\n";
        return Exit::cannot_match;
    }
    EditableMesh::Numbering num;
    const HexMesh out = mesh.compact(&num);
    note_straightened(io::write(out, args.out, write_options(args.output, nullptr, &curved)));
    const Counts after = count(out);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cerr << "hexmatch " << name << ": " << args.in << " -> " << args.out << "\n"
              << "  hexes  " << before.hexes << " -> " << after.hexes << " ("
              << (after.hexes >= before.hexes ? "+" : "") << after.hexes - before.hexes << ")\n"
              << "  nodes  " << before.nodes << " -> " << after.nodes << "\n"
              << "  sheets " << before.sheets << " -> " << after.sheets << "\n"
              << "  min scaled Jacobian " << before.min_sj << " -> " << after.min_sj
              << (r.quality.smoothed ? " (changed region smoothed)" : " (not smoothed)") << "\n"
              << "  " << secs << " s\n";
    if (after.min_sj <= 0)
        std::cerr << "hexmatch " << name
                  << ": warning: the result has inverted or degenerate hexes; run 'hexmatch "
                     "smooth' on it or 'hexmatch info' to see which.\n";
    if (args.json) {
        nlohmann::json j;
        j["operation"] = name;
        j["input"] = args.in;
        j["output"] = args.out;
        j["before"] = to_json(before);
        j["after"] = to_json(after);
        j["created_hexes"] = renumber(r.created_hexes, num.hex);
        j["changed_hexes"] = renumber(r.changed_hexes, num.hex);
        j["removed_hexes"] = r.removed_hexes; // ids in the input
        j["created_nodes"] = renumber(r.created_nodes, num.node);
        j["merged_nodes"] = r.merged_nodes; // ids in the input
        if (r.sheet_edge[0] >= 0)
            j["sheet_edge"] = renumber({r.sheet_edge[0], r.sheet_edge[1]}, num.node);
        j["smoothed"] = r.quality.smoothed;
        std::cout << j.dump(2) << "\n";
    }
    return Exit::ok;
}

std::optional<Index> parse_id(const std::string& token) {
    try {
        std::size_t used = 0;
        const long v = std::stol(token, &used);
        if (used == token.size() && v >= 0 && v <= 2147483647L)
            return static_cast<Index>(v);
    } catch (const std::exception&) {
    }
    return std::nullopt;
}

std::vector<Index> parse_ids(const std::string& text, std::size_t count,
                             const std::string& option) {
    std::vector<Index> ids;
    std::stringstream ss(text);
    std::string item;
    while (std::getline(ss, item, ',')) {
        const auto v = parse_id(item);
        if (!v)
            throw InputError(option + " " + text + ": '" + item +
                             "' is not a node id (0-based, in the order of the file)");
        ids.push_back(*v);
    }
    if (ids.size() != count)
        throw InputError(option + " " + text + ": expected " + std::to_string(count) +
                         " comma-separated node ids, got " + std::to_string(ids.size()));
    return ids;
}

void check_nodes(const EditableMesh& mesh, const std::vector<Index>& ids,
                 const std::string& option) {
    for (Index v : ids)
        if (v >= mesh.num_nodes())
            throw InputError(option + ": node " + std::to_string(v) +
                             " does not exist; the mesh has " + std::to_string(mesh.num_nodes()) +
                             " nodes, numbered from 0 in the order of the file");
}

std::vector<IdLine> read_id_lines(const std::string& file) {
    std::ifstream in(file);
    if (!in)
        throw InputError(file + ": cannot open the id file");
    std::vector<IdLine> lines;
    std::string line;
    int lineno = 0;
    while (std::getline(in, line)) {
        ++lineno;
        if (auto hash = line.find('#'); hash != std::string::npos)
            line.resize(hash);
        std::stringstream ss(line);
        std::string tok;
        IdLine ids{lineno, {}};
        while (ss >> tok) {
            const auto v = parse_id(tok);
            if (!v)
                throw InputError(file + ":" + std::to_string(lineno) + ": '" + tok +
                                 "' is not an id (non-negative integers, whitespace separated, "
                                 "# starts a comment)");
            ids.ids.push_back(*v);
        }
        if (!ids.ids.empty())
            lines.push_back(std::move(ids));
    }
    return lines;
}

std::vector<Index> read_ids(const std::string& file) {
    std::vector<Index> ids;
    for (const auto& line : read_id_lines(file))
        ids.insert(ids.end(), line.ids.begin(), line.ids.end());
    return ids;
}

} // namespace hexmatch
