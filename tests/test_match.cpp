// Mesh matching (paper Section 4, issue #4): two blocks whose interface quads do not match come
// out as one conforming all-hex mesh. Every result is checked by the validator below, written
// here from scratch rather than taken from the library: faces counted by their sorted nodes,
// corner Jacobians, trilinear volumes by Gauss quadrature, duplicate nodes by a hash grid.
#include "hexdual/io.hpp"
#include "hexdual/match.hpp"
#include "hexdual/match_report.hpp"
#include "hexdual/quality.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <unordered_map>

using namespace hexdual;
namespace fs = std::filesystem;

namespace {

const fs::path resources = HEXDUAL_RESOURCES;

// ---- the independent validator --------------------------------------------------------------

constexpr int face_corners[6][4] = {{0, 4, 7, 3}, {1, 2, 6, 5}, {0, 1, 5, 4},
                                    {3, 7, 6, 2}, {0, 3, 2, 1}, {4, 5, 6, 7}};

std::array<Vec3, 8> corners_of(const HexMesh& m, Index h) {
    std::array<Vec3, 8> c;
    for (int k = 0; k < 8; ++k)
        c[k] = m.points[m.hexes[h][k]];
    return c;
}

// Jacobian determinant of the trilinear map at parametric (u, v, w) in [0,1]^3.
double jacobian(const std::array<Vec3, 8>& x, double u, double v, double w) {
    Vec3 du{}, dv{}, dw{};
    const double su[8] = {-1, 1, 1, -1, -1, 1, 1, -1}, sv[8] = {-1, -1, 1, 1, -1, -1, 1, 1},
                 sw[8] = {-1, -1, -1, -1, 1, 1, 1, 1};
    for (int k = 0; k < 8; ++k) {
        const double fu = su[k] > 0 ? u : 1 - u, fv = sv[k] > 0 ? v : 1 - v,
                     fw = sw[k] > 0 ? w : 1 - w;
        du = du + (su[k] * fv * fw) * x[k];
        dv = dv + (sv[k] * fu * fw) * x[k];
        dw = dw + (sw[k] * fu * fv) * x[k];
    }
    return determinant(du, dv, dw);
}

double volume(const HexMesh& m) {
    const double g[2] = {0.5 - 0.5 / std::sqrt(3.0), 0.5 + 0.5 / std::sqrt(3.0)};
    double sum = 0;
    for (Index h = 0; h < m.num_hexes(); ++h) {
        const auto x = corners_of(m, h);
        for (double u : g)
            for (double v : g)
                for (double w : g)
                    sum += 0.125 * jacobian(x, u, v, w);
    }
    return sum;
}

struct Validation {
    Index overfull_faces = 0, inverted = 0, duplicate_nodes = 0, unused_nodes = 0;
    Index boundary_quads_on_plane = 0; // boundary quads lying in the interface plane
};

// The interface: which points lie on it, and which quad centres lie strictly inside its
// boundary. A boundary quad with its nodes on it and its centre inside would be a leftover of the
// interface.
struct InterfaceShape {
    std::function<bool(Vec3)> on, inside;
};

// The surface z = plane_z + bend(x) over [0, x1] x [0, y1].
using Bend = double (*)(double);
double flat(double) {
    return 0;
}

InterfaceShape graph_of(double plane_z, double x1, double y1, Bend bend) {
    return {[=](Vec3 p) { return std::abs(p.z - plane_z - bend(p.x)) < 1e-9; },
            [=](Vec3 c) { return c.x > 1e-9 && c.x < x1 - 1e-9 && c.y > 1e-9 && c.y < y1 - 1e-9; }};
}

Validation validate_conforming(const HexMesh& m, const InterfaceShape& interface) {
    Validation r;
    std::map<std::array<Index, 4>, int> faces;
    for (Index h = 0; h < m.num_hexes(); ++h)
        for (const auto& f : face_corners) {
            std::array<Index, 4> q{m.hexes[h][f[0]], m.hexes[h][f[1]], m.hexes[h][f[2]],
                                   m.hexes[h][f[3]]};
            std::sort(q.begin(), q.end());
            ++faces[q];
        }
    for (const auto& [q, n] : faces) {
        if (n > 2)
            ++r.overfull_faces;
        if (n != 1)
            continue;
        bool on_plane = true;
        Vec3 c{};
        for (Index v : q) {
            on_plane = on_plane && interface.on(m.points[v]);
            c = c + 0.25 * m.points[v];
        }
        if (on_plane && interface.inside(c))
            ++r.boundary_quads_on_plane;
    }
    const double t[2] = {0.0, 1.0};
    for (Index h = 0; h < m.num_hexes(); ++h) {
        const auto x = corners_of(m, h);
        bool ok = true;
        for (double u : t)
            for (double v : t)
                for (double w : t)
                    ok = ok && jacobian(x, u, v, w) > 0;
        r.inverted += !ok;
    }
    std::vector<char> used(m.num_points(), 0);
    for (const Hex& h : m.hexes)
        for (Index v : h)
            used[v] = 1;
    for (char u : used)
        r.unused_nodes += !u;
    std::map<std::array<long long, 3>, std::vector<Index>> grid;
    const double cell = 1e-6;
    for (Index v = 0; v < m.num_points(); ++v) {
        const Vec3 p = m.points[v];
        grid[{std::llround(p.x / cell), std::llround(p.y / cell), std::llround(p.z / cell)}]
            .push_back(v);
    }
    for (const auto& [k, vs] : grid)
        r.duplicate_nodes += static_cast<Index>(vs.size()) - 1;
    return r;
}

void expect_conforming(const HexMesh& m, const InterfaceShape& interface) {
    const Validation v = validate_conforming(m, interface);
    EXPECT_EQ(v.overfull_faces, 0);
    EXPECT_EQ(v.inverted, 0);
    EXPECT_EQ(v.duplicate_nodes, 0);
    EXPECT_EQ(v.unused_nodes, 0);
    EXPECT_EQ(v.boundary_quads_on_plane, 0);
}

void expect_conforming(const HexMesh& m, double plane_z, double x1, double y1, Bend bend = flat) {
    expect_conforming(m, graph_of(plane_z, x1, y1, bend));
}

// The hexes of `side` in the output, as the sorted list of their corner positions: equal to
// the input's exactly when that side came through untouched.
std::vector<std::array<double, 24>> hex_positions(const HexMesh& m, const std::vector<char>* origin,
                                                  char side) {
    std::vector<std::array<double, 24>> out;
    for (Index h = 0; h < m.num_hexes(); ++h) {
        if (origin && (*origin)[h] != side)
            continue;
        std::array<double, 24> p;
        for (int k = 0; k < 8; ++k) {
            const Vec3 x = m.points[m.hexes[h][k]];
            p[3 * k] = x.x;
            p[3 * k + 1] = x.y;
            p[3 * k + 2] = x.z;
        }
        out.push_back(p);
    }
    std::sort(out.begin(), out.end());
    return out;
}

int sheet_operations(const MatchReport& r) {
    return r.operations.at("dice") + r.operations.at("pillow") + r.operations.at("extract") +
           r.operations.at("column_collapse") + r.operations.at("inflate");
}

// A block of nx x ny x nz hexes over [0,lx] x [0,ly] x [z0, z0 + nz*dz], surfaces tagged 1..6
// (x-, x+, y-, y+, z-, z+), all hexes in block `blk`.
HexMesh block(Index nx, Index ny, Index nz, double lx, double ly, double dz, double z0,
              std::int32_t blk) {
    HexMesh m = make_grid(nx, ny, nz, {lx / nx, ly / ny, dz}, {0, 0, z0});
    for (auto& b : m.block)
        b = blk;
    return m;
}

MatchOptions modify(Modify which) {
    MatchOptions o;
    o.modify = which;
    return o;
}

// Exactly one attempt, as asked: no retry with one side only, none deeper, none looser.
MatchOptions one_attempt(MatchOptions o) {
    o.one_side_on_failure = false;
    o.max_depth = o.depth;
    o.relax_gamma_on_failure = false;
    o.stop_fruitless_dice_on_failure = false;
    return o;
}

// ---- the paper's Section 5.1 ---------------------------------------------------------------

// What a match of a paved block (A) against a mapped one (B, n x n quads on its face) must be: A
// has taken B's quads, B comes through exactly as it was, the mesh is conforming, the volume kept.
void expect_paved_took_the_mapped_face(const MatchResult& r, const HexMesh& paved,
                                       const HexMesh& mapped, Index n) {
    EXPECT_EQ(r.report.quads_after, n * n);
    EXPECT_EQ(r.report.after.elements_b, mapped.num_hexes());
    EXPECT_EQ(hex_positions(r.mesh, &r.origin, 'B'), hex_positions(mapped, nullptr, 'B'));
    expect_conforming(r.mesh, 4.0, 10, 10);
    EXPECT_NEAR(volume(r.mesh), volume(paved) + volume(mapped), 1e-9 * volume(r.mesh));
}

// B, swept through 8 layers from a paved face, took A's paved face (`chords` chords, `quads`
// quads) through all of them; A is as it was. The result is conforming, keeps the volume and
// the paper's Table 1 minimum.
void expect_b_took_the_paved_face(const MatchResult& r, const HexMesh& a, const HexMesh& b,
                                  Index chords, Index quads) {
    const MatchReport& rep = r.report;
    EXPECT_EQ(rep.chords_b + rep.inserted_b - rep.extracted_b, chords);
    EXPECT_EQ(rep.quads_after, quads);
    EXPECT_EQ(rep.after.elements_b, quads * 8);
    EXPECT_EQ(hex_positions(r.mesh, &r.origin, 'A'), hex_positions(a, nullptr, 'A'));
    EXPECT_GE(rep.after.min_scaled_jacobian, 0.5335); // the paper's Table 1
    expect_conforming(r.mesh, 4.0, 10, 10);
    EXPECT_NEAR(volume(r.mesh), volume(a) + volume(b), 1e-9 * volume(r.mesh));
}

// The paved sweep (A) against the mapped 15 x 15 block (B), only A changing. Paving left A with
// chords that cut the square's corners and cross each other in ways B's never do. With the
// changes allowed through A's eight layers (depth 6) and the pairing relaxed to gamma = 1.0
// (about 1.7 mean edges), A gives up or takes chords until its interface is B's 15 x 15 quads.
// Two steps are needed for it: chords paired one to one whose crossings differ are given up and
// taken again (without that every chord pairs, but A has a quad more than B and the identity
// walk fails), and the snap's displacement is carried down the layers before smoothing (without
// that the minimum scaled Jacobian stays at 0.32). The paper's result for its version of this
// model is 0.5335 (Table 1).
TEST(Match, PavedAgainstMappedSection51) {
    const HexMesh paved = io::read(resources / "paved-a.msh");
    const HexMesh mapped = io::read(resources / "mapped-b.msh");
    MatchOptions o = modify(Modify::a);
    o.depth = 6;
    o.gamma = 1.0;
    const MatchResult r = match_interface(paved, mapped, o);
    const MatchReport& rep = r.report;
    ASSERT_TRUE(rep.conforming);
    EXPECT_EQ(rep.chords_a, 32);
    EXPECT_EQ(rep.chords_b, 30);
    EXPECT_EQ(rep.chords_a + rep.inserted_a - rep.extracted_a, 30); // A ends with B's chords
    EXPECT_EQ(rep.inserted_b + rep.extracted_b, 0);
    EXPECT_GE(rep.after.min_scaled_jacobian, 0.5335);
    expect_paved_took_the_mapped_face(r, paved, mapped, 15);
}

// The same pair with every option at its default. With both sides free, B (the coarser) dices one
// sheet again and again and the run stops making progress; with only A (paved) changing, a
// few of A's chords cannot be extracted within two layers, nor within four (their local
// extractions would leave a hex with two faces on one flat side); at depth 8 the changes reach
// through A, whose sheets are then extracted whole (the paper's Figure 16), and A takes B's
// 15 x 15 structure. Each attempt starts again from the inputs, and the report lists them all.
TEST(Match, PavedAgainstMappedWithTheDefaultsMatchesAfterTryingLessDeeplyFirst) {
    const HexMesh paved = io::read(resources / "paved-a.msh");
    const HexMesh mapped = io::read(resources / "mapped-b.msh");
    const MatchResult r = match_interface(paved, mapped);
    const MatchReport& rep = r.report;
    ASSERT_TRUE(rep.conforming);
    ASSERT_EQ(rep.attempts.size(), 4u);
    const std::vector<std::pair<Modify, int>> tried{
        {Modify::both, 2}, {Modify::a, 2}, {Modify::a, 4}, {Modify::a, 8}};
    for (std::size_t k = 0; k < tried.size(); ++k) {
        EXPECT_EQ(rep.attempts[k].modify, tried[k].first) << k;
        EXPECT_EQ(rep.attempts[k].depth, tried[k].second) << k;
        EXPECT_EQ(rep.attempts[k].matched, k + 1 == tried.size()) << k;
        EXPECT_EQ(rep.attempts[k].unpaired > 0, k + 1 < tried.size()) << k;
    }
    EXPECT_TRUE(rep.attempts.back().whole); // A's 8 layers are all in its region at depth 8
    EXPECT_EQ(rep.modify, Modify::a);
    EXPECT_EQ(rep.depth, 8);
    EXPECT_GE(rep.after.min_scaled_jacobian, 0.5335);
    // Changed through, A's columns are carried down with the snap as it is: A's hexes end as
    // good as B's (0.999; 0.955 when the snap was carried down harmonically).
    EXPECT_GE(rep.after.min_a, 0.99);
    // Only the attempt that matched is in the result: B as it was, A with its structure.
    EXPECT_EQ(static_cast<Index>(r.operations.size()), rep.attempts.back().operations);
    expect_paved_took_the_mapped_face(r, paved, mapped, 15);
}

// The coarse paved face (resources/paved-coarse-a.geo) against the 10 x 10 mapped one, only A
// changing, at depth 2: one chord of A, from the bottom side (y = 0) to the left one (x = 0),
// is left. Its sheet leaves the region, and the column collapse into a layer sheet with the
// extraction after it (Figure 17) would leave a hex with two faces on the side y = 10, flat
// against it: the refusal says so, where, and what to change, not only "an inverted hex".
TEST(Match, ALocalExtractionThatFlattensAHexAgainstASideSaysWhere) {
    const HexMesh paved = io::read(resources / "paved-coarse-a.msh");
    const HexMesh mapped = io::read(resources / "mapped-10-b.msh");
    try {
        match_interface(paved, mapped, one_attempt(modify(Modify::a)));
        ADD_FAILURE() << "matched at depth 2";
    } catch (const MatchError& e) {
        const auto& un = e.report().unmatched;
        ASSERT_EQ(un.size(), 1u);
        EXPECT_EQ(un[0].side, 'A');
        EXPECT_NEAR(un[0].polyline.front().y, 0, 1e-9);
        EXPECT_NEAR(un[0].polyline.back().x, 0, 1e-9);
        const std::string& why = un[0].reason;
        EXPECT_NE(why.find("with 2 faces on surface 5 'side_y10', which no node move can shape"),
                  std::string::npos)
            << why;
        EXPECT_NE(why.find("--depth"), std::string::npos) << why;
        // The hex named lies against that side: its centre within one element (1.0) of y = 10.
        const auto at = why.find("a hex at (");
        ASSERT_NE(at, std::string::npos) << why;
        double x = 0, y = 0, z = 0;
        ASSERT_EQ(std::sscanf(why.c_str() + at, "a hex at (%lf, %lf, %lf)", &x, &y, &z), 3) << why;
        EXPECT_GT(y, 9.0);
        EXPECT_LE(y, 10.0);
        EXPECT_GE(x, 0.0);
        EXPECT_LE(x, 10.0);
    }
}

// The paved face of Section 5.1 (resources/paved-a.geo) against the 10 x 10 mapped one, only A
// changing, at depth 2: one of the chords left could not be made local, because the column
// collapse would make a doublet. The operator names the two hexes by their ids in the region
// matching cut out, which the user cannot look up; the reason also says where the first lies,
// inside A's block. (The fine paved face used here before now matches at depth 2: its chords
// along a side go through a layer sheet along that side.)
TEST(Match, ARefusalNamingRegionHexesSaysWhereTheyLie) {
    const HexMesh paved = io::read(resources / "paved-a.msh");
    const HexMesh mapped = io::read(resources / "mapped-10-b.msh");
    try {
        match_interface(paved, mapped, one_attempt(modify(Modify::a)));
        ADD_FAILURE() << "matched at depth 2";
    } catch (const MatchError& e) {
        int doublets = 0;
        for (const UnmatchedChord& u : e.report().unmatched) {
            if (u.reason.find("share two faces (a doublet") == std::string::npos)
                continue;
            ++doublets;
            EXPECT_NE(u.reason.find("these ids are of the region matching cut out, not of the "
                                    "input"),
                      std::string::npos)
                << u.reason;
            const auto at = u.reason.find(" lies at (");
            ASSERT_NE(at, std::string::npos) << u.reason;
            double x = -1, y = -1, z = -1;
            ASSERT_EQ(std::sscanf(u.reason.c_str() + at, " lies at (%lf, %lf, %lf)", &x, &y, &z), 3)
                << u.reason;
            for (const double c : {x, y})
                EXPECT_TRUE(c > 0 && c < 10) << u.reason;
            EXPECT_TRUE(z > 0 && z < 4) << u.reason; // A spans z in [0, 4]
        }
        EXPECT_EQ(doublets, 1);
    }
}

// The fine paved face (resources/paved-fine-a.geo, 36 chords, 8 layers 0.5 thick) against the
// 10 x 10 mapped one, only A changing, one attempt at depth 2. Several of A's chords run along a
// side of the block in its boundary row; with the plain layer sheet below the changed layers,
// the column collapse and extraction of Figure 17 leave a hex of their sheet, under the layer
// sheet, with two faces on that side. A layer sheet pillowed under the first layer and along
// the sides such a chord runs along (not those it ends on) keeps the sheet's hexes off the side:
// the pair matches within the region, A's layers below it are as they were, and B is unchanged.
// (Every chord of A goes through a layer sheet of its own, thin ones: the minimum is poor, and
// with the retries free a deeper attempt does better; see AMatchWithAPoorHexDoesNotEndTheRetries.)
TEST(Match, AChordAlongASideGoesLocallyThroughALayerSheetAlongThatSide) {
    const HexMesh paved = io::read(resources / "paved-fine-a.msh");
    const HexMesh mapped = io::read(resources / "mapped-10-b.msh");
    const MatchResult r = match_interface(paved, mapped, one_attempt(modify(Modify::a)));
    ASSERT_TRUE(r.report.conforming);
    ASSERT_EQ(r.report.attempts.size(), 1u);
    EXPECT_FALSE(r.report.attempts[0].whole);
    EXPECT_EQ(r.report.depth, 2);
    EXPECT_EQ(r.report.chords_a, 36);
    int along = 0;
    for (const MatchOperation& op : r.operations)
        along += op.kind == "pillow" && op.detail.find("layer sheet under the first layer and "
                                                       "along ") != std::string::npos;
    EXPECT_GE(along, 1);
    EXPECT_GT(r.report.after.min_scaled_jacobian, 0);
    expect_paved_took_the_mapped_face(r, paved, mapped, 10);
    // The region is the first depth + 3 = 5 layers (z >= 1.5): every hex of A below it is kept.
    std::vector<std::array<double, 24>> below;
    for (const auto& p : hex_positions(paved, nullptr, 'A')) {
        bool low = true;
        for (int k = 0; k < 8; ++k)
            low = low && p[3 * k + 2] <= 1.5 + 1e-9;
        if (low)
            below.push_back(p);
    }
    ASSERT_EQ(below.size(), 3u * paved.num_hexes() / 8);
    const auto out = hex_positions(r.mesh, &r.origin, 'A');
    for (const auto& p : below)
        EXPECT_TRUE(std::binary_search(out.begin(), out.end(), p));
}

// A paved face of element size 0.85 (resources/paved-mid-a.geo) against the 10 x 10 mapped one:
// one of A's unpaired chords runs along the boundary row, and extracting its sheet would flatten
// a hex against the side. The chord next to it in its family goes instead (its sheet can), and
// the first takes its place in the alignment; the pair matches (on the last attempt, with twice
// the gamma), where the chord used to be left unpaired at every attempt.
TEST(Match, AChordThatCannotGoGivesWayToItsNeighbour) {
    const HexMesh paved = io::read(resources / "paved-mid-a.msh");
    const HexMesh mapped = io::read(resources / "mapped-10-b.msh");
    const MatchResult r = match_interface(paved, mapped);
    ASSERT_TRUE(r.report.conforming);
    int instead = 0;
    for (const MatchOperation& op : r.operations)
        instead += op.kind == "extract" &&
                   op.detail.find("next to a chord that could not go") != std::string::npos;
    EXPECT_GT(instead, 0);
    EXPECT_GE(r.report.after.min_scaled_jacobian, 0.5335);
    expect_paved_took_the_mapped_face(r, paved, mapped, 10);
}

// The 0.85 paved face (resources/paved-mid-a.geo) against the 15 x 15 mapped one, changed
// through (depth 8), only A changing: when everything else is paired, two of A's chords are left,
// each L-shaped (one runs down from the top and turns to the left side, the other up from the
// bottom and along the top row), and neither sheet can be extracted: either would leave an
// inverted hex. They cross; collapsing the column under their crossing (Section 4: a sheet is
// "redirected before the extraction using a column collapse") joins the halves the other way,
// into a straight chord that pairs and one that can be extracted. Without it the attempt ends
// with the two chords unpaired.
TEST(Match, ASheetThatCannotBeExtractedIsRedirectedWhereItsChordCrossesAnother) {
    const HexMesh paved = io::read(resources / "paved-mid-a.msh");
    const HexMesh mapped = io::read(resources / "mapped-b.msh");
    MatchOptions o = one_attempt(modify(Modify::a));
    o.depth = 8;
    const MatchResult r = match_interface(paved, mapped, o);
    ASSERT_TRUE(r.report.conforming);
    std::size_t redirected = r.operations.size();
    for (std::size_t k = 0; k < r.operations.size() && redirected == r.operations.size(); ++k)
        if (r.operations[k].kind == "column_collapse" &&
            r.operations[k].detail.find("redirecting its sheet") != std::string::npos)
            redirected = k;
    ASSERT_LT(redirected, r.operations.size());
    // The collapse removes the column's hexes, and the chord it leaves unpaired goes next.
    EXPECT_EQ(r.operations[redirected].side, 'A');
    EXPECT_LT(r.operations[redirected].hexes_after, r.operations[redirected].hexes_before);
    ASSERT_LT(redirected + 1, r.operations.size());
    EXPECT_EQ(r.operations[redirected + 1].kind, "extract");
    EXPECT_EQ(r.operations[redirected + 1].hexes_before, r.operations[redirected].hexes_after);
    EXPECT_EQ(r.report.operations.at("column_collapse"), 1);
    EXPECT_GE(r.report.after.min_scaled_jacobian, 0.5335);
    expect_paved_took_the_mapped_face(r, paved, mapped, 15);
}

// The 0.85 paved face against a 12 x 12 mapped one (resources/mapped-12-b.geo), changed through,
// only A changing, with twice the derived gamma: a winding chord of A is diced for B's straight
// chords beside it, but its copies wind too and pair with nothing, and the same chord and its
// copies are diced again and again until the run stops with chords unpaired. Without repeating
// such a fruitless dice (MatchOptions::repeat_fruitless_dice = false) the other operations
// match the pair. The retries make this last attempt (MatchOptions::stop_fruitless_dice_on_
// failure), so with the defaults the pair matches on the 6th.
TEST(Match, AFruitlessDiceIsNotRepeatedWhenAsked) {
    const HexMesh paved = io::read(resources / "paved-mid-a.msh");
    const HexMesh mapped = io::read(resources / "mapped-12-b.msh");
    MatchOptions o = one_attempt(modify(Modify::a));
    o.depth = 8;
    o.gamma = 2 * interface_chords(paved, mapped).gamma;
    try {
        match_interface(paved, mapped, o);
        ADD_FAILURE() << "matched with fruitless dices repeated";
    } catch (const MatchError& e) {
        EXPECT_GT(e.report().fruitless_dice, 1);
        EXPECT_FALSE(e.report().unmatched.empty());
    }
    o.repeat_fruitless_dice = false;
    const MatchResult r = match_interface(paved, mapped, o);
    ASSERT_TRUE(r.report.conforming);
    EXPECT_EQ(r.report.fruitless_dice, 1); // the first one is not known to be fruitless before
    EXPECT_GE(r.report.after.min_scaled_jacobian, 0.5335);
    expect_paved_took_the_mapped_face(r, paved, mapped, 12);
}

// The finest paved face (resources/paved-finest-a.geo, 1,838 quads, 80 chords) against a 30 x 30
// mapped one (60 chords), only A changing, changed through (depth 8), without repeating fruitless
// dices. Where a chord of A cannot go (its extraction would leave a hex inverted), the chord next
// to it goes instead (AChordThatCannotGoGivesWayToItsNeighbour); when that neighbour is a copy of
// the dice of the round before, the dice is fruitless too, though its copies paired for a round.
// Before that was counted, this attempt ended with 26 chords left (and the one before it, four
// times as loose, with 19, after a dice and such an extraction had followed each other 29 times);
// with the defaults the pair is now matched on this, its 9th attempt.
TEST(Match, ADiceWhoseCopyIsTakenOutAgainNextIsFruitless) {
    const HexMesh paved = io::read(resources / "paved-finest-a.msh");
    const HexMesh mapped = io::read(resources / "mapped-30-b.msh");
    MatchOptions o = one_attempt(modify(Modify::a));
    o.depth = 8;
    o.repeat_fruitless_dice = false;
    const MatchResult r = match_interface(paved, mapped, o);
    ASSERT_TRUE(r.report.conforming);
    EXPECT_EQ(r.report.chords_a, 80);
    EXPECT_EQ(r.report.chords_b, 60);
    // A dice, and its copy taken out again next: at least once, and not again and again.
    int taken_back = 0;
    for (std::size_t k = 0; k + 1 < r.operations.size(); ++k)
        taken_back += r.operations[k].kind == "dice" && r.operations[k + 1].kind == "extract" &&
                      r.operations[k + 1].detail.find("next to a chord that could not go") !=
                          std::string::npos;
    EXPECT_GE(taken_back, 1);
    EXPECT_LE(taken_back, 3);
    EXPECT_GE(r.report.fruitless_dice, 1);
    EXPECT_GE(r.report.after.min_scaled_jacobian, 0.5335);
    expect_paved_took_the_mapped_face(r, paved, mapped, 30);
}

// The operations of one attempt on the paved pair at the default depth, only A changing, with
// gamma = 1 (it ends unmatched: one chord of A cannot be extracted locally).
std::vector<MatchOperation> paved_at_depth_2_operations() {
    const HexMesh paved = io::read(resources / "paved-a.msh");
    const HexMesh mapped = io::read(resources / "mapped-b.msh");
    MatchOptions o = one_attempt(modify(Modify::a));
    o.gamma = 1.0;
    try {
        return match_interface(paved, mapped, o).operations;
    } catch (const MatchError& e) {
        return e.operations();
    }
}

// A finer paved face (resources/paved-fine-a.geo, 36 chords) against a 10 x 10 mapped one, the
// changes kept within 4 layers (max_depth 4): with only A changing, the attempt at depth 4
// matches, but with a hex of scaled Jacobian about 0.01, below MatchOptions::acceptable_quality
// (0.3). That does not end the retries: the looser pairings are tried at depth 4 too (they match,
// as poorly), and the best match is returned. With the depth free, the attempts within 2
// and 4 layers stop at once instead (A would give up more chords there than the region has
// layers, as on a mapped face; the next attempt goes deeper): at depth 8 A is changed through
// and matched with a minimum of at least 0.9.
TEST(Match, AMatchWithAPoorHexDoesNotEndTheRetries) {
    const HexMesh paved = io::read(resources / "paved-fine-a.msh");
    const HexMesh mapped = io::read(resources / "mapped-10-b.msh");
    MatchOptions o;
    o.max_depth = 4;
    const MatchResult r = match_interface(paved, mapped, o);
    const MatchReport& rep = r.report;
    ASSERT_TRUE(rep.conforming);
    ASSERT_EQ(rep.attempts.size(), 6u);
    EXPECT_FALSE(rep.attempts[1].matched);
    ASSERT_TRUE(rep.attempts[2].matched);
    EXPECT_EQ(rep.attempts[2].depth, 4);
    EXPECT_LT(rep.attempts[2].min_scaled_jacobian, 0.3);
    // The result is the best of the attempts that matched, all poor.
    std::size_t best = 2;
    for (std::size_t k = 3; k < rep.attempts.size(); ++k) {
        EXPECT_EQ(rep.attempts[k].depth, 4) << "attempt " << k;
        EXPECT_GT(rep.attempts[k].gamma, 0) << "attempt " << k; // looser
        EXPECT_LT(rep.attempts[k].min_scaled_jacobian, 0.3) << "attempt " << k;
        if (rep.attempts[k].matched &&
            rep.attempts[k].min_scaled_jacobian > rep.attempts[best].min_scaled_jacobian)
            best = k;
    }
    EXPECT_EQ(rep.attempt_reported, best);
    EXPECT_EQ(rep.after.min_scaled_jacobian, rep.attempts[best].min_scaled_jacobian);
    expect_paved_took_the_mapped_face(r, paved, mapped, 10);

    const MatchResult free = match_interface(paved, mapped);
    const auto& tries = free.report.attempts;
    ASSERT_TRUE(free.report.conforming);
    ASSERT_EQ(tries.size(), 4u);
    for (std::size_t k : {1u, 2u}) {
        EXPECT_FALSE(tries[k].matched) << "attempt " << k;
        EXPECT_EQ(tries[k].operations, 0) << "attempt " << k;
    }
    EXPECT_TRUE(tries[3].whole);
    EXPECT_EQ(free.report.depth, 8);
    EXPECT_GE(free.report.after.min_scaled_jacobian, 0.9);
    expect_paved_took_the_mapped_face(free, paved, mapped, 10);
}

// A coarser paved face (resources/paved-coarse-a.geo, 119 quads) against the 15 x 15 mapped
// one, only A changing, changed through (depth 8): with the derived gamma 59 chords are left
// unpaired; twice that gamma matches. A takes B's 15 x 15 x 8 structure, and smoothed it stopped
// at 0.705, below the input's own 0.725, four hexes at one node tied there; smoothed again
// after Laplacian sweeps (a looser pairing's match must keep the input's minimum, so it is
// poor), it ends at 0.99. That keeps the input's minimum, and ends the retries.
TEST(Match, ALooserPairingsMatchThatKeepsTheInputsMinimumEndsTheRetries) {
    const HexMesh paved = io::read(resources / "paved-coarse-a.msh");
    const HexMesh mapped = io::read(resources / "mapped-b.msh");
    MatchOptions o = modify(Modify::a);
    o.depth = 8;
    const double derived = interface_chords(paved, mapped, o).gamma;
    const MatchResult r = match_interface(paved, mapped, o);
    const MatchReport& rep = r.report;
    ASSERT_TRUE(rep.conforming);
    ASSERT_EQ(rep.attempts.size(), 2u);
    EXPECT_FALSE(rep.attempts[0].matched);
    EXPECT_EQ(rep.attempts[0].gamma, 0); // derived
    ASSERT_TRUE(rep.attempts[1].matched);
    EXPECT_NEAR(rep.attempts[1].gamma, 2 * derived, 1e-12);
    EXPECT_EQ(rep.attempt_reported, 1u);
    EXPECT_GE(rep.after.min_scaled_jacobian, rep.before.min_scaled_jacobian);
    EXPECT_GE(rep.after.min_scaled_jacobian, 0.99);
    expect_paved_took_the_mapped_face(r, paved, mapped, 15);
}

// The 0.85 paved face against the 12 x 12 mapped one, only A changing, changed through (depth
// 8), without smoothing (so that the looser pairings' matches stay below the input's minimum,
// 0.72): with the derived gamma and with twice it chords are left unpaired; three and four
// times it match, below the input's minimum, which a looser pairing's match must keep, so each
// goes on to the next: then to the attempts without repeated fruitless dices, at four times the
// gamma and at the derived one. The best match is the result.
TEST(Match, LooserPairingsGoUpToFourTimesTheDerivedGamma) {
    const HexMesh paved = io::read(resources / "paved-mid-a.msh");
    const HexMesh mapped = io::read(resources / "mapped-12-b.msh");
    MatchOptions o = modify(Modify::a);
    o.depth = 8;
    o.smooth = false;
    const double derived = interface_chords(paved, mapped, o).gamma;
    const MatchResult r = match_interface(paved, mapped, o);
    const MatchReport& rep = r.report;
    ASSERT_TRUE(rep.conforming);
    ASSERT_EQ(rep.attempts.size(), 6u);
    EXPECT_EQ(rep.attempts[0].gamma, 0);
    for (std::size_t k = 0; k < 6; ++k) {
        EXPECT_EQ(rep.attempts[k].depth, 8) << k;
        EXPECT_TRUE(rep.attempts[k].whole) << k;
        EXPECT_EQ(rep.attempts[k].repeat_fruitless_dice, k < 4) << k;
    }
    for (std::size_t k = 1; k < 4; ++k)
        EXPECT_NEAR(rep.attempts[k].gamma, static_cast<double>(k + 1) * derived, 1e-12) << k;
    EXPECT_EQ(rep.attempts[4].gamma, rep.attempts[3].gamma);
    EXPECT_EQ(rep.attempts[5].gamma, 0);
    EXPECT_FALSE(rep.attempts[0].matched);
    EXPECT_FALSE(rep.attempts[1].matched);
    std::size_t best = 0;
    for (std::size_t k = 2; k < 4; ++k) {
        ASSERT_TRUE(rep.attempts[k].matched) << k;
        EXPECT_LT(rep.attempts[k].min_scaled_jacobian, rep.before.min_scaled_jacobian) << k;
    }
    for (std::size_t k = 0; k < 6; ++k)
        if (rep.attempts[k].matched &&
            (!rep.attempts[best].matched ||
             rep.attempts[k].min_scaled_jacobian > rep.attempts[best].min_scaled_jacobian))
            best = k;
    EXPECT_EQ(rep.attempt_reported, best);
    EXPECT_EQ(rep.gamma, rep.attempts[best].gamma == 0 ? derived : rep.attempts[best].gamma);
    EXPECT_EQ(rep.after.min_scaled_jacobian, rep.attempts[best].min_scaled_jacobian);
    expect_paved_took_the_mapped_face(r, paved, mapped, 12);
}

// The 0.85 paved face against the 20 x 20 mapped one, as the next two tests match it: one
// attempt, only A changing, changed through, gamma 1.5.
MatchOptions mid_against_20() {
    MatchOptions o = one_attempt(modify(Modify::a));
    o.depth = 8;
    o.gamma = 1.5;
    return o;
}

// The 0.85 paved face against a 20 x 20 mapped one (resources/mapped-20-b.geo), only A
// changing, changed through, with gamma 1.5 (four times the derived). A's last unpaired chord
// comes up from the bottom side and turns along the top side to end on the left one; where it
// runs along the top, a node beside it has only one quad off the chord. The chord's sheet
// cannot go as it is: that quad, three of its corners taken onto the top side, would be flat.
// Collapsing the quad's column (the node with its opposite corner) leaves the next node beside
// the chord so, and collapsing that one's lets the sheet go; then the interface matches.
TEST(Match, AChordAlongASideGoesOnceTheLoneQuadsBesideItAreCollapsed) {
    const HexMesh paved = io::read(resources / "paved-mid-a.msh");
    const HexMesh mapped = io::read(resources / "mapped-20-b.msh");
    const MatchResult r = match_interface(paved, mapped, mid_against_20());
    ASSERT_TRUE(r.report.conforming);
    const std::vector<MatchOperation>& ops = r.operations;
    std::size_t k = 0;
    while (k < ops.size() && ops[k].detail.rfind("beside a chord", 0) != 0)
        ++k;
    ASSERT_LT(k + 2, ops.size()) << "no column collapse beside a chord that could not go";
    for (std::size_t j = k; j < k + 2; ++j) {
        EXPECT_EQ(ops[j].kind, "column_collapse") << j;
        EXPECT_EQ(ops[j].detail.rfind("beside a chord", 0), 0u) << j;
        EXPECT_EQ(ops[j].hexes_before - ops[j].hexes_after, 8) << j; // a column of A's 8 layers
    }
    EXPECT_EQ(ops[k + 2].kind, "extract");
    EXPECT_EQ(ops[k + 2].detail, "the chord that could not be extracted");
    EXPECT_EQ(r.report.operations.at("column_collapse"), 2);
    expect_paved_took_the_mapped_face(r, paved, mapped, 20);
}

// The same match (the 0.85 paved face against the 20 x 20 mapped one, gamma 1.5, A changed
// through): A's interface nodes are snapped by up to two and a half edges onto B's, across thin
// sheets left by the dices. Carried down by edges, the snap folds one of them, so it is undone;
// the guarded passes alone then leave the top layer sheared, at 0.26. Below acceptable_quality
// (0.3), the region is smoothed again from the carried positions, and ends above the paper's
// 0.5335 for a paved face against a mapped one (Table 1).
TEST(Match, ASnapBySeveralEdgesIsSmoothedFromItsCarryWhenThatEndsBetter) {
    const HexMesh paved = io::read(resources / "paved-mid-a.msh");
    const HexMesh mapped = io::read(resources / "mapped-20-b.msh");
    MatchOptions o = mid_against_20();
    const MatchResult r = match_interface(paved, mapped, o);
    ASSERT_TRUE(r.report.conforming);
    EXPECT_GE(r.report.after.min_scaled_jacobian, 0.5335);
    expect_paved_took_the_mapped_face(r, paved, mapped, 20);
    // Without smoothing, the snap leaves a hex near folded.
    o.smooth = false;
    EXPECT_LT(match_interface(paved, mapped, o).report.after.min_scaled_jacobian, 0.1);
}

// The 0.85 paved face against a 25 x 25 mapped one (resources/mapped-25-b.geo), only A changing,
// changed through, four times the derived gamma, no fruitless dice repeated. Every chord comes
// to be paired, but one of A's, along the top side, crosses three of its own family: paved
// chords that turn a corner to end on the top side, where their partners end on the left one.
// Given up and taken again from its partner, it crosses them again; so the next time one of
// those is given up in its place, and then the next. (When the most mismatched chord was given
// up every time, the run went round for 80 operations and ended with that chord unmatched.)
TEST(Match, ChordsCrossingDifferentlyAreGivenUpInTurn) {
    const HexMesh paved = io::read(resources / "paved-mid-a.msh");
    const HexMesh mapped = io::read(resources / "mapped-25-b.msh");
    MatchOptions o = one_attempt(modify(Modify::a));
    o.depth = 8;
    o.gamma = 4 * interface_chords(paved, mapped, o).gamma;
    o.repeat_fruitless_dice = false;
    const MatchResult r = match_interface(paved, mapped, o);
    ASSERT_TRUE(r.report.conforming);
    EXPECT_GT(r.report.crossing_give_ups, 1);
    EXPECT_GE(r.report.crossing_give_ups_in_turn, 1);
    EXPECT_GE(r.report.after.min_scaled_jacobian, 0.5335); // the paper's Table 1
    expect_paved_took_the_mapped_face(r, paved, mapped, 25);
}

// Two paved faces (resources/paved-mid-b.geo: the 0.85 one, swept up as block B) against each
// other: only B changing, changed through, twice the derived gamma, by the rounds alone (not
// taking A's face whole first). Every chord comes to be
// paired, but one of B's crosses the others differently from its partner, and giving up the
// chords that cross differently and taking them again (16 times) does not make them agree;
// after 32 operations the progress rule stops the run. The chord reported says so, not that "at
// least 0" chords were left unpaired, and names the chord in its way: B's chord in the boundary
// column along x = 0, from the bottom to the top. The partner of the chord left ends in A's
// top-left corner quad and crosses the partner of that chord, which in A leaves the boundary
// column half way up; in B it stays in it up to the top, and no edge string crosses it in the
// partner's order.
TEST(Match, AChordPairedButCrossingDifferentlyIsReportedSo) {
    const HexMesh a = io::read(resources / "paved-coarse-a.msh");
    const HexMesh b = io::read(resources / "paved-mid-b.msh");
    MatchOptions o = one_attempt(modify(Modify::b));
    o.depth = 8;
    o.take_the_other_face = false; // (taking A's face whole, B matches: see below)
    o.gamma = 2 * interface_chords(a, b, o).gamma;
    try {
        match_interface(a, b, o);
        ADD_FAILURE() << "matched";
    } catch (const MatchError& e) {
        const MatchReport& rep = e.report();
        ASSERT_EQ(rep.unmatched.size(), 1u);
        EXPECT_EQ(rep.unmatched[0].side, 'B');
        EXPECT_EQ(rep.unmatched[0].reason.rfind("paired, but it crosses the other chords "
                                                "differently from its partner",
                                                0),
                  0u)
            << rep.unmatched[0].reason;
        EXPECT_NE(rep.unmatched[0].reason.find("every chord was paired"), std::string::npos)
            << rep.unmatched[0].reason;
        EXPECT_EQ(rep.unmatched[0].reason.find("at least 0"), std::string::npos);
        EXPECT_GT(rep.crossing_give_ups, 1);
        const auto& in_the_way = rep.unmatched[0].in_the_way;
        ASSERT_EQ(in_the_way.size(), 1u) << rep.unmatched[0].reason;
        const ChordInTheWay& w = in_the_way[0];
        EXPECT_GE(w.chord, 0); // still there at the end
        EXPECT_FALSE(w.crossed);
        ASSERT_GE(w.polyline.size(), 2u);
        EXPECT_NEAR(std::min(w.polyline.front().y, w.polyline.back().y), 0, 1e-9);
        EXPECT_NEAR(std::max(w.polyline.front().y, w.polyline.back().y), 10, 1e-9);
        for (const Vec3& p : w.polyline)
            EXPECT_LT(p.x, 0.85) << "off the boundary column at y = " << p.y;
        EXPECT_NE(
            rep.unmatched[0].reason.find("In its way when it was last taken in again: chord " +
                                         std::to_string(w.chord) + " of B, from "),
            std::string::npos)
            << rep.unmatched[0].reason;
        // The chord left runs from the right side to the top.
        const auto& u = rep.unmatched[0].polyline;
        EXPECT_NEAR(std::max(u.front().x, u.back().x), 10, 1e-9);
        EXPECT_NEAR(std::max(u.front().y, u.back().y), 10, 1e-9);
        const std::string json = report_json(rep, e.operations(), {}, 0, -1);
        EXPECT_NE(json.find("\"in_the_way\":[{\"chord\":" + std::to_string(w.chord) +
                            ",\"crossed\":false"),
                  std::string::npos)
            << json.substr(json.find("\"unmatched\""), 400);
    }
}

// Section 5.1's paved face (A: resources/paved-a.geo, 0.7) against the 0.85 face swept up (B),
// only A changing, through its 8 layers, four times the derived gamma, by the rounds alone. One
// chord of A is left
// paired but crossing differently (from the right side to the left, near the bottom). When it
// was last taken in again, every edge string between its partner's ends crossed a paired chord
// of A that the partner does not cross, from the right side to the top; that chord has been
// given up and taken again since, so it is named by its position only.
TEST(Match, AChordInTheWayThatHasSinceChangedIsNamedByItsPosition) {
    const HexMesh a = io::read(resources / "paved-a.msh");
    const HexMesh b = io::read(resources / "paved-mid-b.msh");
    MatchOptions o = one_attempt(modify(Modify::a));
    o.depth = 8;
    o.take_the_other_face = false; // (taking B's face whole, A matches)
    o.gamma = 4 * interface_chords(a, b, o).gamma;
    try {
        match_interface(a, b, o);
        ADD_FAILURE() << "matched";
    } catch (const MatchError& e) {
        const MatchReport& rep = e.report();
        ASSERT_EQ(rep.unmatched.size(), 1u);
        const UnmatchedChord& u = rep.unmatched[0];
        EXPECT_EQ(u.side, 'A');
        EXPECT_EQ(u.reason.rfind("paired, but it crosses the other chords differently", 0), 0u)
            << u.reason;
        ASSERT_EQ(u.in_the_way.size(), 1u) << u.reason;
        const ChordInTheWay& w = u.in_the_way[0];
        EXPECT_TRUE(w.crossed);
        EXPECT_EQ(w.chord, -1);
        ASSERT_GE(w.polyline.size(), 2u);
        EXPECT_NEAR(std::max(w.polyline.front().x, w.polyline.back().x), 10, 1e-9);
        EXPECT_NEAR(std::max(w.polyline.front().y, w.polyline.back().y), 10, 1e-9);
        EXPECT_NE(u.reason.find("In its way when it was last taken in again: a chord of A since "
                                "changed, from "),
                  std::string::npos)
            << u.reason;
        EXPECT_NE(u.reason.find("every edge string between the partner's ends crosses it"),
                  std::string::npos)
            << u.reason;
        // The chord left runs from the right side to the left, near the bottom.
        for (const Vec3& p : {u.polyline.front(), u.polyline.back()})
            EXPECT_LT(p.y, 1.0);
    }
}

// Two paved faces: the coarse one (A: 119 quads, 20 chords) and the finest
// (resources/paved-fine-b.geo: 381 quads, 36 chords, swept up as block B), only B changing,
// through its eight layers. B gives up its unpaired chords and takes A's, and each chord it
// takes is asked to cross B's paired chords as its partner crosses theirs, in the same order.
// (The nearest edge string alone crossed chords paired elsewhere, or missed one: the run went
// round and ended with 25 chords unpaired.) B ends with A's face, swept through its 8 layers.
TEST(Match, APavedFaceTakesTheChordsOfAnotherCrossingAsTheirPartnersDo) {
    const HexMesh a = io::read(resources / "paved-coarse-a.msh");
    const HexMesh b = io::read(resources / "paved-fine-b.msh");
    MatchOptions o = one_attempt(modify(Modify::b));
    o.depth = 8;
    o.take_the_other_face = false; // (the rounds alone; taking A's face whole is tested below)
    const MatchResult r = match_interface(a, b, o);
    const MatchReport& rep = r.report;
    ASSERT_TRUE(rep.conforming);
    EXPECT_EQ(rep.chords_a, 20);
    EXPECT_EQ(rep.chords_b, 36);
    EXPECT_GT(rep.irregular_a, 0);
    EXPECT_GT(rep.irregular_b, 0);
    EXPECT_EQ(rep.inserted_a + rep.extracted_a, 0);
    EXPECT_EQ(rep.after.elements_a, a.num_hexes());
    expect_b_took_the_paved_face(r, a, b, 20, 119);
}

// The pair of Match.AChordPairedButCrossingDifferentlyIsReportedSo (A: the 1.0 face, 119 quads,
// 20 chords; B: the 0.85 face swept up, 24 chords), only B changing, through its 8 layers, the
// tolerances as derived. B first takes A's face whole, in one edit: a ring along its boundary
// (a boundary pillow: one closed chord), A's 20 chords, each asked to cross the copies taken
// before it as it crosses their partners, then its own 24 chords out, and the ring last. The
// next round pairs every chord; B ends with A's face, swept through its 8 layers. (By the rounds
// alone the run ends with one chord crossing differently, even at twice the gamma.)
TEST(Match, BetweenTwoPavedFacesTheSideThatChangesTakesTheOtherFaceWhole) {
    const HexMesh a = io::read(resources / "paved-coarse-a.msh");
    const HexMesh b = io::read(resources / "paved-mid-b.msh");
    MatchOptions o = one_attempt(modify(Modify::b));
    o.depth = 8;
    const MatchResult r = match_interface(a, b, o);
    const MatchReport& rep = r.report;
    ASSERT_TRUE(rep.conforming);
    EXPECT_TRUE(rep.took_every_chord);
    EXPECT_EQ(rep.chords_a, 20);
    EXPECT_EQ(rep.chords_b, 24);
    EXPECT_EQ(rep.inserted_b, 20 + 1);  // A's chords and the ring
    EXPECT_EQ(rep.extracted_b, 24 + 1); // its own and the ring
    EXPECT_EQ(rep.inserted_a + rep.extracted_a, 0);
    ASSERT_FALSE(r.operations.empty());
    EXPECT_EQ(r.operations.front().kind, "pillow");
    EXPECT_NE(r.operations.front().detail.find("a ring along the interface's boundary"),
              std::string::npos)
        << r.operations.front().detail;
    const auto last = std::find_if(r.operations.rbegin(), r.operations.rend(),
                                   [](const MatchOperation& op) { return op.kind == "extract"; });
    ASSERT_NE(last, r.operations.rend());
    EXPECT_NE(last->detail.find("the ring, last"), std::string::npos) << last->detail;
    for (const MatchOperation& op : r.operations)
        EXPECT_EQ(op.side, 'B');
    EXPECT_GE(rep.after.min_scaled_jacobian, 0.7);
    expect_b_took_the_paved_face(r, a, b, 20, 119);
}

// Only B, mapped, changing, at depth 8 (through its 8 layers), against A's paved face: B takes
// A's face whole (a ring and a copy of each of A's chords in, its own chords and the ring out),
// and A is left exactly as it was.
void expect_mapped_b_takes_paved_a_whole(const std::string& paved, const std::string& mapped,
                                         Index chords_a, Index chords_b, Index quads) {
    const HexMesh a = io::read(resources / paved);
    const HexMesh b = io::read(resources / mapped);
    MatchOptions o = one_attempt(modify(Modify::b));
    o.depth = 8;
    const MatchResult r = match_interface(a, b, o);
    const MatchReport& rep = r.report;
    ASSERT_TRUE(rep.conforming) << rep.took_every_chord_refusal;
    EXPECT_TRUE(rep.took_every_chord);
    EXPECT_EQ(rep.took_every_chord_refusal, "");
    EXPECT_GT(rep.irregular_a, 0);
    EXPECT_EQ(rep.irregular_b, 0);
    EXPECT_EQ(rep.chords_a, chords_a);
    EXPECT_EQ(rep.chords_b, chords_b);
    EXPECT_EQ(rep.inserted_b, chords_a + 1);
    EXPECT_EQ(rep.extracted_b, chords_b + 1);
    EXPECT_EQ(rep.operations.at("column_collapse"), 0);
    for (const MatchOperation& op : r.operations)
        EXPECT_EQ(op.side, 'B');
    EXPECT_GE(rep.after.min_scaled_jacobian, 0.7);
    // B's columns are carried down with the snap as it is: B ends as good as A's own hexes.
    EXPECT_GE(rep.after.min_b, rep.before.min_a - 1e-3);
    expect_b_took_the_paved_face(r, a, b, chords_a, quads);
}

// The coarse paved face (A: 119 quads, 20 chords) against the 10 x 10 mapped block (B: 20
// chords). It used to be taken back: a string for a chord ending near a corner could end on the
// corner itself (the ring's rung there leads straight to it), and the ring could not be
// extracted after that.
TEST(Match, AMappedSideTakesAPavedFaceWhole) {
    expect_mapped_b_takes_paved_a_whole("paved-coarse-a.msh", "mapped-10-b.msh", 20, 20, 119);
}

// Section 5.1's pair the other way round: the paved side (A: 303 quads, 32 chords) is kept, and
// the mapped one (B, 15 x 15: 30 chords) takes its face. The pillows of a few copies used to be
// refused at full depth for an inverted hex and to go one layer short (a sheet turning under
// the chord, where the own chords' extractions then made doublets); now such a pillow goes
// through or not at all, smoothed twice as long before it is refused.
TEST(Match, Section51WithThePavedSideKeptTheMappedSideTakesItsFace) {
    expect_mapped_b_takes_paved_a_whole("paved-a.msh", "mapped-b.msh", 32, 30, 303);
}

// The same paved face against the coarser 10 x 10 block: B's quads are wider than A's, and the
// chord a pillow makes lies beside one of B's own. The copy is the chord of the pillow's new
// sheet; taken for the nearest chord instead, B's own chord at x = 9.5 was held as a copy, and a
// later chord of A could not cross it in turn.
TEST(Match, TheCopyTakenInIsTheNewSheetsChordNotTheNearest) {
    expect_mapped_b_takes_paved_a_whole("paved-a.msh", "mapped-10-b.msh", 32, 20, 303);
}

// Two paved faces with the defaults: the 0.85 face (A: 170 quads, 24 chords, 32 irregular
// interface nodes) against the finest (B: 381 quads, 36 chords, 22 irregular nodes). After both
// sides fail at depth 2, the finer, B, changes alone, as between two mapped faces: it gives up
// its chords and takes A's face whole, changed through at depth 8. It used to be the side with
// more irregular nodes, A here, and no attempt with A alone matched (39 chords left).
TEST(Match, BetweenTwoPavedFacesTheFinerTakesTheCoarsersChords) {
    const HexMesh a = io::read(resources / "paved-mid-a.msh");
    const HexMesh b = io::read(resources / "paved-fine-b.msh");
    const MatchResult r = match_interface(a, b, MatchOptions{});
    const MatchReport& rep = r.report;
    ASSERT_TRUE(rep.conforming);
    EXPECT_EQ(rep.chords_a, 24);
    EXPECT_EQ(rep.chords_b, 36);
    EXPECT_GT(rep.irregular_a, rep.irregular_b); // A would have changed, by that
    EXPECT_GT(rep.irregular_b, 0);
    ASSERT_GE(rep.attempts.size(), 2u);
    EXPECT_EQ(rep.attempts[0].modify, Modify::both);
    EXPECT_FALSE(rep.attempts[0].matched);
    for (std::size_t k = 1; k < rep.attempts.size(); ++k)
        EXPECT_EQ(rep.attempts[k].modify, Modify::b) << "attempt " << k;
    EXPECT_TRUE(rep.attempts.back().matched);
    EXPECT_TRUE(rep.attempts.back().whole);
    EXPECT_TRUE(rep.took_every_chord);
    expect_b_took_the_paved_face(r, a, b, 24, 170);
}

// The coarse paved face swept 20 layers deep (resources/paved-deep-a.geo) against the 10 x 10
// mapped block, with the defaults. Within 2 and 4 layers one of A's chords cannot be extracted;
// within 8 and 16 every chord goes locally (those along a side through a layer sheet along it),
// but the many thin layer sheets leave a minimum below MatchOptions::acceptable_quality (0.3),
// so the retries go on. Doubled once more, the depth takes in all 20 layers, A is changed
// through, its sheets go whole, it takes B's structure, as the 8-layer block does at depth 8,
// and that result, the best, is returned. With the depth doubled only up to 8, the local match
// at depth 8 is the best there is, and it is returned, poor as it is, not changed through.
TEST(Match, AThickPavedBlockIsChangedThroughWhenItsChordsCannotGoLocally) {
    const HexMesh paved = io::read(resources / "paved-deep-a.msh");
    const HexMesh mapped = io::read(resources / "mapped-10-b.msh");
    ASSERT_EQ(paved.num_hexes(), 119 * 20);
    const MatchResult r = match_interface(paved, mapped, MatchOptions{});
    ASSERT_TRUE(r.report.conforming);
    const auto& tries = r.report.attempts;
    ASSERT_GE(tries.size(), 2u);
    EXPECT_TRUE(tries.back().matched);
    EXPECT_TRUE(tries.back().whole);
    EXPECT_GE(tries.back().depth, 20);
    EXPECT_EQ(r.report.attempt_reported, tries.size() - 1);
    for (std::size_t k = 0; k + 1 < tries.size(); ++k) {
        EXPECT_FALSE(tries[k].whole) << "attempt " << k;
        if (tries[k].matched)
            EXPECT_LT(tries[k].min_scaled_jacobian, 0.3) << "attempt " << k;
        else
            EXPECT_LT(tries[k].depth, 8) << "attempt " << k;
    }
    EXPECT_GE(r.report.after.min_scaled_jacobian, 0.5335); // the paper's Table 1
    expect_paved_took_the_mapped_face(r, paved, mapped, 10);

    MatchOptions eight;
    eight.max_depth = 8;
    const MatchResult local = match_interface(paved, mapped, eight);
    ASSERT_TRUE(local.report.conforming);
    EXPECT_EQ(local.report.depth, 8);
    EXPECT_FALSE(local.report.attempts[local.report.attempt_reported].whole);
    EXPECT_GT(local.report.after.min_scaled_jacobian, 0);
    expect_paved_took_the_mapped_face(local, paved, mapped, 10);
}

// The 0.85 paved face against the 10 x 10 mapped one, without the looser pairings: only A
// changing, A would give up 22 chords at depth 2 and at depth 4, more than the region has layers
// (5 and 7): both attempts stop at once, with those chords unpaired; at depth 8 A is changed
// through and 48 are left. The failure reported is the first that came closest (A only, depth
// 2), not the last.
TEST(Match, AFailedRunReportsTheAttemptThatCameClosest) {
    const HexMesh paved = io::read(resources / "paved-mid-a.msh");
    const HexMesh mapped = io::read(resources / "mapped-10-b.msh");
    MatchOptions o;
    o.relax_gamma_on_failure = false;
    o.stop_fruitless_dice_on_failure = false;
    try {
        match_interface(paved, mapped, o);
        ADD_FAILURE() << "matched without the looser pairings";
    } catch (const MatchError& e) {
        const MatchReport& rep = e.report();
        ASSERT_EQ(rep.attempts.size(), 4u);
        EXPECT_EQ(rep.attempts[0].modify, Modify::both);
        for (const MatchAttempt& at : rep.attempts)
            EXPECT_FALSE(at.matched);
        EXPECT_EQ(rep.attempt_reported, 1u);
        EXPECT_EQ(rep.modify, Modify::a);
        EXPECT_EQ(rep.depth, 2);
        EXPECT_EQ(rep.attempts[1].unpaired, 22);
        EXPECT_EQ(rep.attempts[2].unpaired, 22);
        EXPECT_EQ(rep.attempts[1].operations, 0);
        EXPECT_GT(rep.attempts[3].unpaired, 22);
        EXPECT_TRUE(rep.attempts[3].whole);
        ASSERT_EQ(rep.unmatched.size(), 22u);
        for (const UnmatchedChord& u : rep.unmatched) {
            if (u.side == 'A') {
                EXPECT_EQ(u.reason.rfind("giving up ", 0), 0u) << u.reason;
            }
        }
    }
}

// At the default depth, A's last unpaired chords are inserted by pillowing strips of its
// interface quads, each strip made of the quads of consecutive chords of a family. On the paved
// face such chords wind around a quad now and then, and a strip with that hole, pillowed,
// also made a closed chord around it: the next round extracted the new sheet, chords and all,
// and the one after pillowed the same strip again. A strip is pillowed with its holes filled,
// so it makes only the two chords it is for and no extraction takes a pillow straight back.
// (This run still ends unmatched: one chord of A cannot be extracted locally.)
TEST(Match, APillowedStripIsNotTakenBackByTheNextExtraction) {
    const std::vector<MatchOperation> ops = paved_at_depth_2_operations();
    int strips = 0;
    for (std::size_t k = 0; k < ops.size(); ++k) {
        if (ops[k].kind != "pillow" || ops[k].detail.rfind("strip", 0) != 0)
            continue;
        ++strips;
        if (k + 1 == ops.size() || ops[k + 1].kind != "extract")
            continue;
        const Index added = ops[k].hexes_after - ops[k].hexes_before;
        const Index removed = ops[k + 1].hexes_before - ops[k + 1].hexes_after;
        EXPECT_NE(added, removed) << "operation " << k + 1 << " (" << ops[k + 1].detail
                                  << ") takes back the pillow before it (" << ops[k].detail << ")";
    }
    EXPECT_GT(strips, 0);
}

// The operation list is a history: each operation starts from the hexes its side's region had
// after the one before on that side. A local extraction is logged after the steps that made it
// local (the layer sheet diced for it, the column collapse), and it starts where they ended.
TEST(Match, EachOperationStartsWhereTheLastOneOnItsSideEnded) {
    // (The run of the test above: it dices a layer sheet and collapses columns.)
    const std::vector<MatchOperation> ops = paved_at_depth_2_operations();
    int collapses = 0;
    std::map<char, Index> last;
    for (std::size_t k = 0; k < ops.size(); ++k) {
        const MatchOperation& op = ops[k];
        if (auto it = last.find(op.side); it != last.end()) {
            EXPECT_EQ(op.hexes_before, it->second)
                << "operation " << k << " (" << op.kind << ", " << op.detail << ")";
        }
        last[op.side] = op.hexes_after;
        if (op.kind == "pillow" || op.kind == "dice")
            EXPECT_GT(op.hexes_after, op.hexes_before) << "operation " << k;
        else
            EXPECT_LT(op.hexes_after, op.hexes_before) << "operation " << k;
        collapses += op.kind == "column_collapse";
    }
    EXPECT_GT(collapses, 0);
}

// The one attempt's failure of a paved face against a mapped one, both free (a test failure if
// they match).
MatchError both_free_failure(const std::string& paved, const std::string& mapped) {
    try {
        match_interface(io::read(resources / paved), io::read(resources / mapped),
                        one_attempt(modify(Modify::both)));
    } catch (const MatchError& e) {
        return e;
    }
    ADD_FAILURE() << paved << " against " << mapped << ", both free, is not expected to match";
    return MatchError("matched", {}, {});
}

// Both sides free on the paved face: B, the coarser, takes the insertions, and dices the same
// sheet again and again (each dice's copies pair with none of A's winding chords), each dice
// cutting it to a half or a third. Without a floor it went on until the progress rule below
// stopped it, after 64 operations (on 0.9 x 25 of bench/paved.sh the copies were 1e-15 thick
// by then). A dice whose copies would be thinner than 0.001 of the interface's mean edge is
// refused in the region, and the run stops there, long before the progress rule (32 operations
// at least) would; each chord says why.
TEST(Match, ASheetDicedAgainAndAgainStopsTheRunAtAThousandthOfAnEdge) {
    const MatchError e = both_free_failure("paved-a.msh", "mapped-b.msh");
    const MatchReport& rep = e.report();
    ASSERT_EQ(rep.attempts.size(), 1u);
    const auto& ops = e.operations();
    EXPECT_LT(ops.size(), 32u);
    int dices = 0;
    for (const MatchOperation& op : ops)
        dices += op.kind == "dice";
    EXPECT_GE(dices, 5); // a floor, not a ban on dicing a diced sheet again
    ASSERT_FALSE(rep.unmatched.empty());
    for (const UnmatchedChord& u : rep.unmatched)
        EXPECT_EQ(u.reason.rfind("no progress: a sheet diced again and again", 0), 0u) << u.reason;
}

// A run stops once twice as many operations as there were unpaired chords (at least 32) have
// not left fewer chords unpaired than the fewest so far, each chord saying so; nothing else
// changes, so every run that does progress ends as before. (The finer paved face against the
// 20 x 20 mapped one, both free, pairs all chords but one and then goes round in circles.)
TEST(Match, ARunThatStopsProgressingStopsBeforeTheOperationLimit) {
    const MatchError e = both_free_failure("paved-fine-a.msh", "mapped-20-b.msh");
    const MatchReport& rep = e.report();
    ASSERT_EQ(rep.attempts.size(), 1u);
    const int unpaired = static_cast<int>(rep.chords_a + rep.chords_b - 2 * rep.pairs_relaxed);
    ASSERT_EQ(unpaired, 20);
    const int window = std::max(32, 2 * unpaired);
    const auto ops = static_cast<int>(e.operations().size());
    EXPECT_LT(ops, 4 * static_cast<int>(rep.chords_a + rep.chords_b) + 16);
    EXPECT_GE(ops, window);
    ASSERT_FALSE(rep.unmatched.empty());
    int said = 0;
    for (const UnmatchedChord& u : rep.unmatched)
        if (u.reason.rfind("no progress: the last " + std::to_string(window) + " operations", 0) ==
            0)
            ++said;
    EXPECT_GT(said, 0);
    for (const UnmatchedChord& u : rep.unmatched)
        EXPECT_EQ(u.reason.find("operation limit"), std::string::npos) << u.reason;
}

// An operation limit given is the user's: the run goes on to it, progress or not.
TEST(Match, AGivenOperationLimitIsTheOnlyOneThatStopsTheRun) {
    const HexMesh paved = io::read(resources / "paved-a.msh");
    const HexMesh mapped = io::read(resources / "mapped-b.msh");
    MatchOptions o = one_attempt(modify(Modify::both));
    o.max_operations = 70; // past the 64 after which the automatic limit stops this run
    try {
        match_interface(paved, mapped, o);
        FAIL() << "the paved face against the mapped one, both free, is not expected to match";
    } catch (const MatchError& e) {
        ASSERT_FALSE(e.report().unmatched.empty());
        EXPECT_GE(e.operations().size(), 70u);
        for (const UnmatchedChord& u : e.report().unmatched)
            EXPECT_EQ(u.reason.find("no progress"), std::string::npos) << u.reason;
    }
}

// ---- the paper's Section 5.2 ---------------------------------------------------------------

// 21 x 24 mapped plate against the 29 x 30 stiffener face, only the plate changing: exactly
// 29 - 21 = 8 plus 30 - 24 = 6 chords are inserted (here by dicing, the plate being thin), the
// stiffener is untouched, and the quality is at least the paper's 0.5872 (Table 2).
TEST(Match, PlateAgainstStiffenerInsertsExactlyTheMissingChords) {
    const HexMesh plate = io::read(resources / "plate-21x24.msh");
    const HexMesh stiffener = io::read(resources / "stiffener-29x30.msh");
    const MatchResult r = match_interface(plate, stiffener, modify(Modify::a));
    const MatchReport& rep = r.report;
    ASSERT_TRUE(rep.conforming);
    EXPECT_EQ(rep.chords_a, 21 + 24);
    EXPECT_EQ(rep.chords_b, 29 + 30);
    EXPECT_EQ(rep.pairs_relaxed, 45); // every plate chord finds its place in the alignment
    EXPECT_EQ(rep.inserted_a, 8 + 6);
    EXPECT_EQ(rep.extracted_a, 0);
    EXPECT_EQ(rep.inserted_b + rep.extracted_b, 0);
    EXPECT_EQ(rep.operations.at("extract"), 0);
    EXPECT_EQ(rep.quads_after, 29 * 30);
    EXPECT_GE(rep.after.min_scaled_jacobian, 0.5872);
    EXPECT_EQ(rep.after.elements_b, stiffener.num_hexes());
    EXPECT_EQ(rep.after.elements, rep.after.elements_a + rep.after.elements_b);
    // The stiffener, node for node and hex for hex.
    EXPECT_EQ(hex_positions(r.mesh, &r.origin, 'B'), hex_positions(stiffener, nullptr, 'B'));
    expect_conforming(r.mesh, 0.0, 21, 24);
    EXPECT_NEAR(volume(r.mesh), volume(plate) + volume(stiffener), 1e-9 * volume(r.mesh));
    EXPECT_NEAR(volume(r.mesh), 21.0 * 24.0 * (4 + 6), 1e-10 * (21.0 * 24.0 * (4 + 6)));
}

// The plate graded (plate-graded-21x24.geo: along x by 1.08 per quad, along y finer at both
// ends) against the same uniform stiffener. Its chords lie farther from the partners their order
// gives them than the relaxed pairing allows (2 gamma), which left some unpaired: 4 of the
// plate's chords were extracted and 4 more inserted. On two mapped faces the family is aligned
// again with the fewest unpaired and the closest pairs, so every plate chord is paired to one
// within 4 of the stiffener's edges, 3.2 (an alignment whose cost was never found paired them up
// to 9.5 edges apart), exactly the 8 + 6 missing chords are inserted (or, with only the stiffener
// changing, its 8 + 6 extra ones extracted), and the snap of 2 edges and more is smoothed from
// the second starts too (without them, 0.904).
TEST(Match, AGradedPlateStillGetsExactlyTheMissingChords) {
    const HexMesh plate = io::read(resources / "plate-graded-21x24.msh");
    const HexMesh stiffener = io::read(resources / "stiffener-29x30.msh");
    const InterfaceChords chords = interface_chords(plate, stiffener);
    auto centre = [](const std::vector<Vec3>& line) {
        Vec3 c{};
        for (const Vec3& p : line)
            c = c + (1.0 / static_cast<double>(line.size())) * p;
        return c;
    };
    ASSERT_EQ(chords.a.size(), 21u + 24u);
    for (const InterfaceChord& c : chords.a) {
        ASSERT_GE(c.partner, 0);
        const auto& partner = chords.b[static_cast<std::size_t>(c.partner)].polyline;
        EXPECT_LE(norm(centre(c.polyline) - centre(partner)), 4 * 24.0 / 30.0);
    }
    for (Modify which : {Modify::a, Modify::b}) {
        const MatchResult r = match_interface(plate, stiffener, modify(which));
        const MatchReport& rep = r.report;
        ASSERT_TRUE(rep.conforming);
        EXPECT_EQ(rep.pairs_relaxed, 45);
        if (which == Modify::a) {
            EXPECT_EQ(rep.inserted_a, 8 + 6);
            EXPECT_EQ(rep.quads_after, 29 * 30);
            EXPECT_EQ(hex_positions(r.mesh, &r.origin, 'B'),
                      hex_positions(stiffener, nullptr, 'B'));
        } else {
            EXPECT_EQ(rep.extracted_b, 8 + 6);
            EXPECT_EQ(rep.quads_after, 21 * 24);
            EXPECT_EQ(hex_positions(r.mesh, &r.origin, 'A'), hex_positions(plate, nullptr, 'A'));
        }
        EXPECT_EQ(rep.inserted_a + rep.extracted_a + rep.inserted_b + rep.extracted_b, 8 + 6);
        EXPECT_GE(rep.after.min_scaled_jacobian, 0.5872);
        expect_conforming(r.mesh, 0.0, 21, 24);
        EXPECT_NEAR(volume(r.mesh), 21.0 * 24.0 * (4 + 6), 1e-10 * (21.0 * 24.0 * (4 + 6)));
    }
}

// The hexes of `side` in the output whose corners all lie at or below z (or at or above it, with
// `above`): hex_positions() of those only.
std::vector<std::array<double, 24>> beyond(const HexMesh& m, const std::vector<char>* origin,
                                           char side, double z, bool above) {
    std::vector<std::array<double, 24>> out;
    for (const auto& p : hex_positions(m, origin, side)) {
        bool all = true;
        for (int k = 0; k < 8; ++k)
            all = all && (above ? p[3 * k + 2] >= z - 1e-9 : p[3 * k + 2] <= z + 1e-9);
        if (all)
            out.push_back(p);
    }
    return out;
}

// Figure 17 for two chords at once. A 6 x 6 face ten layers deep must give up two of its six
// chords along y to match a 4 x 6 face, and its sheets run through all ten layers, below the
// region matching may change at depth 2 (five layers). Made local one at a time, each chord
// would take a layer sheet of its own (the column collapse gives it half of one, and the other
// half joins the sheet below). The two chords do not cross, so they share one: the column where
// the first's sheet crosses a layer sheet is collapsed toward the second, the column where the
// second's crosses it toward the first, and the two sheets above the layer and the strip of it
// between them are one local sheet, extracted. Each collapse removes a column of 6 hexes; the
// extraction removes both chords' 6 hexes above the layer and the strip's rows of 6.
TEST(Match, TwoChordsThatDoNotCrossGoLocallyThroughOneLayerSheet) {
    const HexMesh a = block(6, 6, 10, 6, 6, 1, -10, 1);
    const HexMesh b = block(4, 6, 2, 6, 6, 1, 0, 2);
    const MatchResult r = match_interface(a, b, one_attempt(modify(Modify::a)));
    const MatchReport& rep = r.report;
    ASSERT_TRUE(rep.conforming);
    EXPECT_EQ(rep.extracted_a, 2);
    EXPECT_EQ(rep.inserted_a, 0);
    EXPECT_EQ(rep.quads_after, 4 * 6);
    ASSERT_EQ(r.operations.size(), 3u);
    EXPECT_EQ(r.operations[0].kind, "column_collapse");
    EXPECT_EQ(r.operations[1].kind, "column_collapse");
    EXPECT_EQ(r.operations[2].kind, "extract");
    EXPECT_EQ(r.operations[0].hexes_before, 6 * 6 * 5); // (the region's hexes: its 5 layers)
    for (int k = 0; k < 2; ++k)
        EXPECT_EQ(r.operations[k].hexes_before - r.operations[k].hexes_after, 6) << k;
    const Index taken = r.operations[2].hexes_before - r.operations[2].hexes_after;
    EXPECT_GE(taken, 2 * 6);
    EXPECT_EQ(taken % 6, 0);
    EXPECT_EQ(rep.after.elements_a, 360 - 2 * 6 - taken);
    EXPECT_GE(rep.after.min_scaled_jacobian, 0.5872);
    EXPECT_EQ(hex_positions(r.mesh, &r.origin, 'B'), hex_positions(b, nullptr, 'B'));
    expect_conforming(r.mesh, 0.0, 6, 6);
    EXPECT_NEAR(volume(r.mesh), 6.0 * 6.0 * 12, 1e-10 * (6.0 * 6.0 * 12));
    // Below the region (z <= -5) A is as it was.
    EXPECT_EQ(beyond(r.mesh, &r.origin, 'A', -5, false), beyond(a, nullptr, 'A', -5, false));
    EXPECT_EQ(beyond(a, nullptr, 'A', -5, false).size(), 6u * 6u * 5u);
}

// Pairs leave U-shaped transitions under the interface. A 20 x 20 face 8 layers deep giving up
// half its chords of each family against a 10 x 10 one, two at a time within depth 2 (8 pairs
// and 4 alone), matches at less than the paper's result for two mapped faces (0.5872, Table 2);
// so the next attempt follows, at depth 4. With more layers under the changes its pairs reach
// that figure, and it is the result: still local, A's layer beyond its region as it was.
TEST(Match, PairsBelowThePapersMappedResultAreFollowedByADeeperAttempt) {
    const HexMesh a = block(20, 20, 8, 20, 20, 1, -8, 1);
    const HexMesh b = block(10, 10, 3, 20, 20, 1, 0, 2);
    const MatchResult local = match_interface(a, b, one_attempt(modify(Modify::a)));
    ASSERT_TRUE(local.report.conforming);
    EXPECT_EQ(local.report.paired_extractions, 8);
    EXPECT_EQ(local.report.extracted_a, 10 + 10);
    EXPECT_GT(local.report.after.min_scaled_jacobian, 0.3);
    EXPECT_LT(local.report.after.min_scaled_jacobian, 0.5872);
    const MatchResult r = match_interface(a, b, modify(Modify::a));
    const MatchReport& rep = r.report;
    ASSERT_TRUE(rep.conforming);
    ASSERT_EQ(rep.attempts.size(), 2u);
    EXPECT_EQ(rep.attempts[0].min_scaled_jacobian, local.report.after.min_scaled_jacobian);
    EXPECT_EQ(rep.attempts[1].depth, 4);
    EXPECT_FALSE(rep.attempts[1].whole);
    EXPECT_EQ(rep.attempt_reported, 1u);
    EXPECT_GT(rep.paired_extractions, 0);
    EXPECT_EQ(rep.extracted_a, 10 + 10);
    EXPECT_EQ(rep.quads_after, 10 * 10);
    EXPECT_GE(rep.after.min_scaled_jacobian, 0.5872);
    EXPECT_EQ(hex_positions(r.mesh, &r.origin, 'B'), hex_positions(b, nullptr, 'B'));
    expect_conforming(r.mesh, 0.0, 20, 20);
    EXPECT_NEAR(volume(r.mesh), 20.0 * 20.0 * 11, 1e-10 * (20.0 * 20.0 * 11));
    EXPECT_EQ(beyond(r.mesh, &r.origin, 'A', -7, false), beyond(a, nullptr, 'A', -7, false));
    EXPECT_EQ(beyond(a, nullptr, 'A', -7, false).size(), 20u * 20u);
}

// Giving up more than half of a family's chords, pairs would be neighbours with no chord between
// them, and their U-shaped sheets crowd one another (30 x 30 against 10 x 10 left chords locally,
// or matched at 0.010): each would take a layer sheet of its own, 40 of them, more than the
// region's 5 layers. So the one attempt within depth 2 stops before any operation, saying why,
// and with the retries the block is changed through: its 20 + 20 sheets go whole.
TEST(Match, GivingUpMostOfAFamilyLocallyStopsAndGoesDeeper) {
    const HexMesh a = block(30, 30, 8, 30, 30, 1, -8, 1);
    const HexMesh b = block(10, 10, 3, 30, 30, 1, 0, 2);
    try {
        (void)match_interface(a, b, one_attempt(modify(Modify::a)));
        ADD_FAILURE() << "matched within 2 layers";
    } catch (const MatchError& e) {
        EXPECT_TRUE(e.operations().empty());
        ASSERT_EQ(e.report().unmatched.size(), 40u);
        for (const auto& u : e.report().unmatched)
            EXPECT_NE(u.reason.find("would take a layer sheet each"), std::string::npos)
                << u.reason;
    }
    const MatchResult r = match_interface(a, b, modify(Modify::a));
    ASSERT_TRUE(r.report.conforming);
    EXPECT_TRUE(r.report.attempts.back().whole);
    EXPECT_EQ(r.report.extracted_a, 20 + 20);
    EXPECT_EQ(r.report.paired_extractions, 0);
    EXPECT_EQ(r.report.after.elements_a, 10 * 10 * 8);
    EXPECT_GE(r.report.after.min_scaled_jacobian, 0.5872);
    expect_conforming(r.mesh, 0.0, 30, 30);
}

// Only the stiffener changing, it must give up 8 + 6 chords, and at depth 2 its region (5 of
// its 6 layers) is not all of it: its sheets leave the region. A layer sheet of its own for
// each (Figure 17), 14 of them diced in, turned 5,220 hexes into 12,684 at a minimum of 0.017.
// The chords of a family do not cross, and two at a time share one layer sheet: the one attempt
// at depth 2 matches with 7 extractions, each after 2 column collapses, and nothing inserted.
// The stiffener's layer beyond the region is as it was, and the minimum is above the paper's
// Table 2.
TEST(Match, AMappedSideGivesUpItsChordsTwoAtATimeWithinTheDepth) {
    const HexMesh plate = io::read(resources / "plate-21x24.msh");
    const HexMesh stiffener = io::read(resources / "stiffener-29x30.msh");
    const MatchResult r = match_interface(plate, stiffener, one_attempt(modify(Modify::b)));
    const MatchReport& rep = r.report;
    ASSERT_TRUE(rep.conforming);
    ASSERT_EQ(rep.attempts.size(), 1u);
    EXPECT_FALSE(rep.attempts[0].whole);
    EXPECT_EQ(rep.depth, 2);
    EXPECT_EQ(rep.extracted_b, 8 + 6);
    EXPECT_EQ(rep.inserted_b, 0);
    EXPECT_EQ(rep.operations.at("extract"), 7);
    EXPECT_EQ(rep.operations.at("column_collapse"), 14);
    EXPECT_EQ(
        rep.operations.at("dice") + rep.operations.at("pillow") + rep.operations.at("inflate"), 0);
    EXPECT_EQ(rep.quads_after, 21 * 24);
    EXPECT_LT(rep.after.elements_b, stiffener.num_hexes());
    EXPECT_GE(rep.after.min_scaled_jacobian, 0.5872);
    EXPECT_EQ(hex_positions(r.mesh, &r.origin, 'A'), hex_positions(plate, nullptr, 'A'));
    expect_conforming(r.mesh, 0.0, 21, 24);
    EXPECT_NEAR(volume(r.mesh), volume(plate) + volume(stiffener), 1e-10 * volume(r.mesh));
    EXPECT_EQ(beyond(r.mesh, &r.origin, 'B', 5, true), beyond(stiffener, nullptr, 'B', 5, true));
    EXPECT_EQ(beyond(stiffener, nullptr, 'B', 5, true).size(), 29u * 30u);
}

// 60 x 60 against 42 x 42 (B changing, 6 layers deep: dicing would leave its region), as the
// benchmark is at 100 x 100 against 70 x 70: B takes 18 + 18 chords from 20 strip pillows. The
// worst hexes after the guarded smoothing were one row of equal corner hexes where two strips'
// sheets turn, at 0.4229, which no single node's move raises; the final smoothing's patch
// around them lifts them.
TEST(Match, StripPillowsWorstRowIsSmoothedAgainAroundItOnly) {
    const HexMesh a = block(60, 60, 3, 1, 1, 1.0 / 60, -3.0 / 60, 1);
    const HexMesh b = block(42, 42, 6, 1, 1, 1.0 / 42, 0, 2);
    const MatchResult r = match_interface(a, b, modify(Modify::b));
    const MatchReport& rep = r.report;
    ASSERT_TRUE(rep.conforming);
    ASSERT_EQ(rep.attempts.size(), 1u);
    EXPECT_EQ(rep.operations.at("pillow"), 20);
    EXPECT_EQ(rep.operations.at("dice") + rep.operations.at("extract") +
                  rep.operations.at("column_collapse") + rep.operations.at("inflate"),
              0);
    EXPECT_EQ(rep.inserted_b, 18 + 18);
    EXPECT_EQ(rep.quads_after, 60 * 60);
    EXPECT_GT(rep.after.min_scaled_jacobian, 0.55); // (0.4229 without the patch)
    EXPECT_EQ(hex_positions(r.mesh, &r.origin, 'A'), hex_positions(a, nullptr, 'A'));
    expect_conforming(r.mesh, 0.0, 1, 1);
    EXPECT_NEAR(volume(r.mesh), volume(a) + volume(b), 1e-10 * volume(r.mesh));
}

// The same plate 8 layers deep: the plate's sheets now reach below the region matching may
// change (depth 2 + 3 layers), so dicing is out and pairs of chords come from strip pillows.
TEST(Match, DeepPlateGetsItsChordsFromPillowsWithinTheDepth) {
    const HexMesh plate = block(21, 24, 8, 21, 24, 1, -8, 1);
    const HexMesh stiffener = block(29, 30, 6, 21, 24, 1, 0, 2);
    const MatchResult r = match_interface(plate, stiffener, modify(Modify::a));
    ASSERT_TRUE(r.report.conforming);
    EXPECT_EQ(r.report.operations.at("dice"), 0);
    EXPECT_GT(r.report.operations.at("pillow"), 0);
    EXPECT_EQ(r.report.inserted_a - r.report.extracted_a, 8 + 6);
    EXPECT_EQ(r.report.quads_after, 29 * 30);
    EXPECT_GE(r.report.after.min_scaled_jacobian, 0.5872);
    EXPECT_EQ(hex_positions(r.mesh, &r.origin, 'B'), hex_positions(stiffener, nullptr, 'B'));
    expect_conforming(r.mesh, 0.0, 21, 24);
    EXPECT_NEAR(volume(r.mesh), 21.0 * 24.0 * (8 + 6), 1e-10 * (21.0 * 24.0 * (8 + 6)));
    // Only the top depth + 3 layers of the plate were touched: its bottom 3 layers (z <= -5)
    // are exactly the input's.
    auto low = [](const HexMesh& m, const std::vector<char>* origin) {
        std::vector<std::array<double, 24>> out;
        for (const auto& p : hex_positions(m, origin, 'A')) {
            bool below = true;
            for (int k = 0; k < 8; ++k)
                below = below && p[3 * k + 2] <= -5 + 1e-9;
            if (below)
                out.push_back(p);
        }
        return out;
    };
    EXPECT_EQ(low(r.mesh, &r.origin), low(plate, nullptr));
    EXPECT_EQ(low(plate, nullptr).size(), 21u * 24u * 3u);
}

// Rule 3.a.iii steers a side thinned out to half its interface quads towards insertions. A 12 x 12
// face that must become a 5 x 5 one, against a side that may not change, can have none: its
// chords can only be extracted, 7 of each family, down to a quarter of its quads, and they are.
TEST(Match, AThinnedOutSideStillGivesUpChordsWhenNothingCanBeInserted) {
    const HexMesh fine = block(12, 12, 4, 12, 12, 1, -4, 1);
    const HexMesh coarse = block(5, 5, 4, 12, 12, 1, 0, 2);
    const MatchResult r = match_interface(fine, coarse, one_attempt(modify(Modify::a)));
    ASSERT_TRUE(r.report.conforming);
    EXPECT_EQ(r.report.extracted_a, 7 + 7);
    EXPECT_EQ(r.report.inserted_a, 0);
    EXPECT_EQ(r.report.quads_after, 5 * 5);
    EXPECT_EQ(hex_positions(r.mesh, &r.origin, 'B'), hex_positions(coarse, nullptr, 'B'));
    expect_conforming(r.mesh, 0.0, 12, 12);
    EXPECT_NEAR(volume(r.mesh), 12.0 * 12.0 * 8, 1e-10 * (12.0 * 12.0 * 8));
}

// `modified` marks exactly the hexes matching changed: on the deep plate (only it may change),
// a hex not marked has the very corners of an input hex of its side, every hex of the stiffener
// and of the plate's bottom three layers (below the region) is unmarked, and at least the hexes
// the operations added are marked.
TEST(Match, ModifiedMarksTheHexesMatchingCreatedOrChanged) {
    const HexMesh plate = block(21, 24, 8, 21, 24, 1, -8, 1);
    const HexMesh stiffener = block(29, 30, 6, 21, 24, 1, 0, 2);
    const MatchResult r = match_interface(plate, stiffener, modify(Modify::a));
    ASSERT_TRUE(r.report.conforming);
    ASSERT_EQ(r.modified.size(), static_cast<std::size_t>(r.mesh.num_hexes()));
    const auto input_a = hex_positions(plate, nullptr, 'A');
    const auto input_b = hex_positions(stiffener, nullptr, 'B');
    Index marked = 0, marked_b = 0, marked_low = 0;
    for (Index h = 0; h < r.mesh.num_hexes(); ++h) {
        HexMesh one;
        one.points.assign(r.mesh.points.begin(), r.mesh.points.end());
        one.add_hex(r.mesh.hexes[h]);
        const auto p = hex_positions(one, nullptr, 'A').front();
        bool low = true;
        for (int k = 0; k < 8; ++k)
            low = low && p[3 * k + 2] <= -5 + 1e-9;
        if (r.modified[h]) {
            ++marked;
            marked_b += r.origin[h] == 'B';
            marked_low += low;
            continue;
        }
        const auto& input = r.origin[h] == 'A' ? input_a : input_b;
        EXPECT_TRUE(std::binary_search(input.begin(), input.end(), p))
            << "hex " << h << " is not marked but is not an input hex of " << r.origin[h];
    }
    EXPECT_EQ(marked_b, 0);
    EXPECT_EQ(marked_low, 0);
    EXPECT_GE(marked, r.report.after.elements - r.report.before.elements);
    EXPECT_LT(marked, r.report.after.elements_a);
}

// interface_chords() is the pairing matching starts from: the plate's 21 + 24 chords against the
// stiffener's 29 + 30, every plate chord paired (the report's pairs_relaxed), partners mutual,
// the strict pairs those of Definition 1.
TEST(Match, InterfaceChordsAreThePairingMatchingStartsFrom) {
    const HexMesh plate = io::read(resources / "plate-21x24.msh");
    const HexMesh stiffener = io::read(resources / "stiffener-29x30.msh");
    const InterfaceChords ic = interface_chords(plate, stiffener, modify(Modify::a));
    const MatchResult r = match_interface(plate, stiffener, modify(Modify::a));
    EXPECT_EQ(ic.surface_a, r.report.surface_a);
    EXPECT_EQ(ic.surface_b, r.report.surface_b);
    EXPECT_DOUBLE_EQ(ic.delta, r.report.delta);
    EXPECT_DOUBLE_EQ(ic.gamma, r.report.gamma);
    ASSERT_EQ(static_cast<Index>(ic.a.size()), 21 + 24);
    ASSERT_EQ(static_cast<Index>(ic.b.size()), 29 + 30);
    Index paired = 0, strict = 0;
    for (std::size_t i = 0; i < ic.a.size(); ++i) {
        const InterfaceChord& c = ic.a[i];
        EXPECT_GE(c.polyline.size(), 2u);
        if (c.partner < 0)
            continue;
        ++paired;
        strict += c.strict;
        ASSERT_LT(c.partner, static_cast<Index>(ic.b.size()));
        EXPECT_EQ(ic.b[c.partner].partner, static_cast<Index>(i));
        EXPECT_EQ(ic.b[c.partner].strict, c.strict);
    }
    EXPECT_EQ(paired, r.report.pairs_relaxed);
    EXPECT_EQ(strict, r.report.pairs_initial);
    Index unpaired_b = 0;
    for (const InterfaceChord& c : ic.b)
        unpaired_b += c.partner < 0;
    EXPECT_EQ(unpaired_b, (29 + 30) - (21 + 24));
}

// The report's qualities are those of the meshes: before, of each input; after, of each side's
// hexes in the output, including the ones outside the region matching changed. A plate 8 layers
// deep with one skewed hex near its bottom, far below the region: that hex is the plate's worst
// before and after.
TEST(Match, ReportedQualityIsThatOfTheMeshes) {
    HexMesh plate = block(21, 24, 8, 21, 24, 1, -8, 1);
    const Index skewed = 10 + 22 * (12 + 25 * 1); // node (10, 12) one layer above the bottom
    ASSERT_NEAR(plate.points[skewed].z, -7, 1e-12);
    plate.points[skewed].x += 0.5;
    plate.points[skewed].y += 0.4;
    const HexMesh stiffener = block(29, 30, 6, 21, 24, 1, 0, 2);
    const MatchResult r = match_interface(plate, stiffener, modify(Modify::a));
    ASSERT_TRUE(r.report.conforming);
    auto min_sj = [](const HexMesh& m, const std::vector<char>* origin, char side) {
        double mn = 2;
        for (Index h = 0; h < m.num_hexes(); ++h)
            if (!origin || (*origin)[h] == side)
                mn = std::min(mn, scaled_jacobian(m.corners(h)).value_or(-1.0));
        return mn;
    };
    const double plate_before = min_sj(plate, nullptr, 'A');
    EXPECT_GT(plate_before, 0.0);
    EXPECT_LT(plate_before, 0.5); // the skewed hex, worse than anything matching makes
    EXPECT_DOUBLE_EQ(r.report.before.min_a, plate_before);
    EXPECT_DOUBLE_EQ(r.report.before.min_b, min_sj(stiffener, nullptr, 'B'));
    EXPECT_DOUBLE_EQ(r.report.after.min_a, min_sj(r.mesh, &r.origin, 'A'));
    EXPECT_DOUBLE_EQ(r.report.after.min_b, min_sj(r.mesh, &r.origin, 'B'));
    EXPECT_DOUBLE_EQ(r.report.after.min_a, plate_before);
    EXPECT_DOUBLE_EQ(r.report.after.min_scaled_jacobian,
                     std::min(r.report.after.min_a, r.report.after.min_b));
}

// Table 2's fine stiffener: 2.3 : 1 (48 x 55 against 21 x 24), quality at least 0.4924, and
// exactly the 27 + 31 missing chords inserted (one of the plate's used to be extracted and
// inserted again, its partner beyond the relaxed pairing's reach).
TEST(Match, DensityRatioOf2Point3) {
    const HexMesh plate = io::read(resources / "plate-21x24.msh");
    const HexMesh fine = block(48, 55, 3, 21, 24, 1, 0, 2);
    const MatchResult r = match_interface(plate, fine, modify(Modify::a));
    ASSERT_TRUE(r.report.conforming);
    EXPECT_EQ(r.report.inserted_a, (48 - 21) + (55 - 24));
    EXPECT_EQ(r.report.extracted_a, 0);
    EXPECT_EQ(r.report.quads_after, 48 * 55);
    EXPECT_GE(r.report.after.min_scaled_jacobian, 0.4924);
    EXPECT_EQ(hex_positions(r.mesh, &r.origin, 'B'), hex_positions(fine, nullptr, 'B'));
    expect_conforming(r.mesh, 0.0, 21, 24);
    EXPECT_NEAR(volume(r.mesh), 21.0 * 24.0 * (4 + 3), 1e-10 * (21.0 * 24.0 * (4 + 3)));
}

// Same chord counts, different spacing (one side graded): the chords pair by the alignment,
// nodes move, and not a single sheet operation is done.
TEST(Match, SameChordCountsNeedOnlyNodeMoves) {
    const HexMesh a = block(12, 10, 3, 6, 5, 0.5, -1.5, 1);
    HexMesh b = block(12, 10, 3, 6, 5, 0.5, 0, 2);
    for (Vec3& p : b.points) { // graded in x and y, boundary kept
        p.x = 6 * std::pow(p.x / 6, 1.15);
        p.y = 5 * std::pow(p.y / 5, 0.9);
    }
    for (Modify which : {Modify::a, Modify::both}) {
        const MatchResult r = match_interface(a, b, modify(which));
        ASSERT_TRUE(r.report.conforming);
        EXPECT_EQ(r.report.pairs_relaxed, 22);
        EXPECT_EQ(sheet_operations(r.report), 0);
        EXPECT_TRUE(r.operations.empty());
        EXPECT_GT(r.report.nodes_moved_a, 0);
        EXPECT_EQ(r.report.after.elements, a.num_hexes() + b.num_hexes());
        expect_conforming(r.mesh, 0.0, 6, 5);
        EXPECT_NEAR(volume(r.mesh), 6.0 * 5.0 * 3.0, 1e-10 * (6.0 * 5.0 * 3.0));
        if (which == Modify::a) {
            EXPECT_EQ(r.report.nodes_moved_b, 0);
            EXPECT_EQ(hex_positions(r.mesh, &r.origin, 'B'), hex_positions(b, nullptr, 'B'));
        } else {
            EXPECT_GT(r.report.nodes_moved_b, 0); // both meet halfway
        }
    }
}

// A curved interface, z = 0.8 sin(pi x / 6), 12 x 10 against 17 x 13: B's nodes lie on the
// curve, and A's interface nodes are snapped onto them.
double sine(double x) {
    return 0.8 * std::sin(x / 6 * M_PI);
}

TEST(Match, CurvedInterface) {
    HexMesh a = block(12, 10, 4, 6, 5, 0.5, -2, 1);
    HexMesh b = block(17, 13, 3, 6, 5, 0.5, 0, 2);
    for (HexMesh* m : {&a, &b})
        for (Vec3& p : m->points)
            p.z += sine(p.x);
    const MatchResult r = match_interface(a, b, modify(Modify::a));
    ASSERT_TRUE(r.report.conforming);
    EXPECT_EQ(r.report.inserted_a, (17 - 12) + (13 - 10));
    EXPECT_EQ(r.report.quads_after, 17 * 13);
    EXPECT_GE(r.report.after.min_scaled_jacobian, 0.5);
    EXPECT_EQ(hex_positions(r.mesh, &r.origin, 'B'), hex_positions(b, nullptr, 'B'));
    expect_conforming(r.mesh, 0.0, 6, 5, sine);
    // The plate's interface moved onto B's discretisation of the curve: its volume changes by
    // no more than the difference between the two bilinear approximations.
    EXPECT_NEAR(volume(r.mesh), volume(a) + volume(b), 1e-3 * volume(r.mesh));
}

// ---- a curved interface made with Gmsh ------------------------------------------------------

// resources/shell-*.geo: sectors of cylindrical shells that meet on the patch r = 2, theta 0 to
// 90 degrees, z 0 to 3, whose nodes Gmsh put on the cylinder.
double radius(Vec3 p) {
    return std::hypot(p.x, p.y);
}
const InterfaceShape cylinder{
    [](Vec3 p) { return std::abs(radius(p) - 2) < 1e-9; },
    [](Vec3 c) { return c.x > 1e-9 && c.y > 1e-9 && c.z > 1e-9 && c.z < 3 - 1e-9; }};
const double cylinder_area = 0.5 * M_PI * 2 * 3;

// The nodes the output's A and B hexes share: the interface, merged.
std::vector<Vec3> merged_interface(const MatchResult& r) {
    std::vector<char> in_a(r.mesh.num_points(), 0), in_b(r.mesh.num_points(), 0);
    for (Index h = 0; h < r.mesh.num_hexes(); ++h)
        for (Index v : r.mesh.hexes[h])
            (r.origin[h] == 'A' ? in_a : in_b)[v] = 1;
    std::vector<Vec3> out;
    for (Index v = 0; v < r.mesh.num_points(); ++v)
        if (in_a[v] && in_b[v])
            out.push_back(r.mesh.points[v]);
    return out;
}

// What a match onto shell-b (17 x 13 quads on the interface, only A changing) must be: B as it
// was, conforming, the interface B's 18 x 14 nodes on the cylinder, and the volume changed by no
// more than the interface's area times beta (A's quads, cutting across the curve, moved onto B's).
void expect_took_the_shell(const MatchResult& r, const HexMesh& a, const HexMesh& b) {
    EXPECT_EQ(r.report.quads_after, 17 * 13);
    EXPECT_EQ(r.report.after.elements_b, b.num_hexes());
    EXPECT_EQ(hex_positions(r.mesh, &r.origin, 'B'), hex_positions(b, nullptr, 'B'));
    expect_conforming(r.mesh, cylinder);
    const auto nodes = merged_interface(r);
    EXPECT_EQ(nodes.size(), 18u * 14u);
    for (Vec3 p : nodes)
        EXPECT_NEAR(radius(p), 2.0, 1e-12);
    EXPECT_NEAR(volume(r.mesh), volume(a) + volume(b), cylinder_area * r.report.beta);
}

// Mapped on both sides, 12 x 10 quads against 17 x 13: as on the flat plate, exactly the
// missing 5 + 3 chords are inserted (the shell 6 layers deep: from pillows of strips), and the
// quality is at least the paper's 0.5872 for its mapped pair (Table 2).
TEST(Match, CurvedShellsFromGmshGetExactlyTheMissingChords) {
    const HexMesh a = io::read(resources / "shell-mapped-a.msh");
    const HexMesh b = io::read(resources / "shell-b.msh");
    const MatchResult r = match_interface(a, b, modify(Modify::a));
    ASSERT_TRUE(r.report.conforming);
    EXPECT_EQ(r.report.chords_a, 12 + 10);
    EXPECT_EQ(r.report.chords_b, 17 + 13);
    EXPECT_EQ(r.report.inserted_a, (17 - 12) + (13 - 10));
    EXPECT_EQ(r.report.extracted_a, 0);
    EXPECT_GE(r.report.after.min_scaled_jacobian, 0.5872);
    expect_took_the_shell(r, a, b);
}

// A coarse paved patch of the cylinder (quads of about 0.5) against the mapped 17 x 13 one: flat
// quads cut across the curve, and B's nodes lie up to 0.025 from A's quads, more than the beta
// derived for flat surfaces (0.1 h, 0.023). Beta then allows for both meshes' sags (0.054),
// and the pair is matched with the defaults, at least at the paper's 0.5335 for paved against
// mapped (Table 1). With a beta below the gap given, the meshes are refused as apart.
TEST(Match, APavedPatchOfACylinderCoincidesWithAFinerMeshOfItWithinTheirSags) {
    const HexMesh a = io::read(resources / "shell-paved-a.msh");
    const HexMesh b = io::read(resources / "shell-b.msh");
    const MatchResult r = match_interface(a, b, MatchOptions{});
    ASSERT_TRUE(r.report.conforming);
    EXPECT_GT(r.report.beta, 0.025);
    EXPECT_LT(r.report.beta, 0.1); // (the sags, not a gap of any size)
    EXPECT_GE(r.report.after.min_scaled_jacobian, 0.5335);
    expect_took_the_shell(r, a, b);
    MatchOptions tight;
    tight.beta = 0.02;
    try {
        (void)match_interface(a, b, tight);
        ADD_FAILURE() << "matched with beta 0.02";
    } catch (const MatchError& e) {
        EXPECT_NE(std::string(e.what()).find("the surfaces do not coincide"), std::string::npos)
            << e.what();
    }
}

// With --modify b the plate (A) is the one left exactly as it was.
TEST(Match, ModifyBLeavesAUntouched) {
    const HexMesh plate = block(21, 24, 2, 21, 24, 1, -2, 1);
    const HexMesh stiffener = block(16, 18, 2, 21, 24, 1, 0, 2);
    const MatchResult r = match_interface(plate, stiffener, modify(Modify::b));
    ASSERT_TRUE(r.report.conforming);
    EXPECT_EQ(r.report.quads_after, 21 * 24);
    EXPECT_EQ(r.report.inserted_b, (21 - 16) + (24 - 18));
    EXPECT_EQ(r.report.extracted_b, 0);
    EXPECT_EQ(r.report.inserted_a + r.report.extracted_a, 0);
    EXPECT_EQ(hex_positions(r.mesh, &r.origin, 'A'), hex_positions(plate, nullptr, 'A'));
    expect_conforming(r.mesh, 0.0, 21, 24);
}

// The side that may not change comes first in the output and exactly as it was: its nodes and
// hexes keep their numbers (loads and constraints given by id still apply), whichever it is.
TEST(Match, TheSideThatMayNotChangeComesFirstWithItsNumbers) {
    const HexMesh plate = block(21, 24, 2, 21, 24, 1, -2, 1);
    const HexMesh stiffener = block(16, 18, 2, 21, 24, 1, 0, 2);
    for (Modify which : {Modify::b, Modify::a}) {
        const MatchResult r = match_interface(plate, stiffener, modify(which));
        ASSERT_TRUE(r.report.conforming);
        const HexMesh& fixed = which == Modify::b ? plate : stiffener;
        const char name = which == Modify::b ? 'A' : 'B';
        ASSERT_GT(r.mesh.num_hexes(), fixed.num_hexes());
        for (Index v = 0; v < fixed.num_points(); ++v)
            ASSERT_EQ(r.mesh.points[v], fixed.points[v]) << name << " node " << v;
        for (Index h = 0; h < fixed.num_hexes(); ++h) {
            ASSERT_EQ(r.mesh.hexes[h], fixed.hexes[h]) << name << " hex " << h;
            ASSERT_EQ(r.mesh.block[h], fixed.block[h]) << name << " hex " << h;
            ASSERT_EQ(r.origin[h], name) << h;
            ASSERT_EQ(r.modified[h], 0) << h;
        }
        for (Index h = fixed.num_hexes(); h < r.mesh.num_hexes(); ++h)
            ASSERT_NE(r.origin[h], name) << h;
        expect_conforming(r.mesh, 0.0, 21, 24);
    }
}

// Without copying the side that may not change (MatchOptions::copy_kept_side false), the result
// is the same mesh: that input, then result.mesh, whose ids count on from the input's. joined()
// makes exactly the mesh a copying match makes, and the counts and reports agree.
TEST(Match, TheSideKeptCanBeLeftOutOfTheResultAndJoinedToItAfter) {
    const HexMesh plate = block(21, 24, 2, 21, 24, 1, -2, 1);
    const HexMesh stiffener = block(16, 18, 2, 21, 24, 1, 0, 2);
    for (Modify which : {Modify::b, Modify::a}) {
        const HexMesh& fixed = which == Modify::b ? plate : stiffener;
        const MatchResult copied = match_interface(plate, stiffener, modify(which));
        MatchOptions o = modify(which);
        o.copy_kept_side = false;
        const MatchResult r = match_interface(plate, stiffener, o);
        ASSERT_TRUE(r.report.conforming);
        EXPECT_EQ(copied.left_out, nullptr);
        ASSERT_EQ(r.left_out, &fixed);
        EXPECT_EQ(r.mesh.num_points(), copied.mesh.num_points() - fixed.num_points());
        EXPECT_EQ(r.mesh.num_hexes(), copied.mesh.num_hexes() - fixed.num_hexes());
        ASSERT_EQ(r.origin.size(), static_cast<std::size_t>(r.mesh.num_hexes()));
        EXPECT_TRUE(std::equal(r.origin.begin(), r.origin.end(),
                               copied.origin.begin() + fixed.num_hexes()));
        EXPECT_TRUE(std::equal(r.modified.begin(), r.modified.end(),
                               copied.modified.begin() + fixed.num_hexes()));
        const HexMesh whole = joined(r);
        EXPECT_TRUE(std::equal(whole.points.begin(), whole.points.end(), copied.mesh.points.begin(),
                               copied.mesh.points.end()));
        EXPECT_TRUE(std::equal(whole.hexes.begin(), whole.hexes.end(), copied.mesh.hexes.begin(),
                               copied.mesh.hexes.end()));
        EXPECT_TRUE(std::equal(whole.block.begin(), whole.block.end(), copied.mesh.block.begin(),
                               copied.mesh.block.end()));
        ASSERT_EQ(whole.surface_quads.size(), copied.mesh.surface_quads.size());
        for (std::size_t q = 0; q < whole.surface_quads.size(); ++q) {
            EXPECT_EQ(whole.surface_quads[q].nodes, copied.mesh.surface_quads[q].nodes) << q;
            EXPECT_EQ(whole.surface_quads[q].surface, copied.mesh.surface_quads[q].surface) << q;
        }
        EXPECT_EQ(whole.block_names, copied.mesh.block_names);
        EXPECT_EQ(whole.surface_names, copied.mesh.surface_names);
        EXPECT_EQ(r.report.after.elements, copied.report.after.elements);
        EXPECT_EQ(r.report.after.elements_a, copied.report.after.elements_a);
        EXPECT_EQ(r.report.after.elements_b, copied.report.after.elements_b);
        EXPECT_EQ(r.report.after.min_scaled_jacobian, copied.report.after.min_scaled_jacobian);
        expect_conforming(whole, 0.0, 21, 24);
    }
    // Two blocks of one model are always copied: their meshes are match_blocks()'s own.
    HexMesh model = plate;
    const Index base = model.num_points();
    model.points.insert(model.points.end(), stiffener.points.begin(), stiffener.points.end());
    for (Hex x : stiffener.hexes) {
        for (Index& v : x)
            v += base;
        model.add_hex(x, 2);
    }
    model.surface_quads.clear();
    MatchOptions o = modify(Modify::b);
    o.copy_kept_side = false;
    const MatchResult blocks = match_blocks(model, 1, 2, o);
    EXPECT_EQ(blocks.left_out, nullptr);
    EXPECT_EQ(blocks.mesh.num_hexes(), blocks.report.after.elements);
}

// Two blocks of one model, and the interface found without naming it.
TEST(Match, TwoBlocksOfOneModel) {
    HexMesh model = block(8, 8, 2, 4, 4, 0.5, -1, 7);
    const HexMesh top = block(6, 6, 2, 4, 4, 0.5, 0, 9);
    const Index base = model.num_points();
    for (const Vec3& p : top.points)
        model.points.push_back(p);
    for (Index h = 0; h < top.num_hexes(); ++h) {
        Hex x = top.hexes[h];
        for (Index& v : x)
            v += base;
        model.add_hex(x, 9);
    }
    model.surface_quads.clear(); // no tags: surfaces come from feature angles
    const MatchResult r = match_blocks(model, 7, 9, modify(Modify::both));
    ASSERT_TRUE(r.report.conforming);
    EXPECT_EQ(r.report.quads_after, 8 * 8);
    expect_conforming(r.mesh, 0.0, 4, 4);
    EXPECT_NEAR(volume(r.mesh), 4.0 * 4.0 * 2.0, 1e-10 * (4.0 * 4.0 * 2.0));
    std::set<std::int32_t> blocks(r.mesh.block.begin(), r.mesh.block.end());
    EXPECT_EQ(blocks, (std::set<std::int32_t>{7, 9}));
}

// ---- B made ahead (prepare_b) ---------------------------------------------------------------

// B's checks, region and measures made before A is there (as the CLI does while A is still
// being read) change nothing in the result, whichever side may change; a B made with other
// options is not used.
TEST(Match, BPreparedAheadGivesExactlyTheSameMatch) {
    const HexMesh a = block(10, 10, 2, 5, 5, 0.5, -1, 1);
    // B 8 layers deep, deeper than its region, its inside nodes moved a little, most in the
    // deepest layers: its worst hex lies outside the region.
    HexMesh b = block(14, 13, 8, 5, 5, 0.5, 0, 2);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> d(-1, 1);
    for (Vec3& p : b.points)
        if (p.x > 1e-9 && p.x < 5 - 1e-9 && p.y > 1e-9 && p.y < 5 - 1e-9 && p.z > 1e-9 &&
            p.z < 4 - 1e-9) {
            const double amount = p.z > 3.2 ? 0.08 : 0.03;
            p = p + amount * Vec3{d(rng), d(rng), d(rng)};
        }
    MatchOptions given;
    given.surface_a = "6";
    given.surface_b = "5";
    for (Modify which : {Modify::a, Modify::b, Modify::both}) {
        MatchOptions o = given;
        o.modify = which;
        const MatchResult plain = match_interface(a, b, o);
        const MatchResult ahead = match_interface(a, b, o, prepare_b(b, o));
        MatchOptions deeper = o;
        deeper.depth = 3;
        const MatchResult other = match_interface(a, b, o, prepare_b(b, deeper));
        for (const MatchResult* r : {&ahead, &other}) {
            EXPECT_TRUE(r->mesh.points == plain.mesh.points) << modify_name(which);
            EXPECT_TRUE(r->mesh.hexes == plain.mesh.hexes) << modify_name(which);
            EXPECT_EQ(r->operations.size(), plain.operations.size());
            EXPECT_EQ(r->report.before.min_scaled_jacobian,
                      plain.report.before.min_scaled_jacobian);
            EXPECT_EQ(r->report.after.min_scaled_jacobian, plain.report.after.min_scaled_jacobian);
        }
        EXPECT_GT(plain.operations.size(), 0u); // (chords were inserted: 14 x 13 against 10 x 10)
    }
}

// What preparing B finds wrong is raised by match_interface, as it would have been: after A's
// own errors of the same step, and with the same message.
TEST(Match, BPreparedAheadRaisesItsErrorsWhereTheyWouldHaveBeen) {
    const HexMesh a = block(4, 4, 2, 2, 2, 0.5, -1, 1);
    HexMesh b = block(6, 6, 2, 2, 2, 0.5, 0, 2);
    auto error_of = [](const std::function<void()>& run) -> std::string {
        try {
            run();
        } catch (const std::exception& e) {
            return e.what();
        }
        return "";
    };
    MatchOptions o;
    o.surface_a = "6";
    o.surface_b = "no-such-surface";
    auto same_error = [&](const HexMesh& with_b, const MatchOptions& opt) {
        PreparedSide ready;
        EXPECT_NO_THROW(ready = prepare_b(with_b, opt));
        const std::string plain = error_of([&] { match_interface(a, with_b, opt); });
        const std::string ahead =
            error_of([&] { match_interface(a, with_b, opt, std::move(ready)); });
        EXPECT_FALSE(plain.empty());
        EXPECT_EQ(ahead, plain);
        return plain;
    };
    EXPECT_NE(same_error(b, o).find("no-such-surface"), std::string::npos);
    o.surface_a = "no-such-surface-either"; // both wrong: A's is the one given
    EXPECT_NE(same_error(b, o).find("no-such-surface-either"), std::string::npos);
    o.surface_a = "6";
    o.surface_b = "5";
    std::swap(b.hexes[7][0], b.hexes[7][6]); // an inverted hex of B, in its region
    EXPECT_NE(same_error(b, o).find("B has 1 inverted or degenerate hex(es)"), std::string::npos);
}

// ---- what is refused -----------------------------------------------------------------------

// 4.1: the interfaces must have corresponding corners within beta. An interface whose footprints
// differ cannot be matched (MatchError: exit 3), and the refusal says which corner and how far.
TEST(Match, DifferentBoundariesAreRefusedNamingTheCorner) {
    const HexMesh a = block(10, 10, 2, 5, 5, 0.5, -1, 1);
    const HexMesh b = block(10, 12, 2, 5, 6, 0.5, 0, 2); // one side 1 longer
    MatchOptions o;
    o.surface_a = "6";
    o.surface_b = "5";
    try {
        match_interface(a, b, o);
        FAIL() << "different interfaces were matched";
    } catch (const MatchError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("has a corner at (5, 5, 0)"), std::string::npos) << what;
        EXPECT_NE(what.find("nearest: 1)"), std::string::npos) << what;
        EXPECT_NE(what.find("4.1"), std::string::npos) << what;
        EXPECT_TRUE(e.report().unmatched.empty());
        // Deeper or with one side only, the footprints differ just the same: no retry.
        EXPECT_EQ(e.report().attempts.size(), 1u);
    }
}

// Two blocks 3 apart: nothing to match (exit 3), and the refusal gives the gap and the two
// surfaces that face each other across it.
TEST(Match, SurfacesThatDoNotTouchAreRefusedWithTheGap) {
    const HexMesh a = block(4, 4, 2, 2, 2, 0.5, -1, 1); // top at z = 0
    const HexMesh b = block(4, 4, 2, 2, 2, 0.5, 3, 2);  // bottom at z = 3
    try {
        match_interface(a, b);
        FAIL() << "blocks 3 apart were matched";
    } catch (const MatchError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("do not touch"), std::string::npos) << what;
        EXPECT_NE(what.find("A's surface 6 'zmax' and B's surface 5 'zmin', are 3 apart"),
                  std::string::npos)
            << what;
    }
}

// An inverted hex in an input is refused before anything is done, by its id.
TEST(Match, InvertedInputHexesAreRefusedByTheirIds) {
    HexMesh a = block(4, 4, 2, 2, 2, 0.5, -1, 1);
    const HexMesh b = block(6, 6, 2, 2, 2, 0.5, 0, 2);
    std::swap(a.hexes[5][0], a.hexes[5][6]); // corner 0 and 6 exchanged: tangled
    try {
        match_interface(a, b);
        FAIL() << "a tangled mesh was matched";
    } catch (const MatchError&) {
        FAIL() << "refused as unmatchable instead of invalid";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("A has 1 inverted or degenerate hex(es)"), std::string::npos) << what;
        EXPECT_NE(what.find("hex 5."), std::string::npos) << what;
    }
}

// Far from the interface, an inverted hex is looked for while matching runs; it is still what
// is reported, also when the interface could not have been matched anyway.
TEST(Match, InvertedHexFarFromTheInterfaceIsRefusedAsInvalidInput) {
    HexMesh a = block(6, 6, 12, 6, 6, 0.5, -6, 1);
    const HexMesh b = block(9, 9, 2, 6, 6, 0.5, 0, 2);
    std::swap(a.hexes[3][0], a.hexes[3][6]); // in the bottom layer, 12 layers down
    for (int limit : {0, 1}) { // no limit: B's chords could be inserted; 1: they could not
        MatchOptions o = modify(Modify::a);
        o.max_operations = limit;
        try {
            match_interface(a, b, o);
            FAIL() << "a tangled mesh was matched";
        } catch (const MatchError&) {
            FAIL() << "refused as unmatchable instead of invalid (limit " << limit << ")";
        } catch (const InputError& e) {
            const std::string what = e.what();
            EXPECT_NE(what.find("A has 1 inverted or degenerate hex(es)"), std::string::npos)
                << what;
            EXPECT_NE(what.find("hex 3."), std::string::npos) << what;
        }
    }
}

TEST(Match, UnknownSurfaceNameIsRefusedListingTheSurfaces) {
    const HexMesh a = block(4, 4, 2, 2, 2, 0.5, -1, 1);
    const HexMesh b = block(4, 4, 2, 2, 2, 0.5, 0, 2);
    MatchOptions o;
    o.surface_a = "no-such-surface";
    try {
        match_interface(a, b, o);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("zmax"), std::string::npos) << e.what();
    }
}

// A matching that needs more operations than allowed stops with the unpaired chords listed.
TEST(Match, OperationLimitReportsTheUnpairedChords) {
    const HexMesh a = block(6, 6, 4, 6, 6, 0.5, -2, 1);
    const HexMesh b = block(9, 9, 2, 6, 6, 0.5, 0, 2);
    MatchOptions o = modify(Modify::a);
    o.max_operations = 1;
    try {
        match_interface(a, b, o);
        FAIL() << "matched within one operation";
    } catch (const MatchError& e) {
        EXPECT_FALSE(e.report().conforming);
        EXPECT_FALSE(e.report().unmatched.empty());
        for (const auto& u : e.report().unmatched) {
            EXPECT_FALSE(u.polyline.empty());
            EXPECT_FALSE(u.reason.empty());
        }
        EXPECT_EQ(e.operations().size(), 1u);
    }
}

} // namespace
