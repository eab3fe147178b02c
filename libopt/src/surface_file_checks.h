// Checks of an STL or OBJ file before OpenMesh 9 reads it, for what its readers do not survive
// or report badly (OFF and PLY are read by hexsheet: off_file.h, ply_file.h): a binary STL's
// triangle count against the file's size (a truncated file read as "no triangles"), and an OBJ's
// face lines against its vertices (OpenMesh failed an assertion on a face without vertex
// indices).
#pragma once

#include <optional>
#include <string>

namespace hexsheet::opt_detail {

/// A line of a file as an error message quotes it: unprintable bytes as '?', cut after 80 characters.
std::string shown_line(const std::string& line);

/// A message naming the file, the line and the problem when the surface file at `path` is one
/// OpenMesh should not be given: a binary STL declaring more triangles than its size holds, an
/// OBJ face line whose corners are not vertex references in range. Nothing when the file passes,
/// when it cannot be read (OpenMesh then reports it) or for other formats. `extension` is lower
/// case with its dot.
std::optional<std::string> problem_before_reading(const std::string& path, const std::string& extension);

}  // namespace hexsheet::opt_detail
