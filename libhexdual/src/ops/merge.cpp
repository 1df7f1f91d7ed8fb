#include "merge.hpp"

#include "hexdual/hex_tables.hpp"
#include "hexdual/quality.hpp"

#include <algorithm>
#include <map>
#include <unordered_set>
#include <utility>

namespace hexdual::ops::detail {

std::string describe(const EditableMesh& mesh, Entity e) {
    switch (e.dim) {
    case Dim::vertex:
        return "geometric vertex " + std::to_string(e.id) + " (node " +
               std::to_string(mesh.classification().vertex_node[e.id]) + " of the input)";
    case Dim::curve: {
        const auto& s = mesh.classification().curves[e.id].surfaces;
        return "curve " + std::to_string(e.id) + " (between surfaces " + std::to_string(s[0]) +
               " and " + std::to_string(s[1]) + ")";
    }
    case Dim::surface:
        return "surface " + std::to_string(e.id);
    case Dim::volume:
        break;
    }
    return "the volume";
}

std::optional<Refusal> not_an_edge(const EditableMesh& mesh, Index a, Index b) {
    if (a >= 0 && b >= 0 && a < mesh.num_nodes() && b < mesh.num_nodes() &&
        !mesh.hexes_of_edge(a, b).empty())
        return std::nullopt;
    return Refusal{"nodes " + std::to_string(a) + " and " + std::to_string(b) +
                       " are not joined by an edge of the mesh; give two nodes of one hex edge.",
                   {a, b}};
}

namespace {

Index find(std::unordered_map<Index, Index>& parent, Index v) {
    auto it = parent.find(v);
    if (it == parent.end())
        return v;
    Index root = v;
    while (true) {
        auto p = parent.find(root);
        if (p == parent.end() || p->second == root)
            break;
        root = p->second;
    }
    parent[v] = root;
    return root;
}

std::string ids(const std::vector<Index>& v) {
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i)
        s += (i ? ", " : "") + std::to_string(v[i]);
    return s;
}

} // namespace

std::variant<MergePlan, Refusal> plan_merge(const EditableMesh& mesh,
                                            const std::vector<std::array<Index, 2>>& pairs,
                                            const std::vector<Index>& flattened,
                                            const std::string& what) {
    const auto& cls = mesh.classification();
    // Union the pairs; the smallest id represents its class, so that merging back what an
    // insertion created restores the original node ids.
    std::unordered_map<Index, Index> parent;
    for (const auto& [a, b] : pairs) {
        Index ra = find(parent, a), rb = find(parent, b);
        parent.emplace(ra, ra);
        parent.emplace(rb, rb);
        if (ra == rb)
            continue;
        if (rb < ra)
            std::swap(ra, rb);
        parent[rb] = ra;
    }
    std::map<Index, std::vector<Index>> classes;
    for (const auto& [v, p] : parent)
        classes[find(parent, v)].push_back(v);

    MergePlan plan;
    std::optional<Refusal> conflict;
    int conflict_rank = -1, conflicts = 0;
    for (auto& [root, members] : classes) {
        std::sort(members.begin(), members.end());
        // The most constrained entity must be contained in every other member's.
        std::optional<Entity> most;
        for (Index v : members) {
            const Entity e = mesh.entity(v);
            if (!most || static_cast<int>(e.dim) < static_cast<int>(most->dim))
                most = e;
        }
        for (Index v : members) {
            const Entity e = mesh.entity(v);
            if (!cls.contains(e, *most)) {
                Index w = members.front();
                for (Index u : members)
                    if (mesh.entity(u) == *most)
                        w = u;
                // Report the least constrained conflict: "surface 5 against surface 6" says
                // more about a sheet than the corners where it also fails.
                const int rank = std::min(static_cast<int>(e.dim), static_cast<int>(most->dim));
                if (!conflict || rank > conflict_rank) {
                    conflict_rank = rank;
                    conflict = Refusal{
                        what + " would merge node " + std::to_string(v) + " on " +
                            describe(mesh, e) + " with node " + std::to_string(w) + " on " +
                            describe(mesh, *most) +
                            "; neither entity contains the other, so the merged node could not "
                            "stay on both. Insert a sheet between them first (pillow or dice), "
                            "or choose another sheet.",
                        {v, w}};
                }
                ++conflicts;
            }
        }
        if (conflicts)
            continue;
        Vec3 sum{};
        int n = 0;
        Index on_most = -1; // a member on the most constrained entity: where projection starts
        for (Index v : members)
            if (mesh.entity(v) == *most || most->dim == Dim::volume) {
                sum = sum + mesh.point(v);
                ++n;
                on_most = v;
            }
        Vec3 p = (1.0 / n) * sum;
        if (most->dim != Dim::volume)
            p = mesh.project_node(on_most, p);
        plan.position[root] = p;
        plan.entity[root] = *most;
        for (Index v : members)
            plan.rep[v] = root;
    }

    if (conflict) {
        if (conflicts > 1)
            conflict->reason += " (" + std::to_string(conflicts - 1) +
                                " more merges of this operation conflict as well)";
        return *conflict;
    }
    const std::unordered_set<Index> flat(flattened.begin(), flattened.end());
    plan.removed.assign(flattened.begin(), flattened.end());
    auto mapped = [&](Index v) {
        auto it = plan.rep.find(v);
        return it == plan.rep.end() ? v : it->second;
    };
    // Every hex touching a merged node either flattens or survives with eight distinct nodes.
    std::vector<Index> affected;
    {
        std::unordered_set<Index> seen;
        for (const auto& [v, r] : plan.rep)
            for (Index h : mesh.hexes_of_node(v))
                if (!flat.count(h) && seen.insert(h).second)
                    affected.push_back(h);
        std::sort(affected.begin(), affected.end());
    }
    for (Index h : flattened) {
        Hex hx = mesh.hex(h);
        for (Index& v : hx)
            v = mapped(v);
        std::sort(hx.begin(), hx.end());
        if (std::unique(hx.begin(), hx.end()) - hx.begin() > 6)
            return Refusal{what + ": hex " + std::to_string(h) + " would not flatten (internal " +
                               "inconsistency in the merge set); please report this mesh.",
                           {h}};
    }
    for (Index h : affected) {
        Hex hx = mesh.hex(h);
        for (auto& v : hx)
            v = mapped(v);
        std::array<Index, 8> s = hx;
        std::sort(s.begin(), s.end());
        if (std::adjacent_find(s.begin(), s.end()) != s.end())
            return Refusal{what + " would make hex " + std::to_string(h) +
                               " degenerate (two of its corners would merge). The sheet "
                               "touches itself there; extract a neighbouring sheet first.",
                           {h}};
        plan.changed.emplace(h, hx);
    }
    // Faces after the merge: a face holding a merged node can only be shared by affected hexes.
    std::unordered_map<QuadKey, std::vector<Index>, QuadKeyHash> face_hexes;
    // (Every representative is in plan.rep too, as its own. A flag per node: this is asked for
    // every face of every affected hex, twice.)
    std::vector<char> merged_node(static_cast<std::size_t>(mesh.num_nodes()), 0);
    for (const auto& [v, r] : plan.rep)
        merged_node[static_cast<std::size_t>(v)] = 1;
    auto has_merged = [&](const Quad& q) {
        for (Index v : q)
            if (merged_node[static_cast<std::size_t>(v)])
                return true;
        return false;
    };
    for (Index h : affected) {
        const Hex& hx = plan.changed.at(h);
        for (int f = 0; f < 6; ++f) {
            Quad q;
            for (int i = 0; i < 4; ++i)
                q[i] = hx[hex::faces[f][i]];
            if (has_merged(q))
                face_hexes[QuadKey(q)].push_back(h);
        }
    }
    for (const auto& [key, hs] : face_hexes) {
        if (hs.size() > 2)
            return Refusal{what + " would make hexes " + ids(hs) +
                               " share one face (a face may have at most two hexes).",
                           hs};
    }
    std::vector<Index> unmerged_face;          // (scratch)
    std::vector<std::pair<Index, int>> across; // (scratch, kept between hexes: no allocation)
    for (Index h : affected) {
        const Hex& hx = plan.changed.at(h);
        // The hexes across h's faces, each with how many faces it shares with h (a few).
        across.clear();
        auto count = [&](Index o) {
            for (auto& [x, n] : across)
                if (x == o)
                    return ++n;
            across.emplace_back(o, 1);
            return 1;
        };
        for (int f = 0; f < 6; ++f) {
            Quad q;
            for (int i = 0; i < 4; ++i)
                q[i] = hx[hex::faces[f][i]];
            // Faces without a merged node keep the neighbours they have now.
            const bool merged = has_merged(q);
            if (!merged)
                unmerged_face = mesh.hexes_of_face(q);
            const std::vector<Index>& others = merged ? face_hexes.at(QuadKey(q)) : unmerged_face;
            for (Index o : others)
                if (o != h && !flat.count(o) && count(o) == 2)
                    return Refusal{what + " would make hexes " + std::to_string(h) + " and " +
                                       std::to_string(o) +
                                       " share two faces (a doublet, which cannot be shaped "
                                       "well). Insert a sheet there first (pillow the hexes "
                                       "around the low-valence edge), or choose another sheet.",
                                   {h, o}};
        }
    }
    // Boundary doublets: two boundary quads sharing two edges after the merge.
    {
        std::vector<Quad> bquads;
        for (const auto& [key, hs] : face_hexes)
            if (hs.size() == 1) {
                const Hex& hx = plan.changed.at(hs[0]);
                for (int f = 0; f < 6; ++f) {
                    Quad q;
                    for (int i = 0; i < 4; ++i)
                        q[i] = hx[hex::faces[f][i]];
                    if (QuadKey(q) == key)
                        bquads.push_back(q);
                }
            }
        // Unaffected boundary quads next to them can pair with them too.
        std::unordered_set<Index> nodes;
        for (const auto& q : bquads)
            for (Index v : q)
                if (!plan.rep.count(v))
                    nodes.insert(v);
        std::unordered_set<QuadKey, QuadKeyHash> have;
        for (const auto& q : bquads)
            have.insert(QuadKey(q));
        for (Index v : nodes)
            for (Index h : mesh.hexes_of_node(v)) {
                if (flat.count(h) || plan.changed.count(h))
                    continue;
                for (int f = 0; f < 6; ++f) {
                    const Quad q = mesh.face_nodes(h, f);
                    if (std::find(q.begin(), q.end(), v) == q.end() || have.count(QuadKey(q)))
                        continue;
                    if (mesh.face_hex_count(q) == 1) {
                        have.insert(QuadKey(q));
                        bquads.push_back(q);
                    }
                }
            }
        std::unordered_map<std::uint64_t, std::vector<std::size_t>> edge_quads;
        for (std::size_t i = 0; i < bquads.size(); ++i)
            for (int k = 0; k < 4; ++k)
                edge_quads[edge_key(bquads[i][k], bquads[i][(k + 1) % 4])].push_back(i);
        for (std::size_t i = 0; i < bquads.size(); ++i) {
            std::map<std::size_t, int> shared;
            for (int k = 0; k < 4; ++k)
                for (std::size_t j : edge_quads[edge_key(bquads[i][k], bquads[i][(k + 1) % 4])])
                    if (j != i && ++shared[j] == 2) {
                        const auto& q = bquads[i];
                        return Refusal{what +
                                           " would make two boundary quads share two edges "
                                           "(a boundary doublet) at quad " +
                                           std::to_string(q[0]) + "," + std::to_string(q[1]) + "," +
                                           std::to_string(q[2]) + "," + std::to_string(q[3]) +
                                           ". Pillow the hexes there first, or choose another "
                                           "sheet.",
                                       {q[0], q[1], q[2], q[3]}};
                    }
        }
    }
    return plan;
}

EditResult apply_merge(EditableMesh& mesh, MergePlan plan) {
    EditResult r;
    std::unordered_set<Index> region;
    for (Index h : plan.removed) {
        mesh.remove_hex(h);
        r.removed_hexes.push_back(h);
    }
    for (auto& [h, hx] : plan.changed) {
        mesh.set_hex(h, hx);
        r.changed_hexes.push_back(h);
        for (Index v : hx)
            region.insert(v);
    }
    for (const auto& [v, p] : plan.position) {
        mesh.move_node(v, p);
        mesh.set_entity(v, plan.entity.at(v));
    }
    for (const auto& [v, root] : plan.rep)
        if (v != root && mesh.hexes_of_node(v).empty())
            r.merged_nodes.push_back(v);
    std::sort(r.changed_hexes.begin(), r.changed_hexes.end());
    std::sort(r.merged_nodes.begin(), r.merged_nodes.end());
    r.region.assign(region.begin(), region.end());
    std::sort(r.region.begin(), r.region.end());
    return r;
}

} // namespace hexdual::ops::detail
