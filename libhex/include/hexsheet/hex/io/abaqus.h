// Abaqus input (.inp) output: nodes and C3D8 elements.
#pragma once

#include <string>

#include "hexsheet/hex/io/formats.h"
#include "hexsheet/hex/io/volume_data.h"

namespace hexsheet {

/// Formats `data` as an Abaqus input deck: `*Heading`, `*Node` (ids 1..points), one
/// `*Element, TYPE=C3D8, ELSET=hexes` block (ids 1..hexes; VTK order is C3D8 order, so node lists
/// are written as they are), and, when cell data "material" holds integers, one
/// `*Elset, ELSET=material_K` per value K (negative K spelled `material_mK`, since Abaqus labels
/// may not contain '-'). Data lines hold at most 16 entries, as Abaqus requires. No sections,
/// materials or steps are written; other cell data and point data are not written. Coordinates
/// use the shortest text that reads back exactly.
///
/// @pre `data` satisfies validate_volume(); a vertex index out of range throws std::invalid_argument.
/// @param[in] options  unused (.inp is text only)
/// Cost: O(points + hexes).
std::string format_abaqus(const VolumeData& data, const WriteOptions& options = {});

}  // namespace hexsheet
