// Exodus II (.exo, .e) output through the SEACAS exodus library (Debian's libexodusii-dev).
#pragma once

#include <filesystem>

#include "hexsheet/hex/io/volume_data.h"
#include "hexsheet/hex/result.h"

namespace hexsheet {

/// Writes `data` as an Exodus II database at `path` (created or overwritten directly; the caller
/// writes to a temporary path and renames it).
///
/// Layout: 3-D coordinates named x, y, z; one HEX8 element block per distinct value of the integer
/// cell array "material" (block id = the material when all materials are positive integers, else
/// 1, 2, ... in increasing material order; block name "material_K"), or a single block with id 1
/// when there is no integer "material" array. Exodus stores elements block by block, so
/// **elements come out grouped by material**, in increasing material order and in their original
/// order within a material; readers (meshio, ParaView) see that order, not the one in `data`.
/// The other cell arrays become element variables and the point arrays nodal variables, all at
/// one time step (time 0); an array with k > 1 components becomes k variables, NAME_X/_Y/_Z for
/// 2 or 3 components and NAME_0 ... NAME_{k-1} otherwise. Names longer than the library's
/// limit are truncated by the library.
///
/// @pre `data` satisfies validate_volume(); vertex indices out of range or data arrays of the
///      wrong size are reported as ErrorCode::invalid rather than written.
/// @return ErrorCode::io naming the path and the failing exodus call when the library fails,
///         ErrorCode::unsupported when hexsheet was built without Exodus II support.
/// Cost: O(points + hexes) time and memory.
Status write_exodus_file(const std::filesystem::path& path, const VolumeData& data);

}  // namespace hexsheet
