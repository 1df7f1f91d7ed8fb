#include "duplicate.hpp"

#include "hexdual/hex_tables.hpp"
#include "hexdual/quality.hpp"
#include "merge.hpp"

#include <algorithm>
#include <compare>
#include <cstdint>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <span>
#include <stdexcept>
#include <unordered_map>

namespace hexdual::ops::detail {

namespace {

struct Dsu {
    std::vector<int> p;
    explicit Dsu(std::size_t n) : p(n) { std::iota(p.begin(), p.end(), 0); }
    int find(int x) {
        while (p[x] != x)
            x = p[x] = p[p[x]];
        return x;
    }
    bool unite(int a, int b) {
        a = find(a);
        b = find(b);
        if (a == b)
            return false;
        p[std::max(a, b)] = std::min(a, b);
        return true;
    }
};

std::string qname(const Quad& q) {
    return std::to_string(q[0]) + "," + std::to_string(q[1]) + "," + std::to_string(q[2]) + "," +
           std::to_string(q[3]);
}
std::string ename(Index a, Index b) {
    return std::to_string(a) + "-" + std::to_string(b);
}

// A quad by its sorted nodes, as two integers: compared at once (node ids are not negative),
// in the order of the four ids.
struct PackedQuad {
    std::uint64_t hi, lo;
    explicit PackedQuad(const Quad& q) {
        const QuadKey k(q);
        auto pack = [](Index a, Index b) {
            return std::uint64_t(std::uint32_t(a)) << 32 | std::uint32_t(b);
        };
        hi = pack(k.n[0], k.n[1]);
        lo = pack(k.n[2], k.n[3]);
    }
    auto operator<=>(const PackedQuad&) const = default;
};

// The hexes around one node of the quad set, in sectors: groups connected through faces at
// the node that are not in the set.
// Which sector each hex at a node is in: a dozen entries or so, cheaper searched than hashed.
class SectorOf {
public:
    void reserve(std::size_t n) { of_.reserve(n); }
    void set(Index h, int sector) { of_.emplace_back(h, sector); }
    int at(Index h) const {
        for (const auto& [x, s] : of_)
            if (x == h)
                return s;
        throw std::out_of_range("hex " + std::to_string(h) + " is not at this node");
    }

private:
    std::vector<std::pair<Index, int>> of_;
};

struct NodeSectors {
    std::vector<std::vector<Index>> sectors;
    SectorOf of;                                  // hex -> sector
    std::vector<std::pair<Index, Quad>> boundary; // boundary faces at the node, with their hex
    std::vector<Index> instance; // per sector: node id (new ones numbered past the mesh)
    Index middle = -1;           // the copy between two layers of a doubled patch
    int nme_set = -1;
    int outside = -1; // boundary pillowing: the sector of the outside of the mesh, if at the node
};

// The nodes of the set, ascending, each with its sectors and the quads of the set at it: a
// sorted table (looked up by binary search) in place of a tree of a few hundred nodes.
class NodeTable {
public:
    explicit NodeTable(const std::vector<SidedQuad>& quads) {
        std::vector<std::pair<Index, int>> at; // (node, corner 4 i + k of the set's quads), by node
        at.reserve(4 * quads.size());
        for (int i = 0; i < static_cast<int>(quads.size()); ++i)
            for (int k = 0; k < 4; ++k)
                at.emplace_back(quads[i].nodes[k], 4 * i + k);
        std::sort(at.begin(), at.end());
        corners_.reserve(at.size());
        entry_of_.resize(at.size());
        for (std::size_t k = 0; k < at.size(); ++k) {
            if (k == 0 || at[k].first != at[k - 1].first) {
                ids_.push_back(at[k].first);
                start_.push_back(corners_.size());
            }
            corners_.push_back(at[k].second);
            entry_of_[static_cast<std::size_t>(at[k].second)] = ids_.size() - 1;
        }
        start_.push_back(corners_.size());
        entries_.resize(ids_.size());
        for (std::size_t k = 0; k < ids_.size(); ++k)
            entries_[k].first = ids_[k];
    }
    std::size_t size() const { return ids_.size(); }
    std::pair<Index, NodeSectors>& entry(std::size_t k) { return entries_[k]; }
    // The corners 4 i + k of the set's quads at the k-th node (quad i's node k is that node).
    std::span<const int> corners_at(std::size_t k) const {
        return {corners_.data() + start_[k], start_[k + 1] - start_[k]};
    }
    // Quad i's node k, without a search.
    NodeSectors& of_corner(int i, int k) {
        return entries_[entry_of_[static_cast<std::size_t>(4 * i + k)]].second;
    }
    auto begin() { return entries_.begin(); }
    auto end() { return entries_.end(); }
    auto begin() const { return entries_.cbegin(); }
    auto end() const { return entries_.cend(); }
    NodeSectors& at(Index v) { return entries_[find(v)].second; }
    const NodeSectors& at(Index v) const { return entries_[find(v)].second; }

private:
    std::size_t find(Index v) const {
        const auto it = std::lower_bound(ids_.begin(), ids_.end(), v);
        if (it == ids_.end() || *it != v)
            throw std::out_of_range("node " + std::to_string(v) + " is not in the set");
        return static_cast<std::size_t>(it - ids_.begin());
    }
    std::vector<Index> ids_; // (searched: the entries themselves are large)
    std::vector<std::pair<Index, NodeSectors>> entries_;
    std::vector<std::size_t> start_; // per node: where its corners begin in corners_
    std::vector<int> corners_;
    std::vector<std::size_t> entry_of_; // per corner 4 i + k: its node's entry
};

// The quads of the set at each of its edges, edges ascending by key and each edge's quads in the
// set's order: a sorted table rather than a hash map of small vectors (a pillow's quad set has
// a few thousand edges, each with two quads or so).
class EdgeQuads {
public:
    explicit EdgeQuads(const std::vector<SidedQuad>& quads) {
        std::vector<std::pair<std::uint64_t, int>> at;
        at.reserve(4 * quads.size());
        for (int i = 0; i < static_cast<int>(quads.size()); ++i)
            for (int k = 0; k < 4; ++k)
                at.emplace_back(edge_key(quads[i].nodes[k], quads[i].nodes[(k + 1) % 4]), i);
        std::sort(at.begin(), at.end());
        quads_.reserve(at.size());
        for (std::size_t k = 0; k < at.size(); ++k) {
            if (k == 0 || at[k].first != at[k - 1].first) {
                keys_.push_back(at[k].first);
                start_.push_back(quads_.size());
            }
            quads_.push_back(at[k].second);
        }
        start_.push_back(quads_.size());
    }
    std::size_t size() const { return keys_.size(); }
    std::uint64_t key(std::size_t e) const { return keys_[e]; }
    std::span<const int> quads(std::size_t e) const {
        return {quads_.data() + start_[e], start_[e + 1] - start_[e]};
    }
    bool contains(std::uint64_t key) const {
        return std::binary_search(keys_.begin(), keys_.end(), key);
    }
    std::span<const int> at(std::uint64_t key) const {
        const auto it = std::lower_bound(keys_.begin(), keys_.end(), key);
        if (it == keys_.end() || *it != key)
            throw std::out_of_range("edge " + std::to_string(key >> 32) + "-" +
                                    std::to_string(key & 0xffffffffu) + " is not in the set");
        return quads(static_cast<std::size_t>(it - keys_.begin()));
    }

private:
    std::vector<std::uint64_t> keys_;
    std::vector<std::size_t> start_;
    std::vector<int> quads_;
};

// The hexes around a non-manifold edge in cyclic order: branches[i] is a quad of the set, and
// sectors[i] the hexes between branches[i] and branches[i + 1].
struct EdgeRing {
    std::vector<int> branches;
    std::vector<std::vector<Index>> sectors;
};

} // namespace

std::variant<DuplicatePlan, Refusal> plan_duplicate(const EditableMesh& mesh,
                                                    const DuplicateInput& in) {
    const auto& quads = in.quads;
    const bool pillowing = in.shrink != nullptr;
    const std::string& what = in.what;
    if (quads.empty())
        return Refusal{what + ": there are no quads to inflate", {}};

    // The set's quads by their sorted nodes, and a sorted table of them, searched.
    std::vector<PackedQuad> packed;
    packed.reserve(quads.size());
    for (const auto& q : quads)
        packed.emplace_back(q.nodes);
    std::vector<std::pair<PackedQuad, int>> qindex;
    qindex.reserve(quads.size());
    for (int i = 0; i < static_cast<int>(quads.size()); ++i)
        qindex.emplace_back(packed[i], i);
    std::sort(qindex.begin(), qindex.end());
    {
        // (The quad named is the first one given again, in the set's order.)
        int twice = -1;
        for (std::size_t k = 1; k < qindex.size(); ++k)
            if (qindex[k].first == qindex[k - 1].first && (twice < 0 || qindex[k].second < twice))
                twice = qindex[k].second;
        if (twice >= 0)
            return Refusal{what + ": quad " + qname(quads[twice].nodes) + " is given twice", {}};
    }
    auto quad_index = [&](const PackedQuad& key) { // -1: not in the set
        const auto it = std::lower_bound(qindex.begin(), qindex.end(), std::pair{key, -1});
        return it != qindex.end() && it->first == key ? it->second : -1;
    };

    // Edges of the set and how many of its quads meet at each.
    const EdgeQuads edge_quads(quads);
    auto split = [](std::uint64_t key) {
        return std::array<Index, 2>{Index(key >> 32), Index(key & 0xffffffffu)};
    };
    std::vector<std::uint64_t> nme_edges;
    for (std::size_t e = 0; e < edge_quads.size(); ++e) {
        const std::uint64_t key = edge_quads.key(e);
        const auto qs = edge_quads.quads(e);
        const auto [a, b] = split(key);
        if (qs.size() == 1 && !mesh.is_boundary_edge(a, b))
            return Refusal{what +
                               ": the boundary of the quad set runs through the inside of "
                               "the mesh at edge " +
                               ename(a, b) +
                               "; a sheet must end on the mesh boundary. Extend the quad set "
                               "to the boundary there.",
                           {a, b}};
        if (qs.size() > 4)
            return Refusal{what + ": " + std::to_string(qs.size()) +
                               " quads of the set meet at edge " + ename(a, b) +
                               "; at most four can.",
                           {a, b}};
        if (qs.size() >= 3) {
            if (pillowing) {
                std::vector<Index> hs;
                for (Index h : mesh.hexes_of_edge(a, b))
                    if (in.shrink->count(h))
                        hs.push_back(h);
                std::string list;
                for (Index h : hs)
                    list += (list.empty() ? "" : ", ") + std::to_string(h);
                return Refusal{what + ": shrink-set hexes " + list + " are joined only by edge " +
                                   ename(a, b) +
                                   ", so the pillow would not be a manifold surface. Add the "
                                   "hexes between them to the shrink set, or remove some.",
                               hs};
            }
            nme_edges.push_back(key);
        }
    }
    std::sort(nme_edges.begin(), nme_edges.end());

    // Sectors around every node of the set.
    NodeTable nodes(quads);
    // (Scratch for every node: a union-find over its hexes, their faces at it, sector numbers.)
    struct AtNode {
        PackedQuad key;
        int hex; // index into hs
        Quad q;
    };
    std::vector<AtNode> at_node;
    std::vector<int> root_sector, sector_of;
    std::vector<std::size_t> sector_size;
    Dsu sector_dsu(0);
    // Boundary pillowing: the outside of the mesh counts as one more cell at a node on one of
    // the surfaces pillowed, next to the hexes through their faces on those surfaces; a face of
    // the set among those separates it from its hex like any other face of the set.
    const bool with_outside = !in.outside_surfaces.empty();
    auto on_outside_surface = [&](const Quad& q) {
        const std::int32_t s = mesh.quad_surface(q);
        return std::find(in.outside_surfaces.begin(), in.outside_surfaces.end(), s) !=
               in.outside_surfaces.end();
    };
    for (std::size_t kn = 0; kn < nodes.size(); ++kn) {
        auto& [v, ns] = nodes.entry(kn);
        // A face at v is in the set if one of the set's few quads at v is that face.
        const auto here = nodes.corners_at(kn);
        auto in_set = [&](const PackedQuad& key) {
            return std::any_of(here.begin(), here.end(),
                               [&](int corner) { return packed[corner / 4] == key; });
        };
        const auto& hs = mesh.hexes_of_node(v);
        const int outside = static_cast<int>(hs.size()); // (its element in the union-find)
        bool outside_here = false;
        sector_dsu.p.resize(hs.size() + 1);
        std::iota(sector_dsu.p.begin(), sector_dsu.p.end(), 0);
        // The faces at v of the hexes at v (three each), sorted so that a face two hexes share
        // comes as two neighbours: a few dozen entries, cheaper sorted than hashed.
        // A face at v that no other hex at v has is on the mesh boundary.
        at_node.clear();
        for (int i = 0; i < static_cast<int>(hs.size()); ++i) {
            const int c = mesh.local_corner(hs[i], v);
            for (int f = 0; f < 6; ++f) {
                const auto& fc = hex::faces[f];
                if (std::find(fc.begin(), fc.end(), c) != fc.end()) {
                    const Quad q = mesh.face_nodes(hs[i], f);
                    at_node.push_back({PackedQuad(q), i, q});
                }
            }
        }
        std::sort(at_node.begin(), at_node.end(),
                  [](const AtNode& x, const AtNode& y) { return x.key < y.key; });
        std::size_t on_boundary = 0; // (counted first: the list is allocated once)
        for (std::size_t k = 0; k < at_node.size(); ++k)
            on_boundary += (k == 0 || !(at_node[k].key == at_node[k - 1].key)) &&
                           (k + 1 == at_node.size() || !(at_node[k].key == at_node[k + 1].key));
        ns.boundary.reserve(on_boundary);
        for (std::size_t k = 0; k < at_node.size();) {
            std::size_t e = k + 1;
            while (e < at_node.size() && at_node[e].key == at_node[k].key)
                ++e;
            if (e == k + 1) {
                // (A boundary face of the set is not one the copies stay on: they leave it.)
                const bool of_set = with_outside && in_set(at_node[k].key);
                if (with_outside && on_outside_surface(at_node[k].q)) {
                    outside_here = true;
                    if (!of_set)
                        sector_dsu.unite(at_node[k].hex, outside);
                }
                if (!of_set)
                    ns.boundary.emplace_back(hs[at_node[k].hex], at_node[k].q);
            } else if (e == k + 2 && !in_set(at_node[k].key)) {
                sector_dsu.unite(at_node[k].hex, at_node[k + 1].hex);
            }
            k = e;
        }
        // Sectors numbered as their roots come (the outside's last); each list allocated once,
        // at its size. (A sector may be the outside alone: its list is empty.)
        const int cells = outside + (outside_here ? 1 : 0);
        root_sector.assign(static_cast<std::size_t>(cells), -1);
        sector_of.resize(static_cast<std::size_t>(cells));
        sector_size.clear();
        for (int i = 0; i < cells; ++i) {
            int& sector = root_sector[static_cast<std::size_t>(sector_dsu.find(i))];
            if (sector < 0) {
                sector = static_cast<int>(sector_size.size());
                sector_size.push_back(0);
            }
            sector_of[static_cast<std::size_t>(i)] = sector;
            sector_size[static_cast<std::size_t>(sector)] += i < outside ? 1 : 0;
        }
        ns.sectors.resize(sector_size.size());
        for (std::size_t k = 0; k < sector_size.size(); ++k)
            ns.sectors[k].reserve(sector_size[k]);
        ns.of.reserve(hs.size() + 1);
        if (outside_here) {
            ns.outside = sector_of[static_cast<std::size_t>(outside)];
            ns.of.set(outside_cell, ns.outside);
        }
        for (int i = 0; i < static_cast<int>(hs.size()); ++i) {
            const int sector = sector_of[static_cast<std::size_t>(i)];
            ns.sectors[static_cast<std::size_t>(sector)].push_back(hs[i]);
            ns.of.set(hs[i], sector);
        }
        ns.instance.assign(ns.sectors.size(), -1);
    }

    // Non-manifold edge sets: NME edges joined through shared nodes.
    std::vector<std::vector<std::uint64_t>> sets;
    std::vector<int> set_kind;
    {
        std::unordered_map<Index, std::vector<int>> node_edges;
        for (int i = 0; i < static_cast<int>(nme_edges.size()); ++i) {
            const auto [a, b] = split(nme_edges[i]);
            node_edges[a].push_back(i);
            node_edges[b].push_back(i);
        }
        Dsu dsu(nme_edges.size());
        for (const auto& [v, es] : node_edges)
            for (int e : es)
                dsu.unite(es[0], e);
        std::map<int, int> root_set;
        for (int i = 0; i < static_cast<int>(nme_edges.size()); ++i) {
            auto [it, fresh] = root_set.emplace(dsu.find(i), static_cast<int>(sets.size()));
            if (fresh) {
                sets.emplace_back();
                set_kind.push_back(static_cast<int>(edge_quads.at(nme_edges[i]).size()));
            }
            const int s = it->second;
            sets[s].push_back(nme_edges[i]);
            if (static_cast<int>(edge_quads.at(nme_edges[i]).size()) != set_kind[s]) {
                const auto [a, b] = split(nme_edges[i]);
                return Refusal{what + ": the non-manifold edge set through edge " + ename(a, b) +
                                   " mixes edges with three and with four quads of the set; "
                                   "inflation needs one kind per set.",
                               {a, b}};
            }
            for (Index v : split(nme_edges[i]))
                nodes.at(v).nme_set = s;
        }
    }
    std::vector<NmeOption> set_option(sets.size());
    for (std::size_t s = 0; s < sets.size(); ++s) {
        NmeOption o = set_kind[s] == 4 ? NmeOption::self_intersect : NmeOption::self_touch;
        if (in.options.all)
            o = *in.options.all;
        if (auto it = in.options.per_set.find(static_cast<int>(s)); it != in.options.per_set.end())
            o = it->second;
        const auto [a, b] = split(sets[s].front());
        if (set_kind[s] == 4 && o == NmeOption::both)
            return Refusal{what + ": the 4NMEset through edge " + ename(a, b) +
                               " can be inflated self-intersecting or self-touching, not both.",
                           {a, b}};
        if (set_kind[s] == 3 && o == NmeOption::self_intersect)
            return Refusal{what + ": the 3NMEset through edge " + ename(a, b) +
                               " can be inflated self-touching, or self-touching and "
                               "self-intersecting (both), not only self-intersecting.",
                           {a, b}};
        set_option[s] = o;
    }

    // Every node must have the sectors its edges call for.
    for (const auto& [v, ns] : nodes) {
        const int want = ns.nme_set < 0 ? 2 : set_kind[ns.nme_set];
        if (static_cast<int>(ns.sectors.size()) != want) {
            if (pillowing) {
                std::vector<Index> hs;
                for (Index h : mesh.hexes_of_node(v))
                    if (in.shrink->count(h))
                        hs.push_back(h);
                std::string list;
                for (Index h : hs)
                    list += (list.empty() ? "" : ", ") + std::to_string(h);
                return Refusal{what + ": the shrink set is not well connected at node " +
                                   std::to_string(v) + " (hexes " + list +
                                   " meet there only by a node or an edge). Add the hexes "
                                   "between them to the shrink set, or remove some.",
                               hs};
            }
            return Refusal{what + ": the quad set touches itself at node " + std::to_string(v) +
                               " (" + std::to_string(ns.sectors.size()) +
                               " sectors of hexes around it, expected " + std::to_string(want) +
                               "). Separate the parts of the set there.",
                           {v}};
        }
    }

    // Patches: the set's quads joined through manifold edges.
    Dsu patches(quads.size());
    for (std::size_t e = 0; e < edge_quads.size(); ++e)
        if (const auto qs = edge_quads.quads(e); qs.size() == 2)
            patches.unite(qs[0], qs[1]);

    // Rings around NME edges.
    auto ring_of = [&](std::uint64_t key) -> std::optional<EdgeRing> {
        const auto [a, b] = split(key);
        const auto hs = mesh.hexes_of_edge(a, b);
        std::unordered_map<QuadKey, std::vector<Index>, QuadKeyHash> faces;
        std::unordered_map<Index, std::array<Quad, 2>> hex_faces;
        for (Index h : hs) {
            int n = 0;
            for (int f = 0; f < 6; ++f) {
                const Quad q = mesh.face_nodes(h, f);
                if (std::find(q.begin(), q.end(), a) != q.end() &&
                    std::find(q.begin(), q.end(), b) != q.end()) {
                    faces[QuadKey(q)].push_back(h);
                    hex_faces[h][n++] = q;
                }
            }
        }
        for (const auto& [k, f] : faces)
            if (f.size() != 2)
                return std::nullopt; // the edge is on the mesh boundary
        EdgeRing ring;
        const int b0 = edge_quads.at(key).front();
        Quad face = quads[b0].nodes;
        Index h = quads[b0].h1;
        ring.branches.push_back(b0);
        ring.sectors.emplace_back();
        for (std::size_t guard = 0; guard <= hs.size(); ++guard) {
            ring.sectors.back().push_back(h);
            const auto& two = hex_faces.at(h);
            const Quad next = QuadKey(two[0]) == QuadKey(face) ? two[1] : two[0];
            const auto& nh = faces.at(QuadKey(next));
            const Index other = nh[0] == h ? nh[1] : nh[0];
            if (const int branch = quad_index(PackedQuad(next)); branch >= 0) {
                if (branch == b0)
                    return ring;
                ring.branches.push_back(branch);
                ring.sectors.emplace_back();
            }
            face = next;
            h = other;
        }
        return std::nullopt;
    };
    std::unordered_map<std::uint64_t, EdgeRing> rings;
    for (std::uint64_t key : nme_edges) {
        auto r = ring_of(key);
        const auto [a, b] = split(key);
        if (!r)
            return Refusal{what + ": the non-manifold edge " + ename(a, b) +
                               " lies on the mesh boundary; inflation supports non-manifold "
                               "edges inside the mesh only.",
                           {a, b}};
        rings.emplace(key, std::move(*r));
    }
    auto ring_at = [&](Index v) -> const EdgeRing& {
        for (std::uint64_t key : sets[nodes.at(v).nme_set]) {
            const auto [a, b] = split(key);
            if (a == v || b == v)
                return rings.at(key);
        }
        throw std::logic_error("NME node without an NME edge");
    };

    // 3NMEsets: choose the patches to double, so that each 3NMEset has exactly one doubled
    // branch (paper Section 3, difference 3: quads between two 3NMEsets, or between one and
    // the boundary, get two hexes).
    std::vector<char> doubled(quads.size(), 0); // per patch root
    {
        std::map<int, std::map<int, int>> patch_sets; // patch root -> set -> branches at its ring
        std::vector<int> patch_size(quads.size(), 0);
        for (int i = 0; i < static_cast<int>(quads.size()); ++i)
            ++patch_size[patches.find(i)];
        for (std::size_t s = 0; s < sets.size(); ++s)
            for (int qi : rings.at(sets[s].front()).branches)
                ++patch_sets[patches.find(qi)][static_cast<int>(s)];
        std::vector<char> covered(sets.size(), 0);
        auto eligible = [&](int p, int want_sets) {
            const auto& ps = patch_sets[p];
            int n3 = 0;
            for (const auto& [s, mult] : ps) {
                if (set_kind[s] != 3 || mult != 1 || covered[s])
                    return false;
                ++n3;
            }
            return n3 == want_sets;
        };
        for (int want : {2, 1}) {
            std::vector<int> cands;
            for (const auto& [p, ps] : patch_sets)
                if (eligible(p, want))
                    cands.push_back(p);
            std::stable_sort(cands.begin(), cands.end(),
                             [&](int x, int y) { return patch_size[x] < patch_size[y]; });
            for (int p : cands) {
                if (!eligible(p, want))
                    continue;
                doubled[p] = 1;
                for (const auto& [s, mult] : patch_sets[p])
                    covered[s] = 1;
            }
        }
        for (std::size_t s = 0; s < sets.size(); ++s)
            if (set_kind[s] == 3 && !covered[s]) {
                const auto [a, b] = split(sets[s].front());
                return Refusal{what + ": the 3NMEset through edge " + ename(a, b) +
                                   " is neither paired with another 3NMEset nor with the "
                                   "boundary by a strip of quads; 3NMEsets must come in pairs "
                                   "(paper Section 3).",
                               {a, b}};
            }
    }

    // 4NMEsets inflated self-touching: which two opposite sectors share a copy, decided at one
    // edge so as to keep the new sheet in as few pieces as possible, and carried along the set.
    std::map<Index, std::set<int>> shared_sectors; // node -> its two shared sectors
    {
        Dsu comp(quads.size());
        auto count = [&](Dsu d) {
            std::set<int> roots;
            for (int i = 0; i < static_cast<int>(quads.size()); ++i)
                roots.insert(d.find(patches.find(i)));
            return roots.size();
        };
        for (std::size_t s = 0; s < sets.size(); ++s) {
            if (set_kind[s] != 4 || set_option[s] != NmeOption::self_touch)
                continue;
            const auto& r0 = rings.at(sets[s].front());
            int best = 0;
            std::size_t best_count = 0;
            for (int j : {0, 1}) {
                Dsu d = comp;
                const auto& br = r0.branches;
                d.unite(patches.find(br[(j + 1) % 4]), patches.find(br[(j + 2) % 4]));
                d.unite(patches.find(br[(j + 3) % 4]), patches.find(br[j % 4]));
                const std::size_t c = count(d);
                if (j == 0 || c < best_count) {
                    best = j;
                    best_count = c;
                }
            }
            {
                const auto& br = r0.branches;
                comp.unite(patches.find(br[(best + 1) % 4]), patches.find(br[(best + 2) % 4]));
                comp.unite(patches.find(br[(best + 3) % 4]), patches.find(br[best % 4]));
            }
            // Carry the choice along the set, edge by edge.
            const auto [a0, b0] = split(sets[s].front());
            auto mark = [&](Index v, const EdgeRing& r, int j) {
                const auto& ns = nodes.at(v);
                shared_sectors[v] = {ns.of.at(r.sectors[j][0]), ns.of.at(r.sectors[j + 2][0])};
            };
            mark(a0, r0, best);
            mark(b0, r0, best);
            bool grew = true;
            while (grew) {
                grew = false;
                for (std::uint64_t key : sets[s]) {
                    const auto [a, b] = split(key);
                    const bool ha = shared_sectors.count(a), hb = shared_sectors.count(b);
                    if (ha == hb)
                        continue;
                    const Index known = ha ? a : b, other = ha ? b : a;
                    const auto& r = rings.at(key);
                    const auto& kn = nodes.at(known);
                    int j = 0;
                    for (; j < 2; ++j)
                        if (shared_sectors[known].count(kn.of.at(r.sectors[j][0])))
                            break;
                    mark(other, r, j);
                    grew = true;
                }
            }
        }
    }

    // Copies: decide which sector keeps the node and which get new ones.
    DuplicatePlan plan;
    const Index base = plan.base = mesh.num_nodes();
    auto centre = [&](std::span<const Index> hs) {
        Vec3 c{};
        for (Index h : hs)
            for (Index v : mesh.hex(h))
                c = c + mesh.point(v);
        return (1.0 / (8.0 * static_cast<double>(hs.size()))) * c;
    };
    // (Scratch for every node, kept from one to the next.)
    std::vector<int> group;
    std::vector<Entity> ents;
    std::vector<Vec3> pos;
    std::vector<Index> shared; // the hexes of the sectors that share a copy
    std::vector<std::int32_t> surfaces;
    auto sector_surfaces = [&](const NodeSectors& ns) -> const std::vector<std::int32_t>& {
        surfaces.clear();
        for (const auto& [h, q] : ns.boundary)
            if (std::find(shared.begin(), shared.end(), h) != shared.end())
                surfaces.push_back(mesh.quad_surface(q));
        std::sort(surfaces.begin(), surfaces.end());
        surfaces.erase(std::unique(surfaces.begin(), surfaces.end()), surfaces.end());
        return surfaces;
    };
    // Pillowing: the node that stays (the outside's) is also the node of the pillow's hexes at
    // it, and those have a boundary face through each edge of the set at it that lies on the
    // boundary, on the surface of the shrink set's boundary face there (the copies go onto
    // it). So a node where the pillow meets a curve or a corner between two surfaces, one on
    // each side of the set, stays on that curve or corner. (`shared` is the outside's hexes.)
    auto keeper_surfaces = [&](const NodeSectors& ns, Index v) -> const std::vector<std::int32_t>& {
        sector_surfaces(ns);
        for (const auto& [h, q] : ns.boundary) {
            if (std::find(shared.begin(), shared.end(), h) != shared.end())
                continue;
            const int k = static_cast<int>(std::find(q.begin(), q.end(), v) - q.begin());
            if (k < 4 && (edge_quads.contains(edge_key(v, q[(k + 1) % 4])) ||
                          edge_quads.contains(edge_key(v, q[(k + 3) % 4]))))
                if (const std::int32_t s = mesh.quad_surface(q); s >= 0)
                    surfaces.push_back(s);
        }
        std::sort(surfaces.begin(), surfaces.end());
        surfaces.erase(std::unique(surfaces.begin(), surfaces.end()), surfaces.end());
        return surfaces;
    };
    const double shift = pillowing ? 0.5 : 0.4;
    for (auto& [v, ns] : nodes) {
        const Vec3 pv = mesh.point(v);
        const Entity ev = mesh.entity(v);
        const int n = static_cast<int>(ns.sectors.size());
        // Which sectors share one copy (groups), and which group keeps v and stays put.
        group.resize(static_cast<std::size_t>(n));
        std::iota(group.begin(), group.end(), 0);
        int keeper = 0;
        bool keeper_moves = true;
        if (pillowing) {
            keeper = in.shrink->count(ns.sectors[0][0]) ? 1 : 0;
            keeper_moves = false;
        } else if (auto it = shared_sectors.find(v); it != shared_sectors.end()) {
            const int x = *it->second.begin(), y = *it->second.rbegin();
            group[y] = x;
            keeper = x;
            keeper_moves = false;
        } else {
            for (int i = 1; i < n; ++i)
                if (ns.sectors[i].size() > ns.sectors[keeper].size())
                    keeper = i;
        }
        // 3NME nodes: the copy opposite the doubled branch keeps v.
        int x3 = -1;
        Vec3 along_c{}; // 3NME nodes: towards the next node along the doubled strip
        if (ns.nme_set >= 0 && set_kind[ns.nme_set] == 3) {
            const auto& r = ring_at(v);
            int c = -1;
            for (int i = 0; i < 3; ++i)
                if (doubled[patches.find(r.branches[i])])
                    c = c < 0 ? i : 99;
            if (c < 0 || c == 99)
                return Refusal{what + ": at node " + std::to_string(v) +
                                   " the 3NMEset does not have exactly one doubled strip of "
                                   "quads; choose a quad set whose 3NMEsets pair up.",
                               {v}};
            x3 = ns.of.at(r.sectors[(c + 1) % 3][0]);
            keeper = x3;
            // Self-touching: the strip's two layers meet in v's own copy, which stays put.
            keeper_moves = set_option[ns.nme_set] != NmeOption::self_touch;
            const auto& cq = quads[r.branches[c]].nodes;
            const int k = static_cast<int>(std::find(cq.begin(), cq.end(), v) - cq.begin());
            for (Index u : {cq[(k + 1) % 4], cq[(k + 3) % 4]})
                if (edge_quads.at(edge_key(v, u)).size() <= 2)
                    along_c = mesh.point(u) - pv;
        }
        ents.assign(static_cast<std::size_t>(n), Entity{});
        pos.assign(static_cast<std::size_t>(n), Vec3{});
        for (int i = 0; i < n; ++i) {
            if (group[i] != i)
                continue;
            shared.assign(ns.sectors[i].begin(), ns.sectors[i].end());
            for (int j = 0; j < n; ++j)
                if (j != i && group[j] == i)
                    shared.insert(shared.end(), ns.sectors[j].begin(), ns.sectors[j].end());
            // (Boundary pillowing: the outside's sector keeps the node where it is; a copy
            // next to no boundary face but those of the set leaves the boundary.)
            if (i == ns.outside)
                ents[i] = ev;
            else if (with_outside && ev.dim != Dim::volume && sector_surfaces(ns).empty())
                ents[i] = Entity{};
            else if (pillowing && i == keeper)
                ents[i] = mesh.entity_for_surfaces(ev, keeper_surfaces(ns, v));
            else
                ents[i] = mesh.entity_for_surfaces(ev, sector_surfaces(ns));
            Vec3 p = pv;
            const bool stays = i == keeper && !keeper_moves;
            if (!stays)
                p = pv + shift * (centre(ns.sectors[i]) - pv);
            // A node that stays where it is, on the entity it is on, is already there.
            // A copy on v's own entity starts its search from v, which lies on that entity.
            pos[i] = ents[i].dim == Dim::volume || (stays && ents[i] == ev) ? p
                     : ents[i] == ev ? mesh.geometry().project(ents[i], p, pv)
                                     : mesh.project(ents[i], p);
        }
        int vertex_copies = 0;
        for (int i = 0; i < n; ++i)
            if (group[i] == i && ents[i].dim == Dim::vertex)
                ++vertex_copies;
        if (vertex_copies > 1)
            return Refusal{what + " would put two copies of node " + std::to_string(v) + " on " +
                               describe(mesh, ev) +
                               ". Move the quad set (or shrink set) so that its boundary does "
                               "not pass through that geometric vertex.",
                           {v}};
        for (int i = 0; i < n; ++i) {
            if (group[i] != i)
                continue;
            if (i == keeper) {
                ns.instance[i] = v;
                if (pos[i] != pv || !(ents[i] == ev))
                    plan.moved.push_back({v, {pos[i], ents[i]}});
            } else {
                ns.instance[i] = base + static_cast<Index>(plan.new_nodes.size());
                plan.new_nodes.push_back({pos[i], ents[i]});
            }
        }
        for (int i = 0; i < n; ++i)
            ns.instance[i] = ns.instance[group[i]];
        // The middle copy at a 3NME node: self-touching reuses the copy opposite the doubled
        // strip; crossing needs a fourth copy.
        if (x3 >= 0) {
            const NmeOption o = set_option[ns.nme_set];
            if (o == NmeOption::self_touch) {
                ns.middle = ns.instance[x3];
            } else {
                // Crossing: the fourth copy sits on the doubled strip, off the set.
                ns.middle = base + static_cast<Index>(plan.new_nodes.size());
                const Vec3 p = pv + shift * along_c;
                plan.new_nodes.push_back({ev.dim == Dim::volume ? p : mesh.project(ev, p), ev});
            }
        }
    }
    // Manifold nodes of doubled patches get a middle copy where the node was.
    for (int i = 0; i < static_cast<int>(quads.size()); ++i) {
        if (!doubled[patches.find(i)])
            continue;
        for (int k = 0; k < 4; ++k) {
            const Index v = quads[i].nodes[k];
            auto& ns = nodes.of_corner(i, k);
            if (ns.middle >= 0)
                continue;
            ns.middle = base + static_cast<Index>(plan.new_nodes.size());
            plan.new_nodes.push_back({mesh.point(v), mesh.entity(v)});
        }
    }

    // Existing hexes take the copies of their sectors.
    // (Each corner of a hex is one node's, in one of its sectors: every (hex, corner) comes
    // once. Sorted by hex, they give the changed hexes in ascending order.)
    struct Corner {
        Index hex;
        int corner;
        Index node;
        bool operator<(const Corner& o) const {
            return hex != o.hex ? hex < o.hex : corner < o.corner;
        }
    };
    std::vector<Corner> renumbered;
    for (const auto& [v, ns] : nodes)
        for (int i = 0; i < static_cast<int>(ns.sectors.size()); ++i) {
            if (ns.instance[i] == v)
                continue;
            for (Index h : ns.sectors[i])
                renumbered.push_back({h, mesh.local_corner(h, v), ns.instance[i]});
        }
    std::sort(renumbered.begin(), renumbered.end());
    for (std::size_t k = 0; k < renumbered.size(); ++k) {
        if (k == 0 || renumbered[k].hex != renumbered[k - 1].hex)
            plan.changed.emplace_back(renumbered[k].hex, mesh.hex(renumbered[k].hex));
        plan.changed.back().second[renumbered[k].corner] = renumbered[k].node;
    }

    // New hexes: one per quad (two for doubled strips), one per NME edge inflated crossing.
    auto position = [&](Index v) { return v < base ? mesh.point(v) : plan.new_nodes[v - base].p; };
    for (int i = 0; i < static_cast<int>(quads.size()); ++i) {
        const auto& q = quads[i];
        std::array<Index, 4> s0, s1, mid;
        for (int k = 0; k < 4; ++k) {
            const auto& ns = nodes.of_corner(i, k);
            s0[k] = ns.instance[ns.of.at(q.h0)];
            s1[k] = ns.instance[ns.of.at(q.h1)];
            mid[k] = ns.middle;
        }
        const std::int32_t blk = mesh.block(pillowing ? q.h1 : q.h0);
        auto make = [](const std::array<Index, 4>& lo, const std::array<Index, 4>& hi) {
            return Hex{lo[0], lo[1], lo[2], lo[3], hi[0], hi[1], hi[2], hi[3]};
        };
        if (doubled[patches.find(i)]) {
            plan.hexes.push_back({make(s0, mid), blk});
            plan.hexes.push_back({make(mid, s1), blk});
        } else {
            plan.hexes.push_back({make(s0, s1), blk});
        }
        if (i == 0)
            plan.sheet_edge = {plan.hexes.back().first[0], plan.hexes.back().first[4]};
    }
    for (std::size_t s = 0; s < sets.size(); ++s) {
        const bool crossing = (set_kind[s] == 4 && set_option[s] == NmeOption::self_intersect) ||
                              (set_kind[s] == 3 && set_option[s] == NmeOption::both);
        if (!crossing)
            continue;
        for (std::uint64_t key : sets[s]) {
            const auto [a, b] = split(key);
            const auto& r = rings.at(key);
            std::array<Index, 4> lo{}, hi{};
            const auto& na = nodes.at(a);
            const auto& nb = nodes.at(b);
            if (set_kind[s] == 4) {
                for (int k = 0; k < 4; ++k) {
                    lo[k] = na.instance[na.of.at(r.sectors[k][0])];
                    hi[k] = nb.instance[nb.of.at(r.sectors[k][0])];
                }
            } else {
                int c = 0;
                for (int i = 0; i < 3; ++i)
                    if (doubled[patches.find(r.branches[i])])
                        c = i;
                // Around the edge from the doubled strip: the copies of the three sectors,
                // then the middle copy that sits where the doubled strip was.
                for (int k = 0; k < 3; ++k) {
                    lo[k] = na.instance[na.of.at(r.sectors[(c + k) % 3][0])];
                    hi[k] = nb.instance[nb.of.at(r.sectors[(c + k) % 3][0])];
                }
                lo[3] = na.middle;
                hi[3] = nb.middle;
            }
            Hex hx{lo[0], lo[1], lo[2], lo[3], hi[0], hi[1], hi[2], hi[3]};
            std::array<Vec3, 8> c;
            for (int k = 0; k < 8; ++k)
                c[k] = position(hx[k]);
            double sum = 0;
            for (int k = 0; k < 8; ++k) {
                const auto& fr = hex::corner_frames[k];
                sum += determinant(c[fr[0]] - c[k], c[fr[1]] - c[k], c[fr[2]] - c[k]);
            }
            if (sum < 0) {
                Hex m;
                for (int k = 0; k < 8; ++k)
                    m[k] = hx[hex::mirror[k]];
                hx = m;
            }
            plan.hexes.push_back({hx, mesh.block(r.sectors[0][0])});
        }
    }
    return plan;
}

DuplicatePlan rebased(DuplicatePlan plan, Index base) {
    const Index shift = base - plan.base;
    if (shift == 0)
        return plan;
    auto renumber = [&](Index& v) {
        if (v >= plan.base)
            v += shift;
    };
    for (auto& [h, hx] : plan.changed)
        std::for_each(hx.begin(), hx.end(), renumber);
    for (auto& [hx, blk] : plan.hexes)
        std::for_each(hx.begin(), hx.end(), renumber);
    std::for_each(plan.sheet_edge.begin(), plan.sheet_edge.end(), renumber);
    plan.base = base;
    return plan;
}

EditResult apply_duplicate(EditableMesh& mesh, const DuplicatePlan& planned) {
    std::optional<DuplicatePlan> renumbered;
    if (planned.base != mesh.num_nodes())
        renumbered = rebased(planned, mesh.num_nodes());
    const DuplicatePlan& plan = renumbered ? *renumbered : planned;
    EditResult r;
    for (const auto& nn : plan.new_nodes)
        r.created_nodes.push_back(mesh.add_node(nn.p, nn.e));
    for (const auto& [v, nn] : plan.moved) {
        mesh.move_node(v, nn.p);
        mesh.set_entity(v, nn.e);
    }
    // The region: the nodes of every changed and new hex, each once, ascending (as a set gave
    // them), gathered by flag rather than by sorting eight entries per hex.
    std::vector<char> in_region(static_cast<std::size_t>(mesh.num_nodes()), 0);
    auto take = [&](const Hex& hx) {
        for (Index v : hx)
            if (!in_region[v]) {
                in_region[v] = 1;
                r.region.push_back(v);
            }
    };
    for (const auto& [h, hx] : plan.changed) {
        mesh.set_hex(h, hx);
        r.changed_hexes.push_back(h);
        take(hx);
    }
    for (const auto& [hx, blk] : plan.hexes) {
        r.created_hexes.push_back(mesh.add_hex(hx, blk));
        take(hx);
    }
    r.sheet_edge = plan.sheet_edge;
    std::sort(r.region.begin(), r.region.end());
    return r;
}

} // namespace hexdual::ops::detail
