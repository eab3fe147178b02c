// The local tables of a hexahedron, in the one vertex order used everywhere in hexsheet's API:
// VTK_HEXAHEDRON = Exodus HEX8 = Gmsh type 5 = Abaqus C3D8.
//
//            7 ------------ 6
//           /|             /|          z
//          / |            / |          |  y
//         4 ------------ 5  |          | /
//         |  |           |  |          |/
//         |  3 ----------|- 2          +----- x
//         | /            | /
//         |/             |/
//         0 ------------ 1
//
// Vertices 0-1-2-3 form the bottom quad, counter-clockwise seen from above (+z); 4-5-6-7 the top,
// 4 above 0. The unit cube in this order has positive Jacobian at every corner.
//
// Faces are listed with their vertices counter-clockwise seen from outside (outward normal by the
// right-hand rule). Opposite faces are 2k and 2k+1: bottom/top, front/back, left/right.
// Edge directions: 0 = along 0→1 ("x"), 1 = along 0→3 ("y"), 2 = along 0→4 ("z"); the four edges
// of one direction are topologically parallel (a hex's share of one sheet).
#pragma once

#include <array>
#include <cstdint>

namespace hexsheet::hex_tables {

inline constexpr int vertex_count = 8;
inline constexpr int face_count = 6;
inline constexpr int edge_count = 12;

/// Outward faces. Index: 0 bottom (-z), 1 top (+z), 2 front (-y), 3 back (+y), 4 left (-x), 5 right (+x).
inline constexpr std::array<std::array<std::int8_t, 4>, 6> face_vertices{{
    {0, 3, 2, 1},  // bottom
    {4, 5, 6, 7},  // top
    {0, 1, 5, 4},  // front
    {2, 3, 7, 6},  // back
    {3, 0, 4, 7},  // left
    {1, 2, 6, 5},  // right
}};

inline constexpr std::array<std::int8_t, 6> opposite_face{1, 0, 3, 2, 5, 4};

/// The 12 edges (vertex pairs). Edges 0-3 bottom, 4-7 top, 8-11 vertical.
inline constexpr std::array<std::array<std::int8_t, 2>, 12> edge_vertices{{
    {0, 1}, {1, 2}, {2, 3}, {3, 0},
    {4, 5}, {5, 6}, {6, 7}, {7, 4},
    {0, 4}, {1, 5}, {2, 6}, {3, 7},
}};

/// Direction class of each edge (0, 1, 2); the four edges of a class are parallel.
inline constexpr std::array<std::int8_t, 12> edge_direction{0, 1, 0, 1, 0, 1, 0, 1, 2, 2, 2, 2};

/// The four edges of each direction class.
inline constexpr std::array<std::array<std::int8_t, 4>, 3> direction_edges{{
    {0, 2, 4, 6}, {1, 3, 5, 7}, {8, 9, 10, 11},
}};

/// The two faces that hold each edge.
inline constexpr std::array<std::array<std::int8_t, 2>, 12> edge_faces{{
    {0, 2}, {0, 5}, {0, 3}, {0, 4},
    {1, 2}, {1, 5}, {1, 3}, {1, 4},
    {2, 4}, {2, 5}, {3, 5}, {3, 4},
}};

/// The direction class normal to each face (the edges that leave the face).
inline constexpr std::array<std::int8_t, 6> face_normal_direction{2, 2, 1, 1, 0, 0};

/// Corner k's three neighbours, ordered so that (n0-k, n1-k, n2-k) is right-handed on the unit
/// cube (the order Verdict uses for corner Jacobians).
inline constexpr std::array<std::array<std::int8_t, 3>, 8> corner_neighbors{{
    {1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7},
    {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3},
}};

/// The local edge joining local vertices a and b, or -1.
constexpr int edge_between(int a, int b) {
    for (int e = 0; e < edge_count; ++e) {
        if ((edge_vertices[e][0] == a && edge_vertices[e][1] == b) ||
            (edge_vertices[e][0] == b && edge_vertices[e][1] == a))
            return e;
    }
    return -1;
}

}  // namespace hexsheet::hex_tables
