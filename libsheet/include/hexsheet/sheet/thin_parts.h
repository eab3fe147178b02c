// Where a surface is thinner than the background's cells: the grid nodes to refine around, for the
// adaptive background of the overlay-grid method (grid_refinement.h).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hexsheet/opt/triangle_surface.h"
#include "hexsheet/sheet/background_grid.h"
#include "hexsheet/sheet/grid_refinement.h"
#include "hexsheet/sheet/winding_number.h"

namespace hexsheet {

/// A box of grid cells to refine, around a group of cells holding thin parts.
struct ThinBox {
    std::array<int, 3> lo{}, hi{};  ///< cell indices, inclusive
    double thin_area = 0.0;         ///< area of the triangles in the box whose centres lie in a thin part or gap
    double area = 0.0;              ///< area of all the triangles whose centres lie in the box
    std::size_t cells() const;
};

struct ThinPartMarks {
    std::vector<std::uint8_t> marks;  ///< one per grid node, make_grid's order; nonzero: refine around it
    std::vector<ThinBox> box_list;    ///< the boxes the marks are the nodes of; no cell touches two
    std::size_t thin_samples = 0;     ///< surface samples (triangle centres) found in a thin part or gap
    std::size_t marked_cells = 0;     ///< grid cells in the boxes around them (their nodes are marked)
    std::size_t boxes = 0;            ///< boxes of cells to refine
    double boxed_area = 0.0;          ///< area of the triangles whose centres lie in the boxes
    std::size_t dropped_boxes = 0;    ///< boxes left unrefined for the budget (fit_refinement_budget)
};

/// Finds the grid cells that hold a triangle centre where the solid, or the gap outside it (a
/// tunnel, a cleft), is thinner than `thickness`: a point a quarter, a half or the whole of half
/// that thickness below (or above) the centre along the triangle's normal lies nearer than 0.9 of
/// its depth to a part of the surface facing the other way (across a gap: facing it, normals more
/// than about 145 degrees apart, so creases do not count). Degenerate triangles and centres
/// outside the grid are skipped. Marks every node of the cells in boxes around them: groups of such
/// cells within two cells of each other get their bounding box, merged until no cell touches two
/// boxes, so the marks need no closure (refine_grid's templates take every cell as it is). A box
/// ending one cell short of the grid's border is taken to it, so no graded layer lies there.
/// Precondition: thickness > 0. Cost: three closest-point queries per side per triangle at most,
/// in parallel; the boxes, quadratic in their number.
ThinPartMarks mark_thin_parts(const BackgroundGrid& grid, const TriangleSurface& surface, double thickness);

/// Sets `thin`'s marks, marked_cells, boxes and boxed_area from its box_list (after boxes were
/// dropped from it: any subset of the boxes is still a valid set of marks, as no cell touches two).
void mark_boxes(ThinPartMarks& thin, const BackgroundGrid& grid);

/// What the refinement may spend. Each box of cells to refine is worth the area of thin parts in
/// it, and costs the hexes it adds: 26 per cell of it inside the surface, 21, 10 or 3 per cell
/// inside around it that shares a face, an edge or a node with it (the grading templates), and a
/// pillow layer nine times as fine on its area. The boxes worth most per hex are kept while the added hexes stay
/// within `budget` times the target count, so the rest of the model keeps cells near the size a
/// uniform grid would give it (a budget of 1/4 leaves it 3/4 of the hexes: cells (4/3)^(1/3), about
/// 1.1 times as large, if the estimate holds).
struct ThinRefinement {
    double thin_cells = 1.0;    ///< refine where the solid or a gap is thinner than this many cells; 0: not by thickness
    double budget = 0.0;        ///< hexes the refinement may add, as a share of the target; 0 or less: no limit
    double missed_cells = 0.0;  ///< refine where the grid would miss the surface by more than this many cells (mark_missed_parts); 0: not
    std::vector<Vec3> points;   ///< refine around the cells holding these points too (where an earlier run left hexes inverted)
};

/// Finds the grid cells holding a triangle's centre or corner that no grid cell with its centre
/// inside the surface (winding number above 1/2) comes within `reach` of (the distance to the
/// cell's cube), among the cells within two cells of it (a triangle counts once, thin_samples
/// counts triangles): the parts of the surface a uniform grid at this size
/// would miss (a tail, a finger, an antler's tip thinner than a cell), and nothing where the
/// grid's solid reaches the surface, however thin the part is there (on a flat stretch, at any
/// angle, it comes within 0.87 cells). Boxes as mark_thin_parts around those cells and, for each
/// missed sample, the nearest cell inside within two cells of it, each box grown by a cell: a
/// missed part joins the part the grid holds there, and its refined cells must reach into it.
/// Precondition: 0 < reach (beyond two cells it changes nothing). Cost: one winding number per
/// cell within two cells of a sample (about 4 per cell of surface area, and a few per triangle),
/// in parallel.
ThinPartMarks mark_missed_parts(const BackgroundGrid& grid, const TriangleSurface& surface, const WindingNumber& winding, double reach, int threads);

/// What a solid made of grid cells misses of the surface (missed_parts_of_solid).
struct MissedParts {
    std::size_t triangles = 0;  ///< triangles with a sample missed
    std::vector<Vec3> points;   ///< centres of the cells to refine around: the missed samples' and the nearest held cell's of each
};

/// As mark_missed_parts, but judged on a solid given by the centres of its hexes (`held_centres`,
/// after its repair and the removal of its islands; a centre outside the grid is ignored): the grid
/// cells holding a centre are held, instead of those the winding number puts inside. A part held
/// only by an island that was dropped, or by cells moved out, counts as missed. Returns the cells'
/// centres, for ThinRefinement::points on another grid. Cost: no winding number.
MissedParts missed_parts_of_solid(const BackgroundGrid& grid, const TriangleSurface& surface, std::span<const Vec3> held_centres, double reach,
                                  int threads);

/// The cells of mark_thin_parts (at refinement.thin_cells cells, if above 0), of
/// mark_missed_parts (at refinement.missed_cells cells, if above 0) and those holding
/// refinement.points together, in boxes (grown by a cell, as mark_missed_parts', when missed parts
/// or points are given). The points' cells add no triangles to thin_samples.
ThinPartMarks mark_parts_to_refine(const BackgroundGrid& grid, const TriangleSurface& surface, const WindingNumber& winding,
                                   const ThinRefinement& refinement, int threads);

/// Drops the boxes of `thin` worth least per hex added until the hexes they add are at most
/// `max_added` (see ThinRefinement), and marks the rest (mark_boxes). `winding` tells the cells
/// inside. Returns the estimated hexes the kept boxes add.
double fit_refinement_budget(ThinPartMarks& thin, const BackgroundGrid& grid, const WindingNumber& winding, double max_added, int threads);

struct AdaptiveGrid {
    BackgroundGrid grid;                ///< the uniform grid the refinement started from
    std::optional<RefinedGrid> refined; ///< empty where no part is thin
    ThinPartMarks thin;
    double estimated_hexes = 0.0;       ///< of the finished solid mesh (see make_adaptive_grid)
    int rounds = 0;                     ///< grids tried
};

/// A background grid refined by 3 (refine_grid) around the parts of the surface thinner than
/// `refinement.thin_cells` cells or missed by more than `refinement.missed_cells` cells
/// (mark_parts_to_refine), within its budget (fit_refinement_budget). The finished solid's hexes are estimated as the cells
/// with their centre inside (`winding` > 1/2) plus a pillow layer of 1.5 hexes per cell face of
/// surface area, nine times as many on the area in the refined boxes. With options.size 0 the
/// cell size is searched (secant steps on log size against log estimate, five grids at most) for
/// an estimate within 5 % of options.target_hexes, the closest kept: refined parts cost hexes
/// that the rest of the model gives up. With a band only the band's cells are built, coarse and
/// refined (see GridBand; the band is in cells of the coarse grid). `say` gets a line per grid
/// tried. Errors: as make_background_grid.
Result<AdaptiveGrid> make_adaptive_grid(const Vec3& box_min, const Vec3& box_max, double volume, double area, const TriangleSurface& surface,
                                        const WindingNumber& winding, const BackgroundGridOptions& options, const ThinRefinement& refinement, int threads,
                                        const std::function<void(const std::string&)>& say, const GridBand* band = nullptr);

}  // namespace hexsheet
