// The hexmatch command line as a user runs it: output, JSON keys and counts, exit codes.
#include "hexdual/io.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include "cli_support.hpp"

using hexdual::make_grid;

TEST(Cli, InfoJsonHasTheDocumentedKeysAndExactGridCounts) {
    Dir d;
    hexdual::io::write(make_grid(5, 4, 3), d / "grid.exo");
    const Result r = run_stdout("info " + d / "grid.exo" + " --json");
    ASSERT_EQ(r.code, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["nodes"], 6 * 5 * 4);
    EXPECT_EQ(j["hexes"], 60);
    EXPECT_EQ(j["boundary_quads"], 2 * (20 + 12 + 15));
    EXPECT_EQ(j["sheets"], 5 + 4 + 3);
    EXPECT_EQ(j["self_intersecting_sheets"], 0);
    EXPECT_EQ(j["self_touching_sheets"], 0);
    EXPECT_EQ(j["columns"], 20 + 12 + 15);
    EXPECT_EQ(j["min_scaled_jacobian"], 1.0);
    EXPECT_TRUE(j["problems"].empty());
    ASSERT_EQ(j["surfaces"].size(), 6u);
    for (const auto& s : j["surfaces"]) {
        for (const char* key : {"id", "name", "quads", "chords", "closed_chords"})
            EXPECT_TRUE(s.contains(key)) << key;
        EXPECT_EQ(s["closed_chords"], 0);
    }
    EXPECT_EQ(j["surfaces"][4]["name"], "zmin");
    EXPECT_EQ(j["surfaces"][4]["quads"], 20);
    EXPECT_EQ(j["surfaces"][4]["chords"], 9);
}

TEST(Cli, InfoTextNamesProblemsWithTheirElements) {
    Dir d;
    auto m = make_grid(2, 1, 1);
    m.points.push_back({7, 7, 7}); // an unused node, id 12
    hexdual::io::write(m, d / "bad.vtu");
    const Result r = run("info " + d / "bad.vtu");
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.out.find("node 12 is used by no hex"), std::string::npos) << r.out;
}

TEST(Cli, ConvertWritesEveryFormatAndKeepsTheCounts) {
    Dir d;
    hexdual::io::write(make_grid(3, 2, 2), d / "in.vtu");
    for (const char* ext : {".vtk", ".msh", ".exo", ".e", ".vtu"}) {
        const std::string out = d / (std::string("out") + ext);
        const Result r = run("convert " + d / "in.vtu" + " " + out);
        ASSERT_EQ(r.code, 0) << r.out;
        const auto j = nlohmann::json::parse(run_stdout("info --json " + out).out);
        EXPECT_EQ(j["hexes"], 12) << ext;
        EXPECT_EQ(j["sheets"], 7) << ext;
    }
    const Result v22 = run("convert " + d / "in.vtu" + " " + d / "old.msh" + " --msh-version 2.2");
    EXPECT_EQ(v22.code, 0) << v22.out;
}

// A mesh of 20-node hexes: info shows it on its corners and says so (text and JSON); convert
// refuses it without --linear, naming the flag, and with it writes the linear mesh.
TEST(Cli, AQuadraticMeshIsShownOnItsCornersAndConvertedWithLinear) {
    Dir d;
    const std::string hex20 = std::string(HEXDUAL_RESOURCES) + "/plate-21x24-hex20.msh";
    const auto j = nlohmann::json::parse(run_stdout("info --json " + hex20).out);
    EXPECT_EQ(j["hexes"], 2016);
    EXPECT_EQ(j["nodes"], 22 * 25 * 5);
    EXPECT_EQ(j["quadratic_hexes"]["Hexahedron 20"], 2016);
    EXPECT_TRUE(j["problems"].empty()) << j["problems"].dump();
    const Result text = run("info " + hex20);
    EXPECT_EQ(text.code, 0);
    EXPECT_NE(text.out.find("note: read 2016 Hexahedron 20 as linear hexes"), std::string::npos)
        << text.out;
    EXPECT_NE(text.out.find("--linear"), std::string::npos) << text.out;
    const Result refused = run("convert " + hex20 + " " + d / "p.vtu");
    EXPECT_EQ(refused.code, 2) << refused.out;
    EXPECT_NE(refused.out.find("Rerun with --linear"), std::string::npos) << refused.out;
    EXPECT_FALSE(fs::exists(d / "p.vtu"));
    const Result linear = run("convert --linear " + hex20 + " " + d / "p.vtu");
    EXPECT_EQ(linear.code, 0) << linear.out;
    EXPECT_NE(linear.out.find("wrote " + d / "p.vtu" + ": 2750 nodes, 2016 hexes"),
              std::string::npos)
        << linear.out;
    // And back to 20-node hexes: as many mid-edge nodes as the Gmsh file had (the plate's edges).
    const Result back = run("convert --linear --quadratic " + hex20 + " " + d / "q.msh");
    EXPECT_EQ(back.code, 0) << back.out;
    EXPECT_NE(back.out.find("wrote " + d / "q.msh" +
                            ": 10215 nodes (2750 corners, 7465 mid-edge), 2016 20-node hexes"),
              std::string::npos)
        << back.out;
    const auto q = nlohmann::json::parse(run_stdout("info --json " + d / "q.msh").out);
    EXPECT_EQ(q["quadratic_hexes"]["Hexahedron 20"], 2016);
    EXPECT_EQ(q["curved_edges"], 0); // a flat plate
    // The curved shell sector: its edges around the axis have their nodes on the circles.
    const std::string shell = std::string(HEXDUAL_RESOURCES) + "/shell-mapped-a-hex20.msh";
    const auto s = nlohmann::json::parse(run_stdout("info --json " + shell).out);
    EXPECT_EQ(s["curved_edges"], 384);
    const Result shown = run("info " + shell);
    EXPECT_NE(shown.out.find("note: 384 of its edges are curved"), std::string::npos) << shown.out;
}

TEST(Cli, BadUsageAndBadFilesExitTwoWithAMessage) {
    Dir d;
    EXPECT_EQ(run("").code, 2);
    EXPECT_EQ(run("frobnicate x").code, 2);
    EXPECT_EQ(run("info").code, 2);
    const Result missing = run("info " + d / "missing.vtu");
    EXPECT_EQ(missing.code, 2);
    EXPECT_NE(missing.out.find("missing.vtu: no such file"), std::string::npos) << missing.out;
    std::ofstream(d / "junk.msh") << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 4";
    const Result junk = run("info " + d / "junk.msh");
    EXPECT_EQ(junk.code, 2) << junk.out;
    EXPECT_NE(junk.out.find("junk.msh"), std::string::npos) << junk.out;
    const Result bad_out = run("convert " + d / "junk.msh" + " " + d / "x.vtu");
    EXPECT_EQ(bad_out.code, 2);
    EXPECT_FALSE(fs::exists(d / "x.vtu"));
    hexdual::io::write(make_grid(1, 1, 1), d / "ok.vtu");
    const Result no_dir = run("convert " + d / "ok.vtu" + " " + d / "nowhere/x.vtu");
    EXPECT_EQ(no_dir.code, 2);
    EXPECT_NE(no_dir.out.find("does not exist"), std::string::npos) << no_dir.out;
    EXPECT_EQ(run("convert " + d / "ok.vtu" + " " + d / "x.stl").code, 2);
}

TEST(Cli, HelpTeachesAndExitsZero) {
    const Result r = run("--help");
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.out.find("info"), std::string::npos);
    EXPECT_NE(r.out.find("convert"), std::string::npos);
    EXPECT_NE(r.out.find("Exit codes"), std::string::npos);
    EXPECT_NE(r.out.find("--linear; --quadratic writes 20-node ones"), std::string::npos);
    // Each subcommand is listed in one line: match's long explanation is for `match --help`.
    const auto at = r.out.find("\n  match ");
    ASSERT_NE(at, std::string::npos) << r.out;
    EXPECT_LT(r.out.find('\n', at + 1) - at, 200u) << r.out.substr(at, 400);
    EXPECT_NE(run("match --help").out.find("Mesh matching (Staten, Shepherd, Shimada)"),
              std::string::npos);
    const Result sub = run("info --help");
    EXPECT_EQ(sub.code, 0);
    EXPECT_NE(sub.out.find("--json"), std::string::npos);
}

// The Gmsh API and Exodus II bring some 130 shared libraries, which took most of hexmatch's
// start-up: each is loaded (by the dynamic linker, which LD_DEBUG=files makes name every
// library it opens) only when it is needed: Gmsh when a .msh is written (hexmatch reads .msh
// itself), Exodus II when an .exo is read or written.
TEST(Cli, GmshAndExodusAreLoadedOnlyWhenTheirFilesAreReadOrWritten) {
    Dir d;
    hexdual::io::write(make_grid(2, 2, 2), d / "grid.vtu");
    hexdual::io::write(make_grid(2, 2, 2), d / "grid.msh");
    hexdual::io::write(make_grid(2, 2, 2), d / "grid.exo");
    struct Loaded {
        bool gmsh, exodus;
    };
    auto loads = [](const std::string& args) {
        const Result r =
            run_shell("LD_DEBUG=files " + std::string(HEXMATCH_EXE) + " " + args + " 2>&1");
        EXPECT_EQ(r.code, 0) << args << "\n" << r.out.substr(0, 2000);
        return Loaded{r.out.find("libgmsh") != std::string::npos,
                      r.out.find("libnetcdf") != std::string::npos};
    };
    for (const std::string& args :
         std::vector<std::string>{"--version", "info " + d / "grid.vtu", "info " + d / "grid.msh",
                                  "convert " + d / "grid.vtu" + " " + d / "copy.vtk",
                                  "convert " + d / "grid.msh" + " " + d / "copy.vtu"}) {
        const Loaded l = loads(args);
        EXPECT_FALSE(l.gmsh) << args;
        EXPECT_FALSE(l.exodus) << args;
    }
    for (const std::string& args :
         std::vector<std::string>{"convert " + d / "grid.vtu" + " " + d / "copy.msh"}) {
        const Loaded l = loads(args);
        EXPECT_TRUE(l.gmsh) << args;
        EXPECT_FALSE(l.exodus) << args;
    }
    for (const std::string& args : std::vector<std::string>{
             "info " + d / "grid.exo", "convert " + d / "grid.vtu" + " " + d / "copy.exo"}) {
        const Loaded l = loads(args);
        EXPECT_FALSE(l.gmsh) << args;
        EXPECT_TRUE(l.exodus) << args;
    }
    EXPECT_EQ(hexdual::io::read(d / "copy.msh").num_hexes(), 8);
    EXPECT_EQ(hexdual::io::read(d / "copy.exo").num_hexes(), 8);
}

TEST(Cli, InputFileIsNeverModified) {
    Dir d;
    hexdual::io::write(make_grid(2, 2, 2), d / "in.exo");
    auto bytes = [](const std::string& f) {
        std::ifstream in(f, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    const std::string before = bytes(d / "in.exo");
    ASSERT_EQ(run("info " + d / "in.exo").code, 0);
    ASSERT_EQ(run("convert " + d / "in.exo" + " " + d / "out.vtu").code, 0);
    EXPECT_EQ(bytes(d / "in.exo"), before);
}
