#include "hexdual/topology.hpp"

#include "hexdual/hex_tables.hpp"

#include <algorithm>

namespace hexdual {

namespace {

// The three local edges at each corner, with the corner at their other end.
struct CornerEdge {
    int edge, other;
};
constexpr auto corner_edges = [] {
    std::array<std::array<CornerEdge, 3>, 8> t{};
    std::array<int, 8> n{};
    for (int e = 0; e < 12; ++e) {
        const auto [a, b] = hex::edges[e];
        t[a][n[a]++] = {e, b};
        t[b][n[b]++] = {e, a};
    }
    return t;
}();

// The three local faces at each corner, with the corner's position in the face.
struct CornerFace {
    int face, position; // position of the corner in hex::faces[face]
};
constexpr auto corner_faces = [] {
    std::array<std::array<CornerFace, 3>, 8> t{};
    std::array<int, 8> n{};
    for (int f = 0; f < 6; ++f)
        for (int k = 0; k < 4; ++k) {
            const int c = hex::faces[f][k];
            t[c][n[c]++] = {f, k};
        }
    return t;
}();

struct EdgeCandidate {
    Index upper, slot; // slot = hex * 12 + local edge
};
struct QuadCandidate {
    std::array<Index, 3> rest; // the other three nodes, sorted
    Index slot;                // hex * 6 + face
};

// Sorts four ids with a five-comparator network.
inline void sort4(std::array<Index, 4>& q) {
    auto cs = [&](int i, int j) {
        if (q[j] < q[i])
            std::swap(q[i], q[j]);
    };
    cs(0, 1), cs(2, 3), cs(0, 2), cs(1, 3), cs(1, 2);
}

} // namespace

Topology::Topology(const HexMesh& mesh) : mesh_(&mesh), num_nodes_(mesh.num_points()) {
    check_indices(mesh);
    build_node_hexes(mesh);
    build_edges_and_quads(mesh);
}

void Topology::build_node_hexes(const HexMesh& mesh) {
    const std::size_t H = mesh.hexes.size();
    node_offsets_.assign(static_cast<std::size_t>(num_nodes_) + 1, 0);
    for (const auto& h : mesh.hexes)
        for (Index v : h)
            ++node_offsets_[v + 1];
    for (Index n = 0; n < num_nodes_; ++n)
        node_offsets_[n + 1] += node_offsets_[n];
    node_slots_.resize(H * 8);
    Buffer<Index> cursor(node_offsets_.begin(), node_offsets_.end() - 1);
    for (std::size_t h = 0; h < H; ++h)
        for (int c = 0; c < 8; ++c)
            node_slots_[cursor[mesh.hexes[h][c]]++] = static_cast<Index>(h * 8 + c);
}

void Topology::build_edges_and_quads(const HexMesh& mesh) {
    const std::size_t H = mesh.hexes.size();
    hex_edges_.resize(H);
    hex_quads_.resize(H);
    // Euler's formula for a hex mesh of a ball (V - E + F - C = 1, F = 3C + B/2, and B/2 close to
    // V - C) gives E ~ C + 2V and F ~ 2C + V: tight for solids, and vectors still grow if not.
    const std::size_t N = static_cast<std::size_t>(num_nodes_);
    edge_nodes_.clear();
    edge_nodes_.reserve(H + 2 * N + 64);
    edge_offsets_.clear();
    edge_offsets_.reserve(H + 2 * N + 65);
    edge_offsets_.push_back(0);
    edge_slots_.clear();
    edge_slots_.reserve(H * 12);
    quad_slots_.clear();
    quad_slots_.reserve(2 * H + N + 64);
    overfull_.clear();
    // Each face is owned by its lowest node, seen from the first corner holding it (a face
    // with a repeated node is taken once): find that corner once per face.
    Buffer<std::array<std::int8_t, 6>> owner(H);
    for (std::size_t h = 0; h < H; ++h)
        for (int f = 0; f < 6; ++f) {
            int best = 0;
            for (int k = 1; k < 4; ++k)
                if (mesh.hexes[h][hex::faces[f][k]] < mesh.hexes[h][hex::faces[f][best]])
                    best = k;
            owner[h][f] = static_cast<std::int8_t>(hex::faces[f][best]);
        }
    std::vector<EdgeCandidate> edges;
    std::vector<QuadCandidate> quads;
    std::vector<char> used;
    for (Index a = 0; a < num_nodes_; ++a) {
        edges.clear();
        quads.clear();
        for (Index i = node_offsets_[a]; i < node_offsets_[a + 1]; ++i) {
            const Index h = node_slots_[i] / 8;
            const int c = node_slots_[i] % 8;
            const Hex& hx = mesh.hexes[h];
            for (const auto [e, other] : corner_edges[c]) {
                const Index b = hx[other];
                // An edge belongs to its lower node; a collapsed edge (a == b) is taken once.
                if (b > a || (b == a && c < other))
                    edges.push_back({b, h * 12 + e});
            }
            for (const auto [f, pos] : corner_faces[c]) {
                if (owner[h][f] != c)
                    continue;
                std::array<Index, 4> q;
                for (int k = 0; k < 4; ++k)
                    q[k] = hx[hex::faces[f][k]];
                sort4(q);
                quads.push_back({{q[1], q[2], q[3]}, h * 6 + f});
            }
        }
        // Name the distinct edges and quads of this node in order of first appearance; the
        // incidences of each come out in hex order, as the CSR arrays want them.
        used.assign(edges.size(), 0);
        for (std::size_t i = 0; i < edges.size(); ++i) {
            if (used[i])
                continue;
            const Index e = num_edges();
            edge_nodes_.push_back({a, edges[i].upper});
            for (std::size_t j = i; j < edges.size(); ++j)
                if (!used[j] && edges[j].upper == edges[i].upper) {
                    used[j] = 1;
                    hex_edges_[edges[j].slot / 12][edges[j].slot % 12] = e;
                    edge_slots_.push_back(edges[j].slot);
                }
            edge_offsets_.push_back(static_cast<Index>(edge_slots_.size()));
        }
        used.assign(quads.size(), 0);
        for (std::size_t i = 0; i < quads.size(); ++i) {
            if (used[i])
                continue;
            const Index q = num_quads();
            quad_slots_.push_back({-1, -1});
            for (std::size_t j = i; j < quads.size(); ++j)
                if (!used[j] && quads[j].rest == quads[i].rest) {
                    used[j] = 1;
                    const Index s = quads[j].slot;
                    hex_quads_[s / 6][s % 6] = q;
                    if (quad_slots_.back()[0] < 0)
                        quad_slots_.back()[0] = s;
                    else if (quad_slots_.back()[1] < 0)
                        quad_slots_.back()[1] = s;
                    else
                        overfull_.push_back({q, HexSlot{s / 6, s % 6}});
                }
        }
    }
}

std::array<HexSlot, 2> Topology::quad_hexes(Index q) const {
    std::array<HexSlot, 2> r;
    for (int i = 0; i < 2; ++i)
        if (const Index s = quad_slots_[q][i]; s >= 0)
            r[i] = {s / 6, s % 6};
    return r;
}

Quad Topology::quad_nodes(Index q) const {
    const Index s = quad_slots_[q][0];
    const auto& h = mesh_->hexes[s / 6];
    const auto& f = hex::faces[s % 6];
    return {h[f[0]], h[f[1]], h[f[2]], h[f[3]]};
}

std::array<Index, 4> Topology::quad_edges(Index q) const {
    const Index s = quad_slots_[q][0];
    const auto& he = hex_edges_[s / 6];
    const auto& fe = hex::face_edges[s % 6];
    return {he[fe[0]], he[fe[1]], he[fe[2]], he[fe[3]]};
}

std::vector<Index> Topology::boundary_quads() const {
    std::vector<Index> r;
    for (Index q = 0; q < num_quads(); ++q)
        if (is_boundary_quad(q))
            r.push_back(q);
    return r;
}

std::vector<bool> Topology::boundary_edges() const {
    std::vector<bool> on(static_cast<std::size_t>(num_edges()), false);
    for (Index q = 0; q < num_quads(); ++q)
        if (is_boundary_quad(q))
            for (Index e : quad_edges(q))
                on[e] = true;
    return on;
}

Index Topology::find_edge(Index a, Index b) const {
    if (a > b)
        std::swap(a, b);
    for (HexSlot s : node_hexes(a))
        for (Index e : hex_edges_[s.hex])
            if (edge_nodes_[e] == std::array<Index, 2>{a, b})
                return e;
    return -1;
}

Index Topology::find_quad(const Quad& nodes) const {
    Quad key = nodes;
    std::sort(key.begin(), key.end());
    for (HexSlot s : node_hexes(key[0]))
        for (Index q : hex_quads_[s.hex]) {
            Quad k = quad_nodes(q);
            // (A quad without the key's smallest node as its own smallest is not it: most of
            // the hexes' quads are turned away before sorting.)
            if (std::min({k[0], k[1], k[2], k[3]}) != key[0])
                continue;
            std::sort(k.begin(), k.end());
            if (k == key)
                return q;
        }
    return -1;
}

std::size_t Topology::memory_bytes() const {
    auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    return bytes(hex_edges_) + bytes(hex_quads_) + bytes(edge_nodes_) + bytes(edge_offsets_) +
           bytes(edge_slots_) + bytes(node_offsets_) + bytes(node_slots_) + bytes(quad_slots_) +
           bytes(overfull_);
}

} // namespace hexdual
