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

// Boundary pillowing: the same, and the shrink set's faces on the given boundary surfaces get a
// new hex each too, between the face, which stays where it is, and the set, whose nodes there are
// copied into it. The new sheet then runs along those surfaces inside the set, so that the set's
// hexes no longer touch them: the remedy for a hex with two faces on one surface (flat against
// it, which no node move can shape). Where the set's faces on such a surface end, the sheet
// turns into the mesh along the set's other faces, or ends on the next surface (across a curve).
// A surface id that is not one of the mesh's is refused.
std::optional<Refusal> check_pillow_boundary(const EditableMesh& mesh,
                                             const std::vector<Index>& shrink,
                                             const std::vector<std::int32_t>& surfaces);
EditResult pillow_boundary(EditableMesh& mesh, const std::vector<Index>& shrink,
                           const std::vector<std::int32_t>& surfaces,
                           const OpOptions& options = {});

} // namespace hexdual::ops
