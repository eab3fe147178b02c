#include "hexsheet/hex/io/formats.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include "hexsheet/hex/io/abaqus.h"
#include "hexsheet/hex/io/exodus.h"
#include "hexsheet/hex/io/gmsh.h"
#include "hexsheet/hex/io/medit.h"
#include "hexsheet/hex/io/ovm.h"
#include "hexsheet/hex/io/vtk_legacy.h"
#include "hexsheet/hex/io/vtu.h"

namespace hexsheet {

std::optional<MeshFormat> format_from_path(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".vtk") return MeshFormat::vtk_legacy;
    if (ext == ".vtu") return MeshFormat::vtu;
    if (ext == ".msh") return MeshFormat::msh;
    if (ext == ".mesh") return MeshFormat::medit;
    if (ext == ".ovm") return MeshFormat::ovm;
    if (ext == ".inp") return MeshFormat::abaqus;
    if (ext == ".exo" || ext == ".e" || ext == ".ex2") return MeshFormat::exodus;
    return std::nullopt;
}

std::string_view format_name(MeshFormat format) {
    switch (format) {
        case MeshFormat::vtk_legacy: return "vtk";
        case MeshFormat::vtu: return "vtu";
        case MeshFormat::msh: return "msh";
        case MeshFormat::medit: return "mesh";
        case MeshFormat::ovm: return "ovm";
        case MeshFormat::abaqus: return "inp";
        case MeshFormat::exodus: return "exo";
    }
    return "?";
}

bool format_can_read(MeshFormat format) { return format != MeshFormat::abaqus && format != MeshFormat::exodus; }

namespace {

const char* supported_list() { return ".vtk .vtu .msh .mesh .ovm (read and write), .inp .exo (write)"; }

Result<std::string> read_whole_file(const std::filesystem::path& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) return make_error(ErrorCode::io, path.string() + ": is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) return make_error(ErrorCode::io, path.string() + ": cannot open: " + std::strerror(errno));
    std::ostringstream buffer;
    buffer << in.rdbuf();
    if (in.bad()) return make_error(ErrorCode::io, path.string() + ": read error");
    return buffer.str();
}

/// A temporary file beside `target` (same folder, so the final rename is atomic).
std::filesystem::path temporary_beside(const std::filesystem::path& target) {
    std::random_device rd;
    std::ostringstream name;
    name << "." << target.filename().string() << ".tmp" << std::hex << rd();
    return target.parent_path() / name.str();
}

Status commit_temporary(const std::filesystem::path& temporary, const std::filesystem::path& target) {
    std::error_code ec;
    std::filesystem::rename(temporary, target, ec);
    if (ec) {
        std::filesystem::remove(temporary, ec);
        return make_error(ErrorCode::io, target.string() + ": cannot replace: " + ec.message());
    }
    return Ok{};
}

Status write_bytes_atomically(const std::filesystem::path& target, const std::string& bytes) {
    std::filesystem::path temporary = temporary_beside(target);
    {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        if (!out) return make_error(ErrorCode::io, target.string() + ": cannot write: " + std::strerror(errno));
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        out.flush();
        if (!out) {
            std::error_code ec;
            std::filesystem::remove(temporary, ec);
            return make_error(ErrorCode::io, target.string() + ": write failed (disk full?)");
        }
    }
    return commit_temporary(temporary, target);
}

}  // namespace

Status validate_volume(const VolumeData& data) {
    const std::size_t n = data.points.size();
    if (n > static_cast<std::size_t>(INT32_MAX)) return make_error(ErrorCode::invalid, "too many points for 32-bit indices");
    for (std::size_t c = 0; c < data.hexes.size(); ++c)
        for (int i = 0; i < 8; ++i) {
            std::int32_t v = data.hexes[c][i];
            if (v < 0 || static_cast<std::size_t>(v) >= n)
                return make_error(ErrorCode::invalid, "hex " + std::to_string(c) + " corner " + std::to_string(i) + " refers to point " +
                                                          std::to_string(v) + " of " + std::to_string(n));
        }
    for (const auto& a : data.cell_data)
        if (a.components < 1 || a.values.size() != data.hexes.size() * static_cast<std::size_t>(a.components))
            return make_error(ErrorCode::invalid, "cell data '" + a.name + "' has " + std::to_string(a.values.size()) + " values for " +
                                                      std::to_string(data.hexes.size()) + " cells");
    for (const auto& a : data.point_data)
        if (a.components < 1 || a.values.size() != n * static_cast<std::size_t>(a.components))
            return make_error(ErrorCode::invalid, "point data '" + a.name + "' has " + std::to_string(a.values.size()) + " values for " +
                                                      std::to_string(n) + " points");
    return Ok{};
}

Result<VolumeData> read_volume(const std::filesystem::path& path) {
    auto format = format_from_path(path);
    if (!format)
        return make_error(ErrorCode::unsupported, path.string() + ": unknown mesh format '" + path.extension().string() + "'; hexsheet reads " + supported_list());
    if (!format_can_read(*format))
        return make_error(ErrorCode::unsupported, path.string() + ": hexsheet writes ." + std::string(format_name(*format)) + " files but does not read them");
    auto bytes = read_whole_file(path);
    if (!bytes) return bytes.error();
    const std::string& content = bytes.value();
    const std::string name = path.string();
    if (content.empty()) return make_error(ErrorCode::parse, name + ": the file is empty");
    Result<VolumeData> result = [&]() -> Result<VolumeData> {
        switch (*format) {
            case MeshFormat::vtk_legacy: return parse_vtk_legacy(content, name);
            case MeshFormat::vtu: return parse_vtu(content, name);
            case MeshFormat::msh: return parse_msh(content, name);
            case MeshFormat::medit: return parse_medit(content, name);
            case MeshFormat::ovm: return parse_ovm(content, name);
            default: return make_error(ErrorCode::unsupported, name + ": not readable");
        }
    }();
    if (!result) return result;
    Status valid = validate_volume(result.value());
    if (!valid) return make_error(ErrorCode::parse, name + ": " + valid.error().message);
    return result;
}

Status write_volume(const std::filesystem::path& path, const VolumeData& data, const WriteOptions& options) {
    auto format = format_from_path(path);
    if (!format)
        return make_error(ErrorCode::unsupported, path.string() + ": unknown mesh format '" + path.extension().string() + "'; hexsheet writes " + supported_list());
    Status valid = validate_volume(data);
    if (!valid) return make_error(ErrorCode::invalid, path.string() + ": " + valid.error().message);
    if (*format == MeshFormat::exodus) {
        std::filesystem::path temporary = temporary_beside(path);
        Status written = write_exodus_file(temporary, data);
        if (!written) {
            std::error_code ec;
            std::filesystem::remove(temporary, ec);
            return written;
        }
        return commit_temporary(temporary, path);
    }
    std::string bytes;
    try {
    switch (*format) {
        case MeshFormat::vtk_legacy: bytes = format_vtk_legacy(data, options); break;
        case MeshFormat::vtu: bytes = format_vtu(data, options); break;
        case MeshFormat::msh: bytes = format_msh(data, options); break;
        case MeshFormat::medit: bytes = format_medit(data, options); break;
        case MeshFormat::ovm: bytes = format_ovm(data, options); break;
        case MeshFormat::abaqus: bytes = format_abaqus(data, options); break;
        case MeshFormat::exodus: break;
    }
    } catch (const std::invalid_argument& e) {
        // A mesh the format cannot represent (e.g. a collapsed hex in OVM): nothing was written.
        return make_error(ErrorCode::invalid, path.string() + ": " + e.what());
    }
    return write_bytes_atomically(path, bytes);
}

}  // namespace hexsheet
