#include "hexsheet/hex/grid.h"

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace hexsheet {
namespace {

void check_grid(int nx, int ny, int nz, const Vec3& lo, const Vec3& hi) {
    if (nx < 1 || ny < 1 || nz < 1)
        throw std::invalid_argument("make_grid: dimensions must be >= 1, got " + std::to_string(nx) + " x " + std::to_string(ny) + " x " + std::to_string(nz));
    if (!(hi.x > lo.x && hi.y > lo.y && hi.z > lo.z))
        throw std::invalid_argument("make_grid: the box must have hi > lo in every direction");
    // In double, so no product can overflow; the limit is the kernel's (faces: 4 slots each).
    const double cell_total = static_cast<double>(nx) * ny * nz;
    const double vertex_total = (nx + 1.0) * (ny + 1.0) * (nz + 1.0);
    if (4.0 * (3.0 * cell_total + 2.0 * (static_cast<double>(nx) * ny + static_cast<double>(ny) * nz + static_cast<double>(nx) * nz)) >= 2147483647.0 ||
        vertex_total >= 2147483647.0)
        throw std::invalid_argument("make_grid: " + std::to_string(nx) + " x " + std::to_string(ny) + " x " + std::to_string(nz) +
                                    " cells exceed the kernel's 32-bit handles");
}

/// The cells for which keep(cell index) holds, and their vertices, in the grid's order.
template <typename Keep>
HexMesh build_grid(int nx, int ny, int nz, const Vec3& lo, const Vec3& hi, std::size_t kept_cells, Keep keep) {
    const std::size_t sx = static_cast<std::size_t>(nx), sy = static_cast<std::size_t>(ny), sz = static_cast<std::size_t>(nz);
    const std::size_t vertex_total = (sx + 1) * (sy + 1) * (sz + 1);
    auto grid_vertex = [&](std::size_t i, std::size_t j, std::size_t k) { return i + (sx + 1) * (j + (sy + 1) * k); };
    // The vertices of kept cells, numbered in grid order.
    constexpr std::int32_t unused = std::numeric_limits<std::int32_t>::max();
    std::vector<std::int32_t> index(vertex_total, unused);
    for (std::size_t k = 0; k < sz; ++k)
        for (std::size_t j = 0; j < sy; ++j)
            for (std::size_t i = 0; i < sx; ++i) {
                if (!keep(i + sx * (j + sy * k))) continue;
                for (std::size_t dk = 0; dk < 2; ++dk)
                    for (std::size_t dj = 0; dj < 2; ++dj)
                        for (std::size_t di = 0; di < 2; ++di) index[grid_vertex(i + di, j + dj, k + dk)] = 0;
            }
    std::size_t used = 0;
    for (std::int32_t& v : index)
        if (v != unused) v = static_cast<std::int32_t>(used++);
    HexMesh mesh;
    mesh.reserve(used, kept_cells);
    for (std::size_t k = 0; k <= sz; ++k)
        for (std::size_t j = 0; j <= sy; ++j)
            for (std::size_t i = 0; i <= sx; ++i)
                if (index[grid_vertex(i, j, k)] != unused)
                    mesh.add_vertex({lo.x + (hi.x - lo.x) * static_cast<double>(i) / nx, lo.y + (hi.y - lo.y) * static_cast<double>(j) / ny,
                                     lo.z + (hi.z - lo.z) * static_cast<double>(k) / nz});
    auto v = [&](std::size_t i, std::size_t j, std::size_t k) { return Vertex(index[grid_vertex(i, j, k)]); };
    for (std::size_t k = 0; k < sz; ++k)
        for (std::size_t j = 0; j < sy; ++j)
            for (std::size_t i = 0; i < sx; ++i)
                if (keep(i + sx * (j + sy * k)))
                    mesh.add_cell({v(i, j, k), v(i + 1, j, k), v(i + 1, j + 1, k), v(i, j + 1, k), v(i, j, k + 1), v(i + 1, j, k + 1),
                                   v(i + 1, j + 1, k + 1), v(i, j + 1, k + 1)});
    return mesh;
}

}  // namespace

HexMesh make_grid(int nx, int ny, int nz, const Vec3& lo, const Vec3& hi) {
    check_grid(nx, ny, nz, lo, hi);
    const std::size_t cells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * static_cast<std::size_t>(nz);
    return build_grid(nx, ny, nz, lo, hi, cells, [](std::size_t) { return true; });
}

HexMesh make_grid_part(int nx, int ny, int nz, const Vec3& lo, const Vec3& hi, std::span<const std::uint8_t> keep) {
    check_grid(nx, ny, nz, lo, hi);
    const std::size_t cells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * static_cast<std::size_t>(nz);
    if (keep.size() != cells)
        throw std::invalid_argument("make_grid_part: keep has " + std::to_string(keep.size()) + " entries for a grid of " + std::to_string(cells) + " cells");
    std::size_t kept = 0;
    for (std::uint8_t k : keep) kept += k != 0;
    return build_grid(nx, ny, nz, lo, hi, kept, [&](std::size_t c) { return keep[c] != 0; });
}

}  // namespace hexsheet
