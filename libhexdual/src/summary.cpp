#include "hexdual/summary.hpp"

#include "hexdual/dual.hpp"
#include "hexdual/quality.hpp"
#include "hexdual/surface.hpp"

#include <algorithm>

namespace hexdual {

MeshSummary summarize(const HexMesh& mesh, const ClassifyOptions& options) {
    MeshSummary s;
    const Topology topo(mesh);
    s.nodes = mesh.num_points();
    s.hexes = mesh.num_hexes();
    s.edges = topo.num_edges();
    s.quads = topo.num_quads();
    for (Index q = 0; q < topo.num_quads(); ++q)
        s.boundary_quads += topo.is_boundary_quad(q);

    const SheetSet sheets = all_sheets(topo);
    s.sheets = sheets.count;
    s.self_intersecting_sheets = sheets.num_self_intersecting();
    s.self_touching_sheets = sheets.num_self_touching();
    s.closed_sheets = static_cast<Index>(std::count(sheets.closed.begin(), sheets.closed.end(), 1));
    const ColumnSet columns = all_columns(topo);
    s.columns = columns.count;
    s.self_intersecting_columns = static_cast<Index>(
        std::count(columns.self_intersecting.begin(), columns.self_intersecting.end(), 1));

    const Classification cls = classify(mesh, topo, options);
    s.curves = static_cast<Index>(cls.curves.size());
    s.vertices = static_cast<Index>(cls.vertex_node.size());
    for (std::int32_t id : cls.surface_ids) {
        const SurfaceMesh sm = surface_mesh(mesh, topo, cls, id);
        const auto chords = surface_chords(sm, mesh, topo, &sheets);
        SurfaceSummary ss{id, cls.surface_names.at(id),
                          static_cast<Index>(sm.quad.size() + sm.rejected_quads.size()),
                          static_cast<Index>(chords.size()), 0};
        for (const auto& c : chords)
            ss.closed_chords += c.closed;
        s.surfaces.push_back(std::move(ss));
    }

    const QualityStats q = scaled_jacobian_stats(mesh);
    s.min_scaled_jacobian = q.min;
    s.mean_scaled_jacobian = q.mean;
    s.worst_hex = q.worst_hex;
    s.degenerate_hexes = q.degenerate;
    s.problems = validate(mesh, topo);
    return s;
}

} // namespace hexdual
