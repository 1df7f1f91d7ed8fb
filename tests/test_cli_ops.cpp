// The operator subcommands as a user runs them: exact counts in --json, a refusal exits 3 and
// writes nothing, bad arguments exit 2, the input is never modified.
#include "hexdual/io.hpp"

#include "cli_support.hpp"
#include "ops_support.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <fstream>

using namespace hexdual;
using hexdual::testing::grid_hex;
using hexdual::testing::grid_node;

namespace {

// A 4 x 3 x 2 grid in d/in.vtu.
std::string grid_file(const Dir& d, Index nx = 4, Index ny = 3, Index nz = 2) {
    const std::string f = d / "in.vtu";
    io::write(make_grid(nx, ny, nz), f);
    return f;
}

nlohmann::json json_of(const std::string& args) {
    const Result r = run_stdout(args + " --json");
    EXPECT_EQ(r.code, 0) << run(args).out;
    return nlohmann::json::parse(r.out, nullptr, false);
}

std::string edge(Index a, Index b) {
    return std::to_string(a) + "," + std::to_string(b);
}

} // namespace

TEST(CliOps, ExtractRemovesTheSheetAndReportsCountsBeforeAndAfter) {
    Dir d;
    const auto in = grid_file(d);
    const auto j = json_of("extract " + in + " -o " + d / "out.vtu" + " --edge " +
                           edge(grid_node(4, 3, 1, 0, 0), grid_node(4, 3, 2, 0, 0)));
    EXPECT_EQ(j["before"]["hexes"], 24);
    EXPECT_EQ(j["after"]["hexes"], 18);
    EXPECT_EQ(j["before"]["sheets"], 9);
    EXPECT_EQ(j["after"]["sheets"], 8);
    EXPECT_EQ(j["removed_hexes"].size(), 6u);
    EXPECT_EQ(io::read(d / "out.vtu").num_hexes(), 18);
}

TEST(CliOps, ARefusedExtractionExitsThreeAndWritesNothing) {
    Dir d;
    const auto in = grid_file(d, 3, 2, 1);
    const auto before = fs::last_write_time(in);
    const Result r = run("extract " + in + " -o " + d / "out.vtu" + " --edge " +
                         edge(grid_node(3, 2, 1, 1, 0), grid_node(3, 2, 1, 1, 1)));
    EXPECT_EQ(r.code, 3) << r.out;
    EXPECT_NE(r.out.find("refused"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("surface 5"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(d / "out.vtu"));
    EXPECT_EQ(fs::last_write_time(in), before);
}

TEST(CliOps, PillowReadsHexIdsFromAFile) {
    Dir d;
    const auto in = grid_file(d, 4, 4, 4);
    std::ofstream(d / "set.txt") << "# a 2x2x2 corner block\n"
                                 << grid_hex(4, 4, 0, 0, 0) << " " << grid_hex(4, 4, 1, 0, 0)
                                 << "\n"
                                 << grid_hex(4, 4, 0, 1, 0) << " " << grid_hex(4, 4, 1, 1, 0)
                                 << "\n"
                                 << grid_hex(4, 4, 0, 0, 1) << " " << grid_hex(4, 4, 1, 0, 1) << " "
                                 << grid_hex(4, 4, 0, 1, 1) << " " << grid_hex(4, 4, 1, 1, 1)
                                 << "\n";
    const auto j = json_of("pillow " + in + " -o " + d / "out.exo" + " --hexes " + d / "set.txt");
    EXPECT_EQ(j["after"]["hexes"], 64 + 12);
    EXPECT_EQ(j["after"]["sheets"], 13);
    EXPECT_EQ(j["created_hexes"].size(), 12u);
    EXPECT_EQ(j["smoothed"], true);
    EXPECT_GT(j["after"]["min_scaled_jacobian"].get<double>(), 0.2);
}

TEST(CliOps, PillowAlongTheBoundaryPutsAHexOnEveryFaceOfTheSetThere) {
    Dir d;
    const auto in = grid_file(d, 4, 4, 4);
    {
        std::ofstream all(d / "all.txt");
        for (Index h = 0; h < 64; ++h)
            all << h << "\n";
    }
    const auto j = json_of("pillow " + in + " -o " + d / "out.vtu" + " --hexes " + d / "all.txt" +
                           " --boundary all");
    EXPECT_EQ(j["after"]["hexes"], 64 + 6 * 16);
    EXPECT_EQ(j["after"]["sheets"], 12 + 1);
    EXPECT_GT(j["after"]["min_scaled_jacobian"].get<double>(), 0.2);
    const Result bad = run("pillow " + in + " -o " + d / "bad.vtu" + " --hexes " + d / "all.txt" +
                           " --boundary 1,nosuch");
    EXPECT_EQ(bad.code, 2);
    EXPECT_NE(bad.out.find("no boundary surface 'nosuch'; its surfaces are 1"), std::string::npos)
        << bad.out;
    EXPECT_FALSE(fs::exists(d / "bad.vtu"));
}

TEST(CliOps, DiceMakesKCopies) {
    Dir d;
    const auto in = grid_file(d);
    const auto j = json_of("dice " + in + " -o " + d / "out.msh" + " --copies 3 --edge " +
                           edge(grid_node(4, 3, 0, 1, 0), grid_node(4, 3, 0, 2, 0)));
    EXPECT_EQ(j["after"]["hexes"], 24 + 2 * 8);
    EXPECT_EQ(j["after"]["sheets"], 11);
}

TEST(CliOps, CollapseMergesTheDiagonalAlongTheColumn) {
    Dir d;
    const auto in = grid_file(d, 3, 3, 4);
    const Index a = grid_node(3, 3, 1, 1, 0), b = grid_node(3, 3, 2, 1, 0),
                c = grid_node(3, 3, 2, 2, 0), e = grid_node(3, 3, 1, 2, 0);
    const auto j = json_of("collapse " + in + " -o " + d / "out.vtu" + " --face " + edge(a, b) +
                           "," + edge(c, e) + " --merge " + edge(a, c));
    EXPECT_EQ(j["after"]["hexes"], 36 - 4);
    EXPECT_EQ(j["after"]["sheets"], j["before"]["sheets"]);
}

TEST(CliOps, InflateReadsQuadsAndTheNmeOption) {
    Dir d;
    const Index n = 6;
    io::write(make_grid(n, n, 1), d / "in.vtu");
    // The 4NMEset of Figure 9: a loop around [2,4]^2 whose corner (2,2) runs on to the boundary.
    {
        std::ofstream f(d / "q.txt");
        for (const auto& q : hexdual::testing::figure9(n))
            f << q[0] << " " << q[1] << " " << q[2] << " " << q[3] << "\n";
    }
    const auto cross = json_of("inflate " + d / "in.vtu" + " -o " + d / "x.vtu" + " --quads " +
                               d / "q.txt" + " --nme self-intersect");
    EXPECT_EQ(cross["after"]["hexes"], 36 + 12 + 1);
    EXPECT_EQ(cross["after"]["self_intersecting_sheets"], 1);
    const auto touch = json_of("inflate " + d / "in.vtu" + " -o " + d / "t.vtu" + " --quads " +
                               d / "q.txt" + " --nme self-touch");
    EXPECT_EQ(touch["after"]["hexes"], 36 + 12);
    EXPECT_EQ(touch["after"]["self_touching_sheets"], 1);
    const Result both = run("inflate " + d / "in.vtu" + " -o " + d / "b.vtu" + " --quads " +
                            d / "q.txt" + " --nme both");
    EXPECT_EQ(both.code, 3) << both.out;
    EXPECT_FALSE(fs::exists(d / "b.vtu"));
}

TEST(CliOps, SmoothImprovesAPerturbedGridAndKeepsItsCounts) {
    Dir d;
    HexMesh g = make_grid(4, 3, 2);
    g.points[grid_node(4, 3, 2, 1, 1)] = g.points[grid_node(4, 3, 2, 1, 1)] + Vec3{0.4, 0.3, 0.2};
    io::write(g, d / "in.vtu");
    const auto j = json_of("smooth " + d / "in.vtu" + " -o " + d / "out.vtu" + " --iterations 2");
    EXPECT_EQ(j["after"]["hexes"], 24);
    EXPECT_EQ(j["after"]["nodes"], 60);
    EXPECT_GT(j["after"]["min_scaled_jacobian"].get<double>(),
              j["before"]["min_scaled_jacobian"].get<double>());
}

TEST(CliOps, SmoothingRaisesAPillowsCornersThatNoSingleNodeMoveRaises) {
    // An 8 x 8 x 4 grid's top two layers pillowed along a strip two columns wide, the new nodes
    // left where the pillow put them: the sheet's corner hexes are rows of equal hexes at
    // 1/sqrt(2), where the guarded passes stall. The smoothing's patches around them (of
    // `hexmatch smooth` and of the operators) raise them.
    Dir d;
    const std::string in = grid_file(d, 8, 8, 4);
    {
        std::ofstream ids(d / "strip.txt");
        for (Index k = 2; k < 4; ++k)
            for (Index j = 0; j < 8; ++j)
                for (Index i = 3; i < 5; ++i)
                    ids << grid_hex(8, 8, i, j, k) << '\n';
    }
    const auto p = json_of("pillow " + in + " -o " + d / "pillowed.vtu" + " --no-smooth --hexes " +
                           d / "strip.txt");
    EXPECT_EQ(p["after"]["hexes"], 256 + 48);
    EXPECT_NEAR(p["after"]["min_scaled_jacobian"].get<double>(), 1 / std::sqrt(2.0), 1e-9);
    const auto j = json_of("smooth " + d / "pillowed.vtu" + " -o " + d / "out.vtu");
    EXPECT_EQ(j["after"]["hexes"], 256 + 48);
    EXPECT_GT(j["after"]["min_scaled_jacobian"].get<double>(), 0.8);
    const HexMesh out = io::read(d / "out.vtu");
    EXPECT_NEAR(hexdual::mesh_volume(out), 8 * 8 * 4, 1e-9);
    // The pillow's own smoothing does the same.
    const auto smoothed =
        json_of("pillow " + in + " -o " + d / "smoothed.vtu" + " --hexes " + d / "strip.txt");
    EXPECT_EQ(smoothed["after"]["hexes"], 256 + 48);
    EXPECT_GT(smoothed["after"]["min_scaled_jacobian"].get<double>(), 0.8);
}

TEST(CliOps, NoSmoothLeavesNewNodesWhereTheOperatorPutThem) {
    Dir d;
    const auto in = grid_file(d);
    const auto j = json_of("dice " + in + " -o " + d / "out.vtu" + " --no-smooth --edge " +
                           edge(grid_node(4, 3, 0, 0, 0), grid_node(4, 3, 1, 0, 0)));
    EXPECT_EQ(j["smoothed"], false);
    const HexMesh out = io::read(d / "out.vtu");
    for (Index v : j["created_nodes"].get<std::vector<Index>>())
        EXPECT_DOUBLE_EQ(out.points[v].x, 0.5);
}

TEST(CliOps, BadArgumentsExitTwo) {
    Dir d;
    const auto in = grid_file(d);
    const std::string o = " -o " + d / "out.vtu";
    EXPECT_EQ(run("extract " + in + o + " --edge 0,999").code, 2);
    EXPECT_EQ(run("extract " + in + o + " --edge 0,7").code, 2); // not an edge
    EXPECT_EQ(run("extract " + in + o + " --edge 0").code, 2);
    EXPECT_EQ(run("extract " + in + o + " --edge a,b").code, 2);
    EXPECT_EQ(run("dice " + in + o + " --edge 0,1 --copies 1").code, 2);
    EXPECT_EQ(run("collapse " + in + o + " --face 0,1,2,3 --merge 0,2").code, 2);
    std::ofstream(d / "bad.txt") << "1 2 x\n";
    EXPECT_EQ(run("pillow " + in + o + " --hexes " + d / "bad.txt").code, 2);
    std::ofstream(d / "far.txt") << "1 2 500\n";
    const Result far = run("pillow " + in + o + " --hexes " + d / "far.txt");
    EXPECT_EQ(far.code, 2);
    EXPECT_NE(far.out.find("hex 500 does not exist"), std::string::npos) << far.out;
    std::ofstream(d / "q3.txt") << "1 2 3\n";
    EXPECT_EQ(run("inflate " + in + o + " --quads " + d / "q3.txt").code, 2);
    EXPECT_EQ(run("inflate " + in + o + " --quads " + d / "q3.txt" + " --nme sideways").code, 2);
    EXPECT_FALSE(fs::exists(d / "out.vtu"));
}

TEST(CliOps, EveryOperatorHasHelp) {
    for (const char* sub : {"extract", "pillow", "dice", "collapse", "inflate", "smooth"}) {
        const Result r = run(std::string(sub) + " --help");
        EXPECT_EQ(r.code, 0) << sub;
        EXPECT_NE(r.out.find("--no-smooth"), std::string::npos) << sub;
        EXPECT_NE(r.out.find("--json"), std::string::npos) << sub;
    }
}
