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

Result<BackgroundGrid> make_background_grid(const Vec3& box_min, const Vec3& box_max, double volume, double area,
                                            const BackgroundGridOptions& options) {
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
    BackgroundGrid grid;
    grid.nx = static_cast<int>(nx);
    grid.ny = static_cast<int>(ny);
    grid.nz = static_cast<int>(nz);
    grid.size = h;
    const Vec3 centre = (box_min + box_max) * 0.5;
    const Vec3 half{nx * h * 0.5, ny * h * 0.5, nz * h * 0.5};
    grid.lo = centre - half;
    grid.hi = centre + half;
    grid.mesh = make_grid(grid.nx, grid.ny, grid.nz, grid.lo, grid.hi);
    return grid;
}

}  // namespace hexsheet
