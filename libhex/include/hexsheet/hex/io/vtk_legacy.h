// VTK legacy (.vtk) unstructured grids: reading and writing VolumeData.
//
// Reads DATASET UNSTRUCTURED_GRID in both cell layouts — the classic 4.x `CELLS n size` list
// (`8 v0 .. v7` per cell) and the 5.1 `CELLS` + `OFFSETS` / `CONNECTIVITY` arrays that VTK 9,
// ParaView 5.8+ and meshio 5+ write — as ASCII or BINARY (big-endian payloads). Points may be any
// VTK scalar type; index arrays int, vtkIdType, vtktypeint32 or vtktypeint64. CELL_DATA and
// POINT_DATA become DataArrays: SCALARS (with LOOKUP_TABLE), FIELD arrays, VECTORS, NORMALS,
// TENSORS, TEXTURE_COORDINATES, GLOBAL_IDS, PEDIGREE_IDS, COLOR_SCALARS. Dataset-level FIELD data,
// stand-alone LOOKUP_TABLEs and METADATA blocks are skipped. Names are %XX-decoded as VTK encodes
// them.
//
// Cells: VTK_HEXAHEDRON (12) is kept, VTK_VOXEL (11) is reordered to hex order; every other cell
// type is an ErrorCode::unsupported error naming the cell.
#pragma once

#include <string>
#include <string_view>

#include "hexsheet/hex/io/formats.h"
#include "hexsheet/hex/io/volume_data.h"
#include "hexsheet/hex/result.h"

namespace hexsheet {

/// Parses the contents of a VTK legacy file.
/// @param[in] content      the whole file, as bytes (binary payloads included)
/// @param[in] source_name  used as the prefix of error messages (usually the path)
/// @return the mesh, or an Error "SOURCE: line N: problem" (text) / "SOURCE: byte N: problem"
///         (binary payloads and anything after the first one): ErrorCode::parse for malformed
///         input, ErrorCode::unsupported for non-hex cells and other dataset types.
/// Cost: linear in the file size; memory is bounded by the file size (header counts are checked
/// against the remaining bytes before anything is reserved).
Result<VolumeData> parse_vtk_legacy(std::string_view content, const std::string& source_name);

/// Formats `data` as a VTK legacy file: "# vtk DataFile Version 5.1" with OFFSETS/CONNECTIVITY
/// (vtktypeint64) when options.vtk_legacy_version == 5, the 4.2 CELLS layout when it is 4; ASCII or
/// big-endian BINARY by options.binary. Coordinates are doubles (ASCII: %.17g, exact round trip).
/// Cell and point data are SCALARS (1 to 4 components) or FIELD arrays (more components): 32-bit
/// integers (`int` in 4.2, `vtktypeint32` in 5.1, as VTK 9 and meshio write them) for integer
/// arrays whose values fit, double otherwise.
/// @throws std::invalid_argument if `data` is inconsistent (index or array size out of range,
///         non-finite coordinates) or vtk_legacy_version is neither 4 nor 5.
/// Cost: linear in the mesh size.
std::string format_vtk_legacy(const VolumeData& data, const WriteOptions& options);

}  // namespace hexsheet
