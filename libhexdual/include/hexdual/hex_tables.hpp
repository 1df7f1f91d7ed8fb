// The single source of a linear hexahedron's local numbering (VTK, Exodus II and Gmsh agree on it).
// Corners 0-3 are the bottom quad counter-clockwise seen from above, 4-7 the top quad above them.
// Edges come in 3 classes of 4 topologically parallel edges (paper Section 2, Fig. 1); faces come
// in 3 opposite pairs, face 2k and 2k+1 being crossed by the edges of class k.
#pragma once

#include <array>
#include <cstdint>

namespace hexdual::hex {

// Edge i belongs to class i / 4. Class 0 runs along the local x axis (0->1), class 1 along y
// (0->3), class 2 along z (0->4). Each edge is listed from its "low" side to its "high" side.
inline constexpr std::array<std::array<int, 2>, 12> edges = {{
    {0, 1},
    {3, 2},
    {4, 5},
    {7, 6}, // class 0
    {0, 3},
    {1, 2},
    {4, 7},
    {5, 6}, // class 1
    {0, 4},
    {1, 5},
    {2, 6},
    {3, 7}, // class 2
}};

inline constexpr int edge_class(int local_edge) {
    return local_edge / 4;
}

// Faces listed so that their normal (right-hand rule) points out of the hex.
// Face 2k is the low side of axis k, face 2k+1 the high side; opposite(f) = f ^ 1.
inline constexpr std::array<std::array<int, 4>, 6> faces = {{
    {0, 4, 7, 3}, // x low
    {1, 2, 6, 5}, // x high
    {0, 1, 5, 4}, // y low
    {3, 7, 6, 2}, // y high
    {0, 3, 2, 1}, // z low
    {4, 5, 6, 7}, // z high
}};

inline constexpr int opposite_face(int f) {
    return f ^ 1;
}
inline constexpr int face_axis(int f) {
    return f / 2;
}

// The four local edges bounding each face, in the face's corner order:
// face_edges[f][i] joins faces[f][i] and faces[f][(i + 1) % 4].
inline constexpr std::array<std::array<int, 4>, 6> face_edges = {{
    {8, 6, 11, 4},
    {5, 10, 7, 9},
    {0, 9, 2, 8},
    {11, 3, 10, 1},
    {4, 1, 5, 0},
    {2, 7, 3, 6},
}};

// For each corner, its three neighbours along +x, +y, +z of the corner's own frame, in the order
// Verdict uses for the corner Jacobian (right-handed for a positively oriented hex).
inline constexpr std::array<std::array<int, 3>, 8> corner_frames = {{
    {1, 3, 4},
    {2, 0, 5},
    {3, 1, 6},
    {0, 2, 7},
    {7, 5, 0},
    {4, 6, 1},
    {5, 7, 2},
    {6, 4, 3},
}};

// The permutation that mirrors a hex (swaps corners 1<->3 and 5<->7): applied to a hex whose every
// corner Jacobian is negative it gives the same element with positive orientation.
inline constexpr std::array<int, 8> mirror = {0, 3, 2, 1, 4, 7, 6, 5};

} // namespace hexdual::hex
