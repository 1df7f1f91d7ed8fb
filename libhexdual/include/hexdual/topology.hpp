// Topology: the unique edges and quads of a HexMesh and their incidences, in flat CSR arrays.
// Edges and quads are identified by their node sets; a quad with one hex is a boundary quad.
// Built node by node: every incidence of an edge or quad is seen among the hexes of its lowest
// node, so ids and incidence lists come out in order, with no hashing and no global sort.
#pragma once

#include "hexdual/detail/buffer.hpp"
#include "hexdual/mesh.hpp"

#include <cstddef>
#include <vector>

namespace hexdual {

// A hex together with a local index (corner, edge or face of hex::tables).
struct HexSlot {
    Index hex = -1;
    int local = -1;
    friend bool operator==(HexSlot, HexSlot) = default;
};

// A read-only range over incidences stored packed as hex * K + local (4 bytes each).
template <int K>
class SlotRange {
public:
    class iterator {
    public:
        using value_type = HexSlot;
        using difference_type = std::ptrdiff_t;
        iterator() = default;
        explicit iterator(const Index* p) : p_(p) {}
        HexSlot operator*() const { return {*p_ / K, *p_ % K}; }
        iterator& operator++() {
            ++p_;
            return *this;
        }
        iterator operator++(int) {
            auto old = *this;
            ++p_;
            return old;
        }
        friend bool operator==(iterator, iterator) = default;

    private:
        const Index* p_ = nullptr;
    };
    SlotRange(const Index* b, const Index* e) : b_(b), e_(e) {}
    iterator begin() const { return iterator(b_); }
    iterator end() const { return iterator(e_); }
    std::size_t size() const { return static_cast<std::size_t>(e_ - b_); }
    bool empty() const { return b_ == e_; }
    HexSlot operator[](std::size_t i) const { return {b_[i] / K, b_[i] % K}; }

private:
    const Index* b_;
    const Index* e_;
};

class Topology {
public:
    // Requires check_indices(mesh) to hold (throws InputError otherwise).
    explicit Topology(const HexMesh& mesh);

    Index num_nodes() const { return num_nodes_; }
    Index num_hexes() const { return static_cast<Index>(hex_edges_.size()); }
    Index num_edges() const { return static_cast<Index>(edge_nodes_.size()); }
    Index num_quads() const { return static_cast<Index>(quad_slots_.size()); }

    const std::array<Index, 12>& hex_edges(Index h) const { return hex_edges_[h]; }
    const std::array<Index, 6>& hex_quads(Index h) const { return hex_quads_[h]; }
    const std::array<Index, 2>& edge_nodes(Index e) const { return edge_nodes_[e]; }

    // Hexes around an edge, each with the local edge index the edge has in it.
    SlotRange<12> edge_hexes(Index e) const {
        return {edge_slots_.data() + edge_offsets_[e], edge_slots_.data() + edge_offsets_[e + 1]};
    }
    // Hexes at a node, each with the local corner index the node has in it.
    SlotRange<8> node_hexes(Index n) const {
        return {node_slots_.data() + node_offsets_[n], node_slots_.data() + node_offsets_[n + 1]};
    }
    // The (at most two) hexes of a quad with its local face index in each; slot 1 is empty
    // (hex == -1) for a boundary quad. Quads of three or more hexes are in overfull_quads().
    std::array<HexSlot, 2> quad_hexes(Index q) const;
    bool is_boundary_quad(Index q) const { return quad_slots_[q][1] < 0; }

    // The quad's nodes ordered as the face of its first hex (outward for a boundary quad).
    Quad quad_nodes(Index q) const;
    // The four edge ids of a quad in the order of quad_nodes(q).
    std::array<Index, 4> quad_edges(Index q) const;

    std::vector<Index> boundary_quads() const;
    // Boundary flag per edge: the edge lies on some boundary quad.
    std::vector<bool> boundary_edges() const;

    // Quads shared by three or more hexes, each with every extra hex beyond the first two.
    const std::vector<std::pair<Index, HexSlot>>& overfull_quads() const { return overfull_; }

    // Edge id joining two nodes, or -1 when they share no edge.
    Index find_edge(Index a, Index b) const;
    // Quad id with exactly these four nodes (any order), or -1.
    Index find_quad(const Quad& nodes) const;

    std::size_t memory_bytes() const;

private:
    template <class T>
    using Buffer = detail::Buffer<T>;

    const HexMesh* mesh_;
    Index num_nodes_ = 0;
    Buffer<std::array<Index, 12>> hex_edges_;
    Buffer<std::array<Index, 6>> hex_quads_;
    Buffer<std::array<Index, 2>> edge_nodes_;
    Buffer<Index> edge_offsets_;
    Buffer<Index> edge_slots_; // hex * 12 + local edge
    Buffer<Index> node_offsets_;
    Buffer<Index> node_slots_;                // hex * 8 + local corner
    Buffer<std::array<Index, 2>> quad_slots_; // hex * 6 + face, -1 when absent
    std::vector<std::pair<Index, HexSlot>> overfull_;

    void build_node_hexes(const HexMesh& mesh);
    void build_edges_and_quads(const HexMesh& mesh);
};

} // namespace hexdual
