// Conversion between the plain-array VolumeData of the file formats and the HexMesh kernel.
#pragma once

#include <string>
#include <vector>

#include "hexsheet/hex/io/volume_data.h"
#include "hexsheet/hex/mesh.h"
#include "hexsheet/hex/result.h"

namespace hexsheet {

struct ImportedMesh {
    HexMesh mesh;
    /// What did not carry over (data arrays of unsupported shapes), one line each.
    std::vector<std::string> notes;
};

/// Builds a HexMesh: point i becomes vertex i, hex i becomes cell i. Cell and point data become
/// properties of the same name: one-component integer data as `int`, one-component real data as
/// `double`, three-component real data as `Vec3`; others are skipped with a note.
/// Errors (ErrorCode::invalid) name the first hex that cannot be added and why (a face shared by
/// three cells, cells overlapping or mirrored against their neighbours, repeated vertices).
Result<ImportedMesh> to_mesh(const VolumeData& data);

/// The live vertices and cells of `mesh`, in index order (as if compacted), with every user
/// property of type int, double or Vec3 on vertices and cells as point and cell data.
VolumeData from_mesh(const HexMesh& mesh);

}  // namespace hexsheet
