// vtkUnstructuredGrid <-> hexdual::HexMesh for the plugin's filters. The plugin links
// hexdual::core only (never hexdual::io, which would bring a second copy of the VTK readers into
// ParaView), so the conversion lives here, with the same conventions as hexdual's .vtu files:
// hexahedra (and voxels) are the mesh; quads tag boundary surfaces; `CellEntityIds` is a hex's
// block (a `block` array wins) and a quad's surface; field data `BlockNames` and
// `SurfaceNames` hold "id:name" strings.
#pragma once

#include "hexdual/mesh.hpp"

#include <string>

class vtkDataSet;
class vtkUnstructuredGrid;

namespace hexmatch_plugin {

// Throws hexdual::InputError, naming `what` (e.g. "InputA"), for a grid holding cells that are
// neither hexahedra nor boundary quads (a tetrahedral mesh, say), or no hexahedra at all. With
// `linear`, quadratic hexes and quads are taken on their corner nodes, as hexmatch --linear
// takes them, and the nodes no hex uses then are dropped (hexdual::drop_unused_nodes).
// `curved`, if given, gets the quadratic hexes' curved edges (hexdual::CurvedEdges), for
// to_grid(..., quadratic).
hexdual::HexMesh to_hex_mesh(vtkDataSet* grid, const std::string& what, bool linear = false,
                             hexdual::CurvedEdges* curved = nullptr);

// Points and hexes (the surface quads are not written: the output is for viewing and for
// saving as a volume mesh), `CellEntityIds` = block, and the names as field data. With
// `quadratic`, 20-node hexes (VTK_QUADRATIC_HEXAHEDRON): the mesh's points, then one at the
// middle of each edge (hexdual::mid_edge_nodes), as hexmatch --quadratic writes them.
// With `curved` too, an edge whose corners are those of one of its edges gets that edge's node.
void to_grid(const hexdual::HexMesh& mesh, vtkUnstructuredGrid* out, bool quadratic = false,
             const hexdual::CurvedEdges* curved = nullptr);

} // namespace hexmatch_plugin
