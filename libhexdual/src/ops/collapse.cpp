#include "hexdual/ops/collapse.hpp"

#include "hexdual/hex_tables.hpp"
#include "merge.hpp"
#include "planned.hpp"

#include <algorithm>
#include <unordered_map>

namespace hexdual::ops {

namespace {

std::string quad_name(const Quad& q) {
    return std::to_string(q[0]) + "," + std::to_string(q[1]) + "," + std::to_string(q[2]) + "," +
           std::to_string(q[3]);
}

struct ColumnPlan {
    std::vector<Index> hexes;                // the column, in order from q
    std::vector<std::array<Index, 2>> pairs; // the node pairs to merge
};

// Walks the column through q both ways, carrying the diagonal along.
std::variant<ColumnPlan, Refusal> walk(const EditableMesh& mesh, const Quad& q, Index ma,
                                       Index mb) {
    for (Index v : q)
        if (v < 0 || v >= mesh.num_nodes())
            return Refusal{"node " + std::to_string(v) + " does not exist", {v}};
    const auto start = mesh.hexes_of_face(q);
    if (start.empty())
        return Refusal{"quad " + quad_name(q) + " is not a face of the mesh", {}};
    const auto ia = std::find(q.begin(), q.end(), ma) - q.begin();
    const auto ib = std::find(q.begin(), q.end(), mb) - q.begin();
    if (ia == 4 || ib == 4 || (ia + 2) % 4 != ib)
        return Refusal{"--merge " + std::to_string(ma) + "," + std::to_string(mb) +
                           " is not a diagonal of quad " + quad_name(q) +
                           "; give two opposite corners of it.",
                       {ma, mb}};
    ColumnPlan plan;
    std::unordered_map<Index, int> axis_of; // hex -> face axis the column crosses it by
    plan.pairs.push_back({ma, mb});
    for (Index h0 : start) {
        Index h = h0;
        Quad face = q;
        std::array<Index, 2> pair{ma, mb};
        while (h >= 0) {
            const int f = mesh.local_face(h, face);
            const int axis = hex::face_axis(f);
            if (auto it = axis_of.find(h); it != axis_of.end()) {
                if (it->second != axis)
                    return Refusal{"the column through quad " + quad_name(q) +
                                       " is self-intersecting (it crosses hex " +
                                       std::to_string(h) +
                                       " twice); collapsing it would make doublets.",
                                   {h}};
                break; // a closed ring, back where it started
            }
            axis_of[h] = axis;
            plan.hexes.push_back(h);
            const Hex& hx = mesh.hex(h);
            auto across = [&](Index v) {
                const int c = mesh.local_corner(h, v);
                for (int le = 4 * axis; le < 4 * axis + 4; ++le) {
                    const auto [x, y] = hex::edges[le];
                    if (x == c)
                        return hx[y];
                    if (y == c)
                        return hx[x];
                }
                return Index{-1};
            };
            pair = {across(pair[0]), across(pair[1])};
            plan.pairs.push_back(pair);
            face = mesh.face_nodes(h, hex::opposite_face(f));
            Index next = -1;
            for (Index o : mesh.hexes_of_face(face))
                if (o != h)
                    next = o;
            h = next;
        }
    }
    return plan;
}

std::variant<detail::MergePlan, Refusal> plan(const EditableMesh& mesh, const Quad& q, Index ma,
                                              Index mb) {
    auto w = walk(mesh, q, ma, mb);
    if (auto* r = std::get_if<Refusal>(&w))
        return *r;
    const auto& col = std::get<ColumnPlan>(w);
    return detail::plan_merge(mesh, col.pairs, col.hexes,
                              "collapsing the column through quad " + quad_name(q));
}

} // namespace

std::optional<Refusal> check_collapse(const EditableMesh& mesh, const Quad& q, Index ma, Index mb) {
    return detail::refusal_of(plan(mesh, q, ma, mb));
}

EditResult collapse_column(EditableMesh& mesh, const Quad& q, Index ma, Index mb,
                           const OpOptions& options) {
    auto apply = [ma](EditableMesh& m, detail::MergePlan p) {
        const Index keep = p.rep.count(ma) ? p.rep.at(ma) : ma;
        EditResult r = detail::apply_merge(m, std::move(p));
        // An edge of one of the two sheets that crossed in the column, at the merged node.
        if (!m.hexes_of_node(keep).empty()) {
            const Index h = m.hexes_of_node(keep).front();
            const int c = m.local_corner(h, keep);
            for (const auto& [x, y] : hex::edges)
                if (x == c || y == c) {
                    r.sheet_edge = {m.hex(h)[x], m.hex(h)[y]};
                    break;
                }
        }
        return r;
    };
    return detail::carry_out(mesh, plan(mesh, q, ma, mb), apply, options,
                             "collapsing the column through quad " + quad_name(q));
}

} // namespace hexdual::ops
