// hexmatch info FILE [--json]: what the mesh is made of, in the paper's dual terms.
#include "commands.hpp"

#include "hexdual/io.hpp"
#include "hexdual/summary.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <memory>

namespace hexmatch {

namespace {

struct InfoArgs {
    std::string file;
    bool json = false;
    double feature_angle = 30;
};

nlohmann::json to_json(const hexdual::MeshSummary& s, const std::string& file,
                       const hexdual::io::ReadReport& rep) {
    nlohmann::json j;
    j["file"] = file;
    j["nodes"] = s.nodes;
    j["hexes"] = s.hexes;
    j["edges"] = s.edges;
    j["quads"] = s.quads;
    j["boundary_quads"] = s.boundary_quads;
    j["sheets"] = s.sheets;
    j["closed_sheets"] = s.closed_sheets;
    j["self_intersecting_sheets"] = s.self_intersecting_sheets;
    j["self_touching_sheets"] = s.self_touching_sheets;
    j["columns"] = s.columns;
    j["self_intersecting_columns"] = s.self_intersecting_columns;
    j["curves"] = s.curves;
    j["vertices"] = s.vertices;
    j["min_scaled_jacobian"] = s.min_scaled_jacobian;
    j["mean_scaled_jacobian"] = s.mean_scaled_jacobian;
    j["worst_hex"] = s.worst_hex;
    j["degenerate_hexes"] = s.degenerate_hexes;
    j["reoriented_hexes"] = rep.reoriented_hexes.size();
    // {"Hexahedron 20": 2016}: read on their corners (other commands need --linear for them)
    j["quadratic_hexes"] = rep.quadratic_hexes;
    // Their edges whose mid-edge node lies off the middle (ReadReport::curved_edges).
    j["curved_edges"] = rep.curved_edges.size();
    j["warnings"] = rep.warnings;
    j["surfaces"] = nlohmann::json::array();
    for (const auto& sf : s.surfaces)
        j["surfaces"].push_back({{"id", sf.id},
                                 {"name", sf.name},
                                 {"quads", sf.quads},
                                 {"chords", sf.chords},
                                 {"closed_chords", sf.closed_chords}});
    j["problems"] = nlohmann::json::array();
    for (const auto& p : s.problems)
        j["problems"].push_back(
            {{"kind", hexdual::to_string(p.kind)}, {"element", p.element}, {"message", p.message}});
    return j;
}

void print_text(const hexdual::MeshSummary& s, const std::string& file,
                const hexdual::io::ReadReport& rep) {
    std::cout << file << "\n"
              << "  nodes " << s.nodes << ", hexes " << s.hexes << ", edges " << s.edges
              << ", quads " << s.quads << " (" << s.boundary_quads << " on the boundary)\n"
              << "  dual: " << s.sheets << " sheets (" << s.closed_sheets << " closed, "
              << s.self_intersecting_sheets << " self-intersecting, " << s.self_touching_sheets
              << " self-touching), " << s.columns << " columns (" << s.self_intersecting_columns
              << " self-intersecting)\n"
              << "  geometry: " << s.surfaces.size() << " surfaces, " << s.curves << " curves, "
              << s.vertices << " vertices\n"
              << std::setprecision(4) << "  scaled Jacobian: min " << s.min_scaled_jacobian
              << " (hex " << s.worst_hex << "), mean " << s.mean_scaled_jacobian;
    if (!s.degenerate_hexes.empty())
        std::cout << ", " << s.degenerate_hexes.size() << " degenerate hexes";
    std::cout << "\n  surface   quads  chords  closed  name\n";
    for (const auto& sf : s.surfaces)
        std::cout << "  " << std::setw(7) << sf.id << " " << std::setw(7) << sf.quads << " "
                  << std::setw(7) << sf.chords << " " << std::setw(7) << sf.closed_chords << "  "
                  << sf.name << "\n";
    for (const auto& w : rep.warnings)
        std::cout << "  note: " << w << "\n";
    if (s.problems.empty()) {
        std::cout << "  valid: no problems found\n";
        return;
    }
    std::cout << "  " << s.problems.size() << " problems:\n";
    const std::size_t shown = std::min<std::size_t>(s.problems.size(), 20);
    for (std::size_t i = 0; i < shown; ++i)
        std::cout << "    " << s.problems[i].message << "\n";
    if (shown < s.problems.size())
        std::cout << "    ... and " << s.problems.size() - shown
                  << " more (use --json for the full list)\n";
    const bool mirrored =
        std::any_of(s.problems.begin(), s.problems.end(), [](const hexdual::Problem& p) {
            return p.kind == hexdual::ProblemKind::mirrored_hex;
        });
    if (mirrored)
        std::cout << "  Mirrored hexes only have their corners in reversed order: the other "
                     "subcommands re-orient them with --fix-orientation.\n";
}

} // namespace

Action add_info(CLI::App& app) {
    auto args = std::make_shared<InfoArgs>();
    auto* cmd = app.add_subcommand(
        "info", "Summarise a hex mesh: counts, dual sheets and columns, surfaces and their "
                "chords, scaled Jacobian, and every validity problem with its element.");
    cmd->add_option("FILE", args->file, "mesh file (.vtu .vtk .msh .exo .e)")->required();
    cmd->add_flag("--json", args->json, "print one JSON object instead of the text summary");
    cmd->add_option("--feature-angle", args->feature_angle,
                    "degrees between boundary quad normals that separate surfaces when the file "
                    "tags none")
        ->default_val(30)
        ->check(CLI::Range(0.0, 180.0));
    return [args] {
        hexdual::io::ReadReport rep;
        // Mirrored hexes are kept as they are: info lists them among the problems. Quadratic
        // hexes are shown on their corners (a note says so, and that other commands need
        // --linear for them).
        const hexdual::HexMesh mesh = hexdual::io::read(
            args->file, &rep, {hexdual::io::Mirrored::keep, hexdual::io::Quadratic::corners});
        if (!rep.quadratic_hexes.empty())
            rep.warnings.push_back("the other commands read this file with --linear only");
        if (!rep.curved_edges.empty())
            rep.warnings.push_back(
                std::to_string(rep.curved_edges.size()) +
                " of its edges are curved (their mid-edge node lies off the middle): written "
                "with --quadratic, an edge keeps its node wherever its corners stay in place");
        const auto summary = hexdual::summarize(mesh, {args->feature_angle});
        if (args->json)
            std::cout << to_json(summary, args->file, rep).dump(2) << "\n";
        else
            print_text(summary, args->file, rep);
        return Exit::ok;
    };
}

} // namespace hexmatch
