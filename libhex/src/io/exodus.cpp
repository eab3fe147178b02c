// Exodus II writer; see hexsheet/hex/io/exodus.h. Built only when CMake finds the exodus library
// (HEXSHEET_HAVE_EXODUS); otherwise the function reports ErrorCode::unsupported.
#include "hexsheet/hex/io/exodus.h"

#if HEXSHEET_HAVE_EXODUS

#include <exodusII.h>
#include <netcdf.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace hexsheet {
namespace {

struct Block {
    std::int64_t id = 1;
    std::string name;
    std::vector<std::size_t> cells;  ///< indices into data.hexes, in their original order
};

/// Cells grouped by integer "material" (see exodus.h for the ids), or one block of all cells.
std::vector<Block> make_blocks(const VolumeData& data, const DataArray*& material) {
    material = data.find_cell_data("material");
    bool usable = material && material->components == 1 && material->values.size() == data.hexes.size();
    if (usable)
        for (double v : material->values) usable = usable && v == std::trunc(v) && std::abs(v) < 1.0e15;
    std::vector<Block> blocks;
    if (!usable) {
        material = nullptr;
        if (data.hexes.empty()) return blocks;
        Block all;
        all.name = "hexes";
        all.cells.resize(data.hexes.size());
        for (std::size_t i = 0; i < all.cells.size(); ++i) all.cells[i] = i;
        blocks.push_back(std::move(all));
        return blocks;
    }
    std::map<std::int64_t, std::vector<std::size_t>> by_material;
    for (std::size_t i = 0; i < data.hexes.size(); ++i) by_material[static_cast<std::int64_t>(material->values[i])].push_back(i);
    const bool ids_are_materials = by_material.empty() || by_material.begin()->first > 0;
    std::int64_t next_id = 1;
    for (auto& [m, cells] : by_material) {
        Block b;
        b.id = ids_are_materials ? m : next_id++;
        b.name = "material_" + std::to_string(m);
        b.cells = std::move(cells);
        blocks.push_back(std::move(b));
    }
    return blocks;
}

/// One Exodus variable: component `component` of `array`.
struct Variable {
    const DataArray* array = nullptr;
    int component = 0;
    std::string name;
};

std::vector<Variable> make_variables(const std::vector<DataArray>& arrays, const DataArray* skip) {
    std::vector<Variable> vars;
    for (const DataArray& a : arrays) {
        if (&a == skip) continue;
        for (int c = 0; c < a.components; ++c) {
            std::string name = a.name;
            if (a.components == 2 || a.components == 3) name.append({'_', "XYZ"[c]});
            else if (a.components > 3) name.append("_").append(std::to_string(c));  // (GCC 12 -Wrestrict false positive with operator+)
            vars.push_back({&a, c, name});
        }
    }
    return vars;
}

class ExodusFile {
public:
    explicit ExodusFile(const std::filesystem::path& path) : path_(path.string()) {
        int cpu_word_size = 8, io_word_size = 8;
        id_ = ex_create(path_.c_str(), EX_CLOBBER, &cpu_word_size, &io_word_size);
        // The library turns netCDF fill off and writes a name's characters without padding the
        // rest of its fixed-width slot, which then holds leftover buffer bytes (seen: doubles
        // after a nodal variable name, which breaks meshio's UTF-8 decode). Filling the file
        // first makes the padding NULs.
        int old_mode = 0;
        if (id_ >= 0) fill_status_ = nc_set_fill(id_, NC_FILL, &old_mode);
    }
    ~ExodusFile() {
        if (id_ >= 0) ex_close(id_);
    }
    ExodusFile(const ExodusFile&) = delete;
    ExodusFile& operator=(const ExodusFile&) = delete;

    int id() const { return id_; }
    int fill_status() const { return fill_status_; }
    /// Closes the file, reporting whether the final flush worked.
    int close() {
        int status = ex_close(id_);
        id_ = -1;
        return status;
    }
    Error failure(const char* call, int status) const {
        return make_error(ErrorCode::io, path_ + ": " + call + " failed (exodus status " + std::to_string(status) + ")");
    }

private:
    std::string path_;
    int id_ = -1;
    int fill_status_ = 0;
};

std::vector<char*> name_pointers(std::vector<std::string>& names) {
    std::vector<char*> p;
    for (auto& n : names) p.push_back(n.data());
    return p;
}

}  // namespace

Status write_exodus_file(const std::filesystem::path& path, const VolumeData& data) {
    const auto n_points = static_cast<std::int64_t>(data.points.size());
    for (std::size_t h = 0; h < data.hexes.size(); ++h)
        for (std::int32_t v : data.hexes[h])
            if (v < 0 || v >= n_points)
                return make_error(ErrorCode::invalid, path.string() + ": hex " + std::to_string(h) + " has vertex index " +
                                                          std::to_string(v) + " out of range");
    for (const auto* arrays : {&data.cell_data, &data.point_data}) {
        std::size_t n = arrays == &data.cell_data ? data.hexes.size() : data.points.size();
        for (const DataArray& a : *arrays)
            if (a.components <= 0 || a.values.size() != n * static_cast<std::size_t>(a.components))
                return make_error(ErrorCode::invalid, path.string() + ": data array '" + a.name + "' has " +
                                                          std::to_string(a.values.size()) + " values for " + std::to_string(n) +
                                                          " entities");
    }

    const DataArray* material = nullptr;
    std::vector<Block> blocks = make_blocks(data, material);
    std::vector<Variable> element_vars = make_variables(data.cell_data, material);
    std::vector<Variable> nodal_vars = make_variables(data.point_data, nullptr);

    ExodusFile file(path);
    if (file.id() < 0) return file.failure("ex_create", file.id());
    if (file.fill_status() != NC_NOERR) return file.failure("nc_set_fill", file.fill_status());
    const int exo = file.id();
    int status = 0;

    std::size_t longest = 32;
    for (const auto* vars : {&element_vars, &nodal_vars})
        for (const Variable& v : *vars) longest = std::max(longest, v.name.size());
    if ((status = ex_set_max_name_length(exo, static_cast<int>(std::min<std::size_t>(longest, 80)))) < 0)
        return file.failure("ex_set_max_name_length", status);

    if ((status = ex_put_init(exo, "hexsheet hex mesh", 3, n_points, static_cast<std::int64_t>(data.hexes.size()),
                              static_cast<std::int64_t>(blocks.size()), 0, 0)) < 0)
        return file.failure("ex_put_init", status);

    std::vector<double> x(data.points.size()), y(data.points.size()), z(data.points.size());
    for (std::size_t i = 0; i < data.points.size(); ++i) {
        x[i] = data.points[i].x;
        y[i] = data.points[i].y;
        z[i] = data.points[i].z;
    }
    if ((status = ex_put_coord(exo, x.data(), y.data(), z.data())) < 0) return file.failure("ex_put_coord", status);
    std::vector<std::string> coordinate_names{"x", "y", "z"};
    auto coordinate_pointers = name_pointers(coordinate_names);
    if ((status = ex_put_coord_names(exo, coordinate_pointers.data())) < 0) return file.failure("ex_put_coord_names", status);

    std::vector<int> connectivity;
    for (const Block& b : blocks) {
        if ((status = ex_put_block(exo, EX_ELEM_BLOCK, b.id, "HEX8", static_cast<std::int64_t>(b.cells.size()), 8, 0, 0, 0)) < 0)
            return file.failure("ex_put_block", status);
        connectivity.clear();
        connectivity.reserve(8 * b.cells.size());
        for (std::size_t c : b.cells)
            for (std::int32_t v : data.hexes[c]) connectivity.push_back(v + 1);  // Exodus HEX8 order is VTK order
        if ((status = ex_put_conn(exo, EX_ELEM_BLOCK, b.id, connectivity.data(), nullptr, nullptr)) < 0)
            return file.failure("ex_put_conn", status);
        if ((status = ex_put_name(exo, EX_ELEM_BLOCK, b.id, b.name.c_str())) < 0) return file.failure("ex_put_name", status);
    }

    if (!element_vars.empty() || !nodal_vars.empty()) {
        const double time = 0.0;
        if ((status = ex_put_time(exo, 1, &time)) < 0) return file.failure("ex_put_time", status);
    }
    if (!element_vars.empty() && !blocks.empty()) {
        if ((status = ex_put_variable_param(exo, EX_ELEM_BLOCK, static_cast<int>(element_vars.size()))) < 0)
            return file.failure("ex_put_variable_param", status);
        std::vector<std::string> names;
        for (const Variable& v : element_vars) names.push_back(v.name);
        auto pointers = name_pointers(names);
        if ((status = ex_put_variable_names(exo, EX_ELEM_BLOCK, static_cast<int>(names.size()), pointers.data())) < 0)
            return file.failure("ex_put_variable_names", status);
        std::vector<int> truth(blocks.size() * element_vars.size(), 1);
        if ((status = ex_put_truth_table(exo, EX_ELEM_BLOCK, static_cast<int>(blocks.size()),
                                         static_cast<int>(element_vars.size()), truth.data())) < 0)
            return file.failure("ex_put_truth_table", status);
        std::vector<double> values;
        for (std::size_t k = 0; k < element_vars.size(); ++k) {
            const Variable& v = element_vars[k];
            for (const Block& b : blocks) {
                values.clear();
                for (std::size_t c : b.cells)
                    values.push_back(v.array->values[c * static_cast<std::size_t>(v.array->components) + static_cast<std::size_t>(v.component)]);
                if ((status = ex_put_var(exo, 1, EX_ELEM_BLOCK, static_cast<int>(k) + 1, b.id,
                                         static_cast<std::int64_t>(values.size()), values.data())) < 0)
                    return file.failure("ex_put_var (element)", status);
            }
        }
    }
    if (!nodal_vars.empty()) {
        if ((status = ex_put_variable_param(exo, EX_NODAL, static_cast<int>(nodal_vars.size()))) < 0)
            return file.failure("ex_put_variable_param", status);
        std::vector<std::string> names;
        for (const Variable& v : nodal_vars) names.push_back(v.name);
        auto pointers = name_pointers(names);
        if ((status = ex_put_variable_names(exo, EX_NODAL, static_cast<int>(names.size()), pointers.data())) < 0)
            return file.failure("ex_put_variable_names", status);
        std::vector<double> values(data.points.size());
        for (std::size_t k = 0; k < nodal_vars.size(); ++k) {
            const Variable& v = nodal_vars[k];
            for (std::size_t i = 0; i < data.points.size(); ++i)
                values[i] = v.array->values[i * static_cast<std::size_t>(v.array->components) + static_cast<std::size_t>(v.component)];
            if ((status = ex_put_var(exo, 1, EX_NODAL, static_cast<int>(k) + 1, 1, n_points, values.data())) < 0)
                return file.failure("ex_put_var (nodal)", status);
        }
    }
    if ((status = file.close()) < 0) return file.failure("ex_close", status);
    return Ok{};
}

}  // namespace hexsheet

#else  // !HEXSHEET_HAVE_EXODUS

namespace hexsheet {

Status write_exodus_file(const std::filesystem::path& path, const VolumeData& /*data*/) {
    return make_error(ErrorCode::unsupported, path.string() + ": this hexsheet was built without Exodus II support");
}

}  // namespace hexsheet

#endif
