// Internal: node duplication along a quad set, sector by sector; pillowing and sheet inflation
// are both this operation (DESIGN.md "Sheet inflation, seen locally").
#pragma once

#include "hexdual/ops/inflate.hpp"

#include <unordered_set>
#include <variant>

namespace hexdual::ops::detail {

// h0 of a face on the mesh boundary (boundary pillowing): the outside of the mesh.
inline constexpr Index outside_cell = -1;

struct SidedQuad {
    Quad nodes; // outward from h0, i.e. pointing into h1
    Index h0 = -1, h1 = -1;
};

struct DuplicateInput {
    std::vector<SidedQuad> quads;
    const std::unordered_set<Index>* shrink = nullptr; // pillowing: the side that gets copies
    // Boundary pillowing: the surfaces whose faces of the shrink set are in `quads` too (with
    // h0 = outside_cell). At a node on them the outside is one more cell, so that the nodes
    // of those faces keep their place on the boundary and their copies go into the set.
    std::vector<std::int32_t> outside_surfaces;
    InflateOptions options;
    std::string what; // "pillowing the shrink set", "inflating the quad set"
};

// Everything decided, nothing changed. New node k gets id mesh.num_nodes() + k when applied;
// the plan names it base + k (base: the mesh's node count when it was planned), and
// apply_duplicate() renumbers those ids if nodes were added in between.
struct DuplicatePlan {
    struct NewNode {
        Vec3 p;
        Entity e;
        friend bool operator==(const NewNode&, const NewNode&) = default;
    };
    std::vector<NewNode> new_nodes;
    std::vector<std::pair<Index, NewNode>> moved;    // existing nodes that move (and re-associate)
    std::vector<std::pair<Index, Hex>> changed;      // existing hexes that take copies
    std::vector<std::pair<Hex, std::int32_t>> hexes; // new hexes and their block
    std::array<Index, 2> sheet_edge{-1, -1};
    Index base = 0;
    friend bool operator==(const DuplicatePlan&, const DuplicatePlan&) = default;
};

// The plan with its new nodes numbered from `base` instead.
DuplicatePlan rebased(DuplicatePlan plan, Index base);

std::variant<DuplicatePlan, Refusal> plan_duplicate(const EditableMesh& mesh,
                                                    const DuplicateInput& in);
EditResult apply_duplicate(EditableMesh& mesh, const DuplicatePlan& plan);

} // namespace hexdual::ops::detail
