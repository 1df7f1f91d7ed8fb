#include "hexdual/ops/dice.hpp"

#include "hexdual/hex_tables.hpp"
#include "hexdual/smooth.hpp"
#include "merge.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <unordered_map>

namespace hexdual::ops {

std::optional<Refusal> check_dice(const EditableMesh& mesh, Index a, Index b, int copies) {
    if (copies < 2)
        return Refusal{"dicing needs at least 2 copies (got " + std::to_string(copies) + ")", {}};
    if (copies > 64)
        return Refusal{
            "dicing into " + std::to_string(copies) + " copies is refused; use at most 64.", {}};
    return detail::not_an_edge(mesh, a, b);
}

namespace {

Vec3 trilinear(const std::array<Vec3, 8>& c, double u, double v, double w) {
    const double m[8] = {
        (1 - u) * (1 - v) * (1 - w), u * (1 - v) * (1 - w), u * v * (1 - w), (1 - u) * v * (1 - w),
        (1 - u) * (1 - v) * w,       u * (1 - v) * w,       u * v * w,       (1 - u) * v * w};
    Vec3 p{};
    for (int i = 0; i < 8; ++i)
        p = p + m[i] * c[i];
    return p;
}

// Local corner at lattice corner (bx, by, bz) of the unit cube.
int corner(int bx, int by, int bz) {
    static constexpr int table[2][2][2] = {{{0, 4}, {3, 7}}, {{1, 5}, {2, 6}}};
    return table[bx][by][bz];
}

} // namespace

EditResult dice_sheet(EditableMesh& mesh, Index a, Index b, int copies, const OpOptions& options) {
    EditResult result;
    if (auto r = check_dice(mesh, a, b, copies)) {
        result.refusal = std::move(r);
        return result;
    }
    const int k = copies;
    const LocalSheet sheet = mesh.sheet(a, b);
    mesh.begin_edit();
    // Shared new nodes: on sheet edges (k - 1 each, listed from the lower node id), and inside
    // faces that two split directions cross (keyed by the edge nodes they lie between).
    std::unordered_map<std::uint64_t, std::vector<Index>> edge_nodes;
    std::map<std::array<Index, 4>, Index> face_nodes;
    std::set<Index> region;
    auto new_node = [&](Vec3 p, Entity e) {
        const Index v = mesh.add_node(e.dim == Dim::volume ? p : mesh.project(e, p), e);
        result.created_nodes.push_back(v);
        return v;
    };
    // Entities are decided before any hex changes, from the boundary as it was.
    std::unordered_map<std::uint64_t, Entity> edge_entity;
    for (const auto& [p, q] : sheet.edges) {
        const auto s = mesh.edge_surfaces(p, q);
        const auto& cls = mesh.classification();
        Entity e{Dim::volume, 0};
        if (s.size() == 1)
            e = {Dim::surface, s[0]};
        // On two surfaces: the edge runs along the curve between them that holds both ends.
        for (Index cv = 0; s.size() == 2 && cv < static_cast<Index>(cls.curves.size()); ++cv) {
            const auto& cs = cls.curves[cv].surfaces;
            const Entity ce{Dim::curve, cv};
            if (((cs[0] == s[0] && cs[1] == s[1]) || (cs[0] == s[1] && cs[1] == s[0])) &&
                cls.contains(ce, mesh.entity(p)) && cls.contains(ce, mesh.entity(q)))
                e = ce;
        }
        edge_entity[edge_key(p, q)] = e;
    }
    std::map<Index, std::array<std::int32_t, 6>>
        face_surface; // hex -> surface per face, -2 interior
    for (std::size_t i = 0; i < sheet.hexes.size(); ++i) {
        const Index h = sheet.hexes[i];
        std::array<std::int32_t, 6> fs;
        for (int f = 0; f < 6; ++f) {
            const Quad q = mesh.face_nodes(h, f);
            fs[f] = mesh.face_hex_count(q) == 1 ? mesh.quad_surface(q) : -2;
        }
        face_surface[h] = fs;
    }
    for (std::size_t i = 0; i < sheet.hexes.size(); ++i) {
        const Index h = sheet.hexes[i];
        const std::uint8_t mask = sheet.classes[i];
        const Hex old = mesh.hex(h);
        const auto c = mesh.corners(h);
        const int n[3] = {mask & 1 ? k : 1, mask & 2 ? k : 1, mask & 4 ? k : 1};
        auto on_edge = [&](int c0, int c1, int t, int steps) -> Index {
            // Lattice point t of `steps` along the hex edge from local corner c0 to c1.
            const Index p = old[c0], q = old[c1];
            auto& list = edge_nodes[edge_key(p, q)];
            if (list.empty()) {
                const Index lo = std::min(p, q);
                const int clo = lo == p ? c0 : c1, chi = lo == p ? c1 : c0;
                const Entity e = edge_entity.at(edge_key(p, q));
                for (int s = 1; s < steps; ++s) {
                    const double f = double(s) / steps;
                    list.push_back(new_node((1 - f) * c[clo] + f * c[chi], e));
                }
            }
            const int idx = p < q ? t - 1 : steps - 1 - t;
            return list[static_cast<std::size_t>(idx)];
        };
        // Node of lattice point (i, j, l) of the n[0] x n[1] x n[2] subdivision.
        std::map<std::array<int, 3>, Index> interior;
        auto node_at = [&](int li, int lj, int ll) -> Index {
            const int L[3] = {li, lj, ll};
            int inner = 0, axis = -1;
            for (int d = 0; d < 3; ++d)
                if (L[d] != 0 && L[d] != n[d]) {
                    ++inner;
                    axis = d;
                }
            auto bit = [&](int d) { return L[d] == n[d] ? 1 : 0; };
            if (inner == 0)
                return old[corner(bit(0), bit(1), bit(2))];
            if (inner == 1) {
                int b0[3] = {bit(0), bit(1), bit(2)}, b1[3] = {bit(0), bit(1), bit(2)};
                b0[axis] = 0;
                b1[axis] = 1;
                return on_edge(corner(b0[0], b0[1], b0[2]), corner(b1[0], b1[1], b1[2]), L[axis],
                               n[axis]);
            }
            if (inner == 2) {
                int fixed = 0;
                for (int d = 0; d < 3; ++d)
                    if (L[d] == 0 || L[d] == n[d])
                        fixed = d;
                int u = (fixed + 1) % 3, w = (fixed + 2) % 3;
                // The four edge nodes this face node lies between.
                auto edge_pt = [&](int along, int other, int other_bit) {
                    int b0[3], b1[3];
                    for (int d = 0; d < 3; ++d)
                        b0[d] = b1[d] = bit(d);
                    b0[fixed] = b1[fixed] = bit(fixed);
                    b0[other] = b1[other] = other_bit;
                    b0[along] = 0;
                    b1[along] = 1;
                    return on_edge(corner(b0[0], b0[1], b0[2]), corner(b1[0], b1[1], b1[2]),
                                   L[along], n[along]);
                };
                std::array<Index, 4> key = {edge_pt(u, w, 0), edge_pt(u, w, 1), edge_pt(w, u, 0),
                                            edge_pt(w, u, 1)};
                std::sort(key.begin(), key.end());
                auto it = face_nodes.find(key);
                if (it != face_nodes.end())
                    return it->second;
                int face = 2 * fixed + bit(fixed);
                const std::int32_t s = face_surface.at(h)[face];
                const Entity e = s >= 0 ? Entity{Dim::surface, s} : Entity{Dim::volume, 0};
                const Index v = new_node(
                    trilinear(c, double(L[0]) / n[0], double(L[1]) / n[1], double(L[2]) / n[2]), e);
                face_nodes.emplace(key, v);
                return v;
            }
            auto [it, fresh] = interior.try_emplace({li, lj, ll}, -1);
            if (fresh)
                it->second = new_node(
                    trilinear(c, double(L[0]) / n[0], double(L[1]) / n[1], double(L[2]) / n[2]),
                    {Dim::volume, 0});
            return it->second;
        };
        bool first = true;
        for (int I = 0; I < n[0]; ++I)
            for (int J = 0; J < n[1]; ++J)
                for (int K = 0; K < n[2]; ++K) {
                    Hex hx;
                    for (int bx = 0; bx < 2; ++bx)
                        for (int by = 0; by < 2; ++by)
                            for (int bz = 0; bz < 2; ++bz)
                                hx[corner(bx, by, bz)] = node_at(I + bx, J + by, K + bz);
                    region.insert(hx.begin(), hx.end());
                    if (first) {
                        mesh.set_hex(h, hx);
                        result.changed_hexes.push_back(h);
                        first = false;
                    } else {
                        result.created_hexes.push_back(mesh.add_hex(hx, mesh.block(h)));
                    }
                }
    }
    // The new sheet: the second piece of the first diced edge.
    {
        const auto& [p, q] = sheet.edges.front();
        const auto& list = edge_nodes.at(edge_key(p, q));
        result.sheet_edge = {std::min(p, q), list.front()};
    }
    result.region.assign(region.begin(), region.end());
    finish_operation(mesh, result, options,
                     "dicing the sheet through edge " + std::to_string(a) + "-" +
                         std::to_string(b));
    return result;
}

} // namespace hexdual::ops
