#include "hexsheet/sheet/thin_parts.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace hexsheet {

ThinPartMarks mark_thin_parts(const BackgroundGrid& grid, const TriangleSurface& surface, double thickness) {
    ThinPartMarks out;
    const int nx = grid.nx, ny = grid.ny, nz = grid.nz;
    out.marks.assign(static_cast<std::size_t>(nx + 1) * static_cast<std::size_t>(ny + 1) * static_cast<std::size_t>(nz + 1), 0);
    const auto points = surface.points();
    const auto triangles = surface.triangles();
    const double half = 0.5 * thickness;
    // Per triangle: the grid cell holding its centre if the part or the gap there is thin, else -1.
    std::vector<std::int64_t> cell_of(triangles.size(), -1);
    tbb::parallel_for(std::size_t{0}, triangles.size(), [&](std::size_t t) {
        const auto& tri = triangles[t];
        const Vec3 a = points[static_cast<std::size_t>(tri[0])], b = points[static_cast<std::size_t>(tri[1])], c = points[static_cast<std::size_t>(tri[2])];
        const Vec3 n = cross(b - a, c - a);
        const double area2 = length(n);
        if (!(area2 > 0)) return;
        const Vec3 normal = n / area2, centre = (a + b + c) / 3.0;
        auto thin_towards = [&](double side) {
            for (double d = half; d > 0.2 * half; d *= 0.5) {
                const SurfacePoint other = surface.closest(centre + normal * (side * d));
                // Across a gap only walls that face each other count: a crease where a limb meets
                // the body has its far side at an angle, and nothing there is lost.
                if (other.distance < 0.9 * d && dot(other.normal, normal) < (side > 0.0 ? -0.8 : 0.0)) return true;
            }
            return false;
        };
        if (!thin_towards(-1.0) && !thin_towards(1.0)) return;
        const Vec3 g = (centre - grid.lo) / grid.size;
        const double i = std::floor(g.x), j = std::floor(g.y), k = std::floor(g.z);
        if (!(i >= 0 && j >= 0 && k >= 0 && i < nx && j < ny && k < nz)) return;
        cell_of[t] = static_cast<std::int64_t>(i) + static_cast<std::int64_t>(nx) * (static_cast<std::int64_t>(j) + static_cast<std::int64_t>(ny) * static_cast<std::int64_t>(k));
    });
    // The thin cells, then boxes around them: each group of thin cells within two cells of each
    // other gets its bounding box, and boxes that a cell could touch both of are merged, until
    // none can. Every cell outside the boxes then touches at most one box, at a node, an edge or a
    // face, which a template takes; marking the thin cells alone would leave concave corners that
    // the closure fills ever further (a diagonal staircase fills its whole quadrant).
    std::vector<std::uint8_t> thin(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * static_cast<std::size_t>(nz), 0);
    std::vector<std::int64_t> cells;
    for (std::int64_t cell : cell_of) {
        if (cell < 0) continue;
        ++out.thin_samples;
        if (!thin[static_cast<std::size_t>(cell)]) cells.push_back(cell);
        thin[static_cast<std::size_t>(cell)] = 1;
    }
    struct Box {
        std::array<int, 3> lo, hi;
    };
    auto ijk = [&](std::int64_t cell) {
        return std::array<int, 3>{static_cast<int>(cell % nx), static_cast<int>((cell / nx) % ny), static_cast<int>(cell / (static_cast<std::int64_t>(nx) * ny))};
    };
    std::vector<Box> boxes;
    {
        std::vector<std::int32_t> group(thin.size(), -1);
        for (std::int64_t seed : cells) {
            if (group[static_cast<std::size_t>(seed)] >= 0) continue;
            const std::int32_t id = static_cast<std::int32_t>(boxes.size());
            Box box{ijk(seed), ijk(seed)};
            std::vector<std::int64_t> stack{seed};
            group[static_cast<std::size_t>(seed)] = id;
            while (!stack.empty()) {
                const auto c = ijk(stack.back());
                stack.pop_back();
                for (int a = 0; a < 3; ++a) {
                    box.lo[static_cast<std::size_t>(a)] = std::min(box.lo[static_cast<std::size_t>(a)], c[static_cast<std::size_t>(a)]);
                    box.hi[static_cast<std::size_t>(a)] = std::max(box.hi[static_cast<std::size_t>(a)], c[static_cast<std::size_t>(a)]);
                }
                for (int dk = -2; dk <= 2; ++dk)
                    for (int dj = -2; dj <= 2; ++dj)
                        for (int di = -2; di <= 2; ++di) {
                            const int i = c[0] + di, j = c[1] + dj, k = c[2] + dk;
                            if (i < 0 || j < 0 || k < 0 || i >= nx || j >= ny || k >= nz) continue;
                            const std::int64_t n = i + static_cast<std::int64_t>(nx) * (j + static_cast<std::int64_t>(ny) * k);
                            if (!thin[static_cast<std::size_t>(n)] || group[static_cast<std::size_t>(n)] >= 0) continue;
                            group[static_cast<std::size_t>(n)] = id;
                            stack.push_back(n);
                        }
            }
            boxes.push_back(box);
        }
    }
    auto near = [](const Box& a, const Box& b) {
        for (std::size_t x = 0; x < 3; ++x)
            if (b.lo[x] > a.hi[x] + 2 || a.lo[x] > b.hi[x] + 2) return false;
        return true;
    };
    for (bool merged = true; merged;) {
        merged = false;
        for (std::size_t a = 0; a < boxes.size() && !merged; ++a)
            for (std::size_t b = a + 1; b < boxes.size(); ++b) {
                if (!near(boxes[a], boxes[b])) continue;
                for (std::size_t x = 0; x < 3; ++x) {
                    boxes[a].lo[x] = std::min(boxes[a].lo[x], boxes[b].lo[x]);
                    boxes[a].hi[x] = std::max(boxes[a].hi[x], boxes[b].hi[x]);
                }
                boxes.erase(boxes.begin() + static_cast<std::ptrdiff_t>(b));
                merged = true;
                break;
            }
    }
    out.boxes = boxes.size();
    for (const Box& box : boxes) {
        out.marked_cells += static_cast<std::size_t>(box.hi[0] - box.lo[0] + 1) * static_cast<std::size_t>(box.hi[1] - box.lo[1] + 1) *
                            static_cast<std::size_t>(box.hi[2] - box.lo[2] + 1);
        for (int k = box.lo[2]; k <= box.hi[2] + 1; ++k)  // nodes, one more than cells
            for (int j = box.lo[1]; j <= box.hi[1] + 1; ++j)
                for (int i = box.lo[0]; i <= box.hi[0] + 1; ++i)
                    out.marks[static_cast<std::size_t>(i) + static_cast<std::size_t>(nx + 1) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(ny + 1) * static_cast<std::size_t>(k))] = 1;
    }
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        const auto& tri = triangles[t];
        const Vec3 a = points[static_cast<std::size_t>(tri[0])], b = points[static_cast<std::size_t>(tri[1])], c = points[static_cast<std::size_t>(tri[2])];
        const Vec3 g = ((a + b + c) / 3.0 - grid.lo) / grid.size;
        const std::array<double, 3> x{std::floor(g.x), std::floor(g.y), std::floor(g.z)};
        for (const Box& box : boxes) {
            bool in = true;
            for (std::size_t d = 0; d < 3 && in; ++d) in = x[d] >= box.lo[d] && x[d] <= box.hi[d];
            if (!in) continue;
            out.boxed_area += 0.5 * length(cross(b - a, c - a));
            break;
        }
    }
    return out;
}

}  // namespace hexsheet
