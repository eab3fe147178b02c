// Reading and writing hex meshes by file extension.
//
// | extension     | format                                   | read | write |
// |---------------|------------------------------------------|------|-------|
// | .vtk          | VTK legacy (4.x CELLS and 5.1 OFFSETS/CONNECTIVITY; ASCII and binary) | yes | yes |
// | .vtu          | VTK XML unstructured grid (ASCII and appended raw binary)             | yes | yes |
// | .msh          | Gmsh MSH 4.1 (ASCII and binary)          | yes  | yes   |
// | .mesh         | MEDIT / HexaLab                          | yes  | yes   |
// | .ovm          | OpenVolumeMesh ASCII                     | yes  | yes   |
// | .inp          | Abaqus input, C3D8 elements              | no   | yes   |
// | .exo, .e      | Exodus II (CUBIT)                        | no   | yes   |
//
// Every reader rejects malformed input with an Error whose message names the file, the line (text
// formats) or byte offset (binary data) and the problem. Every writer writes to a temporary file
// beside the target and renames it, so a failed write never leaves a half-written mesh.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "hexsheet/hex/io/volume_data.h"
#include "hexsheet/hex/result.h"

namespace hexsheet {

enum class MeshFormat { vtk_legacy, vtu, msh, medit, ovm, abaqus, exodus };

/// The format named by a path's extension (case-insensitive), or nullopt.
std::optional<MeshFormat> format_from_path(const std::filesystem::path& path);
/// "vtk", "vtu", "msh", "mesh", "ovm", "inp", "exo".
std::string_view format_name(MeshFormat format);
bool format_can_read(MeshFormat format);

struct WriteOptions {
    /// Binary payloads where the format has them (VTK legacy, VTU appended, MSH); ASCII otherwise.
    bool binary = false;
    /// VTK legacy layout: 5 writes "# vtk DataFile Version 5.1" with OFFSETS/CONNECTIVITY (VTK 9,
    /// ParaView 5.8+, meshio 5+); 4 writes the classic 4.2 CELLS layout that every reader knows.
    int vtk_legacy_version = 5;
};

/// Reads a mesh, choosing the format by extension. Errors: ErrorCode::io (cannot open),
/// ErrorCode::parse (malformed), ErrorCode::unsupported (unknown extension, non-hex cells).
Result<VolumeData> read_volume(const std::filesystem::path& path);

/// Writes a mesh, choosing the format by extension, through a temporary file and a rename.
/// Data arrays whose size does not match the points / cells are an ErrorCode::invalid error.
Status write_volume(const std::filesystem::path& path, const VolumeData& data, const WriteOptions& options = {});

/// Checks that `data` is self-consistent: indices in range, data array sizes. Returns the first problem.
Status validate_volume(const VolumeData& data);

}  // namespace hexsheet
