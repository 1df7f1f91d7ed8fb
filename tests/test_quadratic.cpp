// Quadratic hexes (20 and 27 nodes), as FE analysts' models often hold them. By default every
// reader refuses them, naming the type and the count and what to do; with
// io::ReadOptions::quadratic = Quadratic::corners (hexmatch --linear) each is read as the linear
// hex of its 8 corner nodes, quadratic surface quads as the quads of their 4, and the nodes no
// hex uses then are dropped, the others numbered on in their order. So the mesh read is the
// linear mesh on the same corners: exactly the one the linear file gives.
#include "hexdual/hex_tables.hpp"
#include "hexdual/io.hpp"
#include "meshes.hpp"
#include "serendipity.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

using namespace hexdual;
namespace fs = std::filesystem;

namespace {

const fs::path resources = HEXDUAL_RESOURCES;

io::ReadOptions on_corners() {
    io::ReadOptions o;
    o.quadratic = io::Quadratic::corners;
    return o;
}

std::string refusal(const fs::path& file, const io::ReadOptions& options = {}) {
    try {
        (void)io::read(file, nullptr, options);
    } catch (const InputError& e) {
        return e.what();
    }
    return {};
}

void expect_same_mesh(const HexMesh& got, const HexMesh& want) {
    ASSERT_EQ(got.num_points(), want.num_points());
    ASSERT_EQ(got.num_hexes(), want.num_hexes());
    for (Index v = 0; v < want.num_points(); ++v) {
        EXPECT_EQ(got.points[v].x, want.points[v].x) << "node " << v;
        EXPECT_EQ(got.points[v].y, want.points[v].y) << "node " << v;
        EXPECT_EQ(got.points[v].z, want.points[v].z) << "node " << v;
    }
    for (Index h = 0; h < want.num_hexes(); ++h) {
        EXPECT_EQ(got.hexes[h], want.hexes[h]) << "hex " << h;
        EXPECT_EQ(got.block[h], want.block[h]) << "hex " << h;
    }
    ASSERT_EQ(got.surface_quads.size(), want.surface_quads.size());
    for (std::size_t q = 0; q < want.surface_quads.size(); ++q) {
        EXPECT_EQ(got.surface_quads[q].nodes, want.surface_quads[q].nodes) << "quad " << q;
        EXPECT_EQ(got.surface_quads[q].surface, want.surface_quads[q].surface) << "quad " << q;
    }
    EXPECT_EQ(got.surface_names, want.surface_names);
    EXPECT_EQ(got.block_names, want.block_names);
}

// `grid`'s hexes as quadratic cells of VTK type `type` (25: 20 nodes, 29: 27), each with mid
// nodes of its own after the grid's points (the reader looks at the corners only), and its
// surface quads as quadratic quads (23: 8 nodes), their surface in CellEntityIds.
struct QuadraticCells {
    std::vector<Vec3> points;
    std::vector<std::vector<Index>> cells;
    std::vector<int> types, entity;

    QuadraticCells(const HexMesh& grid, int type) : points(grid.points.begin(), grid.points.end()) {
        const int per = type == 25 ? 20 : 27;
        for (const Hex& h : grid.hexes) {
            std::vector<Index> c(h.begin(), h.end());
            for (int k = 8; k < per; ++k) {
                c.push_back(static_cast<Index>(points.size()));
                const Vec3 p = grid.points[h[0]];
                points.push_back({p.x + 0.01 * k, p.y + 0.02, p.z + 0.03}); // (anywhere)
            }
            add(c, type, 1);
        }
        for (const SurfaceQuad& q : grid.surface_quads) {
            std::vector<Index> c(q.nodes.begin(), q.nodes.end());
            for (int k = 4; k < 8; ++k) {
                c.push_back(static_cast<Index>(points.size()));
                points.push_back(grid.points[q.nodes[0]]);
            }
            add(c, 23, q.surface);
        }
    }
    void add(std::vector<Index> c, int type, int id) {
        cells.push_back(std::move(c));
        types.push_back(type);
        entity.push_back(id);
    }

    fs::path write_legacy(const fs::path& file) const {
        std::ofstream o(file);
        o.precision(17);
        o << "# vtk DataFile Version 3.0\nquadratic\nASCII\nDATASET UNSTRUCTURED_GRID\n";
        o << "POINTS " << points.size() << " double\n";
        for (const Vec3& p : points)
            o << p.x << ' ' << p.y << ' ' << p.z << '\n';
        std::size_t size = 0;
        for (const auto& c : cells)
            size += 1 + c.size();
        o << "CELLS " << cells.size() << ' ' << size << '\n';
        for (const auto& c : cells) {
            o << c.size();
            for (const Index v : c)
                o << ' ' << v;
            o << '\n';
        }
        o << "CELL_TYPES " << cells.size() << '\n';
        for (const int t : types)
            o << t << '\n';
        o << "CELL_DATA " << cells.size()
          << "\nSCALARS CellEntityIds int 1\nLOOKUP_TABLE default\n";
        for (const int e : entity)
            o << e << '\n';
        return file;
    }

    fs::path write_vtu(const fs::path& file) const {
        std::ofstream o(file);
        o.precision(17);
        o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
             "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<UnstructuredGrid>\n"
          << "<Piece NumberOfPoints=\"" << points.size() << "\" NumberOfCells=\"" << cells.size()
          << "\">\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" "
             "format=\"ascii\">\n";
        for (const Vec3& p : points)
            o << p.x << ' ' << p.y << ' ' << p.z << '\n';
        o << "</DataArray>\n</Points>\n<Cells>\n"
             "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
        std::size_t end = 0;
        for (const auto& c : cells)
            for (const Index v : c)
                o << v << ' ';
        o << "\n</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
        for (const auto& c : cells)
            o << (end += c.size()) << ' ';
        o << "\n</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
        for (const int t : types)
            o << t << ' ';
        o << "\n</DataArray>\n</Cells>\n<CellData>\n"
             "<DataArray type=\"Int32\" Name=\"CellEntityIds\" format=\"ascii\">\n";
        for (const int e : entity)
            o << e << ' ';
        o << "\n</DataArray>\n</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
        return file;
    }
};

class QuadraticDir : public ::testing::Test {
protected:
    fs::path dir = fs::temp_directory_path() / ("hexdual-quadratic-" + std::to_string(getpid()));
    void SetUp() override { fs::create_directories(dir); }
    void TearDown() override { fs::remove_all(dir); }
};

} // namespace

TEST(Quadratic, AGmshHex20PlateIsRefusedByDefaultNamingTypeCountAndLinear) {
    const std::string why = refusal(resources / "plate-21x24-hex20.msh");
    EXPECT_NE(why.find("plate-21x24-hex20.msh: the mesh holds quadratic hexahedra (2016 "
                       "Hexahedron 20)"),
              std::string::npos)
        << why;
    EXPECT_NE(why.find("Rerun with --linear"), std::string::npos) << why;
}

// Gmsh numbers a second-order mesh's corner nodes as the first-order mesh's: read on its
// corners, the 20-node plate is plate-21x24.msh, node for node, hex for hex, surface for surface.
TEST(Quadratic, AGmshHex20PlateReadOnItsCornersIsTheLinearPlate) {
    io::ReadReport rep;
    const HexMesh got = io::read(resources / "plate-21x24-hex20.msh", &rep, on_corners());
    const HexMesh want = io::read(resources / "plate-21x24.msh");
    expect_same_mesh(got, want);
    ASSERT_EQ(rep.quadratic_hexes.size(), 1u);
    EXPECT_EQ(rep.quadratic_hexes.at("Hexahedron 20"), 2016);
    // 21 x 24 x 4 hexes have 22 x 25 x 5 corners and 21 x 25 x 5 + 22 x 24 x 5 + 22 x 25 x 4
    // mid-edge nodes.
    const int mid = 21 * 25 * 5 + 22 * 24 * 5 + 22 * 25 * 4;
    ASSERT_EQ(rep.warnings.size(), 1u);
    EXPECT_EQ(rep.warnings[0], "read 2016 Hexahedron 20 as linear hexes on their corner nodes; " +
                                   std::to_string(mid) + " nodes no hex uses were dropped");
}

// Both VTK readers (legacy and XML, each its own code): 20- and 27-node hexes, 8-node quads.
TEST_F(QuadraticDir, VtkQuadraticAndTriQuadraticHexesReadOnTheirCorners) {
    HexMesh want = make_grid(3, 2, 2);
    test::perturb(want, 0.1, 5);
    want.surface_names.clear(); // (the files have none)
    want.block_names.clear();
    want.surface_quads.clear();
    const Hex& first = want.hexes[0]; // its six faces, as surface 7
    for (const auto& fn : hex::faces)
        want.surface_quads.push_back(
            SurfaceQuad{Quad{first[fn[0]], first[fn[1]], first[fn[2]], first[fn[3]]}, 7});
    for (const int type : {25, 29}) {
        const QuadraticCells cells(want, type);
        for (const fs::path& f :
             {cells.write_legacy(dir / "q.vtk"), cells.write_vtu(dir / "q.vtu")}) {
            SCOPED_TRACE(f.filename().string() + ", VTK type " + std::to_string(type));
            const std::string why = refusal(f);
            EXPECT_NE(
                why.find(type == 25 ? "(12 QuadraticHexahedron)" : "(12 TriQuadraticHexahedron)"),
                std::string::npos)
                << why;
            io::ReadReport rep;
            const HexMesh got = io::read(f, &rep, on_corners());
            expect_same_mesh(got, want);
            ASSERT_EQ(rep.warnings.size(), 1u);
            const int dropped = 12 * (type == 25 ? 12 : 19) + 6 * 4;
            EXPECT_NE(
                rep.warnings[0].find(std::to_string(dropped) + " nodes no hex uses were dropped"),
                std::string::npos)
                << rep.warnings[0];
        }
    }
}

// A quadratic hex with fewer nodes than its type has is not taken for one.
TEST_F(QuadraticDir, AQuadraticHexWithTooFewNodesIsStillRefused) {
    const HexMesh grid = make_grid(1, 1, 1);
    std::ofstream o(dir / "short.vtk");
    o << "# vtk DataFile Version 3.0\nshort\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 8 double\n";
    for (const Vec3& p : grid.points)
        o << p.x << ' ' << p.y << ' ' << p.z << '\n';
    o << "CELLS 1 9\n8";
    for (const Index v : grid.hexes[0])
        o << ' ' << v;
    o << "\nCELL_TYPES 1\n25\n";
    o.close();
    const std::string why = refusal(dir / "short.vtk", on_corners());
    EXPECT_NE(why.find("not linear hexahedra (1 QuadraticHexahedron)"), std::string::npos) << why;
}

// Gmsh's 27-node hex (type 12) in a MSH 2.2 file: one hex on a 3 x 3 x 3 lattice of nodes, its
// corners listed first as a linear hex's. Read on them, it is the unit cube's hex, its 8 corners
// numbered in the order of their tags.
TEST_F(QuadraticDir, AGmshHex27ReadsOnItsCorners) {
    std::ofstream o(dir / "hex27.msh");
    o << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n27\n";
    auto tag = [](int i, int j, int k) { return 1 + i + 3 * j + 9 * k; };
    for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 3; ++i)
                o << tag(i, j, k) << ' ' << 0.5 * i << ' ' << 0.5 * j << ' ' << 0.5 * k << '\n';
    o << "$EndNodes\n$Elements\n1\n1 12 2 4 1";
    std::vector<int> nodes = {tag(0, 0, 0), tag(2, 0, 0), tag(2, 2, 0), tag(0, 2, 0),
                              tag(0, 0, 2), tag(2, 0, 2), tag(2, 2, 2), tag(0, 2, 2)};
    for (int t = 1; t <= 27; ++t)
        if (std::find(nodes.begin(), nodes.end(), t) == nodes.end())
            nodes.push_back(t);
    for (const int t : nodes)
        o << ' ' << t;
    o << "\n$EndElements\n";
    o.close();
    EXPECT_NE(refusal(dir / "hex27.msh").find("(1 Hexahedron 27)"), std::string::npos);
    const HexMesh m = io::read(dir / "hex27.msh", nullptr, on_corners());
    ASSERT_EQ(m.num_points(), 8);
    ASSERT_EQ(m.num_hexes(), 1);
    // the corners' tags in order: 1 3 7 9 19 21 25 27 -> 0..7
    EXPECT_EQ(m.hexes[0], (Hex{0, 1, 3, 2, 4, 5, 7, 6}));
    EXPECT_EQ(m.points[3].x, 1);
    EXPECT_EQ(m.points[3].y, 1);
    EXPECT_EQ(m.points[7].z, 1);
    EXPECT_EQ(m.block[0], 4);
}

// A surface quad on nodes that are no hex's corner (here, on a quadratic hex's mid nodes) has no
// place in the linear mesh: dropped, and the note counts it.
TEST_F(QuadraticDir, ASurfaceQuadOnMidNodesIsDroppedAndCounted) {
    HexMesh grid = make_grid(1, 1, 1);
    grid.surface_quads.clear();
    QuadraticCells cells(grid, 25);
    cells.add({8, 9, 10, 11, 12, 13, 14, 15}, 23, 3); // (the hex's own mid nodes)
    const fs::path f = cells.write_legacy(dir / "stray.vtk");
    io::ReadReport rep;
    const HexMesh got = io::read(f, &rep, on_corners());
    EXPECT_EQ(got.num_points(), 8);
    EXPECT_TRUE(got.surface_quads.empty());
    ASSERT_EQ(rep.warnings.size(), 1u);
    EXPECT_NE(rep.warnings[0].find("12 nodes no hex uses were dropped, and 1 surface quads on such "
                                   "nodes"),
              std::string::npos)
        << rep.warnings[0];
}

// Writing 20-node hexes (io::WriteOptions::quadratic, hexmatch --quadratic): one node per edge,
// at its middle, shared by every hex and surface quad on the edge.
TEST(Quadratic, MidEdgeNodesAreOnePerEdgeAtItsMiddleSharedByItsCells) {
    HexMesh grid = make_grid(3, 2, 1);
    // Two quads of the bottom face, with surface ids, on edges of the hexes.
    grid.surface_quads = {{{0, 4, 5, 1}, 7}, {{1, 5, 6, 2}, 7}};
    const MidEdgeNodes mid = mid_edge_nodes(grid);
    // 3 x 2 x 1 hexes: 3 x 3 x 2 edges along x, 4 x 2 x 2 along y, 4 x 3 x 1 along z.
    ASSERT_EQ(mid.points.size(), std::size_t{18 + 16 + 12});
    ASSERT_EQ(mid.hexes.size(), 6u);
    std::map<std::pair<Index, Index>, Index> node_of_edge;
    for (Index h = 0; h < grid.num_hexes(); ++h)
        for (int e = 0; e < 12; ++e) {
            const Index a = grid.hexes[h][quadratic_hex_edges[e][0]],
                        b = grid.hexes[h][quadratic_hex_edges[e][1]];
            const Index m = mid.hexes[h][e];
            ASSERT_GE(m, grid.num_points());
            ASSERT_LT(m, grid.num_points() + 46);
            EXPECT_EQ(mid.points[m - grid.num_points()], 0.5 * (grid.points[a] + grid.points[b]))
                << "hex " << h << " edge " << e;
            const auto [it, fresh] = node_of_edge.try_emplace({std::min(a, b), std::max(a, b)}, m);
            EXPECT_EQ(it->second, m) << "hex " << h << " edge " << e << ": another node";
        }
    EXPECT_EQ(node_of_edge.size(), mid.points.size()); // every node on one edge
    ASSERT_EQ(mid.quads.size(), 2u);
    for (std::size_t q = 0; q < 2; ++q)
        for (int e = 0; e < 4; ++e) {
            const Index a = grid.surface_quads[q].nodes[e],
                        b = grid.surface_quads[q].nodes[(e + 1) % 4];
            EXPECT_EQ(mid.quads[q][e], node_of_edge.at({std::min(a, b), std::max(a, b)}))
                << "quad " << q << " edge " << e;
        }
}

// In every format, the 20-node file is refused by default as quadratic, and read on its
// corners it is the linear file, node for node, hex for hex, surface for surface; the nodes
// dropped are its mid-edge nodes.
TEST_F(QuadraticDir, AQuadraticWriteReadsOnItsCornersAsTheLinearWriteInEveryFormat) {
    const HexMesh plate = io::read(resources / "plate-21x24.msh");
    const int mid = 21 * 25 * 5 + 22 * 24 * 5 + 22 * 25 * 4; // the plate's edges
    io::WriteOptions quadratic;
    quadratic.quadratic = true;
    for (const auto& [ext, type] :
         std::vector<std::pair<std::string, std::string>>{{"vtu", "QuadraticHexahedron"},
                                                          {"vtk", "QuadraticHexahedron"},
                                                          {"msh", "Hexahedron 20"},
                                                          {"exo", "HEX20 (20 nodes)"}}) {
        const fs::path linear = dir / ("linear." + ext), second = dir / ("quadratic." + ext);
        io::write(plate, linear);
        io::write(plate, second, quadratic);
        const std::string why = refusal(second);
        EXPECT_NE(why.find("quadratic hexahedra (2016 " + type + ")"), std::string::npos)
            << ext << ": " << why;
        io::ReadReport rep;
        const HexMesh got = io::read(second, &rep, on_corners());
        SCOPED_TRACE(ext);
        expect_same_mesh(got, io::read(linear));
        ASSERT_EQ(rep.warnings.size(), 1u);
        EXPECT_NE(
            rep.warnings[0].find("; " + std::to_string(mid) + " nodes no hex uses were dropped"),
            std::string::npos)
            << rep.warnings[0];
    }
}

// A curved quadratic model: Gmsh puts the mid-edge nodes of the shell sector's edges around the
// axis on their circles (on the two cylinder faces, 12 x 11 x 2 edges; on the end faces, whose
// parametrization is polar, 12 x 5 x 2), and the other edges' at their middle (to within 1e-8
// of the edge: less than the 1e-6 from which an edge counts as curved). Read on its
// corners, those 384 curved edges are kept (ReadReport::curved_edges); written with
// WriteOptions::curved, every format puts each node back where it was, so reading the file
// again gives the very same curved edges. Without them, the 20-node file's edges are straight.
TEST_F(QuadraticDir, CurvedMidEdgeNodesAreReadAndWrittenBackWhereTheyWere) {
    io::ReadReport input;
    const HexMesh shell = io::read(resources / "shell-mapped-a-hex20.msh", &input, on_corners());
    ASSERT_EQ(shell.num_hexes(), 12 * 10 * 6);
    EXPECT_EQ(input.curved_edges.size(), std::size_t{12 * 11 * 2 + 12 * 5 * 2});
    for (const std::string ext : {"vtu", "vtk", "msh", "exo"}) {
        SCOPED_TRACE(ext);
        io::WriteOptions w;
        w.quadratic = true;
        w.curved = &input.curved_edges;
        io::write(shell, dir / ("curved." + ext), w);
        io::write(shell, dir / ("linear." + ext));
        io::ReadReport again;
        expect_same_mesh(io::read(dir / ("curved." + ext), &again, on_corners()),
                         io::read(dir / ("linear." + ext)));
        EXPECT_TRUE(again.curved_edges == input.curved_edges)
            << again.curved_edges.size() << " curved edges read back";
        w.curved = nullptr;
        io::write(shell, dir / ("straight." + ext), w);
        io::ReadReport straight;
        (void)io::read(dir / ("straight." + ext), &straight, on_corners());
        EXPECT_EQ(straight.curved_edges.size(), 0u);
    }
}

// The library's Jacobian of a 20-node hex (shape functions differentiated by hand) against the
// tests' own (differentiated numerically), on a cube and on hexes with every node moved at
// random, some of them folded.
TEST(Quadratic, TheLeastJacobianOfA20NodeHexIsTheShapeFunctions) {
    const HexMesh unit = make_grid(1, 1, 1);
    std::array<Vec3, 20> cube;
    for (int k = 0; k < 8; ++k)
        cube[k] = unit.points[unit.hexes[0][k]];
    for (int e = 0; e < 12; ++e)
        cube[8 + e] = 0.5 * (cube[quadratic_hex_edges[e][0]] + cube[quadratic_hex_edges[e][1]]);
    EXPECT_NEAR(least_jacobian_quadratic(cube), 0.125, 1e-12);
    std::uint32_t seed = 12345;
    auto jitter = [&] {
        seed = seed * 1664525u + 1013904223u;
        return (static_cast<double>(seed >> 8) / (1u << 24) - 0.5) * 0.5; // -0.25 .. 0.25
    };
    int folded = 0;
    for (int trial = 0; trial < 200; ++trial) {
        std::array<Vec3, 20> x = cube;
        for (Vec3& p : x)
            p = p + Vec3{jitter(), jitter(), jitter()};
        const double mine = least_jacobian_quadratic(x);
        EXPECT_NEAR(mine, testing_support::least_jacobian_20(x), 1e-6) << "trial " << trial;
        folded += mine <= 0;
    }
    EXPECT_GT(folded, 0);   // the random hexes include folded ones
    EXPECT_LT(folded, 200); // and valid ones
}

// A curved node that would fold its hex is put at the middle of its edge; a gentler one is
// kept. (A unit cube's edge (0,1), bent into the cube by 0.1 of its length, then past its far
// side, by 1.2: a 20-node hex still holds together with the node 0.9 of the way across.)
TEST(Quadratic, ACurvedNodeThatWouldFoldItsHexIsWrittenStraight) {
    const HexMesh cube = make_grid(1, 1, 1);
    const Vec3 a = cube.points[cube.hexes[0][0]], b = cube.points[cube.hexes[0][1]];
    const Vec3 inward = cube.points[cube.hexes[0][3]] - a; // across the cube
    for (const auto& [sag, kept] : {std::pair{0.1, true}, std::pair{1.2, false}}) {
        CurvedEdges curved;
        const Vec3 bent = 0.5 * (a + b) + sag * inward;
        curved.add(a, b, bent);
        const MidEdgeNodes mid = mid_edge_nodes(cube, &curved);
        const Vec3 got = mid.points[mid.hexes[0][0] - cube.num_points()];
        EXPECT_EQ(got, kept ? bent : 0.5 * (a + b)) << "sag " << sag;
        EXPECT_EQ(mid.straightened, kept ? 0u : 1u) << "sag " << sag;
        std::array<Vec3, 20> x;
        for (int k = 0; k < 8; ++k)
            x[k] = cube.points[cube.hexes[0][k]];
        for (int e = 0; e < 12; ++e)
            x[8 + e] = mid.points[mid.hexes[0][e] - cube.num_points()];
        EXPECT_GT(least_jacobian_quadratic(x), 0) << "sag " << sag;
        x[8] = bent;
        EXPECT_EQ(least_jacobian_quadratic(x) > 0, kept) << "sag " << sag;
        // io::write says so, and the file holds the node where mid_edge_nodes put it.
        const fs::path f =
            fs::temp_directory_path() / ("hexdual-bent-" + std::to_string(getpid()) + ".vtu");
        io::WriteOptions w;
        w.quadratic = true;
        w.curved = &curved;
        const io::WriteReport written = io::write(cube, f, w);
        EXPECT_EQ(written.mid_edge_nodes, 12u);
        EXPECT_EQ(written.straightened, kept ? 0u : 1u) << "sag " << sag;
        io::ReadReport back;
        (void)io::read(f, &back, on_corners());
        EXPECT_EQ(back.curved_edges.size(), kept ? 1u : 0u) << "sag " << sag;
        fs::remove(f);
    }
}
