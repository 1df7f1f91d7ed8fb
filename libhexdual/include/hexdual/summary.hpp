// Everything `hexmatch info` reports about a mesh, computed in one pass over kernel, dual,
// classification and quality: counts follow the paper's definitions (Section 2).
#pragma once

#include "hexdual/classify.hpp"
#include "hexdual/mesh.hpp"
#include "hexdual/validate.hpp"

#include <string>
#include <vector>

namespace hexdual {

struct SurfaceSummary {
    std::int32_t id = 0;
    std::string name;
    Index quads = 0;
    Index chords = 0;
    Index closed_chords = 0;
};

struct MeshSummary {
    Index nodes = 0, hexes = 0, edges = 0, quads = 0, boundary_quads = 0;
    Index sheets = 0, self_intersecting_sheets = 0, self_touching_sheets = 0, closed_sheets = 0;
    Index columns = 0, self_intersecting_columns = 0;
    Index curves = 0, vertices = 0;
    double min_scaled_jacobian = 0, mean_scaled_jacobian = 0;
    Index worst_hex = -1;
    std::vector<Index> degenerate_hexes;
    std::vector<SurfaceSummary> surfaces;
    std::vector<Problem> problems;
};

MeshSummary summarize(const HexMesh& mesh, const ClassifyOptions& options = {});

} // namespace hexdual
