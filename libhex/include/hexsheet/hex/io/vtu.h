// VTK XML unstructured grids (.vtu): reading and writing VolumeData.
//
// Reads every encoding VTK, ParaView and meshio write: DataArrays in format="ascii", inline
// "binary" (base64) and "appended" (AppendedData encoding="raw" or "base64"), uncompressed or with
// compressor="vtkZLibDataCompressor"; header_type UInt32 or UInt64; byte_order LittleEndian or
// BigEndian; types Int8..Int64, UInt8..UInt64, Float32, Float64. Several Pieces are concatenated.
// PointData and CellData DataArrays become VolumeData arrays (String arrays are skipped).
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

/// Parses the contents of a .vtu file.
/// @param[in] content      the whole file, as bytes (raw appended data included)
/// @param[in] source_name  used as the prefix of error messages (usually the path)
/// @return the mesh, or an Error "SOURCE: line N: problem" for the XML text and ASCII arrays, or
///         "SOURCE: byte N: problem" for binary payloads (offsets into the file): ErrorCode::parse
///         for malformed input, ErrorCode::unsupported for non-hex cells, other dataset types and
///         compressors other than zlib.
/// Cost: linear in the file size plus the decompressed size; sizes in binary headers are checked
/// against the bytes that remain (and zlib's maximum ratio) before anything is allocated.
Result<VolumeData> parse_vtu(std::string_view content, const std::string& source_name);

/// Formats `data` as a .vtu file: ASCII DataArrays when !options.binary, otherwise one raw
/// AppendedData block (little-endian, header_type UInt64, uncompressed). Points are Float64
/// (ASCII: %.17g, exact round trip), connectivity and offsets Int64, types UInt8; data arrays
/// Int32 for integer arrays whose values fit, Float64 otherwise.
/// @throws std::invalid_argument if `data` is inconsistent (index or array size out of range,
///         non-finite coordinates).
/// Cost: linear in the mesh size.
std::string format_vtu(const VolumeData& data, const WriteOptions& options);

}  // namespace hexsheet
