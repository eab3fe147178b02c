#include "hexsheet/sheet/thin_parts.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace hexsheet {

namespace {

// The grid cell i + nx (j + ny k) holding p, or -1 outside the grid.
std::int64_t cell_holding(const BackgroundGrid& grid, const Vec3& p) {
    const Vec3 g = (p - grid.lo) / grid.size;
    const double i = std::floor(g.x), j = std::floor(g.y), k = std::floor(g.z);
    if (!(i >= 0 && j >= 0 && k >= 0 && i < grid.nx && j < grid.ny && k < grid.nz)) return -1;
    return static_cast<std::int64_t>(i) + static_cast<std::int64_t>(grid.nx) * (static_cast<std::int64_t>(j) + static_cast<std::int64_t>(grid.ny) * static_cast<std::int64_t>(k));
}

// The grid cells to refine around, and the triangles whose samples put them there.
struct FlaggedCells {
    std::vector<std::int64_t> cells;      ///< may repeat
    std::vector<std::uint8_t> triangles;  ///< per triangle, 1: flagged

    void add(const FlaggedCells& other) {
        cells.insert(cells.end(), other.cells.begin(), other.cells.end());
        for (std::size_t t = 0; t < triangles.size(); ++t) triangles[t] |= other.triangles[t];
    }
};

// The cells holding the centres of the triangles where the part or the gap is thinner than
// `thickness`.
FlaggedCells thin_sample_cells(const BackgroundGrid& grid, const TriangleSurface& surface, double thickness) {
    const auto points = surface.points();
    const auto triangles = surface.triangles();
    const double half = 0.5 * thickness;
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
        cell_of[t] = cell_holding(grid, centre);
    });
    FlaggedCells out;
    out.triangles.assign(triangles.size(), 0);
    for (std::size_t t = 0; t < triangles.size(); ++t)
        if (cell_of[t] >= 0) {
            out.cells.push_back(cell_of[t]);
            out.triangles[t] = 1;
        }
    return out;
}

// A missed part joins the part the grid holds within about a cell beyond its last missed
// sample: its box reaches that far, or its refined cells may end apart from the coarse solid.
constexpr int missed_margin = 1;

// The cells holding the samples of the surface that no grid cell within two cells of the sample's
// with its centre inside the surface (winding number above 1/2) comes nearer than `reach` to, and
// the triangles they lie on. A triangle's samples are a lattice on it, its corners and edges
// among them, at most half a cell apart, and its centre. On a flat stretch, at any angle to the
// grid, the cells inside come within 0.87 of a cell (half a cube's diagonal: the cube holding the
// point that deep below the surface has its centre inside). The lattice counts where triangles
// are large against the cells: the apex of a spike of a few long triangles is missed while
// their centres, well down its sides, are held, and the samples along its edges carry the boxes
// down to the part the grid holds (blob-closed at 120k: 4.6 cells short). Each cell centre's
// winding number is taken once.
// The cells held are those with their centre inside the surface (`winding`), or, with `held`
// given (per cell i + nx (j + ny k)), those it marks.
FlaggedCells missed_sample_cells(const BackgroundGrid& grid, const TriangleSurface& surface, const WindingNumber* winding, double reach,
                                 int threads, const std::vector<std::uint8_t>* held = nullptr) {
    const int nx = grid.nx, ny = grid.ny, nz = grid.nz;
    const auto points = surface.points();
    const auto triangles = surface.triangles();
    auto ijk = [&](std::int64_t cell) {
        return std::array<int, 3>{static_cast<int>(cell % nx), static_cast<int>((cell / nx) % ny), static_cast<int>(cell / (static_cast<std::int64_t>(nx) * ny))};
    };
    auto around = [&](std::int64_t cell, auto&& visit) {
        const auto c = ijk(cell);
        for (int k = std::max(c[2] - 2, 0); k <= std::min(c[2] + 2, nz - 1); ++k)
            for (int j = std::max(c[1] - 2, 0); j <= std::min(c[1] + 2, ny - 1); ++j)
                for (int i = std::max(c[0] - 2, 0); i <= std::min(c[0] + 2, nx - 1); ++i)
                    visit(i + static_cast<std::int64_t>(nx) * (j + static_cast<std::int64_t>(ny) * k), i, j, k);
    };
    // Per triangle: its centre, then rows parallel to its longest edge, from that edge to the
    // opposite corner, at most half a cell apart, each row's points at most half a cell apart
    // (the corners among them). About area / (h/2)^2 + a row's worth of points: a sliver costs
    // its length, not its length squared. Its samples start at first[t].
    const double spacing = 0.5 * grid.size;
    auto corner = [&](std::size_t t, int c) { return points[static_cast<std::size_t>(triangles[t][static_cast<std::size_t>(c)])]; };
    auto lattice = [&](std::size_t t, auto&& emit) {
        Vec3 p = corner(t, 0), q = corner(t, 1), o = corner(t, 2);
        emit((p + q + o) / 3.0);
        // p -> q the longest edge, o the corner opposite it.
        if (squared_length(o - q) > squared_length(q - p)) std::swap(p, o);
        if (squared_length(p - o) > squared_length(q - p)) std::swap(q, o);
        const double base = length(q - p);
        const double height = base > 0.0 ? length(cross(q - p, o - p)) / base : 0.0;
        auto divisions = [&](double span) { return std::isfinite(span) ? static_cast<int>(std::clamp(std::ceil(span / spacing), 1.0, 1e6)) : 1; };
        const int rows = divisions(height);
        for (int r = 0; r <= rows; ++r) {
            const double s = static_cast<double>(r) / rows;
            const Vec3 from = p + (o - p) * s, to = q + (o - q) * s;
            const int n = divisions(base * (1.0 - s));
            for (int k = 0; k <= n; ++k) emit(from + (to - from) * (static_cast<double>(k) / n));
        }
    };
    std::vector<std::size_t> first(triangles.size() + 1, 0);
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        std::size_t count = 0;
        lattice(t, [&count](const Vec3&) { ++count; });
        first[t + 1] = first[t] + count;
    }
    const std::size_t samples = first.back();
    std::vector<std::int64_t> home(samples, -1);
    std::vector<Vec3> where(samples);
    tbb::parallel_for(std::size_t{0}, triangles.size(), [&](std::size_t t) {
        std::size_t at = first[t];
        lattice(t, [&](const Vec3& x) {
            where[at] = x;
            home[at] = cell_holding(grid, x);
            ++at;
        });
    });
    // 0: not near the surface, 1: near, to be classified, 2: near and inside (the low two bits);
    // 4: a sample's home whose neighbourhood is listed.
    std::vector<std::uint8_t> state(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * static_cast<std::size_t>(nz), 0);
    std::vector<std::int64_t> near;
    for (std::int64_t h : home) {
        if (h < 0 || (state[static_cast<std::size_t>(h)] & 4)) continue;
        around(h, [&](std::int64_t n, int, int, int) {
            if (state[static_cast<std::size_t>(n)] & 3) return;
            state[static_cast<std::size_t>(n)] |= 1;
            near.push_back(n);
        });
        state[static_cast<std::size_t>(h)] |= 4;
    }
    auto hold = [&](std::size_t i) { state[static_cast<std::size_t>(near[i])] = static_cast<std::uint8_t>((state[static_cast<std::size_t>(near[i])] & 4) | 2); };
    if (held) {
        for (std::size_t i = 0; i < near.size(); ++i)
            if ((*held)[static_cast<std::size_t>(near[i])]) hold(i);
    } else {
        std::vector<Vec3> centres(near.size());
        for (std::size_t i = 0; i < near.size(); ++i) {
            const auto c = ijk(near[i]);
            centres[i] = grid.lo + Vec3{c[0] + 0.5, c[1] + 0.5, c[2] + 0.5} * grid.size;
        }
        const std::vector<double> w = winding->at(centres, threads);
        for (std::size_t i = 0; i < near.size(); ++i)
            if (w[i] > 0.5) hold(i);
    }
    // Per sample: missed or not, and the nearest cell inside among those around it (-1: none).
    std::vector<std::uint8_t> missed(samples, 0);
    std::vector<std::int64_t> nearest_held(samples, -1);
    tbb::parallel_for(std::size_t{0}, samples, [&](std::size_t s) {
        if (home[s] < 0) return;
        const Vec3 p = where[s];
        double nearest = std::numeric_limits<double>::infinity();
        around(home[s], [&](std::int64_t n, int i, int j, int k) {
            if ((state[static_cast<std::size_t>(n)] & 3) != 2) return;
            // The distance from p to the cube of cell (i, j, k), in cells.
            const Vec3 d = (p - grid.lo) / grid.size - Vec3{i + 0.5, j + 0.5, k + 0.5};
            const Vec3 out{std::max(std::abs(d.x) - 0.5, 0.0), std::max(std::abs(d.y) - 0.5, 0.0), std::max(std::abs(d.z) - 0.5, 0.0)};
            const double distance = length(out);
            if (distance < nearest) {
                nearest = distance;
                nearest_held[s] = n;
            }
        });
        missed[s] = !(nearest * grid.size < reach);
    });
    // A missed sample flags its own cell and the nearest cell inside around it: where a missed
    // part joins the part the grid holds, its box then reaches into that part, and the part's
    // refined cells join the coarse solid there (a box a cell short of it left the refined tip of
    // blob-closed's spike an island, dropped).
    FlaggedCells out;
    out.triangles.assign(triangles.size(), 0);
    for (std::size_t t = 0; t < triangles.size(); ++t)
        for (std::size_t k = first[t]; k < first[t + 1]; ++k)
            if (missed[k]) {
                out.cells.push_back(home[k]);
                if (nearest_held[k] >= 0) out.cells.push_back(nearest_held[k]);
                out.triangles[t] = 1;
            }
    return out;
}

// The boxes around the cells `flagged` lists, each grown by `margin` cells, and their marks.
ThinPartMarks boxes_around(const BackgroundGrid& grid, const TriangleSurface& surface, const FlaggedCells& flagged, int margin) {
    ThinPartMarks out;
    const int nx = grid.nx, ny = grid.ny, nz = grid.nz;
    const auto points = surface.points();
    const auto triangles = surface.triangles();
    // The thin cells, then boxes around them: each group of thin cells within two cells of each
    // other gets its bounding box, and boxes that a cell could touch both of are merged, until
    // none can. Every cell outside the boxes then touches at most one box, at a node, an edge or a
    // face, which a template takes; marking the thin cells alone would leave concave corners that
    // the closure fills ever further (a diagonal staircase fills its whole quadrant).
    std::vector<std::uint8_t> thin(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * static_cast<std::size_t>(nz), 0);
    std::vector<std::int64_t> cells;
    for (std::uint8_t f : flagged.triangles) out.thin_samples += f;
    for (std::int64_t cell : flagged.cells) {
        if (!thin[static_cast<std::size_t>(cell)]) cells.push_back(cell);
        thin[static_cast<std::size_t>(cell)] = 1;
    }
    auto ijk = [&](std::int64_t cell) {
        return std::array<int, 3>{static_cast<int>(cell % nx), static_cast<int>((cell / nx) % ny), static_cast<int>(cell / (static_cast<std::int64_t>(nx) * ny))};
    };
    std::vector<ThinBox> boxes;
    {
        std::vector<std::int32_t> group(thin.size(), -1);
        for (std::int64_t seed : cells) {
            if (group[static_cast<std::size_t>(seed)] >= 0) continue;
            const std::int32_t id = static_cast<std::int32_t>(boxes.size());
            ThinBox box;
            box.lo = box.hi = ijk(seed);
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
            // A box one cube short of the grid's border reaches it: else the graded templates of
            // that outermost layer would hold what of the surface lies there in coarse hexes
            // (boeing at 30k: the ribs' tops, the bounding box's face, 0.66 of a cell short in
            // them, where the refined cells below held the ribs).
            for (std::size_t a = 0; a < 3; ++a) {
                const int n = a == 0 ? nx : a == 1 ? ny : nz;
                box.lo[a] = std::max(box.lo[a] - margin, 0);
                box.hi[a] = std::min(box.hi[a] + margin, n - 1);
                if (box.lo[a] == 1) box.lo[a] = 0;
                if (box.hi[a] == n - 2) box.hi[a] = n - 1;
            }
            boxes.push_back(box);
        }
    }
    auto near = [](const ThinBox& a, const ThinBox& b) {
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
    // Each triangle counts in the box holding its centre.
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        const auto& tri = triangles[t];
        const Vec3 a = points[static_cast<std::size_t>(tri[0])], b = points[static_cast<std::size_t>(tri[1])], c = points[static_cast<std::size_t>(tri[2])];
        const Vec3 g = ((a + b + c) / 3.0 - grid.lo) / grid.size;
        const std::array<double, 3> x{std::floor(g.x), std::floor(g.y), std::floor(g.z)};
        for (ThinBox& box : boxes) {
            bool in = true;
            for (std::size_t d = 0; d < 3 && in; ++d) in = x[d] >= box.lo[d] && x[d] <= box.hi[d];
            if (!in) continue;
            const double area = 0.5 * length(cross(b - a, c - a));
            box.area += area;
            if (flagged.triangles[t]) box.thin_area += area;
            break;
        }
    }
    out.box_list = std::move(boxes);
    mark_boxes(out, grid);
    return out;
}

}  // namespace

ThinPartMarks mark_thin_parts(const BackgroundGrid& grid, const TriangleSurface& surface, double thickness) {
    return boxes_around(grid, surface, thin_sample_cells(grid, surface, thickness), 0);
}

ThinPartMarks mark_missed_parts(const BackgroundGrid& grid, const TriangleSurface& surface, const WindingNumber& winding, double reach, int threads) {
    return boxes_around(grid, surface, missed_sample_cells(grid, surface, &winding, reach, threads), missed_margin);
}

MissedParts missed_parts_of_solid(const BackgroundGrid& grid, const TriangleSurface& surface, std::span<const Vec3> held_centres, double reach,
                                  int threads) {
    std::vector<std::uint8_t> held(static_cast<std::size_t>(grid.nx) * static_cast<std::size_t>(grid.ny) * static_cast<std::size_t>(grid.nz), 0);
    for (const Vec3& p : held_centres)
        if (const std::int64_t cell = cell_holding(grid, p); cell >= 0) held[static_cast<std::size_t>(cell)] = 1;
    const FlaggedCells flagged = missed_sample_cells(grid, surface, nullptr, reach, threads, &held);
    MissedParts out;
    for (std::uint8_t f : flagged.triangles) out.triangles += f;
    std::vector<std::int64_t> cells = flagged.cells;
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    const std::int64_t nx = grid.nx, nxy = static_cast<std::int64_t>(grid.nx) * grid.ny;
    for (std::int64_t cell : cells)
        out.points.push_back(grid.lo + Vec3{static_cast<double>(cell % nx) + 0.5, static_cast<double>((cell / nx) % grid.ny) + 0.5,
                                            static_cast<double>(cell / nxy) + 0.5} * grid.size);
    return out;
}

ThinPartMarks mark_parts_to_refine(const BackgroundGrid& grid, const TriangleSurface& surface, const WindingNumber& winding,
                                   const ThinRefinement& refinement, int threads) {
    FlaggedCells flagged;
    flagged.triangles.assign(surface.triangles().size(), 0);
    if (refinement.thin_cells > 0.0) flagged.add(thin_sample_cells(grid, surface, refinement.thin_cells * grid.size));
    if (refinement.missed_cells > 0.0) flagged.add(missed_sample_cells(grid, surface, &winding, refinement.missed_cells * grid.size, threads));
    for (const Vec3& p : refinement.points)
        if (const std::int64_t cell = cell_holding(grid, p); cell >= 0) flagged.cells.push_back(cell);
    return boxes_around(grid, surface, flagged, refinement.missed_cells > 0.0 || !refinement.points.empty() ? missed_margin : 0);
}

std::size_t ThinBox::cells() const {
    return static_cast<std::size_t>(hi[0] - lo[0] + 1) * static_cast<std::size_t>(hi[1] - lo[1] + 1) * static_cast<std::size_t>(hi[2] - lo[2] + 1);
}

void mark_boxes(ThinPartMarks& thin, const BackgroundGrid& grid) {
    const int nx = grid.nx, ny = grid.ny, nz = grid.nz;
    thin.marks.assign(static_cast<std::size_t>(nx + 1) * static_cast<std::size_t>(ny + 1) * static_cast<std::size_t>(nz + 1), 0);
    thin.boxes = thin.box_list.size();
    thin.marked_cells = 0;
    thin.boxed_area = 0.0;
    for (const ThinBox& box : thin.box_list) {
        thin.marked_cells += box.cells();
        thin.boxed_area += box.area;
        for (int k = box.lo[2]; k <= box.hi[2] + 1; ++k)  // nodes, one more than cells
            for (int j = box.lo[1]; j <= box.hi[1] + 1; ++j)
                for (int i = box.lo[0]; i <= box.hi[0] + 1; ++i)
                    thin.marks[static_cast<std::size_t>(i) + static_cast<std::size_t>(nx + 1) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(ny + 1) * static_cast<std::size_t>(k))] = 1;
    }
}

double fit_refinement_budget(ThinPartMarks& thin, const BackgroundGrid& grid, const WindingNumber& winding, double max_added, int threads) {
    // Each box's cells and the shell of cells around it, by the winding number at their centres.
    // A box's cell inside adds 26 hexes; a shell cell's template adds 21 where it shares a face with
    // the box, 10 an edge, 3 a node.
    std::vector<Vec3> centres;
    std::vector<double> added_by;  // per centre
    for (const ThinBox& box : thin.box_list)
        for (int k = box.lo[2] - 1; k <= box.hi[2] + 1; ++k)
            for (int j = box.lo[1] - 1; j <= box.hi[1] + 1; ++j)
                for (int i = box.lo[0] - 1; i <= box.hi[0] + 1; ++i) {
                    const int outside = (i < box.lo[0] || i > box.hi[0]) + (j < box.lo[1] || j > box.hi[1]) + (k < box.lo[2] || k > box.hi[2]);
                    centres.push_back(grid.lo + Vec3{i + 0.5, j + 0.5, k + 0.5} * grid.size);
                    added_by.push_back(outside == 0 ? 26.0 : outside == 1 ? 21.0 : outside == 2 ? 10.0 : 3.0);
                }
    const std::vector<double> w = winding.at(centres, threads);
    const double h = grid.size;
    std::vector<double> cost(thin.box_list.size());
    std::size_t at = 0;
    for (std::size_t b = 0; b < thin.box_list.size(); ++b) {
        const ThinBox& box = thin.box_list[b];
        const std::size_t n = static_cast<std::size_t>(box.hi[0] - box.lo[0] + 3) * static_cast<std::size_t>(box.hi[1] - box.lo[1] + 3) *
                              static_cast<std::size_t>(box.hi[2] - box.lo[2] + 3);
        double inside = 0.0;
        for (std::size_t c = at; c < at + n; ++c)
            if (w[c] > 0.5) inside += added_by[c];
        at += n;
        cost[b] = inside + 1.5 * 8.0 * box.area / (h * h);
    }
    std::vector<std::size_t> order(thin.box_list.size());
    for (std::size_t b = 0; b < order.size(); ++b) order[b] = b;
    // Worth per hex, best first; ties (and costless boxes) by index, so the choice is reproducible.
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return thin.box_list[a].thin_area * std::max(cost[b], 1.0) > thin.box_list[b].thin_area * std::max(cost[a], 1.0);
    });
    std::vector<std::uint8_t> keep(order.size(), 0);
    double added = 0.0;
    for (std::size_t b : order) {
        if (max_added > 0.0 && added + cost[b] > max_added) continue;  // a smaller box further on may still fit
        keep[b] = 1;
        added += cost[b];
    }
    std::vector<ThinBox> kept;
    for (std::size_t b = 0; b < keep.size(); ++b)
        if (keep[b]) kept.push_back(thin.box_list[b]);
    thin.dropped_boxes += thin.box_list.size() - kept.size();
    thin.box_list = std::move(kept);
    mark_boxes(thin, grid);
    return added;
}

}  // namespace hexsheet
