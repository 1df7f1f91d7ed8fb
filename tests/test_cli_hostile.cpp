// Hostile and wrong inputs to the command line (issue #6): each is refused with the documented
// exit code and a message that names the problem, and in every case no output file (nor any
// temporary file) is left behind and the input files are byte-identical afterwards.
#include "hexdual/io.hpp"

#include "cli_support.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

using hexdual::HexMesh;
using hexdual::Index;
using hexdual::make_grid;

namespace {

std::string bytes(const fs::path& f) {
    std::ifstream in(f, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

std::set<std::string> listing(const fs::path& dir) {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir))
        names.insert(e.path().filename().string());
    return names;
}

// A legacy VTK file written by hand, so that it can hold what our writers never write.
struct Legacy {
    std::vector<std::string> points; // "x y z"
    std::vector<std::vector<Index>> cells;
    std::vector<int> types;
    std::string points_header; // overrides "POINTS n double"

    static Legacy of(const HexMesh& m) {
        Legacy l;
        for (const auto& p : m.points) {
            std::ostringstream s;
            s.precision(17);
            s << p.x << ' ' << p.y << ' ' << p.z;
            l.points.push_back(s.str());
        }
        for (const auto& h : m.hexes) {
            l.cells.emplace_back(h.begin(), h.end());
            l.types.push_back(12);
        }
        return l;
    }
    void write(const fs::path& f) const {
        std::ofstream o(f);
        o << "# vtk DataFile Version 3.0\nhostile\nASCII\nDATASET UNSTRUCTURED_GRID\n";
        o << (points_header.empty() ? "POINTS " + std::to_string(points.size()) + " double"
                                    : points_header)
          << "\n";
        for (const auto& p : points)
            o << p << "\n";
        std::size_t size = 0;
        for (const auto& c : cells)
            size += c.size() + 1;
        o << "CELLS " << cells.size() << " " << size << "\n";
        for (const auto& c : cells) {
            o << c.size();
            for (Index v : c)
                o << " " << v;
            o << "\n";
        }
        o << "CELL_TYPES " << types.size() << "\n";
        for (int t : types)
            o << t << "\n";
    }
};

// A below the plane z = 0 (4 x 4 top), B above it (6 x 6 bottom), both 4 x 4 wide.
HexMesh lower() {
    return make_grid(4, 4, 2, {1, 1, 1}, {0, 0, -2});
}
HexMesh upper(double z0 = 0, double width = 4) {
    return make_grid(6, 6, 2, {width / 6, width / 6, 4.0 / 6}, {0, 0, z0});
}

class Hostile : public ::testing::Test {
protected:
    Dir dir;
    std::string a, b; // the inputs of the case

    void SetUp() override {
        a = dir / "a.vtu";
        b = dir / "b.vtu";
        hexdual::io::write(lower(), a);
        hexdual::io::write(upper(), b);
    }

    // Runs hexmatch `args` (which writes dir/out.vtu if anything) and checks the exit code, that
    // the output names every one of `says`, that no file appeared in the folder and that every
    // input is byte-identical.
    void expect_refused(const std::string& args, int code, const std::vector<std::string>& says) {
        const auto before = listing(dir.path);
        std::map<std::string, std::string> contents;
        for (const auto& name : before)
            contents[name] = bytes(dir.path / name);
        const Result r = run(args);
        EXPECT_EQ(r.code, code) << args << "\n" << r.out;
        for (const auto& s : says)
            EXPECT_NE(r.out.find(s), std::string::npos) << "'" << s << "' not in:\n" << r.out;
        EXPECT_EQ(listing(dir.path), before) << "a file was left behind by: " << args;
        for (const auto& [name, text] : contents)
            EXPECT_EQ(bytes(dir.path / name), text) << name << " was changed by: " << args;
    }
    std::string match(const std::string& x, const std::string& y) const {
        return "match " + x + " " + y + " -o " + (dir / "out.vtu");
    }
};

TEST_F(Hostile, TetrahedraAndWedgesMixedInAreNamedByTypeAndCount) {
    Legacy l = Legacy::of(lower());
    l.cells.push_back({0, 1, 6, 25});
    l.cells.push_back({1, 2, 7, 26});
    l.cells.push_back({0, 1, 6, 25, 26, 31});
    l.types.insert(l.types.end(), {10, 10, 13});
    l.write(dir / "mixed.vtk");
    expect_refused(match(dir / "mixed.vtk", b), 2, {"mixed.vtk", "2 Tetra, 1 Wedge", "all-hex"});
    expect_refused("convert " + (dir / "mixed.vtk") + " " + (dir / "out.vtu"), 2,
                   {"2 Tetra, 1 Wedge"});
}

TEST_F(Hostile, InvertedHexesAreNamedByTheirIds) {
    HexMesh m = lower();
    std::swap(m.hexes[5][0], m.hexes[5][6]);
    std::swap(m.hexes[9][1], m.hexes[9][7]);
    hexdual::io::write(m, dir / "tangled.vtu");
    expect_refused(match(dir / "tangled.vtu", b), 2,
                   {"A has 2 inverted or degenerate hex(es)", "hex 5, 9.", "tangled.vtu"});
}

TEST_F(Hostile, DegenerateHexesAreNamedByTheirIds) {
    HexMesh m = lower();
    m.hexes[3][4] = m.hexes[3][0]; // a collapsed edge
    hexdual::io::write(m, dir / "degenerate.vtu");
    expect_refused(match(b, dir / "degenerate.vtu"), 2,
                   {"B has 1 inverted or degenerate hex(es)", "hex 3."});
}

TEST_F(Hostile, MirroredHexesAreRefusedUnlessFixOrientationIsGiven) {
    HexMesh m = lower();
    for (auto& h : m.hexes)
        h = {h[4], h[5], h[6], h[7], h[0], h[1], h[2], h[3]}; // top and bottom exchanged
    hexdual::io::write(m, dir / "mirrored.vtu");
    expect_refused(match(dir / "mirrored.vtu", b), 2,
                   {"mirrored.vtu", "32 of 32 hexes are mirrored", "--fix-orientation"});
    const Result fixed = run(match(dir / "mirrored.vtu", b) + " --fix-orientation");
    EXPECT_EQ(fixed.code, 0) << fixed.out;
    EXPECT_NE(fixed.out.find("32 mirrored hexes were re-oriented"), std::string::npos) << fixed.out;
    EXPECT_TRUE(fs::exists(dir / "out.vtu"));
}

TEST_F(Hostile, MeshesThatDoNotTouchExitThreeWithTheGap) {
    hexdual::io::write(upper(0.5), dir / "apart.vtu");
    expect_refused(match(a, dir / "apart.vtu"), 3,
                   {"do not touch", "are 0.5 apart", "zmax", "zmin", "No output was written"});
}

TEST_F(Hostile, FootprintsThatDifferExitThreeNamingTheCornerAndTheDistance) {
    hexdual::io::write(upper(0, 5), dir / "wider.vtu"); // 5 x 5 on A's 4 x 4
    expect_refused(match(a, dir / "wider.vtu"), 3,
                   {"has a corner at (4, 0, 0)", "(nearest: 1)", "4.1"});
}

TEST_F(Hostile, NonFiniteCoordinatesAreNamedByNode) {
    for (const std::string v : {"nan", "inf", "-inf"}) {
        Legacy l = Legacy::of(lower());
        l.points[7] = v + " 0 0";
        l.write(dir / "nonfinite.vtk");
        expect_refused(match(dir / "nonfinite.vtk", b), 2,
                       {"nonfinite.vtk", "node 7", "non-finite"});
        fs::remove(dir / "nonfinite.vtk");
    }
}

TEST_F(Hostile, NodeIdsOutOfRangeAreNamedByCell) {
    Legacy l = Legacy::of(lower());
    l.cells[2][3] = 9999;
    l.write(dir / "range.vtk");
    expect_refused(match(dir / "range.vtk", b), 2, {"range.vtk", "cell 2", "9999"});
    Legacy neg = Legacy::of(lower());
    neg.cells[4][0] = -3;
    neg.write(dir / "negative.vtk");
    expect_refused(match(dir / "negative.vtk", b), 2, {"negative.vtk", "cell 4"});
}

TEST_F(Hostile, EmptyFilesOfEveryFormatAreRefused) {
    for (const std::string ext : {".vtu", ".vtk", ".msh", ".exo"}) {
        const std::string f = dir / ("empty" + ext);
        std::ofstream{f};
        expect_refused(match(f, b), 2, {"empty" + ext, "the file is empty"});
        fs::remove(f);
    }
}

// A damaged Exodus II file that netCDF cannot open: refused with netCDF's reason and what to do,
// and none of exodusII's own report of the failure (eight lines on stderr) shown.
TEST_F(Hostile, ExodusFilesNetCdfCannotOpenAreRefusedWithItsReasonOnly) {
    const std::string f = dir / "damaged.exo";
    std::ofstream(f, std::ios::binary)
        << std::string("\x89HDF\r\n\x1a\n", 8) << std::string(300, '\x07');
    expect_refused(match(f, b), 2,
                   {"damaged.exo", "netCDF cannot open it (NetCDF: HDF error)", "write it again"});
    const Result r = run("info " + f);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_EQ(r.out.find("Exodus Library"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("failed to open"), std::string::npos) << r.out;
}

// An Exodus II file cut short (a copy that stopped): netCDF would read the missing bytes as zeros.
TEST_F(Hostile, ExodusFilesCutShortAreRefusedAsSuch) {
    const std::string whole = dir / "whole.exo", f = dir / "cut.exo";
    hexdual::io::write(lower(), whole);
    const std::string all = bytes(whole);
    std::ofstream(f, std::ios::binary) << all.substr(0, all.size() - 16);
    expect_refused(match(f, b), 2,
                   {"cut.exo", "not a whole Exodus II file",
                    "but the file has " + std::to_string(all.size() - 16) + " bytes",
                    "copy it again"});
}

// A .vtu cut short, in its data or only in its closing tags (where an ASCII file cut between two
// cell arrays loses one of them, and still parses).
TEST_F(Hostile, VtuFilesCutShortAreRefusedAsSuch) {
    const std::string whole = dir / "whole.vtu", f = dir / "cut.vtu";
    hexdual::io::write(lower(), whole);
    const std::string all = bytes(whole);
    for (const std::size_t keep : {all.size() / 2, all.size() - 16}) {
        std::ofstream(f, std::ios::binary) << all.substr(0, keep);
        expect_refused(match(f, b), 2,
                       {"cut.vtu", "not a whole .vtu file", "</VTKFile>", "write it again"});
    }
}

// A header that declares two billion points in a file of a few hundred bytes is refused without
// trying to allocate them.
TEST_F(Hostile, HugeDeclaredSizesInTinyFilesAreRefused) {
    Legacy l = Legacy::of(lower());
    l.points_header = "POINTS 2000000000 double";
    l.write(dir / "huge.vtk");
    expect_refused(match(dir / "huge.vtk", b), 2, {"huge.vtk", "2000000000"});
    std::ofstream(dir / "huge.msh") << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n"
                                       "1 2000000000 1 2000000000\n3 1 0 2000000000\n1\n2\n";
    expect_refused(match(dir / "huge.msh", b), 2,
                   {"huge.msh", "$Nodes declares 2000000000 entries"});
    {
        // Binary 4.1: the counts after $Nodes are four size_t.
        std::ofstream o(dir / "huge-binary.msh", std::ios::binary);
        o << "$MeshFormat\n4.1 1 8\n";
        const int one = 1;
        o.write(reinterpret_cast<const char*>(&one), sizeof one);
        o << "\n$EndMeshFormat\n$Nodes\n";
        const std::uint64_t counts[4] = {1, 3000000000ULL, 1, 3000000000ULL};
        o.write(reinterpret_cast<const char*>(counts), sizeof counts);
    }
    expect_refused(match(dir / "huge-binary.msh", b), 2,
                   {"huge-binary.msh", "$Nodes declares 3000000000 entries"});
    std::ofstream(dir / "huge.vtu")
        << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
           "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<UnstructuredGrid><Piece "
           "NumberOfPoints=\"2000000000\" NumberOfCells=\"1\">\n<Points><DataArray "
           "type=\"Float64\" NumberOfComponents=\"3\" format=\"appended\" offset=\"0\"/>"
           "</Points>\n<Cells><DataArray type=\"Int64\" Name=\"connectivity\" "
           "format=\"appended\" offset=\"0\"/><DataArray type=\"Int64\" Name=\"offsets\" "
           "format=\"appended\" offset=\"0\"/><DataArray type=\"UInt8\" Name=\"types\" "
           "format=\"appended\" offset=\"0\"/></Cells>\n</Piece></UnstructuredGrid>\n"
           "<AppendedData encoding=\"raw\">_AAAAAAAAAAAAAAAA</AppendedData></VTKFile>\n";
    expect_refused(match(dir / "huge.vtu", b), 2, {"huge.vtu", "more points or cells"});
}

// An output folder that does not exist, that is a file, or in which nothing may be created
// (/proc: read-only even for root, who may write into any folder whose mode says read-only).
// The path is checked before any work, so the refusal comes at once.
TEST_F(Hostile, OutputFoldersThatCannotBeWrittenAreRefusedBeforeTheWork) {
    expect_refused("match " + a + " " + b + " -o " + (dir / "missing/out.vtu"), 2,
                   {"missing", "does not exist"});
    expect_refused("match " + a + " " + b + " -o " + (dir / "a.vtu/out.vtu"), 2,
                   {"a.vtu is not a folder"});
    expect_refused("match " + a + " " + b + " -o /proc/hexmatch-out.vtu", 2,
                   {"cannot write /proc/hexmatch-out.vtu", "no file can be created in /proc"});
    expect_refused("convert " + a + " /proc/hexmatch-out.msh", 2, {"/proc"});
    expect_refused("smooth " + a + " -o /proc/hexmatch-out.vtu", 2, {"/proc"});
    expect_refused("match " + a + " " + b + " -o " + (dir / "out.vtu") +
                       " --report /proc/hexmatch-report.json",
                   2, {"cannot write the report to /proc/hexmatch-report.json"});
}

} // namespace
