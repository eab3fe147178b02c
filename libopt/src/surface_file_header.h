// The element counts an OFF, PLY or binary STL file declares in its header, checked against the
// file's size before OpenMesh reserves memory for them: a corrupt or hostile header that declares
// 10^9 vertices in a file of a few bytes would otherwise end in std::bad_alloc, which names
// neither the file nor the line (and a truncated binary STL in "the file holds no triangles").
#pragma once

#include <optional>
#include <string>

namespace hexsheet::opt_detail {

/// A message naming the file, the header line and the counts when the header of the OFF or PLY
/// file at `path` declares more vertices and faces than its size can hold, or a binary STL more
/// triangles; nothing when the counts are plausible, when the header cannot be read (OpenMesh
/// then reports it) or for other formats. `extension` is lower case with its dot.
std::optional<std::string> implausible_declared_counts(const std::string& path, const std::string& extension);

}  // namespace hexsheet::opt_detail
