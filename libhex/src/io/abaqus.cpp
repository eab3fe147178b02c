// Abaqus .inp writer; see hexsheet/hex/io/abaqus.h.
#include "hexsheet/hex/io/abaqus.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace hexsheet {
namespace {

void append_number(std::string& out, double v) {
    char buffer[32];
    auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
    out.append(buffer, end);
    // Abaqus reads "1" as a float fine, but a '.' keeps the deck unambiguous for other readers.
    std::string_view written(buffer, static_cast<std::size_t>(end - buffer));
    if (written.find_first_of(".en") == std::string_view::npos) out += '.';
}

void append_integer(std::string& out, std::int64_t v) {
    char buffer[24];
    auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
    out.append(buffer, end);
}

/// The integer material ids, or an empty vector when there are none or they are not integers.
std::vector<std::int64_t> integer_materials(const VolumeData& data) {
    const DataArray* m = data.find_cell_data("material");
    if (!m || m->components != 1 || m->values.size() != data.hexes.size()) return {};
    std::vector<std::int64_t> ids;
    ids.reserve(m->values.size());
    for (double v : m->values) {
        if (!(v == std::trunc(v) && std::abs(v) < 9.0e15)) return {};
        ids.push_back(static_cast<std::int64_t>(v));
    }
    return ids;
}

}  // namespace

std::string format_abaqus(const VolumeData& data, const WriteOptions& /*options*/) {
    const auto n_points = static_cast<std::int64_t>(data.points.size());
    std::string out;
    out.reserve(64 * data.points.size() + 80 * data.hexes.size() + 256);
    out += "*Heading\n hexsheet hex mesh: ";
    append_integer(out, n_points);
    out += " nodes, ";
    append_integer(out, static_cast<std::int64_t>(data.hexes.size()));
    out += " C3D8 elements\n*Node\n";
    for (std::size_t i = 0; i < data.points.size(); ++i) {
        append_integer(out, static_cast<std::int64_t>(i) + 1);
        for (int c = 0; c < 3; ++c) {
            out += ", ";
            append_number(out, data.points[i][c]);
        }
        out += '\n';
    }
    if (!data.hexes.empty()) {
        // 1 element id + 8 nodes = 9 entries per data line, within Abaqus's 16.
        out += "*Element, TYPE=C3D8, ELSET=hexes\n";
        for (std::size_t h = 0; h < data.hexes.size(); ++h) {
            append_integer(out, static_cast<std::int64_t>(h) + 1);
            for (std::int32_t v : data.hexes[h]) {
                if (v < 0 || v >= n_points)
                    throw std::invalid_argument("format_abaqus: hex " + std::to_string(h) + " has vertex index " +
                                                std::to_string(v) + " out of range");
                out += ", ";
                append_integer(out, static_cast<std::int64_t>(v) + 1);
            }
            out += '\n';
        }
    }
    std::vector<std::int64_t> materials = integer_materials(data);
    std::map<std::int64_t, std::vector<std::int64_t>> sets;  // material -> 1-based element ids, sorted
    for (std::size_t h = 0; h < materials.size(); ++h) sets[materials[h]].push_back(static_cast<std::int64_t>(h) + 1);
    for (const auto& [material, elements] : sets) {
        out += "*Elset, ELSET=material_";
        if (material < 0) out += 'm';
        append_integer(out, material < 0 ? -material : material);
        out += '\n';
        for (std::size_t i = 0; i < elements.size(); ++i) {
            append_integer(out, elements[i]);
            out += (i + 1 == elements.size() || i % 16 == 15) ? "\n" : ", ";
        }
    }
    return out;
}

}  // namespace hexsheet
