// Checks of a PLY, STL or OBJ file before OpenMesh 9 reads it, for what its readers do not
// survive or report badly (an ASCII OFF is checked and rewritten in off_for_openmesh.h). The
// element counts a PLY or binary STL file declares, against the file's size: a corrupt or
// hostile header that declares 10^9 vertices in a file of a few bytes would otherwise end in
// std::bad_alloc, which names neither the file nor the line (and a truncated binary STL in "the
// file holds no triangles"). A PLY header against the format, and an OBJ's face lines against
// its vertices: on these OpenMesh crashed, hung or failed an assertion.
#pragma once

#include <optional>
#include <string>

namespace hexsheet::opt_detail {

/// A message naming the file, the line and the problem when the surface file at `path` is one
/// OpenMesh should not be given: a PLY header declaring more vertices and faces than the file's
/// size can hold, a binary STL more triangles, a PLY header off the format, an OBJ face
/// line whose corners are not vertex references in range. Nothing when the file passes, when it
/// cannot be read (OpenMesh then reports it) or for other formats. `extension` is lower case with
/// its dot.
/// A line of a file as an error message quotes it: unprintable bytes as '?', cut after 80 characters.
std::string shown_line(const std::string& line);

std::optional<std::string> problem_before_reading(const std::string& path, const std::string& extension);

}  // namespace hexsheet::opt_detail
