// The bundled examples (resources/, paper Sections 5.1 and 5.2) in every format: counts must
// equal what the paper's definitions give for a swept or mapped block, computed here without
// the library's dual code.
#include "hexdual/io.hpp"
#include "hexdual/summary.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <map>
#include <numeric>
#include <set>

using namespace hexdual;
namespace fs = std::filesystem;

namespace {

const fs::path resources = HEXDUAL_RESOURCES;

struct Expected {
    Index nodes, hexes, sheets, columns;
    std::map<std::int32_t, Index> interface_chords; // surface id -> chords
};

// Chords of a quad surface counted by brute force: edges keyed by node pairs, opposite edges
// of each quad joined.
Index count_chords(const std::vector<Quad>& quads) {
    std::map<std::pair<Index, Index>, Index> edge_id;
    std::vector<Index> parent;
    auto id = [&](Index a, Index b) {
        auto key = std::minmax(a, b);
        auto [it, fresh] = edge_id.try_emplace({key.first, key.second}, Index(parent.size()));
        if (fresh)
            parent.push_back(it->second);
        return it->second;
    };
    std::function<Index(Index)> find = [&](Index x) {
        return parent[x] == x ? x : parent[x] = find(parent[x]);
    };
    for (const auto& q : quads)
        for (int k = 0; k < 2; ++k) {
            const Index a = find(id(q[k], q[k + 1])), b = find(id(q[k + 2], q[(k + 3) % 4]));
            parent[a] = b;
        }
    std::set<Index> roots;
    for (Index e = 0; e < static_cast<Index>(parent.size()); ++e)
        roots.insert(find(e));
    return static_cast<Index>(roots.size());
}

std::vector<Quad> quads_of(const HexMesh& m, std::int32_t surface) {
    std::vector<Quad> r;
    for (const auto& q : m.surface_quads)
        if (q.surface == surface)
            r.push_back(q.nodes);
    return r;
}

// A block swept L layers from a source face of F quads, V nodes and C chords has F*L hexes,
// V*(L+1) nodes, C+L sheets and F+C*L columns.
Expected swept(const HexMesh& m, std::int32_t source, Index layers) {
    const auto quads = quads_of(m, source);
    std::set<Index> nodes;
    for (const auto& q : quads)
        nodes.insert(q.begin(), q.end());
    const Index F = static_cast<Index>(quads.size()), V = static_cast<Index>(nodes.size());
    const Index C = count_chords(quads);
    return {V * (layers + 1), F * layers, C + layers, F + C * layers, {{source, C}}};
}

Expected mapped(Index nx, Index ny, Index nz) {
    return {(nx + 1) * (ny + 1) * (nz + 1),
            nx * ny * nz,
            nx + ny + nz,
            nx * ny + ny * nz + nx * nz,
            {{1, nx + ny}}};
}

void expect_counts(const MeshSummary& s, const Expected& want, const std::string& what) {
    EXPECT_EQ(s.nodes, want.nodes) << what;
    EXPECT_EQ(s.hexes, want.hexes) << what;
    EXPECT_EQ(s.sheets, want.sheets) << what;
    EXPECT_EQ(s.columns, want.columns) << what;
    EXPECT_EQ(s.self_intersecting_sheets, 0) << what;
    EXPECT_EQ(s.self_touching_sheets, 0) << what;
    EXPECT_TRUE(s.problems.empty()) << what;
    EXPECT_EQ(s.surfaces.size(), 6u) << what;
    for (const auto& [id, chords] : want.interface_chords) {
        auto it = std::find_if(s.surfaces.begin(), s.surfaces.end(),
                               [&](const SurfaceSummary& x) { return x.id == id; });
        ASSERT_NE(it, s.surfaces.end()) << what;
        EXPECT_EQ(it->chords, chords) << what;
        EXPECT_EQ(it->name, "interface") << what;
    }
}

struct Example {
    const char* file;
    Expected (*expected)(const HexMesh&);
    friend void PrintTo(const Example& e, std::ostream* os) { *os << e.file; }
};

const Example examples[] = {
    {"paved-a.msh", [](const HexMesh& m) { return swept(m, 1, 8); }},
    {"mapped-b.msh", [](const HexMesh&) { return mapped(15, 15, 8); }},
    {"plate-21x24.msh", [](const HexMesh&) { return mapped(21, 24, 4); }},
    {"stiffener-29x30.msh", [](const HexMesh&) { return mapped(29, 30, 6); }},
};

} // namespace

class ExampleMesh : public ::testing::TestWithParam<Example> {};

TEST_P(ExampleMesh, ExactCountsInEveryFormat) {
    const Example ex = GetParam();
    const HexMesh original = io::read(resources / ex.file);
    const Expected want = ex.expected(original);
    expect_counts(summarize(original), want, ex.file);
    const fs::path dir = fs::temp_directory_path() / ("hexdual-examples-" + std::string(ex.file));
    fs::create_directories(dir);
    for (const char* ext : {".vtu", ".vtk", ".exo", ".msh"}) {
        const fs::path f = dir / (std::string("copy") + ext);
        io::write(original, f);
        expect_counts(summarize(io::read(f)), want, std::string(ex.file) + " as " + ext);
    }
    fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Resources, ExampleMesh, ::testing::ValuesIn(examples), [](const auto& p) {
    std::string n = p.param.file;
    n = n.substr(0, n.find('.'));
    std::replace(n.begin(), n.end(), '-', '_');
    return n;
});

TEST(ExampleMesh, GmshWrittenVtkOfThePavedBlockReadsLikeItsMsh) {
    const MeshSummary from_vtk = summarize(io::read(resources / "paved-a.vtk"));
    const MeshSummary from_msh = summarize(io::read(resources / "paved-a.msh"));
    EXPECT_EQ(from_vtk.hexes, from_msh.hexes);
    EXPECT_EQ(from_vtk.sheets, from_msh.sheets);
    EXPECT_EQ(from_vtk.columns, from_msh.columns);
    ASSERT_EQ(from_vtk.surfaces.size(), from_msh.surfaces.size());
    for (std::size_t i = 0; i < from_vtk.surfaces.size(); ++i)
        EXPECT_EQ(from_vtk.surfaces[i].chords, from_msh.surfaces[i].chords);
}

TEST(ExampleMesh, PavedInterfaceIsUnstructuredAndMappedIsNot) {
    // The point of Section 5.1: A's interface is paved (irregular nodes), B's is mapped.
    auto irregular_nodes = [](const HexMesh& m) {
        std::map<Index, int> valence;
        for (const auto& q : m.surface_quads)
            if (q.surface == 1)
                for (Index v : q.nodes)
                    ++valence[v];
        int irregular = 0;
        for (const auto& [v, n] : valence)
            irregular += n != 4 && n != 2 && n != 1;
        return irregular;
    };
    EXPECT_GT(irregular_nodes(io::read(resources / "paved-a.msh")), 10);
    EXPECT_EQ(irregular_nodes(io::read(resources / "mapped-b.msh")), 0);
}
