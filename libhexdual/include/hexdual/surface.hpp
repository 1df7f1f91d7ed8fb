// A boundary surface as an OpenMesh PolyMesh of its quads, and its dual: the chords (paper
// Section 2, "Dual on the Boundary"). A chord is a class of topologically opposite edges of the
// surface's quad mesh; its polyline joins the centroids of the quads it crosses, extended at an
// open end to the midpoint of the end edge. Each chord belongs to one sheet.
#pragma once

#include "hexdual/classify.hpp"
#include "hexdual/dual.hpp"
#include "hexdual/mesh.hpp"
#include "hexdual/topology.hpp"

#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include <vector>

namespace hexdual {

using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<>;

struct SurfaceMesh {
    std::int32_t surface = 0;
    PolyMesh poly;
    std::vector<Index> node;           // PolyMesh vertex -> mesh node
    std::vector<Index> quad;           // PolyMesh face -> topology quad
    std::vector<Index> rejected_quads; // quads OpenMesh refused (non-manifold surface)
};

// Quads of `surface` oriented outward, so the PolyMesh's normals point out of the volume.
SurfaceMesh surface_mesh(const HexMesh& mesh, const Topology& topo, const Classification& cls,
                         std::int32_t surface);

struct Chord {
    std::int32_t surface = 0;
    std::vector<Index> edges;   // mesh edge ids, in walk order
    std::vector<Index> quads;   // topology quad ids, in walk order
    std::vector<Vec3> polyline; // see above; closed chords repeat their first point at the end
    bool closed = false;
    bool self_intersecting = false; // crosses one quad through both of its edge pairs
    Index sheet = -1;               // when sheets were given
};

std::vector<Chord> surface_chords(const SurfaceMesh& surface, const HexMesh& mesh,
                                  const Topology& topo, const SheetSet* sheets = nullptr);

} // namespace hexdual
