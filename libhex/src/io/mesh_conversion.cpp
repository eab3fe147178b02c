#include "hexsheet/hex/io/mesh_conversion.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include "hexsheet/hex/io/formats.h"

namespace hexsheet {

namespace {

template <typename H>
void import_array(HexMesh& mesh, const DataArray& a, std::vector<std::string>& notes, const char* kind) {
    auto& props = mesh.properties<H>();
    if (props.contains(a.name)) { notes.push_back(std::string(kind) + " data '" + a.name + "' clashes with a built-in name; skipped"); return; }
    const bool fits_int = std::all_of(a.values.begin(), a.values.end(), [](double x) { return x >= INT32_MIN && x <= INT32_MAX; });
    if (a.components == 1 && a.integer && fits_int) {
        auto p = props.template add<int>(a.name, 0);
        for (std::size_t i = 0; i < a.values.size(); ++i) p.raw()[i] = static_cast<int>(a.values[i]);
    } else if (a.components == 1) {
        auto p = props.template add<double>(a.name, 0.0);
        for (std::size_t i = 0; i < a.values.size(); ++i) p.raw()[i] = a.values[i];
    } else if (a.components == 3) {
        auto p = props.template add<Vec3>(a.name, Vec3{});
        for (std::size_t i = 0; i < a.values.size() / 3; ++i) p.raw()[i] = {a.values[3 * i], a.values[3 * i + 1], a.values[3 * i + 2]};
    } else {
        notes.push_back(std::string(kind) + " data '" + a.name + "' has " + std::to_string(a.components) + " components; skipped");
    }
}

template <typename H, typename Range>
void export_arrays(const HexMesh& mesh, const Range& live, std::vector<DataArray>& out) {
    const auto& props = mesh.properties<H>();
    for (const std::string& name : props.names()) {
        if (name.rfind("hexsheet:", 0) == 0) continue;  // scoped temporaries and internals
        DataArray a;
        a.name = name;
        if (auto p = props.template find<int>(name)) {
            a.integer = true;
            for (H h : live) a.values.push_back(static_cast<double>((*p)[h]));
        } else if (auto q = props.template find<double>(name)) {
            for (H h : live) a.values.push_back((*q)[h]);
        } else if (auto r = props.template find<Vec3>(name)) {
            a.components = 3;
            for (H h : live) { const Vec3& v = (*r)[h]; a.values.insert(a.values.end(), {v.x, v.y, v.z}); }
        } else {
            continue;
        }
        out.push_back(std::move(a));
    }
}

}  // namespace

Result<ImportedMesh> to_mesh(const VolumeData& data) {
    if (Status valid = validate_volume(data); !valid) return valid.error();
    ImportedMesh out;
    HexMesh& mesh = out.mesh;
    mesh.reserve(data.points.size(), data.hexes.size());
    for (const Vec3& p : data.points) mesh.add_vertex(p);
    for (std::size_t c = 0; c < data.hexes.size(); ++c) {
        std::array<Vertex, 8> vs;
        for (int i = 0; i < 8; ++i) {
            std::int32_t v = data.hexes[c][i];
            if (v < 0 || static_cast<std::size_t>(v) >= data.points.size())
                return make_error(ErrorCode::invalid, "hex " + std::to_string(c) + " refers to point " + std::to_string(v) + " of " + std::to_string(data.points.size()));
            vs[i] = Vertex(v);
        }
        try {
            mesh.add_cell(vs);
        } catch (const std::invalid_argument& e) {
            return make_error(ErrorCode::invalid, "hex " + std::to_string(c) + ": " + e.what());
        }
    }
    for (const auto& a : data.cell_data) import_array<Cell>(mesh, a, out.notes, "cell");
    for (const auto& a : data.point_data) import_array<Vertex>(mesh, a, out.notes, "point");
    return out;
}

VolumeData from_mesh(const HexMesh& mesh) {
    VolumeData d;
    std::vector<std::int32_t> index(mesh.vertex_slots(), -1);
    d.points.reserve(mesh.vertex_count());
    for (Vertex v : mesh.vertices()) {
        index[static_cast<std::size_t>(v.idx())] = static_cast<std::int32_t>(d.points.size());
        d.points.push_back(mesh.position(v));
    }
    d.hexes.reserve(mesh.cell_count());
    for (Cell c : mesh.cells()) {
        std::array<std::int32_t, 8> h;
        const auto& vs = mesh.cell_vertices(c);
        for (int i = 0; i < 8; ++i) h[i] = index[static_cast<std::size_t>(vs[i].idx())];
        d.hexes.push_back(h);
    }
    export_arrays<Cell>(mesh, mesh.cells(), d.cell_data);
    export_arrays<Vertex>(mesh, mesh.vertices(), d.point_data);
    return d;
}

}  // namespace hexsheet
