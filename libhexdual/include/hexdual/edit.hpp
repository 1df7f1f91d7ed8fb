// EditableMesh: a hex mesh that the dual operators (ops/*.hpp) change in place, with every
// incidence they need found locally and kept current in time proportional to the edit.
//
// Why a second structure beside Topology: Topology is a compact CSR snapshot, right for analysing
// a whole mesh (0.17 s per 1M hexes) but fixed once built. An operator that pillows 1,000 hexes
// must not pay for the other 999,000, so EditableMesh keeps only node -> live hexes; every edge
// and quad incidence is the intersection of the lists of its nodes, found in time proportional to
// the hexes around it. Removed hexes are tombstones; new hexes and nodes are appended; compact()
// gives back a plain HexMesh (and the old -> new numbering) for writing.
//
// It also carries what operators must respect: the geometric associativity of every node
// (classify.hpp, paper Section 2.1), including nodes the operators create, and the *original*
// boundary in CGAL AABB trees (geometry.hpp) to project moved nodes back onto.
#pragma once

#include "hexdual/classify.hpp"
#include "hexdual/detail/hex_list.hpp"
#include "hexdual/geometry.hpp"
#include "hexdual/mesh.hpp"

#include <algorithm>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace hexdual {

// A quad or edge by its sorted node ids, to use as a hash key.
struct QuadKey {
    std::array<Index, 4> n;
    // (A sorting network: keys are made by the million, and std::sort on four is slow.)
    explicit QuadKey(const Quad& q) : n(q) {
        auto order = [this](int i, int j) {
            if (n[j] < n[i])
                std::swap(n[i], n[j]);
        };
        order(0, 1);
        order(2, 3);
        order(0, 2);
        order(1, 3);
        order(1, 2);
    }
    friend bool operator==(const QuadKey&, const QuadKey&) = default;
};
struct QuadKeyHash {
    std::size_t operator()(const QuadKey& k) const noexcept {
        std::uint64_t h = 0x9e3779b97f4a7c15ull;
        for (Index v : k.n)
            h ^= std::uint64_t(std::uint32_t(v)) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
        return static_cast<std::size_t>(h);
    }
};
namespace detail {
// A number per quad (a surface, a quad id) by its sorted nodes, in a flat table with open
// addressing: looked up for every face a scan of the interface or a pillow plan meets (a hash
// map's node per quad and its bucket division cost more), and never iterated.
class QuadTable {
public:
    // Room for n quads (the table stays at most half full).
    void reserve(std::size_t n);
    // Adds k's value, unless k is in already (then the first stays, as with emplace()).
    void emplace(const QuadKey& k, std::int32_t value);
    // k's value, or null.
    const std::int32_t* find(const QuadKey& k) const;

private:
    struct Slot {
        std::array<Index, 4> n{-1, -1, -1, -1}; // n[0] < 0: empty (node ids are not negative)
        std::int32_t value = -1;
    };
    std::size_t home(const QuadKey& k) const {
        return (QuadKeyHash{}(k)*0x9e3779b97f4a7c15ull) >> shift_;
    }
    std::vector<Slot> slots_;
    std::size_t size_ = 0;
    int shift_ = 64;
};
} // namespace detail

// The faces of m's hexes that no other hex has, as 6 h + f (face f of hex h, hex::faces order),
// ascending. Linear time: each face is compared only with those sharing its smallest node.
std::vector<std::size_t> boundary_faces(const HexMesh& m);

inline std::uint64_t edge_key(Index a, Index b) {
    if (a > b)
        std::swap(a, b);
    return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

// Every operator has a check_*() that decides its preconditions (topology and geometric
// associativity) without changing anything, and the operator itself, which re-checks, edits,
// smooths the changed region and — if a hex there is still inverted — rolls back and refuses.
//
// An operator declined: nothing was changed. `reason` says what is wrong and what to do;
// `elements` are the hex, node or quad ids it concerns (named in the reason).
struct Refusal {
    std::string reason;
    std::vector<Index> elements;
    // The preconditions held, but the result would have had an inverted or degenerate hex:
    // trying again with smoothing on (or after making room) may succeed.
    bool inverted = false;
};

// What every operator takes besides its own arguments.
struct OpOptions {
    bool smooth = true; // smooth the changed region afterwards (smooth.hpp)
    int smooth_iterations = 4;
    // SmoothOptions::patch_below of that smoothing: then around the worst hexes again, while
    // they are few (a pillow's corners, 1/sqrt(2) without; the tool's operators use 1).
    double patch_below = 0;
    // Refuse (and roll back) when a hex around the region is left inverted. Off only for a
    // step of a composite edit whose caller checks (and can roll back) the end result.
    bool refuse_inverted = true;
};

// The smallest scaled Jacobian around the changed region before and after smoothing.
struct RegionQuality {
    bool smoothed = false;
    double min_before = 0, min_after = 0;
    Index inverted_after = 0;
};

// What an operator did: the caller (matching, the CLI) keeps its bookkeeping from this instead
// of rescanning the mesh. Ids are EditableMesh ids (stable until compact()).
struct EditResult {
    std::optional<Refusal> refusal; // set: nothing changed
    std::vector<Index> created_hexes;
    std::vector<Index> removed_hexes;
    std::vector<Index> changed_hexes; // existing hexes whose nodes changed
    std::vector<Index> created_nodes;
    std::vector<Index> merged_nodes; // nodes that no hex uses any more
    // One edge of the new sheet (pillow, dice, inflate) or of the changed sheets (collapse);
    // {-1, -1} when there is none (extract).
    std::array<Index, 2> sheet_edge{-1, -1};
    // Nodes worth smoothing afterwards: those of created and changed hexes.
    std::vector<Index> region;
    RegionQuality quality;

    explicit operator bool() const { return !refusal; }
};

// A sheet as the editor sees it: its edges (node pairs) and its hexes, with the edge classes of
// each hex that belong to the sheet (bit k set: class k, hex_tables.hpp).
struct LocalSheet {
    std::vector<std::array<Index, 2>> edges;
    std::vector<Index> hexes;
    std::vector<std::uint8_t> classes; // per hex in `hexes`
    bool self_intersecting = false;
    bool stopped = false; // the search met a hex `until` named: the sheet is only partly here
};

class EditableMesh {
public:
    // Builds topology, classification and the boundary trees once (time proportional to the
    // mesh); every later query and edit is local.
    explicit EditableMesh(HexMesh mesh, const ClassifyOptions& options = {});
    // Without the boundary trees, for a mesh whose nodes will never be projected (the side of a
    // match that may not change): project() and geometry() then throw std::logic_error.
    struct WithoutProjection {};
    EditableMesh(HexMesh mesh, const ClassifyOptions& options, WithoutProjection);
    ~EditableMesh();
    EditableMesh(EditableMesh&&) noexcept;
    EditableMesh& operator=(EditableMesh&&) noexcept;

    // --- reading -------------------------------------------------------------------------
    Index num_nodes() const { return static_cast<Index>(points_.size()); }
    Index num_hex_slots() const { return static_cast<Index>(hexes_.size()); }
    Index num_live_hexes() const { return live_hexes_; }
    bool alive(Index h) const { return alive_[h] != 0; }
    const Hex& hex(Index h) const { return hexes_[h]; }
    std::int32_t block(Index h) const { return block_[h]; }
    const Vec3& point(Index v) const { return points_[v]; }
    std::array<Vec3, 8> corners(Index h) const {
        std::array<Vec3, 8> c;
        for (int i = 0; i < 8; ++i)
            c[i] = points_[hexes_[h][i]];
        return c;
    }
    // The live hexes at v, in the order they were linked. (A view: any edit may invalidate it,
    // adding a node included, since up to eight are kept in the node's own entry.)
    std::span<const Index> hexes_of_node(Index v) const { return node_hexes_[v].view(); }
    Entity entity(Index v) const { return entity_[v]; }
    const Classification& classification() const { return cls_; }
    const BoundaryGeometry& geometry() const;

    // Local queries (cost: the hexes around the nodes involved).
    int local_corner(Index h, Index v) const { // -1 if v is not a corner of h
        for (int i = 0; i < 8; ++i)
            if (hexes_[h][i] == v)
                return i;
        return -1;
    }
    int local_edge(Index h, Index a, Index b) const; // -1 if a-b is not an edge of h
    int local_face(Index h, const Quad& q) const;    // -1 if q is not a face of h
    // Calls f(h, local face) for each live hex with face q. A hex with q holds q's diagonal
    // corners q[0] and q[2]: the hexes at q[0] are first looked up in the short list at q[2],
    // which is cheaper than reading each one's corners (the hexes at a node lie anywhere).
    template <class F>
    void for_hexes_of_face(const Quad& q, F&& f) const {
        const auto at2 = hexes_of_node(q[2]);
        for (Index h : hexes_of_node(q[0]))
            if (std::find(at2.begin(), at2.end(), h) != at2.end())
                if (const int k = local_face(h, q); k >= 0)
                    f(h, k);
    }
    std::vector<Index> hexes_of_edge(Index a, Index b) const;
    // The nodes joined to v by an edge, ascending, each once (into `out`, which is cleared).
    void edge_neighbours(Index v, std::vector<Index>& out) const;
    std::vector<Index> hexes_of_face(const Quad& q) const;
    // hexes_of_face(q).size(), without the list (1: a boundary face, 2: an inner one).
    int face_hex_count(const Quad& q) const;
    Quad face_nodes(Index h, int f) const; // in outward order
    bool is_boundary_edge(Index a, Index b) const;
    // Surfaces of the boundary quads that contain edge a-b (0, 1 or 2 of them, sorted, unique).
    std::vector<std::int32_t> edge_surfaces(Index a, Index b) const;
    // The surface a boundary quad belongs to: its tag if it is an original boundary quad,
    // otherwise the one surface its nodes' entities share; -1 if none can be told.
    std::int32_t quad_surface(const Quad& q) const;
    // The smallest entity that a node at the junction of `surfaces` belongs to, given the entity
    // `near` it came from (a copy of a curve node bordered by one surface lies on that surface).
    Entity entity_for_surfaces(Entity near, const std::vector<std::int32_t>& surfaces) const;
    // The sheet through edge a-b (breadth-first through topologically parallel edges). With
    // `until`, the search stops at the first hex for which it is true (marked `stopped`).
    LocalSheet sheet(Index a, Index b, const std::function<bool(Index)>& until = {}) const;
    // Scaled Jacobian of hex h (nullopt if degenerate).
    std::optional<double> scaled_jacobian(Index h) const;

    // --- editing (each costs what it touches) --------------------------------------------
    Index add_node(Vec3 p, Entity e);
    Index add_hex(const Hex& nodes, std::int32_t block);
    void remove_hex(Index h);
    void set_hex(Index h, const Hex& nodes);
    void move_node(Index v, Vec3 p);
    void set_entity(Index v, Entity e);
    // p put back on entity e of the original boundary (vertices: their original point).
    Vec3 project(Entity e, Vec3 p) const;
    // The same for node v moved to p: the search starts from where v is (on its entity), not
    // from the trees' nearest reference point, whose kd-tree search allocates on every query.
    Vec3 project_node(Index v, Vec3 p) const;

    // --- transactions ------------------------------------------------------------------
    // Between begin_edit() and commit() every change is journalled, so rollback() restores the
    // mesh exactly (ids included) in time proportional to the edit. Operators use this to
    // refuse an edit whose result cannot be shaped without inverted hexes.
    // Edits nest: an operator's begin_edit()/commit() inside a caller's keeps its changes in the
    // caller's journal, so the caller can still roll back a sequence of operations as one.
    void begin_edit();
    void commit();
    void rollback();
    bool editing() const { return journaling_; } // inside begin_edit(): changes are journalled

    // --- leaving ---------------------------------------------------------------------------
    struct Numbering {
        std::vector<Index> node; // old node id -> new, -1 if dropped
        std::vector<Index> hex;  // old hex slot -> new, -1 if removed
    };
    // The live hexes in slot order and the nodes they use in id order, with block ids, names,
    // and (if the input had them) surface tags for every boundary quad.
    HexMesh compact(Numbering* numbering = nullptr) const;
    // The boundary faces of the live hexes that lie on a surface, in hex-slot and face order, in
    // this mesh's node ids (compact() renumbers them). A face is taken as it is in its hex.
    std::vector<SurfaceQuad> surface_quads() const;
    // Whether the mesh came with surface tags (compact() then gives its boundary quads theirs).
    bool has_surface_tags() const { return had_surface_tags_; }

private:
    EditableMesh(HexMesh mesh, const ClassifyOptions& options, bool projection);
    Array<Vec3> points_;
    std::vector<Hex> hexes_;
    std::vector<std::int32_t> block_;
    std::vector<char> alive_;
    Index live_hexes_ = 0;
    std::vector<detail::HexList> node_hexes_;
    std::vector<Entity> entity_;
    Classification cls_;
    std::unique_ptr<BoundaryGeometry> geometry_;
    detail::QuadTable original_quad_surface_;
    std::map<std::int32_t, std::string> block_names_, surface_names_;
    bool had_surface_tags_ = false;

    struct Undo {
        enum Kind : std::uint8_t {
            node_added,
            hex_added,
            hex_removed,
            hex_changed,
            node_moved,
            entity_changed
        };
        Kind kind;
        Index id;
        Hex hex{};
        Vec3 p{};
        Entity e{};
    };
    std::vector<Undo> journal_;
    std::vector<std::size_t> marks_; // journal size at each open begin_edit()
    bool journaling_ = false;
    void unlink(Index h);
    void link(Index h);
};

} // namespace hexdual
