// The dual of a hex mesh (paper Section 2): sheets are classes of topologically parallel edges,
// columns are classes of topologically opposite quads. A sheet self-intersects where one hex holds
// two of its edge classes, and self-touches where two of its edges share a node without sharing a
// hex; a column self-intersects where one hex holds two of its face pairs.
#pragma once

#include "hexdual/detail/buffer.hpp"
#include "hexdual/topology.hpp"

#include <vector>

namespace hexdual {

struct Sheet {
    std::vector<Index> edges; // sorted
    std::vector<Index> hexes; // sorted
    bool closed = true;       // touches no boundary edge
    bool self_intersecting = false;
    bool self_touching = false;
};

// The sheet through one edge; costs time proportional to the sheet.
Sheet sheet_from_edge(const Topology& topo, Index edge);

struct SheetSet {
    detail::Buffer<Index> edge_sheet; // sheet id per edge, ids numbered by lowest edge
    Index count = 0;
    std::vector<char> closed, self_intersecting, self_touching; // per sheet

    Index num_self_intersecting() const;
    Index num_self_touching() const;
};

SheetSet all_sheets(const Topology& topo);

struct Column {
    std::vector<Index> quads; // sorted
    std::vector<Index> hexes; // sorted
    bool closed = true;       // a ring: no boundary quad
    bool self_intersecting = false;
};

Column column_from_quad(const Topology& topo, Index quad);

struct ColumnSet {
    detail::Buffer<Index> quad_column; // column id per quad
    Index count = 0;
    std::vector<char> self_intersecting; // per column
};

ColumnSet all_columns(const Topology& topo);

} // namespace hexdual
