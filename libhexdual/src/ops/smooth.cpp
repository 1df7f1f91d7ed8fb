#include "hexdual/smooth.hpp"

#include "hexdual/hex_tables.hpp"
#include "hexdual/quality.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace hexdual {

namespace {

double quality(const std::optional<double>& q) {
    return q ? *q : -1.0;
}

struct Smoother {
    EditableMesh& mesh;

    // Smallest scaled Jacobian of the hexes at v with v placed at p.
    double local(Index v, Vec3 p, Index* worst = nullptr) const {
        double m = 2;
        for (Index h : mesh.hexes_of_node(v)) {
            auto c = mesh.corners(h);
            c[mesh.local_corner(h, v)] = p;
            const double q = quality(scaled_jacobian(c));
            if (q < m) {
                m = q;
                if (worst)
                    *worst = h;
            }
        }
        return m;
    }

    std::vector<Index> neighbours(Index v) const {
        std::set<Index> out;
        for (Index h : mesh.hexes_of_node(v)) {
            const int c = mesh.local_corner(h, v);
            for (int n : hex::corner_frames[c])
                out.insert(mesh.hex(h)[n]);
        }
        return {out.begin(), out.end()};
    }

    double mean_edge(Index v) const {
        double sum = 0;
        const auto nb = neighbours(v);
        for (Index n : nb)
            sum += norm(mesh.point(n) - mesh.point(v));
        return nb.empty() ? 0 : sum / static_cast<double>(nb.size());
    }

    Vec3 onto(Index v, Vec3 p) const {
        const Entity e = mesh.entity(v);
        return e.dim == Dim::volume ? p : mesh.project(e, p);
    }

    // Moves v to p if that does not lower its local minimum (strictly raises it if `strict`).
    bool try_move(Index v, Vec3 p, bool strict) {
        const double before = local(v, mesh.point(v));
        const double after = local(v, p);
        if (after > before + 1e-12 || (!strict && after >= before)) {
            mesh.move_node(v, p);
            return true;
        }
        return false;
    }

    bool laplace(Index v) {
        const auto nb = neighbours(v);
        if (nb.empty())
            return false;
        Vec3 c{};
        for (Index n : nb)
            c = c + mesh.point(n);
        c = (1.0 / static_cast<double>(nb.size())) * c;
        const Vec3 p = mesh.point(v);
        for (double t : {1.0, 0.5, 0.25})
            if (try_move(v, onto(v, p + t * (c - p)), true))
                return true;
        return false;
    }

    bool climb(Index v) {
        Index worst = -1;
        const Vec3 p = mesh.point(v);
        const double f0 = local(v, p, &worst);
        if (worst < 0 || f0 >= 1 - 1e-12)
            return false;
        const double L = mean_edge(v);
        if (!(L > 0))
            return false;
        const double h = 1e-4 * L;
        auto q = [&](Vec3 x) {
            auto c = mesh.corners(worst);
            c[mesh.local_corner(worst, v)] = x;
            return quality(scaled_jacobian(c));
        };
        const Vec3 g{(q(p + Vec3{h, 0, 0}) - q(p - Vec3{h, 0, 0})) / (2 * h),
                     (q(p + Vec3{0, h, 0}) - q(p - Vec3{0, h, 0})) / (2 * h),
                     (q(p + Vec3{0, 0, h}) - q(p - Vec3{0, 0, h})) / (2 * h)};
        const double gn = norm(g);
        if (!(gn > 0))
            return false;
        const Vec3 d = (1.0 / gn) * g;
        for (double t : {0.2, 0.1, 0.05, 0.02, 0.005})
            if (try_move(v, onto(v, p + (t * L) * d), true))
                return true;
        return false;
    }
};

} // namespace

SmoothReport smooth(EditableMesh& mesh, const std::vector<Index>& nodes,
                    const SmoothOptions& options) {
    SmoothReport rep;
    std::set<Index> hexes;
    std::vector<Index> movable;
    for (Index v : nodes) {
        if (v < 0 || v >= mesh.num_nodes() || mesh.hexes_of_node(v).empty())
            continue;
        hexes.insert(mesh.hexes_of_node(v).begin(), mesh.hexes_of_node(v).end());
        if (mesh.entity(v).dim != Dim::vertex)
            movable.push_back(v);
    }
    auto measure = [&](double& mn, Index& inverted) {
        mn = 2;
        inverted = 0;
        for (Index h : hexes) {
            if (!mesh.alive(h))
                continue;
            const auto c = mesh.corners(h);
            mn = std::min(mn, quality(scaled_jacobian(c)));
            if (!(min_corner_jacobian(c) > 0))
                ++inverted;
        }
        if (hexes.empty())
            mn = 0;
    };
    measure(rep.min_before, rep.inverted_before);
    // Only the region's own nodes move, so only hexes around them can change.
    const std::set<Index> in_region(movable.begin(), movable.end());
    Smoother s{mesh};
    for (int it = 0; it < options.iterations; ++it) {
        Index moves = 0;
        // 1. Untangle: nodes of inverted hexes first.
        for (Index h : hexes) {
            if (!mesh.alive(h) || min_corner_jacobian(mesh.corners(h)) > 0)
                continue;
            for (Index v : mesh.hex(h))
                if (in_region.count(v))
                    for (int k = 0; k < 4 && s.climb(v); ++k)
                        ++moves;
        }
        // 2. Laplacian, guarded.
        for (Index v : movable)
            moves += s.laplace(v) ? 1 : 0;
        // 3. Optimisation of the worst hex at each node.
        for (Index v : movable)
            moves += s.climb(v) ? 1 : 0;
        rep.moves += moves;
        if (moves == 0)
            break;
    }
    measure(rep.min_after, rep.inverted_after);
    return rep;
}

void finish_operation(EditableMesh& mesh, EditResult& r, const OpOptions& options,
                      const std::string& what) {
    if (r.refusal) {
        mesh.rollback();
        return;
    }
    if (options.smooth) {
        const SmoothReport rep = smooth(mesh, r.region, {options.smooth_iterations});
        r.quality = {true, rep.min_before, rep.min_after, rep.inverted_after};
    }
    if (!options.refuse_inverted) {
        mesh.commit();
        return;
    }
    std::set<Index> around;
    for (Index v : r.region)
        around.insert(mesh.hexes_of_node(v).begin(), mesh.hexes_of_node(v).end());
    double worst = 2;
    for (Index h : around) {
        const auto c = mesh.corners(h);
        const double q = quality(scaled_jacobian(c));
        worst = std::min(worst, q);
        if (min_corner_jacobian(c) > 0 && q > 0)
            continue;
        mesh.rollback();
        EditResult refused;
        refused.refusal = Refusal{
            what + " would leave hex " + std::to_string(h) + " inverted or degenerate" +
                (options.smooth ? " even after smoothing the changed region"
                                : " (smoothing was off; try again without --no-smooth)") +
                ". Nothing was changed. Insert a sheet nearby first to give the region more "
                "room, or choose another operation.",
            {h}};
        r = std::move(refused);
        return;
    }
    if (!options.smooth)
        r.quality = {false, worst, worst, 0};
    mesh.commit();
}

SmoothReport smooth_all(EditableMesh& mesh, const SmoothOptions& options) {
    std::vector<Index> all;
    for (Index v = 0; v < mesh.num_nodes(); ++v)
        if (!mesh.hexes_of_node(v).empty())
            all.push_back(v);
    return smooth(mesh, all, options);
}

} // namespace hexdual
