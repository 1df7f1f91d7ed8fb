// Mesh matching driver (paper Section 4.2; DESIGN.md "Matching"). See match.hpp for the steps.
#include "hexdual/match.hpp"

#include "interface.hpp"
#include "region.hpp"

#include "hexdual/geometry.hpp"
#include "hexdual/hex_tables.hpp"
#include "hexdual/ops/collapse.hpp"
#include "hexdual/ops/dice.hpp"
#include "hexdual/ops/extract.hpp"
#include "hexdual/ops/pillow.hpp"
#include "hexdual/quality.hpp"
#include "hexdual/smooth.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <future>
#include <limits>
#include <numeric>
#include <optional>
#include <queue>
#include <set>
#include <sstream>
#include <tuple>
#include <unordered_set>
#include <utility>

namespace hexdual {

namespace {

using namespace match;
using Clock = std::chrono::steady_clock;
constexpr double inf = std::numeric_limits<double>::infinity();

std::string fmt(double x) {
    std::ostringstream s;
    s.precision(4);
    s << x;
    return s.str();
}

std::string fmt(Vec3 p) {
    return "(" + fmt(p.x) + ", " + fmt(p.y) + ", " + fmt(p.z) + ")";
}

std::string surface_label(std::int32_t id, const std::map<std::int32_t, std::string>& names) {
    auto it = names.find(id);
    return "surface " + std::to_string(id) +
           (it != names.end() && !it->second.empty() ? " '" + it->second + "'" : "");
}

std::vector<std::int32_t> surfaces_in(const Tags& t) {
    std::vector<std::int32_t> ids;
    for (const SurfaceQuad& q : t.quads)
        ids.push_back(q.surface);
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    return ids;
}

std::string list_surfaces(const Tags& t) {
    std::string s;
    for (std::int32_t id : surfaces_in(t))
        s += (s.empty() ? "" : ", ") + surface_label(id, t.names);
    return s.empty() ? "none" : s;
}

// An id or a name given by the user.
std::int32_t find_surface(const Side& side, const std::string& given) {
    const auto ids = surfaces_in(side.tags);
    char* end = nullptr;
    const long id = std::strtol(given.c_str(), &end, 10);
    if (end && *end == '\0' && !given.empty() &&
        std::find(ids.begin(), ids.end(), static_cast<std::int32_t>(id)) != ids.end())
        return static_cast<std::int32_t>(id);
    for (const auto& [sid, name] : side.tags.names)
        if (name == given && std::find(ids.begin(), ids.end(), sid) != ids.end())
            return sid;
    throw InputError(std::string("mesh ") + side.name + " has no boundary surface '" + given +
                     "'; its surfaces are: " + list_surfaces(side.tags) +
                     ". Give one of these ids or names.");
}

double mean_edge(const HexMesh& m, const Tags& t, std::int32_t surface = -1) {
    double sum = 0;
    Index n = 0;
    for (const SurfaceQuad& q : t.quads) {
        if (surface >= 0 && q.surface != surface)
            continue;
        for (int k = 0; k < 4; ++k)
            sum += norm(m.points[q.nodes[k]] - m.points[q.nodes[(k + 1) % 4]]);
        n += 4;
        if (surface < 0 && n > 40000)
            break;
    }
    return n ? sum / n : 0;
}

std::vector<Quad> quads_of(const Tags& t, std::int32_t s) {
    std::vector<Quad> out;
    for (const SurfaceQuad& q : t.quads)
        if (q.surface == s)
            out.push_back(q.nodes);
    return out;
}

std::vector<Vec3> all_points(const HexMesh& m) {
    return {m.points.begin(), m.points.end()};
}

Vec3 quad_centroid(const HexMesh& m, const Quad& q) {
    return 0.25 * (m.points[q[0]] + m.points[q[1]] + m.points[q[2]] + m.points[q[3]]);
}

// Fraction of the quads of `qs` (of mesh m) whose centroids lie within beta of `target`.
double coincident_fraction(const HexMesh& m, const std::vector<Quad>& qs,
                           const QuadSetDistance& target, double beta) {
    if (qs.empty())
        return 0;
    const std::size_t step = std::max<std::size_t>(1, qs.size() / 400);
    std::size_t hit = 0, seen = 0;
    for (std::size_t i = 0; i < qs.size(); i += step, ++seen)
        if (target.distance(quad_centroid(m, qs[i])) <= beta)
            ++hit;
    return static_cast<double>(hit) / static_cast<double>(seen);
}

// The interface surfaces when not named: the pair of surfaces that lie on each other.
// The smallest and the mean distance from sampled nodes of one surface to the other, both ways
// (of two surfaces equally near, the facing ones have the smaller mean).
std::pair<double, double> surface_gap(const Side& a, std::int32_t sa, const Side& b,
                                      std::int32_t sb) {
    const auto qa = quads_of(a.tags, sa), qb = quads_of(b.tags, sb);
    const QuadSetDistance da(all_points(*a.input), qa), db(all_points(*b.input), qb);
    double gap = inf, sum = 0;
    std::size_t n = 0;
    auto sample = [&](const HexMesh& m, const std::vector<Quad>& qs, const QuadSetDistance& to) {
        const std::size_t step = std::max<std::size_t>(1, qs.size() / 400);
        for (std::size_t i = 0; i < qs.size(); i += step)
            for (Index v : qs[i]) {
                const double d = to.distance(m.points[v]);
                gap = std::min(gap, d);
                sum += d;
                ++n;
            }
    };
    sample(*a.input, qa, db);
    sample(*b.input, qb, da);
    return {gap, n ? sum / static_cast<double>(n) : inf};
}

void detect_surfaces(Side& a, Side& b, double beta, const MatchReport& rep) {
    const auto sa_ids = surfaces_in(a.tags), sb_ids = surfaces_in(b.tags);
    const auto pa = all_points(*a.input), pb = all_points(*b.input);
    double best = 0;
    std::int32_t ba = -1, bb = -1;
    for (std::int32_t sb : sb_ids) {
        if (b.surface >= 0 && sb != b.surface)
            continue;
        const QuadSetDistance db(pb, quads_of(b.tags, sb));
        for (std::int32_t sa : sa_ids) {
            if (a.surface >= 0 && sa != a.surface)
                continue;
            const double f = coincident_fraction(*a.input, quads_of(a.tags, sa), db, beta);
            if (f <= best)
                continue;
            const QuadSetDistance da(pa, quads_of(a.tags, sa));
            const double g = coincident_fraction(*b.input, quads_of(b.tags, sb), da, beta);
            const double score = std::min(f, g);
            if (score > best) {
                best = score;
                ba = sa;
                bb = sb;
            }
        }
    }
    if (best == 0) {
        // Nothing touches: say how far apart the nearest surfaces are.
        std::pair<double, double> gap{inf, inf};
        for (std::int32_t sb : sb_ids) {
            if (b.surface >= 0 && sb != b.surface)
                continue;
            for (std::int32_t sa : sa_ids) {
                if (a.surface >= 0 && sa != a.surface)
                    continue;
                if (const auto g = surface_gap(a, sa, b, sb);
                    g.first < gap.first - 1e-12 * (1 + g.first) ||
                    (g.first <= gap.first + 1e-12 * (1 + g.first) && g.second < gap.second)) {
                    gap = g;
                    ba = sa;
                    bb = sb;
                }
            }
        }
        throw MatchError("A and B do not touch: the nearest of their boundary surfaces, A's " +
                             surface_label(ba, a.tags.names) + " and B's " +
                             surface_label(bb, b.tags.names) + ", are " + fmt(gap.first) +
                             " apart, more than beta = " + fmt(beta) +
                             ". Move the meshes together, or raise --beta if the gap is a "
                             "tolerance of the mesh generator (A's surfaces: " +
                             list_surfaces(a.tags) + "; B's: " + list_surfaces(b.tags) + ")",
                         rep, {});
    }
    // A partial overlap is an interface whose footprints differ: the checks of 4.1 say where.
    a.surface = ba;
    b.surface = bb;
}

// ---- chords in a common frame ------------------------------------------------------------

// Arc length along a polyline of the point nearest p.
double arclength_of(const std::vector<Vec3>& line, Vec3 p) {
    double best = inf, at = 0, run = 0;
    for (std::size_t i = 1; i < line.size(); ++i) {
        const Vec3 d = line[i] - line[i - 1];
        const double len2 = dot(d, d), len = std::sqrt(len2);
        double t = len2 > 0 ? dot(p - line[i - 1], d) / len2 : 0;
        t = std::clamp(t, 0.0, 1.0);
        const double dist = norm(line[i - 1] + t * d - p);
        if (dist < best) {
            best = dist;
            at = run + t * len;
        }
        run += len;
    }
    return at;
}

std::vector<Vec3> positions(const EditableMesh& m, const std::vector<Index>& nodes) {
    std::vector<Vec3> out;
    out.reserve(nodes.size());
    for (Index v : nodes)
        out.push_back(m.point(v));
    return out;
}

// Maps each segment of a's interface to the segment of b's it lies on (paper 4.1b).
std::vector<int> segment_map(const EditableMesh& ma, const InterfaceMesh& a, const EditableMesh& mb,
                             const InterfaceMesh& b) {
    std::vector<PolylineDistance> bs;
    for (const auto& seg : b.segments)
        bs.emplace_back(positions(mb, seg));
    std::vector<int> map(a.segments.size(), -1);
    for (std::size_t s = 0; s < a.segments.size(); ++s) {
        const auto& seg = a.segments[s];
        const std::size_t mid = seg.size() / 2;
        const Vec3 p = 0.5 * (ma.point(seg[mid - 1]) + ma.point(seg[mid]));
        double best = inf;
        for (std::size_t t = 0; t < bs.size(); ++t)
            if (const double d = bs[t].distance(p); d < best) {
                best = d;
                map[s] = static_cast<int>(t);
            }
    }
    return map;
}

struct FrameChord {
    int index = -1;
    std::array<int, 2> family{-1, -1}; // b's segment ids, sorted; closed: {-1, -1}
    double position = 0;
};

std::vector<FrameChord> in_frame(const InterfaceMesh& I, const std::vector<int>& to_b,
                                 const EditableMesh& mb, const InterfaceMesh& b) {
    std::vector<FrameChord> out;
    for (int i = 0; i < static_cast<int>(I.chords.size()); ++i) {
        const IChord& c = I.chords[i];
        FrameChord f;
        f.index = i;
        if (!c.closed && c.segment[0] >= 0 && c.segment[1] >= 0) {
            std::array<int, 2> s{to_b[c.segment[0]], to_b[c.segment[1]]};
            std::array<Vec3, 2> p{c.polyline.front(), c.polyline.back()};
            if (s[0] > s[1]) {
                std::swap(s[0], s[1]);
                std::swap(p[0], p[1]);
            }
            f.family = s;
            const auto line0 = positions(mb, b.segments[s[0]]);
            f.position = arclength_of(line0, p[0]);
            if (s[0] == s[1])
                f.position = std::min(f.position, arclength_of(line0, p[1]));
        } else {
            Vec3 c0{};
            for (const Vec3& p : c.polyline)
                c0 = c0 + p;
            f.position = norm(c0);
        }
        out.push_back(f);
    }
    return out;
}

// Definition 1's distance: the largest distance from a dual vertex of either chord to the
// other chord.
// Each polyline is walked vertex by vertex (PolylineDistance::farthest()). Stops once the gap
// reaches `stop`: then it returns a value >= stop, else the exact gap.
double chord_gap(const std::vector<Vec3>& ci, const PolylineDistance& di,
                 const std::vector<Vec3>& cj, const PolylineDistance& dj, double stop) {
    if (ci.empty() || cj.empty())
        return 0;
    const double g = di.farthest(cj, 0, stop);
    return g >= stop ? g : dj.farthest(ci, g, stop);
}

// One step of a family's alignment: a pair, or a chord of one side alone (-1 on the other).
struct Aligned {
    int a = -1, b = -1;
    double pos_a = 0, pos_b = 0;
};

struct Pairing {
    std::vector<std::pair<int, int>> pairs;
    std::vector<int> un_a, un_b;
    Index strict = 0;
    std::vector<char> is_strict;                 // per pair: within delta (Definition 1)
    std::vector<std::vector<Aligned>> sequences; // per family, in order along it
};

// Strict pairs (delta) and the relaxed, order-preserving alignment (gamma) per family.
// `structured`: both interfaces were mapped (no irregular node) when matching began. A family
// whose alignment then leaves more chords unpaired than the difference of its counts (a graded
// side, whose chords lie farther from their partners than 2 gamma) is aligned again with the
// fewest unpaired: each extra one would cost an extraction and an insertion where node moves do.
// `kept_a` / `kept_b`: the distance trees of a side's chords, if that side keeps them from
// round to round (a side that may not change keeps its interface); built here otherwise.
Pairing pair_chords(const EditableMesh& ma, const InterfaceMesh& a, const EditableMesh& mb,
                    const InterfaceMesh& b, double delta, double gamma, bool structured,
                    const std::vector<PolylineDistance>* kept_a = nullptr,
                    const std::vector<PolylineDistance>* kept_b = nullptr) {
    const auto to_b = segment_map(ma, a, mb, b);
    std::vector<int> identity(b.segments.size());
    for (std::size_t i = 0; i < identity.size(); ++i)
        identity[i] = static_cast<int>(i);
    const auto fa = in_frame(a, to_b, mb, b);
    const auto fb = in_frame(b, identity, mb, b);
    std::vector<PolylineDistance> own_a, own_b;
    auto trees = [](const InterfaceMesh& I, const std::vector<PolylineDistance>* kept,
                    std::vector<PolylineDistance>& own) -> const std::vector<PolylineDistance>& {
        if (kept) {
            if (kept->size() != I.chords.size())
                throw std::logic_error("pair_chords: kept chord trees are not the interface's");
            return *kept;
        }
        own.reserve(I.chords.size());
        for (const auto& c : I.chords)
            own.emplace_back(c.polyline);
        return own;
    };
    const std::vector<PolylineDistance>& da = trees(a, kept_a, own_a);
    const std::vector<PolylineDistance>& db = trees(b, kept_b, own_b);

    std::map<std::array<int, 2>, std::pair<std::vector<FrameChord>, std::vector<FrameChord>>>
        families;
    for (const auto& f : fa)
        families[f.family].first.push_back(f);
    for (const auto& f : fb)
        families[f.family].second.push_back(f);

    auto gap = [&](int i, int j, double stop) {
        return chord_gap(a.chords[i].polyline, da[i], b.chords[j].polyline, db[j], stop);
    };
    // One family's alignment: its pairs (with whether each is strict) and its sequence.
    struct Aligned1 {
        std::vector<std::pair<int, int>> pairs;
        std::vector<char> is_strict;
        std::vector<Aligned> seq;
    };
    auto align = [&](std::vector<FrameChord>& la, std::vector<FrameChord>& lb, bool fewest_skips) {
        Aligned1 r;
        auto by_pos = [](const FrameChord& x, const FrameChord& y) {
            return x.position < y.position;
        };
        std::sort(la.begin(), la.end(), by_pos);
        std::sort(lb.begin(), lb.end(), by_pos);
        const std::size_t m = la.size(), n = lb.size();
        if (m == 0 || n == 0)
            return std::optional<Aligned1>{};
        // Monotone alignment: a gap costs gamma, a match its Definition-1 distance, allowed up
        // to 2 gamma (where it is cheaper than leaving both chords unpaired). With
        // `fewest_skips`, the fewest chords are left unpaired (|m - n|: every chord of the
        // family's smaller side is paired), any match allowed, and of those alignments the one
        // whose matches lie closest in sum is taken.
        std::vector<double> cost((m + 1) * (n + 1), inf);
        std::vector<char> how((m + 1) * (n + 1), 0);         // 1 match, 2 skip a, 3 skip b
        std::vector<double> matched((m + 1) * (n + 1), inf); // the gap of the match into (i, j)
        auto at = [&](std::size_t i, std::size_t j) { return i * (n + 1) + j; };
        cost[at(0, 0)] = 0;
        if (fewest_skips) {
            // Every chord of the smaller side is paired, so only the larger side's chords are
            // left alone, |m - n| of them, and the walk keeps to a band: j - i between 0 and
            // n - m (or i - j between 0 and m - n). Every such alignment leaves as many alone,
            // so leaving one costs nothing here, and of them the one whose pairs lie closest in
            // sum is taken: a pair's gap need only be found exactly where it could win.
            const bool a_smaller = m <= n;
            const std::size_t width = a_smaller ? n - m : m - n;
            for (std::size_t i = 0; i <= m; ++i)
                for (std::size_t j = 0; j <= n; ++j) {
                    const std::size_t off = a_smaller ? j - i : i - j; // (wraps when negative)
                    if ((i == 0 && j == 0) || (a_smaller ? j < i : i < j) || off > width)
                        continue;
                    // Leaving the larger side's chord alone: from (i, j - 1), or (i - 1, j).
                    const double alone = off == 0    ? inf
                                         : a_smaller ? cost[at(i, j - 1)]
                                                     : cost[at(i - 1, j)];
                    double cur = inf;
                    char h = 0;
                    if (i > 0 && j > 0 && cost[at(i - 1, j - 1)] < inf) {
                        const double c = cost[at(i - 1, j - 1)];
                        // (The margin keeps every gap that could tie with leaving one exact.)
                        const double stop = alone < inf ? alone - c + 1e-9 * gamma : inf;
                        if (stop > 0) {
                            const double g = gap(la[i - 1].index, lb[j - 1].index, stop);
                            matched[at(i, j)] = g;
                            if (g < stop) {
                                cur = c + g;
                                h = 1;
                            }
                        }
                    }
                    if (alone < cur) {
                        cur = alone;
                        h = a_smaller ? 3 : 2;
                    }
                    cost[at(i, j)] = cur;
                    how[at(i, j)] = h;
                }
        } else {
            // Each cell takes the first cheapest of: the match from (i-1, j-1), skipping a's
            // chord from (i-1, j), skipping b's from (i, j-1). The skips are priced first, so the
            // match's gap need only be found exactly when it could win: the walk stops as soon as
            // it cannot.
            for (std::size_t i = 0; i <= m; ++i)
                for (std::size_t j = 0; j <= n; ++j) {
                    if (i == 0 && j == 0)
                        continue;
                    const double sa = i > 0 ? cost[at(i - 1, j)] + gamma : inf;
                    const double sb = j > 0 ? cost[at(i, j - 1)] + gamma : inf;
                    double cur = inf;
                    char h = 0;
                    if (i > 0 && j > 0 && cost[at(i - 1, j - 1)] < inf &&
                        std::abs(la[i - 1].position - lb[j - 1].position) < 3 * gamma) {
                        const double c = cost[at(i - 1, j - 1)];
                        // (The margin keeps every gap that could tie with a skip exact.)
                        const double stop =
                            std::min(2 * gamma, std::min(sa, sb) - c + 1e-9 * gamma);
                        if (stop > 0) {
                            const double g = gap(la[i - 1].index, lb[j - 1].index, stop);
                            matched[at(i, j)] = g; // (exact when below stop)
                            if (g < 2 * gamma) {
                                cur = c + g;
                                h = 1;
                            }
                        }
                    }
                    if (sa < cur) {
                        cur = sa;
                        h = 2;
                    }
                    if (sb < cur) {
                        cur = sb;
                        h = 3;
                    }
                    cost[at(i, j)] = cur;
                    how[at(i, j)] = h;
                }
        }
        for (std::size_t i = m, j = n; i > 0 || j > 0;) {
            const char h = how[at(i, j)];
            if (h == 1) {
                --i;
                --j;
                r.pairs.emplace_back(la[i].index, lb[j].index);
                r.is_strict.push_back(matched[at(i + 1, j + 1)] < delta);
                r.seq.push_back({la[i].index, lb[j].index, la[i].position, lb[j].position});
            } else if (h == 2) {
                --i;
                r.seq.push_back({la[i].index, -1, la[i].position, 0});
            } else {
                --j;
                r.seq.push_back({-1, lb[j].index, 0, lb[j].position});
            }
        }
        std::reverse(r.seq.begin(), r.seq.end());
        return std::optional<Aligned1>{std::move(r)};
    };
    // Families are aligned independently (the gaps only read the chords): the later half on a
    // second thread, then all are taken in family order, as one thread would.
    std::vector<std::pair<std::vector<FrameChord>, std::vector<FrameChord>>*> fams;
    for (auto& [key, lists] : families)
        fams.push_back(&lists);
    std::vector<std::optional<Aligned1>> aligned(fams.size());
    const std::size_t half = fams.size() / 2;
    auto align_family = [&](std::size_t f) {
        auto& [la, lb] = *fams[f];
        aligned[f] = align(la, lb, false);
        if (structured && aligned[f] && aligned[f]->pairs.size() < std::min(la.size(), lb.size()))
            aligned[f] = align(la, lb, true);
    };
    auto later = std::async(fams.size() >= 2 ? std::launch::async : std::launch::deferred, [&] {
        for (std::size_t f = half; f < fams.size(); ++f)
            align_family(f);
    });
    for (std::size_t f = 0; f < half; ++f)
        align_family(f);
    later.get();
    Pairing out;
    std::vector<char> used_a(a.chords.size(), 0), used_b(b.chords.size(), 0);
    for (auto& r : aligned) {
        if (!r)
            continue;
        for (std::size_t k = 0; k < r->pairs.size(); ++k) {
            const auto [i, j] = r->pairs[k];
            out.pairs.emplace_back(i, j);
            used_a[i] = used_b[j] = 1;
            out.is_strict.push_back(r->is_strict[k]);
            out.strict += r->is_strict[k];
        }
        out.sequences.push_back(std::move(r->seq));
    }
    for (int i = 0; i < static_cast<int>(a.chords.size()); ++i)
        if (!used_a[i])
            out.un_a.push_back(i);
    for (int j = 0; j < static_cast<int>(b.chords.size()); ++j)
        if (!used_b[j])
            out.un_b.push_back(j);
    return out;
}

// A chord, named by its first edge (the same chord from round to round while its quads stay).
std::uint64_t chord_key(const IChord& c) {
    return edge_key(c.edges.front()[0], c.edges.front()[1]);
}

// Per quad of I, the two chords through it (the same chord twice where it crosses itself).
using ChordsThrough = std::vector<std::array<int, 2>>;
ChordsThrough chords_through(const InterfaceMesh& I) {
    ChordsThrough through(I.quads.size(), {-1, -1});
    for (int c = 0; c < static_cast<int>(I.chords.size()); ++c)
        for (int q : I.chords[static_cast<std::size_t>(c)].quads) {
            auto& t = through[static_cast<std::size_t>(q)];
            (t[0] < 0 ? t[0] : t[1]) = c;
        }
    return through;
}

// The chords that chord ci of I crosses, in walk order (their chord_key()s); nullopt if it
// crosses itself. `through`: chords_through(I).
std::optional<std::vector<std::uint64_t>> crossed_by(const InterfaceMesh& I,
                                                     const ChordsThrough& through, int ci) {
    std::vector<std::uint64_t> out;
    for (int q : I.chords[static_cast<std::size_t>(ci)].quads) {
        const auto& t = through[static_cast<std::size_t>(q)];
        const int other = t[0] == ci ? t[1] : t[0];
        if (other == ci)
            return std::nullopt;
        if (other >= 0)
            out.push_back(chord_key(I.chords[static_cast<std::size_t>(other)]));
    }
    return out;
}

// What a chord inserted into a side must cross there for the two quad meshes to agree: the
// chords of `order`, in order, and no other chord of `held` (the side's paired chords).
struct Crossings {
    std::vector<std::uint64_t> order; // chord_key()s
    std::unordered_set<std::uint64_t> held;
};

// Crossings for chord ci of ix (side xname), inserted into the other side iy: the partners of
// the paired chords it crosses, in order (an unpaired one has no place there yet: its own
// insertion, later, is asked to cross this one). Nullopt if it crosses itself.
std::optional<Crossings> crossings_for(const InterfaceMesh& ix, int ci, char xname,
                                       const InterfaceMesh& iy, const Pairing& P) {
    const auto crossed = crossed_by(ix, chords_through(ix), ci);
    if (!crossed)
        return std::nullopt;
    std::unordered_map<std::uint64_t, int> partner; // chord_key() in ix -> chord of iy
    Crossings out;
    for (const auto& [i, j] : P.pairs) {
        const int mine = xname == 'A' ? i : j, theirs = xname == 'A' ? j : i;
        partner[chord_key(ix.chords[static_cast<std::size_t>(mine)])] = theirs;
        out.held.insert(chord_key(iy.chords[static_cast<std::size_t>(theirs)]));
    }
    for (const std::uint64_t k : *crossed)
        if (const auto it = partner.find(k); it != partner.end())
            out.order.push_back(chord_key(iy.chords[static_cast<std::size_t>(it->second)]));
    return out;
}

// Does chord c of I cross what `want` asks (its copies, by a dice, cross the same)?
bool crosses_as(const InterfaceMesh& I, const ChordsThrough& through, int c,
                const Crossings& want) {
    auto x = crossed_by(I, through, c);
    if (!x)
        return false;
    if (*x == want.order)
        return true;
    std::reverse(x->begin(), x->end());
    return *x == want.order;
}

// Chords paired one to one can still cross differently: two chords of one side that cross twice
// where their partners cross once, or a chord that crosses itself. The quad meshes then differ
// although every chord is paired (each crossing is a quad). The chords of `side` ('A' or 'B')
// whose crossings differ from their partners', the most mismatched first.
std::vector<int> crossing_mismatches(const InterfaceMesh& ia, const InterfaceMesh& ib,
                                     const Pairing& P, char side) {
    // Per pair of chords that cross (the smaller first), how often: ascending by pair. (A sorted
    // list: a face has a crossing in every quad, ten thousand on the benchmark.)
    using Counted = std::vector<std::pair<std::pair<int, int>, int>>;
    auto crossings = [](const InterfaceMesh& I) {
        std::vector<std::pair<int, int>> all;
        for (const auto& t : chords_through(I))
            if (t[0] >= 0 && t[1] >= 0)
                all.emplace_back(std::min(t[0], t[1]), std::max(t[0], t[1]));
        std::sort(all.begin(), all.end());
        Counted n;
        for (const auto& x : all)
            if (!n.empty() && n.back().first == x)
                ++n.back().second;
            else
                n.emplace_back(x, 1);
        return n;
    };
    const InterfaceMesh& mine = side == 'A' ? ia : ib;
    const InterfaceMesh& theirs = side == 'A' ? ib : ia;
    std::vector<int> partner(mine.chords.size(), -1);
    for (const auto& [i, j] : P.pairs)
        partner[static_cast<std::size_t>(side == 'A' ? i : j)] = side == 'A' ? j : i;
    const auto n_mine = crossings(mine), n_theirs = crossings(theirs);
    auto count = [](const Counted& n, int x, int y) {
        const std::pair<int, int> key{std::min(x, y), std::max(x, y)};
        const auto it = std::lower_bound(n.begin(), n.end(), key,
                                         [](const auto& e, const auto& k) { return e.first < k; });
        return it == n.end() || it->first != key ? 0 : it->second;
    };
    std::vector<int> blame(mine.chords.size(), 0);
    for (const auto& [key, k] : n_mine) {
        const int pi = partner[static_cast<std::size_t>(key.first)];
        const int pj = partner[static_cast<std::size_t>(key.second)];
        if (pi < 0 || pj < 0)
            continue;
        const int d = std::abs(k - count(n_theirs, pi, pj));
        blame[static_cast<std::size_t>(key.first)] += d;
        blame[static_cast<std::size_t>(key.second)] += d;
    }
    // Pairs that cross on the other side only.
    std::vector<int> back(theirs.chords.size(), -1);
    for (int c = 0; c < static_cast<int>(partner.size()); ++c)
        if (partner[static_cast<std::size_t>(c)] >= 0)
            back[static_cast<std::size_t>(partner[static_cast<std::size_t>(c)])] = c;
    for (const auto& [key, k] : n_theirs) {
        const int ci = back[static_cast<std::size_t>(key.first)];
        const int cj = back[static_cast<std::size_t>(key.second)];
        if (ci < 0 || cj < 0 || count(n_mine, ci, cj) > 0)
            continue;
        blame[static_cast<std::size_t>(ci)] += k;
        blame[static_cast<std::size_t>(cj)] += k;
    }
    std::vector<int> out;
    for (int c = 0; c < static_cast<int>(blame.size()); ++c)
        if (blame[static_cast<std::size_t>(c)] > 0)
            out.push_back(c);
    std::stable_sort(out.begin(), out.end(), [&](int x, int y) {
        return blame[static_cast<std::size_t>(x)] > blame[static_cast<std::size_t>(y)];
    });
    return out;
}

// ---- operations --------------------------------------------------------------------------

struct Attempt {
    bool done = false;
    std::string kind, detail, refusal;
    bool as_asked = true; // insert_chord(): false if no string crossed as asked (the nearest did)
    std::array<Index, 2> sheet_edge{-1, -1}; // an edge of the new sheet (pillow, dice)
};

bool touches_cut(const Side& s, Index h) {
    for (Index v : s.mesh->hex(h))
        if (s.is_cut(v))
            return true;
    return false;
}

// The sheet through a-b, as far as the region's cut: a sheet that reaches it is not local and
// is not searched further (on the benchmark, most of the chords' sheets run through the block).
// Every hex found is tested, so a sheet that is not `stopped` touches the cut nowhere: it is
// local.
LocalSheet local_sheet(const Side& s, Index a, Index b) {
    return s.mesh->sheet(a, b, [&s](Index h) { return touches_cut(s, h); });
}

OpOptions op_options(const MatchOptions& o) {
    OpOptions op;
    op.smooth = o.smooth;
    op.smooth_iterations = 4;
    return op;
}

// Each operation first without smoothing (the final smoothing of step 6 covers the changed
// layers anyway, and smoothing is most of an operation's cost), then, if that would leave an
// inverted hex, again with its region smoothed, and with `longer`, once more smoothed for that
// many rounds. (An operation whose preconditions fail is not tried twice: the operator checks
// them itself, so no separate check_*() call is needed first.)
template <class F>
EditResult carry(const MatchOptions& o, F&& op, int longer = 0) {
    OpOptions fast;
    fast.smooth = false;
    EditResult r = op(fast);
    if (r || !o.smooth || !r.refusal->inverted)
        return r;
    OpOptions smoothed = op_options(o);
    r = op(smoothed);
    if (r || longer <= smoothed.smooth_iterations || !r.refusal->inverted)
        return r;
    smoothed.smooth_iterations = longer;
    return op(smoothed);
}

// A chord in the way of a string asked to cross as another chord does (its chord_key()): the
// string would cross it out of turn, or would pass over the crossing with it asked for.
struct WayChord {
    std::uint64_t key;
    bool crossed;
};

// edge_string() with crossings asked for: a shortest path over (node, crossings made so far),
// taking the edges of the chords of `want.order` in turn and no other edge of a held chord,
// from any boundary node near P's start to any near its end, on the sides they lie on (the
// nearest to P's end may be one node off the string that crosses as asked). Empty if there is
// none. Then, with `in_the_way`, the chords in the way are found: those of the string that
// breaks these rules the fewest times (crossing a held chord out of turn, passing over a
// crossing asked for), and is the shortest of those.
std::vector<Index> crossing_string(const EditableMesh& m, const InterfaceMesh& I,
                                   const PolylineDistance& dp, double delta,
                                   const std::unordered_map<Index, std::vector<Index>>& adj,
                                   const Crossings& want, Vec3 from, Vec3 to,
                                   std::vector<WayChord>* in_the_way = nullptr) {
    std::unordered_map<std::uint64_t, std::uint64_t> chord_of; // edge -> its chord's key
    for (const IChord& c : I.chords)
        for (const auto& e : c.edges)
            chord_of[edge_key(e[0], e[1])] = chord_key(c);
    const auto& order = want.order;
    const std::uint64_t layers = order.size() + 1;
    using State = std::uint64_t; // node * layers + crossings made
    constexpr State goal = std::numeric_limits<State>::max();
    const double reach = 2 * I.mean_edge;
    // The side each end of P lies on: of the sides of the boundary nodes within reach, the one
    // nearest it. The string starts and ends on those: near a corner the nearest node may lie
    // across it, on the next side, and the chord would end out of order along the boundary.
    auto side_of = [&](Vec3 p) {
        std::set<std::int32_t> near;
        for (const auto& [v, loop] : I.boundary_node)
            if (norm(m.point(v) - p) <= reach)
                for (const std::int32_t s : m.classification().surface_ids)
                    if (s != I.surface && on_surface(m, v, s))
                        near.insert(s);
        std::int32_t side = -1;
        double nearest = inf;
        for (const std::int32_t s : near)
            if (const double d = norm(m.geometry().project_to_surface(s, p) - p); d < nearest) {
                nearest = d;
                side = s;
            }
        return side;
    };
    const std::int32_t side_from = side_of(from), side_to = side_of(to);
    auto on_side = [&](Index v, std::int32_t side) { return side < 0 || on_surface(m, v, side); };
    using Cost = std::pair<int, double>; // rules broken, then length
    std::unordered_map<State, State> prev;
    std::unordered_set<State> starts;
    // The search; with `lax`, breaking a rule costs one more in the first place of Cost.
    auto search = [&](bool lax) {
        prev.clear();
        starts.clear();
        std::unordered_map<State, Cost> dist;
        using Item = std::pair<Cost, State>;
        std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
        auto relax = [&](State from_state, State s, Cost d) {
            auto [it, fresh] = dist.try_emplace(s, d);
            if (fresh || d < it->second) {
                it->second = d;
                prev[s] = from_state;
                queue.push({d, s});
            }
        };
        for (const auto& [v, loop] : I.boundary_node) {
            if (m.entity(v).dim == Dim::vertex || !on_side(v, side_from))
                continue;
            if (const double d = norm(m.point(v) - from); d <= reach) {
                const State s = static_cast<State>(v) * layers;
                dist[s] = {0, d};
                starts.insert(s);
                queue.push({{0, d}, s});
            }
        }
        while (!queue.empty()) {
            const auto [d, s] = queue.top();
            queue.pop();
            if (d > dist[s])
                continue;
            if (s == goal)
                break;
            const Index v = static_cast<Index>(s / layers);
            const std::size_t made = s % layers;
            if (I.is_boundary_node(v) && !starts.count(s)) {
                const double d_end = norm(m.point(v) - to);
                if (made == order.size() && d_end <= reach && on_side(v, side_to) &&
                    m.entity(v).dim != Dim::vertex)
                    relax(s, goal, {d.first, d.second + d_end});
                continue;
            }
            if (lax && made < order.size())
                relax(s, s + 1, {d.first + 1, d.second}); // order[made] passed over
            const auto it = adj.find(v);
            if (it == adj.end())
                continue;
            for (Index w : it->second) {
                std::size_t next = made;
                int broken = 0;
                if (const auto c = chord_of.find(edge_key(v, w)); c != chord_of.end()) {
                    if (made < order.size() && c->second == order[made])
                        next = made + 1;
                    else if (want.held.count(c->second)) {
                        if (!lax)
                            continue;
                        broken = 1;
                    }
                }
                const Vec3 mid = 0.5 * (m.point(v) + m.point(w));
                const double off = dp.distance(mid) / delta;
                relax(
                    s, static_cast<State>(w) * layers + next,
                    {d.first + broken, d.second + norm(m.point(v) - m.point(w)) * (1 + off * off)});
            }
        }
        std::vector<State> path; // start to end, without the goal
        if (!prev.count(goal))
            return path;
        for (State s = prev.at(goal);; s = prev.at(s)) {
            path.push_back(s);
            if (starts.count(s))
                break;
        }
        std::reverse(path.begin(), path.end());
        return path;
    };
    if (const auto path = search(false); !path.empty()) {
        std::vector<Index> nodes;
        for (const State s : path)
            nodes.push_back(static_cast<Index>(s / layers));
        std::vector<Index> sorted = nodes; // (a string through a node twice splits nothing)
        std::sort(sorted.begin(), sorted.end());
        if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
            return {};
        return nodes;
    }
    if (!in_the_way)
        return {};
    const auto path = search(true);
    auto add = [&](std::uint64_t key, bool crossed) {
        for (const WayChord& w : *in_the_way)
            if (w.key == key)
                return;
        in_the_way->push_back({key, crossed});
    };
    for (std::size_t k = 1; k < path.size(); ++k) {
        const Index u = static_cast<Index>(path[k - 1] / layers);
        const Index v = static_cast<Index>(path[k] / layers);
        const std::size_t made = path[k - 1] % layers;
        if (u == v) {
            add(order[made], false);
            continue;
        }
        const auto c = chord_of.find(edge_key(u, v));
        if (c != chord_of.end() && path[k] % layers == made && want.held.count(c->second))
            add(c->second, true);
    }
    return {};
}

// The edge string E on the interface of `side` that approximates polyline P (3.a.v.A):
// a shortest path over interior edges between the boundary nodes nearest P's ends, each edge
// costing length x (1 + (d / delta)^2), d its midpoint's distance to P. With `crossings`, only
// a string whose chord would cross as they ask (else none, and the chords in the way into
// `in_the_way`, if given): the chord a pillow makes along E crosses the chord through each edge
// of E, in E's order.
std::vector<Index> edge_string(const EditableMesh& m, const InterfaceMesh& I,
                               const std::vector<Vec3>& P, double delta,
                               const Crossings* crossings = nullptr,
                               std::vector<WayChord>* in_the_way = nullptr) {
    const PolylineDistance dp(P);
    auto nearest_boundary = [&](Vec3 p, Index avoid) {
        Index best = -1;
        double bd = inf;
        for (const auto& [v, loop] : I.boundary_node) {
            if (v == avoid || m.entity(v).dim == Dim::vertex)
                continue;
            const double d = norm(m.point(v) - p);
            if (d < bd || (d == bd && v < best)) {
                bd = d;
                best = v;
            }
        }
        return best;
    };
    const Index s = nearest_boundary(P.front(), -1);
    const Index t = nearest_boundary(P.back(), s);
    if (s < 0 || t < 0)
        return {};
    std::unordered_map<Index, std::vector<Index>> adj;
    for (const auto& [key, qs] : I.edge_quads) {
        if (qs[1] < 0)
            continue;
        const Index a = static_cast<Index>(key >> 32), b = static_cast<Index>(key & 0xffffffffu);
        adj[a].push_back(b);
        adj[b].push_back(a);
    }
    if (crossings)
        return crossing_string(m, I, dp, delta, adj, *crossings, P.front(), P.back(), in_the_way);
    std::unordered_map<Index, double> dist;
    std::unordered_map<Index, Index> prev;
    using Item = std::pair<double, Index>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    dist[s] = 0;
    queue.push({0, s});
    while (!queue.empty()) {
        const auto [d, v] = queue.top();
        queue.pop();
        if (d > dist[v])
            continue;
        if (v == t)
            break;
        if (v != s && I.is_boundary_node(v))
            continue;
        auto it = adj.find(v);
        if (it == adj.end())
            continue;
        for (Index w : it->second) {
            const Vec3 mid = 0.5 * (m.point(v) + m.point(w));
            const double off = dp.distance(mid) / delta;
            const double nd = d + norm(m.point(v) - m.point(w)) * (1 + off * off);
            auto [jt, fresh] = dist.try_emplace(w, nd);
            if (fresh || nd < jt->second) {
                jt->second = nd;
                prev[w] = v;
                queue.push({nd, w});
            }
        }
    }
    if (!prev.count(t))
        return {};
    std::vector<Index> path{t};
    while (path.back() != s)
        path.push_back(prev.at(path.back()));
    std::reverse(path.begin(), path.end());
    return path;
}

// The quads on each side of the edge string (flood fill not crossing it).
std::vector<std::vector<int>> split_by(const InterfaceMesh& I, const std::vector<Index>& E) {
    std::unordered_set<std::uint64_t> cut;
    for (std::size_t i = 1; i < E.size(); ++i)
        cut.insert(edge_key(E[i - 1], E[i]));
    const int n = static_cast<int>(I.quads.size());
    std::vector<int> part(n, -1);
    std::vector<std::vector<int>> parts;
    for (int s = 0; s < n; ++s) {
        if (part[s] >= 0)
            continue;
        parts.emplace_back();
        std::vector<int> stack{s};
        part[s] = static_cast<int>(parts.size()) - 1;
        while (!stack.empty()) {
            const int q = stack.back();
            stack.pop_back();
            parts.back().push_back(q);
            for (int k = 0; k < 4; ++k) {
                const Index a = I.quads[q][k], b = I.quads[q][(k + 1) % 4];
                const std::uint64_t key = edge_key(a, b);
                if (cut.count(key))
                    continue;
                const auto& qs = I.edge_quads.at(key);
                const int o = qs[0] == q ? qs[1] : qs[0];
                if (o >= 0 && part[o] < 0) {
                    part[o] = part[s];
                    stack.push_back(o);
                }
            }
        }
    }
    return parts;
}

// One step down a column of hexes: from hex h, entered through its face f, to the hex across
// the opposite face, and the face it is entered through. False at the boundary (h and f kept).
bool next_in_column(const EditableMesh& m, Index& h, int& f) {
    const Quad back = m.face_nodes(h, hex::opposite_face(f));
    for (Index o : m.hexes_of_face(back))
        if (o != h) {
            f = m.local_face(o, back);
            h = o;
            return true;
        }
    return false;
}

// The hexes `depth` layers behind a set of interface quads: the first `depth` hexes of the
// column through each quad.
std::vector<Index> behind(const EditableMesh& m, const InterfaceMesh& I,
                          const std::vector<int>& quads, int depth) {
    std::unordered_set<Index> set;
    for (int qi : quads) {
        Index h = I.hexes[qi];
        int f = m.local_face(h, I.quads[qi]);
        for (int d = 0; d < depth && h >= 0 && f >= 0; ++d) {
            set.insert(h);
            if (!next_in_column(m, h, f))
                break;
        }
    }
    std::vector<Index> out(set.begin(), set.end());
    std::sort(out.begin(), out.end());
    return out;
}

// Section 5.1, Figure 15: where chords of one side are unpaired next to a pair, dice the other
// side's chord of that pair, so that one chord becomes as many as the unpaired run needs.
// Returns (chord of the receiving side, copies), receiving side = 'A' or 'B'.
// Only chords within `reach` of the pair's chord (along the family) count; at most 4 copies.
struct DicePlan {
    int family = -1, step = -1; // where the chord is in P.sequences
    int chord = -1, copies = 2;
};

std::vector<DicePlan> dice_plans(const Pairing& P, char receiver, double reach) {
    std::map<int, int> extra;
    std::map<int, std::pair<int, int>> where;
    for (int fam = 0; fam < static_cast<int>(P.sequences.size()); ++fam) {
        const auto& seq = P.sequences[fam];
        const int n = static_cast<int>(seq.size());
        auto own = [&](const Aligned& e) { return receiver == 'A' ? e.a : e.b; };
        auto other = [&](const Aligned& e) { return receiver == 'A' ? e.b : e.a; };
        auto other_pos = [&](const Aligned& e) { return receiver == 'A' ? e.pos_b : e.pos_a; };
        for (int i = 0; i < n; ++i) {
            if (own(seq[i]) >= 0 || other(seq[i]) < 0)
                continue; // not an unpaired chord of the giving side
            int l = i - 1, r = i + 1;
            while (l >= 0 && !(own(seq[l]) >= 0 && other(seq[l]) >= 0))
                --l;
            while (r < n && !(own(seq[r]) >= 0 && other(seq[r]) >= 0))
                ++r;
            const double p = other_pos(seq[i]);
            int pick = -1;
            if (l >= 0 && r < n)
                pick = p - other_pos(seq[l]) <= other_pos(seq[r]) - p ? l : r;
            else if (l >= 0)
                pick = l;
            else if (r < n)
                pick = r;
            if (pick >= 0 && std::abs(p - other_pos(seq[pick])) <= reach) {
                ++extra[own(seq[pick])];
                where[own(seq[pick])] = {fam, pick};
            }
        }
    }
    std::vector<DicePlan> plans;
    for (const auto& [chord, k] : extra)
        plans.push_back({where[chord].first, where[chord].second, chord, std::min(k, 3) + 1});
    std::stable_sort(plans.begin(), plans.end(),
                     [](const auto& x, const auto& y) { return x.copies > y.copies; });
    return plans;
}

// Where the sheets to dice leave the region, two extra chords come from one pillow instead:
// the hexes `depth` layers behind a strip of the receiving side's chords, from one chord that
// needs a neighbour to the next, get a new sheet whose chords run along both sides of the
// strip (a local stand-in for dicing, paper Section 2.1).
// The strip with its holes filled: quads of the interface that the strip encloses, reached
// from no boundary edge without crossing it. (On a paved interface the open chords of a strip
// can wind around a quad; a pillow of the strip would then leave a closed chord around that
// hole besides the two it is made for.)
// The interface's quads adjacent through edges (row[q] .. row[q + 1] in col), and those with an
// edge on its boundary: built once for every strip of a round.
struct QuadAdjacency {
    std::vector<std::size_t> row;
    std::vector<int> col, on_boundary;

    explicit QuadAdjacency(const InterfaceMesh& I) : row(I.quads.size() + 1, 0) {
        for (const auto& [key, qs] : I.edge_quads)
            if (qs[1] >= 0) {
                ++row[static_cast<std::size_t>(qs[0]) + 1];
                ++row[static_cast<std::size_t>(qs[1]) + 1];
            } else {
                on_boundary.push_back(qs[0]);
            }
        for (std::size_t q = 0; q < I.quads.size(); ++q)
            row[q + 1] += row[q];
        col.resize(row.back());
        std::vector<std::size_t> at(row.begin(), row.end() - 1);
        for (const auto& [key, qs] : I.edge_quads)
            if (qs[1] >= 0) {
                col[at[static_cast<std::size_t>(qs[0])]++] = qs[1];
                col[at[static_cast<std::size_t>(qs[1])]++] = qs[0];
            }
    }
};

std::vector<int> without_holes(const QuadAdjacency& adj, std::vector<int> strip) {
    const std::size_t n = adj.row.size() - 1;
    // 1: in the strip, 2: reached from the boundary without crossing it.
    std::vector<char> mark(n, 0);
    for (int q : strip)
        mark[q] = 1;
    std::vector<int> stack;
    for (int q : adj.on_boundary)
        if (!mark[q]) {
            mark[q] = 2;
            stack.push_back(q);
        }
    while (!stack.empty()) {
        const auto q = static_cast<std::size_t>(stack.back());
        stack.pop_back();
        for (std::size_t k = adj.row[q]; k < adj.row[q + 1]; ++k)
            if (const int r = adj.col[k]; !mark[r]) {
                mark[r] = 2;
                stack.push_back(r);
            }
    }
    for (std::size_t q = 0; q < n; ++q)
        if (!mark[q])
            strip.push_back(static_cast<int>(q));
    std::sort(strip.begin(), strip.end());
    return strip;
}

std::vector<std::vector<int>> strip_plans(const Pairing& P, const InterfaceMesh& I,
                                          const std::vector<DicePlan>& plans, char receiver) {
    std::map<int, std::vector<int>> needs; // family -> steps, one per extra chord
    for (const DicePlan& d : plans)
        for (int k = 1; k < d.copies; ++k)
            needs[d.family].push_back(d.step);
    std::vector<std::vector<int>> strips;
    std::optional<QuadAdjacency> adj; // (only when a strip of open chords needs it)
    for (auto& [fam, steps] : needs) {
        std::sort(steps.begin(), steps.end());
        const auto& seq = P.sequences[fam];
        const int n = static_cast<int>(seq.size());
        auto strip = [&](int from, int to) {
            std::vector<int> quads;
            bool rings = false;
            for (int st = from; st <= to; ++st) {
                const int c = receiver == 'A' ? seq[st].a : seq[st].b;
                if (c >= 0) {
                    quads.insert(quads.end(), I.chords[c].quads.begin(), I.chords[c].quads.end());
                    rings = rings || I.chords[c].closed;
                }
            }
            std::sort(quads.begin(), quads.end());
            quads.erase(std::unique(quads.begin(), quads.end()), quads.end());
            // (A strip of closed chords is a ring around what it encloses: that stays out.)
            if (!rings && !adj)
                adj.emplace(I);
            strips.push_back(rings ? std::move(quads) : without_holes(*adj, std::move(quads)));
        };
        // Needs pair up along the family, each pair sharing a strip; with an odd number, the
        // one nearest an end of the family gets a strip out to it, where the boundary takes no
        // chord.
        std::size_t i = 0, last = steps.size();
        if (steps.size() % 2 == 1) {
            if (steps.front() + 1 <= n - steps.back()) {
                strip(0, steps.front());
                i = 1;
            } else {
                strip(steps.back(), n - 1);
                last = steps.size() - 1;
            }
        }
        for (; i + 1 < last; i += 2)
            strip(steps[i], steps[i + 1]);
    }
    return strips;
}

const std::string not_local = "its sheet reaches beyond the region";
// A sheet diced again and again within the region (its copies pairing with nothing, as on a
// paved face) is cut to a third or a half each time: on 0.9 x 25 (bench/paved.sh) its edges were
// 1e-15 long, nodes on top of each other, after 40 dices. A dice that would make the sheet's
// edges shorter than this fraction of the interface's mean edge is refused there, and the
// attempt (with the automatic operation limit) is going round in circles: it stops, as at the
// limit. On a side changed through it is not refused: such thin copies are taken out again by
// the extractions that follow (the bundled paved pair matches so at 0.955, and at 0.868 with
// the floor).
constexpr double min_diced_edge = 0.001;
const std::string too_thin = "its copies would be thinner than 0.001 of the interface's mean edge";

// The quads off a chord (its quads `chord`) that are alone at one of its inner nodes (not on
// the interface's boundary loops): each with the corner that node is in it.
std::vector<std::pair<int, int>> lone_quads(const InterfaceMesh& I, const std::vector<int>& chord) {
    std::unordered_set<Index> on_chord;
    for (int qi : chord)
        for (Index v : I.quads[static_cast<std::size_t>(qi)])
            if (!I.is_boundary_node(v))
                on_chord.insert(v);
    std::unordered_set<int> in_chord(chord.begin(), chord.end());
    std::unordered_map<Index, std::vector<std::pair<int, int>>> off; // node -> (quad, corner)
    for (int qi = 0; qi < static_cast<int>(I.quads.size()); ++qi) {
        if (in_chord.count(qi))
            continue;
        const Quad& q = I.quads[static_cast<std::size_t>(qi)];
        for (int k = 0; k < 4; ++k)
            if (on_chord.count(q[k]))
                off[q[k]].push_back({qi, k});
    }
    std::vector<std::pair<int, int>> lone;
    for (const auto& at_node : off)
        if (at_node.second.size() == 1)
            lone.push_back(at_node.second.front());
    std::sort(lone.begin(), lone.end());
    return lone;
}

// The chord of I that crosses edge e, or nullptr.
const IChord* chord_through(const InterfaceMesh& I, const std::array<Index, 2>& e) {
    const std::uint64_t key = edge_key(e[0], e[1]);
    for (const IChord& c : I.chords)
        for (const auto& x : c.edges)
            if (edge_key(x[0], x[1]) == key)
                return &c;
    return nullptr;
}

// The mean of a hex's corners, to say in a message where the hex is.
Vec3 hex_centre(const EditableMesh& m, Index h) {
    Vec3 c{};
    for (Index v : m.hex(h))
        c = c + 0.125 * m.point(v);
    return c;
}

// An operator's refusal as matching reports it: the reason, and where its first element is,
// since the ids it names are of the region matching cut out of the side, not of the input.
// (Elements are hexes, nodes or quads: the reason says which, "hex 12" or "node 7".)
std::string located(const EditableMesh& m, const Refusal& r) {
    if (r.elements.empty())
        return r.reason;
    const Index id = r.elements.front();
    const std::string n = std::to_string(id);
    auto names = [&](const std::string& word) {
        for (auto at = r.reason.find(word + n); at != std::string::npos;
             at = r.reason.find(word + n, at + 1)) {
            const std::size_t after = at + word.size() + n.size();
            if ((at == 0 || r.reason[at - 1] == ' ') &&
                (after == r.reason.size() ||
                 !std::isdigit(static_cast<unsigned char>(r.reason[after]))))
                return true;
        }
        return false;
    };
    Vec3 c{};
    std::string what;
    if ((names("hex ") || names("hexes ")) && id >= 0 && id < m.num_hex_slots()) {
        c = hex_centre(m, id);
        what = "hex ";
    } else if ((names("node ") || names("nodes ")) && id >= 0 && id < m.num_nodes()) {
        c = m.point(id);
        what = "node ";
    } else {
        return r.reason;
    }
    return r.reason + " (" + what + n + " lies at " + fmt(c) +
           "; these ids are of the region matching cut out, not of the input)";
}

// Whether an operation since interface I was built has taken chord c's first edge away (a dice
// split it, an extraction collapsed it): c's sheet went with that operation's, and c waits for
// the next round, whose interface is built anew.
bool first_edge_gone(const EditableMesh& m, const IChord& c) {
    const auto e = c.edges.front();
    return m.hexes_of_edge(e[0], e[1]).empty();
}

// Dice the sheet of chord ci of `side` into k, if the sheet stays within the region.
Attempt dice_chord(Side& side, const InterfaceMesh& I, int ci, int k, const MatchOptions& o) {
    Attempt at;
    EditableMesh& m = *side.mesh;
    const auto e = I.chords[ci].edges.front();
    const LocalSheet sheet = local_sheet(side, e[0], e[1]);
    if (sheet.stopped) {
        at.refusal = not_local;
        return at;
    }
    if (auto r = ops::check_dice(m, e[0], e[1], k)) {
        at.refusal = located(m, *r);
        return at;
    }
    double shortest = std::numeric_limits<double>::infinity();
    for (const auto& x : I.chords[ci].edges)
        shortest = std::min(shortest, norm(m.point(x[1]) - m.point(x[0])));
    if (!side.changed_through() && shortest / k < min_diced_edge * I.mean_edge) {
        at.refusal = too_thin;
        return at;
    }
    const Index before = m.num_live_hexes();
    auto r = carry(o, [&](const OpOptions& x) { return ops::dice_sheet(m, e[0], e[1], k, x); });
    if (!r) {
        at.refusal = located(m, *r.refusal);
        return at;
    }
    at.done = true;
    at.kind = "dice";
    at.sheet_edge = r.sheet_edge;
    at.detail = "sheet of " + std::to_string(sheet.hexes.size()) + " hexes into " +
                std::to_string(k) + " (+" + std::to_string(m.num_live_hexes() - before) + ")";
    return at;
}

// Insert the chord with polyline P (of the other side) into `side` (3.a.v).
// `crossings`: what the new chord must cross (crossings_for()), or null. When no edge string
// crosses so, the nearest one is taken, and the side's chords in the way go into `in_the_way`
// (ChordInTheWay::chord: their index before the insertion).
// `whole` (a side changed through, taking the other face whole): a pillow goes through all
// `o.depth` layers or not at all (a shallower one leaves a sheet that turns under the chord,
// and the extractions of the side's own chords, which go through, meet it there in doublets),
// and one refused for an inverted hex is tried once more, smoothed twice as long.
Attempt insert_chord(Side& side, const std::vector<Vec3>& P0, const MatchOptions& o, double delta,
                     double gamma, const Crossings* crossings = nullptr,
                     std::vector<ChordInTheWay>* in_the_way = nullptr, bool whole = false) {
    Attempt at;
    EditableMesh& m = *side.mesh;
    const InterfaceMesh I = build_interface(m, side.surface);
    std::vector<Vec3> P;
    for (const Vec3& p : P0)
        P.push_back(m.geometry().project_to_surface(side.surface, p));
    std::vector<WayChord> way;
    auto E = crossings ? edge_string(m, I, P, delta, crossings, in_the_way ? &way : nullptr)
                       : std::vector<Index>{};
    if (E.size() < 2) {
        for (const WayChord& w : way)
            for (int c = 0; c < static_cast<int>(I.chords.size()); ++c)
                if (chord_key(I.chords[static_cast<std::size_t>(c)]) == w.key)
                    in_the_way->push_back(
                        {c, I.chords[static_cast<std::size_t>(c)].polyline, w.crossed});
        at.as_asked = crossings == nullptr;
        crossings = nullptr;
        E = edge_string(m, I, P, delta);
    }
    if (E.size() < 2) {
        at.refusal = "no edge string on the surface approximates it";
        return at;
    }
    const auto EP = positions(m, E);
    const PolylineDistance de(EP);
    // B: dice when an existing chord lies within gamma of E and its sheet stays in the region.
    int best = -1;
    double best_gap = gamma;
    const ChordsThrough through = crossings ? chords_through(I) : ChordsThrough{};
    for (int c = 0; c < static_cast<int>(I.chords.size()); ++c) {
        if (crossings && !crosses_as(I, through, c, *crossings))
            continue;
        const PolylineDistance dc(I.chords[c].polyline);
        const double g = chord_gap(I.chords[c].polyline, dc, EP, de, best_gap);
        if (g < best_gap) {
            best_gap = g;
            best = c;
        }
    }
    if (best >= 0) {
        Attempt diced = dice_chord(side, I, best, 2, o);
        if (diced.done)
            return diced;
        if (diced.refusal != not_local)
            at.refusal = "dice: " + diced.refusal;
    }
    // C: pillow the hexes behind the smaller side of E.
    auto parts = split_by(I, E);
    if (parts.size() < 2) {
        at.refusal = "the edge string does not split the surface in two";
        return at;
    }
    std::sort(parts.begin(), parts.end(),
              [](const auto& x, const auto& y) { return x.size() < y.size(); });
    const int longer = whole ? 2 * op_options(o).smooth_iterations : 0;
    for (int d = o.depth; d >= (whole ? o.depth : 1); --d)
        for (std::size_t p = 0; p < parts.size(); ++p) {
            const auto shrink = behind(m, I, parts[p], d);
            bool local = true;
            for (Index h : shrink)
                for (Index v : m.hex(h))
                    local = local && !side.is_cut(v);
            if (!local)
                continue;
            // (The pillow refuses what check_pillow() would, with the same reason, before it
            // changes anything: planned once, not twice.)
            const Index before = m.num_live_hexes();
            auto r = carry(
                o, [&](const OpOptions& x) { return ops::pillow(m, shrink, x); }, longer);
            if (!r) {
                at.refusal = "pillow: " + located(m, *r.refusal);
                continue;
            }
            at.done = true;
            at.kind = "pillow";
            at.sheet_edge = r.sheet_edge;
            at.detail = "shrink set of " + std::to_string(shrink.size()) + " hexes, depth " +
                        std::to_string(d) + " (+" + std::to_string(m.num_live_hexes() - before) +
                        ")";
            return at;
        }
    if (at.refusal.empty())
        at.refusal = "no shrink set behind the edge string stays within the region";
    return at;
}

// The node of hex h joined by an edge to corner v of its face f, on the other side of h.
Index across(const EditableMesh& m, Index h, int f, Index v) {
    const int c = m.local_corner(h, v);
    const auto& face = hex::faces[f];
    auto in_face = [&](int k) { return std::find(face.begin(), face.end(), k) != face.end(); };
    for (const auto& e : hex::edges) {
        if (e[0] == c && !in_face(e[1]))
            return m.hex(h)[e[1]];
        if (e[1] == c && !in_face(e[0]))
            return m.hex(h)[e[0]];
    }
    return -1;
}

Index other_hex(const EditableMesh& m, Index h, const Quad& q) {
    for (Index o : m.hexes_of_face(q))
        if (o != h)
            return o;
    return -1;
}

// The side surfaces (boundary surfaces other than the interface) that chord c runs along: those
// of the boundary edges of its quads that it does not cross. Empty when there is none, or when
// it also ends on one of them (a layer sheet along that side would join the chord's sheet above
// it to the part below, through the side).
std::vector<std::int32_t> sides_along(const Side& side, const InterfaceMesh& I, const IChord& c) {
    const EditableMesh& m = *side.mesh;
    auto surface_of = [&](Index u, Index w) {
        for (const std::int32_t s : m.classification().surface_ids)
            if (s != side.surface && s != side.cut_surface && on_surface(m, u, s) &&
                on_surface(m, w, s))
                return s;
        return std::int32_t{-1};
    };
    std::unordered_set<std::uint64_t> crossed;
    for (const auto& x : c.edges)
        crossed.insert(edge_key(x[0], x[1]));
    std::vector<std::int32_t> along, ends;
    for (const auto& x : {c.edges.front(), c.edges.back()})
        if (const std::int32_t s = surface_of(x[0], x[1]); s >= 0)
            ends.push_back(s);
    for (int qi : c.quads) {
        const Quad& q = I.quads[static_cast<std::size_t>(qi)];
        for (int k = 0; k < 4; ++k) {
            const Index u = q[k], w = q[(k + 1) % 4];
            if (crossed.count(edge_key(u, w)) || !I.is_boundary_edge(u, w))
                continue;
            if (const std::int32_t s = surface_of(u, w); s >= 0)
                along.push_back(s);
        }
    }
    std::sort(along.begin(), along.end());
    along.erase(std::unique(along.begin(), along.end()), along.end());
    for (const std::int32_t s : ends)
        if (std::binary_search(along.begin(), along.end(), s))
            return {};
    return along;
}

// A fresh layer sheet L on the floor of the part that matching changes: a pillow of every hex
// above the original hexes of layer depth + 1 (the first `depth` layers and whatever the
// operations have put there). It touches no interface quad, so it changes no chord; it is the
// local sheet that Figure 17 redirects a global sheet into. Both its halves are local, which
// an older, partly used layer sheet no longer guarantees: one half of it joins the lower part
// of the sheet it helped to extract.
//
// `along` (sides_along() of a chord whose sheet S runs along sides of the block): instead, the
// changed layers below the first (those hexes but the ones that touch the interface) are
// pillowed with those sides, so L runs under the first layer, down along the sides and under
// the changed layers. Where S runs along a side, its hexes below the first layer then no longer
// touch it, and the collapse where S crosses L's top leaves no hex flat against the side (as the
// plain L, below the changed layers, does in the hexes of S under it). L ends on the sides the
// chord ends on, so S crosses its top and its bottom in two separate columns.
Attempt add_layer(Side& side, const MatchOptions& o, const std::vector<std::int32_t>& along = {}) {
    Attempt at;
    EditableMesh& m = *side.mesh;
    std::vector<Index> slab;
    const Index original = static_cast<Index>(side.hex_layer.size());
    for (Index h = 0; h < m.num_hex_slots(); ++h) {
        if (!m.alive(h) || (h < original && side.hex_layer[h] > o.depth))
            continue;
        bool top = false;
        for (Index v : m.hex(h)) {
            if (side.is_cut(v)) {
                at.refusal = "the region is too thin for a local layer sheet; raise --depth";
                return at;
            }
            top = top || (!along.empty() && on_surface(m, v, side.surface));
        }
        if (!top)
            slab.push_back(h);
    }
    if (slab.empty()) {
        at.refusal = "the region has no layer below the first; raise --depth";
        return at;
    }
    auto r = carry(o, [&](const OpOptions& x) { return ops::pillow_boundary(m, slab, along, x); });
    if (!r) {
        at.refusal = std::string("no ") +
                     (along.empty() ? "local layer sheet" : "layer sheet along the sides") +
                     " could be pillowed below the interface (" + r.refusal->reason + ")";
        return at;
    }
    at.done = true;
    at.kind = "pillow";
    if (along.empty()) {
        at.detail = "layer sheet below the first " + std::to_string(o.depth) +
                    " layers, for a local extraction (" + std::to_string(slab.size()) +
                    " hexes above it)";
        return at;
    }
    std::string names;
    for (const std::int32_t s : along)
        names += (names.empty() ? "" : ", ") + surface_label(s, side.tags.names);
    at.detail = "layer sheet under the first layer and along " + names +
                ", for a local extraction (" + std::to_string(slab.size()) + " hexes inside it)";
    return at;
}

// Of the hexes `around` (some inverted or degenerate), what the lowest-numbered bad one is, for a
// refusal: "a hex at (x, y, z) with two faces on surface 3 ..." when two of its faces lie on one
// boundary surface (flat against one side of the block: no node move can shape it), else "an
// inverted hex at (x, y, z)".
std::string flat_or_inverted(const Side& side, const std::unordered_set<Index>& around) {
    const EditableMesh& m = *side.mesh;
    Index bad = -1;
    for (Index h : around)
        if (m.alive(h) && (bad < 0 || h < bad)) {
            const auto q = m.scaled_jacobian(h);
            if (!q || *q <= 0)
                bad = h;
        }
    if (bad < 0)
        return "an inverted hex";
    const Vec3 c = hex_centre(m, bad);
    for (const std::int32_t s : m.classification().surface_ids) {
        int faces = 0;
        for (int f = 0; f < 6; ++f) {
            bool all = true;
            for (Index v : m.face_nodes(bad, f))
                all = all && on_surface(m, v, s);
            faces += all;
        }
        if (faces >= 2)
            return "a hex at " + fmt(c) + " with " + std::to_string(faces) + " faces on " +
                   (s == side.cut_surface ? std::string("the region's cut")
                                          : surface_label(s, side.tags.names)) +
                   ", which no node move can shape; " +
                   "allowed deeper (--depth), the whole sheet may be extracted instead";
    }
    return "an inverted hex at " + fmt(c);
}

// A hex of the column under a chord's first quad: h, its face f toward the interface, and a, b
// the nodes of f below the chord's first edge (at the top hex, the edge's own).
struct ColumnHex {
    Index h = -1;
    int f = -1;
    Index a = -1, b = -1;
};

// Down the column under the chord's first quad, the top hex first (d = 0), to the first hex for
// which take(x, d) is true (at most 64 down); nullopt if the column ends before.
template <class F>
std::optional<ColumnHex> down_column(const EditableMesh& m, const InterfaceMesh& I, const IChord& c,
                                     F&& take) {
    ColumnHex x{I.hexes[c.quads.front()], -1, c.edges.front()[0], c.edges.front()[1]};
    if (!m.alive(x.h))
        return std::nullopt;
    x.f = m.local_face(x.h, I.quads[c.quads.front()]);
    for (int d = 0; d < 64 && x.h >= 0 && x.f >= 0; ++d) {
        if (take(x, d))
            return x;
        x.a = across(m, x.h, x.f, x.a);
        x.b = across(m, x.h, x.f, x.b);
        const Quad back = m.face_nodes(x.h, hex::opposite_face(x.f));
        const Index next = other_hex(m, x.h, back);
        x.f = next >= 0 ? m.local_face(next, back) : -1;
        x.h = next;
    }
    return std::nullopt;
}

// The face of x.h through x.a, x.b and the nodes across the hex from them: where the chord's
// sheet crosses the layer sheet of x.h, the quad of the column that a collapse there merges.
std::optional<Quad> column_face(const EditableMesh& m, const ColumnHex& x) {
    const Index a2 = across(m, x.h, x.f, x.a), b2 = across(m, x.h, x.f, x.b);
    for (int g = 0; g < 6; ++g) {
        const Quad fq = m.face_nodes(x.h, g);
        int hits = 0;
        for (Index v : fq)
            hits += v == x.a || v == x.b || v == a2 || v == b2;
        if (hits == 4)
            return fq;
    }
    return std::nullopt;
}

// The sheet through the edge of x.h from x.a away from the interface: a layer sheet crossing
// the column, if it is one below the top hex `top` (it has no edge on the interface and does not
// hold `top`); nullopt otherwise.
std::optional<LocalSheet> layer_below(const Side& side, const ColumnHex& x, Index top) {
    const EditableMesh& m = *side.mesh;
    LocalSheet layer = local_sheet(side, x.a, across(m, x.h, x.f, x.a));
    for (const auto& g : layer.edges)
        if (on_surface(m, g[0], side.surface) && on_surface(m, g[1], side.surface))
            return std::nullopt;
    if (std::find(layer.hexes.begin(), layer.hexes.end(), top) != layer.hexes.end())
        return std::nullopt;
    return layer;
}

// The interface nodes on the side of chord c where its first edge's first node lies: those
// reachable from it without crossing the chord.
std::unordered_set<Index> side_of_chord(const InterfaceMesh& I, const IChord& c) {
    // (A flood fill over the quads' edges, those c crosses left out, in flat arrays: on a
    // 140 x 140 face the thinning extracts 80 chords, and a hash map of each node's neighbours,
    // built for every chord, was most of what this cost.)
    std::vector<std::uint64_t> crossed;
    for (const auto& x : c.edges)
        crossed.push_back(edge_key(x[0], x[1]));
    std::sort(crossed.begin(), crossed.end());
    const Index start = c.edges.front()[0];
    if (I.nodes.empty())
        return {start};
    // The quads at each node: those of node v are at[first[v]] .. at[first[v + 1]].
    const auto n = static_cast<std::size_t>(I.nodes.back()) + 1;
    std::vector<std::size_t> first(n + 1, 0);
    for (const Quad& q : I.quads)
        for (Index v : q)
            ++first[static_cast<std::size_t>(v) + 1];
    for (std::size_t k = 1; k < first.size(); ++k)
        first[k] += first[k - 1];
    std::vector<int> at(first.back());
    {
        std::vector<std::size_t> fill(first.begin(), first.end() - 1);
        for (std::size_t qi = 0; qi < I.quads.size(); ++qi)
            for (Index v : I.quads[qi])
                at[fill[static_cast<std::size_t>(v)]++] = static_cast<int>(qi);
    }
    std::vector<char> reached(n, 0);
    std::vector<Index> side_nodes{start}; // (also the queue: those not yet looked around)
    reached[static_cast<std::size_t>(start)] = 1;
    for (std::size_t next = 0; next < side_nodes.size(); ++next) {
        const Index v = side_nodes[next];
        const auto r = static_cast<std::size_t>(v);
        for (std::size_t k = first[r]; k < first[r + 1]; ++k) {
            const Quad& q = I.quads[static_cast<std::size_t>(at[k])];
            const auto i = static_cast<int>(std::find(q.begin(), q.end(), v) - q.begin());
            for (Index w : {q[(i + 1) % 4], q[(i + 3) % 4]})
                if (!reached[static_cast<std::size_t>(w)] &&
                    !std::binary_search(crossed.begin(), crossed.end(), edge_key(v, w))) {
                    reached[static_cast<std::size_t>(w)] = 1;
                    side_nodes.push_back(w);
                }
        }
    }
    return {side_nodes.begin(), side_nodes.end()};
}

// After column collapses and an extraction done without smoothing (`edits`: their
// EditResult::region): if a hex around them is inverted, they are smoothed. Then what is still
// inverted, for a refusal (flat_or_inverted()), or empty if nothing is.
std::string inverted_after(const Side& side, std::initializer_list<const EditResult*> edits,
                           const MatchOptions& o) {
    EditableMesh& m = *side.mesh;
    std::unordered_set<Index> around;
    for (const EditResult* r : edits)
        for (Index v : r->region)
            if (v < m.num_nodes())
                around.insert(m.hexes_of_node(v).begin(), m.hexes_of_node(v).end());
    auto inverted = [&] {
        for (Index hx : around)
            if (m.alive(hx)) {
                const auto qj = m.scaled_jacobian(hx);
                if (!qj || *qj <= 0)
                    return true;
            }
        return false;
    };
    if (inverted() && o.smooth) {
        std::vector<Index> nodes;
        for (Index hx : around)
            for (Index v : m.hex(hx))
                nodes.push_back(v);
        std::sort(nodes.begin(), nodes.end());
        nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
        smooth(m, nodes, {4});
    }
    return inverted() ? flat_or_inverted(side, around) : std::string();
}

// Figure 17 for two chords at once. A chord's sheet S is made local by collapsing the column
// where it crosses a layer sheet L: S above L joins half of L, which the extraction takes away,
// and the other half joins S below L, so that L is used up. Two chords c and p that do not cross
// can share L: the column where c's sheet crosses L is collapsed toward p, then the column where
// p's sheet crosses what that made, toward c. Then c's sheet above L, the strip of L between the
// two chords and p's sheet above L are one local sheet, U-shaped, and its extraction takes both
// chords and only that strip of L. What is left of L on either side, joined to a sheet below it,
// still has a local half toward the chords beyond, for the next pair. The layer sheets tried are
// those crossing c's column below its top hex, nearest first, up to `layers` of them.
// `beside_c`: side_of_chord(I, c).
Attempt extract_pair(Side& side, const InterfaceMesh& I, const IChord& c,
                     const std::unordered_set<Index>& beside_c, const IChord& p,
                     const MatchOptions& o, MatchReport& rep, std::vector<MatchOperation>& log,
                     int layers = 3) {
    Attempt at;
    EditableMesh& m = *side.mesh;
    const auto e = c.edges.front(), ep = p.edges.front();
    const Index top = I.hexes[c.quads.front()];
    const auto beside_p = side_of_chord(I, p);
    // Merging a with b2 joins the sheet above the layer to the layer's part on e[1]'s side,
    // merging b with a2 to the part on e[0]'s side (as in extract_chord()).
    auto collapse_toward = [&](const ColumnHex& x, bool first_side) -> EditResult {
        const auto q = column_face(m, x);
        if (!q) {
            EditResult r;
            r.refusal = Refusal{"no face of the layer sheet lies below the chord", {}, false};
            return r;
        }
        const Index ma = first_side ? x.b : x.a;
        const Index mb = first_side ? across(m, x.h, x.f, x.a) : across(m, x.h, x.f, x.b);
        if (auto refusal = ops::check_collapse(m, *q, ma, mb)) {
            EditResult r;
            r.refusal = *refusal;
            return r;
        }
        OpOptions step;
        step.smooth = false;
        step.refuse_inverted = false;
        return ops::collapse_column(m, *q, ma, mb, step);
    };
    int tried = 0;
    (void)down_column(m, I, c, [&](const ColumnHex& x, int d) {
        if (d == 0 || touches_cut(side, x.h))
            return d > 0; // (the column has left the region: stop)
        if (!layer_below(side, x, top))
            return false;
        const Index before = m.num_live_hexes();
        m.begin_edit();
        auto fail = [&](std::string why) {
            m.rollback();
            if (at.refusal.empty())
                at.refusal = std::move(why);
            return ++tried >= layers;
        };
        const EditResult c1 = collapse_toward(x, beside_c.count(ep[0]) != 0);
        if (!c1)
            return fail("column collapse: " + c1.refusal->reason);
        const LocalSheet half = local_sheet(side, e[0], e[1]);
        if (half.stopped)
            return fail("the layer sheet's part toward the other chord is not local");
        const std::unordered_set<Index> in_half(half.hexes.begin(), half.hexes.end());
        const auto y = down_column(
            m, I, p, [&](const ColumnHex& z, int dz) { return dz > 0 && in_half.count(z.h) != 0; });
        if (!y)
            return fail("the other chord's column does not cross the layer sheet");
        const EditResult c2 = collapse_toward(*y, beside_p.count(e[0]) != 0);
        if (!c2)
            return fail("column collapse under the other chord: " + c2.refusal->reason);
        const LocalSheet u = local_sheet(side, e[0], e[1]);
        const bool has_p = std::any_of(u.edges.begin(), u.edges.end(), [&](const auto& g) {
            return (g[0] == ep[0] && g[1] == ep[1]) || (g[0] == ep[1] && g[1] == ep[0]);
        });
        if (u.stopped || !has_p)
            return fail("the two chords' sheets do not make one local sheet");
        OpOptions step;
        step.smooth = false;
        step.refuse_inverted = false;
        const EditResult ex = ops::extract_sheet(m, e[0], e[1], step);
        if (!ex)
            return fail("extract: " + ex.refusal->reason);
        if (const std::string what = inverted_after(side, {&c1, &c2, &ex}, o); !what.empty())
            return fail("the column collapses and the extraction would leave " + what);
        m.commit();
        rep.operations["column_collapse"] += 2;
        ++rep.paired_extractions;
        const Index mid = before - static_cast<Index>(c1.removed_hexes.size());
        log.push_back({"column_collapse", side.name,
                       "where a chord's sheet crosses a layer sheet, toward a second chord", before,
                       mid});
        log.push_back({"column_collapse", side.name,
                       "where the second chord's sheet crosses it, joining the two", mid,
                       mid - static_cast<Index>(c2.removed_hexes.size())});
        at.done = true;
        at.kind = "extract";
        at.detail = "sheet of " + std::to_string(u.hexes.size()) +
                    " hexes, two chords' joined through a layer sheet";
        return true;
    });
    return at;
}

// How many layer sheets giving up the chords `un` locally takes (Figure 17): those that do not
// cross one another share one, two at a time (extract_pair()), so as many as the groups of
// chords that do not cross, taken greedily in order (on a mapped face, one per family). A group
// that is more than half of its family (the chords crossing none of its first) leaves pairs of
// neighbours with no chord between them, whose U-shaped sheets crowd one another: then one per
// chord, as alone (on 30 x 30 giving up 20 + 20 against 10 x 10, and 24 x 18 giving up 14 + 8,
// the local attempts left chords or matched at 0.010, and only taking the sheets out whole did).
std::size_t layer_sheets_needed(const InterfaceMesh& I, const std::vector<int>& un) {
    struct Group {
        std::unordered_set<int> quads; // of its chords
        std::size_t chords = 0;
        int first = -1;
    };
    std::vector<Group> groups;
    auto crosses = [&](const IChord& c, const std::unordered_set<int>& quads) {
        return std::any_of(c.quads.begin(), c.quads.end(),
                           [&](int q) { return quads.count(q) != 0; });
    };
    for (int i : un) {
        const IChord& c = I.chords[static_cast<std::size_t>(i)];
        auto g = std::find_if(groups.begin(), groups.end(),
                              [&](const Group& x) { return !crosses(c, x.quads); });
        if (g == groups.end()) {
            g = groups.emplace(groups.end());
            g->first = i;
        }
        g->quads.insert(c.quads.begin(), c.quads.end());
        ++g->chords;
    }
    for (const Group& g : groups) {
        const IChord& first = I.chords[static_cast<std::size_t>(g.first)];
        const std::unordered_set<int> own(first.quads.begin(), first.quads.end());
        const auto family = static_cast<std::size_t>(
            std::count_if(I.chords.begin(), I.chords.end(),
                          [&](const IChord& c) { return !crosses(c, own) || &c == &first; }));
        if (2 * g.chords > family)
            return un.size();
    }
    return groups.size();
}

// Extract the chord's sheet from `side` (rules 3.a.i-ii). A sheet S that leaves the region is
// first made local (paper Figure 17): a fresh layer sheet L goes in below the changed layers,
// the column where S crosses L is collapsed, which joins S's part above L to L's half on the
// chord's smaller side, and that local sheet is extracted.
Attempt extract_chord(Side& side, const InterfaceMesh& I, const IChord& c, const MatchOptions& o,
                      MatchReport& rep, std::vector<MatchOperation>& log,
                      const std::vector<const IChord*>& partners = {}) {
    Attempt at;
    EditableMesh& m = *side.mesh;
    const auto e = c.edges.front();
    auto extract = [&](const LocalSheet& sheet) {
        // (extract_sheet refuses what check_extract would, with the same reason, before it
        // changes anything: the sheet is planned once.)
        auto r = carry(o, [&](const OpOptions& x) { return ops::extract_sheet(m, e[0], e[1], x); });
        if (!r) {
            at.refusal = "extract: " + located(m, *r.refusal);
            return at;
        }
        at.done = true;
        at.kind = "extract";
        at.detail = "sheet of " + std::to_string(sheet.hexes.size()) + " hexes";
        return at;
    };
    const LocalSheet sheet = local_sheet(side, e[0], e[1]);
    if (!sheet.stopped)
        return extract(sheet);
    if (c.closed) {
        at.refusal = "its sheet leaves the region and the chord is closed";
        return at;
    }
    // The interface nodes on e[0]'s side of the chord (side_of_chord()), found when first needed.
    std::optional<std::unordered_set<Index>> side0;
    auto beside = [&]() -> const std::unordered_set<Index>& {
        if (!side0)
            side0 = side_of_chord(I, c);
        return *side0;
    };
    // With another chord to extract whose sheet leaves the region too, both through one layer
    // sheet (extract_pair()): the nearest two that do not cross this one, by their mean distance.
    {
        std::vector<std::pair<double, const IChord*>> near;
        std::unordered_set<int> own(c.quads.begin(), c.quads.end());
        const PolylineDistance dc(c.polyline);
        for (const IChord* p : partners) {
            if (p == &c || p->closed || std::any_of(p->quads.begin(), p->quads.end(), [&](int q) {
                    return own.count(q) != 0;
                }))
                continue;
            double sum = 0;
            for (const Vec3& x : p->polyline)
                sum += dc.distance(x);
            near.emplace_back(sum / static_cast<double>(p->polyline.size()), p);
        }
        std::sort(near.begin(), near.end(),
                  [](const auto& x, const auto& y) { return x.first < y.first; });
        int tried = 0;
        for (std::size_t k = 0; k < near.size() && tried < 2; ++k) {
            const IChord& p = *near[k].second;
            if (!local_sheet(side, p.edges.front()[0], p.edges.front()[1]).stopped)
                continue; // (its sheet goes whole, alone)
            ++tried;
            if (Attempt x = extract_pair(side, I, c, beside(), p, o, rep, log); x.done)
                return x;
        }
    }
    // Down the column of the chord's first quad to the first local sheet crossing it there
    // (a layer parallel to the interface, such as a sweep layer), below the top hex.
    const Index top = I.hexes[c.quads.front()];
    // (With `newer_than` >= 0, only a layer sheet at a hex made after that slot counts.)
    auto down_to_layer = [&](Index& h, int& f, Index& a, Index& b, Index newer_than = -1) {
        const auto x = down_column(m, I, c, [&](const ColumnHex& y, int d) {
            if (d == 0)
                return false;
            const auto layer = layer_below(side, y, top);
            return layer && y.h > newer_than && !layer->stopped;
        });
        if (x) {
            h = x->h;
            f = x->f;
            a = x->a;
            b = x->b;
        }
        return x.has_value();
    };
    auto log_op = [&](const Attempt& x, Index before) {
        ++rep.operations[x.kind];
        log.push_back({x.kind, side.name, x.detail, before, m.num_live_hexes()});
    };
    Index h = -1, a = -1, b = -1;
    int f = -1;
    bool found_layer = down_to_layer(h, f, a, b);
    if (!found_layer) {
        // None (the region has no layer structure, or it is used up): pillow one.
        const Index before = m.num_live_hexes();
        Attempt layer = add_layer(side, o);
        if (!layer.done) {
            at.refusal = "its sheet leaves the region, and " + layer.refusal;
            return at;
        }
        log_op(layer, before);
        found_layer = down_to_layer(h, f, a, b);
    } else if (side.layers_wanted > 1) {
        // Each local extraction uses up a layer sheet (half of it goes with the extracted
        // sheet, the other half joins the global rest of it), so the first one found is diced
        // into as many thin layers as extractions are expected.
        const Index a2 = across(m, h, f, a);
        const int k = std::min(side.layers_wanted, 64);
        side.layers_wanted = 0;
        Attempt x;
        if (!ops::check_dice(m, a, a2, k)) {
            const Index before = m.num_live_hexes();
            auto r =
                carry(o, [&](const OpOptions& opt) { return ops::dice_sheet(m, a, a2, k, opt); });
            if (r) {
                x.kind = "dice";
                x.detail = "a layer sheet into " + std::to_string(k) + ", for local extractions";
                log_op(x, before);
            }
        }
        found_layer = down_to_layer(h, f, a, b);
    }
    if (!found_layer) {
        at.refusal = "the column below it crosses no local layer sheet";
        return at;
    }
    // The chord's smaller side: e[0]'s, if it has at most half of the interface nodes.
    const bool e0_small = 2 * beside().size() <= I.nodes.size();
    // Through the layer sheet crossing the column at hex h (face f, nodes a and b below e):
    auto through_layer = [&] {
        const Index a2 = across(m, h, f, a), b2 = across(m, h, f, b);
        const auto face = column_face(m, ColumnHex{h, f, a, b});
        if (!face) {
            Attempt r;
            r.refusal = "no face of the layer sheet lies below the chord's end";
            return r;
        }
        const Quad q = *face;
        // Merging a with b2 joins S above L to L's half on e[1]'s side (edge a-b becomes b2-b);
        // merging b with a2, to the half on e[0]'s side. Give up the half on the smaller side, so
        // most of L stays for the next extraction.
        auto redirect = [&](Index ma, Index mb) {
            Attempt r;
            if (auto refusal = ops::check_collapse(m, q, ma, mb)) {
                r.refusal = "column collapse: " + located(m, *refusal);
                return r;
            }
            // The collapse shears the hexes around the column; the extraction right after it takes
            // them away again. So the two are one edit, checked (and rolled back) as a whole.
            const Index before = m.num_live_hexes();
            m.begin_edit();
            OpOptions step;
            step.smooth = false;
            step.refuse_inverted = false;
            auto col = ops::collapse_column(m, q, ma, mb, step);
            if (!col) {
                m.rollback();
                r.refusal = "column collapse: " + col.refusal->reason;
                return r;
            }
            const LocalSheet local = local_sheet(side, e[0], e[1]);
            if (local.stopped) {
                m.rollback();
                r.refusal = "its sheet still leaves the region after the column collapse";
                return r;
            }
            auto ex = ops::extract_sheet(m, e[0], e[1], step);
            if (!ex) {
                m.rollback();
                r.refusal = "extract: " + ex.refusal->reason;
                return r;
            }
            r.done = true;
            r.kind = "extract";
            r.detail = "sheet of " + std::to_string(local.hexes.size()) + " hexes, made local";
            // Anything inverted around the column and the extracted sheet?
            if (const std::string what = inverted_after(side, {&col, &ex}, o); !what.empty()) {
                m.rollback();
                r = {};
                r.refusal = "the column collapse and extraction would leave " + what;
                return r;
            }
            m.commit();
            ++rep.operations["column_collapse"];
            log.push_back({"column_collapse", side.name,
                           "where the chord's sheet crosses a layer sheet", before,
                           before - static_cast<Index>(col.removed_hexes.size())});
            return r;
        };
        // A doublet or an inverted hex with one half of L need not come with the other: that half
        // is tried when the preferred one is refused (the refusal reported is the preferred one's).
        Attempt first = redirect(e0_small ? b : a, e0_small ? a2 : b2);
        if (first.done)
            return first;
        Attempt second = redirect(e0_small ? a : b, e0_small ? b2 : a2);
        return second.done ? second : first;
    };
    Attempt first = through_layer();
    if (first.done)
        return first;
    // Through a layer sheet `make_layer` pillows in, taken back (with the layer) unless the
    // extraction through it is done.
    auto through_new_layer = [&](auto&& make_layer) {
        const Index newer_than = m.num_hex_slots() - 1;
        const Index before = m.num_live_hexes();
        const std::size_t logged = log.size();
        m.begin_edit();
        Attempt layer = make_layer();
        if (layer.done && down_to_layer(h, f, a, b, newer_than)) {
            const Index after_layer = m.num_live_hexes();
            Attempt again = through_layer();
            if (again.done) {
                m.commit();
                ++rep.operations[layer.kind];
                log.insert(log.begin() + static_cast<std::ptrdiff_t>(logged),
                           {layer.kind, side.name, layer.detail, before, after_layer});
                return again;
            }
        }
        m.rollback();
        return Attempt{};
    };
    // A chord whose sheet runs along a side: a layer sheet along that side (add_layer()).
    if (const auto sides = sides_along(side, I, c); !sides.empty())
        if (Attempt x = through_new_layer([&] { return add_layer(side, o, sides); }); x.done)
            return x;
    // Figure 17, again: "if such a local sheet does not exist in the mesh, one can be inserted
    // by pillowing a few layers of hexahedra away from the interface surfaces". The layer sheet
    // found is part of the mesh's own structure and may meet the chord's sheet where the
    // collapse makes a doublet (a paved layer under a chord through a valence-3 node); a fresh
    // pillowed layer is tried instead, and taken back if it does not help either.
    if (Attempt x = through_new_layer([&] { return add_layer(side, o); }); x.done)
        return x;
    return first;
}

// Against a paved face, the side that changes (t), changed through, paved or mapped, takes the
// other's face whole (the paper's rationale for Assertion 1: "any sheet not matching the goal
// topology can be extracted, and any missing sheet can be inserted"), in three steps, as one
// edit:
//   1. a boundary pillow of all of t along the sides around the interface: a ring chord along
//      its boundary loop, so that no chord of t runs in the boundary row, where a string
//      cannot pass between it and the side and its extraction would flatten a hex against the
//      side;
//   2. every chord of the other face `other` taken in, in order, each asked to cross the
//      copies taken in before it as the chord crosses their partners, in the same order
//      (crossings_for() asks the same of the partners of paired chords; here t's own chords
//      are free to cross);
//   3. every chord of t that is no copy extracted, the ring last; one that is refused is
//      passed over and tried again after the next one is done (an extraction beside it can
//      give it room).
// The copies are followed through the edits by their rungs and the rungs' nodes (most of them
// survive another chord's insertion or extraction). Taken back unless every step is done as
// asked (a chord taken in by the nearest string instead, or one that cannot go) and no
// boundary face ends up across a curve; then the ordinary rounds go on from t as it was.
// `most_crossed_first`: the other face's chords are taken in by how many chords each crosses,
// most first (while t has the most room for its pillow; those after it need only cross it),
// else in the face's order. Returns whether it was done.
bool take_every_chord(Side& t, const InterfaceMesh& other, const MatchOptions& o, MatchReport& rep,
                      std::vector<MatchOperation>& log, bool most_crossed_first) {
    EditableMesh& m = *t.mesh;
    const std::size_t logged = log.size();
    const auto counted = rep.operations;
    Index& inserted = t.name == 'A' ? rep.inserted_a : rep.inserted_b;
    Index& extracted = t.name == 'A' ? rep.extracted_a : rep.extracted_b;
    const Index inserted_before = inserted, extracted_before = extracted;
    auto record = [&](const Attempt& at, Index before, const std::string& why) {
        ++rep.operations[at.kind];
        log.push_back({at.kind, t.name, at.detail + why, before, m.num_live_hexes()});
    };
    m.begin_edit();
    auto give_up = [&](const std::string& why) {
        m.rollback();
        rep.took_every_chord_refusal = why;
        log.resize(logged);
        rep.operations = counted;
        inserted = inserted_before;
        extracted = extracted_before;
        return false;
    };
    // 1. The ring.
    InterfaceMesh it = build_interface(m, t.surface);
    std::set<std::int32_t> sides;
    for (const auto& [key, qs] : it.edge_quads) {
        if (qs[1] >= 0)
            continue;
        const Index u = static_cast<Index>(key >> 32), w = static_cast<Index>(key & 0xffffffffu);
        for (const std::int32_t s : m.classification().surface_ids)
            if (s != t.surface && s != t.cut_surface && on_surface(m, u, s) && on_surface(m, w, s))
                sides.insert(s);
    }
    std::vector<Index> all;
    for (Index h = 0; h < m.num_hex_slots(); ++h)
        if (m.alive(h))
            all.push_back(h);
    {
        const Index before = m.num_live_hexes();
        const std::vector<std::int32_t> along(sides.begin(), sides.end());
        auto r =
            carry(o, [&](const OpOptions& x) { return ops::pillow_boundary(m, all, along, x); });
        if (!r)
            return give_up("the ring (boundary pillow): " + r.refusal->reason);
        Attempt at;
        at.kind = "pillow";
        at.detail = "a ring along the interface's boundary (boundary pillow of the side's " +
                    std::to_string(all.size()) + " hexes)";
        record(at, before, ", before taking the other face's chords");
        ++inserted;
    }
    // The copies: per chord of `other`, the rungs of its copy in t.
    std::map<int, std::vector<std::uint64_t>> copy_of;
    auto rungs = [](const IChord& c) {
        std::vector<std::uint64_t> r;
        for (const auto& e : c.edges)
            r.push_back(edge_key(e[0], e[1]));
        return r;
    };
    // Where each copy is in `now`: the chord with most of its rungs, two points each, and of
    // their nodes, one each (an extraction next to a copy merges the nodes on that side of its
    // rungs into others, and the edges change, but the nodes on the other side stay), each
    // chord to one copy, the most voted first; the copies' rungs brought up to date. Nullopt if
    // a copy is lost.
    auto locate = [&](const InterfaceMesh& now) {
        std::unordered_map<std::uint64_t, int> chord_at;
        std::unordered_multimap<Index, int> chords_at_node;
        for (int k = 0; k < static_cast<int>(now.chords.size()); ++k)
            for (const auto& e : now.chords[static_cast<std::size_t>(k)].edges) {
                chord_at[edge_key(e[0], e[1])] = k;
                chords_at_node.emplace(e[0], k);
                chords_at_node.emplace(e[1], k);
            }
        std::vector<std::tuple<int, int, int>> votes; // (votes, copy, chord)
        for (const auto& [oc, r] : copy_of) {
            std::map<int, int> of;
            for (const std::uint64_t e : r) {
                if (const auto x = chord_at.find(e); x != chord_at.end())
                    of[x->second] += 2;
                for (const Index v : {Index(e >> 32), Index(e & 0xffffffffu)}) {
                    const auto [from, to] = chords_at_node.equal_range(v);
                    for (auto x = from; x != to; ++x)
                        ++of[x->second];
                }
            }
            for (const auto& [k, n] : of)
                votes.emplace_back(n, oc, k);
        }
        std::sort(votes.begin(), votes.end(), [](const auto& x, const auto& y) {
            return std::get<0>(x) != std::get<0>(y) ? std::get<0>(x) > std::get<0>(y) : x < y;
        });
        std::map<int, int> at;
        std::set<int> used;
        for (const auto& [n, oc, k] : votes)
            if (!at.count(oc) && used.insert(k).second)
                at[oc] = k;
        if (at.size() != copy_of.size())
            return std::optional<std::map<int, int>>{};
        for (auto& [oc, r] : copy_of)
            r = rungs(now.chords[static_cast<std::size_t>(at.at(oc))]);
        return std::optional{at};
    };
    // `it` rebuilt after an edit, and where each copy is in it (nullopt: a copy is lost).
    auto copies_now = [&] {
        it = build_interface(m, t.surface);
        return locate(it);
    };
    // Which of `it`'s chords are copies.
    auto flags = [&](const std::map<int, int>& at) {
        std::vector<char> copy(it.chords.size(), 0);
        for (const auto& [x, k] : at)
            copy[static_cast<std::size_t>(k)] = 1;
        return copy;
    };
    // 2. The other face's chords.
    const ChordsThrough through = chords_through(other);
    std::unordered_map<std::uint64_t, int> index_of; // chord_key() in `other` -> its chord
    for (int c = 0; c < static_cast<int>(other.chords.size()); ++c)
        index_of[chord_key(other.chords[static_cast<std::size_t>(c)])] = c;
    auto now = copies_now();
    // What each of them crosses, in order along it (nullopt: it crosses itself).
    std::vector<std::optional<std::vector<std::uint64_t>>> crossed(other.chords.size());
    for (int c = 0; c < static_cast<int>(other.chords.size()); ++c)
        crossed[static_cast<std::size_t>(c)] = crossed_by(other, through, c);
    std::vector<int> order(other.chords.size());
    std::iota(order.begin(), order.end(), 0);
    if (most_crossed_first) {
        auto count = [&](int c) {
            const auto& x = crossed[static_cast<std::size_t>(c)];
            return x ? x->size() : std::size_t{0};
        };
        std::stable_sort(order.begin(), order.end(),
                         [&](int x, int y) { return count(x) > count(y); });
    }
    for (const int c : order) {
        if (!now)
            return give_up("a copy of a chord taken before chord " + std::to_string(c) +
                           " was lost");
        Crossings want;
        std::map<int, std::uint64_t> key_now;
        for (const auto& [oc, k] : *now) {
            key_now[oc] = chord_key(it.chords[static_cast<std::size_t>(k)]);
            want.held.insert(key_now[oc]);
        }
        const auto& crosses = crossed[static_cast<std::size_t>(c)];
        if (!crosses) // (crosses itself: no string can ask that)
            return give_up("chord " + std::to_string(c) + " of the other face crosses itself");
        for (const std::uint64_t k : *crosses)
            if (const auto kn = key_now.find(index_of.at(k)); kn != key_now.end())
                want.order.push_back(kn->second);
        const IChord& oc = other.chords[static_cast<std::size_t>(c)];
        std::vector<ChordInTheWay> way;
        const Index before = m.num_live_hexes();
        const Attempt at = insert_chord(t, oc.polyline, o, rep.delta, rep.gamma, &want, &way, true);
        if (!at.done || !at.as_asked) {
            std::string why = at.refusal;
            if (at.done) {
                why = "no edge string crosses the copies taken before as it crosses their "
                      "partners";
                for (std::size_t k = 0; k < way.size() && k < 2; ++k)
                    why += std::string(k == 0 ? "; in the way: " : ", and ") + "the chord from " +
                           fmt(way[k].polyline.front()) + " to " + fmt(way[k].polyline.back()) +
                           (way[k].crossed ? " (crossed out of turn)" : " (not reached in turn)");
            }
            return give_up("taking chord " + std::to_string(c) + " of the other face, from " +
                           fmt(oc.polyline.front()) + " to " + fmt(oc.polyline.back()) + ": " +
                           why);
        }
        record(at, before, ", taking the other face's chords");
        ++inserted;
        // The copy: of the chords that are no copy yet and are the new sheet's (most of their
        // rungs are its edges), the nearest to the chord taken. (The nearest alone may be a
        // chord of t beside the string, whose rungs the pillow changed too: an end of each is
        // a new node.)
        now = copies_now();
        if (!now)
            return give_up("taking chord " + std::to_string(c) +
                           " of the other face lost a copy taken before");
        const auto taken = flags(*now);
        std::unordered_set<std::uint64_t> new_sheet;
        if (at.sheet_edge[0] >= 0)
            for (const auto& e : m.sheet(at.sheet_edge[0], at.sheet_edge[1]).edges)
                new_sheet.insert(edge_key(e[0], e[1]));
        const PolylineDistance dc(oc.polyline);
        double nearest = inf;
        int copy = -1;
        for (int k = 0; k < static_cast<int>(it.chords.size()); ++k) {
            if (taken[static_cast<std::size_t>(k)])
                continue;
            std::size_t in_it = 0;
            for (const auto& e : it.chords[static_cast<std::size_t>(k)].edges)
                in_it += new_sheet.count(edge_key(e[0], e[1]));
            if (!new_sheet.empty() &&
                2 * in_it <= it.chords[static_cast<std::size_t>(k)].edges.size())
                continue;
            const auto& pk = it.chords[static_cast<std::size_t>(k)].polyline;
            if (const double g = chord_gap(pk, PolylineDistance(pk), oc.polyline, dc, nearest);
                g < nearest) {
                nearest = g;
                copy = k;
            }
        }
        if (copy < 0)
            return give_up("no copy of chord " + std::to_string(c) + " of the other face");
        copy_of[c] = rungs(it.chords[static_cast<std::size_t>(copy)]);
        (*now)[c] = copy;
    }
    // 3. Its own chords go, the ring last (`now` is where the copies are in `it`).
    int passed = 0;
    std::vector<Vec3> refused; // the first passed over since the last done, and why
    std::string refusal;
    for (bool ring = false;;) {
        if (!now)
            return give_up("extracting an own chord lost a copy");
        const auto is_copy = flags(*now);
        int own = -1, left = 0;
        for (int k = 0; k < static_cast<int>(it.chords.size()); ++k)
            if (!is_copy[static_cast<std::size_t>(k)] &&
                it.chords[static_cast<std::size_t>(k)].closed == ring && left++ == passed)
                own = k;
        if (left == 0) {
            if (ring)
                break;
            ring = true;
            continue;
        }
        if (own < 0)
            return give_up((ring ? "the ring, through " + fmt(refused.front())
                                 : "an own chord, from " + fmt(refused.front()) + " to " +
                                       fmt(refused.back())) +
                           ", cannot be extracted: " + refusal);
        const IChord& ck = it.chords[static_cast<std::size_t>(own)];
        const Index before = m.num_live_hexes();
        const std::size_t logged_before = log.size();
        const Attempt at = extract_chord(t, it, ck, o, rep, log);
        if (!at.done) { // (a refusal changes nothing: the next one is tried)
            if (log.size() != logged_before || m.num_live_hexes() != before)
                return give_up("a refused extraction changed the mesh");
            if (passed == 0) {
                refused = ck.polyline;
                refusal = at.refusal;
            }
            ++passed;
            continue;
        }
        passed = 0;
        record(at, before, ck.closed ? ", the ring, last" : ", one of the side's own chords");
        ++extracted;
        now = copies_now();
    }
    // Every boundary face still on one surface of the block: none cuts across a curve (a
    // pillow beside a corner can leave a hex with one face on both sides there).
    for (Index h = 0; h < m.num_hex_slots(); ++h)
        if (m.alive(h))
            for (int f = 0; f < 6; ++f)
                if (const Quad q = m.face_nodes(h, f);
                    other_hex(m, h, q) < 0 && m.quad_surface(q) < 0)
                    return give_up("a boundary face at " +
                                   fmt(0.25 * (m.point(q[0]) + m.point(q[1]) + m.point(q[2]) +
                                               m.point(q[3]))) +
                                   " ends up across a curve");
    m.commit();
    return true;
}

// ---- checks 4.1 --------------------------------------------------------------------------

// Interface nodes off the boundary loops with other than four quads: none on a mapped face, many
// on a paved one.
Index irregular_nodes(const InterfaceMesh& I) {
    std::unordered_map<Index, int> valence;
    for (const Quad& q : I.quads)
        for (Index v : q)
            ++valence[v];
    Index n = 0;
    for (const auto& [v, k] : valence)
        n += k != 4 && !I.is_boundary_node(v);
    return n;
}

// The requirements of 4.1; a failure is an interface that cannot be matched (MatchError, exit 3)
// naming the loop, corner, curve or node that differs and by how much.
void check_requirements(const Side& a, const InterfaceMesh& ia, const Side& b,
                        const InterfaceMesh& ib, double beta, const MatchReport& rep) {
    auto fail = [&](const std::string& what) { throw MatchError(what, rep, {}); };
    const std::string la = "A's interface (" + surface_label(a.surface, a.tags.names) + ")";
    const std::string lb = "B's interface (" + surface_label(b.surface, b.tags.names) + ")";
    const std::string fix = " The two surfaces must have the same boundary (paper 4.1a-b); "
                            "imprint one onto the other first, or check --surface-a/-b.";
    if (ia.quads.empty() || ib.quads.empty())
        throw InputError((ia.quads.empty() ? la : lb) + " has no boundary quads.");
    if (ia.loops.size() != ib.loops.size())
        fail(la + " has " + std::to_string(ia.loops.size()) + " boundary loop(s), " + lb + " has " +
             std::to_string(ib.loops.size()) + "." + fix);
    if (ia.corners.size() != ib.corners.size())
        fail(la + " has " + std::to_string(ia.corners.size()) + " corner(s), " + lb + " has " +
             std::to_string(ib.corners.size()) + "." + fix);
    const EditableMesh& ma = *a.mesh;
    const EditableMesh& mb = *b.mesh;
    std::unordered_set<Index> taken;
    for (Index ca : ia.corners) {
        Index best = -1;
        double bd = inf;
        for (Index cb : ib.corners)
            if (const double d = norm(ma.point(ca) - mb.point(cb)); d < bd) {
                bd = d;
                best = cb;
            }
        if (bd > beta || !taken.insert(best).second)
            fail(la + " has a corner at " + fmt(ma.point(ca)) + " with no corner of " + lb +
                 " within beta = " + fmt(beta) + " (nearest: " + fmt(bd) + ")." + fix);
    }
    const auto to_b = segment_map(ma, ia, mb, ib);
    std::vector<int> hit(ib.segments.size(), 0);
    for (int t : to_b)
        if (t >= 0)
            ++hit[t];
    for (std::size_t t = 0; t < hit.size(); ++t)
        if (hit[t] != 1)
            fail(lb + "'s boundary curve from " + fmt(mb.point(ib.segments[t].front())) + " to " +
                 fmt(mb.point(ib.segments[t].back())) + " matches " + std::to_string(hit[t]) +
                 " curves of " + la + "." + fix);
    // Every node of each surface within beta of the other surface.
    auto far_node = [&](const EditableMesh& m, const InterfaceMesh& I, const EditableMesh& other,
                        const InterfaceMesh& J) -> std::optional<std::pair<Vec3, double>> {
        std::vector<Vec3> pts(other.num_nodes());
        for (Index v : J.nodes)
            pts[v] = other.point(v);
        const QuadSetDistance d(pts, J.quads, QuadSetDistance::Queries::walked);
        // (The first node in id order that is not within beta; its distance only for the
        // message.)
        for (Index v : I.nodes)
            if (!d.within(m.point(v), beta))
                return std::pair{m.point(v), d.distance(m.point(v))};
        return std::nullopt;
    };
    if (auto f = far_node(ma, ia, mb, ib))
        fail(la + " has a node at " + fmt(f->first) + " that is " + fmt(f->second) + " from " + lb +
             " (beta = " + fmt(beta) +
             "): the surfaces do not coincide. Move the meshes together or raise "
             "--beta.");
    if (auto f = far_node(mb, ib, ma, ia))
        fail(lb + " has a node at " + fmt(f->first) + " that is " + fmt(f->second) + " from " + la +
             " (beta = " + fmt(beta) +
             "): the surfaces do not coincide. Move the meshes together or raise "
             "--beta.");
}

// How far the quads of a curved interface may lie from the smooth surface they stand for: flat
// (bilinear) quads cut across a curved surface and leave it by their sag, about k d^2 / 8 for a
// quad of diagonal d on a surface of curvature k. Two meshes of one curved surface lie apart by
// up to the sum of their sags, however well each is made (a coarse paved patch of a cylinder of
// radius 2, quads of 0.5, lies 0.025 from a finer mapped mesh of it, where 0.1 h is 0.023; the
// sags come to 0.054). k is estimated at each edge between two quads, as the angle between their
// normals over the distance between their centres; an angle above 30 degrees is a crease (a corner
// of the geometry inside one surface), not curvature, and is left out. 0 on a flat surface.
double facet_sag(const EditableMesh& m, const InterfaceMesh& I) {
    constexpr double crease = 30.0 * M_PI / 180.0;
    auto normal = [&](const Quad& q) {
        return cross(m.point(q[2]) - m.point(q[0]), m.point(q[3]) - m.point(q[1]));
    };
    auto centre = [&](const Quad& q) {
        return 0.25 * (m.point(q[0]) + m.point(q[1]) + m.point(q[2]) + m.point(q[3]));
    };
    auto diagonal = [&](const Quad& q) {
        return std::max(norm(m.point(q[2]) - m.point(q[0])), norm(m.point(q[3]) - m.point(q[1])));
    };
    double sag = 0;
    for (const auto& [edge, qs] : I.edge_quads) {
        if (qs[1] < 0)
            continue;
        const Quad &q0 = I.quads[qs[0]], &q1 = I.quads[qs[1]];
        const Vec3 n0 = normal(q0), n1 = normal(q1);
        const double angle = std::atan2(norm(cross(n0, n1)), dot(n0, n1));
        const double apart = norm(centre(q1) - centre(q0));
        if (!(angle <= crease) || !(apart > 0))
            continue;
        const double d = std::max(diagonal(q0), diagonal(q1));
        sag = std::max(sag, angle / apart * d * d / 8);
    }
    return sag;
}

// check_requirements() with beta as given, or derived: 0.1 h, or, where the surfaces are curved
// and a check fails with that, the sum of their sags (facet_sag) if that is more, so
// that two meshes of one curved surface are taken to coincide (rep.beta says which was used).
void check_requirements(const Side& a, const InterfaceMesh& ia, const Side& b,
                        const InterfaceMesh& ib, const MatchOptions& o, MatchReport& rep) {
    try {
        check_requirements(a, ia, b, ib, rep.beta, rep);
    } catch (const MatchError&) {
        const double curved = facet_sag(*a.mesh, ia) + facet_sag(*b.mesh, ib);
        if (o.beta > 0 || !(curved > rep.beta))
            throw;
        rep.beta = curved;
        check_requirements(a, ia, b, ib, rep.beta, rep);
    }
}

// Smallest scaled Jacobian (a degenerate hex counts as -1) of a side's input hexes outside its
// region and inside it: one pass over the input, so that after matching only the region's hexes
// need measuring again.
// The smallest scaled Jacobian of some of a side's input hexes, and those of them that are
// inverted or degenerate.
struct SideQuality {
    double min = inf;
    std::vector<Index> bad;
};

double sj_or_minus_one(const std::array<Vec3, 8>& c) {
    const auto q = scaled_jacobian(c);
    return q ? *q : -1.0;
}

// InputError naming `who`'s inverted or degenerate hexes, if there are any.
void refuse_invalid_hexes(const std::vector<Index>& bad, const std::string& who) {
    if (bad.empty())
        return;
    throw InputError(who + " has " + std::to_string(bad.size()) +
                     " inverted or degenerate hex(es) (a corner Jacobian <= 0): hex " +
                     id_list(bad) +
                     ". Matching needs valid hexes: untangle them first (hexmatch smooth), fix "
                     "them in the mesh generator, or, if they are only mirrored, read with "
                     "--fix-orientation.");
}

// How many hex layers of a side are cut out for matching: those the operations may reach and
// three more for smoothing and for the layer sheets of Figure 17, or, on a side that stays as it
// is, only the layer under the interface, which is all the pairing and the merge look at (on the
// benchmark, the big fixed block's region goes from 50,000 hexes to 10,000).
int region_layers(const Side& s, const MatchOptions& o) {
    return s.modifiable ? o.depth + 3 : 1;
}

// The input hexes of a side's region (what matching edits), or all those outside it.
SideQuality side_quality(const Side& s, bool region) {
    SideQuality sq;
    const HexMesh& in = *s.input;
    // (In batches, measured two hexes at a time; a degenerate hex counts as -1.)
    constexpr std::size_t batch = 256;
    std::array<Index, batch> hs;
    std::array<double, batch> qs;
    std::size_t n = 0;
    auto measure = [&] {
        scaled_jacobians(in, std::span(hs.data(), n), qs);
        for (std::size_t i = 0; i < n; ++i) {
            const double q = std::isnan(qs[i]) ? -1.0 : qs[i];
            sq.min = std::min(sq.min, q);
            if (!(q > 0))
                sq.bad.push_back(hs[i]);
        }
        n = 0;
    };
    auto visit = [&](Index h) {
        hs[n++] = h;
        if (n == batch)
            measure();
    };
    if (region) {
        for (Index h : s.region)
            visit(h);
    } else {
        for (Index h = 0; h < in.num_hexes(); ++h)
            if (!s.in_region[h])
                visit(h);
    }
    measure();
    return sq;
}

double region_min_sj(const EditableMesh& m) {
    double mn = inf;
    for (Index h = 0; h < m.num_hex_slots(); ++h)
        if (m.alive(h))
            mn = std::min(mn, sj_or_minus_one(m.corners(h)));
    return mn;
}

double or_zero(double x) {
    return x == inf ? 0 : x;
}

// Nodes within `layers` node layers of the interface (excluding it and the cut).
std::vector<Index> near_interface(const Side& s, const InterfaceMesh& I, int layers) {
    const EditableMesh& m = *s.mesh;
    std::vector<char> seen(static_cast<std::size_t>(m.num_nodes()), 0);
    for (Index v : I.nodes)
        seen[v] = 1;
    std::vector<Index> front(I.nodes.begin(), I.nodes.end());
    std::vector<char> taken(seen.size(), 0);
    // (A hex met again, from another of its nodes, has nothing more to give: all its nodes were
    // seen the first time.)
    std::vector<char> met(static_cast<std::size_t>(m.num_hex_slots()), 0);
    for (int l = 0; l < layers; ++l) {
        std::vector<Index> next;
        for (Index v : front)
            for (Index h : m.hexes_of_node(v)) {
                if (met[h])
                    continue;
                met[h] = 1;
                for (Index w : m.hex(h))
                    if (!seen[w]) {
                        seen[w] = 1;
                        next.push_back(w);
                        taken[w] = !s.is_cut(w);
                    }
            }
        front = std::move(next);
    }
    std::vector<Index> out; // ascending
    for (Index v = 0; v < m.num_nodes(); ++v)
        if (taken[v])
            out.push_back(v);
    return out;
}

// A side changed through that took the other side's structure (its chords, or its whole face)
// has that structure swept through its layers: under each interface quad a column of hexes to
// the far side. The snap moves its interface nodes onto the other side's; carried harmonically
// (SmoothOptions::carry), a displacement that changes from node to node (a paved face's nodes,
// an edge apart) fades within a layer or two, and the columns stay where the operations left
// them, sheared (a mapped side that took a paved face: 0.438 on 1.2 x 18; the columns carried,
// 0.728, the paved block's own minimum). Here each interface node's displacement `moved` is
// carried down its column as it is, each node put back onto its entity. Kept only if no hex of
// the columns (or beside them) ends up worse than the worst before; returns whether it was kept.
bool carry_down_columns(EditableMesh& m, const InterfaceMesh& I,
                        const std::unordered_map<Index, Vec3>& moved) {
    std::unordered_map<Index, Vec3> by; // node under the interface -> its displacement
    std::vector<Index> hexes;
    // (A column may end on the interface again: its nodes there stay where the snap put them.)
    std::unordered_set<Index> on_interface;
    for (const Quad& q : I.quads)
        on_interface.insert(q.begin(), q.end());
    for (std::size_t qi = 0; qi < I.quads.size(); ++qi) {
        Index h = I.hexes[qi];
        int f = m.local_face(h, I.quads[qi]);
        Quad top = I.quads[qi];
        std::array<Vec3, 4> d{};
        for (int k = 0; k < 4; ++k)
            if (const auto x = moved.find(top[k]); x != moved.end())
                d[static_cast<std::size_t>(k)] = x->second;
        while (h >= 0 && f >= 0) {
            hexes.push_back(h);
            Quad below;
            for (int k = 0; k < 4; ++k) {
                below[static_cast<std::size_t>(k)] = across(m, h, f, top[k]);
                if (below[static_cast<std::size_t>(k)] < 0)
                    return false;
                if (!on_interface.count(below[static_cast<std::size_t>(k)]))
                    by.emplace(below[static_cast<std::size_t>(k)], d[static_cast<std::size_t>(k)]);
            }
            if (!next_in_column(m, h, f))
                break;
            top = below;
        }
    }
    // (Checked: the columns' hexes and any other hex at a node that moves, such as one beside
    // a part of the face that is not the interface.)
    for (const auto& [v, d] : by)
        hexes.insert(hexes.end(), m.hexes_of_node(v).begin(), m.hexes_of_node(v).end());
    std::sort(hexes.begin(), hexes.end());
    hexes.erase(std::unique(hexes.begin(), hexes.end()), hexes.end());
    auto worst = [&] {
        double q = 2;
        for (Index h : hexes)
            q = std::min(q, sj_or_minus_one(m.corners(h)));
        return q;
    };
    const double before = worst();
    std::vector<std::pair<Index, Vec3>> was;
    for (const auto& [v, d] : by) {
        if (d == Vec3{})
            continue;
        was.emplace_back(v, m.point(v));
        const Entity e = m.entity(v);
        const Vec3 p = m.point(v) + d;
        m.move_node(v, e.dim == Dim::volume ? p : m.project(e, p));
    }
    if (worst() >= before)
        return true;
    for (const auto& [v, p] : was)
        m.move_node(v, p);
    return false;
}

} // namespace

HexMesh block_mesh(const HexMesh& model, std::int32_t block, std::vector<Index>* node_map) {
    HexMesh out;
    std::vector<Index> to(model.num_points(), -1);
    std::vector<Index> from;
    for (Index h = 0; h < model.num_hexes(); ++h) {
        if (model.block[h] != block)
            continue;
        Hex o;
        for (int k = 0; k < 8; ++k) {
            Index& t = to[model.hexes[h][k]];
            if (t < 0) {
                t = static_cast<Index>(from.size());
                from.push_back(model.hexes[h][k]);
                out.points.push_back(model.points[model.hexes[h][k]]);
            }
            o[k] = t;
        }
        out.add_hex(o, block);
    }
    if (out.num_hexes() == 0)
        throw InputError("the model has no hexes in block " + std::to_string(block) + ".");
    if (auto it = model.block_names.find(block); it != model.block_names.end())
        out.block_names[block] = it->second;
    out.surface_names = model.surface_names;
    if (!model.surface_quads.empty()) {
        std::unordered_map<QuadKey, int, QuadKeyHash> count;
        for (const Hex& h : out.hexes)
            for (int f = 0; f < 6; ++f) {
                Quad q;
                for (int k = 0; k < 4; ++k)
                    q[k] = h[hex::faces[f][k]];
                ++count[QuadKey(q)];
            }
        std::unordered_set<QuadKey, QuadKeyHash> tagged;
        std::int32_t next = 1;
        for (const SurfaceQuad& sq : model.surface_quads) {
            next = std::max(next, sq.surface + 1);
            Quad q;
            bool inside = true;
            for (int k = 0; k < 4; ++k) {
                q[k] = to[sq.nodes[k]];
                inside = inside && q[k] >= 0;
            }
            if (!inside)
                continue;
            auto it = count.find(QuadKey(q));
            if (it == count.end() || it->second != 1)
                continue;
            if (tagged.insert(QuadKey(q)).second)
                out.surface_quads.push_back({q, sq.surface});
        }
        for (const auto& [id, name] : model.surface_names)
            next = std::max(next, id + 1);
        bool untagged = false;
        for (const Hex& h : out.hexes)
            for (int f = 0; f < 6; ++f) {
                Quad q;
                for (int k = 0; k < 4; ++k)
                    q[k] = h[hex::faces[f][k]];
                if (count.at(QuadKey(q)) == 1 && !tagged.count(QuadKey(q))) {
                    out.surface_quads.push_back({q, next});
                    untagged = true;
                }
            }
        if (untagged)
            out.surface_names[next] = "block " + std::to_string(block) + " boundary";
    }
    if (node_map)
        *node_map = std::move(from);
    return out;
}

// B as find_interface() and build_region() leave it, made ahead (prepare_b()).
struct PreparedSide::Impl {
    const HexMesh* input = nullptr;
    Modify modify = Modify::both;
    std::string surface_option;
    Side side;
    double mean_edge = 0;
    int layers = 0; // of the region, once cutting it out was begun
    bool has_region = false;
    SideQuality region_quality, outside_quality;
    // The error met, if one was, and at which step: 0 the indices, 1 the tags, 2 the surface,
    // 3 the region. (The steps before it were done.)
    std::exception_ptr failed;
    int failed_at = -1;
    void raise_at(int step) const {
        if (failed && failed_at == step)
            std::rethrow_exception(failed);
    }
};

PreparedSide::PreparedSide() = default;
PreparedSide::PreparedSide(PreparedSide&&) noexcept = default;
PreparedSide& PreparedSide::operator=(PreparedSide&&) noexcept = default;
PreparedSide::~PreparedSide() = default;

PreparedSide prepare_b(const HexMesh& b_in, const MatchOptions& o) {
    PreparedSide out;
    out.impl_ = std::make_unique<PreparedSide::Impl>();
    PreparedSide::Impl& p = *out.impl_;
    p.input = &b_in;
    p.modify = o.modify;
    p.surface_option = o.surface_b;
    Side& b = p.side;
    b.name = 'B';
    b.input = &b_in;
    b.modifiable = o.modify != Modify::a;
    int step = 0;
    try {
        check_indices(b_in);
        step = 1;
        b.tags = tags_of(b_in);
        p.mean_edge = mean_edge(b_in, b.tags);
        step = 2;
        if (!o.surface_b.empty())
            b.surface = find_surface(b, o.surface_b);
        step = 3;
        if (b.surface >= 0 && o.depth >= 1) {
            p.layers = region_layers(b, o);
            build_region(b, p.layers);
            p.region_quality = side_quality(b, true);
            p.outside_quality = side_quality(b, false);
            p.has_region = true;
        }
    } catch (...) {
        p.failed = std::current_exception();
        p.failed_at = step;
    }
    return out;
}

namespace {

// The two sides and their interface surfaces (given, or found); tolerance beta.
// With `ready` (prepare_b()), B is taken from it as it left B, its errors raised where B's
// own steps would have raised them.
void find_interface(const HexMesh& a_in, const HexMesh& b_in, const MatchOptions& o, Side& a,
                    Side& b, MatchReport& rep, PreparedSide::Impl* ready = nullptr) {
    if (o.depth < 1)
        throw InputError("--depth must be at least 1 (got " + std::to_string(o.depth) + ")");
    check_indices(a_in);
    if (ready) {
        ready->raise_at(0);
        b = std::move(ready->side);
    } else {
        check_indices(b_in);
    }
    a.name = 'A';
    b.name = 'B';
    a.input = &a_in;
    b.input = &b_in;
    a.modifiable = o.modify != Modify::b;
    b.modifiable = o.modify != Modify::a;
    a.tags = tags_of(a_in);
    if (ready)
        ready->raise_at(1);
    else
        b.tags = tags_of(b_in);
    const double h0 =
        std::min(mean_edge(a_in, a.tags), ready ? ready->mean_edge : mean_edge(b_in, b.tags));
    rep.beta = o.beta > 0 ? o.beta : 0.1 * h0;
    if (!o.surface_a.empty())
        a.surface = find_surface(a, o.surface_a);
    if (ready)
        ready->raise_at(2);
    else if (!o.surface_b.empty())
        b.surface = find_surface(b, o.surface_b);
    if (a.surface < 0 || b.surface < 0)
        detect_surfaces(a, b, rep.beta, rep);
    rep.surface_a = a.surface;
    rep.surface_b = b.surface;
    if (auto it = a.tags.names.find(a.surface); it != a.tags.names.end())
        rep.surface_a_name = it->second;
    if (auto it = b.tags.names.find(b.surface); it != b.tags.names.end())
        rep.surface_b_name = it->second;
}

// Delta and gamma, given or derived from h, the smaller mean edge of the two interfaces.
void set_tolerances(const MatchOptions& o, double h, MatchReport& rep) {
    rep.delta = o.delta > 0 ? o.delta : 0.2 * h;
    rep.gamma = o.gamma > 0 ? o.gamma : 0.75 * h;
}

// What a second thread does while matching works on the regions: it measures every input hex
// outside them (a million on the benchmark) and copies the side that may not change, if any, into
// the output.
struct Outside {
    SideQuality a, b;
    Splice started; // verbatim() of the side that may not change; empty if both may
};

// Steps 2 to 6 on the regions cut out of a and b, into `result` (whose report has the steps
// before). `outside()` waits for the second thread, raises its refusals, and gives its work.
// `loosened`: o.gamma is a looser pairing than asked for (run_attempts). `deeper_follows`:
// should this attempt fail without changing a side through, run_attempts() tries deeper.
void match_regions(Side& a, Side& b, const MatchOptions& o, bool one_model, bool loosened,
                   bool deeper_follows, const Clock::time_point t_start,
                   const std::function<Outside&()>& outside, MatchResult& result) {
    MatchReport& rep = result.report;
    auto t_step = Clock::now();
    auto lap = [&](const std::string& step) {
        const auto now = Clock::now();
        rep.seconds.emplace_back(step, std::chrono::duration<double>(now - t_step).count());
        t_step = now;
    };
    auto progress = [&](const std::string& step, double f) {
        if (o.progress)
            o.progress(step, f);
    };
    InterfaceMesh ia = build_interface(*a.mesh, a.surface);
    InterfaceMesh ib = build_interface(*b.mesh, b.surface);
    check_requirements(a, ia, b, ib, o, rep);
    const double h = std::min(ia.mean_edge, ib.mean_edge);
    set_tolerances(o, h, rep);
    const Index quads_a0 = static_cast<Index>(ia.quads.size());
    const Index quads_b0 = static_cast<Index>(ib.quads.size());
    rep.chords_a = static_cast<Index>(ia.chords.size());
    rep.chords_b = static_cast<Index>(ib.chords.size());
    rep.irregular_a = irregular_nodes(ia);
    rep.irregular_b = irregular_nodes(ib);
    const bool structured = rep.irregular_a == 0 && rep.irregular_b == 0; // mapped on both
    // Paved on both: a chord inserted from one into the other is asked to cross the chords its
    // partner crosses, in the same order (crossings_for()). Between two paved faces the nearest
    // edge string often crosses a paired chord its partner does not, or misses one (paved chords
    // run close and turn), and the quad meshes then differ with every chord paired; taken again
    // from its partner, such a chord crosses as wrongly. (On a paved face against a mapped one
    // the nearest string does well, and its results are kept.)
    const bool paved_both = rep.irregular_a > 0 && rep.irregular_b > 0;
    lap("checks");

    const int max_ops =
        o.max_operations > 0 ? o.max_operations : 4 * (rep.chords_a + rep.chords_b) + 16;
    for (const char* k : {"pillow", "dice", "extract", "column_collapse", "inflate"})
        rep.operations[k] = 0;
    // Chords set aside (their polylines, with distance trees): one is near a chord of the
    // same side that lies within `tol` of it (Definition 1's distance).
    struct Marked {
        char side;
        std::vector<Vec3> polyline;
        PolylineDistance distance;
        std::string reason;
    };
    // How many of `marked` (up to `enough`) are on `side` within `tol` of chord c.
    auto times_near = [](const std::vector<Marked>& marked, char side, const IChord& c, double tol,
                         int enough = std::numeric_limits<int>::max()) {
        int n = 0;
        std::optional<PolylineDistance> dc; // (c's tree: built once, if a mark is on its side)
        for (const Marked& s : marked) {
            if (s.side != side)
                continue;
            if (!dc)
                dc.emplace(c.polyline);
            if (chord_gap(s.polyline, s.distance, c.polyline, *dc, tol) < tol && ++n == enough)
                break;
        }
        return n;
    };
    auto near_one_of = [&](const std::vector<Marked>& marked, char side, const IChord& c,
                           double tol) { return times_near(marked, side, c, tol, 1) > 0; };
    std::vector<Marked> stuck;    // every operation on them was refused
    std::vector<Marked> given_up; // given up for their crossings, once per time
    // Between paved faces: the chords in the way of a chord taken in as its partner crosses,
    // when it was last taken in (by the partner's polyline, on the side it went into).
    struct Blocked {
        char side;
        std::vector<Vec3> partner;
        PolylineDistance distance;
        std::vector<ChordInTheWay> way;
    };
    std::vector<Blocked> blocked;
    auto is_stuck = [&](char side, const IChord& c) {
        return near_one_of(stuck, side, c, rep.delta);
    };
    // With both sides free, the coarser interface takes the insertions (like the corner plate of
    // Section 5.2, which receives the stiffener's finer chords).
    const char primary = o.modify == Modify::a   ? 'A'
                         : o.modify == Modify::b ? 'B'
                         : quads_a0 <= quads_b0  ? 'A'
                                                 : 'B';
    // A side that may not change keeps its interface, and so its chords' distance trees: they
    // are built once, not in every round's pairing.
    std::vector<PolylineDistance> kept_a, kept_b;
    for (const auto& [s, I, kept] : {std::tuple{&a, &ia, &kept_a}, std::tuple{&b, &ib, &kept_b}})
        if (!s->modifiable)
            for (const auto& c : I->chords)
                kept->emplace_back(c.polyline);
    int ops_done = 0;
    std::size_t first_unpaired = 0;
    // Progress: the fewest chords left unpaired so far, and when. A run that goes twice as many
    // operations as it started with unpaired chords (at least 32) without a new fewest is going
    // round in circles (the same sheet diced again and again, a dice undone by an extraction):
    // with the automatic operation limit, it stops there, as at the limit. (A limit given is
    // the user's: then only it stops the run.)
    std::size_t fewest = std::numeric_limits<std::size_t>::max();
    int ops_at_fewest = 0, stall_after = 0;
    bool stalled = false;
    bool diced_thin = false;  // stalled by min_diced_edge
    char thinned_locally = 0; // stalled: the side that would give up too many chords locally
    auto out_of_ops = [&] { return ops_done >= max_ops || stalled; };
    // Dices that left no fewer chords unpaired, for MatchOptions::repeat_fruitless_dice.
    struct Diced {
        char side;
        std::vector<Vec3> polyline;
        std::size_t unpaired_before = 0;
    };
    // The first dice of this round, and of the round before.
    std::optional<Diced> last_dice, previous_dice;
    std::vector<Marked> fruitless;
    auto count_fruitless = [&](const Diced& d) {
        ++rep.fruitless_dice;
        fruitless.push_back({d.side, d.polyline, PolylineDistance(d.polyline), "fruitless dice"});
    };
    Index last_chords_a = 0, last_chords_b = 0;
    double pairing_seconds = 0, op_seconds = 0;
    for (bool first = true;; first = false) {
        const auto tp = Clock::now();
        if (!first) { // (a side that may not change keeps its interface)
            if (a.modifiable)
                ia = build_interface(*a.mesh, a.surface);
            if (b.modifiable)
                ib = build_interface(*b.mesh, b.surface);
        }
        if (!first) {
            const Index da = static_cast<Index>(ia.chords.size()) - last_chords_a;
            const Index db = static_cast<Index>(ib.chords.size()) - last_chords_b;
            (da > 0 ? rep.inserted_a : rep.extracted_a) += std::abs(da);
            (db > 0 ? rep.inserted_b : rep.extracted_b) += std::abs(db);
        }
        last_chords_a = static_cast<Index>(ia.chords.size());
        last_chords_b = static_cast<Index>(ib.chords.size());
        Pairing P = pair_chords(*a.mesh, ia, *b.mesh, ib, rep.delta, rep.gamma, structured,
                                a.modifiable ? nullptr : &kept_a, b.modifiable ? nullptr : &kept_b);
        pairing_seconds += std::chrono::duration<double>(Clock::now() - tp).count();
        if (first) {
            rep.pairs_initial = P.strict;
            rep.pairs_relaxed = static_cast<Index>(P.pairs.size());
            first_unpaired = P.un_a.size() + P.un_b.size();
            // (On two mapped faces chords go two at a time through one layer sheet, a family
            // through each: a layer diced thin for a chord that goes alone made the weakest
            // hexes, 0.31-0.33 where without it 0.57.)
            a.layers_wanted = structured ? 1 : static_cast<int>(P.un_a.size()) + 2;
            b.layers_wanted = structured ? 1 : static_cast<int>(P.un_b.size()) + 2;
            stall_after = std::max(32, 2 * static_cast<int>(first_unpaired));
            // On two mapped faces, a side that can only give its unpaired chords up (the other
            // may not change) and is not changed through extracts each through a layer sheet
            // of its own (Figure 17), a layer of the interface's quads diced or pillowed in for
            // it. More of them than the region has layers make it a stack of thin layers with
            // sheared transitions (the stiffener giving up 14 chords at depth 2: 5,220 hexes
            // to 12,684, at 0.017; 140 x 140 giving up 80: 78 s, and no match). Such an attempt
            // stops at once; the next, deeper, takes the sheets out whole. A paved side fares
            // no better so (bench/paved.sh: two such attempts matched, at 0.02 and 0.03; a
            // paved face of 1,838 quads against 30 x 30 pillowed layer sheets of 7,000 hexes
            // for over 17 minutes), so it stops too when a deeper attempt follows (one attempt
            // asked for, within the region, is made as asked).
            for (Side* t : {&a, &b}) {
                const Side& other = t == &a ? b : a;
                const auto& un = t == &a ? P.un_a : P.un_b;
                const std::size_t need =
                    structured ? layer_sheets_needed(t == &a ? ia : ib, un) : un.size();
                if ((structured || deeper_follows) && t->modifiable && !other.modifiable &&
                    !t->changed_through() && static_cast<int>(need) > region_layers(*t, o)) {
                    thinned_locally = t->name;
                    stalled = true;
                }
            }
            // Against a paved face, a side that changes alone, through, first takes that face
            // whole; if that is done as asked, the next round pairs every chord. (A paved side
            // against a mapped one is not asked to: the rounds take the mapped structure well,
            // bench/paved.sh.)
            Side& t = o.modify == Modify::a ? a : b;
            const std::size_t logged = result.operations.size();
            const bool other_paved = (&t == &a ? rep.irregular_b : rep.irregular_a) > 0;
            // The chords that cross most go first; if that is taken back, the face's order.
            auto take = [&] {
                const InterfaceMesh& other = &t == &a ? ib : ia;
                if (take_every_chord(t, other, o, rep, result.operations, true))
                    return true;
                const std::string crossed_first = rep.took_every_chord_refusal;
                if (take_every_chord(t, other, o, rep, result.operations, false)) {
                    rep.took_every_chord_refusal.clear();
                    return true;
                }
                rep.took_every_chord_refusal =
                    "most crossed chords first: " + crossed_first +
                    "; in the other face's order: " + rep.took_every_chord_refusal;
                return false;
            };
            if (o.take_the_other_face && other_paved && o.modify != Modify::both &&
                t.changed_through() && (!P.un_a.empty() || !P.un_b.empty()) && take()) {
                ops_done += static_cast<int>(result.operations.size() - logged);
                rep.took_every_chord = true;
                InterfaceMesh& now = &t == &a ? ia : ib;
                now = build_interface(*t.mesh, t.surface);
                (&t == &a ? last_chords_a : last_chords_b) = static_cast<Index>(now.chords.size());
                continue;
            }
        }
        if (last_dice && P.un_a.size() + P.un_b.size() >= last_dice->unpaired_before) {
            count_fruitless(*last_dice);
            last_dice.reset(); // (not counted again when its copy is extracted next)
        }
        previous_dice = std::move(last_dice);
        last_dice.reset();
        if (const std::size_t un = P.un_a.size() + P.un_b.size(); un < fewest) {
            fewest = un;
            ops_at_fewest = ops_done;
        } else if (o.max_operations <= 0 && ops_done - ops_at_fewest >= stall_after) {
            stalled = true;
        }
        bool forced = false; // every chord is paired, but one is given up for its crossings
        if (P.un_a.empty() && P.un_b.empty()) {
            // Every chord is paired. Where two chords cross differently from their partners,
            // a chord of a side that may change is given up (extracted) and taken again from
            // its partner, as if it were unpaired.
            for (Side* t : {&a, &b}) {
                if (forced || !t->modifiable || (o.modify == Modify::both && t->name != primary))
                    continue;
                const InterfaceMesh& it = t == &a ? ia : ib;
                // Of the chords crossing differently, the one given up so the fewest times
                // before (the most mismatched first): taken again from its partner, a chord
                // often crosses as it did (the chords it crosses wrongly are what differs, such
                // as a paved chord turning a corner to end on the wrong side), so then those go.
                int chosen = -1, chosen_times = 0, most = -1;
                for (int c : crossing_mismatches(ia, ib, P, t->name)) {
                    const IChord& ch = it.chords[static_cast<std::size_t>(c)];
                    if (is_stuck(t->name, ch))
                        continue;
                    const int times = times_near(given_up, t->name, ch, rep.delta);
                    if (most < 0)
                        most = c;
                    if (chosen < 0 || times < chosen_times) {
                        chosen = c;
                        chosen_times = times;
                    }
                    if (times == 0)
                        break;
                }
                if (chosen >= 0) {
                    const IChord& ch = it.chords[static_cast<std::size_t>(chosen)];
                    given_up.push_back(
                        {t->name, ch.polyline, PolylineDistance(ch.polyline), "given up"});
                    (t == &a ? P.un_a : P.un_b).push_back(chosen);
                    forced = true;
                    ++rep.crossing_give_ups;
                    rep.crossing_give_ups_in_turn += chosen != most;
                }
            }
            if (!forced)
                break;
        }
        progress("matching chords",
                 first_unpaired ? std::min(0.99, double(ops_done) / double(first_unpaired)) : 0);
        const auto to = Clock::now();
        bool progressed = false;
        // First the aligned families: dice where a chord faces a run of unpaired ones.
        for (Side* t : {&a, &b}) {
            if (progressed || out_of_ops())
                break;
            if (!t->modifiable || (o.modify == Modify::both && t->name != primary))
                continue;
            const InterfaceMesh& it = t == &a ? ia : ib;
            const auto plans = dice_plans(P, t->name, 1.5 * it.mean_edge);
            std::vector<DicePlan> global;
            // The one chord left on the other side, between paved faces: a dice copies the
            // chord it dices, with its crossings, so only a chord crossing as that one must is
            // diced for it.
            std::optional<Crossings> wanted;
            if (const auto& un_other = t == &a ? P.un_b : P.un_a;
                paved_both && (t == &a ? P.un_a : P.un_b).empty() && un_other.size() == 1)
                wanted =
                    crossings_for(t == &a ? ib : ia, un_other.front(), t == &a ? 'B' : 'A', it, P);
            const ChordsThrough through_it = wanted ? chords_through(it) : ChordsThrough{};
            // On two mapped faces every planned dice is done in this round: the plans' sheets
            // are distinct (each unpaired chord is given to one pair), and a dice's copies pair
            // with the run it was planned for. (A plate of 100 x 100 quads against 140 x 140 took
            // 80 rounds of pairing, one per dice, 1.8 s of its 2.4 s.) A chord whose first edge
            // a dice of this round has split shares that sheet: it was diced with it. Elsewhere
            // one dice per round: on a paved face the copies may pair with nothing, which the
            // next pairing shows.
            bool diced = false;
            for (const DicePlan& d : plans) {
                if (wanted && !crosses_as(it, through_it, d.chord, *wanted))
                    continue;
                // (The copies of a fruitless dice lie within gamma of the chord it copied.)
                if (!o.repeat_fruitless_dice && t->changed_through() && !fruitless.empty() &&
                    near_one_of(fruitless, t->name, it.chords[d.chord], rep.gamma))
                    continue;
                if (diced && first_edge_gone(*t->mesh, it.chords[d.chord]))
                    continue;
                const Index before = t->mesh->num_live_hexes();
                Attempt at = dice_chord(*t, it, d.chord, d.copies, o);
                if (!at.done) {
                    if (at.refusal == not_local)
                        global.push_back(d);
                    // (As the progress rule: only with the automatic operation limit.)
                    if (at.refusal == too_thin && o.max_operations <= 0) {
                        stalled = diced_thin = true;
                        break;
                    }
                    continue;
                }
                ++rep.operations[at.kind];
                result.operations.push_back(
                    {at.kind, t->name, at.detail, before, t->mesh->num_live_hexes()});
                ++ops_done;
                progressed = true;
                if (!diced)
                    last_dice =
                        Diced{t->name, it.chords[d.chord].polyline, P.un_a.size() + P.un_b.size()};
                diced = true;
                if (!structured || out_of_ops())
                    break;
            }
            if (progressed || out_of_ops())
                break;
            auto strips = strip_plans(P, it, global, t->name);
            std::stable_sort(strips.begin(), strips.end(),
                             [](const auto& x, const auto& y) { return x.size() < y.size(); });
            // Nodes of strips pillowed in this round (interface nodes: ids from before them).
            std::vector<char> touched(static_cast<std::size_t>(t->mesh->num_nodes()), 0);
            auto apart = [&](const std::vector<int>& strip, const std::vector<char>& near) {
                for (int qi : strip)
                    for (Index v : it.quads[qi])
                        if (near[v])
                            return false;
                return true;
            };
            // Strips apart from each other do not disturb each other: all are done in this round.
            auto touch = [&](const std::vector<int>& strip, std::vector<char>& near) {
                for (int qi : strip)
                    for (Index v : it.quads[qi])
                        near[v] = 1;
                // ... including the nodes next to them, which the pillow may have copied.
                for (int qi : strip)
                    for (int k = 0; k < 4; ++k) {
                        const auto& qs =
                            it.edge_quads.at(edge_key(it.quads[qi][k], it.quads[qi][(k + 1) % 4]));
                        for (int nq : qs)
                            if (nq >= 0)
                                for (Index v : it.quads[nq])
                                    near[v] = 1;
                    }
            };
            // The shrink set of a strip, unless it reaches the cut.
            auto shrink_of = [&](const std::vector<int>& strip) {
                auto shrink = behind(*t->mesh, it, strip, o.depth);
                for (Index sh : shrink)
                    for (Index v : t->mesh->hex(sh))
                        if (t->is_cut(v))
                            return std::vector<Index>{};
                return shrink;
            };
            // The pillows of the strips this round does if every one succeeds, planned first, on
            // two threads (planning only reads the mesh; it is most of a pillow's cost). A plan
            // made ahead is done only if the pillows done before it in the round, each without
            // smoothing, left what it read as it was; otherwise the strip is planned again.
            std::vector<std::optional<ops::PillowPlan>> ahead(strips.size());
            {
                std::vector<char> would = touched;
                std::vector<std::pair<std::size_t, std::vector<Index>>> todo;
                for (std::size_t i = 0; i < strips.size(); ++i)
                    if (apart(strips[i], would))
                        if (auto shrink = shrink_of(strips[i]); !shrink.empty()) {
                            todo.emplace_back(i, std::move(shrink));
                            touch(strips[i], would);
                        }
                auto plan_every_other = [&](std::size_t from) {
                    for (std::size_t k = from; k < todo.size(); k += 2)
                        ahead[todo[k].first] = ops::plan_pillow(*t->mesh, todo[k].second);
                };
                if (todo.size() >= 2) {
                    auto other = std::async(std::launch::async, plan_every_other, 1);
                    plan_every_other(0);
                    other.get();
                }
            }
            ops::PillowsDone done; // this round's pillows
            // Whether the plans ahead may be stale: a pillow was smoothed, or done and undone
            // (refused for an inverted hex; the undo may list the hexes at a node in another
            // order, and plans number their new nodes in that order).
            bool stale = false;
            for (std::size_t i = 0; i < strips.size(); ++i) {
                const auto& strip = strips[i];
                if (!apart(strip, touched))
                    continue;
                const auto shrink = shrink_of(strip);
                if (shrink.empty())
                    continue;
                std::optional<ops::PillowPlan> plan;
                if (ahead[i] && !stale && ahead[i]->shrink() == shrink &&
                    done.still_good(*t->mesh, *ahead[i]))
                    plan = std::move(ahead[i]);
                else
                    plan = ops::plan_pillow(*t->mesh, shrink);
                int tries = 0;
                const Index before = t->mesh->num_live_hexes();
                auto r = carry(o, [&](const OpOptions& x) {
                    // (Tried again after an undo: planned again, as the undo may have listed the
                    // hexes at a node in another order.)
                    if (tries++ > 0)
                        plan = ops::plan_pillow(*t->mesh, shrink);
                    return ops::pillow(*t->mesh, *plan, x);
                });
                stale = stale || tries > 1 || (!r && r.refusal->inverted);
                if (!r)
                    continue;
                done.record(*t->mesh, r);
                ++rep.operations["pillow"];
                result.operations.push_back(
                    {"pillow", t->name,
                     "strip of " + std::to_string(strip.size()) +
                         " quads, for two chords (dicing would leave the region)",
                     before, t->mesh->num_live_hexes()});
                ++ops_done;
                progressed = true;
                touch(strip, touched);
            }
        }
        if (!progressed && !out_of_ops()) {
            // Each unpaired chord with the operations to try, in order (rules 3.a.i-iv): when
            // both sides may change, the coarser side takes insertions and gives up its own
            // unpaired chords by extraction first. Insertions are done before extractions, so
            // a side is never thinned out before it has received the other side's chords.
            struct Todo {
                char side;
                int chord;
                std::vector<char> order;
            };
            std::vector<Todo> todo;
            auto plan = [&](char sname, int ci) {
                const Side& x = sname == 'A' ? a : b;
                const Side& y = sname == 'A' ? b : a;
                const InterfaceMesh& ix = sname == 'A' ? ia : ib;
                const InterfaceMesh& iy = sname == 'A' ? ib : ia;
                const IChord& c = ix.chords[ci];
                const double dens_x =
                    double(ix.quads.size()) / double(sname == 'A' ? quads_a0 : quads_b0);
                const double dens_y =
                    double(iy.quads.size()) / double(sname == 'A' ? quads_b0 : quads_a0);
                const bool can_insert = y.modifiable && !c.closed;
                // Rule 3.a.iii steers a thinned-out side towards insertions; where there can be
                // none (the other side may not change, or the chord is closed), extraction is
                // the only way left, and the density bound does not take it away.
                const bool can_extract =
                    x.modifiable && (dens_x > o.min_density_ratio || !can_insert);
                bool extract_first = can_extract && dens_y >= o.max_density_increase;
                if (x.modifiable && y.modifiable && x.name == primary)
                    extract_first = can_extract;
                Todo t{sname, ci, {}};
                for (char op : extract_first ? std::array{'x', 'i'} : std::array{'i', 'x'})
                    if ((op == 'i' && can_insert) || (op == 'x' && can_extract))
                        t.order.push_back(op);
                todo.push_back(std::move(t));
            };
            // The redirection of chord ci of side x (named sname) at a crossing with another
            // chord of its side (see its use below). Each column collapse is tried with what
            // follows it: the pairing of the chords it leaves, and the extraction of one of
            // them that is still unpaired. The best (fewest unpaired chords after both) is
            // done, if it leaves fewer than now.
            auto redirect = [&](Side& x, char sname, int ci) {
                const InterfaceMesh& ix = sname == 'A' ? ia : ib;
                const auto& un = sname == 'A' ? P.un_a : P.un_b;
                const std::size_t unpaired = P.un_a.size() + P.un_b.size();
                EditableMesh& m = *x.mesh;
                const auto& mine = ix.chords[static_cast<std::size_t>(ci)].quads;
                // The column under interface quad qi of I must go through to another boundary
                // surface: not reach the cut, nor come back to the interface (a column that
                // runs into a pillowed layer follows it and turns up again).
                auto column_goes_through = [&](const InterfaceMesh& I, int qi) {
                    const Quad& q = I.quads[static_cast<std::size_t>(qi)];
                    Index hc = I.hexes[static_cast<std::size_t>(qi)];
                    int f = m.local_face(hc, q);
                    for (int d = 0; d < 4096; ++d) {
                        if (touches_cut(x, hc))
                            return false;
                        const Quad back = m.face_nodes(hc, hex::opposite_face(f));
                        const Index next = other_hex(m, hc, back);
                        if (next < 0) {
                            for (Index v : back)
                                if (!on_surface(m, v, x.surface))
                                    return true;
                            return false;
                        }
                        f = m.local_face(next, back);
                        hc = next;
                        if (f < 0)
                            return false;
                    }
                    return false;
                };
                auto collapse = [&](const Quad& q, int dg) {
                    return carry(o, [&](const OpOptions& opt) {
                        return ops::collapse_column(m, q, q[dg], q[dg + 2], opt);
                    });
                };
                auto extract = [&](const std::array<Index, 2>& e) {
                    return carry(o, [&](const OpOptions& opt) {
                        return ops::extract_sheet(m, e[0], e[1], opt);
                    });
                };
                // Extracts the first chord of side x left unpaired by the pairing of nx whose
                // sheet is local and goes; its edge, or {-1, -1}.
                auto extract_one = [&](const InterfaceMesh& nx, const Pairing& np) {
                    for (int k : sname == 'A' ? np.un_a : np.un_b) {
                        const auto e = nx.chords[static_cast<std::size_t>(k)].edges.front();
                        if (!local_sheet(x, e[0], e[1]).stopped && extract(e))
                            return e;
                    }
                    return std::array<Index, 2>{-1, -1};
                };
                auto repair = [&]() {
                    const InterfaceMesh nx = build_interface(m, x.surface);
                    Pairing np =
                        sname == 'A'
                            ? pair_chords(*a.mesh, nx, *b.mesh, ib, rep.delta, rep.gamma,
                                          structured, nullptr, b.modifiable ? nullptr : &kept_b)
                            : pair_chords(*a.mesh, ia, *b.mesh, nx, rep.delta, rep.gamma,
                                          structured, a.modifiable ? nullptr : &kept_a, nullptr);
                    return std::pair{nx, np};
                };
                // The column collapses of a choice (each a quad's nodes and the diagonal whose
                // two nodes merge), in order, then the extraction of a chord through `extracted`.
                struct Choice {
                    std::vector<std::pair<Quad, int>> collapses;
                    bool beside = false; // the collapses clear the way beside chord ci
                    std::array<Index, 2> extracted{-1, -1};
                    std::size_t unpaired = 0;
                };
                std::optional<Choice> best;
                // The unpaired chords first, then the paired ones: a collapse with a paired
                // chord gives it a new half too, but the pairing after it says whether that is
                // worse.
                std::vector<int> others(un.begin(), un.end());
                for (int k = 0; k < static_cast<int>(ix.chords.size()); ++k)
                    if (std::find(un.begin(), un.end(), k) == un.end())
                        others.push_back(k);
                for (int other : others) {
                    if (other == ci)
                        continue;
                    const auto& theirs = ix.chords[static_cast<std::size_t>(other)].quads;
                    for (int qi : mine) {
                        if (std::find(theirs.begin(), theirs.end(), qi) == theirs.end() ||
                            !column_goes_through(ix, qi))
                            continue;
                        const Quad& q = ix.quads[static_cast<std::size_t>(qi)];
                        for (int dg : {0, 1}) {
                            if (ops::check_collapse(m, q, q[dg], q[dg + 2]))
                                continue;
                            m.begin_edit();
                            if (collapse(q, dg)) {
                                auto [nx, np] = repair();
                                Choice c{
                                    {{q, dg}}, false, {-1, -1}, np.un_a.size() + np.un_b.size()};
                                if (c.unpaired > 0) {
                                    c.extracted = extract_one(nx, np);
                                    if (c.extracted[0] >= 0) {
                                        auto [nx2, np2] = repair();
                                        c.unpaired = np2.un_a.size() + np2.un_b.size();
                                    }
                                }
                                if (c.unpaired < unpaired && (!best || c.unpaired < best->unpaired))
                                    best = std::move(c);
                            }
                            m.rollback();
                        }
                    }
                }
                // A node beside the chord with only one quad off it (where the chord bends round
                // a node of valence 3) keeps only that quad when the sheet goes: on the side, if
                // the chord runs along it, where the quad is flattened (three of its corners on
                // one curve). Collapsing that quad's column, the node with its opposite corner,
                // gives the node the other's quads. The next node may then be left so: each
                // time the extraction is refused for a hex, the lone quad at that hex is
                // collapsed so, up to four, until the chord's sheet goes.
                const auto e = ix.chords[static_cast<std::size_t>(ci)].edges.front();
                std::vector<std::pair<Quad, int>> done;
                std::function<bool(int)> clear = [&](int levels) {
                    const auto r = extract(e);
                    if (r)
                        return true;
                    if (levels == 0 || !r.refusal->inverted || r.refusal->elements.empty())
                        return false;
                    const Index bad = r.refusal->elements.front();
                    if (bad < 0 || bad >= m.num_hex_slots() || !m.alive(bad))
                        return false;
                    const InterfaceMesh nx = build_interface(m, x.surface);
                    const IChord* c = chord_through(nx, e);
                    if (!c)
                        return false;
                    for (const auto& [qi, corner] : lone_quads(nx, c->quads)) {
                        const Quad q = nx.quads[static_cast<std::size_t>(qi)];
                        const int dg = corner % 2;
                        const Hex& hq = m.hex(nx.hexes[static_cast<std::size_t>(qi)]);
                        const bool at_bad = std::any_of(hq.begin(), hq.end(), [&](Index v) {
                            return m.local_corner(bad, v) >= 0;
                        });
                        if (!at_bad || !column_goes_through(nx, qi) ||
                            ops::check_collapse(m, q, q[dg], q[dg + 2]))
                            continue;
                        m.begin_edit();
                        if (collapse(q, dg)) {
                            done.emplace_back(q, dg);
                            if (clear(levels - 1)) {
                                m.commit();
                                return true;
                            }
                            done.pop_back();
                        }
                        m.rollback();
                    }
                    return false;
                };
                // The chord goes then, as rules 3.a.i-ii ask, even if the collapses leave more
                // chords unpaired than before (they re-route the chords through the collapsed
                // quads, which may then pair otherwise): only when no redirection leaves fewer,
                // and the run's stall limit still ends a run that goes round in circles.
                if (!best && !local_sheet(x, e[0], e[1]).stopped) {
                    m.begin_edit();
                    if (clear(4) && !done.empty())
                        best = Choice{done, true, e, 0};
                    m.rollback();
                }
                if (!best)
                    return false;
                // Done again as found (the same edits of the same mesh), as one edit.
                std::vector<MatchOperation> steps;
                m.begin_edit();
                for (const auto& [q, dg] : best->collapses) {
                    const Index before = m.num_live_hexes();
                    if (!collapse(q, dg)) {
                        m.rollback();
                        return false;
                    }
                    steps.push_back({"column_collapse", x.name,
                                     best->beside
                                         ? "beside a chord that could not be extracted, where it "
                                           "bends round a node, so that its sheet can go"
                                         : "where a chord that could not be extracted crosses "
                                           "another, redirecting its sheet",
                                     before, m.num_live_hexes()});
                }
                const Index before = m.num_live_hexes();
                if (best->extracted[0] >= 0) {
                    if (extract(best->extracted))
                        steps.push_back({"extract", x.name,
                                         best->beside ? "the chord that could not be extracted"
                                                      : "a chord left unpaired by the redirection",
                                         before, m.num_live_hexes()});
                    else if (best->beside) {
                        m.rollback();
                        return false;
                    }
                }
                m.commit();
                for (MatchOperation& step : steps) {
                    ++rep.operations[step.kind];
                    result.operations.push_back(std::move(step));
                    ++ops_done;
                }
                return true;
            };
            for (int i : P.un_a)
                plan('A', i);
            for (int j : P.un_b)
                plan('B', j);
            std::vector<std::pair<char, int>> refused; // chords whose extraction was refused
            std::stable_sort(todo.begin(), todo.end(), [](const Todo& p, const Todo& q) {
                const char fp = p.order.empty() ? 'z' : p.order.front();
                const char fq = q.order.empty() ? 'z' : q.order.front();
                return fp < fq; // 'i' before 'x'
            });
            // On two mapped faces, once a side changed through has given up a chord, its
            // other chords to give up go in the same round: their sheets go whole and are
            // distinct, so each extraction leaves the others as they were. (A 140 x 140 face
            // giving up 80 chords took 80 rounds of pairing, 2.3 s of its 3.5 s.) A chord whose
            // first edge an extraction of this round has taken away waits for the next round.
            char batch = 0;
            for (const Todo& t : todo) {
                const char sname = t.side;
                Side& x = sname == 'A' ? a : b;
                Side& y = sname == 'A' ? b : a;
                const InterfaceMesh& ix = sname == 'A' ? ia : ib;
                const IChord& c = ix.chords[t.chord];
                const bool extractable =
                    x.modifiable && std::find(t.order.begin(), t.order.end(), 'x') != t.order.end();
                if (is_stuck(sname, c)) {
                    if (extractable)
                        refused.emplace_back(sname, t.chord);
                    continue;
                }
                // Logs an operation done on side s, which had `before` live hexes and the log
                // `logged` entries when it began. A local extraction logs the steps that made
                // it local (a layer sheet, the column collapse) first; it starts from where
                // they left the side.
                auto record = [&](const Side& s, const Attempt& at, Index before,
                                  std::size_t logged, const std::string& detail) {
                    if (result.operations.size() > logged)
                        before = result.operations.back().hexes_after;
                    ++rep.operations[at.kind];
                    result.operations.push_back(
                        {at.kind, s.name, detail, before, s.mesh->num_live_hexes()});
                    ++ops_done;
                    progressed = true;
                };
                if (batch) {
                    if (sname != batch || t.order.empty() || t.order.front() != 'x' ||
                        first_edge_gone(*x.mesh, c))
                        continue;
                    const Index before = x.mesh->num_live_hexes();
                    const std::size_t logged = result.operations.size();
                    Attempt at = extract_chord(x, ix, c, o, rep, result.operations);
                    if (at.done)
                        record(x, at, before, logged, at.detail);
                    if (out_of_ops())
                        break;
                    continue;
                }
                const auto& order = t.order;
                std::string why;
                char done = 0;
                for (char op : order) {
                    const Index before = (op == 'i' ? y : x).mesh->num_live_hexes();
                    const std::size_t logged = result.operations.size();
                    std::optional<Crossings> cross;
                    if (op == 'i' && paved_both)
                        cross = crossings_for(ix, t.chord, sname, sname == 'A' ? ib : ia, P);
                    std::vector<ChordInTheWay> way;
                    // On two mapped faces, the side's other chords of this round to extract:
                    // one may go with it (extract_pair()). (On a paved face the chords wind and
                    // cross too much for it: bench/paved.sh at depth 2 matched no more pairs.)
                    std::vector<const IChord*> partners;
                    if (op == 'x' && structured)
                        for (const Todo& u : todo)
                            if (u.side == sname && u.chord != t.chord &&
                                std::find(u.order.begin(), u.order.end(), 'x') != u.order.end() &&
                                !is_stuck(sname, ix.chords[u.chord]))
                                partners.push_back(&ix.chords[u.chord]);
                    Attempt at = op == 'i'
                                     ? insert_chord(y, c.polyline, o, rep.delta, rep.gamma,
                                                    cross ? &*cross : nullptr, &way)
                                     : extract_chord(x, ix, c, o, rep, result.operations, partners);
                    if (cross) {
                        const PolylineDistance dc(c.polyline);
                        std::erase_if(blocked, [&](const Blocked& k) {
                            return k.side == y.name && chord_gap(k.partner, k.distance, c.polyline,
                                                                 dc, rep.delta) < rep.delta;
                        });
                        if (!way.empty())
                            blocked.push_back(
                                {y.name, c.polyline, PolylineDistance(c.polyline), std::move(way)});
                    }
                    if (!at.done) {
                        why += std::string(why.empty() ? "" : "; ") +
                               (op == 'i' ? "insertion into " : "extraction from ") +
                               (op == 'i' ? y.name : x.name) + ": " + at.refusal;
                        continue;
                    }
                    record(op == 'i' ? y : x, at, before, logged, at.detail);
                    done = op;
                    break;
                }
                if (progressed && done == 'x' && structured && x.changed_through() &&
                    !out_of_ops()) {
                    batch = sname;
                    continue;
                }
                if (progressed)
                    break;
                // Its sheet cannot go, but a neighbour's in the same family may: the chords of
                // a family are aligned in order, so giving up the chord next to it leaves this
                // one to pair in its place (a chord along the boundary row of a paved face,
                // whose own extraction would flatten a hex against the side, has such a
                // neighbour further in). Only on a side changed through, where sheets go whole:
                // locally, the neighbour's extraction is as hard as the chord's, and costly.
                if (!why.empty() && extractable && x.changed_through()) {
                    for (const auto& seq : P.sequences) {
                        std::size_t k = 0;
                        while (k < seq.size() && (sname == 'A' ? seq[k].a : seq[k].b) != t.chord)
                            ++k;
                        if (k == seq.size())
                            continue;
                        for (const std::size_t n : {k + 1, k - 1}) {
                            if (progressed || n >= seq.size())
                                continue;
                            const int nc = sname == 'A' ? seq[n].a : seq[n].b;
                            if (nc < 0 || is_stuck(sname, ix.chords[nc]))
                                continue;
                            const Index before = x.mesh->num_live_hexes();
                            const std::size_t logged = result.operations.size();
                            Attempt at =
                                extract_chord(x, ix, ix.chords[nc], o, rep, result.operations);
                            if (!at.done)
                                continue;
                            record(x, at, before, logged,
                                   at.detail + ", next to a chord that could not go");
                            // A copy of the last round's dice, taken out again: the dice that
                            // made it was fruitless too, although its copies paired for a
                            // round. (Else the two follow each other until the attempt stops:
                            // the paved face of 1,838 quads against 30 x 30 did so 29 times,
                            // ending with 19 chords left.)
                            if (previous_dice && previous_dice->side == sname) {
                                const PolylineDistance dn(ix.chords[nc].polyline);
                                if (chord_gap(previous_dice->polyline,
                                              PolylineDistance(previous_dice->polyline),
                                              ix.chords[nc].polyline, dn, rep.gamma) < rep.gamma) {
                                    count_fruitless(*previous_dice);
                                    previous_dice.reset();
                                }
                            }
                        }
                        break;
                    }
                    if (progressed)
                        break;
                }
                if (!why.empty() && extractable)
                    refused.emplace_back(sname, t.chord);
                if (why.empty())
                    why = std::string("neither side that may change can take it (--modify ") +
                          modify_name(o.modify) + ")";
                stuck.push_back({sname, c.polyline, PolylineDistance(c.polyline), why});
            }
            // Section 4: "If extraction of a sheet is required that would result in invalid
            // geometric associativity, this sheet can be redirected before the extraction using
            // a column collapse". Once nothing else goes, each chord whose extraction was refused
            // is tried so, where it crosses another chord of its side (an unpaired one first)
            // and the column under the crossing goes through to another boundary surface:
            // collapsing that column joins each half of the one to a half of the other (Figure
            // 8), so an L-shaped chord of a paved face and one crossing it can become a straight
            // chord that pairs and one that can go. (Locally, a column from the interface ends
            // at the region's cut, so this is for a side changed through.)
            for (const auto& [sname, ci] : refused) {
                if (progressed || out_of_ops())
                    break;
                progressed = redirect(sname == 'A' ? a : b, sname, ci);
            }
        }
        op_seconds += std::chrono::duration<double>(Clock::now() - to).count();
        if (!progressed) {
            // What kept a chord paired but crossing differently from crossing as its partner
            // does, when it was last taken in again: said in its reason, and listed.
            auto in_the_way = [&](UnmatchedChord& u) {
                const InterfaceMesh& iu = u.side == 'A' ? ia : ib;
                const InterfaceMesh& ip = u.side == 'A' ? ib : ia;
                int partner = -1;
                for (const auto& [i, j] : P.pairs)
                    if ((u.side == 'A' ? i : j) == u.chord)
                        partner = u.side == 'A' ? j : i;
                if (partner < 0)
                    return;
                const auto& pp = ip.chords[static_cast<std::size_t>(partner)].polyline;
                const PolylineDistance dp(pp);
                for (const Blocked& k : blocked) {
                    if (k.side != u.side ||
                        !(chord_gap(k.partner, k.distance, pp, dp, rep.delta) < rep.delta))
                        continue;
                    std::string said;
                    for (ChordInTheWay w : k.way) {
                        const PolylineDistance dw(w.polyline);
                        w.chord = -1; // (its index now)
                        for (int c = 0; c < static_cast<int>(iu.chords.size()); ++c) {
                            const auto& pc = iu.chords[static_cast<std::size_t>(c)].polyline;
                            if (chord_gap(pc, PolylineDistance(pc), w.polyline, dw, rep.delta) <
                                rep.delta)
                                w.chord = c;
                        }
                        said += std::string(said.empty() ? "" : "; ") +
                                (w.chord >= 0
                                     ? "chord " + std::to_string(w.chord) + " of " + u.side
                                     : std::string("a chord of ") + u.side + " since changed") +
                                ", from " + fmt(w.polyline.front()) + " to " +
                                fmt(w.polyline.back()) +
                                (w.crossed ? ": every edge string between the partner's ends "
                                             "crosses it, and the partner crosses nothing "
                                             "paired with it"
                                           : ": the partner crosses its partner, but no edge "
                                             "string crosses it in the same order");
                        u.in_the_way.push_back(std::move(w));
                    }
                    u.reason += ". In its way when it was last taken in again: " + said;
                    break;
                }
            };
            std::string list;
            for (int i : P.un_a)
                rep.unmatched.push_back({'A', i, ia.chords[i].polyline, "", {}});
            for (int j : P.un_b)
                rep.unmatched.push_back({'B', j, ib.chords[j].polyline, "", {}});
            for (auto& u : rep.unmatched) {
                const IChord& c = (u.side == 'A' ? ia : ib).chords[u.chord];
                for (const Marked& s : stuck)
                    if (s.side == u.side) {
                        const PolylineDistance dc(c.polyline);
                        if (chord_gap(s.polyline, s.distance, c.polyline, dc, rep.delta) <
                            rep.delta)
                            u.reason = s.reason;
                    }
                if (!u.reason.empty())
                    continue;
                const std::string since = std::to_string(ops_done - ops_at_fewest);
                if (forced) {
                    u.reason = "paired, but it crosses the other chords differently from its "
                               "partner (the two quad meshes would differ), and giving it up and "
                               "taking it again from its partner has not made them agree";
                    if (stalled && fewest == 0)
                        u.reason += " (every chord was paired " + since + " operations ago)";
                    in_the_way(u);
                } else if (ops_done >= max_ops) {
                    u.reason = "operation limit reached";
                } else if (thinned_locally == u.side) {
                    u.reason = "giving up " +
                               std::to_string(u.side == 'A' ? P.un_a.size() : P.un_b.size()) +
                               " chords within " +
                               std::to_string(region_layers(u.side == 'A' ? a : b, o)) +
                               " layers (depth " + std::to_string(o.depth) +
                               " + 3) would take a layer sheet each (Figure 17), more layers "
                               "than the region has: its sheets must go whole, deeper";
                } else if (diced_thin) {
                    u.reason = "no progress: a sheet diced again and again, its copies pairing "
                               "with nothing, would be diced into copies thinner than " +
                               fmt(min_diced_edge) + " of the interface's mean edge";
                } else if (stalled) {
                    u.reason = "no progress: the last " + since + " operations left at least " +
                               std::to_string(fewest) + " chord(s) unpaired";
                } else {
                    u.reason = "not attempted";
                }
            }
            rep.seconds_total = std::chrono::duration<double>(Clock::now() - t_start).count();
            throw MatchError(
                "the interface cannot be matched: " + std::to_string(rep.unmatched.size()) +
                    " chord(s) remain unpaired after " + std::to_string(ops_done) + " operation(s)",
                rep, result.operations);
        }
    }
    rep.seconds.emplace_back("pairing", pairing_seconds);
    rep.seconds.emplace_back("operations", op_seconds);
    t_step = Clock::now();

    // Step 6: identical quad meshes, then snap, smooth and merge.
    progress("checking the interfaces", 0.99);
    auto map = identical(*a.mesh, ia, *b.mesh, ib);
    if (!map) {
        for (std::size_t i = 0; i < ia.chords.size(); ++i)
            rep.unmatched.push_back({'A',
                                     static_cast<Index>(i),
                                     ia.chords[i].polyline,
                                     "every chord is paired but the quad meshes differ",
                                     {}});
        throw MatchError("the interface cannot be matched: every chord is paired, but the two "
                         "interface quad meshes are not identical (A has " +
                             std::to_string(ia.quads.size()) + " quads, B " +
                             std::to_string(ib.quads.size()) + ")",
                         rep, result.operations);
    }
    rep.quads_after = static_cast<Index>(ia.quads.size());
    std::unordered_map<Index, Index> b_to_a;
    std::unordered_map<Index, Vec3> moved_a, moved_b; // snap displacement per node
    for (const auto& [u, w] : *map) {
        b_to_a[w] = u;
        const Vec3 pa = a.mesh->point(u), pb = b.mesh->point(w);
        if (pa == pb)
            continue;
        if (o.modify == Modify::a) {
            a.mesh->move_node(u, pb);
            moved_a[u] = pb - pa;
            ++rep.nodes_moved_a;
        } else if (o.modify == Modify::b) {
            b.mesh->move_node(w, pa);
            moved_b[w] = pa - pb;
            ++rep.nodes_moved_b;
        } else {
            const Vec3 mid = 0.5 * (pa + pb);
            a.mesh->move_node(u, mid);
            b.mesh->move_node(w, mid);
            moved_a[u] = mid - pa;
            moved_b[w] = mid - pb;
            ++rep.nodes_moved_a;
            ++rep.nodes_moved_b;
        }
    }
    lap("snap");
    progress("smoothing", 0.995);
    if (o.smooth)
        for (Side* s : {&a, &b}) {
            if (!s->modifiable)
                continue;
            const auto nodes = near_interface(*s, s == &a ? ia : ib, o.depth + 2);
            SmoothOptions so;
            // The snap moves the interface nodes by up to an edge length where chords were
            // paired loosely (a paved interface against a mapped one) while the layers below
            // stay: the hexes under the interface are sheared. The move is carried down first:
            // on a side changed through, down the columns as it is (carry_down_columns()), else
            // (or if that leaves a worse hex) harmonically, by the smoothing.
            so.carry = s == &a ? &moved_a : &moved_b;
            if (s->changed_through() && carry_down_columns(*s->mesh, s == &a ? ia : ib, *so.carry))
                so.carry = nullptr;
            so.iterations = o.smooth_iterations;
            // A poor result is smoothed again, from other starts: below acceptable_quality, or,
            // with a looser pairing (whose match must keep the input's own minimum to end the
            // retries), below the input's minimum. (That is known once the second thread is
            // joined, which is otherwise left to run on while smoothing.) After a snap by more
            // than two edges, also below the input's minimum: such a snap (a graded side's
            // chords paired across its grading, 2.06 edges on a plate graded 1.08 against a
            // uniform one) shears the layers under the interface more than the guarded passes,
            // moving one node at a time, undo (0.904 there; 0.999 after the second starts). On
            // the benchmark the snap is 1.2 edges at most.
            auto input_min = [&] {
                outside();
                return rep.before.min_scaled_jacobian;
            };
            double farthest = 0;
            for (const auto& [v, d] : s == &a ? moved_a : moved_b)
                farthest = std::max(farthest, norm(d));
            const bool far_snap = farthest > 2 * std::min(ia.mean_edge, ib.mean_edge);
            so.retry_below = loosened   ? input_min()
                             : far_snap ? std::max(o.acceptable_quality, input_min())
                                        : o.acceptable_quality;
            so.threads = 2;     // (large regions only; the split is the same on any machine)
            so.patch_below = 1; // then around the worst hexes, while they are few and rise
            smooth(*s->mesh, nodes, so);
        }
    lap("smooth");
    progress("merging", 0.998);
    Outside& out = outside();
    // The regions' quality after, measured while they are spliced (both only read them).
    auto regions_after = std::async(std::launch::async, [&a, &b] {
        return std::pair{region_min_sj(*a.mesh), region_min_sj(*b.mesh)};
    });
    // The side that may not change goes first, as it was (its nodes and hexes keep their
    // numbers); with both free, A does.
    Splice sp;
    if (!b.modifiable) {
        std::unordered_map<Index, Index> a_to_b;
        for (const auto& [w, u] : b_to_a)
            a_to_b[u] = w;
        sp = splice(b, a, a_to_b, !one_model, std::move(out.started));
    } else {
        sp = splice(a, b, b_to_a, !one_model, std::move(out.started));
    }
    result.mesh = std::move(sp.mesh);
    result.origin = std::move(sp.origin);
    result.modified = std::move(sp.modified);
    result.left_out = sp.left_out;
    lap("merge");
    for (const char from : result.origin)
        (from == 'A' ? rep.after.elements_a : rep.after.elements_b)++;
    if (sp.left_out)
        (a.modifiable ? rep.after.elements_b : rep.after.elements_a) += sp.left_out->num_hexes();
    rep.after.elements = rep.after.elements_a + rep.after.elements_b;
    // Hexes outside the regions were copied unchanged; the regions' hexes are the edited meshes'.
    const auto [region_a, region_b] = regions_after.get();
    rep.after.min_a = or_zero(std::min(out.a.min, region_a));
    rep.after.min_b = or_zero(std::min(out.b.min, region_b));
    rep.after.min_scaled_jacobian = std::min(rep.after.min_a, rep.after.min_b);
    rep.conforming = true;
    lap("quality");
    rep.seconds_total = std::chrono::duration<double>(Clock::now() - t_start).count();
    progress("done", 1);
}

MatchResult run_match(const HexMesh& a_in, const HexMesh& b_in, const MatchOptions& o,
                      bool one_model, bool loosened, bool deeper_follows, bool& whole,
                      PreparedSide::Impl* ready = nullptr) {
    const auto t_start = Clock::now();
    MatchResult result;
    MatchReport& rep = result.report;
    rep.modify = o.modify;
    rep.depth = o.depth;
    rep.acceptable_quality = o.acceptable_quality;
    auto t_step = t_start;
    auto lap = [&](const std::string& step) {
        const auto now = Clock::now();
        rep.seconds.emplace_back(step, std::chrono::duration<double>(now - t_step).count());
        t_step = now;
    };
    if (o.progress)
        o.progress("reading surfaces", 0);
    Side a, b;
    // B made ahead, if it was made as this attempt would make it (its region, if cut out or
    // begun, as deep: with B's surface given, find_interface() keeps it).
    if (ready && (ready->input != &b_in || ready->modify != o.modify ||
                  ready->surface_option != o.surface_b ||
                  (ready->layers > 0 && ready->layers != region_layers(ready->side, o))))
        ready = nullptr;
    const bool b_cut = ready && ready->has_region;
    find_interface(a_in, b_in, o, a, b, rep, ready);
    rep.before.elements_a = a_in.num_hexes();
    rep.before.elements_b = b_in.num_hexes();
    rep.before.elements = a_in.num_hexes() + b_in.num_hexes();
    lap("surfaces");

    if (o.progress)
        o.progress("cutting out the interface regions", 0);
    build_region(a, region_layers(a, o));
    if (ready)
        ready->raise_at(3);
    if (!b_cut)
        build_region(b, region_layers(b, o));
    whole = true; // (deeper would change nothing)
    for (const Side* s : {&a, &b})
        whole = whole && (!s->modifiable || s->changed_through());
    const Side* fixed = !a.modifiable ? &a : !b.modifiable ? &b : nullptr;
    std::future<Outside> pending =
        std::async(std::launch::async, [&a, &b, fixed, &o, b_cut, ready] {
            Outside r{side_quality(a, false),
                      b_cut ? std::move(ready->outside_quality) : side_quality(b, false),
                      {}};
            if (fixed && r.a.bad.empty() && r.b.bad.empty()) {
                // Room for the other side: its input, and the region several times over.
                const Side& other = fixed == &a ? b : a;
                const auto grown = 4 * static_cast<Index>(other.region.size()) + 1024;
                r.started = verbatim(*fixed, other.input->num_hexes() + grown,
                                     other.input->num_points() + grown, o.copy_kept_side);
            }
            return r;
        });
    // The regions' own hexes are measured at once: matching edits them, so they must be valid.
    const SideQuality ra = side_quality(a, true),
                      rb = b_cut ? std::move(ready->region_quality) : side_quality(b, true);
    std::optional<Outside> outside;
    auto join = [&]() -> Outside& {
        if (!outside) {
            outside = pending.get();
            for (const auto& [s, in, out] :
                 {std::tuple{&a, &ra, &outside->a}, std::tuple{&b, &rb, &outside->b}}) {
                std::vector<Index> bad = in->bad;
                bad.insert(bad.end(), out->bad.begin(), out->bad.end());
                std::sort(bad.begin(), bad.end());
                refuse_invalid_hexes(bad, std::string(1, s->name));
            }
            rep.before.min_a = or_zero(std::min(ra.min, outside->a.min));
            rep.before.min_b = or_zero(std::min(rb.min, outside->b.min));
            rep.before.min_scaled_jacobian = std::min(rep.before.min_a, rep.before.min_b);
        }
        return *outside;
    };
    if (!ra.bad.empty() || !rb.bad.empty())
        join(); // refuses, naming every invalid hex, inside the regions or not
    lap("regions");
    // An invalid hex outside the regions is found late, but it is still what is reported.
    try {
        match_regions(a, b, o, one_model, loosened, deeper_follows, t_start, join, result);
    } catch (const MatchError& e) {
        if (!outside && pending.valid())
            join();
        MatchReport r = e.report();
        r.before = rep.before;
        throw MatchError(e.what(), std::move(r), e.operations());
    } catch (...) {
        if (!outside && pending.valid())
            join();
        throw;
    }
    return result;
}

// run_match() as many times as one_side_on_failure, max_depth, relax_gamma_on_failure and
// stop_fruitless_dice_on_failure allow,
// until an attempt matches with a good enough minimum scaled Jacobian; the best attempt that
// matched is returned, and the report says what each attempt did.
MatchResult run_attempts(const HexMesh& a_in, const HexMesh& b_in, const MatchOptions& asked,
                         bool one_model, PreparedSide::Impl* ready = nullptr) {
    const auto t_start = Clock::now();
    MatchOptions o = asked;
    std::vector<MatchAttempt> attempts;
    bool one_side_tried = false;
    // Once relaxed, the gamma is the derived one (of the first attempt) times gamma_factor.
    constexpr int max_gamma_factor = 4;
    int gamma_factor = 1;
    double derived_gamma = 0;
    std::optional<MatchResult> best;
    std::size_t best_attempt = 0;
    double best_seconds = 0;
    // Of the attempts that failed, the first that left the fewest chords unpaired: what is
    // reported when none matches (the last one may have gone further astray).
    std::optional<MatchError> closest;
    std::size_t closest_attempt = 0;
    // The next attempt's options, if there is one after an attempt that ended so.
    auto advance = [&](const MatchReport& rep, bool whole) {
        if (o.modify == Modify::both && asked.one_side_on_failure && !one_side_tried) {
            // A paved side takes a mapped one's structure; between two alike (both mapped, or
            // both paved), the finer gives up its extra chords and takes the other's.
            one_side_tried = true;
            const bool paved_a = rep.irregular_a > 0, paved_b = rep.irregular_b > 0;
            const bool a_changes = paved_a != paved_b ? paved_a : rep.chords_a >= rep.chords_b;
            o.modify = a_changes ? Modify::a : Modify::b;
            return true;
        }
        // (No max_depth: until the side that changes is changed through, however thick.)
        if (!whole && (asked.max_depth <= 0 || o.depth < asked.max_depth)) {
            o.depth = asked.max_depth <= 0 ? 2 * o.depth : std::min(2 * o.depth, asked.max_depth);
            return true;
        }
        // Then, as deep as it went, looser pairings (two, three, then four times the derived
        // gamma), unless gamma was given.
        if (gamma_factor == 1)
            derived_gamma = rep.gamma;
        if (asked.gamma <= 0 && asked.relax_gamma_on_failure && gamma_factor < max_gamma_factor &&
            derived_gamma > 0) {
            ++gamma_factor;
            o.gamma = gamma_factor * derived_gamma;
            return true;
        }
        // Then, changed through, if a dice was fruitless, without repeating such dices: as
        // last, then (if the pairing was loosened) with the gamma asked for.
        if (whole && rep.fruitless_dice > 0 && asked.stop_fruitless_dice_on_failure &&
            asked.repeat_fruitless_dice) {
            if (o.repeat_fruitless_dice) {
                o.repeat_fruitless_dice = false;
                return true;
            }
            if (gamma_factor > 1 && o.gamma != asked.gamma) {
                o.gamma = asked.gamma;
                return true;
            }
        }
        return false;
    };
    auto finish = [&]() {
        MatchResult r = std::move(*best);
        MatchReport& rep = r.report;
        const double total = std::chrono::duration<double>(Clock::now() - t_start).count();
        if (attempts.size() > 1)
            rep.seconds.insert(rep.seconds.begin(), {"other attempts", total - best_seconds});
        rep.attempts = std::move(attempts);
        rep.attempt_reported = best_attempt;
        rep.seconds_total = total;
        return r;
    };
    for (;;) {
        const auto t_attempt = Clock::now();
        if (!attempts.empty() && asked.progress) {
            const std::string label =
                "attempt " + std::to_string(attempts.size() + 1) + " (" + sides_name(o.modify) +
                ", depth " + std::to_string(o.depth) +
                (o.gamma != asked.gamma ? ", gamma x " + std::to_string(gamma_factor) : "") +
                (o.repeat_fruitless_dice ? "" : ", no fruitless dice repeated") + "): ";
            o.progress = [&asked, label](const std::string& step, double f) {
                asked.progress(label + step, f);
            };
        }
        MatchAttempt at;
        at.modify = o.modify;
        at.depth = o.depth;
        at.gamma = o.gamma; // 0 until relaxed: derived from h
        at.repeat_fruitless_dice = o.repeat_fruitless_dice;
        auto seconds = [&] {
            return std::chrono::duration<double>(Clock::now() - t_attempt).count();
        };
        try {
            const bool loosened = gamma_factor > 1 && o.gamma != asked.gamma;
            const bool deeper_follows = asked.max_depth <= 0 || o.depth < asked.max_depth;
            // (B made ahead serves the first attempt only: it takes B from it.)
            MatchResult r = run_match(a_in, b_in, o, one_model, loosened, deeper_follows, at.whole,
                                      std::exchange(ready, nullptr));
            at.matched = true;
            at.operations = static_cast<Index>(r.operations.size());
            at.min_scaled_jacobian = r.report.after.min_scaled_jacobian;
            at.seconds = seconds();
            attempts.push_back(at);
            // Good enough: the floor asked for, or the input's own minimum if that is lower. A
            // looser pairing than asked for is a trade (chords pair that stray further from
            // each other, and the snap moves the interface nodes further): its match must keep
            // the input's own minimum, or the next looser is tried too (the best is kept).
            // A local match that gave chords up in pairs leaves U-shaped transitions in the
            // layers under the interface, where a deeper attempt, on two mapped faces, takes the
            // sheets out whole and leaves them mapped. So below the paper's result for two
            // mapped faces (Table 2, 21 x 24 against 29 x 30: 0.5872) that is tried too, and the
            // better kept (giving up half of a family's chords, pairs left 0.32-0.43).
            constexpr double paper_mapped = 0.5872;
            const double input = r.report.before.min_scaled_jacobian;
            const double floor = r.report.paired_extractions > 0 && !at.whole
                                     ? std::max(asked.acceptable_quality, paper_mapped)
                                     : asked.acceptable_quality;
            const bool good = at.min_scaled_jacobian >= (loosened ? input : std::min(floor, input));
            if (!best || at.min_scaled_jacobian > best->report.after.min_scaled_jacobian) {
                best_seconds = at.seconds;
                best_attempt = attempts.size() - 1;
                best = std::move(r);
            }
            if (good || !advance(best->report, at.whole))
                return finish();
        } catch (const MatchError& e) {
            at.unpaired = static_cast<Index>(e.report().unmatched.size());
            at.operations = static_cast<Index>(e.operations().size());
            at.seconds = seconds();
            attempts.push_back(at);
            if (!closest || at.unpaired < static_cast<Index>(closest->report().unmatched.size())) {
                closest = e;
                closest_attempt = attempts.size() - 1;
            }
            // Deeper or with fewer sides free, an interface that fails 4.1 fails it again.
            const bool again = !e.report().unmatched.empty() && advance(e.report(), at.whole);
            if (!again) {
                if (best)
                    return finish();
                MatchReport rep = closest->report();
                rep.depth = attempts[closest_attempt].depth;
                rep.attempts = std::move(attempts);
                rep.attempt_reported = closest_attempt;
                throw MatchError(closest->what(), std::move(rep), closest->operations());
            }
        }
    }
}

} // namespace

InterfaceChords interface_chords(const HexMesh& a_in, const HexMesh& b_in, const MatchOptions& o) {
    MatchReport rep;
    Side a, b;
    find_interface(a_in, b_in, o, a, b, rep);
    build_region(a, region_layers(a, o)); // as matching cuts it, so the chords are matching's
    build_region(b, region_layers(b, o));
    const InterfaceMesh ia = build_interface(*a.mesh, a.surface);
    const InterfaceMesh ib = build_interface(*b.mesh, b.surface);
    check_requirements(a, ia, b, ib, o, rep);
    set_tolerances(o, std::min(ia.mean_edge, ib.mean_edge), rep);
    InterfaceChords out;
    out.surface_a = a.surface;
    out.surface_b = b.surface;
    out.beta = rep.beta;
    out.delta = rep.delta;
    out.gamma = rep.gamma;
    for (const auto& [I, list] : {std::pair{&ia, &out.a}, std::pair{&ib, &out.b}})
        for (const IChord& c : I->chords)
            list->push_back({c.polyline, c.closed, -1, false});
    const Pairing P = pair_chords(*a.mesh, ia, *b.mesh, ib, out.delta, out.gamma,
                                  irregular_nodes(ia) == 0 && irregular_nodes(ib) == 0);
    for (std::size_t k = 0; k < P.pairs.size(); ++k) {
        const auto [i, j] = P.pairs[k];
        out.a[i].partner = j;
        out.b[j].partner = i;
        out.a[i].strict = out.b[j].strict = P.is_strict[k];
    }
    return out;
}

const char* modify_name(Modify m) {
    return m == Modify::a ? "a" : m == Modify::b ? "b" : "both";
}

const char* sides_name(Modify m) {
    return m == Modify::a ? "A only" : m == Modify::b ? "B only" : "both sides";
}

MatchResult match_interface(const HexMesh& a, const HexMesh& b, const MatchOptions& options) {
    return run_attempts(a, b, options, false);
}

MatchResult match_interface(const HexMesh& a, const HexMesh& b, const MatchOptions& options,
                            PreparedSide prepared_b) {
    return run_attempts(a, b, options, false, prepared_b.impl_.get());
}

HexMesh joined(const MatchResult& r) {
    return r.left_out ? joined(*r.left_out, r.mesh) : r.mesh;
}

MatchResult match_blocks(const HexMesh& model, std::int32_t block_a, std::int32_t block_b,
                         const MatchOptions& options) {
    if (block_a == block_b)
        throw InputError("--block-a and --block-b are the same block (" + std::to_string(block_a) +
                         ")");
    std::vector<Index> na, nb;
    const HexMesh a = block_mesh(model, block_a, &na);
    const HexMesh b = block_mesh(model, block_b, &nb);
    std::vector<char> used(model.num_points(), 0);
    for (Index v : na)
        used[v] = 1;
    for (Index v : nb)
        if (used[v] == 1)
            throw InputError("blocks " + std::to_string(block_a) + " and " +
                             std::to_string(block_b) + " share node " + std::to_string(v) +
                             "; matching needs two blocks that meet only geometrically.");
    for (Index v : nb)
        used[v] = 1;
    // Invalid hexes named by their ids in the model (run_match would name them in A or B).
    for (const std::int32_t blk : {block_a, block_b}) {
        std::vector<Index> bad;
        for (Index h = 0; h < model.num_hexes(); ++h)
            if (model.block[h] == blk && !(sj_or_minus_one(model.corners(h)) > 0))
                bad.push_back(h);
        refuse_invalid_hexes(bad, "block " + std::to_string(blk) + " (" +
                                      (blk == block_a ? "A" : "B") + ")");
    }
    // (The blocks' meshes are this function's: the result holds all of the model.)
    MatchOptions whole = options;
    whole.copy_kept_side = true;
    MatchResult r = run_attempts(a, b, whole, true);
    // Other blocks come through unchanged.
    std::vector<Index> to(model.num_points(), -1);
    for (Index h = 0; h < model.num_hexes(); ++h) {
        const std::int32_t blk = model.block[h];
        if (blk == block_a || blk == block_b)
            continue;
        Hex o;
        for (int k = 0; k < 8; ++k) {
            const Index v = model.hexes[h][k];
            if (used[v])
                throw InputError("block " + std::to_string(blk) + " shares node " +
                                 std::to_string(v) + " with block " + std::to_string(block_a) +
                                 " or " + std::to_string(block_b) +
                                 "; match a model whose other blocks do not touch the two.");
            if (to[v] < 0) {
                to[v] = r.mesh.num_points();
                r.mesh.points.push_back(model.points[v]);
            }
            o[k] = to[v];
        }
        r.mesh.add_hex(o, blk);
        r.origin.push_back('-');
        r.modified.push_back(0);
        if (auto it = model.block_names.find(blk); it != model.block_names.end())
            r.mesh.block_names[blk] = it->second;
    }
    return r;
}

} // namespace hexdual
