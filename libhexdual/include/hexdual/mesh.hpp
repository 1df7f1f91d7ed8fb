// HexMesh: the plain data of an all-hex mesh — points, hexes in VTK/Exodus/Gmsh corner order, a
// block id per hex and the boundary quads a file tagged with surface ids. No topology lives here.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "hexdual/detail/buffer.hpp"

#include "hexdual/detail/buffer.hpp"

namespace hexdual {

using Index = std::int32_t;

struct Vec3 {
    double x = 0, y = 0, z = 0;

    friend Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
    friend Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
    friend Vec3 operator*(double s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
    friend bool operator==(Vec3 a, Vec3 b) = default;
};

inline double dot(Vec3 a, Vec3 b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline Vec3 cross(Vec3 a, Vec3 b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(Vec3 a) {
    return std::sqrt(dot(a, a));
}
inline double determinant(Vec3 a, Vec3 b, Vec3 c) {
    return dot(a, cross(b, c));
}

using Hex = std::array<Index, 8>;
using Quad = std::array<Index, 4>;

// A boundary quad that the file tagged with a surface (Exodus side set, Gmsh physical surface,
// VTK quad cell with an entity id).
struct SurfaceQuad {
    Quad nodes;
    std::int32_t surface = 0;
};

// A std::vector whose large blocks are backed by transparent huge pages (detail/buffer.hpp);
// it value-initialises like any vector.
template <class T>
using Array = std::vector<T, detail::huge_page_allocator<T>>;

struct HexMesh {
    Array<Vec3> points;
    Array<Hex> hexes;
    Array<std::int32_t> block;              // one per hex
    std::vector<SurfaceQuad> surface_quads; // may be empty: surfaces then come from classify()
    std::map<std::int32_t, std::string> block_names;
    std::map<std::int32_t, std::string> surface_names;

    Index num_points() const { return static_cast<Index>(points.size()); }
    Index num_hexes() const { return static_cast<Index>(hexes.size()); }

    std::array<Vec3, 8> corners(Index h) const {
        std::array<Vec3, 8> c;
        for (int i = 0; i < 8; ++i)
            c[i] = points[hexes[h][i]];
        return c;
    }

    Index add_hex(const Hex& nodes, std::int32_t block_id = 1) {
        hexes.push_back(nodes);
        block.push_back(block_id);
        return num_hexes() - 1;
    }
};

// Raised for input that cannot be a valid hex mesh (bad node index, non-finite coordinate, ...).
// The CLI maps it to exit code 2; the message names the element and what to change.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Throws InputError naming the first hex whose node index is out of range, the first non-finite
// point, or a block array of the wrong size. Every other algorithm may assume this holds.
void check_indices(const HexMesh& mesh);
// The same for a mesh that follows `nodes_before` nodes of another (io::write(first, rest)): its
// node ids go up to nodes_before + its own nodes; messages give the ids as they are.
void check_indices(const HexMesh& mesh, Index nodes_before);

// Drops the nodes no hex uses, numbering the others on in their order, and the surface quads
// that lay on a dropped node (what reading quadratic hexes on their corners leaves behind).
struct Dropped {
    Index nodes = 0;
    std::size_t surface_quads = 0;
};
Dropped drop_unused_nodes(HexMesh& mesh);

// The nodes a 20-node (serendipity) hex adds to its eight corners: one at the middle of each
// straight edge, shared by every hex and surface quad on that edge. Node mesh.num_points() + i
// is points[i]. A hex's mid-edge nodes are listed in the edge order of VTK's quadratic
// hexahedron (quadratic_hex_edges); a surface quad's, for its edges (0,1), (1,2), (2,3), (3,0).
// Writers of HEX20 files (io::WriteOptions::quadratic) reorder them as their format wants.
inline constexpr std::array<std::array<int, 2>, 12> quadratic_hex_edges = {{{0, 1},
                                                                            {1, 2},
                                                                            {2, 3},
                                                                            {3, 0},
                                                                            {4, 5},
                                                                            {5, 6},
                                                                            {6, 7},
                                                                            {7, 4},
                                                                            {0, 4},
                                                                            {1, 5},
                                                                            {2, 6},
                                                                            {3, 7}}};
struct MidEdgeNodes {
    Array<Vec3> points;
    Array<std::array<Index, 12>> hexes;
    std::vector<std::array<Index, 4>> quads; // one per mesh.surface_quads
    // Curved nodes (CurvedEdges) put at the middle instead, as kept they would fold a hex.
    std::size_t straightened = 0;
};

// The least Jacobian determinant of a 20-node (serendipity) hex, its corners and then its
// mid-edge nodes in the order of quadratic_hex_edges, over its 27 Gauss points and 8 corners:
// positive when the element is valid (a unit cube: 1/8).
double least_jacobian_quadratic(const std::array<Vec3, 20>& nodes);

// The mid-edge nodes of a quadratic mesh that lie off the middle of their edge (on a curved
// surface, say), by the positions of the edge's two corners. Matching leaves most corners where
// they were, and an edge whose corners are both where an input edge's were is that very edge:
// mid_edge_nodes() puts its node back where the input had it.
class CurvedEdges {
public:
    // The node of the edge between the corners at a and b (either way round) lies at `mid`.
    void add(const Vec3& a, const Vec3& b, const Vec3& mid);
    // add(), if `mid` lies off the edge's middle by more than 1e-6 of its length (a curved
    // edge: on an arc, the sag is an eighth of the edge times the angle it turns through).
    void note(const Vec3& a, const Vec3& b, const Vec3& mid);
    // Where the node of the edge between a and b lies, if it is one of these.
    const Vec3* find(const Vec3& a, const Vec3& b) const;
    void merge(const CurvedEdges& other);
    std::size_t size() const { return edges_.size(); }
    // Each edge's corners (the lower by x, y, z first) and its node, in that order.
    template <class F>
    void for_each(F&& f) const {
        for (const auto& [k, mid] : edges_)
            f(Vec3{k[0], k[1], k[2]}, Vec3{k[3], k[4], k[5]}, mid);
    }
    bool empty() const { return edges_.empty(); }
    friend bool operator==(const CurvedEdges&, const CurvedEdges&) = default;

private:
    using Key = std::array<double, 6>; // the lower corner (by x, y, z), then the other
    static Key key(const Vec3& a, const Vec3& b);
    std::map<Key, Vec3> edges_;
};

// With `curved`, an edge whose corners are those of one of its edges gets that edge's node,
// unless that folds a hex (MidEdgeNodes::straightened): no 20-node hex made is folded.
MidEdgeNodes mid_edge_nodes(const HexMesh& mesh, const CurvedEdges* curved = nullptr);

// One mesh of first's nodes, hexes and blocks followed by rest's (whose node ids count on from
// first's), with rest's surface quads and names: what io::write(first, rest) writes.
HexMesh joined(const HexMesh& first, const HexMesh& rest);

// "3, 7, 12" for messages: the first `shown` ids, then " and N more".
std::string id_list(const std::vector<Index>& ids, std::size_t shown = 10);

// The hexes whose eight corner Jacobians are all negative (mirrored: corners listed in the
// opposite order), ascending.
std::vector<Index> mirrored_hexes(const HexMesh& mesh);

// Flips every mirrored hex to positive orientation, and returns the ids of the flipped hexes.
std::vector<Index> fix_mirrored_hexes(HexMesh& mesh);

// An nx x ny x nz grid of unit-spaced (times `spacing`) hexes, node (i,j,k) at index
// i + (nx+1)*(j + (ny+1)*k); the six faces are tagged as surfaces 1..6 (x-, x+, y-, y+, z-, z+).
HexMesh make_grid(Index nx, Index ny, Index nz, Vec3 spacing = {1, 1, 1}, Vec3 origin = {0, 0, 0});

} // namespace hexdual
