// hexmatch match as a user runs it: the table, the JSON report, the output file, the exit codes,
// and inputs that are never modified.
#include "cli_support.hpp"

#include "hexdual/io.hpp"
#include "serendipity.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

using namespace hexdual;
using testing_support::least_jacobian_20;

namespace {

const fs::path resources = HEXDUAL_RESOURCES;

std::string contents(const fs::path& f) {
    std::ifstream in(f, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

nlohmann::json json_file(const std::string& f) {
    std::ifstream in(f);
    return nlohmann::json::parse(in);
}

TEST(CliMatch, PlateAndStiffenerWithReport) {
    Dir dir;
    const std::string plate = (resources / "plate-21x24.msh").string();
    const std::string stiffener = (resources / "stiffener-29x30.msh").string();
    const std::string before_a = contents(plate), before_b = contents(stiffener);
    const auto r = run("match " + plate + " " + stiffener + " -o " + (dir / "joined.vtu") +
                       " --modify a --report " + (dir / "report.json"));
    ASSERT_EQ(r.code, 0) << r.out;
    // The table: both rows, with the element counts.
    EXPECT_NE(r.out.find("before matching"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("after matching"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("7236"), std::string::npos) << r.out;
    const auto j = json_file(dir / "report.json");
    EXPECT_TRUE(j["conforming"].get<bool>());
    EXPECT_EQ(j["before"]["elements"].get<int>(), 2016 + 5220);
    EXPECT_EQ(j["interface"]["chords_a"].get<int>(), 45);
    EXPECT_EQ(j["interface"]["chords_b"].get<int>(), 59);
    EXPECT_EQ(j["interface"]["quads_after"].get<int>(), 870);
    EXPECT_EQ(j["interface"]["chords_inserted_a"].get<int>(), 14);
    for (const char* k : {"pillow", "dice", "extract", "column_collapse", "inflate"})
        EXPECT_TRUE(j["operations"].contains(k)) << k;
    EXPECT_GE(j["after"]["min_scaled_jacobian"].get<double>(), 0.5872);
    EXPECT_GT(j["seconds"].get<double>(), 0.0);
    // The output is the merged mesh; the inputs are byte for byte as they were.
    const HexMesh out = io::read(dir / "joined.vtu");
    EXPECT_EQ(out.num_hexes(), j["after"]["elements"].get<int>());
    EXPECT_EQ(contents(plate), before_a);
    EXPECT_EQ(contents(stiffener), before_b);
}

TEST(CliMatch, TwoBlocksOfOneFile) {
    Dir dir;
    // One file holding both: convert each to .vtu, then join them without matching by hand.
    HexMesh a = io::read(resources / "plate-21x24.msh");
    const HexMesh b = io::read(resources / "stiffener-29x30.msh");
    const Index base = a.num_points();
    for (const Vec3& p : b.points)
        a.points.push_back(p);
    for (Index h = 0; h < b.num_hexes(); ++h) {
        Hex x = b.hexes[h];
        for (Index& v : x)
            v += base;
        a.add_hex(x, 2);
    }
    a.surface_quads.clear();
    io::write(a, dir / "model.vtu");
    const auto r = run("match " + (dir / "model.vtu") + " --block-a 1 --block-b 2 -o " +
                       (dir / "joined.exo") + " --modify a -q");
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_TRUE(r.out.empty()) << r.out; // -q
    const HexMesh out = io::read(dir / "joined.exo");
    EXPECT_EQ(out.num_hexes(), 3480 + 5220);
}

TEST(CliMatch, CannotMatchExitsThreeAndWritesNothing) {
    Dir dir;
    const auto r = run("match " + (resources / "plate-21x24.msh").string() + " " +
                       (resources / "stiffener-29x30.msh").string() + " -o " + (dir / "out.vtu") +
                       " --modify a --max-operations 2 --report " + (dir / "r.json"));
    EXPECT_EQ(r.code, 3) << r.out;
    EXPECT_NE(r.out.find("chord"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("No output was written"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(dir / "out.vtu"));
    const auto j = json_file(dir / "r.json");
    EXPECT_FALSE(j["conforming"].get<bool>());
    EXPECT_FALSE(j["unmatched"].empty());
    // Two mapped faces: no chord is taken in as its partner crosses, so none is in the way.
    for (const auto& u : j["unmatched"])
        EXPECT_TRUE(u["in_the_way"].is_array() && u["in_the_way"].empty()) << u;
    // The plate is thin: at depth 2 its region is all of it, so no deeper attempt follows and a
    // larger depth is not advised; the next attempts pair more loosely (two, three and four
    // times the derived gamma, 0.572). Each stops after 2 operations with 12 chords unpaired, so
    // the first is the one reported. Only B was kept as it is: freeing it is worth a try.
    ASSERT_EQ(j["attempts"].size(), 4u);
    for (std::size_t k = 0; k < 4; ++k) {
        EXPECT_TRUE(j["attempts"][k]["changed_through"].get<bool>()) << k;
        EXPECT_EQ(j["attempts"][k]["depth"], 2) << k;
        EXPECT_EQ(j["attempts"][k]["unpaired"], 12) << k;
        EXPECT_NEAR(j["attempts"][k]["gamma"].get<double>(), k == 0 ? 0 : (k + 1) * 0.5716, 1e-3)
            << k;
    }
    EXPECT_EQ(j["attempt_reported"], 0);
    EXPECT_NEAR(j["tolerances"]["gamma"].get<double>(), 0.5716, 1e-3);
    EXPECT_NE(r.out.find("The chords above are attempt 1's, which left the fewest unpaired."),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("Try --modify both, or a --gamma larger than 2.29"), std::string::npos)
        << r.out;
}

// With both sides free, a failed attempt is followed by one with only the finer side (B, the
// stiffener's 29 x 30 face: neither face has irregular nodes) changing, then by a deeper one
// until B is changed through (depth 4: its region is all of it), then by ones with two, three
// and four times the derived gamma. The message lists them, and advises only what was not tried:
// A alone.
// Every attempt leaves 12 chords unpaired but the second: B alone gives up its extra chords
// within its region, two at a time through one layer sheet (two column collapses and an
// extraction each); the two operations allowed take 4, and leave 10. That one is reported.
TEST(CliMatch, TheAdviceOnFailureIsWhatWasNotTried) {
    Dir dir;
    const auto r = run("match " + (resources / "plate-21x24.msh").string() + " " +
                       (resources / "stiffener-29x30.msh").string() + " -o " + (dir / "out.vtu") +
                       " --modify both --max-operations 2 --report " + (dir / "r.json"));
    EXPECT_EQ(r.code, 3) << r.out;
    EXPECT_NE(r.out.find("Attempts: 1: both sides, depth 2, 12 chord(s) unpaired; 2: B only, "
                         "depth 2, 10 chord(s) unpaired; 3: B only, depth 4, 12 chord(s) "
                         "unpaired (changed through); 4: B only, depth 4, gamma 1.14, 12 "
                         "chord(s) unpaired (changed through); 5: B only, depth 4, gamma 1.71, "
                         "12 chord(s) unpaired (changed through); 6: B only, depth 4, gamma "
                         "2.29, 12 chord(s) unpaired (changed through). The chords above are "
                         "attempt 2's, which left the fewest unpaired."),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("Try --modify a (the retries changed only B), or a --gamma larger than "
                         "2.29 for chords that are almost paired."),
              std::string::npos)
        << r.out;
    EXPECT_EQ(r.out.find("--modify both"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("--depth"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(dir / "out.vtu"));
    const auto j = json_file(dir / "r.json");
    ASSERT_EQ(j["attempts"].size(), 6u);
    EXPECT_EQ(j["attempts"][1]["modify"], "b");
    EXPECT_EQ(j["attempts"][2]["depth"], 4);
    EXPECT_GT(j["attempts"][3]["gamma"].get<double>(), 0);
    EXPECT_EQ(j["attempts"][5]["depth"], 4);
    // No dice left as many chords unpaired as before it, so no attempt is made without them.
    for (const auto& a : j["attempts"])
        EXPECT_TRUE(a["repeat_fruitless_dice"].get<bool>());
    EXPECT_EQ(j["attempt_reported"], 1);
    EXPECT_EQ(j["modify"], "b");
    EXPECT_EQ(j["depth"], 2);
    EXPECT_EQ(j["unmatched"].size(), 10u);
    EXPECT_EQ(j["interface"]["extractions_of_two_chords"], 2);
}

// The paved 0.85 face against the mapped 10 x 10 one, no deeper than 4 layers: the retries
// change A alone (the paved side takes the mapped structure), and fail. B alone would have to
// take A's paved structure, which it does only changed through (as A was not), so that is not
// advised; a larger depth is.
TEST(CliMatch, TheAdviceDoesNotAskAMappedFaceToTakeAPavedOne) {
    Dir dir;
    const auto r = run("match " + (resources / "paved-mid-a.msh").string() + " " +
                       (resources / "mapped-10-b.msh").string() + " -o " + (dir / "out.vtu") +
                       " --max-depth 4 --report " + (dir / "r.json"));
    EXPECT_EQ(r.code, 3) << r.out;
    const auto j = json_file(dir / "r.json");
    ASSERT_GE(j["attempts"].size(), 2u);
    for (std::size_t k = 1; k < j["attempts"].size(); ++k)
        EXPECT_EQ(j["attempts"][k]["modify"], "a") << k;
    EXPECT_NE(r.out.find("Try a larger --max-depth, or a --gamma larger than"), std::string::npos)
        << r.out;
    EXPECT_EQ(r.out.find("--modify b"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(dir / "out.vtu"));
}

// Section 5.1's pair, only the mapped side (B) changing, through (depth 8), without smoothing:
// B tries to take A's paved face whole, the chords crossed most first and then in A's order, and
// both times a pillow is refused for an inverted hex. The message and the report say which
// chords, where, and what to do (smooth); done so, the same run matches.
TEST(CliMatch, WhenTakingThePavedFaceWholeIsTakenBackTheMessageSaysWhy) {
    Dir dir;
    const std::string args = "match " + (resources / "paved-a.msh").string() + " " +
                             (resources / "mapped-b.msh").string() + " -o " + (dir / "out.vtu") +
                             " --modify b --depth 8 --no-retry";
    const auto r = run(args + " --no-smooth --report " + (dir / "r.json"));
    EXPECT_EQ(r.code, 3) << r.out;
    const std::string said = "Taking the other face whole (B changed through) was tried and taken "
                             "back: most crossed chords first: taking chord 31 of the other face, "
                             "from (0.9375, 10, 4) to (10, 0.3125, 4): pillow: pillowing the "
                             "shrink set would leave hex ";
    const auto at = r.out.find(said);
    ASSERT_NE(at, std::string::npos) << r.out;
    const std::string line = r.out.substr(at, r.out.find('\n', at) - at);
    EXPECT_NE(line.find("(smoothing was off; try again without --no-smooth)"), std::string::npos)
        << line;
    EXPECT_NE(line.find("; in the other face's order: taking chord "), std::string::npos) << line;
    const auto j = json_file(dir / "r.json");
    EXPECT_FALSE(j["interface"]["took_every_chord"].get<bool>());
    const std::string why = j["interface"]["took_every_chord_refusal"];
    EXPECT_NE(line.find(why), std::string::npos) << why;
    EXPECT_FALSE(fs::exists(dir / "out.vtu"));
    const auto smoothed = run(args + " --report " + (dir / "r2.json"));
    EXPECT_EQ(smoothed.code, 0) << smoothed.out;
    const auto j2 = json_file(dir / "r2.json");
    EXPECT_TRUE(j2["interface"]["took_every_chord"].get<bool>());
    EXPECT_EQ(j2["interface"]["took_every_chord_refusal"], "");
}

// --no-retry: the one attempt asked for. B is not changed through at depth 2, so a larger depth
// is worth a try.
TEST(CliMatch, NoRetryMakesOneAttempt) {
    Dir dir;
    const auto r = run("match " + (resources / "plate-21x24.msh").string() + " " +
                       (resources / "stiffener-29x30.msh").string() + " -o " + (dir / "out.vtu") +
                       " --modify both --max-operations 2 --no-retry --report " + (dir / "r.json"));
    EXPECT_EQ(r.code, 3) << r.out;
    EXPECT_EQ(r.out.find("Attempts:"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("Try a larger --depth, or a larger --gamma"), std::string::npos) << r.out;
    const auto j = json_file(dir / "r.json");
    ASSERT_EQ(j["attempts"].size(), 1u);
    EXPECT_EQ(j["attempts"][0]["modify"], "both");
    EXPECT_FALSE(j["attempts"][0]["changed_through"].get<bool>());
}

// The side that may not change comes first in the output, as it was read, and its .vtu blocks
// are compressed while the match runs: the file is still exactly what a plain write makes
// (`hexmatch convert` of it writes it again without any block made ahead).
TEST(CliMatch, TheKeptSideCompressedAheadMakesTheFileAPlainWriteMakes) {
    Dir dir;
    // A: 40 x 40 x 30 (its points and hexes each more than one 1 MiB block), kept; B on it,
    // 28 x 28 x 10, taking A's 12 + 12 more chords.
    const HexMesh a = make_grid(40, 40, 30, {1.0 / 40, 1.0 / 40, 1.0 / 40}, {0, 0, -0.75});
    HexMesh b = make_grid(28, 28, 10, {1.0 / 28, 1.0 / 28, 1.0 / 28});
    for (auto& blk : b.block)
        blk = 2;
    ASSERT_GT(a.points.size() * sizeof(Vec3), std::size_t{1} << 20);
    io::write(a, dir / "a.vtu");
    io::write(b, dir / "b.vtu");
    const auto r = run("match " + (dir / "a.vtu") + " " + (dir / "b.vtu") + " -o " +
                       (dir / "joined.vtu") + " --modify b -q");
    ASSERT_EQ(r.code, 0) << r.out;
    const auto c = run("convert " + (dir / "joined.vtu") + " " + (dir / "again.vtu"));
    ASSERT_EQ(c.code, 0) << c.out;
    const std::string joined = contents(dir / "joined.vtu");
    EXPECT_GT(joined.size(), std::size_t{1} << 20);
    EXPECT_TRUE(joined == contents(dir / "again.vtu")); // (not printed: binary)
    // And A is in it as it was: its nodes and hexes first, with their numbers.
    const HexMesh out = io::read(dir / "joined.vtu");
    ASSERT_GT(out.num_hexes(), a.num_hexes());
    for (Index v = 0; v < a.num_points(); ++v)
        ASSERT_EQ(out.points[v], a.points[v]) << "node " << v;
    for (Index h = 0; h < a.num_hexes(); ++h)
        ASSERT_EQ(out.hexes[h], a.hexes[h]) << "hex " << h;
}

// Bad usage exits 2; two meshes that do not touch cannot be matched: exit 3.
TEST(CliMatch, BadInputExitsTwoAndMeshesApartThree) {
    Dir dir;
    const std::string plate = (resources / "plate-21x24.msh").string();
    EXPECT_EQ(run("match " + plate + " -o " + (dir / "o.vtu")).code, 2); // one mesh, no blocks
    EXPECT_EQ(run("match " + plate + " " + plate + " -o " + (dir / "o.vtu") + " --modify c").code,
              2);
    const auto far = run("match " + plate + " " + (resources / "mapped-b.msh").string() + " -o " +
                         (dir / "o.vtu"));
    EXPECT_EQ(far.code, 3) << far.out; // the plate and mapped-b do not touch
    EXPECT_NE(far.out.find("do not touch"), std::string::npos) << far.out;
    EXPECT_NE(far.out.find("apart"), std::string::npos) << far.out;
    EXPECT_FALSE(fs::exists(dir / "o.vtu"));
}

// The paper's plate meshed with 20-node hexes: refused without --linear (exit 2, naming the
// type and the flag); with it, matched on its corners into the very file the linear plate gives.
TEST(CliMatch, AQuadraticPlateMatchesWithLinearAsTheLinearPlateDoes) {
    Dir dir;
    const std::string hex20 = (resources / "plate-21x24-hex20.msh").string();
    const std::string plate = (resources / "plate-21x24.msh").string();
    const std::string stiffener = (resources / "stiffener-29x30.msh").string();
    const auto refused = run("match " + hex20 + " " + stiffener + " -o " + (dir / "q.vtu"));
    EXPECT_EQ(refused.code, 2) << refused.out;
    EXPECT_NE(refused.out.find("2016 Hexahedron 20"), std::string::npos) << refused.out;
    EXPECT_NE(refused.out.find("--linear"), std::string::npos) << refused.out;
    EXPECT_FALSE(fs::exists(dir / "q.vtu"));
    const auto q =
        run("match " + hex20 + " " + stiffener + " -o " + (dir / "q.vtu") + " --modify a --linear");
    ASSERT_EQ(q.code, 0) << q.out;
    EXPECT_NE(q.out.find("note: " + hex20 + ": read 2016 Hexahedron 20 as linear hexes"),
              std::string::npos)
        << q.out;
    const auto l =
        run("match " + plate + " " + stiffener + " -o " + (dir / "l.vtu") + " --modify a");
    ASSERT_EQ(l.code, 0) << l.out;
    EXPECT_TRUE(contents(dir / "q.vtu") == contents(dir / "l.vtu"));
}

// --quadratic writes the match with 20-node hexes: read on its corners, that file is the
// linear match, and it has the merged mesh's mid-edge nodes besides (an Exodus model for a
// quadratic analysis).
TEST(CliMatch, QuadraticWritesTheMatchWithTwentyNodeHexes) {
    Dir dir;
    const std::string hex20 = (resources / "plate-21x24-hex20.msh").string();
    const std::string stiffener = (resources / "stiffener-29x30.msh").string();
    const std::string args = " " + hex20 + " " + stiffener + " --modify a --linear -o ";
    const auto q = run("match" + args + (dir / "q.exo") + " --quadratic");
    ASSERT_EQ(q.code, 0) << q.out;
    EXPECT_NE(q.out.find("(modify a, depth 2; written with 20-node hexes)"), std::string::npos)
        << q.out;
    const auto l = run("match" + args + (dir / "l.exo"));
    ASSERT_EQ(l.code, 0) << l.out;
    const HexMesh linear = io::read(dir / "l.exo");
    io::ReadReport rep;
    const HexMesh corners =
        io::read(dir / "q.exo", &rep, {io::Mirrored::refuse, io::Quadratic::corners});
    ASSERT_EQ(rep.quadratic_hexes.size(), 1u);
    EXPECT_EQ(rep.quadratic_hexes.begin()->second, linear.num_hexes());
    EXPECT_EQ(corners.points, linear.points);
    EXPECT_EQ(corners.hexes, linear.hexes);
    EXPECT_EQ(corners.block, linear.block);
    ASSERT_EQ(corners.surface_quads.size(), linear.surface_quads.size());
    const std::size_t mid = mid_edge_nodes(linear).points.size();
    EXPECT_NE(rep.warnings.at(0).find("; " + std::to_string(mid) + " nodes no hex uses"),
              std::string::npos)
        << rep.warnings.at(0);
}

// The curved shell sector with 20-node hexes, matched with --quadratic: where matching leaves
// an edge's corners in place, the edge keeps its curved node (the others, on the interface and
// in the layers smoothed under it, are new edges, straight); no edge gets a node it did not have.
TEST(CliMatch, QuadraticKeepsTheCurvedEdgesMatchingLeavesInPlace) {
    Dir dir;
    const fs::path hex20 = resources / "shell-mapped-a-hex20.msh";
    const auto r = run("match " + hex20.string() + " " + (resources / "shell-b.msh").string() +
                       " --modify a --linear --quadratic -o " + (dir / "q.vtu"));
    ASSERT_EQ(r.code, 0) << r.out;
    const io::ReadOptions corners{io::Mirrored::refuse, io::Quadratic::corners};
    io::ReadReport in, out;
    (void)io::read(hex20, &in, corners);
    const HexMesh m = io::read(dir / "q.vtu", &out, corners);
    std::size_t kept = 0;
    for (const Hex& h : m.hexes)
        for (const auto& [i, j] : quadratic_hex_edges)
            if (const Vec3* was = in.curved_edges.find(m.points[h[i]], m.points[h[j]])) {
                const Vec3* now = out.curved_edges.find(m.points[h[i]], m.points[h[j]]);
                ASSERT_NE(now, nullptr) << "an edge in place lost its curved node";
                EXPECT_EQ(*now, *was);
                ++kept;
            }
    std::size_t extra = 0;
    out.curved_edges.for_each([&](const Vec3& a, const Vec3& b, const Vec3& mid) {
        const Vec3* was = in.curved_edges.find(a, b);
        extra += was == nullptr || !(*was == mid);
    });
    EXPECT_EQ(extra, 0u);
    // Most of the 384 are kept (every edge is counted once per hex on it, so kept >= the edges).
    EXPECT_GT(out.curved_edges.size(), 100u);
    EXPECT_LT(out.curved_edges.size(), in.curved_edges.size()); // the interface's are new
    EXPECT_GE(kept, out.curved_edges.size());
    // The validator first: a unit cube's 20-node hex has a Jacobian of 1/8 everywhere, its
    // mirror image -1/8, and with one mid-edge node pulled past the far side, it folds.
    std::array<Vec3, 20> cube;
    const HexMesh unit = make_grid(1, 1, 1);
    for (int k = 0; k < 8; ++k)
        cube[k] = unit.points[unit.hexes[0][k]];
    for (int e = 0; e < 12; ++e)
        cube[8 + e] = 0.5 * (cube[quadratic_hex_edges[e][0]] + cube[quadratic_hex_edges[e][1]]);
    EXPECT_NEAR(least_jacobian_20(cube), 0.125, 1e-6);
    std::array<Vec3, 20> mirrored = cube;
    for (Vec3& p : mirrored)
        p.x = -p.x;
    EXPECT_NEAR(least_jacobian_20(mirrored), -0.125, 1e-6);
    std::array<Vec3, 20> folded = cube;
    folded[8] = folded[8] + Vec3{0, 1.2, 0}; // edge (0,1)'s node, across the hex
    EXPECT_LT(least_jacobian_20(folded), 0);
    // Every 20-node hex of the output is valid: its mid-edge nodes those of the file (curved
    // where they were kept, else at the middle), its Jacobian positive all through it.
    std::size_t inverted = 0, curved_hexes = 0;
    for (const Hex& h : m.hexes) {
        std::array<Vec3, 20> x;
        bool curved = false;
        for (int k = 0; k < 8; ++k)
            x[k] = m.points[h[k]];
        for (int e = 0; e < 12; ++e) {
            const Vec3 &a = x[quadratic_hex_edges[e][0]], &b = x[quadratic_hex_edges[e][1]];
            const Vec3* mid = out.curved_edges.find(a, b);
            x[8 + e] = mid ? *mid : 0.5 * (a + b);
            curved = curved || mid;
        }
        curved_hexes += curved;
        inverted += least_jacobian_20(x) <= 0;
    }
    EXPECT_EQ(inverted, 0u);
    EXPECT_GT(curved_hexes, 100u);
}

TEST(CliMatch, HelpTeaches) {
    const auto r = run("match --help");
    EXPECT_EQ(r.code, 0);
    for (const char* s : {"--modify", "--depth", "--delta", "--gamma", "--beta", "--surface-a",
                          "--block-a", "--report", "Exit codes", "Example"})
        EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

} // namespace
