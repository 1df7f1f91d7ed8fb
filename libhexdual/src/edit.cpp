#include "hexdual/edit.hpp"

#include "hexdual/hex_tables.hpp"
#include "hexdual/quality.hpp"
#include "hexdual/topology.hpp"

#include <algorithm>
#include <deque>
#include <stdexcept>
#include <unordered_set>

namespace hexdual {

std::vector<std::size_t> boundary_faces(const HexMesh& m) {
    const auto nf = static_cast<std::size_t>(m.num_hexes()) * 6;
    std::vector<QuadKey> key;
    key.reserve(nf);
    for (const Hex& hx : m.hexes)
        for (const auto& f : hex::faces)
            key.emplace_back(Quad{hx[f[0]], hx[f[1]], hx[f[2]], hx[f[3]]});
    // A counting sort of the faces by smallest node; then each bucket is compared within.
    std::vector<std::size_t> start(m.points.size() + 1, 0), order(nf);
    for (const QuadKey& k : key)
        ++start[static_cast<std::size_t>(k.n[0]) + 1];
    for (std::size_t v = 1; v < start.size(); ++v)
        start[v] += start[v - 1];
    {
        std::vector<std::size_t> fill(start.begin(), start.end() - 1);
        for (std::size_t i = 0; i < nf; ++i)
            order[fill[static_cast<std::size_t>(key[i].n[0])]++] = i;
    }
    std::vector<char> shared(nf, 0);
    for (std::size_t v = 0; v + 1 < start.size(); ++v)
        for (std::size_t x = start[v]; x < start[v + 1]; ++x)
            for (std::size_t y = x + 1; y < start[v + 1]; ++y)
                if (key[order[x]] == key[order[y]])
                    shared[order[x]] = shared[order[y]] = 1;
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < nf; ++i)
        if (!shared[i])
            out.push_back(i);
    return out;
}

EditableMesh::EditableMesh(HexMesh mesh, const ClassifyOptions& options)
    : EditableMesh(std::move(mesh), options, true) {}

EditableMesh::EditableMesh(HexMesh mesh, const ClassifyOptions& options, WithoutProjection)
    : EditableMesh(std::move(mesh), options, false) {}

EditableMesh::EditableMesh(HexMesh mesh, const ClassifyOptions& options, bool projection) {
    check_indices(mesh);
    const Topology topo(mesh);
    cls_ = classify(mesh, topo, options);
    if (projection)
        geometry_ = std::make_unique<BoundaryGeometry>(mesh, topo, cls_);
    std::size_t tagged = 0;
    for (Index q = 0; q < topo.num_quads(); ++q)
        tagged += cls_.quad_surface[q] >= 0;
    original_quad_surface_.reserve(tagged);
    for (Index q = 0; q < topo.num_quads(); ++q)
        if (cls_.quad_surface[q] >= 0)
            original_quad_surface_.emplace(QuadKey(topo.quad_nodes(q)), cls_.quad_surface[q]);
    had_surface_tags_ = !mesh.surface_quads.empty();
    block_names_ = std::move(mesh.block_names);
    surface_names_ = std::move(mesh.surface_names);
    entity_ = cls_.node;
    points_ = std::move(mesh.points);
    hexes_.assign(mesh.hexes.begin(), mesh.hexes.end());
    block_.assign(mesh.block.begin(), mesh.block.end());
    alive_.assign(hexes_.size(), 1);
    live_hexes_ = static_cast<Index>(hexes_.size());
    node_hexes_.resize(points_.size());
    for (Index h = 0; h < num_hex_slots(); ++h)
        for (Index v : hexes_[h])
            node_hexes_[v].push_back(h);
}

EditableMesh::~EditableMesh() = default;
EditableMesh::EditableMesh(EditableMesh&&) noexcept = default;
EditableMesh& EditableMesh::operator=(EditableMesh&&) noexcept = default;

int EditableMesh::local_edge(Index h, Index a, Index b) const {
    const int ca = local_corner(h, a), cb = local_corner(h, b);
    if (ca < 0 || cb < 0)
        return -1;
    for (int e = 0; e < 12; ++e) {
        const auto& [p, q] = hex::edges[e];
        if ((p == ca && q == cb) || (p == cb && q == ca))
            return e;
    }
    return -1;
}

namespace {
// Corner bit masks of the six faces.
constexpr std::array<unsigned, 6> face_masks = [] {
    std::array<unsigned, 6> m{};
    for (int f = 0; f < 6; ++f)
        for (int c : hex::faces[f])
            m[f] |= 1u << c;
    return m;
}();
} // namespace

int EditableMesh::local_face(Index h, const Quad& q) const {
    // Diagonal corners first: callers try the hexes at one node of q, and of those only the
    // one or two that have q also have the node opposite (most of the others share an edge).
    unsigned mask = 0;
    for (const int k : {0, 2, 1, 3}) {
        const int c = local_corner(h, q[static_cast<std::size_t>(k)]);
        if (c < 0)
            return -1;
        mask |= 1u << c;
    }
    for (int f = 0; f < 6; ++f)
        if (face_masks[f] == mask)
            return f;
    return -1;
}

Quad EditableMesh::face_nodes(Index h, int f) const {
    const auto& hx = hexes_[h];
    return {hx[hex::faces[f][0]], hx[hex::faces[f][1]], hx[hex::faces[f][2]], hx[hex::faces[f][3]]};
}

void EditableMesh::edge_neighbours(Index v, std::vector<Index>& out) const {
    // Each neighbour comes up two to four times (once per hex around its edge), and a node has
    // half a dozen or so: kept once each as they come, then sorted, which is cheaper than
    // sorting all of them and removing the repeats.
    out.clear();
    for (Index h : node_hexes_[v])
        for (int n : hex::corner_frames[local_corner(h, v)]) {
            const Index w = hexes_[h][n];
            if (std::find(out.begin(), out.end(), w) == out.end())
                out.push_back(w);
        }
    for (std::size_t i = 1; i < out.size(); ++i) // insertion sort: a few entries
        for (std::size_t j = i; j > 0 && out[j] < out[j - 1]; --j)
            std::swap(out[j], out[j - 1]);
}

std::vector<Index> EditableMesh::hexes_of_edge(Index a, Index b) const {
    std::vector<Index> out;
    for (Index h : node_hexes_[a])
        if (local_edge(h, a, b) >= 0)
            out.push_back(h);
    return out;
}

std::vector<Index> EditableMesh::hexes_of_face(const Quad& q) const {
    std::vector<Index> out;
    for_hexes_of_face(q, [&](Index h, int) { out.push_back(h); });
    return out;
}

int EditableMesh::face_hex_count(const Quad& q) const {
    int n = 0;
    for_hexes_of_face(q, [&](Index, int) { ++n; });
    return n;
}

std::vector<std::int32_t> EditableMesh::edge_surfaces(Index a, Index b) const {
    std::vector<std::int32_t> out;
    for (Index h : hexes_of_edge(a, b)) {
        for (int f = 0; f < 6; ++f) {
            const Quad q = face_nodes(h, f);
            if (std::find(q.begin(), q.end(), a) == q.end() ||
                std::find(q.begin(), q.end(), b) == q.end())
                continue;
            if (face_hex_count(q) == 1)
                out.push_back(quad_surface(q));
        }
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

bool EditableMesh::is_boundary_edge(Index a, Index b) const {
    for (Index h : hexes_of_edge(a, b))
        for (int f = 0; f < 6; ++f) {
            const Quad q = face_nodes(h, f);
            if (std::find(q.begin(), q.end(), a) != q.end() &&
                std::find(q.begin(), q.end(), b) != q.end() && face_hex_count(q) == 1)
                return true;
        }
    return false;
}

void detail::QuadTable::reserve(std::size_t n) {
    std::size_t capacity = 16;
    int bits = 4;
    while (capacity < 2 * n) {
        capacity *= 2;
        ++bits;
    }
    if (capacity <= slots_.size())
        return;
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(capacity, Slot{});
    shift_ = 64 - bits;
    size_ = 0;
    for (const Slot& s : old)
        if (s.n[0] >= 0) {
            QuadKey k(s.n); // (already sorted: the network leaves it as it is)
            emplace(k, s.value);
        }
}

void detail::QuadTable::emplace(const QuadKey& k, std::int32_t value) {
    if (2 * (size_ + 1) > slots_.size())
        reserve(2 * (size_ + 1));
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = home(k);; i = (i + 1) & mask) {
        Slot& s = slots_[i];
        if (s.n[0] < 0) {
            s.n = k.n;
            s.value = value;
            ++size_;
            return;
        }
        if (s.n == k.n)
            return;
    }
}

const std::int32_t* detail::QuadTable::find(const QuadKey& k) const {
    if (slots_.empty())
        return nullptr;
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = home(k);; i = (i + 1) & mask) {
        const Slot& s = slots_[i];
        if (s.n[0] < 0)
            return nullptr;
        if (s.n == k.n)
            return &s.value;
    }
}

std::int32_t EditableMesh::quad_surface(const Quad& q) const {
    if (const std::int32_t* s = original_quad_surface_.find(QuadKey(q)))
        return *s;
    // The smallest surface all four nodes lie on, or -1. (No lists: this runs for every new
    // face a scan of the interface meets.) The candidates are those of the node on fewest
    // surfaces: one for a node inside a surface, two on a curve.
    auto count = [&](Entity e) -> std::size_t {
        switch (e.dim) {
        case Dim::surface:
            return 1;
        case Dim::curve:
            return 2;
        case Dim::vertex:
            return cls_.vertex_surfaces[e.id].size();
        case Dim::volume:
            break;
        }
        return 0;
    };
    auto candidate = [&](Entity e, std::size_t i) -> std::int32_t {
        switch (e.dim) {
        case Dim::surface:
            return e.id;
        case Dim::curve:
            return cls_.curves[e.id].surfaces[i];
        default:
            return cls_.vertex_surfaces[e.id][i];
        }
    };
    Entity fewest = entity_[q[0]];
    for (int k = 1; k < 4; ++k)
        if (count(entity_[q[k]]) < count(fewest))
            fewest = entity_[q[k]];
    std::int32_t best = -1;
    for (std::size_t i = 0; i < count(fewest); ++i) {
        const std::int32_t s = candidate(fewest, i);
        if (best >= 0 && s >= best)
            continue;
        bool all = true;
        for (Index v : q)
            all = all && cls_.on_surface(entity_[v], s);
        if (all)
            best = s;
    }
    return best;
}

Entity EditableMesh::entity_for_surfaces(Entity near,
                                         const std::vector<std::int32_t>& surfaces) const {
    if (near.dim == Dim::volume || near.dim == Dim::surface || surfaces.empty())
        return near;
    if (near.dim == Dim::curve) {
        const auto& cs = cls_.curves[near.id].surfaces;
        const bool has0 = std::find(surfaces.begin(), surfaces.end(), cs[0]) != surfaces.end();
        const bool has1 = std::find(surfaces.begin(), surfaces.end(), cs[1]) != surfaces.end();
        if (has0 && !has1)
            return {Dim::surface, cs[0]};
        if (has1 && !has0)
            return {Dim::surface, cs[1]};
        return near;
    }
    // A vertex: one surface -> that surface; two -> the curve through the vertex between them.
    if (surfaces.size() == 1)
        return {Dim::surface, surfaces[0]};
    if (surfaces.size() == 2) {
        for (Index c : cls_.vertex_curves[near.id]) {
            auto s = cls_.curves[c].surfaces;
            if ((s[0] == surfaces[0] && s[1] == surfaces[1]) ||
                (s[0] == surfaces[1] && s[1] == surfaces[0]))
                return {Dim::curve, c};
        }
    }
    return near;
}

LocalSheet EditableMesh::sheet(Index a, Index b, const std::function<bool(Index)>& until) const {
    LocalSheet s;
    std::unordered_set<std::uint64_t> seen;
    std::unordered_map<Index, std::size_t> hex_pos;
    std::deque<std::array<Index, 2>> queue;
    seen.insert(edge_key(a, b));
    queue.push_back({a, b});
    while (!queue.empty()) {
        const auto e = queue.front();
        queue.pop_front();
        s.edges.push_back(e);
        for (Index h : node_hexes_[e[0]].view()) { // (hexes_of_edge(), without its list)
            const int edge = local_edge(h, e[0], e[1]);
            if (edge < 0)
                continue;
            const int k = hex::edge_class(edge);
            auto [it, fresh] = hex_pos.emplace(h, s.hexes.size());
            if (fresh) {
                s.hexes.push_back(h);
                s.classes.push_back(0);
                if (until && until(h)) {
                    s.stopped = true;
                    return s;
                }
            }
            auto& mask = s.classes[it->second];
            if (mask & (1u << k))
                continue;
            mask = static_cast<std::uint8_t>(mask | (1u << k));
            for (int le = 4 * k; le < 4 * k + 4; ++le) {
                const Index p = hexes_[h][hex::edges[le][0]], q = hexes_[h][hex::edges[le][1]];
                if (seen.insert(edge_key(p, q)).second)
                    queue.push_back({p, q});
            }
        }
    }
    for (auto m : s.classes)
        if (m & (m - 1))
            s.self_intersecting = true;
    return s;
}

std::optional<double> EditableMesh::scaled_jacobian(Index h) const {
    return hexdual::scaled_jacobian(corners(h));
}

void EditableMesh::unlink(Index h) {
    for (Index v : hexes_[h])
        node_hexes_[v].remove(h);
}

void EditableMesh::link(Index h) {
    for (Index v : hexes_[h])
        if (auto& l = node_hexes_[v]; !l.contains(h))
            l.push_back(h);
}

Index EditableMesh::add_node(Vec3 p, Entity e) {
    points_.push_back(p);
    entity_.push_back(e);
    node_hexes_.emplace_back();
    if (journaling_)
        journal_.push_back({Undo::node_added, num_nodes() - 1});
    return num_nodes() - 1;
}

Index EditableMesh::add_hex(const Hex& nodes, std::int32_t block) {
    const Index h = num_hex_slots();
    hexes_.push_back(nodes);
    block_.push_back(block);
    alive_.push_back(1);
    ++live_hexes_;
    link(h);
    if (journaling_)
        journal_.push_back({Undo::hex_added, h});
    return h;
}

void EditableMesh::remove_hex(Index h) {
    if (!alive_[h])
        return;
    unlink(h);
    alive_[h] = 0;
    --live_hexes_;
    if (journaling_)
        journal_.push_back({Undo::hex_removed, h});
}

void EditableMesh::set_hex(Index h, const Hex& nodes) {
    if (journaling_)
        journal_.push_back({Undo::hex_changed, h, hexes_[h]});
    unlink(h);
    hexes_[h] = nodes;
    link(h);
}

void EditableMesh::move_node(Index v, Vec3 p) {
    if (journaling_)
        journal_.push_back({Undo::node_moved, v, {}, points_[v]});
    points_[v] = p;
}

void EditableMesh::set_entity(Index v, Entity e) {
    if (journaling_)
        journal_.push_back({Undo::entity_changed, v, {}, {}, entity_[v]});
    entity_[v] = e;
}

void EditableMesh::begin_edit() {
    if (marks_.empty())
        journal_.clear();
    marks_.push_back(journal_.size());
    journaling_ = true;
}

void EditableMesh::commit() {
    if (marks_.empty())
        return;
    marks_.pop_back();
    if (marks_.empty()) {
        journal_.clear();
        journaling_ = false;
    }
}

void EditableMesh::rollback() {
    const std::size_t mark = marks_.empty() ? 0 : marks_.back();
    if (!marks_.empty())
        marks_.pop_back();
    const bool outer = !marks_.empty();
    journaling_ = false;
    for (auto it = journal_.rbegin(); it != journal_.rend() - static_cast<std::ptrdiff_t>(mark);
         ++it) {
        switch (it->kind) {
        case Undo::node_added:
            points_.pop_back();
            entity_.pop_back();
            node_hexes_.pop_back();
            break;
        case Undo::hex_added:
            unlink(it->id);
            hexes_.pop_back();
            block_.pop_back();
            alive_.pop_back();
            --live_hexes_;
            break;
        case Undo::hex_removed:
            alive_[it->id] = 1;
            ++live_hexes_;
            link(it->id);
            break;
        case Undo::hex_changed:
            unlink(it->id);
            hexes_[it->id] = it->hex;
            link(it->id);
            break;
        case Undo::node_moved:
            points_[it->id] = it->p;
            break;
        case Undo::entity_changed:
            entity_[it->id] = it->e;
            break;
        }
    }
    journal_.resize(mark);
    journaling_ = outer;
}

const BoundaryGeometry& EditableMesh::geometry() const {
    if (!geometry_)
        throw std::logic_error("EditableMesh: this mesh was built without its boundary trees "
                               "(WithoutProjection), so nothing can be projected onto it");
    return *geometry_;
}

Vec3 EditableMesh::project(Entity e, Vec3 p) const {
    return geometry().project(e, p);
}

Vec3 EditableMesh::project_node(Index v, Vec3 p) const {
    return geometry().project(entity(v), p, point(v));
}

std::vector<SurfaceQuad> EditableMesh::surface_quads() const {
    // A face on the boundary has its four nodes on it, classified on a surface, curve or vertex
    // (the operators keep that), so only such faces are looked up; no table of every face is
    // built. (On the benchmark the region has 43,000 hexes and a few thousand boundary faces.)
    std::vector<SurfaceQuad> out;
    for (Index h = 0; h < num_hex_slots(); ++h) {
        if (!alive_[h])
            continue;
        for (int f = 0; f < 6; ++f) {
            const Quad q = face_nodes(h, f);
            bool on_boundary = true;
            for (int k = 0; k < 4 && on_boundary; ++k)
                on_boundary = entity_[q[k]].dim != Dim::volume;
            // (h itself is one of the face's hexes: another one makes it interior.)
            if (!on_boundary || face_hex_count(q) > 1)
                continue;
            if (const std::int32_t s = quad_surface(q); s >= 0)
                out.push_back({q, s});
        }
    }
    return out;
}

HexMesh EditableMesh::compact(Numbering* numbering) const {
    HexMesh out;
    std::vector<Index> node_map(points_.size(), -1), hex_map(hexes_.size(), -1);
    for (Index v = 0; v < num_nodes(); ++v)
        if (!node_hexes_[v].empty()) {
            node_map[v] = out.num_points();
            out.points.push_back(points_[v]);
        }
    for (Index h = 0; h < num_hex_slots(); ++h) {
        if (!alive_[h])
            continue;
        Hex hx;
        for (int i = 0; i < 8; ++i)
            hx[i] = node_map[hexes_[h][i]];
        hex_map[h] = out.add_hex(hx, block_[h]);
    }
    out.block_names = block_names_;
    out.surface_names = surface_names_;
    if (had_surface_tags_) {
        for (const SurfaceQuad& sq : surface_quads())
            out.surface_quads.push_back({{node_map[sq.nodes[0]], node_map[sq.nodes[1]],
                                          node_map[sq.nodes[2]], node_map[sq.nodes[3]]},
                                         sq.surface});
#ifndef NDEBUG
        // The full scan, to check surface_quads()'s shortcut in the debug (sanitizer) build.
        std::vector<Index> back(out.points.size());
        for (Index v = 0; v < num_nodes(); ++v)
            if (node_map[v] >= 0)
                back[node_map[v]] = v;
        std::size_t n = 0;
        for (const std::size_t i : boundary_faces(out)) {
            const Hex& hx = out.hexes[i / 6];
            const auto& f = hex::faces[i % 6];
            const Quad nq{hx[f[0]], hx[f[1]], hx[f[2]], hx[f[3]]};
            const std::int32_t s =
                quad_surface({back[nq[0]], back[nq[1]], back[nq[2]], back[nq[3]]});
            if (s < 0)
                continue;
            if (n >= out.surface_quads.size() || out.surface_quads[n].nodes != nq ||
                out.surface_quads[n].surface != s)
                throw std::logic_error("EditableMesh::compact: boundary face " + std::to_string(i) +
                                       " of the compacted mesh has a node classified inside the "
                                       "volume");
            ++n;
        }
        if (n != out.surface_quads.size())
            throw std::logic_error("EditableMesh::compact: a surface quad is not a boundary face");
#endif
    }
    if (numbering)
        *numbering = {std::move(node_map), std::move(hex_map)};
    return out;
}

} // namespace hexdual
