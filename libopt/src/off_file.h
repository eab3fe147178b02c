// The OFF reader, ASCII and binary. OpenMesh 9's takes the first line for the header and then reads the
// counts, the vertices and the faces as a stream of words, unchecked: counts on the header line
// are lost, a comment line before the header or the counts makes it refuse the file or reserve
// for counts it never read (4.7 GB for the file "OFF"), a face line with extra words shifts every
// face after it, a face's corner count is reserved before its corners are read (4 * 10^10: a
// minute, then std::bad_alloc). Here every line is judged on its own and named when it is wrong.
// OpenMesh reads a binary OFF in the machine's byte order and without the colour count each face
// ends with, so the files Geomview's OFF(5) defines (big-endian, as CGAL writes them) came out as
// "no triangles"; they are read here too, each value checked against the file.
#pragma once

#include <string>

#include "surface_file.h"

namespace hexsheet::opt_detail {

/// Reads the OFF file at `path`. The header is the first line neither blank nor a comment
/// ('#'): OFF with the prefixes ST, C, N that OpenMesh knows (nOFF and 4OFF are refused, as
/// OpenMesh does). In ASCII the vertex and face counts follow on it or on the next line; then one
/// line per vertex (three coordinates first) and one per face (its corner count, at least 3, and
/// that many vertex indices in range; colours after them are ignored); comment and blank lines
/// may come anywhere. After "OFF BINARY" (Geomview's binary OFF) come, as big-endian 32-bit values,
/// the vertex, face and edge counts, each vertex's coordinates and the floats its prefixes add
/// (N: a normal, C: a colour of four, ST: two texture coordinates), and each face's corner count,
/// its vertex indices and a colour count (0 to 4) with that many values. A file that cannot be
/// opened gives a problem too.
SurfaceFile read_off(const std::string& path);

}  // namespace hexsheet::opt_detail
