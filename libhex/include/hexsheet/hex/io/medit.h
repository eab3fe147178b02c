// MEDIT / Gamma Mesh Format ASCII files (.mesh), the format of HexaLab and of the hex-meshing
// datasets distributed with it, on the plain-array form.
//
// Reading:
//   - `MeshVersionFormatted` 1 or 2 (3 and 4, which only change the binary form, are accepted
//     too), then `Dimension 3`; keywords are case-insensitive, `#` starts a comment that runs to
//     the end of the line, and the file must end with `End`.
//   - `Vertices`: x y z and a reference per vertex; `Hexahedra` (or Dobrzynski's `Hexaedra`):
//     eight 1-based vertex indices (VTK order) and a reference per hex. Several `Hexahedra`
//     sections are concatenated.
//   - the hex references become cell data "material" (integer); vertex references become point
//     data "medit:ref" (integer, the name meshio uses) when any of them is nonzero.
//   - Edges, Triangles, Quadrilaterals, Corners, Ridges, Required*, Normals, Tangents,
//     *OnGeometric* and similar sections are read (their counts checked) and skipped;
//     Tetrahedra, Prisms and Pyramids with a nonzero count are ErrorCode::unsupported, and so
//     are other dimensions than 3 and the binary .meshb form. An unknown keyword is a parse error.
//
// Writing produces `MeshVersionFormatted 2` (double precision), `Dimension 3`, `Vertices` with
// point data "medit:ref" as the reference (0 without it), `Hexahedra` with cell data "material" as
// the reference (0 without it), and `End`. References are rounded to the nearest integer. The
// format has no place for other data arrays: they are not written.
#pragma once

#include <string>
#include <string_view>

#include "hexsheet/hex/io/formats.h"
#include "hexsheet/hex/io/volume_data.h"
#include "hexsheet/hex/result.h"

namespace hexsheet {

/// Parses the content of a .mesh file held in memory.
/// @param[in] content      the whole file
/// @param[in] source_name  the name used in error messages ("SOURCE: line N: ...")
/// @return the mesh, or ErrorCode::parse for malformed input (including indices out of range and
///         coordinates that are not finite), ErrorCode::unsupported for non-hex volume elements
///         and other dimensions. Cost: O(size of content); counts are checked against the
///         remaining bytes before anything is reserved.
Result<VolumeData> parse_medit(std::string_view content, const std::string& source_name);

/// Formats `data` as a MEDIT ASCII file (see the header comment).
/// @param[in] data     a mesh whose indices are in range, whose coordinates are finite and whose
///                     "material" / "medit:ref" arrays have one finite value in the int32 range
///                     per hex / point (std::invalid_argument otherwise)
/// @param[in] options  unused: MEDIT files are written as ASCII
/// @return the file content. Cost: O(points + hexes).
std::string format_medit(const VolumeData& data, const WriteOptions& options);

}  // namespace hexsheet
