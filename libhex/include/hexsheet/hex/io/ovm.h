// OpenVolumeMesh ASCII (.ovm): reading and writing hex meshes.
//
// The format, as OpenVolumeMesh's FileManager reads and writes it (keywords are case-insensitive,
// lines whose first non-blank character is '#' are comments):
//
//     OVM ASCII
//     Vertices
//     <n>                     then n lines "x y z"
//     Edges
//     <n>                     then n lines "from to" (0-based vertex indices)
//     Faces
//     <n>                     then n lines "valence he_0 ... he_{valence-1}"
//     Polyhedra
//     <n>                     then n lines "valence hf_0 ... hf_{valence-1}"
//     <entity> <type> "<name>"   then one value per entity, any number of such properties
//
// Index encoding (which the OVM documentation leaves implicit): half-edge 2*e is edge e from
// `from` to `to`, half-edge 2*e+1 runs the other way. A face lists its half-edges as a closed
// loop; half-face 2*f is that loop, half-face 2*f+1 is the reversed loop (each half-edge
// replaced by its opposite, in reverse order). The half-faces of a polyhedron are oriented so
// that their normals (right-hand rule on the loop) point OUT of the cell — as in
// OpenVolumeMesh's own unit-test meshes and its HexahedralMeshTopologyKernel::add_cell.
// Property entities are VProp, EProp, HEProp, FProp, HFProp, CProp, MProp; value types are
// int, uint, short, long, ulong, bool, float, double and vec{2,3,4}{i,ui,f,d} (components
// separated by blanks).
//
// Hex vertex order on read (VTK / Exodus HEX8):
//
//        7-------6          the first half-face of a polyhedron becomes the bottom face 0-1-2-3,
//       /|      /|          vertex 0 being the first vertex of that half-face's loop; 4-7 lie
//      4-------5 |          above 0-3 (joined by the cell's side edges). With OVM's outward
//      | 3-----|-2          half-faces, a cell of positive volume gets a positive Jacobian.
//      |/      |/
//      0-------1
#pragma once

#include <string>
#include <string_view>

#include "hexsheet/hex/io/formats.h"
#include "hexsheet/hex/io/volume_data.h"
#include "hexsheet/hex/result.h"

namespace hexsheet {

/// Parses an OVM ASCII file held in memory.
///
/// Every polyhedron must be a hexahedron: 6 quadrilateral half-faces, consistently oriented,
/// with the topology of a cube. VProp properties become `point_data`, CProp properties
/// `cell_data` (integer types set DataArray::integer, vecN types give N components); properties
/// of edges, faces, half-edges, half-faces and of the mesh are checked and dropped. Vertices not
/// used by any cell are kept.
///
/// @param[in] content      the whole file
/// @param[in] source_name  the name used in error messages ("SOURCE: line N: problem")
/// @return the mesh, or ErrorCode::parse for malformed content (truncated, counts that do not
///         match, indices out of range, faces that are not closed loops, non-finite numbers),
///         ErrorCode::unsupported for valid OVM that is not an all-hex mesh (a polyhedron that is
///         not a hexahedron, a property of a type without a numeric text form, "OVM BINARY").
/// Cost: O(size of content); memory is reserved only as far as the remaining bytes can justify.
Result<VolumeData> parse_ovm(std::string_view content, const std::string& source_name);

/// Formats `data` as OVM ASCII. Edges and faces shared by neighbouring hexes are written once.
///
/// Each hex's half-faces are written in HexahedralMeshTopologyKernel's order (XF XB YF YB ZF ZB
/// = bottom, top, +x, -x, -y, +y in VTK terms), bottom first, and a face that is some hex's
/// bottom is stored starting at that hex's vertex 0, so parse_ovm(format_ovm(d)) returns the same
/// hexes with the same vertex order. The one exception: when two hexes share their bottom face,
/// the second comes back rotated about its vertical axis (same cell, same orientation).
/// Point data become VProp, cell data CProp properties: "int" for integer arrays whose values are
/// all integers in int range, else "double"; 2-4 components as vec{2,3,4}{i,d}; arrays with more
/// components as one scalar property per component named "NAME[k]". Numbers are written in the
/// shortest form that reads back exactly.
///
/// @pre `data` satisfies validate_volume() and no hex repeats a vertex (OVM has no degenerate
///      edges); otherwise throws std::invalid_argument.
/// @param[in] options  unused (OVM has no binary variant here)
/// Cost: O(hexes + points) time and memory.
std::string format_ovm(const VolumeData& data, const WriteOptions& options = {});

}  // namespace hexsheet
