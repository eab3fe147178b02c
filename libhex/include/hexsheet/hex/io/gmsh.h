// Gmsh MSH files (.msh): MSH 4.1 ASCII and binary, and MSH 2.2 ASCII, on the plain-array form.
//
// Reading keeps the nodes and the 8-node hexahedra (Gmsh type 5, whose vertex order is VTK's):
//
//   - points are ordered by node tag and hexes by element tag, whatever the order of the blocks
//     in the file, so a file that Gmsh has re-saved (grouping elements by entity) reads back in
//     the order it was written. Node tags may be sparse; they are mapped to 0-based indices.
//   - 0D, 1D and 2D elements (points, lines, triangles, quadrangles of any order) are skipped;
//     any other 3D element (tetrahedra, prisms, pyramids, high-order hexahedra) and any element
//     type this reader does not know is an ErrorCode::unsupported error naming the element tag
//     and the type.
//   - cell data "material" (integer) is the first physical tag of each hex's volume entity, or
//     the entity tag when that entity has no physical tag (or there is no $Entities section).
//     MSH 2.2: the first element tag (physical), or the second (elementary) when it is 0.
//   - $ElementData and $NodeData sections become cell and point data named by their first string
//     tag. Only the first time step of each name is kept; entities the section does not list get
//     0. Values for skipped (lower-dimensional) elements are ignored. A $ElementData named
//     "material" replaces the material derived from the entities. The data arrays together may
//     hold at most (file size in bytes + 8 Mi) values (a guard against many tiny sections each
//     naming a dense array); beyond that the read is ErrorCode::unsupported.
//   - $PhysicalNames, $Entities (for the physical tags), parametric node coordinates and any
//     unknown section are read and skipped; $PartitionedEntities is ErrorCode::unsupported.
//   - binary files must have data-size 8; the endianness int of $MeshFormat selects byte
//     swapping, so big-endian files are read too.
//
// Writing produces MSH 4.1 (ASCII, or binary little-endian when options.binary):
//
//   - when cell data "material" holds positive integers (up to INT32_MAX), one volume entity per
//     distinct material, whose entity tag and physical tag are both the material value, with a
//     $PhysicalNames entry "material_N" (Gmsh shows the groups; meshio reads `gmsh:physical`);
//     otherwise a single volume entity 1 and "material" (if any) is written as $ElementData.
//   - all nodes in one block (tags 1..n) on the first volume entity; hexes as element type 5 in
//     their order, one element block per run of consecutive hexes with the same material, element
//     tags 1..m, so the hex order survives Gmsh and meshio.
//   - every other cell-data array as $ElementData, every point-data array as $NodeData, with its
//     component count (Gmsh's post-processing shows 1, 3 and 9 components). Double quotes and
//     control characters in names are written as '_'. The `integer` flag is not stored in the
//     file: data read back is real except "material".
#pragma once

#include <string>
#include <string_view>

#include "hexsheet/hex/io/formats.h"
#include "hexsheet/hex/io/volume_data.h"
#include "hexsheet/hex/result.h"

namespace hexsheet {

/// Parses the content of a .msh file held in memory.
/// @param[in] content      the whole file (text or binary)
/// @param[in] source_name  the name used in error messages ("SOURCE: line N: ..." for text,
///                         "SOURCE: byte N: ..." for binary payloads)
/// @return the mesh, or ErrorCode::parse for malformed input, ErrorCode::unsupported for valid
///         input this reader does not handle (non-hex 3D elements, partitioned or MSH 2.2 binary
///         and 4.0 files). Cost: O(size of content + n log n) time, memory proportional to the
///         content; counts in the file are checked against the remaining bytes before anything
///         is reserved.
Result<VolumeData> parse_msh(std::string_view content, const std::string& source_name);

/// Formats `data` as an MSH 4.1 file (see the header comment for the layout).
/// @param[in] data     a mesh whose indices are in range and whose data arrays have one entry per
///                     point / hex (std::invalid_argument otherwise)
/// @param[in] options  `binary` selects the binary form
/// @return the file content. Cost: O(points + hexes + data).
std::string format_msh(const VolumeData& data, const WriteOptions& options);

}  // namespace hexsheet
