// The geometry nodes are projected back to (DESIGN.md "Data model"): the *original* boundary,
// frozen when it is built — each surface as the triangles of its quads, each curve as its
// segments, each vertex as its point — in CGAL AABB trees, so operators and smoothing can move
// nodes and put them back on the surface or curve they belong to (paper Section 2.1,
// geometric associativity). Also the distance from a point to a polyline, for chord pairing
// (Definition 1). CGAL stays inside geometry.cpp.
#pragma once

#include "hexdual/classify.hpp"
#include "hexdual/mesh.hpp"
#include "hexdual/topology.hpp"

#include <memory>
#include <span>
#include <vector>

namespace hexdual {

class BoundaryGeometry {
public:
    BoundaryGeometry(const HexMesh& mesh, const Topology& topo, const Classification& cls);
    ~BoundaryGeometry();
    BoundaryGeometry(BoundaryGeometry&&) noexcept;
    BoundaryGeometry& operator=(BoundaryGeometry&&) noexcept;

    // The closest point of the original surface / curve; vertices stay where they were; the
    // volume returns p unchanged.
    Vec3 project(Entity entity, Vec3 p) const;
    Vec3 project_to_surface(std::int32_t surface, Vec3 p) const;
    Vec3 project_to_curve(Index curve, Vec3 p) const;
    // The same, the search starting from `hint` (a point near the answer, e.g. where the node
    // was) instead of the trees' nearest reference point: the same closest point, found sooner.
    Vec3 project(Entity entity, Vec3 p, Vec3 hint) const;
    double distance_to_surface(std::int32_t surface, Vec3 p) const;

private:
    // (The search from `hint` when one is given.)
    Vec3 onto_surface(std::int32_t surface, Vec3 p, const Vec3* hint) const;
    Vec3 onto_curve(Index curve, Vec3 p, const Vec3* hint) const;
    struct Trees;
    std::unique_ptr<Trees> trees_;
};

// Distance from points to a fixed polyline (a chord's dual vertices joined in order).
class PolylineDistance {
public:
    explicit PolylineDistance(const std::vector<Vec3>& polyline);
    ~PolylineDistance();
    PolylineDistance(PolylineDistance&&) noexcept;
    PolylineDistance& operator=(PolylineDistance&&) noexcept;

    double distance(Vec3 p) const;
    Vec3 closest_point(Vec3 p) const;
    // The same distance, the search starting from `hint` (any point; the closer to the answer,
    // the faster), which becomes the closest point. Walking a nearby polyline vertex by vertex,
    // each answer is the next query's hint.
    double distance(Vec3 p, Vec3& hint) const;
    // The largest distance(p) of the points p of `from`, or `g` if that is larger; as soon as
    // it reaches `stop`, that value (>= stop). The points are walked in order, each search
    // starting where the last one ended (the first at this polyline's end nearer to the first
    // point). The same values as distance(p) point by point: a search is cut short only where
    // one segment is already no farther than `g` (the closest is then too), and that happens
    // at most points of two nearby chords.
    double farthest(std::span<const Vec3> from, double g, double stop) const;

private:
    struct Tree;
    std::unique_ptr<Tree> tree_;
};

// Distance from points to a fixed set of quads (each split into two triangles), e.g. another
// mesh's boundary surface: interface detection and the coincidence check (paper 4.1, beta).
class QuadSetDistance {
public:
    // anywhere: queries in any order (a kd-tree of reference points gives each its start);
    // walked: queries mostly come with a hint (distance(p, hint)), so there is no kd-tree.
    enum class Queries { anywhere, walked };
    QuadSetDistance(const std::vector<Vec3>& points, const std::vector<Quad>& quads,
                    Queries queries = Queries::anywhere);
    ~QuadSetDistance();
    QuadSetDistance(QuadSetDistance&&) noexcept;
    QuadSetDistance& operator=(QuadSetDistance&&) noexcept;
    bool empty() const;
    double distance(Vec3 p) const; // infinity when empty
    // The same, starting from `hint`, a point on the set near p (the answer for a neighbouring
    // point), which becomes p's closest point: much cheaper for a walk over nearby points.
    double distance(Vec3 p, Vec3& hint) const;
    Vec3 closest_point(Vec3 p) const;
    // Whether some point of the set lies within r of p: cheaper than the distance when most
    // points are (no closest point is searched for, and the search stops at the first quad).
    bool within(Vec3 p, double r) const;

private:
    struct Tree;
    std::unique_ptr<Tree> tree_;
};

// Definition 1 of the paper: chords c_i and c_j are equal within delta when every dual vertex
// of each lies within delta of the other.
bool chords_equal(const std::vector<Vec3>& ci, const std::vector<Vec3>& cj, double delta);

} // namespace hexdual
