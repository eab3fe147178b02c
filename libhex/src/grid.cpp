#include "hexsheet/hex/grid.h"

#include <stdexcept>
#include <string>

namespace hexsheet {

HexMesh make_grid(int nx, int ny, int nz, const Vec3& lo, const Vec3& hi) {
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
    HexMesh mesh;
    mesh.reserve(static_cast<std::size_t>(vertex_total), static_cast<std::size_t>(cell_total));
    for (int k = 0; k <= nz; ++k)
        for (int j = 0; j <= ny; ++j)
            for (int i = 0; i <= nx; ++i)
                mesh.add_vertex({lo.x + (hi.x - lo.x) * i / nx, lo.y + (hi.y - lo.y) * j / ny, lo.z + (hi.z - lo.z) * k / nz});
    auto v = [&](int i, int j, int k) { return Vertex(i + (nx + 1) * (j + (ny + 1) * k)); };
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i)
                mesh.add_cell({v(i, j, k), v(i + 1, j, k), v(i + 1, j + 1, k), v(i, j + 1, k),
                               v(i, j, k + 1), v(i + 1, j, k + 1), v(i + 1, j + 1, k + 1), v(i, j + 1, k + 1)});
    return mesh;
}

}  // namespace hexsheet
