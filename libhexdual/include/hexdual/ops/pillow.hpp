// Pillowing (paper Section 2.1, Figure 6): insert one new sheet between a shrink set of hexes and
// the rest of the mesh. Every face separating the set from its complement gets one new hex; faces
// of the set on the mesh boundary get none, so the new sheet ends on the boundary in new chords.
// The nodes on the separating faces are copied into the shrink set and moved into it; a copy of
// a boundary node stays on its surface or curve (projected onto the original boundary).
//
// Refuses a shrink set that is not well connected, naming the hexes: hexes joined only by an edge
// or a node (the separating surface would not be a manifold), an empty set, or a set with no face
// against the rest of the mesh.
#pragma once

#include "hexdual/edit.hpp"

namespace hexdual::ops {

std::optional<Refusal> check_pillow(const EditableMesh& mesh, const std::vector<Index>& shrink);

EditResult pillow(EditableMesh& mesh, const std::vector<Index>& shrink,
                  const OpOptions& options = {});

} // namespace hexdual::ops
