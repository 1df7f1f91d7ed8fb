// Hex quality: the scaled Jacobian exactly as Verdict defines it (Knupp 2000): the minimum over
// the centre frame (the three principal axes) and the eight corner frames of det(a,b,c)/|a||b||c|.
// A hex with a zero-length frame vector is *degenerate* and says so, instead of Verdict's 1e30.
#pragma once

#include "hexdual/mesh.hpp"

#include <optional>
#include <span>
#include <vector>

namespace hexdual {

// nullopt when the hex is degenerate (a frame vector of squared length <= 1e-30).
std::optional<double> scaled_jacobian(const std::array<Vec3, 8>& corners);

// The smallest scaled Jacobian of the four corner frames that do not contain corner `corner`
// (-1 if one of them is degenerate): wherever that corner moves, the hex's scaled Jacobian stays
// at or below it (to rounding).
double scaled_jacobian_away_from(const std::array<Vec3, 8>& corners, int corner);

// The smallest of the eight corner Jacobian determinants (unscaled); <= 0 means inverted.
double min_corner_jacobian(const std::array<Vec3, 8>& corners);

// Both of the above from one pass over the hex's frames, bit for bit equal to them.
struct HexJacobians {
    std::optional<double> scaled;
    double min_corner = 0;
};
HexJacobians hex_jacobians(const std::array<Vec3, 8>& corners);
// Two hexes at once (a lane each of the same vector operations): each bit for bit the above.
std::array<HexJacobians, 2> hex_jacobians(const std::array<Vec3, 8>& corners0,
                                          const std::array<Vec3, 8>& corners1);

// One corner of a hex moving, the other seven fixed (a smoother trying positions for a node):
// at(x) is hex_jacobians() of the hex with that corner at x, bit for bit, without computing
// again the four corner frames the moving corner is not in.
class MovingCorner {
public:
    MovingCorner(const std::array<Vec3, 8>& corners, int corner);
    HexJacobians at(Vec3 x) const;
    // at(x0) and at(x1) at once (a lane each), bit for bit.
    std::array<HexJacobians, 2> at(Vec3 x0, Vec3 x1) const;
    // scaled_jacobian_away_from(corners, corner), bit for bit, from the fixed frames.
    double away() const;

private:
    struct Fixed {
        double det = 0, lengths = 0;
        bool degenerate = false;
    };
    std::array<Vec3, 8> p_;
    int corner_;
    std::array<Fixed, 8> fixed_{}; // the frames at corners whose frame does not contain corner_
    std::array<bool, 8> moves_{};  // whether corner c's frame contains corner_
};

// The exact volume of a trilinear hex (2x2x2 Gauss quadrature of det J, exact for trilinear maps).
double hex_volume(const std::array<Vec3, 8>& corners);

// Sum of hex_volume over all hexes.
double mesh_volume(const HexMesh& mesh);

struct QualityStats {
    double min = 0; // over non-degenerate hexes; 0 when there is none
    double mean = 0;
    Index worst_hex = -1; // a hex attaining `min`
    Index measured = 0;   // non-degenerate hexes
    std::vector<Index> degenerate;
};

QualityStats scaled_jacobian_stats(const HexMesh& mesh);

// Scaled Jacobian of every hex, NaN for degenerate ones.
std::vector<double> scaled_jacobians(const HexMesh& mesh);

// out[i]: scaled_jacobian() of hex hexes[i], NaN if it is degenerate; bit for bit the same, but
// two hexes at a time. `out` has room for hexes.size() values.
void scaled_jacobians(const HexMesh& mesh, std::span<const Index> hexes, std::span<double> out);

} // namespace hexdual
