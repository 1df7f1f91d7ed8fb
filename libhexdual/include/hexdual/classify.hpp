// Geometric associativity (paper Section 2.1): every node is owned by a vertex, curve, surface or
// the volume. Surfaces come from the file's tagged boundary quads or, where the file tags none,
// from a feature angle between boundary quads. Curves are where two surfaces meet; vertices are
// where three or more meet, where a curve ends or branches, or where a curve turns sharply.
#pragma once

#include "hexdual/mesh.hpp"
#include "hexdual/topology.hpp"

#include <map>
#include <string>
#include <vector>

namespace hexdual {

enum class Dim : std::int8_t { vertex = 0, curve = 1, surface = 2, volume = 3 };

struct Entity {
    Dim dim = Dim::volume;
    std::int32_t id = 0; // vertex index, curve index, surface id; 0 for the volume
    friend bool operator==(Entity, Entity) = default;
};

struct ClassifyOptions {
    double feature_angle_deg = 30; // boundary quads whose normals differ by more start a new
                                   // surface; a curve turning by more has a vertex there
};

struct Curve {
    std::array<std::int32_t, 2> surfaces{}; // the two surfaces it separates (sorted)
    std::vector<Index> edges;               // mesh edge ids
};

struct Classification {
    std::vector<std::int32_t> quad_surface; // per topology quad; -1 for interior quads
    std::vector<Entity> node;               // per node
    std::vector<Curve> curves;
    std::vector<Index> vertex_node;        // vertex index -> mesh node
    std::vector<std::int32_t> surface_ids; // sorted, each surface once
    std::map<std::int32_t, std::string> surface_names;

    // True when `outer` contains `inner` (or they are the same entity): the volume contains
    // everything, a surface its curves and vertices, a curve its end vertices.
    bool contains(Entity outer, Entity inner) const;
    // Two nodes may be merged only when one's entity contains the other's.
    bool compatible(Entity a, Entity b) const { return contains(a, b) || contains(b, a); }
    // True when entity e lies on surface s: inside it, or on a curve or vertex bounding it.
    bool on_surface(Entity e, std::int32_t s) const;

    std::vector<std::vector<std::int32_t>> vertex_surfaces; // per vertex
    std::vector<std::vector<Index>> vertex_curves;          // per vertex
};

Classification classify(const HexMesh& mesh, const Topology& topo,
                        const ClassifyOptions& options = {});

} // namespace hexdual
