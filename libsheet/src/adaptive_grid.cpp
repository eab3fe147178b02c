#include <algorithm>
#include <cmath>
#include <string>

#include "hexsheet/sheet/thin_parts.h"

namespace hexsheet {

Result<AdaptiveGrid> make_adaptive_grid(const Vec3& box_min, const Vec3& box_max, double volume, double area, const TriangleSurface& surface,
                                        const WindingNumber& winding, const BackgroundGridOptions& options, const ThinRefinement& refinement, int threads,
                                        const std::function<void(const std::string&)>& say, const GridBand* band) {
    const double target = static_cast<double>(std::max<std::size_t>(options.target_hexes, 1));
    BackgroundGridOptions grid_options = options;
    auto attempt = [&](double size) -> Result<AdaptiveGrid> {
        grid_options.size = size;
        auto grid = make_background_grid(box_min, box_max, volume, area, grid_options, band);
        if (!grid) return grid.error();
        AdaptiveGrid a;
        a.thin = mark_parts_to_refine(*grid, surface, winding, refinement, threads);
        if (refinement.budget > 0.0 && a.thin.boxes > 0) fit_refinement_budget(a.thin, *grid, winding, refinement.budget * target, threads);
        // A trial is sized by the centres of the hexes its refinement would make; only the grid
        // chosen is refined (below).
        std::vector<Vec3> centres;
        if (a.thin.marked_cells > 0) centres = refined_hex_centres(*grid, a.thin.marks);
        else {
            centres.reserve(grid->mesh.cell_count());
            for (Cell c : grid->mesh.cells()) centres.push_back(grid->mesh.cell_centre(c));
        }
        const std::vector<double> w = winding.at(centres, threads);
        const double h = grid->size;
        a.estimated_hexes = static_cast<double>(std::count_if(w.begin(), w.end(), [](double x) { return x > 0.5; })) +
                            1.5 * (area + 8.0 * a.thin.boxed_area) / (h * h);
        a.grid = std::move(*grid);
        return a;
    };
    auto describe = [](const AdaptiveGrid& a) {
        return std::to_string(a.grid.nx) + " x " + std::to_string(a.grid.ny) + " x " + std::to_string(a.grid.nz) + " cubes of size " +
               std::to_string(a.grid.size) + ", " + std::to_string(a.thin.marked_cells) + " in thin parts to refine" +
               (a.thin.dropped_boxes > 0 ? " (" + std::to_string(a.thin.dropped_boxes) + " boxes of them left out, over the budget)" : std::string()) +
               ": about " + std::to_string(static_cast<long long>(a.estimated_hexes)) + " hexes";
    };
    auto finish = [](Result<AdaptiveGrid> a) {
        if (a && a->thin.marked_cells > 0) a->refined = refine_grid(a->grid, a->thin.marks);
        return a;
    };
    const double first_size = options.size > 0.0 ? options.size : size_for_target_hexes(volume, area, options.target_hexes);
    auto best = attempt(first_size);
    if (!best) return best.error();
    best->rounds = 1;
    say("grid: " + describe(*best));
    if (options.size > 0.0 || best->thin.marked_cells == 0) return finish(std::move(best));
    double h0 = best->grid.size, e0 = best->estimated_hexes;
    double h1 = h0 * std::sqrt(e0 / target);  // a first step: coarser cells also find more of the model thin
    for (int round = 1; round < 5; ++round) {
        if (std::abs(best->estimated_hexes / target - 1.0) < 0.05) break;
        auto next = attempt(h1);
        if (!next) return next.error();
        say("grid: " + describe(*next));
        const double e1 = next->estimated_hexes;
        next->rounds = round + 1;
        if (std::abs(e1 / target - 1.0) < std::abs(best->estimated_hexes / target - 1.0)) best = std::move(next);
        best->rounds = round + 1;
        double slope = (std::log(e1) - std::log(e0)) / (std::log(h1) - std::log(h0));
        if (!(slope < -0.5) || !std::isfinite(slope)) slope = -2.0;
        const double step = std::clamp(std::exp((std::log(target) - std::log(e1)) / slope), 0.67, 1.5);
        h0 = h1;
        e0 = e1;
        h1 = h1 * step;
    }
    return finish(std::move(best));
}

}  // namespace hexsheet
