// One side of a matching: its input mesh, its interface surface, and the region next to the
// interface that matching edits — cut out into an EditableMesh and spliced back at the end, so
// that nothing beyond depth + 3 layers is ever touched (or even indexed).
#pragma once

#include "hexdual/edit.hpp"

#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace hexdual::match {

// Surface tags for every boundary quad: the file's, or, when it has none, classify()'s.
struct Tags {
    std::vector<SurfaceQuad> quads;
    std::map<std::int32_t, std::string> names;
};
Tags tags_of(const HexMesh& mesh);

struct Side {
    char name = 'A';
    const HexMesh* input = nullptr;
    Tags tags;
    std::int32_t surface = -1; // the interface
    bool modifiable = true;

    std::vector<char> in_region;     // per input hex
    std::vector<char> tag_in_region; // per tags.quads entry: a face of a region hex
    std::vector<Index> region;       // input hex ids, ascending
    std::vector<Index> sub_to_input; // sub node -> input node
    Index sub_nodes = 0;             // nodes of the region before any edit
    std::vector<char> cut;           // per original sub node: on the region's cut
    std::int32_t cut_surface = -1;   // tag of the cut faces (-1: the whole mesh is the region)
    std::unique_ptr<EditableMesh> mesh;
    std::vector<int> hex_layer; // per original sub hex: its layer (1: at the interface)
    int layers_wanted = 0;      // local extractions expected: layer sheets to make by dicing
    // The region stopped growing before the layers asked for: deeper would add no hex.
    bool exhausted = false;

    bool is_cut(Index v) const { return v < sub_nodes && cut[v]; }
    // Every hex of the side is in its region, or every hex connected to the interface (the region
    // stopped growing: the rest shares no node with it): it is changed through, its sheets go
    // whole, and deeper would change nothing.
    bool changed_through() const {
        return exhausted || static_cast<Index>(region.size()) == input->num_hexes();
    }
};

// Cuts out the hexes within `layers` layers (hexes sharing a node with the previous layer) of
// the interface surface into side.mesh.
void build_region(Side& side, int layers);

// Output of splicing the sides back: the merged mesh and the origin of each hex.
struct Splice {
    HexMesh mesh;
    std::vector<char> origin;
    std::vector<char> modified; // 1 for a hex created or changed (nodes or their positions)
    // Non-null: the nodes, hexes and blocks of this input (the side that may not change) come
    // first in the merged mesh, but `mesh`, `origin` and `modified` leave them out and begin
    // after them (node ids count on from the input's: its own nodes keep their ids).
    const HexMesh* left_out = nullptr;
};

// The output part of a side that may not change: its input exactly, nodes and hexes keeping their
// numbers (and unused nodes kept), less its interface surface's quads, which become interior.
// Room is reserved for `more_hexes` and `more_points` to follow. It reads only the side's input
// and tags, so it can be made on another thread while matching edits the other side. With
// `copy` false, the input's nodes, hexes and blocks are not copied (Splice::left_out).
Splice verbatim(const Side& s, Index more_hexes, Index more_points, bool copy = true);

// Puts both sides' edited regions back into their untouched parts and joins them, `first` first:
// second's interface nodes become first's through `second_to_first` (EditableMesh ids). The
// second side's block and surface ids are shifted when they collide with the first's (and
// `shift_ids`); the interface and cut surfaces are dropped. `started`: the first side's part
// if verbatim() made it already, else empty.
Splice splice(const Side& first, const Side& second,
              const std::unordered_map<Index, Index>& second_to_first, bool shift_ids,
              Splice started = {});

} // namespace hexdual::match
