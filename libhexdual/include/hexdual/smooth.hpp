// Constrained smoothing of a region (DESIGN.md "Quality"): volume nodes move freely, surface
// nodes are projected back onto their original surface and curve nodes onto their original curve
// (CGAL AABB trees over the boundary as it was read), geometric vertices stay fixed.
//
// Three passes, each move guarded so that it never lowers the smallest scaled Jacobian of the
// hexes around the node — hence never the region's minimum:
//   1. untangle: the nodes of inverted hexes climb the scaled Jacobian of their worst hex first;
//   2. Laplacian: each node goes to the average of its edge neighbours (then back onto its entity);
//   3. optimisation: each node near the region's worst hexes steps up the gradient of its worst
//      hex's scaled Jacobian.
// Operators leave the region they changed in EditResult::region for this.
#pragma once

#include "hexdual/edit.hpp"

#include <array>
#include <unordered_map>
#include <vector>

namespace hexdual {

struct SmoothOptions {
    int iterations = 4; // rounds of (untangle, Laplacian, optimisation), at most
    // Stop early once this many rounds in a row, with nothing inverted, have raised the region's
    // smallest scaled Jacobian by less than 1e-4 (0: always run every round). The Laplacian
    // alone keeps making small moves long after the worst hex has settled.
    int patience = 4;
    // The optimisation pass moves only nodes whose worst hex is within `focus` of the region's
    // smallest scaled Jacobian (as of the last round). Nodes among good hexes gain nothing that
    // shows in the minimum, and their moves take room the bad hexes' nodes could use: on the
    // examples the minimum is the same or higher with 0.15 than with every node optimised, in
    // half the time.
    double focus = 0.15;
    // 2: a region of `split_from` movable nodes or more (outside an edit, which journals every
    // move in order) is cut in two halves by a plane; the Laplacian and optimisation passes run
    // on both halves at once, and then on the seam, the nodes that share a hex with the other
    // half. Nodes of different halves share no hex, so neither half sees the other's moves: the
    // result depends on this setting, never on timing or on the machine's cores. It differs
    // from one thread's only by the seam's nodes coming last in each pass.
    int threads = 1;
    Index split_from = 20000;
    // Before the passes: the displacement of nodes outside the region (a match's snap of the
    // interface) carried into it, harmonically: each node takes the mean displacement of its
    // edge neighbours, with the nodes in `carry` held at theirs and every other node outside at
    // zero; boundary nodes go back onto their entity. Undone if it lowers the worst hex. (The
    // guarded passes move one node at a time and never lower the worst hex, so they can stay
    // stuck under an interface that moved by up to an edge length.)
    const std::unordered_map<Index, Vec3>* carry = nullptr;
    // A result whose smallest scaled Jacobian is below this is smoothed again from other
    // starts, and the best result kept (fewer inverted hexes, or a higher minimum); each start
    // costs the rounds again (0: never). The starts, each only while the result is still below:
    //   1. if the carry was undone, the positions the carry by edges gave: smoothed, such a
    //      carry can end far above, as the passes cannot shift a column of nodes under an
    //      interface that moved by several edges, and the carry does;
    //   2. the result after `relax_sweeps` plain Laplacian sweeps (unguarded, each node to the
    //      centre of its edge neighbours, back onto its entity): the guarded passes stop where
    //      no single node's move raises its worst hex, and the sweeps move them all together.
    double retry_below = 0;
    int relax_sweeps = 30;
    // After all that, a result below `patch_below` (0: never) is smoothed again around its
    // worst hexes only: the nodes of hexes within `focus` of the minimum are swept as in 2.,
    // and then they and `patch_rings` rings of edges around them are smoothed by the guarded
    // rounds; kept if the minimum rose, and done again (at most `patches` times) from the new
    // minimum. Only while those nodes are few: at most max(movable nodes / patch_share,
    // patch_nodes), so that it costs a fraction of the rounds. The guarded passes stall where
    // the worst hexes come in rows of equal hexes, each node's worst set by corners it does not
    // move (the corners of a strip pillow's sheet, 0.42 on the matching benchmark; 0.57 after
    // one patch, of 284 nodes among 36,088).
    double patch_below = 0;
    int patch_rings = 2, patches = 3;
    std::size_t patch_share = 64, patch_nodes = 2000;
};

struct SmoothReport {
    double min_before = 0, min_after = 0; // smallest scaled Jacobian around the region
    Index inverted_before = 0, inverted_after = 0;
    // After: the lowest-numbered hex around the region that is inverted or degenerate, or -1.
    Index first_bad_after = -1;
    Index moves = 0; // accepted node moves
    int rounds = 0;  // rounds run (fewer than asked when the minimum stopped rising)
    // The result is that of a second start (retry_below): from the carry, after Laplacian
    // sweeps. moves and rounds count every run; min_before is the first's.
    bool carried_again = false, relaxed = false;
    int patches = 0; // patches kept (patch_below)
};

SmoothReport smooth(EditableMesh& mesh, const std::vector<Index>& nodes,
                    const SmoothOptions& options = {});

// What operators call last, inside mesh.begin_edit(): smooth r.region (if options.smooth) and
// record the quality in r; if a hex around the region is still inverted or degenerate, roll the
// edit back and turn r into a refusal naming that hex (`what` names the operation); otherwise
// commit.
void finish_operation(EditableMesh& mesh, EditResult& r, const OpOptions& options,
                      const std::string& what);

// Every node of the mesh.
SmoothReport smooth_all(EditableMesh& mesh, const SmoothOptions& options = {});

namespace detail {
// How smooth() splits a region of `nodes` in two (SmoothOptions::threads): the nodes that may
// move, in the order given, as the two halves and the seam between them.
struct SmoothSplit {
    std::array<std::vector<Index>, 2> half;
    std::vector<Index> seam;
};
SmoothSplit smoothing_split(const EditableMesh& mesh, const std::vector<Index>& nodes);
} // namespace detail

} // namespace hexdual
