// Invariants under load (issue #6): 3,000 seeded random operations (pillow, dice, extract,
// collapse, inflate, smooth) in sequences on small grids. After every operation the mesh is
// valid and the editor's incidences agree with its hexes; a refused operation leaves the mesh
// exactly as it was; and every time a set is inflated and its new sheets extracted, each
// extraction succeeds and gives back the same hexes.
#include "hexdual/hex_tables.hpp"
#include "hexdual/ops/collapse.hpp"
#include "hexdual/ops/dice.hpp"
#include "hexdual/ops/extract.hpp"
#include "hexdual/ops/inflate.hpp"
#include "hexdual/ops/pillow.hpp"
#include "hexdual/smooth.hpp"

#include "ops_support.hpp"

#include <deque>
#include <random>
#include <set>

using namespace hexdual;
using namespace hexdual::testing;

namespace {

bool incidences_agree(const EditableMesh& m) {
    for (Index v = 0; v < m.num_nodes(); ++v)
        for (Index h : m.hexes_of_node(v))
            if (!m.alive(h) || m.local_corner(h, v) < 0)
                return false;
    for (Index h = 0; h < m.num_hex_slots(); ++h)
        if (m.alive(h))
            for (Index v : m.hex(h)) {
                const auto& l = m.hexes_of_node(v);
                if (std::find(l.begin(), l.end(), h) == l.end())
                    return false;
            }
    return true;
}

// A face-connected blob of up to `size` live hexes grown from h.
std::set<Index> blob(const EditableMesh& m, Index h, std::size_t size) {
    std::set<Index> out;
    std::deque<Index> queue{h};
    while (!queue.empty() && out.size() < size) {
        const Index x = queue.front();
        queue.pop_front();
        if (!out.insert(x).second)
            continue;
        for (int f = 0; f < 6; ++f)
            for (Index o : m.hexes_of_face(m.face_nodes(x, f)))
                if (!out.count(o))
                    queue.push_back(o);
    }
    return out;
}

} // namespace

TEST(RandomOperators, EveryResultIsValidAndEveryRefusalChangesNothing) {
    int applied = 0, refused = 0, restored = 0;
    for (unsigned run = 0; run < 120; ++run) { // 3,000 operations

        std::mt19937 rng(run);
        auto pick = [&](std::size_t n) { return static_cast<int>(rng() % n); };
        const Index nx = 2 + pick(4), ny = 2 + pick(4), nz = 1 + pick(4); // in this order
        EditableMesh m(make_grid(nx, ny, nz));
        for (int step = 0; step < 25; ++step) {
            std::vector<Index> live;
            for (Index h = 0; h < m.num_hex_slots(); ++h)
                if (m.alive(h))
                    live.push_back(h);
            if (live.empty())
                break;
            const Index h = live[pick(live.size())];
            const Hex hx = m.hex(h);
            const Snapshot before = snapshot(m);
            const int op = pick(6);
            EditResult r;
            const auto e = hex::edges[pick(12)];
            switch (op) {
            case 0:
                r = ops::extract_sheet(m, hx[e[0]], hx[e[1]]);
                break;
            case 1:
                r = ops::dice_sheet(m, hx[e[0]], hx[e[1]], 2 + pick(2));
                break;
            case 2: {
                const auto b = blob(m, h, 1 + pick(8));
                r = ops::pillow(m, {b.begin(), b.end()});
                break;
            }
            case 3: {
                const Quad q = m.face_nodes(h, pick(6));
                const int d = pick(2);
                r = ops::collapse_column(m, q, q[d], q[d + 2]);
                break;
            }
            case 4: {
                const auto rep = smooth(m, {hx.begin(), hx.end()});
                EXPECT_GE(rep.min_after, rep.min_before);
                break;
            }
            default: {
                // The faces around a blob: a manifold quad set, inflated like a pillow.
                const auto b = blob(m, h, 1 + pick(8));
                std::vector<Quad> quads;
                for (Index x : b)
                    for (int f = 0; f < 6; ++f) {
                        const Quad q = m.face_nodes(x, f);
                        for (Index o : m.hexes_of_face(q))
                            if (o != x && !b.count(o))
                                quads.push_back(q);
                    }
                if (quads.empty())
                    continue;
                r = ops::inflate_sheet(m, quads);
                if (r && pick(2) == 0) {
                    // The set may inflate into several sheets (a T makes two): extract each,
                    // through the thickness edge (corners 0-4) of a new hex still alive.
                    // Every time: each extraction succeeds and the hexes are the old ones.
                    for (Index c : r.created_hexes) {
                        if (!m.alive(c))
                            continue;
                        const EditResult x = ops::extract_sheet(m, m.hex(c)[0], m.hex(c)[4]);
                        ASSERT_TRUE(x)
                            << "run " << run << " step " << step
                            << ": the inflated sheet could not be extracted: " << x.refusal->reason;
                    }
                    ++restored;
                    EXPECT_EQ(hex_set(snapshot(m).mesh), hex_set(before.mesh))
                        << "run " << run << " step " << step;
                }
                break;
            }
            }
            const Snapshot after = snapshot(m);
            ASSERT_TRUE(after.problems.empty()) << "run " << run << " step " << step << " op " << op
                                                << ": " << problems_text(after);
            ASSERT_TRUE(incidences_agree(m)) << "run " << run << " step " << step;
            if (r) {
                ++applied;
            } else {
                ++refused;
                ASSERT_EQ(after.mesh.points, before.mesh.points) << "run " << run;
                ASSERT_EQ(hex_set(after.mesh), hex_set(before.mesh)) << "run " << run;
            }
        }
    }
    // The sequences exercise both outcomes and the round trip.
    EXPECT_GT(applied, 800);
    EXPECT_GT(refused, 200);
    EXPECT_GT(restored, 80);
}
