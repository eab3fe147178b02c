// The PLY reader, ASCII and binary. OpenMesh 9's crashed (SIGSEGV) or looped for ever on headers
// with a mistyped keyword, read an ASCII body as a stream of words (a line with a word too many
// shifted every face after it), reserved a list's length before reading its items (8 GB for a
// face of 2e9 corners, out of memory for one of -5), and found a binary body by a fixed offset
// after the header's last word, so a valid binary file with a comment line, or a trailing space,
// before end_header read as "no triangles" or not at all. Here the header is checked line by
// line, and the body is read by it, each value checked against the file.
#pragma once

#include <string>

#include "surface_file.h"

namespace hexsheet::opt_detail {

/// Reads the PLY file at `path`: "ply", a format line (ascii, binary_little_endian or
/// binary_big_endian 1.0), elements with their counts and properties (scalars of PLY's types,
/// lists of a count type and an item type), comments, and end_header alone on its line; then the
/// body, after end_header's newline: in ASCII a line per element holding exactly its properties,
/// in binary the properties' bytes in the file's order. The vertices need x, y and z; the faces
/// a list named vertex_indices or vertex_index (else their first list) of at least 3 indices in
/// range. Other elements and properties are read and ignored. Coordinates are kept in single
/// precision, as for every format.
SurfaceFile read_ply(const std::string& path);

}  // namespace hexsheet::opt_detail
