#include "hexdual/smooth.hpp"

#include "hexdual/quality.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <future>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
#include <unordered_map>

namespace hexdual {

namespace {
double quality(const std::optional<double>& q) {
    return q ? *q : -1.0;
}

// Measures the hexes of `hs` that `take` accepts two at a time (hex_jacobians() of a pair, each
// bit for bit its hex's alone), in their order, `corners(h)` giving each one's corners: `use(h,
// jacobians)` takes them one by one and returns false to stop there, and then so does this.
// (Inlined: the smoothing calls it for every node it tries, and as a call, with its corners
// passed through memory, it made the smoothing 6-18 % slower.)
template <class Take, class Corners, class Use>
[[gnu::always_inline]] inline bool measure_in_pairs(std::span<const Index> hs, Take&& take,
                                                    Corners&& corners, Use&& use) {
    Index pending = -1; // a hex waiting for a second one
    for (Index h : hs) {
        if (!take(h))
            continue;
        if (pending < 0) {
            pending = h;
            continue;
        }
        const auto j = hex_jacobians(corners(pending), corners(h));
        if (!use(pending, j[0]) || !use(h, j[1]))
            return false;
        pending = -1;
    }
    return pending < 0 || use(pending, hex_jacobians(corners(pending)));
}

struct Smoother {
    EditableMesh& mesh;
    std::vector<Index> nb; // scratch: the edge neighbours of the node being moved
    // Per hex at the current positions: scaled Jacobian (-1 if degenerate), whether a corner is
    // inverted, and whether the two are up to date.
    std::vector<double> qh;
    std::vector<char> inverted, fresh;

    explicit Smoother(EditableMesh& m)
        : mesh(m), qh(static_cast<std::size_t>(m.num_hex_slots()), 0.0), inverted(qh.size(), 0),
          fresh(qh.size(), 0) {}

    double hex_quality(Index h) {
        if (!fresh[h])
            keep(h, hex_jacobians(mesh.corners(h)));
        return qh[h];
    }

    // hex_quality() of each of `hs` not up to date, two at a time: the same values.
    void refresh(std::span<const Index> hs) {
        measure_in_pairs(
            hs, [&](Index h) { return !fresh[h] && mesh.alive(h); },
            [&](Index h) { return mesh.corners(h); },
            [&](Index h, const HexJacobians& j) {
                keep(h, j);
                return true;
            });
    }

    void keep(Index h, const HexJacobians& j) {
        qh[h] = quality(j.scaled);
        inverted[h] = !(j.min_corner > 0);
        fresh[h] = 1;
    }

    bool is_inverted(Index h) {
        hex_quality(h);
        return inverted[h] != 0;
    }

    HexJacobians jacobians_with(Index h, Index v, Vec3 p) const {
        auto c = mesh.corners(h);
        c[mesh.local_corner(h, v)] = p;
        return hex_jacobians(c);
    }

    // What all_above() measured of v's hexes with v moved, so that the move need not measure
    // them again: valid when `count` is the number of v's hexes (it stops at the first failure,
    // and a node with more hexes than fit is not recorded).
    struct Measured {
        static constexpr std::size_t capacity = 32;
        std::array<Index, capacity> hex;
        std::array<double, capacity> q;
        std::array<char, capacity> inverted;
        std::size_t count = 0;
        void add(Index h, const HexJacobians& j) {
            if (count < capacity) {
                hex[count] = h;
                q[count] = quality(j.scaled);
                inverted[count] = !(j.min_corner > 0);
            }
            ++count;
        }
    };

    // Hex h with its corner at v free to move (its frames away from v computed once).
    MovingCorner moving(Index h, Index v) const {
        return MovingCorner(mesh.corners(h), mesh.local_corner(h, v));
    }

    // Whether no move of v can raise the hex above `floor`: its frames away from v are already
    // at or below it. (The margin, far above rounding and far below the gains asked for, keeps
    // this from refusing a move that all_above would take.)
    static bool capped(const MovingCorner& hex, double floor) {
        return hex.away() <= floor - 1e-13;
    }

    // Smallest scaled Jacobian of the hexes at v as they are.
    double local(Index v, Index* worst = nullptr) {
        refresh(mesh.hexes_of_node(v));
        double m = 2;
        for (Index h : mesh.hexes_of_node(v)) {
            const double q = hex_quality(h);
            if (q < m) {
                m = q;
                if (worst)
                    *worst = h;
            }
        }
        return m;
    }

    // Whether every hex at v, with v placed at p, has a scaled Jacobian above `floor`; stops at
    // the first that does not, trying hex `first` (v's worst, the likeliest to fail) before the
    // others.
    // (`first_moving`: hex `first` with v free, if at hand.)
    // (The others are measured two at a time, and taken in order: the same hexes recorded, and
    // the same answer, as one at a time.)
    bool all_above(Index v, Vec3 p, double floor, Index first, Measured& out,
                   const MovingCorner* first_moving) const {
        out.count = 0;
        auto above = [&](Index h, const HexJacobians& j) {
            out.add(h, j);
            return quality(j.scaled) > floor;
        };
        if (first >= 0 &&
            !above(first, first_moving ? first_moving->at(p) : jacobians_with(first, v, p)))
            return false;
        return measure_in_pairs(
            mesh.hexes_of_node(v), [&](Index h) { return h != first; },
            [&](Index h) {
                auto c = mesh.corners(h);
                c[mesh.local_corner(h, v)] = p;
                return c;
            },
            above);
    }

    void move(Index v, Vec3 p) {
        mesh.move_node(v, p);
        for (Index h : mesh.hexes_of_node(v))
            fresh[h] = 0;
    }

    // The same, with v's hexes as all_above() measured them at p (the very corners the move
    // gives them, so the very values hex_quality() would compute).
    void move(Index v, Vec3 p, const Measured& known) {
        mesh.move_node(v, p);
        if (known.count != mesh.hexes_of_node(v).size() || known.count > Measured::capacity) {
            for (Index h : mesh.hexes_of_node(v))
                fresh[h] = 0;
            return;
        }
        for (std::size_t i = 0; i < known.count; ++i) {
            const Index h = known.hex[i];
#ifndef NDEBUG // (the sanitizer build checks that they are)
            const HexJacobians j = hex_jacobians(mesh.corners(h));
            if (quality(j.scaled) != known.q[i] ||
                (!(j.min_corner > 0)) != (known.inverted[i] != 0))
                throw std::logic_error("smooth: the quality measured for the move of node " +
                                       std::to_string(v) + " differs from hex " +
                                       std::to_string(h) + "'s after it");
#endif
            qh[h] = known.q[i];
            inverted[h] = known.inverted[i];
            fresh[h] = 1;
        }
    }

    // Each node's edge neighbours, gathered once for the nodes that move (the topology does not
    // change while smoothing): row[slot[v]] .. row[slot[v] + 1] in col.
    std::vector<Index> slot, col;
    std::vector<std::size_t> row{0};

    void index_neighbours(const std::vector<Index>& nodes) {
        slot.assign(static_cast<std::size_t>(mesh.num_nodes()), -1);
        for (Index v : nodes) {
            slot[v] = static_cast<Index>(row.size() - 1);
            mesh.edge_neighbours(v, nb);
            col.insert(col.end(), nb.begin(), nb.end());
            row.push_back(col.size());
        }
    }

    // (The passes that run on two threads at once ask only for indexed nodes: nothing here is
    // written then.)
    std::span<const Index> neighbours(Index v) {
        if (v < static_cast<Index>(slot.size()) && slot[v] >= 0) {
            const auto r = static_cast<std::size_t>(slot[v]);
            return {col.data() + row[r], row[r + 1] - row[r]};
        }
        mesh.edge_neighbours(v, nb);
        return nb;
    }

    double mean_edge(Index v) {
        double sum = 0;
        const auto n = neighbours(v);
        for (Index w : n)
            sum += norm(mesh.point(w) - mesh.point(v));
        return n.empty() ? 0 : sum / static_cast<double>(n.size());
    }

    Vec3 onto(Index v, Vec3 p) const {
        return mesh.entity(v).dim == Dim::volume ? p : mesh.project_node(v, p);
    }

    // Moves v to p if that raises its local minimum `before` by more than `gain`.
    bool try_move(Index v, Vec3 p, double before, double gain, Index worst,
                  const MovingCorner* worst_moving) {
        Measured m;
        if (!all_above(v, p, before + gain, worst, m, worst_moving))
            return false;
        move(v, p, m);
        return true;
    }

    bool laplace(Index v) {
        Index worst = -1;
        const double before = local(v, &worst);
        const auto n = neighbours(v);
        if (n.empty())
            return false;
        // (Tested before the centre is computed: most refused nodes of a region whose worst
        // hexes are set by other corners are refused here, and both tests only refuse.)
        std::optional<MovingCorner> wm;
        if (worst >= 0) {
            wm.emplace(moving(worst, v));
            if (capped(*wm, before + 1e-12))
                return false;
        }
        Vec3 c{};
        double len = 0;
        for (Index w : n) {
            c = c + mesh.point(w);
            len += norm(mesh.point(w) - mesh.point(v));
        }
        c = (1.0 / static_cast<double>(n.size())) * c;
        const Vec3 p = mesh.point(v);
        // Already at the centre of its neighbours (to a millionth of an edge): nothing to gain.
        if (norm(c - p) <= 1e-6 * len / static_cast<double>(n.size()))
            return false;
        for (double t : {1.0, 0.5, 0.25})
            if (try_move(v, onto(v, p + t * (c - p)), before, 1e-12, worst, wm ? &*wm : nullptr))
                return true;
        return false;
    }

    bool climb(Index v) {
        Index worst = -1;
        const Vec3 p = mesh.point(v);
        const double f0 = local(v, &worst);
        if (worst < 0 || f0 >= 1 - 1e-12)
            return false;
        const MovingCorner wm = moving(worst, v);
        if (capped(wm, f0 + 1e-6))
            return false;
        const double L = mean_edge(v);
        if (!(L > 0))
            return false;
        const double h = 1e-4 * L;
        // (Central differences, both sides of an axis at once.)
        auto slope = [&](Vec3 d) {
            const auto j = wm.at(p + d, p - d);
            return (quality(j[0].scaled) - quality(j[1].scaled)) / (2 * h);
        };
        const Vec3 g{slope({h, 0, 0}), slope({0, h, 0}), slope({0, 0, h})};
        const double gn = norm(g);
        if (!(gn > 0))
            return false;
        const Vec3 d = (1.0 / gn) * g;
        // A step must gain at least 1e-6 in scaled Jacobian: smaller gains are invisible in any
        // report and would keep every node of a converged region moving forever.
        for (double t : {0.2, 0.1, 0.05, 0.02, 0.005})
            if (try_move(v, onto(v, p + (t * L) * d), f0, 1e-6, worst, &wm))
                return true;
        return false;
    }
};

// Flags that both halves of a split pass may set or clear for the same seam node (always to the
// same value, but two threads writing one byte must do it atomically).
char get(const std::vector<char>& flags, Index v) {
    return std::atomic_ref<const char>(flags[static_cast<std::size_t>(v)])
        .load(std::memory_order_relaxed);
}
void put(std::vector<char>& flags, Index v, char x) {
    std::atomic_ref<char>(flags[static_cast<std::size_t>(v)]).store(x, std::memory_order_relaxed);
}

using Split = detail::SmoothSplit;

// The nodes smoothing may move: those with hexes, other than geometric vertices, in the order
// given; and the hexes around them, ascending.
void region_of(const EditableMesh& mesh, const std::vector<Index>& nodes,
               std::vector<Index>& movable, std::vector<Index>* hexes) {
    std::vector<char> listed(hexes ? static_cast<std::size_t>(mesh.num_hex_slots()) : 0, 0);
    for (Index v : nodes) {
        if (v < 0 || v >= mesh.num_nodes() || mesh.hexes_of_node(v).empty())
            continue;
        if (hexes)
            for (Index h : mesh.hexes_of_node(v))
                if (!listed[h]) {
                    listed[h] = 1;
                    hexes->push_back(h);
                }
        if (mesh.entity(v).dim != Dim::vertex)
            movable.push_back(v);
    }
    if (hexes)
        std::sort(hexes->begin(), hexes->end());
}

Split split_in_two(const EditableMesh& mesh, const std::vector<Index>& movable) {
    auto coord = [&](Index v, int k) {
        const Vec3 p = mesh.point(v);
        return k == 0 ? p.x : k == 1 ? p.y : p.z;
    };
    std::array<double, 3> lo, hi;
    lo.fill(std::numeric_limits<double>::max());
    hi.fill(std::numeric_limits<double>::lowest());
    for (Index v : movable)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], coord(v, k));
            hi[k] = std::max(hi[k], coord(v, k));
        }
    int axis = 0;
    for (int k = 1; k < 3; ++k)
        if (hi[k] - lo[k] > hi[axis] - lo[axis])
            axis = k;
    // Halves of equal size along the longest side (ties by node id: the same split every time).
    std::vector<std::pair<double, Index>> keyed;
    keyed.reserve(movable.size());
    for (Index v : movable)
        keyed.emplace_back(coord(v, axis), v);
    const auto mid = keyed.begin() + static_cast<std::ptrdiff_t>(keyed.size() / 2);
    std::nth_element(keyed.begin(), mid, keyed.end());
    std::vector<signed char> half(static_cast<std::size_t>(mesh.num_nodes()), -1);
    for (auto it = keyed.begin(); it != keyed.end(); ++it)
        half[it->second] = it < mid ? 0 : 1;
    Split out;
    for (Index v : movable) {
        bool seam = false;
        for (Index h : mesh.hexes_of_node(v)) {
            for (Index w : mesh.hex(h))
                seam = seam || (half[w] >= 0 && half[w] != half[v]);
            if (seam)
                break;
        }
        (seam ? out.seam : out.half[half[v]]).push_back(v);
    }
    return out;
}

// Two threads meeting between the sweeps of carry_in(): wait() returns once both have called
// it as often. (A spin, then yields: a sweep takes a fraction of a millisecond, far less than
// a sleeping thread takes to wake.)
class Rendezvous {
public:
    void wait() {
        const int g = generation_.load(std::memory_order_acquire);
        if (arrived_.fetch_add(1, std::memory_order_acq_rel) == 1) {
            arrived_.store(0, std::memory_order_relaxed);
            generation_.store(g + 1, std::memory_order_release);
            return;
        }
        for (int spins = 0; generation_.load(std::memory_order_acquire) == g; ++spins)
            if (spins > 2000)
                std::this_thread::yield();
    }

private:
    std::atomic<int> arrived_{0}, generation_{0};
};

// SmoothOptions::carry: the displacement `disp` of nodes outside the region spread into it,
// harmonic (each movable node takes the mean displacement of its edge neighbours; `disp` holds
// those outside, everything else outside stays at zero), boundary nodes projected back onto
// their entity; undone if the worst hex around `nodes` got worse. Uses the smoother's
// neighbour index and leaves its quality cache filled for the hexes around. Returns, when the
// carry by edges was undone, the positions it gave the movable nodes (in their order), for
// SmoothOptions::retry_below; otherwise nothing.
std::vector<Vec3> carry_in(EditableMesh& m, Smoother& s, const std::vector<Index>& nodes,
                           const std::vector<Index>& movable,
                           const std::unordered_map<Index, Vec3>& disp, bool two_threads) {
    if (movable.empty())
        return {};
    std::vector<Index> around; // the hexes at `nodes`, each once
    std::vector<char> seen(static_cast<std::size_t>(m.num_hex_slots()), 0);
    for (Index v : nodes)
        if (v >= 0 && v < m.num_nodes())
            for (Index h : m.hexes_of_node(v))
                if (!seen[h]) {
                    seen[h] = 1;
                    around.push_back(h);
                }
    auto worst = [&] {
        double q = 2;
        measure_in_pairs(
            around, [&](Index h) { return m.alive(h); }, [&](Index h) { return m.corners(h); },
            [&](Index, const HexJacobians& j) {
                q = std::min(q, quality(j.scaled));
                return true;
            });
        return q;
    };
    // The displacement spreads by edges: each node takes the mean of its neighbours'. Where that
    // would fold a hex (a thin layer, a sheet diced into several, sheared by the step it takes
    // across it as across any other), it spreads by distance instead, each edge weighing 1 / its
    // length squared, so that a thin layer takes its neighbours' displacement nearly as it is.
    // A carry that would lower the worst hex is undone.
    //
    // The quality before is measured on a second thread while the sweeps are set up (neither
    // moves a node). On two threads, each spread's second half of every sweep is on a second
    // thread; each sweep reads only the last one's values, so the halves give exactly one
    // thread's.
    const std::size_t n = movable.size();
    std::array<std::vector<Vec3>, 2> d{std::vector<Vec3>(n), std::vector<Vec3>(n)};
    // Per movable node (its row in the index): its moving neighbours' rows (col), and per spread
    // the fixed part of the sum (the weighted displacement of neighbours outside) and 1 / the
    // sum of the weights; for the spread by distance, the weight of each entry of col. (Those
    // are set up only if it is needed.)
    std::vector<Index> col;
    std::vector<double> by_distance;
    std::vector<std::size_t> row{0};
    std::array<std::vector<Vec3>, 2> fixed{std::vector<Vec3>(n, Vec3{0, 0, 0}), {}};
    std::array<std::vector<double>, 2> weight{std::vector<double>(n), {}};
    constexpr int sweeps = 60;
    auto sweep = [&](int mode, int it, std::size_t from, std::size_t to) {
        const std::vector<Vec3>& src = d[static_cast<std::size_t>(it & 1)];
        std::vector<Vec3>& dst = d[static_cast<std::size_t>((it + 1) & 1)];
        const auto& f = fixed[static_cast<std::size_t>(mode)];
        const auto& w = weight[static_cast<std::size_t>(mode)];
        for (std::size_t i = from; i < to; ++i) {
            Vec3 sum = f[i];
            if (mode == 0)
                for (std::size_t k = row[i]; k < row[i + 1]; ++k)
                    sum = sum + src[col[k]];
            else
                for (std::size_t k = row[i]; k < row[i + 1]; ++k)
                    sum = sum + by_distance[k] * src[col[k]];
            dst[i] = w[i] * sum;
        }
    };
    col.reserve(s.col.size());
    row.reserve(n + 1);
    auto measured = std::async(std::launch::async, worst);
    for (std::size_t i = 0; i < n; ++i) {
        const auto nb = s.neighbours(movable[i]);
        for (Index v : nb)
            if (s.slot[v] >= 0)
                col.push_back(s.slot[v]);
            else if (const auto it = disp.find(v); it != disp.end())
                fixed[0][i] = fixed[0][i] + it->second;
        row.push_back(col.size());
        if (!nb.empty())
            weight[0][i] = 1.0 / static_cast<double>(nb.size());
    }
    auto set_up_by_distance = [&] {
        by_distance.reserve(col.size());
        fixed[1].assign(n, Vec3{0, 0, 0});
        weight[1].assign(n, 0.0);
        for (std::size_t i = 0; i < n; ++i) {
            const Vec3 p = m.point(movable[i]);
            double total = 0;
            for (Index v : s.neighbours(movable[i])) {
                const Vec3 e = m.point(v) - p;
                const double len2 = dot(e, e);
                const double wt = len2 > 0 ? 1.0 / len2 : 0.0;
                if (s.slot[v] >= 0)
                    by_distance.push_back(wt);
                else if (const auto it = disp.find(v); it != disp.end())
                    fixed[1][i] = fixed[1][i] + wt * it->second;
                total += wt;
            }
            if (total > 0)
                weight[1][i] = 1.0 / total;
        }
    };
    const std::size_t mid = two_threads ? n / 2 : n;
    // The displacement of spread `mode`, after the sweeps (in d). (Nothing in here can throw
    // while the second thread waits to sweep.)
    auto spread = [&](int mode) -> std::vector<Vec3>& {
        std::fill(d[0].begin(), d[0].end(), Vec3{0, 0, 0});
        if (!two_threads) {
            for (int it = 0; it < sweeps; ++it)
                sweep(mode, it, 0, n);
            return d[sweeps & 1];
        }
        Rendezvous meet;
        auto other = std::async(std::launch::async, [&] {
            for (int it = 0; it < sweeps; ++it) {
                meet.wait(); // the last sweep is done on both
                sweep(mode, it, mid, n);
            }
            meet.wait();
        });
        for (int it = 0; it < sweeps; ++it) {
            meet.wait();
            sweep(mode, it, 0, mid);
        }
        meet.wait();
        other.get();
        return d[sweeps & 1];
    };
    const double before = measured.get();
    auto in_halves = [two_threads](std::size_t size, auto&& work) {
        const std::size_t half = two_threads ? size / 2 : size;
        auto other = std::async(two_threads ? std::launch::async : std::launch::deferred,
                                [&] { return work(half, size); });
        const auto mine = work(0, half);
        return std::pair{mine, other.get()};
    };
    std::vector<Vec3> old(n);
    for (std::size_t i = 0; i < n; ++i)
        old[i] = m.point(movable[i]);
    // A spread's positions, boundary nodes projected back (the trees are safe to query from two
    // threads; nothing moves until both halves are done), then the moves, then the worst hex
    // after, measured by halves of `around` (each thread fills its own hexes' cache).
    auto carried = [&](std::vector<Vec3>& target) {
        in_halves(n, [&](std::size_t from, std::size_t to) {
            for (std::size_t i = from; i < to; ++i) {
                const Index v = movable[i];
                const Vec3 p = old[i] + target[i];
                target[i] = m.entity(v).dim == Dim::volume ? p : m.project_node(v, p);
            }
            return 0;
        });
        for (std::size_t i = 0; i < n; ++i)
            s.move(movable[i], target[i]);
        const auto [q0, q1] = in_halves(around.size(), [&](std::size_t from, std::size_t to) {
            double q = 2;
            s.refresh(std::span(around).subspan(from, to - from));
            for (std::size_t k = from; k < to; ++k)
                if (m.alive(around[k]))
                    q = std::min(q, s.hex_quality(around[k]));
            return q;
        });
        return std::min(q0, q1);
    };
    auto undo = [&] {
        for (std::size_t i = 0; i < n; ++i)
            s.move(movable[i], old[i]);
    };
    const double by_edges = carried(spread(0));
    if (by_edges >= before)
        return {};
    std::vector<Vec3> edges_gave(n);
    for (std::size_t i = 0; i < n; ++i)
        edges_gave[i] = m.point(movable[i]);
    undo();
    // (One that lowers the worst hex without folding one is undone as it is: the spread by
    // distance is for folds, and costs as much again; on the matching benchmark, a carry by
    // edges that lowers the worst hex from 0.220 to 0.218 would cost 5 % more matching time.)
    constexpr double folded = 0.1; // a scaled Jacobian below this: a corner under about 6 degrees
    if (by_edges >= folded)
        return edges_gave;
    set_up_by_distance();
    if (carried(spread(1)) >= before)
        return edges_gave;
    undo();
    return edges_gave;
}

} // namespace

SmoothReport smooth(EditableMesh& mesh, const std::vector<Index>& nodes,
                    const SmoothOptions& options) {
    SmoothReport rep;
    std::vector<Index> hexes; // around the region's nodes, sorted, each once
    std::vector<Index> movable;
    region_of(mesh, nodes, movable, &hexes);
    Smoother s{mesh};
    // (From the cache: a hex is measured again only after one of its nodes has moved.)
    auto measure_of = [&](std::span<const Index> of, double& mn, Index& inverted,
                          Index* first_bad) {
        s.refresh(of);
        mn = 2;
        inverted = 0;
        for (Index h : of) {
            if (!mesh.alive(h))
                continue;
            const double q = s.hex_quality(h);
            mn = std::min(mn, q);
            inverted += s.is_inverted(h) ? 1 : 0;
            if (first_bad && *first_bad < 0 && (s.is_inverted(h) || !(q > 0)))
                *first_bad = h; // (hexes ascend)
        }
        if (of.empty())
            mn = 0;
    };
    auto measure = [&](double& mn, Index& inverted, Index* first_bad = nullptr) {
        measure_of(hexes, mn, inverted, first_bad);
    };
    // Only the region's own nodes move, so only hexes around them can change.
    std::vector<char> in_region(static_cast<std::size_t>(mesh.num_nodes()), 0);
    for (Index v : movable)
        in_region[v] = 1;
    s.index_neighbours(movable);
    // A region large enough to split is carried on two threads, and measured on a second thread
    // while it is split (both only read the mesh; each writes its own tables).
    const bool split_it = options.threads >= 2 && !mesh.editing() &&
                          static_cast<Index>(movable.size()) >= options.split_from;
    std::vector<Vec3> by_edges; // where the carry by edges put the nodes, if it was undone
    if (options.carry && !options.carry->empty())
        by_edges = carry_in(mesh, s, nodes, movable, *options.carry, split_it);
    auto measured = std::async(split_it ? std::launch::async : std::launch::deferred,
                               [&] { measure(rep.min_before, rep.inverted_before); });
    std::vector<char> candidate(static_cast<std::size_t>(mesh.num_nodes()), 0);
    // Culling: a node whose move was refused is tried again (by the same pass) only once a node
    // of its hexes has moved since; until then the pass would see exactly the same geometry.
    // refused[pass][v]: that pass refused v and nothing around v has moved since. A move clears
    // the flags of every node that shares a hex with the node moved (the topology is fixed).
    const auto nn = static_cast<std::size_t>(mesh.num_nodes());
    std::array<std::vector<char>, 2> refused{std::vector<char>(nn, 0), std::vector<char>(nn, 0)};
    auto settled = [&](int pass, Index v) { return get(refused[pass], v) != 0; };
    auto record = [&](int pass, Index v, bool did_move) {
        if (did_move) {
            for (Index h : mesh.hexes_of_node(v))
                for (Index w : mesh.hex(h)) {
                    put(refused[0], w, 0);
                    put(refused[1], w, 0);
                }
        } else if (pass >= 0) {
            put(refused[pass], v, 1);
        }
        return did_move;
    };
    // A pass visits every movable node, in order; or, split, both halves at once and then the
    // seam. `visit` returns the moves it made.
    std::optional<Split> split;
    if (split_it)
        split = split_in_two(mesh, movable);
    measured.get();
    auto pass = [&](auto&& visit) {
        Index moves = 0;
        if (!split) {
            for (Index v : movable)
                moves += visit(v);
            return moves;
        }
        auto other = std::async(std::launch::async, [&] {
            Index m = 0;
            for (Index v : split->half[1])
                m += visit(v);
            return m;
        });
        for (Index v : split->half[0])
            moves += visit(v);
        moves += other.get();
        for (Index v : split->seam)
            moves += visit(v);
        return moves;
    };
    // A part of the region (step 3 below): the nodes that move (also flagged in `flags`) and
    // the hexes around them.
    struct Part {
        std::span<const Index> nodes, hexes;
        const std::vector<char>* flags;
    };
    // The rounds, from the nodes' positions as they are, into r (whose min_before is set): of
    // the whole region, or only of `part`.
    auto run = [&](SmoothReport& r, const Part* part = nullptr) {
        const std::span<const Index> scan = part ? part->hexes : std::span<const Index>(hexes);
        const std::vector<char>& may_move = part ? *part->flags : in_region;
        auto visit_all = [&](auto&& visit) {
            if (!part)
                return pass(visit);
            Index moves = 0;
            for (Index v : part->nodes)
                moves += visit(v);
            return moves;
        };
        double best = r.min_before; // the region's minimum after the best round so far
        int flat = 0;               // rounds in a row that have not raised it
        for (int it = 0; it < options.iterations; ++it) {
            Index moves = 0;
            // 1. Untangle: nodes of inverted hexes first.
            for (Index h : scan) {
                if (!mesh.alive(h) || !s.is_inverted(h))
                    continue;
                for (Index v : mesh.hex(h))
                    if (may_move[v])
                        for (int k = 0; k < 4 && record(-1, v, s.climb(v)); ++k)
                            ++moves;
            }
            // 2. Laplacian, guarded.
            moves += visit_all([&](Index v) -> Index {
                return !settled(0, v) && record(0, v, s.laplace(v)) ? 1 : 0;
            });
            // 3. Optimisation of the worst hex at each node, where that hex is among the region's
            // worst: within `focus` of its minimum.
            // (A node's local minimum is its worst hex's: only nodes of hexes at or below the floor
            // qualify, and a move can bring only the moved node's hexes there.)
            const double floor = best + options.focus;
            auto nominate = [&](Index h) {
                if (s.hex_quality(h) <= floor)
                    for (Index w : mesh.hex(h))
                        put(candidate, w, 1);
            };
            std::fill(candidate.begin(), candidate.end(), 0);
            s.refresh(scan);
            for (Index h : scan)
                if (mesh.alive(h))
                    nominate(h);
            moves += visit_all([&](Index v) -> Index {
                if (!get(candidate, v) || settled(1, v) || !(s.local(v) <= floor))
                    return 0;
                if (!record(1, v, s.climb(v)))
                    return 0;
                for (Index h : mesh.hexes_of_node(v))
                    nominate(h);
                return 1;
            });
            r.moves += moves;
            ++r.rounds;
            if (moves == 0)
                break;
            double mn = 0;
            Index inverted = 0;
            measure_of(scan, mn, inverted, nullptr);
            flat = inverted == 0 && mn < best + 1e-4 ? flat + 1 : 0;
            best = std::max(best, mn);
            if (options.patience > 0 && flat >= options.patience)
                break;
        }
        measure(r.min_after, r.inverted_after, &r.first_bad_after);
    };
    run(rep);
    // Second starts, for a poor result (SmoothOptions::retry_below): the rounds run again from
    // other positions, and the better result is kept (fewer inverted hexes, or a higher
    // minimum); moves and rounds count every run, min_before is the first's.
    const bool poor_result = options.retry_below > 0 && rep.min_after < options.retry_below;
    auto start_again = [&](auto&& place) {
        std::vector<Vec3> kept(movable.size());
        for (std::size_t i = 0; i < movable.size(); ++i)
            kept[i] = mesh.point(movable[i]);
        place();
        for (auto& flags : refused) // (every node has moved, or may have)
            std::fill(flags.begin(), flags.end(), 0);
        SmoothReport again;
        measure(again.min_before, again.inverted_before);
        run(again);
        rep.moves += again.moves;
        rep.rounds += again.rounds;
        if (again.inverted_after < rep.inverted_after ||
            (again.inverted_after == rep.inverted_after && again.min_after > rep.min_after)) {
            rep.min_after = again.min_after;
            rep.inverted_after = again.inverted_after;
            rep.first_bad_after = again.first_bad_after;
            return true;
        }
        for (std::size_t i = 0; i < movable.size(); ++i)
            s.move(movable[i], kept[i]);
        return false;
    };
    // 1. A carry by edges that lowered the worst hex was undone; but smoothed, it can end far
    // above the region smoothed without it, which the guarded passes, moving one node at a
    // time, leave sheared under an interface that moved by several edges.
    if (poor_result && !by_edges.empty())
        rep.carried_again = start_again([&] {
            for (std::size_t i = 0; i < movable.size(); ++i)
                s.move(movable[i], by_edges[i]);
        });
    // A plain Laplacian step (unguarded): v to the centre of its edge neighbours, back onto its
    // entity.
    auto to_centre = [&](Index v) {
        const auto nb = s.neighbours(v);
        if (nb.empty())
            return;
        Vec3 c{};
        for (Index w : nb)
            c = c + mesh.point(w);
        s.move(v, s.onto(v, (1.0 / static_cast<double>(nb.size())) * c));
    };
    // 2. The guarded passes stop where no single node's move raises its worst hex, which can
    // be far from where the nodes should be (1.0 x 15 of bench/paved.sh: four hexes at one node
    // tied at 0.705, where the nodes could give 0.99). Plain Laplacian sweeps (each node to the
    // centre of its neighbours, back onto its entity, unguarded) move them all together; the
    // guarded rounds after them mend what the sweeps made worse.
    if (poor_result && options.relax_sweeps > 0 && rep.min_after < options.retry_below)
        rep.relaxed = start_again([&] {
            for (int sweep = 0; sweep < options.relax_sweeps; ++sweep)
                for (Index v : movable)
                    to_centre(v);
        });
    // 3. Around the worst hexes only (SmoothOptions::patch_below), while that raises the minimum
    // and they are few: plain Laplacian sweeps of their nodes, then the guarded rounds on those
    // nodes and `patch_rings` rings of edges around them, and only on them (the moves of the
    // whole region's rounds would spread from there through all of it, at as much cost again).
    // The region's minimum is measured again, and the patch kept only if it is higher (and
    // nothing more is inverted).
    for (int patch_try = 0; patch_try < options.patches && rep.min_after < options.patch_below &&
                            rep.inverted_after == 0;
         ++patch_try) {
        const double floor = rep.min_after + options.focus;
        std::vector<char> near(nn, 0);
        std::vector<Index> patch;
        for (Index h : hexes)
            if (mesh.alive(h) && s.hex_quality(h) <= floor)
                for (Index v : mesh.hex(h))
                    if (in_region[v] && !near[v]) {
                        near[v] = 1;
                        patch.push_back(v);
                    }
        const std::size_t swept = patch.size();
        if (swept > std::max(movable.size() / options.patch_share, options.patch_nodes))
            break;
        for (int ring = 0; ring < options.patch_rings; ++ring) {
            const std::size_t n = patch.size();
            for (std::size_t i = 0; i < n; ++i)
                for (Index w : s.neighbours(patch[i]))
                    if (in_region[w] && !near[w]) {
                        near[w] = 1;
                        patch.push_back(w);
                    }
        }
        std::vector<Vec3> kept(patch.size());
        for (std::size_t i = 0; i < patch.size(); ++i)
            kept[i] = mesh.point(patch[i]);
        for (int sweep = 0; sweep < options.relax_sweeps; ++sweep)
            for (std::size_t i = 0; i < swept; ++i)
                to_centre(patch[i]);
        // The guarded rounds on the patch only, from the swept positions (every flag of theirs
        // cleared: they have moved).
        std::vector<Index> around;
        for (Index v : patch) {
            record(-1, v, true);
            for (Index h : mesh.hexes_of_node(v))
                around.push_back(h);
        }
        std::sort(around.begin(), around.end());
        around.erase(std::unique(around.begin(), around.end()), around.end());
        const Part part{patch, around, &near}; // (near flags exactly the patch's nodes)
        SmoothReport again;
        measure_of(around, again.min_before, again.inverted_before, nullptr);
        run(again, &part);
        rep.moves += again.moves;
        rep.rounds += again.rounds;
        if (again.inverted_after > rep.inverted_after ||
            (again.inverted_after == rep.inverted_after && !(again.min_after > rep.min_after))) {
            for (std::size_t i = 0; i < patch.size(); ++i)
                s.move(patch[i], kept[i]);
            break;
        }
        rep.min_after = again.min_after;
        rep.inverted_after = again.inverted_after;
        rep.first_bad_after = again.first_bad_after;
        ++rep.patches;
    }
    return rep;
}

void finish_operation(EditableMesh& mesh, EditResult& r, const OpOptions& options,
                      const std::string& what) {
    if (r.refusal) {
        mesh.rollback();
        return;
    }
    auto refuse = [&](Index h) {
        mesh.rollback();
        EditResult refused;
        refused.refusal = Refusal{
            what + " would leave hex " + std::to_string(h) + " inverted or degenerate" +
                (options.smooth ? " even after smoothing the changed region"
                                : " (smoothing was off; try again without --no-smooth)") +
                ". Nothing was changed. Insert a sheet nearby first to give the region more "
                "room, or choose another operation.",
            {h},
            true};
        r = std::move(refused);
    };
    // The hexes around the region, ascending (the lowest-numbered bad hex is the one named),
    // with the worst scaled Jacobian and the first that is inverted or degenerate (or -1).
    auto measure = [&](double& worst) {
        std::vector<Index> around;
        std::vector<char> seen(static_cast<std::size_t>(mesh.num_hex_slots()), 0);
        for (Index v : r.region)
            for (Index h : mesh.hexes_of_node(v))
                if (!seen[h]) {
                    seen[h] = 1;
                    around.push_back(h);
                }
        std::sort(around.begin(), around.end());
        worst = 2;
        Index bad = -1;
        measure_in_pairs(
            around, [](Index) { return true; }, [&](Index h) { return mesh.corners(h); },
            [&](Index h, const HexJacobians& j) {
                const double q = quality(j.scaled);
                worst = std::min(worst, q);
                if (!(j.min_corner > 0 && q > 0))
                    bad = h;
                return bad < 0;
            });
        return bad;
    };
    if (options.smooth) {
        // The smoother measures the same hexes last; its figures are taken as they are.
        SmoothOptions so;
        so.iterations = options.smooth_iterations;
        so.patch_below = options.patch_below;
        const SmoothReport rep = smooth(mesh, r.region, so);
        r.quality = {true, rep.min_before, rep.min_after, rep.inverted_after};
#ifndef NDEBUG // (the sanitizer build checks that they are the same)
        if (double worst = 0; options.refuse_inverted && measure(worst) != rep.first_bad_after)
            throw std::logic_error("finish_operation: the smoother's first bad hex is not " +
                                   std::to_string(measure(worst)));
#endif
        if (options.refuse_inverted && rep.first_bad_after >= 0)
            return refuse(rep.first_bad_after);
        mesh.commit();
        return;
    }
    if (!options.refuse_inverted) {
        mesh.commit();
        return;
    }
    double worst = 2;
    if (const Index bad = measure(worst); bad >= 0)
        return refuse(bad);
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

detail::SmoothSplit detail::smoothing_split(const EditableMesh& mesh,
                                            const std::vector<Index>& nodes) {
    std::vector<Index> movable;
    region_of(mesh, nodes, movable, nullptr);
    return split_in_two(mesh, movable);
}

} // namespace hexdual
