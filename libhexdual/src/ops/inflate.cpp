#include "hexdual/ops/inflate.hpp"

#include "duplicate.hpp"
#include "planned.hpp"

#include <algorithm>
#include <numeric>
#include <unordered_map>

namespace hexdual::ops {

std::vector<NmeSet> find_nme_sets(const std::vector<Quad>& quads) {
    std::unordered_map<std::uint64_t, int> count;
    for (const auto& q : quads)
        for (int k = 0; k < 4; ++k)
            ++count[edge_key(q[k], q[(k + 1) % 4])];
    std::vector<std::uint64_t> nme;
    for (const auto& [key, n] : count)
        if (n >= 3)
            nme.push_back(key);
    std::sort(nme.begin(), nme.end());
    std::vector<int> parent(nme.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int x) {
        while (parent[x] != x)
            x = parent[x] = parent[parent[x]];
        return x;
    };
    std::unordered_map<Index, int> first_at;
    for (int i = 0; i < static_cast<int>(nme.size()); ++i)
        for (Index v : {Index(nme[i] >> 32), Index(nme[i] & 0xffffffffu)}) {
            auto [it, fresh] = first_at.emplace(v, i);
            if (!fresh) {
                const int a = find(i), b = find(it->second);
                parent[std::max(a, b)] = std::min(a, b);
            }
        }
    std::vector<NmeSet> out;
    std::unordered_map<int, int> root_set;
    for (int i = 0; i < static_cast<int>(nme.size()); ++i) {
        auto [it, fresh] = root_set.emplace(find(i), static_cast<int>(out.size()));
        if (fresh)
            out.push_back({count[nme[i]], {}});
        out[it->second].edges.push_back({Index(nme[i] >> 32), Index(nme[i] & 0xffffffffu)});
    }
    return out;
}

namespace {

std::variant<detail::DuplicatePlan, Refusal>
plan(const EditableMesh& mesh, const std::vector<Quad>& quads, const InflateOptions& options) {
    detail::DuplicateInput in;
    in.options = options;
    in.what = "inflating the quad set";
    for (const auto& q : quads) {
        for (Index v : q)
            if (v < 0 || v >= mesh.num_nodes())
                return Refusal{"node " + std::to_string(v) + " does not exist", {v}};
        const auto hs = mesh.hexes_of_face(q);
        const std::string name = std::to_string(q[0]) + "," + std::to_string(q[1]) + "," +
                                 std::to_string(q[2]) + "," + std::to_string(q[3]);
        if (hs.empty())
            return Refusal{"quad " + name + " is not a face of the mesh", {}};
        if (hs.size() == 1)
            return Refusal{"quad " + name +
                               " is on the mesh boundary; a sheet can only be inflated on "
                               "interior quads.",
                           {hs[0]}};
        detail::SidedQuad sq;
        sq.h0 = std::min(hs[0], hs[1]);
        sq.h1 = std::max(hs[0], hs[1]);
        sq.nodes = mesh.face_nodes(sq.h0, mesh.local_face(sq.h0, q));
        in.quads.push_back(sq);
    }
    return detail::plan_duplicate(mesh, in);
}

} // namespace

std::optional<Refusal> check_inflate(const EditableMesh& mesh, const std::vector<Quad>& quads,
                                     const InflateOptions& options) {
    return detail::refusal_of(plan(mesh, quads, options));
}

EditResult inflate_sheet(EditableMesh& mesh, const std::vector<Quad>& quads,
                         const InflateOptions& options, const OpOptions& op) {
    return detail::carry_out(
        mesh, plan(mesh, quads, options),
        [](EditableMesh& m, const detail::DuplicatePlan& p) {
            return detail::apply_duplicate(m, p);
        },
        op, "inflating the quad set");
}

} // namespace hexdual::ops
