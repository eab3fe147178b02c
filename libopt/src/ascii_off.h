// The ASCII OFF reader. OpenMesh 9's takes the first line for the header and then reads the
// counts, the vertices and the faces as a stream of words, unchecked: counts on the header line
// are lost, a comment line before the header or the counts makes it refuse the file or reserve
// for counts it never read (4.7 GB for the file "OFF"), a face line with extra words shifts every
// face after it, a face's corner count is reserved before its corners are read (4 * 10^10: a
// minute, then std::bad_alloc). Here every line is judged on its own and named when it is wrong.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hexsheet/hex/vec3.h"

namespace hexsheet::opt_detail {

/// What read_ascii_off found: the points and the triangles (each face split into a fan from its
/// first corner) of a sound ASCII OFF; `problem` (naming the file and the line) for a broken one;
/// `binary` for a binary OFF, which OpenMesh reads.
struct AsciiOff {
    std::vector<Vec3> points;
    std::vector<std::array<std::int32_t, 3>> triangles;
    std::optional<std::string> problem;
    bool binary = false;
};

/// Reads the OFF file at `path`. The header is the first line neither blank nor a comment
/// ('#'): OFF with the prefixes ST, C, N that OpenMesh knows (nOFF and 4OFF are refused, as
/// OpenMesh does); the vertex and face counts follow on it or on the next line; then one line per
/// vertex (three coordinates first) and one per face (its corner count, at least 3, and that many
/// vertex indices in range; colours after them are ignored). Comment and blank lines may come
/// anywhere. A file that cannot be opened gives a problem too.
AsciiOff read_ascii_off(const std::string& path);

}  // namespace hexsheet::opt_detail
