// Sheet inflation (paper Section 3, Figures 9 and 10): the reverse of sheet extraction. A
// continuous set of interior quads whose boundary lies on the mesh boundary is inflated into a
// new sheet: the nodes of the set are duplicated and every quad becomes a hex between the copies.
//
// Seen locally (DESIGN.md "Sheet inflation, seen locally"): around each node of the set, the hexes
// fall into *sectors*, connected through faces not in the set. A manifold node has two sectors,
// each with its own copy of the node. Along a non-manifold edge set (NMEset: edges with three or
// four quads of the set), the flag of that set decides how its three or four sectors share copies:
//
//   4NMEset, self_intersect: four copies, one per sector; a column of hexes along the set where
//                            the sheet crosses itself (three duplicates of each node).
//   4NMEset, self_touch:     two opposite sectors share a copy; the sheet folds onto itself and
//                            touches along the set (two duplicates).
//   3NMEset, self_touch:     the quads between two 3NMEsets (or between one and the boundary) are
//                            doubled and filled with two hexes; the sheet turns at the set and
//                            touches itself along the doubled quads.
//   3NMEset, both:           as self_touch, but the two layers cross at the set (a column of
//                            hexes along it): self-touching and self-intersecting.
//
// A manifold set inflates exactly like pillowing the hexes on one side of it (ops/pillow.hpp).
// Refuses quads that are not interior faces, a set whose boundary edge is inside the mesh, a set
// that touches itself at a node, NMEsets of mixed kind or with more than four quads, and 3NMEsets
// that are neither paired with another 3NMEset nor with the boundary.
#pragma once

#include "hexdual/edit.hpp"

#include <map>

namespace hexdual::ops {

enum class NmeOption { self_intersect, self_touch, both };

struct NmeSet {
    int quads_per_edge = 0; // 3 or 4
    std::vector<std::array<Index, 2>> edges;
};

struct InflateOptions {
    // Used for any NMEset not in `per_set`: 4NMEsets self_intersect, 3NMEsets self_touch.
    std::optional<NmeOption> all;
    std::map<int, NmeOption> per_set; // index into find_nme_sets()
};

// The non-manifold edge sets of a quad set, in a fixed order (by lowest edge).
std::vector<NmeSet> find_nme_sets(const std::vector<Quad>& quads);

std::optional<Refusal> check_inflate(const EditableMesh& mesh, const std::vector<Quad>& quads,
                                     const InflateOptions& options = {});

EditResult inflate_sheet(EditableMesh& mesh, const std::vector<Quad>& quads,
                         const InflateOptions& options = {}, const OpOptions& op = {});

} // namespace hexdual::ops
