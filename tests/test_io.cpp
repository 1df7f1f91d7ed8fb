// Every format round-trips node order, coordinates (bit for bit), hex order, blocks, surfaces and
// names; bad files are refused with a message naming the file and the problem.
#include "hexdual/hex_tables.hpp"
#include "hexdual/io.hpp"
#include "hexdual/quality.hpp"
#include "hexdual/summary.hpp"

#include "meshes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <unistd.h>

using namespace hexdual;
namespace fs = std::filesystem;

namespace {

class TempDir {
public:
    // One directory per process and test. A parameterised test's name has a '/' ("Keeps.../vtu"),
    // which would make a directory inside another that the destructor does not remove.
    TempDir() {
        std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
        std::replace(name.begin(), name.end(), '/', '-');
        path_ =
            fs::temp_directory_path() / ("hexdual-io-" + std::to_string(::getpid()) + "-" + name);
        fs::remove_all(path_);
        fs::create_directories(path_);
    }
    ~TempDir() { fs::remove_all(path_); }
    fs::path operator/(const std::string& name) const { return path_ / name; }
    const fs::path& path() const { return path_; }

private:
    fs::path path_;
};

// Two blocks, interleaved on purpose, a perturbed geometry and named surfaces.
HexMesh sample_mesh() {
    HexMesh m = make_grid(4, 3, 2);
    test::perturb(m, 0.1, 11);
    for (Index h = 0; h < m.num_hexes(); ++h)
        m.block[h] = (h % 3 == 0) ? 7 : 2;
    m.block_names = {{2, "steel"}, {7, "rubber"}};
    return m;
}

std::multiset<std::pair<std::int32_t, std::array<Index, 4>>> surface_set(const HexMesh& m) {
    std::multiset<std::pair<std::int32_t, std::array<Index, 4>>> s;
    for (const auto& q : m.surface_quads) {
        auto n = q.nodes;
        std::sort(n.begin(), n.end());
        s.insert({q.surface, n});
    }
    return s;
}

void write_text(const fs::path& p, const std::string& text) {
    std::ofstream(p) << text;
}

std::string error_of(const fs::path& p) {
    try {
        io::read(p);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

} // namespace

class RoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(RoundTrip, KeepsNodesHexesBlocksSurfacesAndNamesExactly) {
    TempDir dir;
    const HexMesh m = sample_mesh();
    const fs::path file = dir / ("mesh" + GetParam());
    io::WriteOptions opt;
    if (GetParam() == ".msh")
        opt.msh_version = 4.1;
    io::write(m, file, opt);
    const HexMesh r = io::read(file);
    ASSERT_EQ(r.points.size(), m.points.size());
    for (std::size_t i = 0; i < m.points.size(); ++i)
        ASSERT_EQ(r.points[i], m.points[i]) << "node " << i; // bit-exact
    EXPECT_EQ(r.hexes, m.hexes);
    EXPECT_EQ(r.block, m.block);
    EXPECT_EQ(r.block_names, m.block_names);
    EXPECT_EQ(surface_set(r), surface_set(m));
    EXPECT_EQ(r.surface_names, m.surface_names);
    EXPECT_EQ(scaled_jacobian_stats(r).min, scaled_jacobian_stats(m).min);
}

INSTANTIATE_TEST_SUITE_P(Formats, RoundTrip, ::testing::Values(".vtu", ".vtk", ".msh", ".exo"),
                         [](const auto& p) { return p.param.substr(1); });

TEST(RoundTrip, GmshVersion22ReadsBackTheSame) {
    TempDir dir;
    const HexMesh m = sample_mesh();
    io::write(m, dir / "old.msh", {2.2});
    std::ifstream in(dir / "old.msh");
    std::string line;
    std::getline(in, line);
    std::getline(in, line);
    EXPECT_EQ(line.substr(0, 3), "2.2");
    const HexMesh r = io::read(dir / "old.msh");
    EXPECT_EQ(r.points, m.points);
    EXPECT_EQ(r.hexes, m.hexes);
    EXPECT_EQ(surface_set(r), surface_set(m));
}

TEST(RoundTrip, ThroughEveryFormatInTurnKeepsTheSummary) {
    TempDir dir;
    HexMesh m = sample_mesh();
    const MeshSummary want = summarize(m);
    for (const char* ext : {".exo", ".msh", ".vtk", ".vtu", ".e"}) {
        const fs::path f = dir / (std::string("chain") + ext);
        io::write(m, f);
        m = io::read(f);
        const MeshSummary got = summarize(m);
        EXPECT_EQ(got.hexes, want.hexes) << ext;
        EXPECT_EQ(got.sheets, want.sheets) << ext;
        EXPECT_EQ(got.columns, want.columns) << ext;
        EXPECT_EQ(got.surfaces.size(), want.surfaces.size()) << ext;
        EXPECT_EQ(got.min_scaled_jacobian, want.min_scaled_jacobian) << ext;
    }
}

// A mirrored hex (corners in reversed order) is refused by default, naming it and the option
// that fixes it; Mirrored::fix re-orients it and says so; Mirrored::keep leaves it for inspection.
TEST(Read, MirroredHexesAreRefusedFixedOrKeptAsAsked) {
    TempDir dir;
    HexMesh m = make_grid(2, 2, 1);
    const Hex h = m.hexes[3];
    for (int i = 0; i < 8; ++i)
        m.hexes[3][i] = h[hex::mirror[i]];
    io::write(m, dir / "mirrored.vtu");
    const std::string refused = error_of(dir / "mirrored.vtu");
    EXPECT_NE(refused.find("1 of 4 hexes are mirrored"), std::string::npos) << refused;
    EXPECT_NE(refused.find("hex 3."), std::string::npos) << refused;
    EXPECT_NE(refused.find("--fix-orientation"), std::string::npos) << refused;
    io::ReadReport rep;
    const HexMesh fixed = io::read(dir / "mirrored.vtu", &rep, {io::Mirrored::fix});
    EXPECT_EQ(rep.reoriented_hexes, std::vector<Index>{3});
    EXPECT_GT(scaled_jacobian(fixed.corners(3)).value(), 0.99);
    io::ReadReport kept_rep;
    const HexMesh kept = io::read(dir / "mirrored.vtu", &kept_rep, {io::Mirrored::keep});
    EXPECT_TRUE(kept_rep.reoriented_hexes.empty());
    EXPECT_EQ(kept.hexes[3], m.hexes[3]);
    EXPECT_EQ(mirrored_hexes(kept), std::vector<Index>{3});
}

TEST(ReadErrors, MissingEmptyUnknownAndGarbageFilesNameTheFile) {
    TempDir dir;
    EXPECT_NE(error_of(dir / "nope.vtu").find("nope.vtu: no such file"), std::string::npos);
    write_text(dir / "empty.msh", "");
    EXPECT_NE(error_of(dir / "empty.msh").find("empty.msh: the file is empty"), std::string::npos);
    write_text(dir / "mesh.stl", "solid x\n");
    EXPECT_NE(error_of(dir / "mesh.stl").find("unknown file type '.stl'"), std::string::npos);
    for (const char* name : {"g.vtu", "g.vtk", "g.msh", "g.exo"}) {
        write_text(dir / name, "this is not a mesh at all\n\x01\x02\x03");
        const std::string err = error_of(dir / name);
        EXPECT_NE(err.find(name), std::string::npos) << err;
    }
}

TEST(ReadErrors, TruncatedFilesOfEveryFormatAreRefused) {
    TempDir dir;
    const HexMesh m = sample_mesh();
    for (const char* ext : {".vtu", ".vtk", ".msh", ".exo"}) {
        const fs::path whole = dir / (std::string("whole") + ext);
        io::write(m, whole);
        const auto size = fs::file_size(whole);
        for (double frac : {0.1, 0.5, 0.9}) {
            const fs::path cut = dir / (std::string("cut") + ext);
            std::ifstream in(whole, std::ios::binary);
            std::string bytes(static_cast<std::size_t>(size * frac), '\0');
            in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
            std::ofstream(cut, std::ios::binary) << bytes;
            EXPECT_FALSE(error_of(cut).empty()) << ext << " cut at " << frac;
        }
    }
}

// Gmsh is one state for the whole process (a ParaView session reads many files): after a file
// it cannot read, the next .msh is read as if nothing had happened, and so is a write.
TEST(ReadErrors, AnUnreadableMshDoesNotSpoilTheNextRead) {
    TempDir dir;
    const HexMesh m = sample_mesh();
    io::write(m, dir / "good.msh");
    ASSERT_EQ(io::read(dir / "good.msh").hexes, m.hexes);
    for (const char* garbage :
         {"this is not a mesh at all\n", "$MeshFormat\n4.1 0 8\n$Nodes\nx\n"}) {
        write_text(dir / "bad.msh", garbage);
        const std::string err = error_of(dir / "bad.msh");
        EXPECT_NE(err.find("bad.msh: "), std::string::npos) << err;
        const HexMesh again = io::read(dir / "good.msh");
        EXPECT_EQ(again.hexes, m.hexes) << "after " << garbage;
        EXPECT_EQ(again.block, m.block);
        io::write(m, dir / "again.msh");
        EXPECT_EQ(io::read(dir / "again.msh").hexes, m.hexes);
    }
}

// .msh is read by hexmatch itself. One hex and one quad, in MSH 4.1 and in MSH 2.2, ASCII, with
// parametric nodes listed out of order: the nodes come in the order of their tags, the hex in
// its entity's physical volume (4, "steel"), the quad on its entity's physical surface (7,
// "top"), exactly as reading through the Gmsh API made them.
TEST(Msh, BothVersionsGiveNodesByTagAndBlocksAndSurfacesByPhysicalGroup) {
    TempDir dir;
    write_text(dir / "v41.msh", R"($MeshFormat
4.1 0 8
$EndMeshFormat
$PhysicalNames
2
2 7 "top"
3 4 "steel"
$EndPhysicalNames
$Entities
0 0 1 1
5 0 0 1 1 1 1 1 7 0
9 0 0 0 1 1 1 1 4 0
$EndEntities
$Nodes
2 8 1 8
2 5 1 4
8
7
6
5
0 1 1 0 1
1 1 1 1 1
1 0 1 1 0
0 0 1 0 0
3 9 0 4
4
3
2
1
0 1 0
1 1 0
1 0 0
0 0 0
$EndNodes
$Elements
2 2 1 2
2 5 3 1
1 5 6 7 8
3 9 5 1
2 1 2 3 4 5 6 7 8
$EndElements
)");
    write_text(dir / "v22.msh", R"($MeshFormat
2.2 0 8
$EndMeshFormat
$PhysicalNames
2
2 7 "top"
3 4 "steel"
$EndPhysicalNames
$ParametricNodes
8
8 0 1 1 2 5 0 1
7 1 1 1 2 5 1 1
6 1 0 1 2 5 1 0
5 0 0 1 2 5 0 0
4 0 1 0 3 9
3 1 1 0 3 9
2 1 0 0 3 9
1 0 0 0 3 9
$EndParametricNodes
$Elements
2
1 3 2 7 5 5 6 7 8
2 5 2 4 9 1 2 3 4 5 6 7 8
$EndElements
)");
    for (const char* name : {"v41.msh", "v22.msh"}) {
        const HexMesh m = io::read(dir / name);
        ASSERT_EQ(m.num_points(), 8) << name;
        EXPECT_EQ(m.points[0], (Vec3{0, 0, 0})) << name;
        EXPECT_EQ(m.points[2], (Vec3{1, 1, 0})) << name;
        EXPECT_EQ(m.points[7], (Vec3{0, 1, 1})) << name;
        ASSERT_EQ(m.num_hexes(), 1) << name;
        EXPECT_EQ(m.hexes[0], (Hex{0, 1, 2, 3, 4, 5, 6, 7})) << name;
        EXPECT_EQ(m.block[0], 4) << name;
        EXPECT_EQ(m.block_names, (std::map<std::int32_t, std::string>{{4, "steel"}})) << name;
        ASSERT_EQ(m.surface_quads.size(), 1u) << name;
        EXPECT_EQ(m.surface_quads[0].nodes, (std::array<Index, 4>{4, 5, 6, 7})) << name;
        EXPECT_EQ(m.surface_quads[0].surface, 7) << name;
        EXPECT_EQ(m.surface_names, (std::map<std::int32_t, std::string>{{7, "top"}})) << name;
    }
    // Sections it does not read are passed over, even before $MeshFormat.
    std::ifstream v41(dir / "v41.msh");
    write_text(dir / "comments.msh", "$Comments\nmade by hand\n$EndComments\n" +
                                         std::string(std::istreambuf_iterator<char>(v41), {}) +
                                         "$NodeData\n1\n\"t\"\n$EndNodeData\n");
    EXPECT_EQ(io::read(dir / "comments.msh").hexes, io::read(dir / "v41.msh").hexes);
    // An element on a node the file does not define, and a section cut short, are refused.
    write_text(dir / "undefined.msh", R"($MeshFormat
2.2 0 8
$EndMeshFormat
$Nodes
1
1 0 0 0
$EndNodes
$Elements
1
1 5 2 1 1 1 2 3 4 5 6 7 8
$EndElements
)");
    EXPECT_NE(error_of(dir / "undefined.msh").find("node tag 2, which the file does not define"),
              std::string::npos)
        << error_of(dir / "undefined.msh");
    write_text(dir / "short.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n"
                                  "2 1 0 0\n$EndNodes\n");
    EXPECT_NE(error_of(dir / "short.msh").find("short.msh: "), std::string::npos);
    write_text(dir / "v40.msh", "$MeshFormat\n4 0 8\n$EndMeshFormat\n");
    EXPECT_NE(error_of(dir / "v40.msh").find("2.2 and 4.1 are"), std::string::npos)
        << error_of(dir / "v40.msh");
}

TEST(ReadErrors, LegacyCellsLargerThanDeclaredAreRefusedNotACrash) {
    TempDir dir;
    // 19 integers of cell data under a header that declares 17.
    write_text(dir / "lying.vtk", R"(# vtk DataFile Version 3.0
lying
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 9 double
0 0 0  1 0 0  1 1 0  0 1 0  0 0 1  1 0 1  1 1 1  0 1 1  2 0 0
CELLS 3 17
8 0 1 2 3 4 5 6 7
4 1 8 2 5
4 1 8 5 6
CELL_TYPES 3
12
10
10
)");
    const std::string err = error_of(dir / "lying.vtk");
    EXPECT_NE(err.find("cell 2 of CELLS runs past the declared size"), std::string::npos) << err;
}

TEST(ReadErrors, TetrahedraAreRefusedWithTheirTypeAndCount) {
    TempDir dir;
    write_text(dir / "mixed.vtk", R"(# vtk DataFile Version 3.0
mixed
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 9 double
0 0 0  1 0 0  1 1 0  0 1 0  0 0 1  1 0 1  1 1 1  0 1 1  2 0 0
CELLS 3 19
8 0 1 2 3 4 5 6 7
4 1 8 2 5
4 1 8 5 6
CELL_TYPES 3
12
10
10
)");
    const std::string err = error_of(dir / "mixed.vtk");
    EXPECT_NE(err.find("2 Tetra"), std::string::npos) << err;
    write_text(dir / "tet.msh", R"($MeshFormat
2.2 0 8
$EndMeshFormat
$Nodes
4
1 0 0 0
2 1 0 0
3 0 1 0
4 0 0 1
$EndNodes
$Elements
1
1 4 2 1 1 1 2 3 4
$EndElements
)");
    const std::string err2 = error_of(dir / "tet.msh");
    EXPECT_NE(err2.find("1 Tetrahedron"), std::string::npos) << err2;
}

TEST(Write, MissingOrReadOnlyFolderIsRefusedAndLeavesNoFile) {
    TempDir dir;
    const HexMesh m = make_grid(1, 1, 1);
    EXPECT_THROW(io::write(m, dir / "no" / "such" / "out.vtu"), InputError);
    fs::create_directories(dir / "ro");
    fs::permissions(dir / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    if (::geteuid() != 0) { // root may write anywhere
        EXPECT_THROW(io::write(m, dir / "ro" / "out.vtu"), InputError);
    }
    fs::permissions(dir / "ro", fs::perms::owner_all);
    EXPECT_TRUE(fs::is_empty(dir / "ro"));
}

TEST(Write, LeavesOnlyTheTargetFileBehind) {
    TempDir dir;
    const HexMesh m = make_grid(2, 2, 2);
    for (const char* name : {"a.vtu", "a.vtk", "a.msh", "a.exo"})
        io::write(m, dir / name);
    std::set<std::string> files;
    for (const auto& e : fs::directory_iterator(dir.path()))
        files.insert(e.path().filename().string());
    EXPECT_EQ(files, (std::set<std::string>{"a.vtu", "a.vtk", "a.msh", "a.exo"}));
}

namespace {

std::string bytes_of(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// 3 x 3 x 3 hexes of block 9 at x = 100, appended to m, their node ids counting from `base`.
void add_cube_beside(HexMesh& m, Index base) {
    const HexMesh more = make_grid(3, 3, 3);
    for (const Vec3& p : more.points)
        m.points.push_back(p + Vec3{100, 0, 0});
    for (const Hex& h : more.hexes) {
        Hex g = h;
        for (Index& v : g)
            v += base;
        m.add_hex(g, 9);
    }
}

} // namespace

// What `hexmatch match` does with the side that may not change: its .vtu blocks are compressed
// while the match runs, and the merged mesh, which begins with that side as it was, takes them.
TEST(WriteAhead, AMeshThatBeginsAsTheOneMadeAheadTakesItsBlocksAndTheFileIsTheSame) {
    TempDir dir;
    constexpr std::size_t mb = std::size_t{1} << 20;
    // 70 x 70 x 55 hexes: more than one full 1 MiB block in every array but the types (1 byte
    // per cell), and more than 262,144 hexes, so the block ids and offsets have one too.
    const HexMesh fixed = make_grid(70, 70, 55);
    const std::size_t nh = fixed.hexes.size(), np = fixed.points.size();
    const io::WriteAhead ahead(fixed);
    const std::size_t per_array[] = {nh * 4 / mb, np * sizeof(Vec3) / mb, nh * sizeof(Hex) / mb,
                                     nh * 4 / mb, nh / mb};
    std::size_t made = 0;
    for (std::size_t n : per_array)
        made += n;
    ASSERT_EQ(ahead.blocks(), made);
    ASSERT_EQ(made, 1 + 6 + 8 + 1 + 0);

    // The mesh itself: every block is taken, and the file is byte for byte a plain write's.
    io::write(fixed, dir / "plain.vtu");
    io::write(fixed, dir / "ahead.vtu", {4.1, &ahead});
    EXPECT_EQ(ahead.blocks_taken(), made);
    EXPECT_TRUE(bytes_of(dir / "ahead.vtu") == bytes_of(dir / "plain.vtu")); // (not printed)

    // A merged mesh: the same, then more hexes of another block; one node of the first part
    // moved (which a side that may not change never has: the block holding it is made again).
    HexMesh merged = fixed;
    add_cube_beside(merged, static_cast<Index>(np));
    merged.points[np / 2].x += 1e-9;
    io::write(merged, dir / "merged-plain.vtu");
    io::write(merged, dir / "merged-ahead.vtu", {4.1, &ahead});
    EXPECT_EQ(ahead.blocks_taken(), made + made - 1);
    EXPECT_TRUE(bytes_of(dir / "merged-ahead.vtu") == bytes_of(dir / "merged-plain.vtu"));
    const HexMesh back = io::read(dir / "merged-ahead.vtu");
    EXPECT_EQ(back.points.size(), merged.points.size());
    EXPECT_EQ(back.points[np / 2], merged.points[np / 2]);
    EXPECT_EQ(back.hexes, merged.hexes);
    EXPECT_EQ(back.block, merged.block);
}

// A mesh written in two parts (io::write(first, rest): what a match that leaves its kept side out
// writes) is the file of the joined mesh, byte for byte: in .vtu from both parts as they are
// (taking the blocks made ahead from the first: they are its very bytes), in any other format
// from a joined copy. An id of the rest beyond both parts' nodes is refused, by its value.
TEST(WriteAhead, AMeshWrittenInTwoPartsIsTheFileOfTheJoinedMesh) {
    TempDir dir;
    const HexMesh first = make_grid(70, 70, 55); // (blocks of 1 MiB in most arrays, as above)
    HexMesh rest; // 3 x 3 x 3 hexes beside it, one on its nodes, and both parts' quads tagged
    const Index base = first.num_points();
    add_cube_beside(rest, base);
    const HexMesh more = make_grid(3, 3, 3);
    rest.add_hex(first.hexes.front(), 9); // (a hex on the first part's nodes only)
    rest.surface_quads = first.surface_quads;
    for (const SurfaceQuad& q : more.surface_quads)
        rest.surface_quads.push_back(
            {{q.nodes[0] + base, q.nodes[1] + base, q.nodes[2] + base, q.nodes[3] + base},
             q.surface + 10});
    rest.block_names = {{1, "first"}, {9, "rest"}};
    rest.surface_names = {{11, "rest x low"}};
    HexMesh whole = rest;
    whole.points.insert(whole.points.begin(), first.points.begin(), first.points.end());
    whole.hexes.insert(whole.hexes.begin(), first.hexes.begin(), first.hexes.end());
    whole.block.insert(whole.block.begin(), first.block.begin(), first.block.end());

    const io::WriteAhead ahead(first);
    io::write(whole, dir / "joined.vtu");
    io::write(first, rest, dir / "parts.vtu");
    EXPECT_TRUE(bytes_of(dir / "parts.vtu") == bytes_of(dir / "joined.vtu")); // (not printed)
    io::write(first, rest, dir / "parts-ahead.vtu", {4.1, &ahead});
    EXPECT_EQ(ahead.blocks_taken(), ahead.blocks());
    EXPECT_TRUE(bytes_of(dir / "parts-ahead.vtu") == bytes_of(dir / "joined.vtu"));
    io::write(whole, dir / "joined.vtk");
    io::write(first, rest, dir / "parts.vtk");
    EXPECT_TRUE(bytes_of(dir / "parts.vtk") == bytes_of(dir / "joined.vtk"));
    const HexMesh back = io::read(dir / "parts.vtu");
    EXPECT_EQ(back.points.size(), whole.points.size());
    EXPECT_EQ(back.hexes, whole.hexes);
    EXPECT_EQ(back.block, whole.block);
    EXPECT_EQ(back.surface_quads.size(), whole.surface_quads.size());

    rest.hexes.back()[3] = base + rest.num_points(); // one past the last node of both
    try {
        io::write(first, rest, dir / "bad.vtu");
        FAIL() << "an id beyond the nodes was written";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("refers to node " +
                                             std::to_string(base + rest.num_points())),
                  std::string::npos)
            << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "bad.vtu"));
}
