#include "region.hpp"

#include "hexdual/hex_tables.hpp"
#include "hexdual/topology.hpp"

#include <algorithm>
#include <stdexcept>
#include <unordered_set>

namespace hexdual::match {

Tags tags_of(const HexMesh& mesh) {
    Tags t;
    t.names = mesh.surface_names;
    if (!mesh.surface_quads.empty()) {
        t.quads = mesh.surface_quads;
        return t;
    }
    const Topology topo(mesh);
    const Classification cls = classify(mesh, topo);
    for (Index q = 0; q < topo.num_quads(); ++q)
        if (topo.is_boundary_quad(q) && cls.quad_surface[q] >= 0)
            t.quads.push_back({topo.quad_nodes(q), cls.quad_surface[q]});
    for (const auto& [id, name] : cls.surface_names)
        t.names.emplace(id, name);
    return t;
}

namespace {

Quad face_of(const Hex& h, int f) {
    Quad q;
    for (int k = 0; k < 4; ++k)
        q[k] = h[hex::faces[f][k]];
    return q;
}

} // namespace

void build_region(Side& side, int layers) {
    const HexMesh& in = *side.input;
    const Index nn = in.num_points(), nh = in.num_hexes();
    // 0: not reached, 1: reached by an earlier layer, 2: reached by the current one.
    std::vector<char> mark(nn, 0);
    for (const SurfaceQuad& sq : side.tags.quads)
        if (sq.surface == side.surface)
            for (Index v : sq.nodes)
                mark[v] = 1;
    side.in_region.assign(nh, 0);
    // The region's hexes with their layers, ascending: each layer's come ascending from its scan
    // and are merged in (no per-hex table of layers over the whole input, nor a last scan).
    std::vector<std::pair<Index, int>> reached;
    side.exhausted = false;
    for (int layer = 0; layer < layers; ++layer) {
        std::vector<Index> fresh;
        for (Index h = 0; h < nh; ++h) {
            if (side.in_region[h])
                continue;
            for (Index v : in.hexes[h])
                if (mark[v] == 1) {
                    fresh.push_back(h);
                    break;
                }
        }
        if (fresh.empty()) {
            side.exhausted = true;
            break;
        }
        const auto before = static_cast<std::ptrdiff_t>(reached.size());
        for (Index h : fresh) {
            side.in_region[h] = 1;
            reached.emplace_back(h, layer + 1);
            for (Index v : in.hexes[h])
                if (mark[v] == 0)
                    mark[v] = 2;
        }
        std::inplace_merge(reached.begin(), reached.begin() + before, reached.end());
        for (Index h : fresh)
            for (Index v : in.hexes[h])
                if (mark[v] == 2)
                    mark[v] = 1;
    }
    side.region.clear();
    side.hex_layer.clear();
    side.region.reserve(reached.size());
    side.hex_layer.reserve(reached.size());
    for (const auto& [h, layer] : reached) {
        side.region.push_back(h);
        side.hex_layer.push_back(layer);
    }

    HexMesh sub;
    std::vector<Index> to_sub(nn, -1);
    side.sub_to_input.clear();
    for (Index h : side.region) {
        Hex s;
        for (int k = 0; k < 8; ++k) {
            Index& t = to_sub[in.hexes[h][k]];
            if (t < 0) {
                t = static_cast<Index>(side.sub_to_input.size());
                side.sub_to_input.push_back(in.hexes[h][k]);
                sub.points.push_back(in.points[in.hexes[h][k]]);
            }
            s[k] = t;
        }
        sub.add_hex(s, in.block[h]);
    }
    side.sub_nodes = static_cast<Index>(side.sub_to_input.size());
    sub.block_names = in.block_names;
    sub.surface_names = side.tags.names;

    // The input's tags, only those on the region's nodes, in sub-mesh numbering.
    std::unordered_map<QuadKey, std::size_t, QuadKeyHash> tag; // -> index into tags.quads
    side.tag_in_region.assign(side.tags.quads.size(), 0);
    for (std::size_t t = 0; t < side.tags.quads.size(); ++t) {
        const SurfaceQuad& sq = side.tags.quads[t];
        Quad q;
        bool inside = true;
        for (int k = 0; k < 4 && inside; ++k) {
            q[k] = to_sub[sq.nodes[k]];
            inside = q[k] >= 0;
        }
        if (inside)
            tag.emplace(QuadKey(q), t);
    }
    std::int32_t next_id = 1;
    for (const auto& [id, name] : side.tags.names)
        next_id = std::max(next_id, id + 1);
    for (const SurfaceQuad& sq : side.tags.quads)
        next_id = std::max(next_id, sq.surface + 1);
    side.cut.assign(side.sub_nodes, 0);
    side.cut_surface = -1;
    // The sub-mesh's boundary faces, in (hex, face) order, as the hexes are numbered.
    for (const std::size_t i : boundary_faces(sub)) {
        const Quad q = face_of(sub.hexes[i / 6], static_cast<int>(i % 6));
        if (auto it = tag.find(QuadKey(q)); it != tag.end()) {
            // An input boundary quad is a face of one hex at most, so this one is the region's.
            side.tag_in_region[it->second] = 1;
            sub.surface_quads.push_back({q, side.tags.quads[it->second].surface});
            continue;
        }
        side.cut_surface = next_id;
        sub.surface_quads.push_back({q, next_id});
        for (Index v : q)
            side.cut[v] = 1;
    }
    if (side.cut_surface >= 0)
        sub.surface_names[side.cut_surface] = "matching region boundary";
    // A side that may not change is never projected onto: no boundary trees for it.
    side.mesh = side.modifiable ? std::make_unique<EditableMesh>(std::move(sub))
                                : std::make_unique<EditableMesh>(std::move(sub), ClassifyOptions{},
                                                                 EditableMesh::WithoutProjection{});
}

namespace {

// Builds one side's part of the output.
class Appender {
public:
    Appender(Splice& out, const Side& side, std::int32_t block_shift, std::int32_t surface_shift)
        : out_(out), side_(side), block_shift_(block_shift), surface_shift_(surface_shift),
          from_input_(side.input->num_points(), -1),
          base_(out.left_out ? out.left_out->num_points() : 0) {}

    // Per node of the side's edited mesh: its id in the output if the other side already put
    // it there, else -1. Null: no node is shared.
    const std::vector<Index>* shared = nullptr;

    // Reads the edited mesh as it is: its live hexes in slot order and the nodes they use,
    // as compact() would number them, without building that copy.
    void run(std::vector<Index>* edit_to_out) {
        const HexMesh& in = *side_.input;
        const EditableMesh& m = *side_.mesh;
        from_edit_.assign(static_cast<std::size_t>(m.num_nodes()), -1);
        auto edit_node = [&](Index e) {
            Index& o = from_edit_[e];
            if (o >= 0)
                return o;
            if (shared && (*shared)[e] >= 0)
                return o = (*shared)[e];
            if (e < side_.sub_nodes) {
                Index& oi = from_input_[side_.sub_to_input[e]];
                if (oi < 0)
                    oi = add_point(m.point(e));
                return o = oi;
            }
            return o = add_point(m.point(e));
        };
        auto input_node = [&](Index v) {
            Index& o = from_input_[v];
            if (o < 0)
                o = add_point(in.points[v]);
            return o;
        };
        // Hexes in input order (a region hex where it was, if it survived), then new ones. The
        // region's hexes are the edited mesh's first slots, in the same order.
        std::vector<char> emitted(static_cast<std::size_t>(m.num_hex_slots()), 0);
        Index r = 0;
        for (Index h = 0; h < in.num_hexes(); ++h) {
            if (!side_.in_region[h]) {
                Hex o;
                for (int k = 0; k < 8; ++k)
                    o[k] = input_node(in.hexes[h][k]);
                emit(o, in.block[h], false);
                continue;
            }
            const Index slot = r++;
            if (slot >= m.num_hex_slots() || !m.alive(slot))
                continue;
            Hex o;
            bool changed = false;
            for (int k = 0; k < 8; ++k) {
                const Index e = m.hex(slot)[k], v = in.hexes[h][k];
                o[k] = edit_node(e);
                // The same input node at the same place, or the hex was changed.
                changed = changed || e >= side_.sub_nodes || side_.sub_to_input[e] != v ||
                          !(point(o[k]) == in.points[v]);
            }
            emit(o, m.block(slot), changed);
            emitted[slot] = 1;
        }
        for (Index e = 0; e < m.num_hex_slots(); ++e) {
            if (emitted[e] || !m.alive(e))
                continue;
            Hex o;
            for (int k = 0; k < 8; ++k)
                o[k] = edit_node(m.hex(e)[k]);
            emit(o, m.block(e), true);
        }
        // Surfaces: the untouched ones from the input, the region's from the edited mesh.
        for (std::size_t t = 0; t < side_.tags.quads.size(); ++t) {
            const SurfaceQuad& sq = side_.tags.quads[t];
            if (sq.surface == side_.surface || side_.tag_in_region[t])
                continue;
            Quad o;
            for (int k = 0; k < 4; ++k)
                o[k] = input_node(sq.nodes[k]);
            out_.mesh.surface_quads.push_back({o, sq.surface + surface_shift_});
        }
        if (m.has_surface_tags())
            for (const SurfaceQuad& sq : m.surface_quads()) {
                if (sq.surface == side_.surface || sq.surface == side_.cut_surface)
                    continue;
                Quad o;
                for (int k = 0; k < 4; ++k)
                    o[k] = edit_node(sq.nodes[k]);
                out_.mesh.surface_quads.push_back({o, sq.surface + surface_shift_});
            }
        for (const auto& [id, name] : in.block_names)
            out_.mesh.block_names[id + block_shift_] = name;
        for (const auto& [id, name] : side_.tags.names)
            if (id != side_.surface)
                out_.mesh.surface_names[id + surface_shift_] = name;
        if (edit_to_out) {
            edit_to_out->assign(static_cast<std::size_t>(m.num_nodes()), -1);
            for (Index v = 0; v < m.num_nodes(); ++v)
                if (!m.hexes_of_node(v).empty())
                    (*edit_to_out)[v] = edit_node(v);
        }
    }

private:
    Splice& out_;
    const Side& side_;
    std::int32_t block_shift_, surface_shift_;
    std::vector<Index> from_input_, from_edit_;
    Index base_; // the nodes left out before the output's (Splice::left_out)

    Index add_point(Vec3 p) {
        out_.mesh.points.push_back(p);
        return base_ + out_.mesh.num_points() - 1;
    }
    Vec3 point(Index o) const {
        return o < base_ ? out_.left_out->points[o] : out_.mesh.points[o - base_];
    }
    void emit(const Hex& h, std::int32_t block, bool modified) {
        out_.mesh.add_hex(h, block + block_shift_);
        out_.origin.push_back(side_.name);
        out_.modified.push_back(modified ? 1 : 0);
    }
};

std::int32_t shift_for(const std::vector<std::int32_t>& a, const std::vector<std::int32_t>& b) {
    bool collide = false;
    for (std::int32_t x : b)
        collide = collide || std::find(a.begin(), a.end(), x) != a.end();
    if (!collide || a.empty())
        return 0;
    const std::int32_t amax = *std::max_element(a.begin(), a.end());
    const std::int32_t bmin = *std::min_element(b.begin(), b.end());
    return amax + 1 - bmin;
}

std::vector<std::int32_t> block_ids(const HexMesh& m) {
    // A mesh has a handful of blocks and a million hexes: gather the distinct ids as they come
    // (runs of one id are the rule) rather than sorting a copy of every hex's.
    std::vector<std::int32_t> ids;
    for (const std::int32_t id : m.block)
        if ((ids.empty() || ids.back() != id) && std::find(ids.begin(), ids.end(), id) == ids.end())
            ids.push_back(id);
    for (const auto& [id, name] : m.block_names)
        ids.push_back(id);
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    return ids;
}

std::vector<std::int32_t> surface_ids(const Side& s) {
    std::vector<std::int32_t> ids;
    for (const SurfaceQuad& q : s.tags.quads)
        ids.push_back(q.surface);
    for (const auto& [id, name] : s.tags.names)
        ids.push_back(id);
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    return ids;
}

} // namespace

Splice verbatim(const Side& s, Index more_hexes, Index more_points, bool copy) {
    const HexMesh& in = *s.input;
    Splice out;
    if (copy) {
        const auto hexes = static_cast<std::size_t>(in.num_hexes() + more_hexes);
        out.mesh.points.reserve(static_cast<std::size_t>(in.num_points() + more_points));
        out.mesh.points.assign(in.points.begin(), in.points.end());
        out.mesh.hexes.reserve(hexes);
        out.mesh.hexes.assign(in.hexes.begin(), in.hexes.end());
        out.mesh.block.reserve(hexes);
        out.mesh.block.assign(in.block.begin(), in.block.end());
        out.origin.reserve(hexes);
        out.origin.assign(in.hexes.size(), s.name);
        out.modified.reserve(hexes);
        out.modified.assign(in.hexes.size(), 0);
    } else {
        out.left_out = &in;
        out.mesh.points.reserve(static_cast<std::size_t>(more_points));
        for (auto* v : {&out.origin, &out.modified})
            v->reserve(static_cast<std::size_t>(more_hexes));
        out.mesh.hexes.reserve(static_cast<std::size_t>(more_hexes));
        out.mesh.block.reserve(static_cast<std::size_t>(more_hexes));
    }
    for (const SurfaceQuad& sq : s.tags.quads)
        if (sq.surface != s.surface)
            out.mesh.surface_quads.push_back(sq);
    out.mesh.block_names = in.block_names;
    for (const auto& [id, name] : s.tags.names)
        if (id != s.surface)
            out.mesh.surface_names[id] = name;
    return out;
}

Splice splice(const Side& first, const Side& second,
              const std::unordered_map<Index, Index>& second_to_first, bool shift_ids,
              Splice started) {
    Splice out = std::move(started);
    std::vector<Index> first_to_out;
    if (out.left_out || out.mesh.num_hexes() > 0 || out.mesh.num_points() > 0) {
        // verbatim(): the first side's nodes kept their input numbers, which holds only for a
        // region that was never edited.
        if (first.mesh->num_nodes() != first.sub_nodes ||
            first.mesh->num_live_hexes() != static_cast<Index>(first.region.size()))
            throw std::logic_error("splice: side " + std::string(1, first.name) +
                                   " was copied verbatim but its region has changed");
        first_to_out.assign(first.sub_to_input.begin(), first.sub_to_input.end());
    } else {
        // Room for everything up front: the output is the size of both inputs, and growing
        // vectors of a million hexes costs more than filling them.
        Index hexes = 0, points = 0;
        for (const Side* s : {&first, &second}) {
            hexes += s->input->num_hexes() - static_cast<Index>(s->region.size()) +
                     s->mesh->num_live_hexes();
            points += s->input->num_points() - s->sub_nodes + s->mesh->num_nodes();
        }
        out.mesh.hexes.reserve(hexes);
        out.mesh.block.reserve(hexes);
        out.origin.reserve(hexes);
        out.modified.reserve(hexes);
        out.mesh.points.reserve(points);
        Appender pa(out, first, 0, 0);
        pa.run(&first_to_out);
    }
    Appender pb(out, second,
                shift_ids ? shift_for(block_ids(*first.input), block_ids(*second.input)) : 0,
                shift_ids ? shift_for(surface_ids(first), surface_ids(second)) : 0);
    std::vector<Index> shared(static_cast<std::size_t>(second.mesh->num_nodes()), -1);
    for (const auto& [e, f] : second_to_first)
        shared[e] = first_to_out[f];
    pb.shared = &shared;
    pb.run(nullptr);
    return out;
}

} // namespace hexdual::match
