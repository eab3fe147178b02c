// Private to libhex: what the VTK legacy and VTK XML readers and writers share — scalar types and
// byte decoding, the VTK cell types hexsheet accepts, and the final check that turns raw VTK cells
// into VolumeData hexes.
#pragma once

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "hexsheet/hex/io/volume_data.h"
#include "io/text_scanner.h"

namespace hexsheet::io_detail::vtk {

/// Thrown for valid input that hexsheet does not handle (non-hex cells, other dataset types);
/// the entry points turn it into ErrorCode::unsupported. Carries the location like ParseFailure.
struct UnsupportedFailure {
    std::string message;
};

[[noreturn]] inline void fail_unsupported(std::string message) { throw UnsupportedFailure{std::move(message)}; }

enum class ScalarType { int8, uint8, int16, uint16, int32, uint32, int64, uint64, float32, float64 };

constexpr std::size_t scalar_size(ScalarType t) {
    switch (t) {
        case ScalarType::int8: case ScalarType::uint8: return 1;
        case ScalarType::int16: case ScalarType::uint16: return 2;
        case ScalarType::int32: case ScalarType::uint32: case ScalarType::float32: return 4;
        case ScalarType::int64: case ScalarType::uint64: case ScalarType::float64: return 8;
    }
    return 8;
}
constexpr bool scalar_is_integer(ScalarType t) { return t != ScalarType::float32 && t != ScalarType::float64; }

/// Decodes one value of type `t` stored at `p` in the given byte order, without alignment needs.
inline double load_scalar(const unsigned char* p, ScalarType t, bool big_endian) {
    std::size_t n = scalar_size(t);
    std::uint64_t bits = 0;
    for (std::size_t i = 0; i < n; ++i) {
        std::uint64_t byte = p[big_endian ? i : n - 1 - i];
        bits = (bits << 8) | byte;
    }
    switch (t) {
        case ScalarType::int8: return static_cast<std::int8_t>(static_cast<std::uint8_t>(bits));
        case ScalarType::uint8: return static_cast<std::uint8_t>(bits);
        case ScalarType::int16: return static_cast<std::int16_t>(static_cast<std::uint16_t>(bits));
        case ScalarType::uint16: return static_cast<std::uint16_t>(bits);
        case ScalarType::int32: return static_cast<std::int32_t>(static_cast<std::uint32_t>(bits));
        case ScalarType::uint32: return static_cast<std::uint32_t>(bits);
        case ScalarType::int64: return static_cast<double>(static_cast<std::int64_t>(bits));
        case ScalarType::uint64: return static_cast<double>(bits);
        case ScalarType::float32: {
            std::uint32_t b32 = static_cast<std::uint32_t>(bits);
            float f;
            std::memcpy(&f, &b32, sizeof f);
            return f;
        }
        case ScalarType::float64: {
            double d;
            std::memcpy(&d, &bits, sizeof d);
            return d;
        }
    }
    return 0.0;
}

/// An index value (connectivity, offsets, cell types) decoded exactly; values beyond int64 map to -1,
/// which every caller rejects as out of range.
inline std::int64_t load_index(const unsigned char* p, ScalarType t, bool big_endian) {
    std::size_t n = scalar_size(t);
    std::uint64_t bits = 0;
    for (std::size_t i = 0; i < n; ++i) bits = (bits << 8) | p[big_endian ? i : n - 1 - i];
    switch (t) {
        case ScalarType::int8: return static_cast<std::int8_t>(static_cast<std::uint8_t>(bits));
        case ScalarType::int16: return static_cast<std::int16_t>(static_cast<std::uint16_t>(bits));
        case ScalarType::int32: return static_cast<std::int32_t>(static_cast<std::uint32_t>(bits));
        case ScalarType::int64: return static_cast<std::int64_t>(bits);
        case ScalarType::uint64: return bits > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()) ? -1 : static_cast<std::int64_t>(bits);
        case ScalarType::uint8: case ScalarType::uint16: case ScalarType::uint32: return static_cast<std::int64_t>(bits);
        case ScalarType::float32: case ScalarType::float64: {
            double d = load_scalar(p, t, big_endian);
            // Index arrays stored as floats are malformed unless the value is an exact integer.
            if (!(d >= -9.0e18 && d <= 9.0e18) || d != std::floor(d)) return -1;
            return static_cast<std::int64_t>(d);
        }
    }
    return -1;
}

/// Appends `value` in `n`-byte big- or little-endian order.
inline void store_bits(std::string& out, std::uint64_t bits, std::size_t n, bool big_endian) {
    for (std::size_t i = 0; i < n; ++i) {
        std::size_t shift = 8 * (big_endian ? n - 1 - i : i);
        out.push_back(static_cast<char>((bits >> shift) & 0xffu));
    }
}
inline void store_double(std::string& out, double v, bool big_endian) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    store_bits(out, bits, 8, big_endian);
}
inline void store_int32(std::string& out, std::int32_t v, bool big_endian) {
    store_bits(out, static_cast<std::uint32_t>(v), 4, big_endian);
}
inline void store_int64(std::string& out, std::int64_t v, bool big_endian) {
    store_bits(out, static_cast<std::uint64_t>(v), 8, big_endian);
}

/// Appends a double so that it reads back exactly (the shortest of %.17g's digits are not needed:
/// %.17g is what the file-format page promises).
inline void append_real(std::string& out, double v) {
    char buffer[40];
    int n = std::snprintf(buffer, sizeof buffer, "%.17g", v);
    out.append(buffer, static_cast<std::size_t>(n));
}
inline void append_int(std::string& out, std::int64_t v) {
    char buffer[24];
    auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
    (void)ec;
    out.append(buffer, ptr);
}

constexpr int vtk_voxel = 11;
constexpr int vtk_hexahedron = 12;

/// A readable name for a VTK cell type, for messages ("tetra").
inline std::string cell_type_name(std::int64_t type) {
    switch (type) {
        case 0: return "empty cell";
        case 1: return "vertex";
        case 2: return "poly vertex";
        case 3: return "line";
        case 4: return "poly line";
        case 5: return "triangle";
        case 6: return "triangle strip";
        case 7: return "polygon";
        case 8: return "pixel";
        case 9: return "quad";
        case 10: return "tetra";
        case 11: return "voxel";
        case 12: return "hexahedron";
        case 13: return "wedge";
        case 14: return "pyramid";
        case 15: return "pentagonal prism";
        case 16: return "hexagonal prism";
        case 21: return "quadratic edge";
        case 22: return "quadratic triangle";
        case 23: return "quadratic quad";
        case 24: return "quadratic tetra";
        case 25: return "quadratic hexahedron";
        case 26: return "quadratic wedge";
        case 27: return "quadratic pyramid";
        case 29: return "triquadratic hexahedron";
        case 42: return "polyhedron";
        case 72: return "Lagrange hexahedron";
        default: return "unknown";
    }
}

/// Fails (unsupported) unless `type` is a hexahedron or a voxel. `where` is the location prefix.
inline void check_cell_type(const std::string& where, std::size_t cell, std::int64_t type) {
    if (type == vtk_hexahedron || type == vtk_voxel) return;
    fail_unsupported(where + "cell " + std::to_string(cell) + " has VTK type " + std::to_string(type) + " (" +
                     cell_type_name(type) + "); hexsheet reads hexahedral meshes only");
}

/// Cells as VTK stores them: cell i is connectivity[offsets[i] .. offsets[i+1]).
struct RawCells {
    std::vector<std::int64_t> offsets{0};
    std::vector<std::int64_t> connectivity;
    std::vector<std::int64_t> types;
    std::size_t count() const { return offsets.size() - 1; }
};

/// Turns checked raw cells into hexes (voxels reordered to hex order), checking sizes and point
/// indices. `where` locates the cell arrays for messages. Types must already have been checked.
inline void append_hexes(const std::string& where, const RawCells& cells, std::size_t first_point,
                         std::size_t point_count, VolumeData& out) {
    out.hexes.reserve(out.hexes.size() + cells.count());
    for (std::size_t c = 0; c < cells.count(); ++c) {
        std::int64_t begin = cells.offsets[c], end = cells.offsets[c + 1];
        if (end - begin != 8)
            fail(where + "cell " + std::to_string(c) + " (" + cell_type_name(cells.types[c]) + ") has " +
                 std::to_string(end - begin) + " points, expected 8");
        std::array<std::int32_t, 8> hex{};
        for (int k = 0; k < 8; ++k) {
            std::int64_t id = cells.connectivity[static_cast<std::size_t>(begin + k)];
            if (id < 0 || static_cast<std::uint64_t>(id) >= point_count)
                fail(where + "cell " + std::to_string(c) + " refers to point " + std::to_string(id) + ", but there are only " +
                     std::to_string(point_count) + " points");
            hex[static_cast<std::size_t>(k)] = static_cast<std::int32_t>(static_cast<std::size_t>(id) + first_point);
        }
        if (cells.types[c] == vtk_voxel) hex = {hex[0], hex[1], hex[3], hex[2], hex[4], hex[5], hex[7], hex[6]};
        out.hexes.push_back(hex);
    }
}

/// Checks an offsets array (first 0, non-decreasing, last == connectivity size). `where` locates it.
inline void check_offsets(const std::string& where, const std::vector<std::int64_t>& offsets, std::size_t connectivity_size) {
    if (offsets.empty() || offsets.front() != 0) fail(where + "cell offsets must start at 0");
    for (std::size_t i = 1; i < offsets.size(); ++i)
        if (offsets[i] < offsets[i - 1])
            fail(where + "cell offsets decrease at cell " + std::to_string(i - 1) + " (" + std::to_string(offsets[i - 1]) +
                 " then " + std::to_string(offsets[i]) + ")");
    if (static_cast<std::uint64_t>(offsets.back()) != connectivity_size)
        fail(where + "cell offsets end at " + std::to_string(offsets.back()) + ", but the connectivity has " +
             std::to_string(connectivity_size) + " entries");
}

/// Integer arrays are written as 32-bit integers when every value is an integer that fits.
inline bool fits_int32(const DataArray& a) {
    if (!a.integer) return false;
    for (double v : a.values)
        if (!(v >= -2147483648.0 && v <= 2147483647.0) || v != std::floor(v)) return false;
    return true;
}

/// Checks the writer preconditions shared by the VTK writers; throws std::invalid_argument.
inline void check_writable(const VolumeData& data, const char* writer) {
    auto bad = [&](const std::string& what) { throw std::invalid_argument(std::string(writer) + ": " + what); };
    for (std::size_t i = 0; i < data.points.size(); ++i)
        if (!std::isfinite(data.points[i].x) || !std::isfinite(data.points[i].y) || !std::isfinite(data.points[i].z))
            bad("point " + std::to_string(i) + " has a non-finite coordinate");
    for (std::size_t c = 0; c < data.hexes.size(); ++c)
        for (std::int32_t v : data.hexes[c])
            if (v < 0 || static_cast<std::size_t>(v) >= data.points.size())
                bad("hex " + std::to_string(c) + " refers to point " + std::to_string(v) + " of " + std::to_string(data.points.size()));
    auto check_arrays = [&](const std::vector<DataArray>& arrays, std::size_t entities, const char* kind) {
        for (const auto& a : arrays)
            if (a.components < 1 || a.values.size() != entities * static_cast<std::size_t>(a.components))
                bad(std::string(kind) + " array '" + a.name + "' has " + std::to_string(a.values.size()) + " values for " +
                    std::to_string(entities) + " entities of " + std::to_string(a.components) + " components");
    };
    check_arrays(data.cell_data, data.hexes.size(), "cell data");
    check_arrays(data.point_data, data.points.size(), "point data");
}

}  // namespace hexsheet::io_detail::vtk
