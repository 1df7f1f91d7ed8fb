#include "hexdual/mesh.hpp"

#include "hexdual/hex_tables.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

namespace hexdual {

void check_indices(const HexMesh& mesh) {
    check_indices(mesh, 0);
}

void check_indices(const HexMesh& mesh, Index nodes_before) {
    const Index n = nodes_before + mesh.num_points();
    for (Index p = 0; p < mesh.num_points(); ++p) {
        const Vec3& v = mesh.points[p];
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
            throw InputError("node " + std::to_string(nodes_before + p) +
                             " has a non-finite coordinate (NaN or Inf); fix the node's position");
    }
    for (Index h = 0; h < mesh.num_hexes(); ++h)
        for (Index v : mesh.hexes[h])
            if (v < 0 || v >= n)
                throw InputError("hex " + std::to_string(h) + " refers to node " +
                                 std::to_string(v) + ", but the mesh has only " +
                                 std::to_string(n) + " nodes");
    if (mesh.block.size() != mesh.hexes.size())
        throw InputError("the block array has " + std::to_string(mesh.block.size()) +
                         " entries for " + std::to_string(mesh.hexes.size()) + " hexes");
    for (std::size_t q = 0; q < mesh.surface_quads.size(); ++q)
        for (Index v : mesh.surface_quads[q].nodes)
            if (v < 0 || v >= n)
                throw InputError("surface quad " + std::to_string(q) + " refers to node " +
                                 std::to_string(v) + ", but the mesh has only " +
                                 std::to_string(n) + " nodes");
}

Dropped drop_unused_nodes(HexMesh& mesh) {
    std::vector<Index> renumbered(mesh.points.size(), -1);
    for (const Hex& h : mesh.hexes)
        for (const Index v : h)
            renumbered[static_cast<std::size_t>(v)] = 0;
    Index kept = 0;
    for (std::size_t v = 0; v < mesh.points.size(); ++v)
        if (renumbered[v] == 0) {
            mesh.points[static_cast<std::size_t>(kept)] = mesh.points[v];
            renumbered[v] = kept++;
        }
    Dropped d;
    d.nodes = mesh.num_points() - kept;
    mesh.points.resize(static_cast<std::size_t>(kept));
    for (Hex& h : mesh.hexes)
        for (Index& v : h)
            v = renumbered[static_cast<std::size_t>(v)];
    d.surface_quads = std::erase_if(mesh.surface_quads, [&](SurfaceQuad& q) {
        for (Index& v : q.nodes) {
            v = renumbered[static_cast<std::size_t>(v)];
            if (v < 0)
                return true;
        }
        return false;
    });
    return d;
}

CurvedEdges::Key CurvedEdges::key(const Vec3& a, const Vec3& b) {
    const bool a_first = std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z);
    const Vec3& lo = a_first ? a : b;
    const Vec3& hi = a_first ? b : a;
    return {lo.x, lo.y, lo.z, hi.x, hi.y, hi.z};
}

void CurvedEdges::add(const Vec3& a, const Vec3& b, const Vec3& mid) {
    edges_[key(a, b)] = mid;
}

void CurvedEdges::note(const Vec3& a, const Vec3& b, const Vec3& mid) {
    if (norm(mid - 0.5 * (a + b)) > 1e-6 * norm(b - a))
        add(a, b, mid);
}

const Vec3* CurvedEdges::find(const Vec3& a, const Vec3& b) const {
    const auto it = edges_.find(key(a, b));
    return it == edges_.end() ? nullptr : &it->second;
}

void CurvedEdges::merge(const CurvedEdges& other) {
    edges_.insert(other.edges_.begin(), other.edges_.end());
}

double least_jacobian_quadratic(const std::array<Vec3, 20>& x) {
    static constexpr int corner[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                         {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
    static const std::vector<std::array<double, 3>> points = [] {
        std::vector<std::array<double, 3>> p;
        const double g = std::sqrt(0.6);
        for (const double u : {-g, 0.0, g})
            for (const double v : {-g, 0.0, g})
                for (const double w : {-g, 0.0, g})
                    p.push_back({u, v, w});
        for (const auto& c : corner)
            p.push_back({double(c[0]), double(c[1]), double(c[2])});
        return p;
    }();
    double least = std::numeric_limits<double>::infinity();
    for (const auto& s : points) {
        Vec3 d[3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}; // d x / d s_t
        for (int k = 0; k < 8; ++k) {
            const int* c = corner[k];
            const double f[3] = {1 + c[0] * s[0], 1 + c[1] * s[1], 1 + c[2] * s[2]};
            const double sum = c[0] * s[0] + c[1] * s[1] + c[2] * s[2];
            for (int t = 0; t < 3; ++t) {
                const double others = f[(t + 1) % 3] * f[(t + 2) % 3];
                d[t] = d[t] + (c[t] * others * (sum - 2 + f[t]) / 8) * x[k];
            }
        }
        for (int e = 0; e < 12; ++e) {
            const int* a = corner[quadratic_hex_edges[e][0]];
            const int* b = corner[quadratic_hex_edges[e][1]];
            int m[3], along = 0;
            for (int t = 0; t < 3; ++t) {
                m[t] = (a[t] + b[t]) / 2; // 0 along the edge, -1 or 1 across it
                if (m[t] == 0)
                    along = t;
            }
            double f[3];
            for (int t = 0; t < 3; ++t)
                f[t] = t == along ? 1 - s[t] * s[t] : 1 + m[t] * s[t];
            for (int t = 0; t < 3; ++t) {
                const double df = t == along ? -2 * s[t] : m[t];
                d[t] = d[t] + (df * f[(t + 1) % 3] * f[(t + 2) % 3] / 4) * x[8 + e];
            }
        }
        least = std::min(least, dot(d[0], cross(d[1], d[2])));
    }
    return least;
}

MidEdgeNodes mid_edge_nodes(const HexMesh& mesh, const CurvedEdges* curved) {
    // Every edge of every hex and surface quad, as (higher node, slot), bucketed by its lower
    // node (a counting sort: a million hexes' 12 million slots in one pass, where sorting them
    // took seconds); within a bucket, sorted by the higher node. The slots of one edge are then
    // side by side and get one node, numbered by (lower, higher) node: the result depends on
    // the mesh alone.
    struct Slot {
        Index hi;
        std::uint32_t e;  // the edge of its cell: 0-11 of a hex, 12-15 of a surface quad
        std::size_t cell; // the hex, or the surface quad
    };
    const std::size_t H = mesh.hexes.size(), Q = mesh.surface_quads.size();
    const std::size_t N = mesh.points.size();
    auto each = [&](auto&& f) {
        for (std::size_t h = 0; h < H; ++h)
            for (std::uint32_t e = 0; e < 12; ++e)
                f(mesh.hexes[h][quadratic_hex_edges[e][0]],
                  mesh.hexes[h][quadratic_hex_edges[e][1]], e, h);
        for (std::size_t q = 0; q < Q; ++q)
            for (std::uint32_t e = 0; e < 4; ++e)
                f(mesh.surface_quads[q].nodes[e], mesh.surface_quads[q].nodes[(e + 1) % 4], 12 + e,
                  q);
    };
    std::vector<std::size_t> start(N + 1, 0);
    each([&](Index a, Index b, std::uint32_t, std::size_t) {
        ++start[static_cast<std::size_t>(std::min(a, b)) + 1];
    });
    for (std::size_t v = 0; v < N; ++v)
        start[v + 1] += start[v];
    std::vector<Slot> slots(start[N]);
    {
        std::vector<std::size_t> next(start.begin(), start.end() - 1);
        each([&](Index a, Index b, std::uint32_t e, std::size_t cell) {
            slots[next[static_cast<std::size_t>(std::min(a, b))]++] = {std::max(a, b), e, cell};
        });
    }
    MidEdgeNodes m;
    m.hexes.resize(H);
    m.quads.resize(Q);
    const bool keep = curved && !curved->empty();
    for (std::size_t lo = 0; lo < N; ++lo) {
        const auto first = slots.begin() + static_cast<std::ptrdiff_t>(start[lo]);
        const auto last = slots.begin() + static_cast<std::ptrdiff_t>(start[lo + 1]);
        std::sort(first, last, [](const Slot& x, const Slot& y) { return x.hi < y.hi; });
        for (auto s = first; s != last; ++s) {
            if (s == first || s->hi != (s - 1)->hi) {
                const Vec3 &a = mesh.points[lo], &b = mesh.points[s->hi];
                const Vec3* kept = keep ? curved->find(a, b) : nullptr;
                m.points.push_back(kept ? *kept : 0.5 * (a + b));
            }
            const Index node = mesh.num_points() + static_cast<Index>(m.points.size()) - 1;
            if (s->e < 12)
                m.hexes[s->cell][s->e] = node;
            else
                m.quads[s->cell][s->e - 12] = node;
        }
    }
    if (!keep)
        return m;
    // A curved node kept on an edge of a hex whose other corners matching moved can fold the
    // hex: its curved nodes are then put at the middle of their edges (which the neighbours on
    // those edges share), until no hex with a curved node is folded. A 20-node hex of straight
    // edges is its linear hex, which is valid.
    const Index n0 = mesh.num_points();
    auto is_curved = [&](Index node, const Hex& h, int e) {
        const Vec3 mid = 0.5 * (mesh.points[h[quadratic_hex_edges[e][0]]] +
                                mesh.points[h[quadratic_hex_edges[e][1]]]);
        return !(m.points[node - n0] == mid);
    };
    for (bool again = true; again;) {
        again = false;
        for (std::size_t h = 0; h < H; ++h) {
            const Hex& c = mesh.hexes[h];
            bool any = false;
            for (int e = 0; e < 12 && !any; ++e)
                any = is_curved(m.hexes[h][e], c, e);
            if (!any)
                continue;
            std::array<Vec3, 20> x;
            for (int k = 0; k < 8; ++k)
                x[k] = mesh.points[c[k]];
            for (int e = 0; e < 12; ++e)
                x[8 + e] = m.points[m.hexes[h][e] - n0];
            if (least_jacobian_quadratic(x) > 0)
                continue;
            for (int e = 0; e < 12; ++e)
                if (is_curved(m.hexes[h][e], c, e)) {
                    m.points[m.hexes[h][e] - n0] =
                        0.5 * (mesh.points[c[quadratic_hex_edges[e][0]]] +
                               mesh.points[c[quadratic_hex_edges[e][1]]]);
                    ++m.straightened;
                }
            again = true;
        }
    }
    return m;
}

HexMesh joined(const HexMesh& first, const HexMesh& rest) {
    HexMesh m;
    m.points.reserve(first.points.size() + rest.points.size());
    m.points.assign(first.points.begin(), first.points.end());
    m.points.insert(m.points.end(), rest.points.begin(), rest.points.end());
    m.hexes.reserve(first.hexes.size() + rest.hexes.size());
    m.hexes.assign(first.hexes.begin(), first.hexes.end());
    m.hexes.insert(m.hexes.end(), rest.hexes.begin(), rest.hexes.end());
    m.block.reserve(m.hexes.size());
    m.block.assign(first.block.begin(), first.block.end());
    m.block.insert(m.block.end(), rest.block.begin(), rest.block.end());
    m.surface_quads = rest.surface_quads;
    m.block_names = rest.block_names;
    m.surface_names = rest.surface_names;
    return m;
}

std::string id_list(const std::vector<Index>& ids, std::size_t shown) {
    std::string out;
    for (std::size_t i = 0; i < ids.size() && i < shown; ++i)
        out += (i ? ", " : "") + std::to_string(ids[i]);
    if (ids.size() > shown)
        out += " and " + std::to_string(ids.size() - shown) + " more";
    return out;
}

std::vector<Index> mirrored_hexes(const HexMesh& mesh) {
    std::vector<Index> out;
    for (Index h = 0; h < mesh.num_hexes(); ++h) {
        const auto c = mesh.corners(h);
        bool all_negative = true; // the first positive corner ends the test: usually corner 0
        for (int k = 0; k < 8 && all_negative; ++k) {
            const auto& f = hex::corner_frames[k];
            all_negative = determinant(c[f[0]] - c[k], c[f[1]] - c[k], c[f[2]] - c[k]) < 0;
        }
        if (all_negative)
            out.push_back(h);
    }
    return out;
}

std::vector<Index> fix_mirrored_hexes(HexMesh& mesh) {
    std::vector<Index> flipped = mirrored_hexes(mesh);
    for (Index h : flipped) {
        const Hex old = mesh.hexes[h];
        for (int i = 0; i < 8; ++i)
            mesh.hexes[h][i] = old[hex::mirror[i]];
    }
    return flipped;
}

HexMesh make_grid(Index nx, Index ny, Index nz, Vec3 spacing, Vec3 origin) {
    HexMesh m;
    auto id = [&](Index i, Index j, Index k) { return i + (nx + 1) * (j + (ny + 1) * k); };
    m.points.reserve(static_cast<std::size_t>(nx + 1) * (ny + 1) * (nz + 1));
    for (Index k = 0; k <= nz; ++k)
        for (Index j = 0; j <= ny; ++j)
            for (Index i = 0; i <= nx; ++i)
                m.points.push_back(
                    {origin.x + i * spacing.x, origin.y + j * spacing.y, origin.z + k * spacing.z});
    m.hexes.reserve(static_cast<std::size_t>(nx) * ny * nz);
    for (Index k = 0; k < nz; ++k)
        for (Index j = 0; j < ny; ++j)
            for (Index i = 0; i < nx; ++i)
                m.add_hex({id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
                           id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1),
                           id(i, j + 1, k + 1)});
    // Outward-oriented boundary quads, surfaces 1..6 = x-, x+, y-, y+, z-, z+.
    auto add = [&](std::int32_t s, Quad q) { m.surface_quads.push_back({q, s}); };
    for (Index k = 0; k < nz; ++k)
        for (Index j = 0; j < ny; ++j) {
            add(1, {id(0, j, k), id(0, j, k + 1), id(0, j + 1, k + 1), id(0, j + 1, k)});
            add(2, {id(nx, j, k), id(nx, j + 1, k), id(nx, j + 1, k + 1), id(nx, j, k + 1)});
        }
    for (Index k = 0; k < nz; ++k)
        for (Index i = 0; i < nx; ++i) {
            add(3, {id(i, 0, k), id(i + 1, 0, k), id(i + 1, 0, k + 1), id(i, 0, k + 1)});
            add(4, {id(i, ny, k), id(i, ny, k + 1), id(i + 1, ny, k + 1), id(i + 1, ny, k)});
        }
    for (Index j = 0; j < ny; ++j)
        for (Index i = 0; i < nx; ++i) {
            add(5, {id(i, j, 0), id(i, j + 1, 0), id(i + 1, j + 1, 0), id(i + 1, j, 0)});
            add(6, {id(i, j, nz), id(i + 1, j, nz), id(i + 1, j + 1, nz), id(i, j + 1, nz)});
        }
    const char* names[] = {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};
    for (int s = 0; s < 6; ++s)
        m.surface_names[s + 1] = names[s];
    m.block_names[1] = "block_1";
    return m;
}

} // namespace hexdual
