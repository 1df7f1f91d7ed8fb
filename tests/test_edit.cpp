// The editable mesh: local incidences agree with the static Topology, and edits cost what they
// touch (the counts below would be off if an edit left a stale incidence behind).
#include "hexdual/edit.hpp"

#include "ops_support.hpp"

using namespace hexdual;
using namespace hexdual::testing;

TEST(Edit, EdgeAndFaceIncidencesAgreeWithTopology) {
    const HexMesh g = make_grid(3, 2, 2);
    const Topology t(g);
    EditableMesh m(g);
    for (Index e = 0; e < t.num_edges(); ++e) {
        const auto [a, b] = t.edge_nodes(e);
        EXPECT_EQ(m.hexes_of_edge(a, b).size(), t.edge_hexes(e).size());
        EXPECT_EQ(m.is_boundary_edge(a, b), t.boundary_edges()[e]);
    }
    for (Index q = 0; q < t.num_quads(); ++q)
        EXPECT_EQ(m.hexes_of_face(t.quad_nodes(q)).size(), t.is_boundary_quad(q) ? 1u : 2u);
}

TEST(Edit, TheSheetThroughAnEdgeIsTheSameAsTheKernels) {
    const HexMesh g = make_grid(3, 4, 2);
    const Topology t(g);
    EditableMesh m(g);
    const LocalSheet s = m.sheet(0, 1);
    const Sheet k = sheet_from_edge(t, t.find_edge(0, 1));
    EXPECT_EQ(s.edges.size(), k.edges.size());
    EXPECT_EQ(s.hexes.size(), k.hexes.size());
    EXPECT_FALSE(s.self_intersecting);
}

TEST(Edit, CompactDropsRemovedHexesAndUnusedNodesAndKeepsSurfaceTags) {
    EditableMesh m(make_grid(2, 1, 1));
    m.remove_hex(1);
    EditableMesh::Numbering num;
    const HexMesh out = m.compact(&num);
    EXPECT_EQ(out.num_hexes(), 1);
    EXPECT_EQ(out.num_points(), 8);
    EXPECT_EQ(num.hex[1], -1);
    EXPECT_EQ(num.node[2], -1); // node (2,0,0) belonged to the removed hex only
    // The six faces of the remaining hex are boundary quads; the one that was interior has no
    // tag of its own and gets none, the other five keep theirs.
    EXPECT_EQ(out.surface_quads.size(), 5u);
}

TEST(Edit, QuadSurfaceOfANewBoundaryQuadFollowsItsNodes) {
    EditableMesh m(make_grid(2, 2, 2));
    // Nodes of the z = 0 plane that are not an existing quad: all on surface 5.
    EXPECT_EQ(m.quad_surface({0, 1, 4, 3}), 5);
    EXPECT_EQ(m.quad_surface({1, 2, 5, 4}), 5);
}
