// Internal: the node-merging engine shared by sheet extraction and column collapse. Both merge
// pairs of nodes and remove the hexes that the merge flattens; both must refuse the same things
// (paper Section 2.1): nodes on conflicting geometric entities, doublets, degenerate hexes and
// faces with three hexes. plan_merge() decides without touching the mesh; apply_merge() carries
// it out. Whether the result can be shaped without inverted hexes is known only after
// smoothing; finish_operation() (smooth.hpp) rolls the edit back if not.
#pragma once

#include "hexdual/edit.hpp"

#include <unordered_map>
#include <variant>

namespace hexdual::ops::detail {

struct MergePlan {
    std::unordered_map<Index, Index> rep;     // every merged node -> its representative
    std::unordered_map<Index, Vec3> position; // representative -> where it goes
    std::unordered_map<Index, Entity> entity; // representative -> its entity
    std::vector<Index> removed;               // hexes the merge flattens
    std::unordered_map<Index, Hex> changed;   // surviving hexes -> their new nodes
};

// `pairs`: node pairs to merge (transitively); `flattened`: the hexes they flatten (a sheet's or
// a column's hexes). `what` names the operation in messages ("extracting the sheet ...").
std::variant<MergePlan, Refusal> plan_merge(const EditableMesh& mesh,
                                            const std::vector<std::array<Index, 2>>& pairs,
                                            const std::vector<Index>& flattened,
                                            const std::string& what);

EditResult apply_merge(EditableMesh& mesh, MergePlan plan);

std::string describe(const EditableMesh& mesh, Entity e);

// The refusal for "a-b is not an edge of the mesh" (bad ids included), or nullopt.
std::optional<Refusal> not_an_edge(const EditableMesh& mesh, Index a, Index b);

} // namespace hexdual::ops::detail
