#include "hexsheet/sheet/background_grid.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "hexsheet/hex/grid.h"

namespace hexsheet {

double size_for_target_hexes(double volume, double area, std::size_t target_hexes) {
    // hexes(h) = V / h^3 + 1.5 A / h^2 falls monotonically in h: bisect on log h.
    const double n = static_cast<double>(target_hexes);
    auto hexes = [&](double h) { return volume / (h * h * h) + 1.5 * area / (h * h); };
    double lo = std::cbrt(volume / n) * 1e-3, hi = std::cbrt(volume / n) * 10.0;
    for (int i = 0; i < 200 && hi / lo > 1.0 + 1e-12; ++i) {
        const double mid = std::sqrt(lo * hi);
        (hexes(mid) > n ? lo : hi) = mid;
    }
    return std::sqrt(lo * hi);
}

std::vector<std::uint8_t> band_cells(const BackgroundGrid& grid, const GridBand& band) {
    constexpr int block = 4;
    const std::size_t nx = static_cast<std::size_t>(grid.nx), ny = static_cast<std::size_t>(grid.ny), nz = static_cast<std::size_t>(grid.nz);
    const std::size_t bx = (nx + block - 1) / block, by = (ny + block - 1) / block, bz = (nz + block - 1) / block;
    const double h = grid.size;
    auto point = [&](double i, double j, double k) { return grid.lo + Vec3{i * h, j * h, k * h}; };
    // The winding number at the blocks' corners (each shared by up to 8 blocks), clamped to the grid.
    std::vector<Vec3> corners;
    corners.reserve((bx + 1) * (by + 1) * (bz + 1));
    for (std::size_t k = 0; k <= bz; ++k)
        for (std::size_t j = 0; j <= by; ++j)
            for (std::size_t i = 0; i <= bx; ++i)
                corners.push_back(point(static_cast<double>(std::min(i * block, nx)), static_cast<double>(std::min(j * block, ny)),
                                        static_cast<double>(std::min(k * block, nz))));
    const std::vector<double> corner_w = band.winding.at(corners);
    auto corner = [&](std::size_t i, std::size_t j, std::size_t k) { return corner_w[i + (bx + 1) * (j + (by + 1) * k)]; };
    std::vector<std::uint8_t> keep(nx * ny * nz, 0);
    for (std::size_t k = 0; k < bz; ++k)
        for (std::size_t j = 0; j < by; ++j)
            for (std::size_t i = 0; i < bx; ++i) {
                const std::size_t i0 = i * block, j0 = j * block, k0 = k * block;
                const std::size_t i1 = std::min(i0 + block, nx), j1 = std::min(j0 + block, ny), k1 = std::min(k0 + block, nz);
                const Vec3 lo = point(double(i0), double(j0), double(k0)), hi = point(double(i1), double(j1), double(k1));
                const Vec3 centre = (lo + hi) * 0.5;
                const double half_diagonal = 0.5 * length(hi - lo);
                bool needed = length(band.surface.closest(centre).point - centre) <= half_diagonal + band.cells * h;
                for (std::size_t c = 0; c < 8 && !needed; ++c) needed = corner(i + (c & 1), j + ((c >> 1) & 1), k + (c >> 2)) >= 0.05;
                needed = needed || band.winding.at(centre) >= 0.05;
                if (!needed) continue;
                for (std::size_t kk = k0; kk < k1; ++kk)
                    for (std::size_t jj = j0; jj < j1; ++jj)
                        for (std::size_t ii = i0; ii < i1; ++ii) keep[ii + nx * (jj + ny * kk)] = 1;
            }
    return keep;
}

Result<BackgroundGrid> make_background_grid(const Vec3& box_min, const Vec3& box_max, double volume, double area,
                                            const BackgroundGridOptions& options, const GridBand* band) {
    if (band && !(band->cells >= 0.0)) return make_error(ErrorCode::invalid, "background grid: the band must be at least 0 cells wide");
    const Vec3 extent = box_max - box_min;
    if (!(extent.x > 0 && extent.y > 0 && extent.z > 0) || !std::isfinite(extent.x + extent.y + extent.z))
        return make_error(ErrorCode::invalid, "background grid: the surface's bounding box is flat or not finite");
    double h = options.size;
    if (h == 0.0) {
        if (options.target_hexes == 0) return make_error(ErrorCode::invalid, "background grid: the target hex count must be positive");
        if (!(volume > 0) || !(area > 0))
            return make_error(ErrorCode::invalid, "background grid: the surface encloses no volume, so --cells cannot size the grid; give --size");
        h = size_for_target_hexes(volume, area, options.target_hexes);
    }
    if (!(h > 0) || !std::isfinite(h)) return make_error(ErrorCode::invalid, "background grid: the cell size must be positive and finite");
    const Vec3 span = extent * (1.0 + options.margin);
    auto count = [&](double length) { return std::max(1.0, std::ceil(length / h)); };
    const double nx = count(span.x), ny = count(span.y), nz = count(span.z);
    const double cells = nx * ny * nz;
    if (cells > static_cast<double>(options.max_cells)) {
        const double fit = h * std::cbrt(cells / static_cast<double>(options.max_cells));
        return make_error(ErrorCode::invalid, "background grid: size " + std::to_string(h) + " needs " + std::to_string(static_cast<long long>(cells)) +
                                                  " cells, over the limit of " + std::to_string(options.max_cells) + "; a size of at least " +
                                                  std::to_string(fit) + " fits");
    }
    // Sized for a hex count, a grid needs a few cells per hex it keeps (bunny00: 2); a surface
    // whose thin extents are far below the cell (a sliver 4e10 long and 1 wide took 1.9 million
    // hexes and two minutes for --cells 100) needs far more, and no mesh of it at that size is any
    // use.
    const double sized_limit = std::max(100.0 * static_cast<double>(options.target_hexes), 1e6);
    if (options.size == 0.0 && cells > sized_limit)
        return make_error(ErrorCode::invalid, "background grid: cells of size " + std::to_string(h) + ", sized for " + std::to_string(options.target_hexes) +
                                                  " hexes, need " + std::to_string(static_cast<long long>(cells)) + " grid cells, over " +
                                                  std::to_string(static_cast<long long>(sized_limit)) +
                                                  ": the surface is far thinner than its bounding box is long; give --size");
    BackgroundGrid grid;
    grid.nx = static_cast<int>(nx);
    grid.ny = static_cast<int>(ny);
    grid.nz = static_cast<int>(nz);
    grid.size = h;
    const Vec3 centre = (box_min + box_max) * 0.5;
    const Vec3 half{nx * h * 0.5, ny * h * 0.5, nz * h * 0.5};
    grid.lo = centre - half;
    grid.hi = centre + half;
    if (band) {
        grid.built = band_cells(grid, *band);
        grid.mesh = make_grid_part(grid.nx, grid.ny, grid.nz, grid.lo, grid.hi, grid.built);
    } else grid.mesh = make_grid(grid.nx, grid.ny, grid.nz, grid.lo, grid.hi);
    return grid;
}

}  // namespace hexsheet
