// Column collapse (paper Section 2.1, Figure 8): in every quad of the column through quad q,
// merge the pair of opposite nodes that continues the diagonal (merge_a, merge_b) of q. The
// column's hexes disappear and the two sheets that crossed in it no longer cross.
//
// Refuses self-intersecting columns (collapsing them makes doublets), merges of nodes on
// conflicting geometric entities, and anything that would leave a doublet, a degenerate or an
// overfull hex (the same checks as sheet extraction, made by check_collapse() before anything
// changes); an edit that leaves an inverted hex even after smoothing is rolled back and refused.
#pragma once

#include "hexdual/edit.hpp"

namespace hexdual::ops {

std::optional<Refusal> check_collapse(const EditableMesh& mesh, const Quad& q, Index merge_a,
                                      Index merge_b);

EditResult collapse_column(EditableMesh& mesh, const Quad& q, Index merge_a, Index merge_b,
                           const OpOptions& options = {});

} // namespace hexdual::ops
