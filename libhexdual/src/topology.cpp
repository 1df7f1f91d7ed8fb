#include "hexdual/topology.hpp"

#include "hexdual/hex_tables.hpp"

#include <algorithm>

namespace hexdual {

namespace {

// Counting sort by a key in [0, n): returns the CSR offsets for `keys`.
template <class KeyOf>
std::vector<Index> bucket_offsets(Index n, std::size_t items, KeyOf key_of) {
    std::vector<Index> offsets(static_cast<std::size_t>(n) + 1, 0);
    for (std::size_t i = 0; i < items; ++i)
        ++offsets[key_of(i) + 1];
    for (Index k = 0; k < n; ++k)
        offsets[k + 1] += offsets[k];
    return offsets;
}

} // namespace

Topology::Topology(const HexMesh& mesh) : mesh_(&mesh), num_nodes_(mesh.num_points()) {
    check_indices(mesh);
    build_node_hexes(mesh);
    build_edges(mesh);
    build_quads(mesh);
}

void Topology::build_node_hexes(const HexMesh& mesh) {
    const std::size_t H = mesh.hexes.size();
    node_offsets_ = bucket_offsets(num_nodes_, H * 8, [&](std::size_t i) {
        return mesh.hexes[i / 8][i % 8];
    });
    node_slots_.resize(H * 8);
    std::vector<Index> cursor(node_offsets_.begin(), node_offsets_.end() - 1);
    for (std::size_t h = 0; h < H; ++h)
        for (int c = 0; c < 8; ++c)
            node_slots_[cursor[mesh.hexes[h][c]]++] = static_cast<Index>(h * 8 + c);
}

void Topology::build_edges(const HexMesh& mesh) {
    const std::size_t H = mesh.hexes.size();
    auto ends = [&](std::size_t h, int i) {
        const Index a = mesh.hexes[h][hex::edges[i][0]], b = mesh.hexes[h][hex::edges[i][1]];
        return a < b ? std::array<Index, 2>{a, b} : std::array<Index, 2>{b, a};
    };
    // Bucket every (hex, local edge) by its lower node, then name the distinct upper nodes.
    const auto start = bucket_offsets(num_nodes_, H * 12, [&](std::size_t i) {
        return ends(i / 12, static_cast<int>(i % 12))[0];
    });
    std::vector<Index> upper(H * 12), source(H * 12);
    {
        std::vector<Index> cursor(start.begin(), start.end() - 1);
        for (std::size_t h = 0; h < H; ++h)
            for (int i = 0; i < 12; ++i) {
                const auto e = ends(h, i);
                const Index pos = cursor[e[0]]++;
                upper[pos] = e[1];
                source[pos] = static_cast<Index>(h * 12 + i);
            }
    }
    hex_edges_.resize(H);
    edge_nodes_.clear();
    edge_nodes_.reserve(H * 3 + 64);
    for (Index lo = 0; lo < num_nodes_; ++lo) {
        const Index first = num_edges();
        for (Index pos = start[lo]; pos < start[lo + 1]; ++pos) {
            Index e = first;
            while (e < num_edges() && edge_nodes_[e][1] != upper[pos])
                ++e;
            if (e == num_edges())
                edge_nodes_.push_back({lo, upper[pos]});
            hex_edges_[source[pos] / 12][source[pos] % 12] = e;
        }
    }
    edge_nodes_.shrink_to_fit();
    // Edge -> hexes, in increasing hex order.
    edge_offsets_ = bucket_offsets(num_edges(), H * 12, [&](std::size_t i) {
        return hex_edges_[i / 12][i % 12];
    });
    edge_slots_.resize(H * 12);
    std::vector<Index> cursor(edge_offsets_.begin(), edge_offsets_.end() - 1);
    for (std::size_t h = 0; h < H; ++h)
        for (int i = 0; i < 12; ++i)
            edge_slots_[cursor[hex_edges_[h][i]]++] = static_cast<Index>(h * 12 + i);
}

void Topology::build_quads(const HexMesh& mesh) {
    const std::size_t H = mesh.hexes.size();
    auto sorted_face = [&](std::size_t h, int f) {
        std::array<Index, 4> q;
        for (int i = 0; i < 4; ++i)
            q[i] = mesh.hexes[h][hex::faces[f][i]];
        std::sort(q.begin(), q.end());
        return q;
    };
    const auto start = bucket_offsets(num_nodes_, H * 6, [&](std::size_t i) {
        return sorted_face(i / 6, static_cast<int>(i % 6))[0];
    });
    std::vector<std::array<Index, 3>> rest(H * 6);
    std::vector<Index> source(H * 6);
    {
        std::vector<Index> cursor(start.begin(), start.end() - 1);
        for (std::size_t h = 0; h < H; ++h)
            for (int f = 0; f < 6; ++f) {
                const auto q = sorted_face(h, f);
                const Index pos = cursor[q[0]]++;
                rest[pos] = {q[1], q[2], q[3]};
                source[pos] = static_cast<Index>(h * 6 + f);
            }
    }
    hex_quads_.resize(H);
    quad_slots_.clear();
    quad_slots_.reserve(H * 3 + 64);
    overfull_.clear();
    std::vector<std::array<Index, 3>> keys; // keys of the quads named in the current bucket
    for (Index lo = 0; lo < num_nodes_; ++lo) {
        const Index first = num_quads();
        keys.clear();
        for (Index pos = start[lo]; pos < start[lo + 1]; ++pos) {
            std::size_t k = 0;
            while (k < keys.size() && keys[k] != rest[pos])
                ++k;
            const Index q = first + static_cast<Index>(k);
            if (k == keys.size()) {
                keys.push_back(rest[pos]);
                quad_slots_.push_back({source[pos], -1});
            } else if (quad_slots_[q][1] < 0) {
                quad_slots_[q][1] = source[pos];
            } else {
                overfull_.push_back({q, HexSlot{source[pos] / 6, source[pos] % 6}});
            }
            hex_quads_[source[pos] / 6][source[pos] % 6] = q;
        }
    }
    quad_slots_.shrink_to_fit();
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
