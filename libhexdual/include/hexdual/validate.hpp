// The invariants of a valid all-hex mesh, checked all at once: validate() returns every problem
// with the element it concerns, so a user can fix them in one pass. An empty list means valid.
#pragma once

#include "hexdual/mesh.hpp"
#include "hexdual/topology.hpp"

#include <string>
#include <vector>

namespace hexdual {

enum class ProblemKind {
    inverted_hex,    // some corner Jacobian <= 0
    mirrored_hex,    // every corner Jacobian < 0: only the orientation is wrong
    degenerate_edge, // an edge of zero length (coincident or repeated nodes)
    overfull_face,   // a quad shared by three or more hexes
    duplicate_hex,   // two hexes on the same eight nodes
    unused_node,     // a node no hex uses
};

struct Problem {
    ProblemKind kind;
    Index element;       // hex id, node id (unused_node) or quad id (overfull_face)
    std::string message; // names the element and what to change
};

const char* to_string(ProblemKind kind);

std::vector<Problem> validate(const HexMesh& mesh, const Topology& topo);

} // namespace hexdual
