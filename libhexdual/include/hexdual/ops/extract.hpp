// Sheet extraction (paper Section 2.1, Figure 5): collapse every edge of a dual sheet, so the
// sheet becomes a continuous set of quads and its hexes disappear. Any sheet can be extracted,
// self-intersecting and self-touching ones too.
//
// Refuses (and changes nothing) when a collapse would merge two nodes whose geometric entities
// conflict (neither contains the other: two surfaces, two curves, two vertices), would create a
// doublet (two hexes sharing two faces, or two boundary quads sharing two edges), a degenerate
// hex or a face with three hexes — all decided by check_extract() before anything changes — and
// (rolled back) when a hex is still inverted after smoothing the changed region. The merged node
// sits on the more constrained entity; equally constrained nodes meet at their midpoint.
#pragma once

#include "hexdual/edit.hpp"

namespace hexdual::ops {

// nullopt when the sheet through edge a-b can be extracted.
std::optional<Refusal> check_extract(const EditableMesh& mesh, Index a, Index b);

EditResult extract_sheet(EditableMesh& mesh, Index a, Index b, const OpOptions& options = {});

} // namespace hexdual::ops
