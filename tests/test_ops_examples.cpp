// The operators on the Section 5.1 example (a paved sweep, resources/paved-a.msh): every sheet
// can be diced; every sheet is either extracted into a valid mesh or refused, and a refusal
// leaves the mesh exactly as it was; pillowing face-connected blobs of 30 hexes gives a valid
// mesh (or is refused when the blob touches itself at a node), and extracting the pillow gives
// back the original hexes.
#include "hexdual/io.hpp"
#include "hexdual/ops/dice.hpp"
#include "hexdual/ops/extract.hpp"
#include "hexdual/ops/pillow.hpp"

#include "ops_support.hpp"

#include <deque>
#include <set>

using namespace hexdual;
using namespace hexdual::testing;

namespace {

const HexMesh& paved() {
    static const HexMesh m = io::read(std::string(HEXDUAL_RESOURCES) + "/paved-a.msh");
    return m;
}

// One edge of every sheet.
std::vector<std::array<Index, 2>> sheet_edges(const HexMesh& mesh) {
    const Topology t(mesh);
    const SheetSet ss = all_sheets(t);
    std::vector<Index> first(ss.count, -1);
    for (Index e = 0; e < t.num_edges(); ++e)
        if (first[ss.edge_sheet[e]] < 0)
            first[ss.edge_sheet[e]] = e;
    std::vector<std::array<Index, 2>> out;
    for (Index e : first)
        out.push_back(t.edge_nodes(e));
    return out;
}

} // namespace

TEST(OpsOnPavedExample, EverySheetDicesIntoAValidMeshWithOneMoreSheet) {
    const auto before = snapshot(EditableMesh(paved()));
    for (const auto& [a, b] : sheet_edges(paved())) {
        EditableMesh m(paved());
        const auto r = ops::dice_sheet(m, a, b, 2);
        ASSERT_TRUE(r) << r.refusal->reason;
        const auto s = snapshot(m);
        EXPECT_VALID(s);
        EXPECT_EQ(s.sheets, before.sheets + 1) << "edge " << a << "-" << b;
        EXPECT_EQ(s.hexes, before.hexes + static_cast<Index>(r.created_hexes.size()));
    }
}

TEST(OpsOnPavedExample, EverySheetIsExtractedValidlyOrRefusedWithTheMeshUntouched) {
    const auto before = snapshot(EditableMesh(paved()));
    int extracted = 0, refused = 0;
    for (const auto& [a, b] : sheet_edges(paved())) {
        EditableMesh m(paved());
        const auto r = ops::extract_sheet(m, a, b);
        const auto s = snapshot(m);
        if (r) {
            ++extracted;
            EXPECT_VALID(s);
            EXPECT_EQ(s.sheets, before.sheets - 1) << "edge " << a << "-" << b;
        } else {
            ++refused;
            EXPECT_FALSE(r.refusal->reason.empty());
            EXPECT_EQ(s.mesh.points, before.mesh.points);
            EXPECT_EQ(hex_set(s.mesh), hex_set(before.mesh));
        }
    }
    EXPECT_EQ(extracted + refused, before.sheets);
    EXPECT_GT(extracted, before.sheets / 2);
}

TEST(OpsOnPavedExample, PillowingBlobsIsValidAndExtractingThePillowRestoresTheHexes) {
    const HexMesh& mesh = paved();
    const Topology t(mesh);
    const auto before = hex_set(mesh);
    int pillowed = 0;
    for (int seed = 0; seed < 12; ++seed) {
        std::set<Index> blob;
        std::deque<Index> queue{(seed * 197) % mesh.num_hexes()};
        while (!queue.empty() && blob.size() < 30) {
            const Index h = queue.front();
            queue.pop_front();
            if (!blob.insert(h).second)
                continue;
            for (Index f : t.hex_quads(h))
                for (const auto& s : t.quad_hexes(f))
                    if (s.hex >= 0 && !blob.count(s.hex))
                        queue.push_back(s.hex);
        }
        EditableMesh m(mesh);
        const auto r = ops::pillow(m, {blob.begin(), blob.end()});
        if (!r) {
            EXPECT_NE(r.refusal->reason.find("not well connected"), std::string::npos)
                << r.refusal->reason;
            EXPECT_FALSE(r.refusal->elements.empty());
            continue;
        }
        ++pillowed;
        EXPECT_VALID(snapshot(m));
        const auto x = ops::extract_sheet(m, r.sheet_edge[0], r.sheet_edge[1]);
        ASSERT_TRUE(x) << x.refusal->reason;
        EXPECT_EQ(hex_set(snapshot(m).mesh), before);
    }
    EXPECT_GT(pillowed, 6);
}
