// Dicing (paper Section 2.1, Figure 7): replace one sheet by k parallel copies (k >= 2) by
// splitting each of its edges into k. A hex of the sheet becomes k hexes (k^2 or k^3 where a
// self-intersecting sheet crosses it in two or three directions). New nodes are placed by the
// hex's trilinear map, so the volume is unchanged; new nodes on boundary edges are projected onto
// their curve or surface of the original boundary.
#pragma once

#include "hexdual/edit.hpp"

namespace hexdual::ops {

std::optional<Refusal> check_dice(const EditableMesh& mesh, Index a, Index b, int copies);

EditResult dice_sheet(EditableMesh& mesh, Index a, Index b, int copies = 2,
                      const OpOptions& options = {});

} // namespace hexdual::ops
