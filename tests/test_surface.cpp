// Boundary surfaces as OpenMesh quad meshes and their chords (paper Section 2, Fig. 4).
#include "hexdual/surface.hpp"

#include "meshes.hpp"

#include <gtest/gtest.h>

#include <set>

using namespace hexdual;

namespace {
struct Box {
    HexMesh mesh;
    Topology topo;
    Classification cls;
    SheetSet sheets;
    explicit Box(HexMesh m)
        : mesh(std::move(m)), topo(mesh), cls(classify(mesh, topo)), sheets(all_sheets(topo)) {}
};
} // namespace

TEST(Surface, EachFaceOfAGridHasNxPlusNyChords) {
    const Index nx = 5, ny = 3, nz = 2;
    const Box b(make_grid(nx, ny, nz));
    const std::map<std::int32_t, Index> want{{1, ny + nz}, {2, ny + nz}, {3, nx + nz},
                                             {4, nx + nz}, {5, nx + ny}, {6, nx + ny}};
    for (const auto& [id, chords] : want) {
        const SurfaceMesh sm = surface_mesh(b.mesh, b.topo, b.cls, id);
        EXPECT_TRUE(sm.rejected_quads.empty());
        const auto cs = surface_chords(sm, b.mesh, b.topo, &b.sheets);
        EXPECT_EQ(static_cast<Index>(cs.size()), chords) << "surface " << id;
        for (const auto& c : cs) {
            EXPECT_FALSE(c.closed);
            EXPECT_FALSE(c.self_intersecting);
            EXPECT_EQ(c.polyline.size(), c.quads.size() + 2);
            EXPECT_EQ(c.edges.size(), c.quads.size() + 1);
        }
    }
}

TEST(Surface, ChordPolylineRunsFromEdgeMidpointThroughCentroids) {
    const Box b(make_grid(3, 2, 1));
    const SurfaceMesh sm = surface_mesh(b.mesh, b.topo, b.cls, 5); // z = 0, 3 x 2 quads
    for (const auto& c : surface_chords(sm, b.mesh, b.topo, &b.sheets)) {
        const Vec3 first = c.polyline.front(), last = c.polyline.back();
        // Ends lie on the face's boundary, centroids at half-integers.
        const bool along_x = c.quads.size() == 3;
        if (along_x) {
            EXPECT_EQ(std::min(first.x, last.x), 0.0);
            EXPECT_EQ(std::max(first.x, last.x), 3.0);
            EXPECT_EQ(first.y, last.y);
        } else {
            EXPECT_EQ(std::min(first.y, last.y), 0.0);
            EXPECT_EQ(std::max(first.y, last.y), 2.0);
        }
        for (std::size_t i = 1; i + 1 < c.polyline.size(); ++i) {
            EXPECT_EQ(c.polyline[i].x - std::floor(c.polyline[i].x), 0.5);
            EXPECT_EQ(c.polyline[i].z, 0.0);
        }
    }
}

TEST(Surface, ChordsBelongToTheSheetOfTheirEdgesAndDistinctChordsToDistinctSheets) {
    const Box b(make_grid(4, 3, 2));
    const SurfaceMesh sm = surface_mesh(b.mesh, b.topo, b.cls, 6);
    std::set<Index> sheets;
    for (const auto& c : surface_chords(sm, b.mesh, b.topo, &b.sheets)) {
        for (Index e : c.edges)
            EXPECT_EQ(b.sheets.edge_sheet[e], c.sheet);
        sheets.insert(c.sheet);
    }
    EXPECT_EQ(sheets.size(), 7u);
}

TEST(Surface, RingOuterWallHasOneClosedChord) {
    const int slices = 24; // 15 degrees per slice: below the 30 degree feature angle
    HexMesh m = test::make_twisted_ring(1, 0, slices);
    const Box b(std::move(m));
    // Feature angles split the ring's boundary into four walls; each wall is a band of
    // `slices` quads with one closed chord around it and `slices` open chords across it.
    ASSERT_EQ(b.cls.surface_ids.size(), 4u);
    for (auto id : b.cls.surface_ids) {
        const SurfaceMesh sm = surface_mesh(b.mesh, b.topo, b.cls, id);
        const auto cs = surface_chords(sm, b.mesh, b.topo, &b.sheets);
        EXPECT_EQ(cs.size(), static_cast<std::size_t>(slices + 1));
        int closed = 0;
        for (const auto& c : cs) {
            closed += c.closed;
            if (c.closed) {
                EXPECT_EQ(c.quads.size(), static_cast<std::size_t>(slices));
                EXPECT_EQ(c.polyline.front(), c.polyline.back());
            }
        }
        EXPECT_EQ(closed, 1);
    }
}
