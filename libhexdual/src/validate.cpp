#include "hexdual/validate.hpp"

#include "hexdual/hex_tables.hpp"
#include "hexdual/quality.hpp"

#include <algorithm>

namespace hexdual {

const char* to_string(ProblemKind kind) {
    switch (kind) {
    case ProblemKind::inverted_hex:
        return "inverted_hex";
    case ProblemKind::mirrored_hex:
        return "mirrored_hex";
    case ProblemKind::degenerate_edge:
        return "degenerate_edge";
    case ProblemKind::overfull_face:
        return "overfull_face";
    case ProblemKind::duplicate_hex:
        return "duplicate_hex";
    case ProblemKind::unused_node:
        return "unused_node";
    }
    return "unknown";
}

namespace {

std::string hex_name(Index h) {
    return "hex " + std::to_string(h);
}

void check_hex_shape(const HexMesh& mesh, Index h, std::vector<Problem>& out) {
    const auto c = mesh.corners(h);
    for (int e = 0; e < 12; ++e) {
        const Vec3 d = c[hex::edges[e][1]] - c[hex::edges[e][0]];
        if (dot(d, d) <= 1e-30) {
            out.push_back({ProblemKind::degenerate_edge, h,
                           hex_name(h) + " has a zero-length edge between nodes " +
                               std::to_string(mesh.hexes[h][hex::edges[e][0]]) + " and " +
                               std::to_string(mesh.hexes[h][hex::edges[e][1]]) +
                               "; remove or re-mesh the collapsed element"});
            return; // its Jacobians mean nothing
        }
    }
    int negative = 0;
    for (int k = 0; k < 8; ++k) {
        const auto& f = hex::corner_frames[k];
        negative += determinant(c[f[0]] - c[k], c[f[1]] - c[k], c[f[2]] - c[k]) <= 0;
    }
    if (negative == 8)
        out.push_back({ProblemKind::mirrored_hex, h,
                       hex_name(h) +
                           " is mirrored (all eight corner Jacobians negative); "
                           "its corner order is reversed (--fix-orientation re-orients it)"});
    else if (negative > 0)
        out.push_back({ProblemKind::inverted_hex, h,
                       hex_name(h) + " is inverted at " + std::to_string(negative) +
                           " of its 8 corners (non-positive corner Jacobian); untangle or "
                           "re-mesh it"});
}

} // namespace

std::vector<Problem> validate(const HexMesh& mesh, const Topology& topo) {
    std::vector<Problem> out;
    for (Index h = 0; h < mesh.num_hexes(); ++h)
        check_hex_shape(mesh, h, out);
    for (const auto& [q, extra] : topo.overfull_quads())
        out.push_back({ProblemKind::overfull_face, q,
                       "face " + std::to_string(q) + " is shared by three or more hexes (also " +
                           hex_name(extra.hex) + "); a valid mesh has at most two hexes per face"});
    // Two hexes on the same eight nodes share every face, so comparing the two hexes of each
    // interior quad finds every duplicate pair.
    for (Index q = 0; q < topo.num_quads(); ++q) {
        if (topo.is_boundary_quad(q))
            continue;
        const auto [a, b] = topo.quad_hexes(q);
        const auto& qa = topo.hex_quads(a.hex);
        if (q != *std::min_element(qa.begin(), qa.end()))
            continue; // a duplicate pair shares all six quads: report it at the lowest one
        Hex ka = mesh.hexes[a.hex], kb = mesh.hexes[b.hex];
        std::sort(ka.begin(), ka.end());
        std::sort(kb.begin(), kb.end());
        if (ka == kb)
            out.push_back({ProblemKind::duplicate_hex, b.hex,
                           hex_name(b.hex) + " uses the same eight nodes as " + hex_name(a.hex) +
                               "; delete one of them"});
    }
    for (Index n = 0; n < topo.num_nodes(); ++n)
        if (topo.node_hexes(n).empty())
            out.push_back({ProblemKind::unused_node, n,
                           "node " + std::to_string(n) + " is used by no hex; remove it"});
    return out;
}

} // namespace hexdual
