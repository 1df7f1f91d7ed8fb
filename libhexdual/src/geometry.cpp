#include "hexdual/geometry.hpp"

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

namespace hexdual {

namespace {

using K = CGAL::Simple_cartesian<double>;
using Point = K::Point_3;
using Triangle = K::Triangle_3;
using Segment = K::Segment_3;
using Triangles = std::vector<Triangle>;
using Segments = std::vector<Segment>;
using TriangleTree =
    CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_triangle_primitive<K, Triangles::iterator>>>;
using SegmentTree =
    CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_segment_primitive<K, Segments::iterator>>>;

Point to_point(Vec3 v) {
    return {v.x, v.y, v.z};
}
Vec3 to_vec(const Point& p) {
    return {p.x(), p.y(), p.z()};
}

// A primitive list and the tree over it, which must not outlive it: they travel together. The
// tree is built on the first query (a surface nothing is ever projected onto costs only its
// list), once even if queries come from several threads; the list must not change after that.
// With `accelerate`, CGAL's kd-tree of reference points is built with the tree and supplies the
// starting guess of every unhinted query; without, it is built on the first unhinted query, if
// any (hinted queries never need it).
template <class Tree, class List>
class Indexed {
public:
    List items;
    bool accelerate = true;

    bool empty() const { return items.empty(); }
    const Tree& tree() const {
        std::call_once(*once_, [this] {
            // (The primitives hold iterators into the list, which the tree never writes through.)
            auto& list = const_cast<List&>(items);
            tree_ = std::make_unique<Tree>(list.begin(), list.end());
            if (accelerate)
                tree_->accelerate_distance_queries();
            // The hierarchy too, here: CGAL would build it on the first query, under its lock,
            // but a query on another thread reads the primitives before taking that lock.
            tree_->build();
        });
        return *tree_;
    }

private:
    mutable std::unique_ptr<Tree> tree_;
    std::unique_ptr<std::once_flag> once_ = std::make_unique<std::once_flag>();
};

} // namespace

struct BoundaryGeometry::Trees {
    std::map<std::int32_t, Indexed<TriangleTree, Triangles>> surfaces;
    std::vector<Indexed<SegmentTree, Segments>> curves;
    std::vector<Vec3> vertices;
};

BoundaryGeometry::BoundaryGeometry(const HexMesh& mesh, const Topology& topo,
                                   const Classification& cls)
    : trees_(std::make_unique<Trees>()) {
    for (Index q = 0; q < topo.num_quads(); ++q) {
        const std::int32_t s = cls.quad_surface[q];
        if (s < 0)
            continue;
        const Quad n = topo.quad_nodes(q);
        auto& tris = trees_->surfaces[s].items;
        const Point p0 = to_point(mesh.points[n[0]]), p1 = to_point(mesh.points[n[1]]),
                    p2 = to_point(mesh.points[n[2]]), p3 = to_point(mesh.points[n[3]]);
        tris.emplace_back(p0, p1, p2);
        tris.emplace_back(p0, p2, p3);
    }
    trees_->curves.resize(cls.curves.size());
    for (std::size_t c = 0; c < cls.curves.size(); ++c) {
        for (Index e : cls.curves[c].edges) {
            const auto& en = topo.edge_nodes(e);
            trees_->curves[c].items.emplace_back(to_point(mesh.points[en[0]]),
                                                 to_point(mesh.points[en[1]]));
        }
    }
    for (Index v : cls.vertex_node)
        trees_->vertices.push_back(mesh.points[v]);
}

BoundaryGeometry::~BoundaryGeometry() = default;
BoundaryGeometry::BoundaryGeometry(BoundaryGeometry&&) noexcept = default;
BoundaryGeometry& BoundaryGeometry::operator=(BoundaryGeometry&&) noexcept = default;

Vec3 BoundaryGeometry::onto_surface(std::int32_t surface, Vec3 p, const Vec3* hint) const {
    const auto it = trees_->surfaces.find(surface);
    if (it == trees_->surfaces.end() || it->second.empty())
        throw std::out_of_range("no surface " + std::to_string(surface) + " in the geometry");
    const auto& tree = it->second.tree();
    return to_vec(hint ? tree.closest_point(to_point(p), to_point(*hint))
                       : tree.closest_point(to_point(p)));
}

Vec3 BoundaryGeometry::onto_curve(Index curve, Vec3 p, const Vec3* hint) const {
    if (curve < 0 || curve >= static_cast<Index>(trees_->curves.size()) ||
        trees_->curves[curve].empty())
        throw std::out_of_range("no curve " + std::to_string(curve) + " in the geometry");
    const auto& tree = trees_->curves[curve].tree();
    return to_vec(hint ? tree.closest_point(to_point(p), to_point(*hint))
                       : tree.closest_point(to_point(p)));
}

Vec3 BoundaryGeometry::project_to_surface(std::int32_t surface, Vec3 p) const {
    return onto_surface(surface, p, nullptr);
}

Vec3 BoundaryGeometry::project_to_curve(Index curve, Vec3 p) const {
    return onto_curve(curve, p, nullptr);
}

double BoundaryGeometry::distance_to_surface(std::int32_t surface, Vec3 p) const {
    return norm(project_to_surface(surface, p) - p);
}

Vec3 BoundaryGeometry::project(Entity e, Vec3 p) const {
    switch (e.dim) {
    case Dim::vertex:
        return trees_->vertices.at(static_cast<std::size_t>(e.id));
    case Dim::curve:
        return project_to_curve(e.id, p);
    case Dim::surface:
        return project_to_surface(e.id, p);
    case Dim::volume:
        return p;
    }
    return p;
}

Vec3 BoundaryGeometry::project(Entity e, Vec3 p, Vec3 hint) const {
    switch (e.dim) {
    case Dim::curve:
        return onto_curve(e.id, p, &hint);
    case Dim::surface:
        return onto_surface(e.id, p, &hint);
    default:
        return project(e, p);
    }
}

struct PolylineDistance::Tree {
    Indexed<SegmentTree, Segments> segments;
    Vec3 single{}; // a one-point polyline
};

PolylineDistance::PolylineDistance(const std::vector<Vec3>& polyline)
    : tree_(std::make_unique<Tree>()) {
    if (polyline.empty())
        throw std::invalid_argument("PolylineDistance needs at least one point");
    tree_->single = polyline.front();
    for (std::size_t i = 1; i < polyline.size(); ++i)
        tree_->segments.items.emplace_back(to_point(polyline[i - 1]), to_point(polyline[i]));
    tree_->segments.accelerate = false; // chords are mostly walked with hints
}

PolylineDistance::~PolylineDistance() = default;
PolylineDistance::PolylineDistance(PolylineDistance&&) noexcept = default;
PolylineDistance& PolylineDistance::operator=(PolylineDistance&&) noexcept = default;

Vec3 PolylineDistance::closest_point(Vec3 p) const {
    if (tree_->segments.empty())
        return tree_->single;
    return to_vec(tree_->segments.tree().closest_point(to_point(p)));
}

double PolylineDistance::distance(Vec3 p) const {
    return norm(closest_point(p) - p);
}

double PolylineDistance::distance(Vec3 p, Vec3& hint) const {
    if (!tree_->segments.empty())
        hint = to_vec(tree_->segments.tree().closest_point(to_point(p), to_point(hint)));
    else
        hint = tree_->single;
    return norm(hint - p);
}

double PolylineDistance::farthest(std::span<const Vec3> from, double g, double stop) const {
    if (from.empty())
        return g;
    Segments& segs = tree_->segments.items; // (non-const: the tree's ids are its iterators)
    if (segs.empty()) {
        for (const Vec3& p : from)
            if ((g = std::max(g, norm(tree_->single - p))) >= stop)
                return g;
        return g;
    }
    // The distance to segment k from CGAL's projection onto it, as the tree's search projects:
    // the point that search finds is never farther. (A tree that no point needs is not built.)
    const auto project = K().construct_projected_point_3_object();
    auto onto = [&](std::size_t k, const Point& q) { return project(segs[k], q); };
    const Vec3 f = from.front();
    const Vec3 first = to_vec(segs.front().source()), last = to_vec(segs.back().target());
    std::size_t k = norm(first - f) <= norm(last - f) ? 0 : segs.size() - 1;
    for (const Vec3& p : from) {
        const Point q = to_point(p);
        // Along the polyline from the last point's segment, while that comes nearer: forwards,
        // or else backwards.
        Point at = onto(k, q);
        double dk = norm(to_vec(at) - p);
        auto nearer = [&](std::size_t next) {
            const Point a = onto(next, q);
            const double dn = norm(to_vec(a) - p);
            if (!(dn < dk))
                return false;
            k = next;
            at = a;
            dk = dn;
            return true;
        };
        bool forwards = false;
        while (k + 1 < segs.size() && nearer(k + 1))
            forwards = true;
        while (!forwards && k > 0 && nearer(k - 1)) {
        }
        if (dk <= g)
            continue; // (the closest point is no farther: g stands)
        const auto [c, id] = tree_->segments.tree().closest_point_and_primitive(
            q, {at, segs.begin() + static_cast<std::ptrdiff_t>(k)});
        k = static_cast<std::size_t>(id - segs.begin());
        if ((g = std::max(g, norm(to_vec(c) - p))) >= stop)
            return g;
    }
    return g;
}

struct QuadSetDistance::Tree {
    Indexed<TriangleTree, Triangles> triangles;
};

QuadSetDistance::QuadSetDistance(const std::vector<Vec3>& points, const std::vector<Quad>& quads,
                                 Queries queries)
    : tree_(std::make_unique<Tree>()) {
    // Walked queries bring their own starting points: no kd-tree of reference points.
    tree_->triangles.accelerate = queries == Queries::anywhere;
    for (const Quad& q : quads) {
        const Point p0 = to_point(points[q[0]]), p1 = to_point(points[q[1]]),
                    p2 = to_point(points[q[2]]), p3 = to_point(points[q[3]]);
        tree_->triangles.items.emplace_back(p0, p1, p2);
        tree_->triangles.items.emplace_back(p0, p2, p3);
    }
}

QuadSetDistance::~QuadSetDistance() = default;
QuadSetDistance::QuadSetDistance(QuadSetDistance&&) noexcept = default;
QuadSetDistance& QuadSetDistance::operator=(QuadSetDistance&&) noexcept = default;

bool QuadSetDistance::empty() const {
    return tree_->triangles.empty();
}

Vec3 QuadSetDistance::closest_point(Vec3 p) const {
    if (empty())
        return p;
    const auto& t = tree_->triangles;
    // (Without the kd-tree, any point of the set will do as the start: CGAL would otherwise
    // build the kd-tree itself, lazily, which is not safe from several threads.)
    if (!t.accelerate)
        return to_vec(t.tree().closest_point(to_point(p), t.items.front().vertex(0)));
    return to_vec(t.tree().closest_point(to_point(p)));
}

double QuadSetDistance::distance(Vec3 p) const {
    if (empty())
        return std::numeric_limits<double>::infinity();
    return norm(closest_point(p) - p);
}

namespace {

// CGAL traversal traits for "does a triangle come within sqrt(r2) of p": boxes farther than that
// are pruned, and the walk stops at the first triangle near enough. (A closest-point query
// instead keeps searching a ball as large as its best answer so far.)
class NearTriangle {
public:
    NearTriangle(const Point& p, double r2) : p_(p), r2_(r2) {}
    bool go_further() const { return !found_; }
    template <class Primitive>
    void intersection(const Point&, const Primitive& primitive) {
        found_ = found_ || CGAL::squared_distance(p_, primitive.datum()) <= r2_;
    }
    template <class Node>
    bool do_intersect(const Point&, const Node& node) const {
        const CGAL::Bbox_3& b = node.bbox();
        double d2 = 0;
        for (int k = 0; k < 3; ++k) {
            const double x = p_[k];
            const double out = x < b.min(k) ? b.min(k) - x : x > b.max(k) ? x - b.max(k) : 0.0;
            d2 += out * out;
        }
        return d2 <= r2_;
    }
    bool found() const { return found_; }

private:
    Point p_;
    double r2_;
    bool found_ = false;
};

} // namespace

bool QuadSetDistance::within(Vec3 p, double r) const {
    if (empty())
        return false;
    NearTriangle near(to_point(p), r * r);
    tree_->triangles.tree().traversal(to_point(p), near);
    return near.found();
}

double QuadSetDistance::distance(Vec3 p, Vec3& hint) const {
    if (empty())
        return std::numeric_limits<double>::infinity();
    hint = to_vec(tree_->triangles.tree().closest_point(to_point(p), to_point(hint)));
    return norm(hint - p);
}

bool chords_equal(const std::vector<Vec3>& ci, const std::vector<Vec3>& cj, double delta) {
    const PolylineDistance di(ci), dj(cj);
    for (const Vec3& v : cj)
        if (di.distance(v) >= delta)
            return false;
    for (const Vec3& v : ci)
        if (dj.distance(v) >= delta)
            return false;
    return true;
}

} // namespace hexdual
