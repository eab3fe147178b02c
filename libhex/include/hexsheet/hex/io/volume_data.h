// VolumeData: a hex mesh as plain arrays, the exchange form between file formats and HexMesh.
//
// Readers fill it, writers consume it; `to_mesh` / `from_mesh` (mesh_conversion.h) convert to and
// from the topology kernel. Keeping the file formats on plain arrays lets them be tested and fuzzed
// without the kernel, and lets a user read a file without building adjacency.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hexsheet/hex/vec3.h"

namespace hexsheet {

/// A named array of per-cell or per-point values, `components` values per entity, entity-major.
/// `integer` marks data that was (and should be written as) integers: material ids, sheet ids.
struct DataArray {
    std::string name;
    int components = 1;
    bool integer = false;
    std::vector<double> values;  ///< size = entities * components

    std::size_t entity_count() const { return components > 0 ? values.size() / components : 0; }
};

/// Points and hexahedra (VTK / Exodus HEX8 vertex order, 0-based indices into `points`).
struct VolumeData {
    std::vector<Vec3> points;
    std::vector<std::array<std::int32_t, 8>> hexes;
    std::vector<DataArray> cell_data;   ///< each with entity_count() == hexes.size()
    std::vector<DataArray> point_data;  ///< each with entity_count() == points.size()

    const DataArray* find_cell_data(const std::string& name) const {
        for (const auto& a : cell_data) if (a.name == name) return &a;
        return nullptr;
    }
    const DataArray* find_point_data(const std::string& name) const {
        for (const auto& a : point_data) if (a.name == name) return &a;
        return nullptr;
    }
};

}  // namespace hexsheet
