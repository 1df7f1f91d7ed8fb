// The editable mesh: local incidences agree with the static Topology, and edits cost what they
// touch (the counts below would be off if an edit left a stale incidence behind).
#include "hexdual/edit.hpp"
#include "hexdual/ops/inflate.hpp"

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
    for (Index q = 0; q < t.num_quads(); ++q) {
        EXPECT_EQ(m.hexes_of_face(t.quad_nodes(q)).size(), t.is_boundary_quad(q) ? 1u : 2u);
        EXPECT_EQ(m.face_hex_count(t.quad_nodes(q)), t.is_boundary_quad(q) ? 1 : 2);
    }
    // Four nodes of one hex that are not one of its faces (a diagonal section): no hex has it.
    const Hex& h = g.hexes[0];
    EXPECT_EQ(m.face_hex_count({h[0], h[1], h[6], h[7]}), 0);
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

// Asked to stop at a hex, the search ends there: what matching uses to tell that a sheet leaves
// its region without walking the rest of it.
TEST(Edit, SheetSearchStopsAtTheFirstHexItIsToldTo) {
    const Index n = 6;
    EditableMesh m(make_grid(n, n, n));
    const LocalSheet whole = m.sheet(0, 1);
    ASSERT_EQ(whole.hexes.size(), static_cast<std::size_t>(n * n));
    EXPECT_FALSE(whole.stopped);
    const Index far = whole.hexes.back(); // the last the search reached
    const LocalSheet cut = m.sheet(0, 1, [far](Index h) { return h == far; });
    EXPECT_TRUE(cut.stopped);
    EXPECT_EQ(cut.hexes.back(), far);
    EXPECT_EQ(cut.hexes.size(), whole.hexes.size());
    const LocalSheet early = m.sheet(0, 1, [](Index h) { return h == 0; });
    EXPECT_TRUE(early.stopped);
    EXPECT_EQ(early.hexes, std::vector<Index>{0}); // hex 0 holds edge 0-1: the first one met
    const LocalSheet never = m.sheet(0, 1, [](Index) { return false; });
    EXPECT_FALSE(never.stopped);
    EXPECT_EQ(never.hexes.size(), whole.hexes.size());
}

// Two hexes side by side along x share one face: hex 0's x-high face (1) is hex 1's x-low (0).
// A 3x3x3 block has 6 * 9 boundary faces.
TEST(Edit, BoundaryFacesAreThoseNoOtherHexHas) {
    std::vector<std::size_t> want;
    for (std::size_t i = 0; i < 12; ++i)
        if (i != 6 * 0 + 1 && i != 6 * 1 + 0)
            want.push_back(i);
    EXPECT_EQ(boundary_faces(make_grid(2, 1, 1)), want);
    EXPECT_EQ(boundary_faces(make_grid(3, 3, 3)).size(), 6u * 9u);
    EXPECT_TRUE(boundary_faces(HexMesh{}).empty());
}

// In a 3x3x3 grid of hexes (4x4x4 nodes), a node inside has six edge neighbours, a corner
// three, and node 0's are the next along x, y and z.
TEST(Edit, EdgeNeighboursAreTheNodesOneEdgeAway) {
    EditableMesh m(make_grid(3, 3, 3));
    std::vector<Index> nb{99}; // cleared first
    m.edge_neighbours(0, nb);
    EXPECT_EQ(nb, (std::vector<Index>{1, 4, 16}));
    const Index inside = 1 + 4 * 1 + 16 * 1;
    m.edge_neighbours(inside, nb);
    EXPECT_EQ(nb, (std::vector<Index>{inside - 16, inside - 4, inside - 1, inside + 1, inside + 4,
                                      inside + 16}));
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

TEST(Edit, WithoutProjectionItClassifiesTheSameAndRefusesToProject) {
    const HexMesh g = make_grid(3, 2, 2);
    const EditableMesh with(g);
    const EditableMesh without(g, {}, EditableMesh::WithoutProjection{});
    ASSERT_EQ(without.num_nodes(), with.num_nodes());
    for (Index v = 0; v < with.num_nodes(); ++v)
        EXPECT_EQ(without.entity(v), with.entity(v)) << "node " << v;
    EXPECT_EQ(without.quad_surface({0, 1, 5, 4}), with.quad_surface({0, 1, 5, 4}));
    EXPECT_EQ(without.compact().surface_quads.size(), with.compact().surface_quads.size());
    const Entity on = with.entity(1); // on an edge of the bottom face
    ASSERT_NE(on.dim, Dim::volume);
    EXPECT_NO_THROW(with.project(on, {0.5, -1, -1}));
    EXPECT_THROW(without.project(on, {0.5, -1, -1}), std::logic_error);
    EXPECT_THROW(without.geometry(), std::logic_error);
}

TEST(Edit, ProjectingANodeStartsWhereItIsAndFindsTheSamePoint) {
    const EditableMesh m(make_grid(3, 2, 2));
    int checked[3] = {0, 0, 0}; // vertex, curve, surface
    for (Index v = 0; v < m.num_nodes(); ++v) {
        const Entity e = m.entity(v);
        if (e.dim == Dim::volume)
            continue;
        const Vec3 p = m.point(v) + Vec3{0.3, -0.2, 0.45};
        const Vec3 from_node = m.project_node(v, p), plain = m.project(e, p);
        EXPECT_NEAR(norm(from_node - plain), 0.0, 1e-12) << "node " << v;
        ++checked[static_cast<int>(e.dim)];
        if (e.dim == Dim::vertex) {
            EXPECT_EQ(from_node, m.point(v)) << "a geometric vertex stays where it is";
        }
    }
    EXPECT_EQ(checked[0], 8);
    EXPECT_GT(checked[1], 8);
    EXPECT_GT(checked[2], 8);
}

TEST(Edit, QuadSurfaceOfANewBoundaryQuadFollowsItsNodes) {
    EditableMesh m(make_grid(2, 2, 2));
    // Nodes of the z = 0 plane that are not an existing quad: all on surface 5.
    EXPECT_EQ(m.quad_surface({0, 1, 4, 3}), 5);
    EXPECT_EQ(m.quad_surface({1, 2, 5, 4}), 5);
}

TEST(Edit, Figure2SheetsFromTwoEdgesOneLayerAndOneSelfIntersecting) {
    // Edge A: a grid layer. Edge B: the self-intersecting sheet that Figure 9c's inflation
    // makes; the crossing hex holds two of its edge classes.
    const Index n = 6;
    EditableMesh m(make_grid(n, n, 1));
    const LocalSheet a = m.sheet(grid_node(n, n, 0, 0, 0), grid_node(n, n, 1, 0, 0));
    EXPECT_EQ(a.hexes.size(), static_cast<std::size_t>(n));
    EXPECT_FALSE(a.self_intersecting);
    const std::vector<Quad> quads = figure9(n);
    const auto r = ops::inflate_sheet(m, quads);
    ASSERT_TRUE(r);
    const LocalSheet b = m.sheet(r.sheet_edge[0], r.sheet_edge[1]);
    EXPECT_TRUE(b.self_intersecting);
    EXPECT_EQ(b.hexes.size(), quads.size() + 1);
    EXPECT_EQ(std::count_if(b.classes.begin(), b.classes.end(),
                            [](auto c) { return c == 3 || c == 5 || c == 6; }),
              1);
}

TEST(Edit, RollbackRestoresEveryIdAndIncidence) {
    const HexMesh g = make_grid(2, 2, 2);
    EditableMesh m(g);
    m.begin_edit();
    const Index v = m.add_node({9, 9, 9}, {});
    m.set_hex(0, {v, 1, 4, 3, 9, 10, 13, 12});
    m.remove_hex(7);
    m.add_hex({0, 1, 2, 3, 4, 5, 6, 7}, 1);
    m.move_node(13, {5, 5, 5});
    m.rollback();
    const auto s = snapshot(m);
    EXPECT_EQ(s.mesh.points, g.points);
    EXPECT_EQ(std::vector<Hex>(s.mesh.hexes.begin(), s.mesh.hexes.end()),
              std::vector<Hex>(g.hexes.begin(), g.hexes.end()));
    EXPECT_EQ(m.num_nodes(), g.num_points());
    EXPECT_EQ(m.hexes_of_node(0).size(), 1u);
    EXPECT_EQ(m.hexes_of_node(13).size(), 8u);
}

// A node's hexes are kept in place up to eight and on the heap past that: the list reads the
// same either way, in the order the hexes were linked, through removals, copies and moves.
TEST(Edit, TheHexesAtANodeKeepTheirOrderInPlaceAndPastEight) {
    detail::HexList l;
    std::vector<Index> want;
    for (Index h = 0; h < 20; ++h) {
        l.push_back(10 * h);
        want.push_back(10 * h);
        ASSERT_EQ(std::vector<Index>(l.begin(), l.end()), want) << "after " << h + 1;
    }
    l.remove(30);
    l.remove(150);
    l.remove(7); // not there: nothing changes
    std::erase(want, 30);
    std::erase(want, 150);
    EXPECT_EQ(std::vector<Index>(l.begin(), l.end()), want);
    EXPECT_TRUE(l.contains(190));
    EXPECT_FALSE(l.contains(30));
    const detail::HexList copy = l;
    detail::HexList moved = std::move(l);
    EXPECT_EQ(std::vector<Index>(copy.begin(), copy.end()), want);
    EXPECT_EQ(std::vector<Index>(moved.begin(), moved.end()), want);
    EXPECT_TRUE(l.empty()); // NOLINT(bugprone-use-after-move): a moved-from list is empty

    detail::HexList small;
    for (Index h : {5, 3, 9})
        small.push_back(h);
    detail::HexList small_moved = std::move(small);
    EXPECT_EQ(std::vector<Index>(small_moved.begin(), small_moved.end()),
              (std::vector<Index>{5, 3, 9}));

    // In a mesh: node 0 of a 2 x 2 x 2 grid gets eleven more hexes, loses two, and a rollback
    // gives it back its one.
    EditableMesh m(make_grid(2, 2, 2));
    m.begin_edit();
    std::vector<Index> added;
    for (int k = 0; k < 11; ++k)
        added.push_back(m.add_hex({0, 1, 4, 3, 9, 10, 13, 12}, 0));
    m.remove_hex(added[2]);
    m.remove_hex(0);
    std::vector<Index> expect(added.begin(), added.end());
    std::erase(expect, added[2]);
    const auto at0 = m.hexes_of_node(0);
    EXPECT_EQ(std::vector<Index>(at0.begin(), at0.end()), expect);
    m.rollback();
    const auto back = m.hexes_of_node(0);
    EXPECT_EQ(std::vector<Index>(back.begin(), back.end()), std::vector<Index>{0});
}

// The table of the original quads' surfaces (EditableMesh::quad_surface's first look-up) and of
// the boundary quads' ids (classify()): a quad is found by its nodes in any order, the first
// value given for it stays, a quad never added is not found, and it keeps every quad when it
// grows past the room reserved.
TEST(QuadTable, FindsEachQuadByItsNodesInAnyOrderAndKeepsTheFirstValue) {
    detail::QuadTable t;
    EXPECT_EQ(t.find(QuadKey({0, 1, 2, 3})), nullptr); // (empty: no room yet)
    t.reserve(10);
    for (Index i = 0; i < 1000; ++i) // far past the room reserved
        t.emplace(QuadKey({4 * i, 4 * i + 1, 4 * i + 2, 4 * i + 3}),
                  static_cast<std::int32_t>(i % 7));
    t.emplace(QuadKey({3, 2, 1, 0}), 99); // given again: the first stays
    for (Index i = 0; i < 1000; ++i) {
        const std::int32_t* s = t.find(QuadKey({4 * i + 3, 4 * i + 1, 4 * i, 4 * i + 2}));
        ASSERT_NE(s, nullptr) << i;
        EXPECT_EQ(*s, i % 7) << i;
    }
    EXPECT_EQ(t.find(QuadKey({0, 1, 2, 4})), nullptr);
    EXPECT_EQ(t.find(QuadKey({4000, 4001, 4002, 4003})), nullptr);
}
