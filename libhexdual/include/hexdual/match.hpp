// Mesh matching (paper Section 4): change the hex topology next to a non-conforming interface,
// with the dual operators of ops/*.hpp, until the quad meshes of the two interface surfaces are
// identical node for node; then merge them into one conforming mesh.
//
// Every step the paper did by hand is automatic (DESIGN.md "Matching"):
//   1. input checks 4.1: same number of boundary loops and corners, corners within beta;
//   2. chords of both interfaces; the strict pairing of Definition 1 (delta), then a relaxed,
//      order-preserving alignment (gamma) within each family of chords that cross the same pair
//      of boundary curves, so paired chords that are not yet coincident are made so by moving
//      nodes, not by sheet operations;
//   3. an unpaired chord is inserted into the other side or extracted from its own, following
//      rules 3.a.i-iv and which sides may change;
//   4. insertion: where a run of unpaired chords sits next to a pair, dice that pair's chord on
//      the receiving side (Figure 15); where its sheet leaves the region that may change, pillow
//      a strip of chords instead (two new chords, one on each side of the strip); otherwise
//      project the chord, find an edge string E approximating it (shortest path, cost
//      length x (1 + (d/delta)^2)) and pillow the hexes `depth` layers behind E's smaller side;
//   5. extraction: refused where associativity or doublets forbid it; a sheet that leaves the
//      region is first redirected (Figure 17) by collapsing the column where it crosses a local
//      layer sheet, collapse and extraction checked and rolled back as one edit;
//   6. repeat until every chord is paired; check the two quad meshes combinatorially identical
//      by walking both from a matched corner; snap node pairs (a fixed side keeps its positions);
//      smooth the changed layers; merge.
//
// Only the hexes within depth + 3 layers of the interface are ever edited (one layer is cut out
// of a side that may not change): each side's region is cut out, changed, and spliced back, so
// the cost follows the interface, not the blocks.
#pragma once
#include "hexdual/mesh.hpp"

#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace hexdual {

enum class Modify { a, b, both };
// "a", "b" or "both", as --modify spells it; and "A only", "B only" or "both sides".
const char* modify_name(Modify m);
const char* sides_name(Modify m);

struct MatchOptions {
    Modify modify = Modify::both; // which sides may change (input requirement 3)
    int depth = 2;                // layers the changes reach (input requirement 2), at first
    // When the interface cannot be matched as asked (chords are left unpaired), matching tries
    // again, each time from the inputs (nothing of a failed attempt is kept):
    //   1. if both sides were free and `one_side_on_failure`, with only one side changing: a
    //      paved face (with irregular interface nodes) against a mapped one (none) takes the
    //      mapped structure; between two alike (both mapped, or both paved) the finer (more
    //      chords: it gives up those it has in excess and takes the other's);
    //   2. then with the depth doubled, up to `max_depth` (0: no limit), until the side that
    //      changes is changed through (its region is the whole of it: deeper changes nothing);
    //      a paved face, whose chords cannot all be extracted locally, matches so however
    //      many layers its block has. An attempt with a deeper one after it, in which the side
    //      that changes (the other fixed) would give up more chords than its region has layers
    //      (each local extraction takes a layer sheet, Figure 17), stops at once; on two mapped
    //      faces it always does;
    //   3. then, as deep, with two, three and then four times the derived gamma (looser
    //      pairings), if `relax_gamma_on_failure` and gamma was not given;
    //   4. last, if `stop_fruitless_dice_on_failure`, the side that changes is changed through
    //      and a dice of the attempt before was fruitless: as that attempt, then (after a
    //      looser pairing) with the derived gamma, each without `repeat_fruitless_dice`.
    // An attempt that matches but leaves a hex with a scaled Jacobian below `acceptable_quality`
    // (or below the input's own minimum, if that is lower) is kept, and the next attempt made
    // too; so is one with a looser pairing than asked for (step 3) that leaves a hex below the
    // input's own minimum, and, on two mapped faces, a local one that gave chords up two at a
    // time through a layer sheet and leaves a hex below the paper's result for such faces,
    // 0.5872 (Table 2). The best that matched is returned. A run matched well at the first
    // attempt is unaffected. 0 < max_depth <= depth and one_side_on_failure,
    // relax_gamma_on_failure and stop_fruitless_dice_on_failure all false make exactly one
    // attempt.
    // The report lists every attempt.
    bool one_side_on_failure = true;
    int max_depth = 0;
    bool relax_gamma_on_failure = true;
    bool stop_fruitless_dice_on_failure = true;
    double acceptable_quality = 0.3;
    // A dice after which no fewer chords are unpaired (its copies pair with nothing: the chord
    // it copied winds across the other side's straight ones, as on a paved face), or whose copy
    // the next round extracts again (in place of a chord beside it that cannot go), may be
    // repeated, on a copy or near it; false: not on a side changed through (the retries' last
    // step sets it so).
    bool repeat_fruitless_dice = true;
    // Against a paved face, a side that changes alone and through (paved or mapped) first takes
    // the other face whole, in one edit: a ring along its boundary, the other face's chords, each
    // crossing the chords taken before it as its partner does, then its own chords out, the ring
    // last. Taken back unless every step is done; false: only the rounds of pairing, insertion and
    // extraction.
    bool take_the_other_face = true;
    // Tolerances as lengths; 0 derives them from h, the smaller mean edge length of the two
    // interface surfaces.
    double delta = 0; // chord equality, Definition 1: 0.2 h
    double gamma = 0; // relaxed pairing and dicing, >> delta: 0.75 h
    double beta = 0;  // surface coincidence (4.1): 0.1 h of the boundary quads, or, if the
                      // interface is curved and that is too tight, the sum of the two
                      // surfaces' sags (how far their flat quads leave the curve)
    // Rules 3.a.iii-iv: a side whose interface quad count has grown by more than this factor
    // gets extractions rather than insertions; one that has shrunk below the second gets
    // insertions only.
    double max_density_increase = 8.0;
    double min_density_ratio = 0.5;
    // The changed layers are smoothed after the snap, its displacement carried down first
    // (SmoothOptions::carry). A poor result (below acceptable_quality; with a looser pairing
    // than asked for, below the input's own minimum, which its match must keep to end the
    // retries) is smoothed again from other starts, and the best kept (SmoothOptions::retry_below):
    // from the carried positions, if the carry was undone (it lowered the worst hex), and after
    // plain Laplacian sweeps. A snap by several edges leaves the top layer sheared where the
    // guarded passes, moving one node at a time, cannot shift the columns under it.
    bool smooth = true;
    int smooth_iterations = 10;
    // Interface surface of each side, by id or name; empty: found automatically (the surface
    // of A whose quads lie within beta of B's boundary, and vice versa).
    std::string surface_a, surface_b;
    // 0: 4 per chord of both sides, plus 16; and a run stops sooner once twice as many
    // operations as it started with unpaired chords (at least 32) have not left fewer chords
    // unpaired than the fewest so far, or once a dice on a side not changed through would make
    // copies thinner than 0.001 of the interface's mean edge (a sheet diced again and again,
    // its copies pairing with nothing). A number given: only it stops the run (such a dice is
    // still refused).
    int max_operations = 0;
    // Called with a step name and the fraction done (0..1), for progress display.
    std::function<void(const std::string&, double)> progress;
    // With a side that may not change (modify a or b): false leaves that side out of
    // MatchResult::mesh, which then holds only what follows it (MatchResult::left_out). For a
    // caller that writes the result while it keeps the inputs (io::write(first, rest, ...)):
    // the side kept is not copied (on the benchmark, a million hexes: 63 MB). match_blocks()
    // always copies.
    bool copy_kept_side = true;
};

// One operation performed, in order.
struct MatchOperation {
    std::string kind; // pillow, dice, extract, column_collapse, inflate
    char side = 'A';
    std::string detail;
    Index hexes_before = 0, hexes_after = 0; // of that side's region
};

// One attempt of a run (MatchOptions::one_side_on_failure, max_depth).
struct MatchAttempt {
    Modify modify = Modify::both;
    int depth = 0;
    bool matched = false;
    Index unpaired = 0;   // chords left unpaired when it gave up
    Index operations = 0; // sheet operations it performed
    double gamma = 0;     // given or relaxed; 0: derived from h (MatchReport::gamma says how much)
    bool whole = false;   // the region of every side that changed was all of that side (or
                          // stopped growing short of it: deeper would add nothing)
    bool repeat_fruitless_dice = true; // MatchOptions::repeat_fruitless_dice
    double min_scaled_jacobian = 0;    // of the result, when it matched
    double seconds = 0;
};

// A chord that keeps an unmatched one from being taken in again as its partner crosses (between
// two paved faces, where each chord taken in is asked to cross the partners of the chords its
// partner crosses, in the same order, and no other paired chord).
struct ChordInTheWay {
    Index chord = -1; // index among the side's interface chords at the end, or -1 if gone
    std::vector<Vec3> polyline;
    // true: every edge string between the partner's ends crosses it, where the partner crosses
    // nothing paired with it; false: the partner crosses its partner, but no string reaches it
    // in that order.
    bool crossed = true;
};

struct UnmatchedChord {
    char side = 'A';
    Index chord = -1; // index among the side's interface chords at the time
    std::vector<Vec3> polyline;
    std::string reason;
    // For a chord paired but crossing differently from its partner: the chords of its side in
    // the way when it was last taken in again (the fewest such; empty if none was found).
    std::vector<ChordInTheWay> in_the_way;
};

struct MatchReport {
    bool conforming = false;
    struct Counts {
        Index elements = 0, elements_a = 0, elements_b = 0;
        double min_scaled_jacobian = 0, min_a = 0, min_b = 0;
    };
    Counts before, after;
    std::int32_t surface_a = -1, surface_b = -1;
    std::string surface_a_name, surface_b_name;
    double delta = 0, gamma = 0, beta = 0;
    Modify modify = Modify::both; // the sides that were free to change (in the attempt reported)
    int depth = 0;                // the depth of the attempt reported
    // Every attempt, in order: one when the first matched well. The one reported is the best
    // that matched (the highest minimum scaled Jacobian) or, if none did, the first of those
    // that left the fewest chords unpaired; attempts[attempt_reported].
    std::vector<MatchAttempt> attempts;
    std::size_t attempt_reported = 0;
    double acceptable_quality = 0; // MatchOptions::acceptable_quality
    Index chords_a = 0, chords_b = 0;
    // Interface nodes off the boundary with other than four quads (0 on a mapped face).
    Index irregular_a = 0, irregular_b = 0;
    Index pairs_initial = 0; // strict pairs (Definition 1, delta)
    Index pairs_relaxed = 0; // pairs after the relaxed alignment, before any operation
    Index quads_after = 0;   // interface quads once matched
    // Chords each side gained or lost through the operations (a dice into k adds k - 1 chords,
    // a strip pillow two, an edge-string pillow one).
    Index inserted_a = 0, inserted_b = 0, extracted_a = 0, extracted_b = 0;
    // Extractions that took two chords at once through one layer sheet (Figure 17 twice, on two
    // mapped faces).
    Index paired_extractions = 0;
    Index nodes_moved_a = 0, nodes_moved_b = 0; // interface nodes snapped
    // Dices after which no fewer chords were unpaired, or whose copy was extracted again next
    // (MatchOptions::repeat_fruitless_dice).
    Index fruitless_dice = 0;
    // Every chord paired, but some crossing differently from their partners: chords given up
    // (extracted and taken again from their partners), and of those, how many were taken in
    // place of a more mismatched one that had been given up more often before.
    Index crossing_give_ups = 0, crossing_give_ups_in_turn = 0;
    // Against a paved face, the side that changed alone, through, took that face whole first
    // (a ring along its boundary, the other face's chords, then its own chords out); if that
    // was tried and taken back, why (the step, and the operator's refusal).
    bool took_every_chord = false;
    std::string took_every_chord_refusal;
    std::map<std::string, int> operations; // pillow, dice, extract, column_collapse, inflate
    std::vector<std::pair<std::string, double>> seconds; // per step, in order
    double seconds_total = 0;
    std::vector<UnmatchedChord> unmatched; // when not conforming
};

struct MatchResult {
    // A and B merged; `block` keeps where each hex came from. A side that may not change comes
    // first and verbatim (its nodes and hexes keep their numbers); with both free, A does. The
    // second side's block ids are shifted when they collide with the first's.
    HexMesh mesh;
    MatchReport report;
    std::vector<MatchOperation> operations;
    // Where each hex came from: 'A' or 'B'.
    std::vector<char> origin;
    // 1 for a hex that matching created or changed (other nodes, or its nodes moved), else 0.
    std::vector<char> modified;
    // Null, or (MatchOptions::copy_kept_side false) the input that may not change, whose nodes,
    // hexes and blocks come first in the merged mesh but are not in `mesh`: then `mesh`, `origin`
    // and `modified` hold what follows them, node ids counting on from the input's (a node of
    // that input keeps its id); `mesh` has all the surface quads and names. joined() makes the
    // whole mesh.
    const HexMesh* left_out = nullptr;
};

// The merged mesh of `r` as one HexMesh: r.mesh itself, or, if it leaves a side out, that side's
// nodes, hexes and blocks followed by r.mesh's.
HexMesh joined(const MatchResult& r);

// The interface cannot be matched: no output. `report.unmatched` lists the chords.
class MatchError : public std::runtime_error {
public:
    MatchError(const std::string& what, MatchReport report, std::vector<MatchOperation> ops)
        : std::runtime_error(what), report_(std::move(report)), operations_(std::move(ops)) {}
    const MatchReport& report() const { return report_; }
    // What was tried before giving up (on copies of the regions; the inputs are unchanged).
    const std::vector<MatchOperation>& operations() const { return operations_; }

private:
    MatchReport report_;
    std::vector<MatchOperation> operations_;
};

// The chords of both interface surfaces and how they pair before any operation: what matching
// starts from (steps 1 and 2 above), for looking at, as in the paper's Figures 13 and 14.
struct InterfaceChord {
    std::vector<Vec3> polyline; // end-edge midpoint, quad centroids, end-edge midpoint
    bool closed = false;
    Index partner = -1;  // the paired chord of the other side, or -1: unpaired
    bool strict = false; // paired within delta (Definition 1), not only by the alignment
};
struct InterfaceChords {
    std::int32_t surface_a = -1, surface_b = -1;
    double delta = 0, gamma = 0, beta = 0;
    std::vector<InterfaceChord> a, b;
};
// Throws InputError and MatchError as match_interface() does for inputs that fail 4.1.
InterfaceChords interface_chords(const HexMesh& a, const HexMesh& b,
                                 const MatchOptions& options = {});

// A and B are two meshes. Throws InputError when the inputs do not meet 4.1 (the message names
// the surface, loop or corner that differs), MatchError when they cannot be matched.
MatchResult match_interface(const HexMesh& a, const HexMesh& b, const MatchOptions& options = {});

// What matching does with B alone, done ahead: B's checks, and, when the options name B's
// interface surface, its region cut out and all its hexes measured. match_interface(a, b,
// options, prepared) starts from it and gives exactly what match_interface(a, b, options)
// would, so a caller can prepare B while A is still being read. It throws nothing: the errors
// it meets are raised by match_interface, where and in the order they would have been. (B
// must stay where it is until then; with other options or another B, it is not used.)
class PreparedSide {
public:
    PreparedSide();
    PreparedSide(PreparedSide&&) noexcept;
    PreparedSide& operator=(PreparedSide&&) noexcept;
    ~PreparedSide();
    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
    friend PreparedSide prepare_b(const HexMesh&, const MatchOptions&);
    friend MatchResult match_interface(const HexMesh&, const HexMesh&, const MatchOptions&,
                                       PreparedSide);
};
PreparedSide prepare_b(const HexMesh& b, const MatchOptions& options = {});
MatchResult match_interface(const HexMesh& a, const HexMesh& b, const MatchOptions& options,
                            PreparedSide prepared_b);

// Two blocks of one mesh (which do not share nodes with each other); other blocks are carried
// through unchanged, but must not share nodes with either.
MatchResult match_blocks(const HexMesh& model, std::int32_t block_a, std::int32_t block_b,
                         const MatchOptions& options = {});

// The quads of `surface` (tagged in mesh.surface_quads), and the mesh restricted to one block.
HexMesh block_mesh(const HexMesh& model, std::int32_t block, std::vector<Index>* node_map);

} // namespace hexdual
