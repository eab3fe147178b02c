// Where a surface is thinner than the background's cells: the grid nodes to refine around, for the
// adaptive background of the overlay-grid method (grid_refinement.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hexsheet/opt/triangle_surface.h"
#include "hexsheet/sheet/background_grid.h"
#include "hexsheet/sheet/grid_refinement.h"
#include "hexsheet/sheet/winding_number.h"

namespace hexsheet {

struct ThinPartMarks {
    std::vector<std::uint8_t> marks;  ///< one per grid node, make_grid's order; nonzero: refine around it
    std::size_t thin_samples = 0;     ///< surface samples (triangle centres) found in a thin part or gap
    std::size_t marked_cells = 0;     ///< grid cells in the boxes around them (their nodes are marked)
    std::size_t boxes = 0;            ///< boxes of cells to refine
    double boxed_area = 0.0;          ///< area of the triangles whose centres lie in the boxes
};

/// Finds the grid cells that hold a triangle centre where the solid, or the gap outside it (a
/// tunnel, a cleft), is thinner than `thickness`: a point a quarter, a half or the whole of half
/// that thickness below (or above) the centre along the triangle's normal lies nearer than 0.9 of
/// its depth to a part of the surface facing the other way (across a gap: facing it, normals more
/// than about 145 degrees apart, so creases do not count). Degenerate triangles and centres
/// outside the grid are skipped. Marks every node of the cells in boxes around them: groups of such
/// cells within two cells of each other get their bounding box, merged until no cell touches two
/// boxes, so the marks need no closure (refine_grid's templates take every cell as it is).
/// Precondition: thickness > 0. Cost: three closest-point queries per side per triangle at most,
/// in parallel; the boxes, quadratic in their number.
ThinPartMarks mark_thin_parts(const BackgroundGrid& grid, const TriangleSurface& surface, double thickness);

struct AdaptiveGrid {
    BackgroundGrid grid;                ///< the uniform grid the refinement started from
    std::optional<RefinedGrid> refined; ///< empty where no part is thin
    ThinPartMarks thin;
    double estimated_hexes = 0.0;       ///< of the finished solid mesh (see make_adaptive_grid)
    int rounds = 0;                     ///< grids tried
};

/// A background grid refined by 3 (refine_grid) around the parts of the surface thinner than
/// `thin_cells` cells (mark_thin_parts). The finished solid's hexes are estimated as the cells
/// with their centre inside (`winding` > 1/2) plus a pillow layer of 1.5 hexes per cell face of
/// surface area, nine times as many on the area in the refined boxes. With options.size 0 the
/// cell size is searched (secant steps on log size against log estimate, five grids at most) for
/// an estimate within 5 % of options.target_hexes, the closest kept: refined parts cost hexes
/// that the rest of the model gives up. With a band only the band's cells are built, coarse and
/// refined (see GridBand; the band is in cells of the coarse grid). `say` gets a line per grid
/// tried. Errors: as make_background_grid.
Result<AdaptiveGrid> make_adaptive_grid(const Vec3& box_min, const Vec3& box_max, double volume, double area, const TriangleSurface& surface,
                                        const WindingNumber& winding, const BackgroundGridOptions& options, double thin_cells, int threads,
                                        const std::function<void(const std::string&)>& say, const GridBand* band = nullptr);

}  // namespace hexsheet
