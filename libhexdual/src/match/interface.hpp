// The interface surface of one side as matching sees it: its quads (outward from that side's
// hexes), their chords, its boundary loops split at corners into segments, and the
// combinatorial comparison of two such surfaces.
#pragma once

#include "hexdual/edit.hpp"

#include <optional>
#include <unordered_map>
#include <vector>

namespace hexdual::match {

struct IChord {
    std::vector<int> quads;                  // interface quad indices, in walk order
    std::vector<std::array<Index, 2>> edges; // the edges it crosses, in walk order
    std::vector<Vec3> polyline;              // end-edge midpoint, quad centroids, end midpoint
    bool closed = false;
    std::array<int, 2> segment{-1, -1}; // boundary segment of each end (open chords)
};

struct InterfaceMesh {
    std::int32_t surface = -1;
    std::vector<Quad> quads;  // node ids of the EditableMesh, outward
    std::vector<Index> hexes; // the hex of each quad
    std::unordered_map<std::uint64_t, std::array<int, 2>> edge_quads; // -1: no second quad
    std::vector<Index> nodes;                                         // sorted
    std::vector<std::vector<Index>> loops;    // boundary nodes in order, one list per loop
    std::vector<Index> corners;               // loop nodes that are geometric vertices
    std::vector<std::vector<Index>> segments; // corner-to-corner node chains
    std::vector<int> segment_loop;            // loop of each segment
    std::unordered_map<std::uint64_t, int> edge_segment; // boundary edge -> segment
    std::vector<IChord> chords;
    double mean_edge = 0;

    bool is_boundary_edge(Index a, Index b) const;
    bool is_boundary_node(Index v) const { return boundary_node.count(v) != 0; }
    std::unordered_map<Index, int> boundary_node; // node -> loop
};

// Is node v of `mesh` on surface s (on it, or on a curve or vertex bounding it)?
bool on_surface(const EditableMesh& mesh, Index v, std::int32_t s);

// The live boundary quads of `surface`, found from the nodes that lie on it.
InterfaceMesh build_interface(const EditableMesh& mesh, std::int32_t surface);

// A one-to-one map of the nodes of a onto those of b such that every quad of a maps to a quad
// of b with the opposite orientation (the two sides face each other), found by walking both
// quad meshes from a pair of corresponding corners; nullopt when they are not identical.
// Among the walks that succeed, the one whose node pairs lie closest wins.
std::optional<std::unordered_map<Index, Index>> identical(const EditableMesh& ma,
                                                          const InterfaceMesh& a,
                                                          const EditableMesh& mb,
                                                          const InterfaceMesh& b);

} // namespace hexdual::match
