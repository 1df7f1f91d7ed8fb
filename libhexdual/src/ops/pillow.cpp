#include "hexdual/ops/pillow.hpp"

#include "duplicate.hpp"
#include "planned.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <tuple>

namespace hexdual::ops {

namespace {

std::variant<detail::DuplicatePlan, Refusal> plan(const EditableMesh& mesh,
                                                  const std::vector<Index>& shrink,
                                                  std::unordered_set<Index>& set,
                                                  const std::vector<std::int32_t>& boundary) {
    if (shrink.empty())
        return Refusal{"the shrink set is empty; give the ids of the hexes to pillow", {}};
    const auto& ids = mesh.classification().surface_ids;
    for (const std::int32_t s : boundary)
        if (!std::binary_search(ids.begin(), ids.end(), s)) {
            std::string list;
            for (const std::int32_t t : ids)
                list += (list.empty() ? "" : ", ") + std::to_string(t);
            return Refusal{"surface " + std::to_string(s) +
                               " is not a boundary surface of the mesh (its surfaces: " + list +
                               "); name one of those to pillow along",
                           {}};
        }
    auto pillowed = [&](const Quad& q) {
        return !boundary.empty() &&
               std::find(boundary.begin(), boundary.end(), mesh.quad_surface(q)) != boundary.end();
    };
    for (Index h : shrink) {
        if (h < 0 || h >= mesh.num_hex_slots() || !mesh.alive(h))
            return Refusal{"hex " + std::to_string(h) +
                               " of the shrink set does not exist (the "
                               "mesh has " +
                               std::to_string(mesh.num_live_hexes()) + " hexes, ids from 0)",
                           {h}};
        set.insert(h);
    }
    detail::DuplicateInput in;
    in.shrink = &set;
    in.what = "pillowing the shrink set";
    in.outside_surfaces = boundary;
    for (Index h : set)
        for (int f = 0; f < 6; ++f) {
            const Quad q = mesh.face_nodes(h, f);
            // The hex on the other side of the face, if exactly one: hexes_of_face() without
            // its list (this runs for six faces of every hex of the set).
            Index o = -1;
            int count = 0, of = -1;
            mesh.for_hexes_of_face(q, [&](Index x, int k) {
                ++count;
                if (x != h) {
                    o = x;
                    of = k;
                }
            });
            if (count == 1 && pillowed(q)) {
                // A face on a surface pillowed along: a new hex between it and the set, its
                // nodes staying on the surface (the quad turned to point into the set).
                detail::SidedQuad sq;
                sq.h0 = detail::outside_cell;
                sq.h1 = h;
                sq.nodes = {q[0], q[3], q[2], q[1]};
                in.quads.push_back(sq);
                continue;
            }
            if (count != 2 || set.count(o))
                continue;
            detail::SidedQuad sq;
            sq.h0 = o;
            sq.h1 = h;
            sq.nodes = mesh.face_nodes(o, of);
            in.quads.push_back(sq);
        }
    if (in.quads.empty())
        return Refusal{"the shrink set has no face against the rest of the mesh (it is the "
                       "whole mesh, or a whole part of it); there is nothing to pillow.",
                       {}};
    // A fixed order (by shrink-set hex, then face), so ids of new hexes are reproducible.
    std::sort(in.quads.begin(), in.quads.end(), [](const auto& a, const auto& b) {
        return std::tie(a.h1, a.nodes) < std::tie(b.h1, b.nodes);
    });
    return detail::plan_duplicate(mesh, in);
}

} // namespace

std::optional<Refusal> check_pillow_boundary(const EditableMesh& mesh,
                                             const std::vector<Index>& shrink,
                                             const std::vector<std::int32_t>& surfaces) {
    std::unordered_set<Index> set;
    return detail::refusal_of(plan(mesh, shrink, set, surfaces));
}

std::optional<Refusal> check_pillow(const EditableMesh& mesh, const std::vector<Index>& shrink) {
    return check_pillow_boundary(mesh, shrink, {});
}

EditResult pillow_boundary(EditableMesh& mesh, const std::vector<Index>& shrink,
                           const std::vector<std::int32_t>& surfaces, const OpOptions& options) {
    std::unordered_set<Index> set;
    return detail::carry_out(
        mesh, plan(mesh, shrink, set, surfaces),
        [](EditableMesh& m, const detail::DuplicatePlan& p) {
            return detail::apply_duplicate(m, p);
        },
        options,
        surfaces.empty() ? "pillowing the shrink set"
                         : "pillowing the shrink set along the boundary");
}

EditResult pillow(EditableMesh& mesh, const std::vector<Index>& shrink, const OpOptions& options) {
    return pillow_boundary(mesh, shrink, {}, options);
}

struct PillowPlan::Impl {
    std::vector<Index> shrink;
    Index base = 0; // the mesh's nodes when it was planned
    std::variant<detail::DuplicatePlan, Refusal> plan;
};

const std::vector<Index>& PillowPlan::shrink() const {
    return impl_->shrink;
}

PillowPlan plan_pillow(const EditableMesh& mesh, const std::vector<Index>& shrink) {
    auto impl = std::make_shared<PillowPlan::Impl>();
    impl->shrink = shrink;
    impl->base = mesh.num_nodes();
    std::unordered_set<Index> set;
    impl->plan = plan(mesh, shrink, set, {});
    PillowPlan out;
    out.impl_ = std::move(impl);
    return out;
}

void PillowsDone::record(const EditableMesh& mesh, const EditResult& done) {
    near_.resize(static_cast<std::size_t>(mesh.num_nodes()), 0);
    // (Each node of the new hexes visited once: flagged 2 when its hexes have been.)
    for (Index h : done.created_hexes)
        for (Index v : mesh.hex(h)) {
            if (near_[v] == 2)
                continue;
            for (Index g : mesh.hexes_of_node(v))
                for (Index w : mesh.hex(g))
                    near_[w] = std::max<char>(near_[w], 1);
            near_[v] = 2;
        }
}

bool PillowsDone::still_good(const EditableMesh& mesh, const PillowPlan& plan) const {
    for (Index h : plan.impl_->shrink) {
        if (h < 0 || h >= mesh.num_hex_slots() || !mesh.alive(h))
            continue; // (the plan refuses it, as planning now would)
        for (Index v : mesh.hex(h))
            if (v >= plan.impl_->base || (v < static_cast<Index>(near_.size()) && near_[v]))
                return false;
    }
    return true;
}

EditResult pillow(EditableMesh& mesh, const PillowPlan& planned, const OpOptions& options) {
    auto plan = planned.impl_->plan;
#ifndef NDEBUG
    {
        std::unordered_set<Index> set;
        auto now = ops::plan(mesh, planned.impl_->shrink, set, {});
        auto* p = std::get_if<detail::DuplicatePlan>(&plan);
        auto* q = std::get_if<detail::DuplicatePlan>(&now);
        const bool same =
            p && q ? detail::rebased(*p, q->base) == *q
                   : !p && !q && std::get<Refusal>(plan).reason == std::get<Refusal>(now).reason;
        if (!same)
            throw std::logic_error("pillow: the plan of the shrink set of " +
                                   std::to_string(planned.impl_->shrink.size()) +
                                   " hexes differs from what planning it now gives: the mesh "
                                   "changed where it read since it was planned");
    }
#endif
    return detail::carry_out(
        mesh, std::move(plan),
        [](EditableMesh& m, const detail::DuplicatePlan& p) {
            return detail::apply_duplicate(m, p);
        },
        options, "pillowing the shrink set");
}

} // namespace hexdual::ops
