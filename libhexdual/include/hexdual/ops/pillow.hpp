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

#include <memory>

namespace hexdual::ops {

std::optional<Refusal> check_pillow(const EditableMesh& mesh, const std::vector<Index>& shrink);

EditResult pillow(EditableMesh& mesh, const std::vector<Index>& shrink,
                  const OpOptions& options = {});

// A pillow decided and not yet done. plan_pillow() only reads the mesh, so the pillows of
// several shrink sets can be planned at once, on several threads, and done afterwards one by
// one with pillow(mesh, plan): each exactly as planning it then would have, provided that what
// was done to the mesh since the plan was made changed nothing it read. PillowsDone tells: it
// holds when every edit since was a pillow recorded there, each done without smoothing and
// kept, and nothing else changed the mesh. (An edit undone counts as a change: the undo may
// list the hexes at a node in another order, and a plan numbers its new nodes in that order.)
// The sanitizer build plans again and throws std::logic_error where a plan done differs from
// the one planning would give.
class PillowPlan {
public:
    const std::vector<Index>& shrink() const;

private:
    struct Impl;
    std::shared_ptr<const Impl> impl_;
    friend class PillowsDone;
    friend PillowPlan plan_pillow(const EditableMesh&, const std::vector<Index>&);
    friend EditResult pillow(EditableMesh&, const PillowPlan&, const OpOptions&);
};

PillowPlan plan_pillow(const EditableMesh& mesh, const std::vector<Index>& shrink);
EditResult pillow(EditableMesh& mesh, const PillowPlan& plan, const OpOptions& options = {});

// The pillows done from plans made together, and whether another of those plans is still good.
// A plan reads the hexes at the nodes of its shrink set and their corners; a pillow changes the
// hexes at the nodes of its new hexes. So a plan is still good when no node of its shrink set
// shares a hex with one of those, and none is newer than the plan. (Conservative: a pillow
// next to a plan, but not in its way, may count.)
class PillowsDone {
public:
    // A pillow `done` (without smoothing) to `mesh`, as it is afterwards.
    void record(const EditableMesh& mesh, const EditResult& done);
    bool still_good(const EditableMesh& mesh, const PillowPlan& plan) const;

private:
    std::vector<char> near_; // per node: shares a hex with a node of a pillow's new hexes
};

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
