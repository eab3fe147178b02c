#include "hexsheet/hex/quality_summary.h"
#include "hexsheet/sheet/surface_to_hex.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <functional>
#include <limits>
#include <string>
#include <tuple>
#include <unordered_map>

#include "hexsheet/hex/quality_hex.h"
#include "hexsheet/opt/smooth.h"
#include "hexsheet/opt/vertex_constraints.h"
#include "hexsheet/sheet/background_grid.h"
#include "hexsheet/sheet/cut.h"
#include "hexsheet/sheet/hex_set_boundary.h"
#include "hexsheet/sheet/manifold_repair.h"
#include "hexsheet/sheet/staircase_smoothing.h"
#include "hexsheet/sheet/surface_holes.h"
#include "hexsheet/sheet/pillow.h"
#include "hexsheet/sheet/thin_gaps.h"
#include "hexsheet/sheet/thin_walls.h"
#include "hexsheet/sheet/thin_parts.h"
#include "settle_solid.h"
#include "stage_clock.h"
#include "surface_to_hex_once.h"
#include "volume_correction.h"

namespace hexsheet {
namespace {

std::string count_text(std::size_t n) {
    std::string digits = std::to_string(n), out;
    for (std::size_t i = 0; i < digits.size(); ++i) {
        if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
        out += digits[i];
    }
    return out;
}

std::vector<Cell> cells_where_material(const HexMesh& mesh, int value) {
    std::vector<Cell> out;
    const Property<Cell, int> material = *mesh.find_property<Cell, int>("material");
    for (Cell c : mesh.cells())
        if (material[c] == value) out.push_back(c);
    return out;
}

std::vector<Cell> cells_where(const HexMesh& mesh, const std::vector<std::uint8_t>& mask, bool value) {
    std::vector<Cell> out;
    for (Cell c : mesh.cells())
        if ((mask[static_cast<std::size_t>(c.idx())] != 0) == value) out.push_back(c);
    return out;
}

// The length of the shortest edge at each vertex (by slot; 0 for a vertex without edges): the
// local cell size of a background mesh, the finer side's where it is graded.
std::vector<double> shortest_incident_edge(const HexMesh& mesh) {
    std::vector<double> shortest(mesh.vertex_slots(), std::numeric_limits<double>::infinity());
    for (Edge e : mesh.edges()) {
        const auto [a, b] = mesh.edge_vertices(e);
        const double l = length(mesh.position(a) - mesh.position(b));
        for (Vertex v : {a, b}) shortest[static_cast<std::size_t>(v.idx())] = std::min(shortest[static_cast<std::size_t>(v.idx())], l);
    }
    for (double& l : shortest)
        if (!std::isfinite(l)) l = 0.0;
    return shortest;
}

// Which parts the grid is refined around (refine_thin, refine_missed), for the progress line.
std::string refined_where(double thin, double missed, std::size_t triangles, std::size_t points) {
    std::string text;
    if (triangles > 0) {
        text = "the " + count_text(triangles) + " triangles ";
        if (thin > 0.0) text += "in parts thinner than " + std::to_string(thin) + " cells";
        if (missed > 0.0) text += (thin > 0.0 ? " or " : "") + std::string("a uniform grid misses by more than ") + std::to_string(missed) + " cells";
    }
    if (points > 0) text += (text.empty() ? "" : " and ") + count_text(points) + " points given (refine_at)";
    return text;
}

// The hexes of one transition template of a refined grid (`transition_of`: per cell, its grid
// cell or -1) go in or out together, by the share of the template's volume that is in: the surface
// then meets a template at its cell's faces (split into 1, 3, 7 or 9 quads), never at its slanted
// inner faces, whose quads the placement would squash onto the surface (dino at 30k: 201 hexes
// inverted through every optimiser round). Their values move to 3/4 or 1/4, so the manifold
// repair is slow to part them.
void group_transition_templates(const HexMesh& mesh, const std::vector<std::int32_t>& transition_of, CellClassification& classes) {
    std::unordered_map<std::int32_t, std::pair<double, double>> share;  // grid cell -> (inside volume, volume)
    for (Cell c : mesh.cells()) {
        const std::int32_t t = transition_of[static_cast<std::size_t>(c.idx())];
        if (t < 0) continue;
        const double v = std::abs(hex_volume(mesh.cell_points(c)));
        auto& [in, all] = share[t];
        all += v;
        if (classes.inside[static_cast<std::size_t>(c.idx())]) in += v;
    }
    std::size_t count = 0;
    for (Cell c : mesh.cells()) {
        const std::size_t i = static_cast<std::size_t>(c.idx());
        if (transition_of[i] >= 0) {
            const auto& [in, all] = share[transition_of[i]];
            classes.inside[i] = in > 0.5 * all;
            classes.value[i] = classes.inside[i] ? std::max(classes.value[i], 0.75) : std::min(classes.value[i], 0.25);
        }
        count += classes.inside[i];
    }
    classes.inside_count = count;
}

// Moves every interface node to its closest point on the surface and its copy in the new sheet
// (pillow's shrunken node) to a depth below that point along the surface normal, so the sheet's
// hexes start with that thickness wherever the surface is smooth: `depth_in_cells` times the
// background's local cell size at the node (`cell_size`, by vertex slot; the refined parts of an
// adaptive grid get thinner sheets). Where the part is thinner than twice that (the point below
// lies nearer than 0.9 depth to a part of the surface facing the other way), the depth is halved,
// twice at most: the copies of the two sides of a thin part would cross (30k hexes: bunny00's
// ears, armadillo's fingers).
// Where the surface has a hole wider than a cell, the winding number closes it away from any
// triangle, and a node on that closure projected onto the surface folds its hexes over the
// rim (lion.off at 30k hexes: 2,941 inverted after the placement's smoothing, 40 after the optimiser). A node over
// such a hole stays where the grid put it, and its copy where the pillow did: one whose closest
// point is on the rim of a hole wider than a cell, more than half a cell away, or one farther
// than a cell from the surface (where there is surface, the grid's staircase keeps within a
// cell of it: bunny00 and camel at 30k have none and 2 of about 9,000 nodes farther). Such
// nodes are returned, for the optimiser to leave off the surface.
std::vector<Vertex> place_on_surface(HexMesh& mesh, const std::vector<Vertex>& nodes, const std::vector<Vertex>& copies, const TriangleSurface& surface,
                                     const SurfaceHoles& holes, double depth_in_cells, const std::vector<double>& cell_size) {
    std::vector<Vec3> placed(nodes.size()), below(nodes.size());
    std::vector<std::uint8_t> over_hole(nodes.size(), 0);
    double widest = 0.0;
    for (const SurfaceHole& hole : holes.holes) widest = std::max(widest, hole.width());
    tbb::parallel_for(std::size_t{0}, nodes.size(), [&](std::size_t i) {
        const SurfacePoint q = surface.closest(mesh.position(nodes[i]));
        const double h = cell_size[static_cast<std::size_t>(nodes[i].idx())];
        if (widest > h && q.distance > 0.5 * h) {
            const std::int32_t hole = holes.hole_at(q, surface.points(), surface.triangles());
            if (q.distance > h || (hole >= 0 && holes.holes[static_cast<std::size_t>(hole)].width() > h)) {
                over_hole[i] = 1;
                placed[i] = mesh.position(nodes[i]);
                below[i] = mesh.position(copies[i]);
                return;
            }
        }
        placed[i] = q.point;
        if (!(squared_length(q.normal) > 0)) {
            below[i] = mesh.position(copies[i]);
            return;
        }
        double d = depth_in_cells * h;
        for (int halving = 0; halving < 2; ++halving) {
            const SurfacePoint other = surface.closest(q.point - q.normal * d);
            if (!(other.distance < 0.9 * d && dot(other.normal, q.normal) < 0.0)) break;
            d *= 0.5;
        }
        below[i] = q.point - q.normal * d;
    });
    std::vector<Vertex> left;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        mesh.set_position(nodes[i], placed[i]);
        mesh.set_position(copies[i], below[i]);
        if (over_hole[i]) left.push_back(nodes[i]);
    }
    return left;
}

// Pins the surface where the placed mesh misses it: for every surface vertex farther than
// `tolerance` from the boundary of `solid` (farthest first), the nearest node of the boundary face
// closest to it moves onto it and is held there through the optimisation (sliding nodes drift off
// tips and thin protrusions, the places a closest-point projection covers least). A vertex within
// `tolerance` of a node already pinned counts as covered. Returns the pinned nodes.
std::vector<Vertex> pin_uncovered(HexMesh& mesh, std::span<const Cell> solid, const TriangleSurface& surface, double tolerance, double max_pull) {
    const HexSetBoundary boundary = hex_set_boundary(mesh, solid);
    std::vector<Vec3> points(mesh.vertex_slots());
    for (Vertex v : mesh.vertices()) points[static_cast<std::size_t>(v.idx())] = mesh.position(v);
    std::vector<std::array<std::int32_t, 3>> triangles;
    for (HalfFace h : boundary.quads) {
        const auto q = mesh.halfface_vertices(h);
        triangles.push_back({q[0].idx(), q[1].idx(), q[2].idx()});
        triangles.push_back({q[0].idx(), q[2].idx(), q[3].idx()});
    }
    auto faces = TriangleSurface::from_triangles(points, triangles);
    if (!faces) return {};
    const auto targets = surface.points();
    std::vector<SurfacePoint> nearest(targets.size());
    tbb::parallel_for(std::size_t{0}, targets.size(), [&](std::size_t i) { nearest[i] = faces->closest(targets[i]); });
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < targets.size(); ++i)
        if (nearest[i].distance > tolerance && nearest[i].distance < max_pull && nearest[i].triangle >= 0) order.push_back(i);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return nearest[a].distance > nearest[b].distance; });
    std::vector<Vertex> pinned;
    std::vector<std::uint8_t> used(mesh.vertex_slots(), 0);
    for (std::size_t i : order) {
        const Vec3 target = targets[i];
        bool covered = false;
        for (Vertex p : pinned) covered = covered || length(mesh.position(p) - target) <= tolerance;
        if (covered) continue;
        Vertex best;
        double best_distance = std::numeric_limits<double>::infinity();
        for (std::int32_t slot : triangles[static_cast<std::size_t>(nearest[i].triangle)]) {
            const double d = length(points[static_cast<std::size_t>(slot)] - target);
            if (!used[static_cast<std::size_t>(slot)] && d < best_distance) {
                best_distance = d;
                best = Vertex(slot);
            }
        }
        if (!best.is_valid()) continue;
        used[static_cast<std::size_t>(best.idx())] = 1;
        mesh.set_position(best, target);
        pinned.push_back(best);
    }
    return pinned;
}

// `cells` and `rings` layers of the hexes around them (sharing a vertex), sorted.
std::vector<Cell> grow_by_rings(const HexMesh& mesh, std::vector<Cell> cells, int rings) {
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    for (int r = 0; r < rings; ++r) {
        std::vector<Cell> grown;
        for (Cell c : cells)
            for (Vertex v : mesh.cell_vertices(c))
                for (Cell n : mesh.vertex_cells(v)) grown.push_back(n);
        std::sort(grown.begin(), grown.end());
        grown.erase(std::unique(grown.begin(), grown.end()), grown.end());
        cells = std::move(grown);
    }
    return cells;
}

// Where the mesh fell short of the surface (a tip, an ear, the crest of a thin part): the points
// of the surface (vertices and triangle centres) that lie outside the mesh and farther than
// `reach` from it, the hexes of `solid` whose boundary faces hold the point of the mesh closest to
// one, and the largest such distance of any point outside.
struct ShortOfTheSurface {
    std::vector<Vec3> points;
    std::vector<Cell> cells;
    double farthest = 0.0;
};

ShortOfTheSurface short_of_the_surface(const HexMesh& mesh, std::span<const Cell> solid, const TriangleSurface& surface, double reach) {
    const HexSetBoundary boundary = hex_set_boundary(mesh, solid);
    if (boundary.quads.empty()) return {};
    std::vector<Vec3> points(mesh.vertex_slots());
    for (Vertex v : mesh.vertices()) points[static_cast<std::size_t>(v.idx())] = mesh.position(v);
    std::vector<std::array<std::int32_t, 3>> triangles;
    triangles.reserve(2 * boundary.quads.size());
    for (HalfFace h : boundary.quads) {
        const auto q = mesh.halfface_vertices(h);
        triangles.push_back({q[0].idx(), q[1].idx(), q[2].idx()});
        triangles.push_back({q[0].idx(), q[2].idx(), q[3].idx()});
    }
    auto faces = TriangleSurface::from_triangles(std::move(points), std::move(triangles));
    if (!faces) return {};
    const auto surface_points = surface.points();
    const auto surface_triangles = surface.triangles();
    const std::size_t samples = surface_points.size() + surface_triangles.size();
    std::vector<double> distance(samples, 0.0);
    std::vector<std::int32_t> quad_of(samples, -1);  // the quad short of the sample, if any
    std::vector<Vec3> sample(samples);
    tbb::parallel_for(std::size_t{0}, samples, [&](std::size_t i) {
        Vec3& s = sample[i];
        if (i < surface_points.size()) {
            s = surface_points[i];
        } else {
            const auto& t = surface_triangles[i - surface_points.size()];
            s = (surface_points[static_cast<std::size_t>(t[0])] + surface_points[static_cast<std::size_t>(t[1])] +
                 surface_points[static_cast<std::size_t>(t[2])]) / 3.0;
        }
        const SurfacePoint q = faces->closest(s);
        if (q.triangle < 0 || !(dot(q.normal, s - q.point) > 0.0)) return;
        distance[i] = q.distance;
        if (q.distance > reach) quad_of[i] = q.triangle / 2;
    });
    std::vector<std::uint8_t> short_quad(boundary.quads.size(), 0);
    for (std::int32_t q : quad_of)
        if (q >= 0) short_quad[static_cast<std::size_t>(q)] = 1;
    ShortOfTheSurface out;
    for (std::size_t i = 0; i < samples; ++i)
        if (quad_of[i] >= 0) out.points.push_back(sample[i]);
    for (std::size_t i = 0; i < short_quad.size(); ++i)
        if (short_quad[i]) out.cells.push_back(mesh.halfface_cell(boundary.quads[i]));
    for (double d : distance) out.farthest = std::max(out.farthest, d);
    return out;
}

}  // namespace

Result<SurfaceToHexResult> detail::surface_to_hex_once(const TriangleSurface& input, const SurfaceToHexOptions& options, std::vector<Vec3>* missed_points) {
    const auto t0 = std::chrono::steady_clock::now();
    auto say = [&](const std::string& line) {
        if (options.progress) options.progress(line);
    };
    std::unique_ptr<tbb::global_control> limit;
    if (options.threads > 0)
        limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(options.threads));
    SurfaceToHexResult result;
    SurfaceToHexReport& report = result.report;

    // --- diagnose ---
    detail::StageClock clock_diagnose("diagnose");
    if (input.triangles().empty()) return make_error(ErrorCode::invalid, "the surface has no triangles");
    report.diagnosis = diagnose_surface(input.points(), input.triangles(), SurfaceDiagnosisOptions{options.check_self_intersections});
    const SurfaceDiagnosis& diag = report.diagnosis;
    std::optional<TriangleSurface> reoriented, flipped;
    const TriangleSurface* surface = &input;
    if (diag.degenerate_triangles == diag.triangles) return make_error(ErrorCode::invalid, "every triangle of the surface is degenerate (zero area)");
    if (diag.inconsistent_edges > 0) {
        // The winding number counts each triangle by its orientation: triangles reversed against
        // their neighbours cancel theirs, and the inside comes out with holes (boeing.off at 30k
        // hexes: 686 hexes left inverted). Reoriented, the surface is diagnosed again, so every
        // count below is of the surface meshed.
        std::vector<std::array<std::int32_t, 3>> triangles(input.triangles().begin(), input.triangles().end());
        const std::size_t reversed = orient_consistently(input.points(), triangles);
        if (reversed > 0) {
            const std::size_t inconsistent = diag.inconsistent_edges;
            auto made = TriangleSurface::from_triangles(std::vector<Vec3>(input.points().begin(), input.points().end()), std::move(triangles));
            if (!made) return made.error();
            reoriented.emplace(std::move(*made));
            surface = &*reoriented;
            report.diagnosis = diagnose_surface(surface->points(), surface->triangles(), SurfaceDiagnosisOptions{options.check_self_intersections});
            report.reoriented_triangles = reversed;
            report.notes.push_back("the surface's triangles disagreed on their orientation on " + count_text(inconsistent) + " edge(s): " +
                                   count_text(reversed) + " triangle(s) were reversed to agree with the rest of their part");
        }
    }
    if (diag.signed_volume < 0) {
        std::vector<std::array<std::int32_t, 3>> triangles(surface->triangles().begin(), surface->triangles().end());
        flip_orientation(triangles);
        auto made = TriangleSurface::from_triangles(std::vector<Vec3>(surface->points().begin(), surface->points().end()), std::move(triangles));
        if (!made) return made.error();
        flipped.emplace(std::move(*made));
        surface = &*flipped;
        report.flipped = true;
        report.notes.push_back("the surface is inside out (signed volume " + std::to_string(diag.signed_volume) + "): meshed with every triangle reversed");
    }
    if (!diag.closed())
        report.notes.push_back("the surface is open (" + count_text(diag.boundary_edges) + " boundary edges in " + count_text(diag.holes) +
                               " holes): inside is where the generalised winding number exceeds 1/2");
    if (diag.self_intersecting_pairs > 0)
        report.notes.push_back("the surface intersects itself (" + count_text(diag.self_intersecting_pairs) +
                               " triangle pairs): overlapping parts are meshed as their union");
    const double volume = std::abs(diag.signed_volume);
    report.stages.push_back(clock_diagnose.finish(count_text(diag.triangles) + " triangles"));
    say("diagnose: " + count_text(diag.triangles) + " triangles, " + (diag.closed() ? "closed" : "open") + ", " +
        (diag.manifold() ? "manifold" : "non-manifold"));

    // Held until the classification, the last stage that needs it: it is released (with the
    // classification) before the sheets and the optimiser, the peak of the run. Reached through
    // value() only, so a use after the release throws instead of reading freed memory.
    std::optional<WindingNumber> winding(std::in_place, surface->points(), surface->triangles());

    // --- grid ---
    detail::StageClock clock_grid("grid");
    HexMesh& mesh = result.mesh;
    std::vector<std::int32_t> transition_of;  // per hex of a refined grid: its transition cell, or -1
    // The grid's shape (no cells; a refined grid's base), where the parts its solid misses are
    // sought: for the retry (retry_missed, on a uniform grid) and for the walls' keep rule.
    std::optional<BackgroundGrid> grid_shape;
    bool seek_missed = false;
    auto keep_shape = [&](const BackgroundGrid& grid) {
        if (options.keep != KeepSides::inside) return;
        grid_shape.emplace();
        grid_shape->nx = grid.nx;
        grid_shape->ny = grid.ny;
        grid_shape->nz = grid.nz;
        grid_shape->size = grid.size;
        grid_shape->lo = grid.lo;
        grid_shape->hi = grid.hi;
    };
    const bool refine = options.refine_thin > 0.0 || options.refine_missed > 0.0 || !options.refine_at.empty();
    if (refine && (options.background || options.keep == KeepSides::both))
        report.notes.push_back("the grid is not refined around thin parts (refine_thin, refine_missed, refine_at) with a given background or both sides kept");
    if (options.background) {
        mesh = *options.background;
        report.size = mean_edge_length(mesh);
        if (mesh.cell_count() == 0) return make_error(ErrorCode::invalid, "the background mesh has no hexes");
    } else {
        BackgroundGridOptions grid_options;
        grid_options.size = options.size;
        grid_options.target_hexes = options.target_hexes;
        if (options.keep == KeepSides::both && options.size == 0.0) {
            // The target counts every hex of the result, about the grid's own cells.
            const Vec3 e = (diag.box_max - diag.box_min) * (1.0 + grid_options.margin);
            grid_options.size = std::cbrt(e.x * e.y * e.z / static_cast<double>(std::max<std::size_t>(options.target_hexes, 1)));
        }
        // The solid needs only the cells in or near it (the rest of the box is outside, far from
        // the surface); keeping both sides needs the whole box.
        const GridBand band{*surface, winding.value(), options.grid_band};
        const bool banded = options.keep == KeepSides::inside && options.grid_band > 0.0;
        if (refine && options.keep == KeepSides::inside) {
            auto adaptive = make_adaptive_grid(diag.box_min, diag.box_max, volume, diag.area, *surface, winding.value(), grid_options,
                                               ThinRefinement{options.refine_thin, options.refine_budget, options.refine_missed, options.refine_at},
                                               options.threads, say, banded ? &band : nullptr);
            if (!adaptive) return adaptive.error();
            report.size = adaptive->grid.size;
            keep_shape(adaptive->grid);
            if (adaptive->thin.dropped_boxes > 0)
                report.notes.push_back(count_text(adaptive->thin.dropped_boxes) + " of the " +
                                       count_text(adaptive->thin.dropped_boxes + adaptive->thin.boxes) +
                                       " thin parts were not refined: refining them would add more hexes than the budget allows (refine_budget)");
            if (adaptive->refined) {
                report.refined_cells = adaptive->refined->refined_cells;
                report.transition_cells = adaptive->refined->transition_cells;
                transition_of = std::move(adaptive->refined->transition_of);
                mesh = std::move(adaptive->refined->mesh);
                say("grid: " + count_text(report.refined_cells) + " cubes split in 27 and " + count_text(report.transition_cells) +
                    " graded around them, in " + count_text(adaptive->thin.boxes) + " boxes around " +
                    refined_where(options.refine_thin, options.refine_missed, adaptive->thin.thin_samples, options.refine_at.size()));
            } else {
                mesh = std::move(adaptive->grid.mesh);
            }
        } else {
            auto grid = make_background_grid(diag.box_min, diag.box_max, volume, diag.area, grid_options, banded ? &band : nullptr);
            if (!grid) return grid.error();
            report.size = grid->size;
            mesh = std::move(grid->mesh);
            keep_shape(*grid);
            seek_missed = grid_shape && options.retry_missed > 0.0;
            const std::size_t box_cells = static_cast<std::size_t>(grid->nx) * static_cast<std::size_t>(grid->ny) * static_cast<std::size_t>(grid->nz);
            say("grid: " + std::to_string(grid->nx) + " x " + std::to_string(grid->ny) + " x " + std::to_string(grid->nz) + " cubes of size " +
                std::to_string(grid->size) + (banded ? ", " + count_text(mesh.cell_count()) + " of the " + count_text(box_cells) + " in or near the surface built" : ""));
        }
    }
    report.background_hexes = mesh.cell_count();
    // The background's cell size at each node: one size for a grid or a given mesh, the shortest
    // edge at the node where the grid was refined.
    const std::vector<double> local_size =
        transition_of.empty() ? std::vector<double>(mesh.vertex_slots(), report.size) : shortest_incident_edge(mesh);
    report.stages.push_back(clock_grid.finish(count_text(report.background_hexes) + " hexes"));

    // --- classify ---
    detail::StageClock clock_classify("classify");
    CellClassification classes = classify_cells(mesh, *surface, winding.value(), options.group, options.threads);
    if (!transition_of.empty()) group_transition_templates(mesh, transition_of, classes);
    report.crossed_hexes = classes.crossed_count;
    report.inside_hexes = classes.inside_count;
    report.stages.push_back(clock_classify.finish(count_text(classes.inside_count) + " inside, " + count_text(classes.crossed_count) + " crossed"));
    say("classify (" + std::string(to_string(options.group)) + "): " + count_text(classes.inside_count) + " of " +
        count_text(report.background_hexes) + " hexes inside, " + count_text(classes.crossed_count) + " crossed by the surface");
    if (classes.inside_count == 0)
        return make_error(ErrorCode::invalid, "no hex of the background lies inside the surface at size " + std::to_string(report.size) +
                                                  " (the surface is open, flat or thinner than a cell): give a smaller --size or more --cells");

    // --- repair ---
    detail::StageClock clock_repair("repair");
    std::vector<std::uint8_t> inside = classes.inside;
    std::vector<std::uint8_t> in_gap;
    // Handles the surface has (unknown: none beyond what the classification gave).
    const long surface_handles = report.diagnosis.genus ? static_cast<long>(*report.diagnosis.genus) : 0;
    if (options.open_gaps > 0.0 && !classes.paper_mode) {
        GapCells gaps = find_gap_cells(mesh, inside, *surface, winding.value(), options.open_gaps, options.gap_walls, options.threads);
        const GapOpening opened = open_gaps(mesh, inside, gaps, surface_handles);
        for (Cell c : mesh.cells()) {
            const std::size_t i = static_cast<std::size_t>(c.idx());
            if (!gaps.in_gap[i]) continue;
            if (inside[i]) {
                gaps.in_gap[i] = 0;  // a group left closed
                continue;
            }
            classes.value[i] = 0.0;  // the repair moves other hexes before these
        }
        report.gap_hexes = opened.hexes;
        in_gap = std::move(gaps.in_gap);
        say("gaps: " + count_text(opened.hexes) + " hexes moved outside to open " + count_text(opened.opened_groups) + " of " +
            count_text(opened.groups) + " gaps and tunnels thinner than " + std::to_string(options.open_gaps) + " cells" +
            (opened.opened_groups < opened.groups ? " (the rest would split a part off or add a handle)" : ""));
    }
    // Walls thinner than the cells, held by the hexes their middles pass through. Kept only if the
    // settled solid's boundary is no farther from the surface's topology than it is without them:
    // the staircase and the manifold repair around a wall a cell thick can bore a handle through a
    // thin part, or close one, where the classification alone does not.
    std::vector<std::uint8_t> in_wall, without_walls;
    if (options.fill_walls > 0.0 && !classes.paper_mode) {
        WallCells walls = find_wall_cells(mesh, inside, *surface, winding.value(), options.fill_walls, options.threads);
        for (Cell c : mesh.cells()) {
            const std::size_t i = static_cast<std::size_t>(c.idx());
            // Not where a gap was opened through it, nor a hex of a refined grid's transition
            // templates, which go in or out whole (group_transition_templates).
            if (walls.in_wall[i] && ((!in_gap.empty() && in_gap[i]) || (!transition_of.empty() && transition_of[i] >= 0))) {
                walls.in_wall[i] = 0;
                --walls.count;
            }
        }
        without_walls = inside;
        const WallFilling filled = fill_walls(mesh, inside, walls, surface_handles);
        report.wall_hexes = filled.hexes;
        in_wall = std::move(walls.in_wall);
        say("walls: " + count_text(filled.hexes) + " hexes moved inside to hold " + count_text(filled.filled_groups) + " of " + count_text(filled.groups) +
            " walls thinner than " + std::to_string(options.fill_walls) + " cells" +
            (filled.filled_groups < filled.groups ? " (the rest would add a handle)" : ""));
    }
    // The staircase moves a hex only where the surface passes near its centre, in cells of the
    // hex's own size where the grid is refined (a third of the grid's: the one-cell bumps of a
    // refined thin part are that part); never a gap's or a wall's.
    auto staircase = [&](bool walls) -> std::function<bool(Cell)> {
        if (!(options.staircase_reach > 0.0)) return {};
        return [&, walls](Cell c) {
            if (!in_gap.empty() && in_gap[static_cast<std::size_t>(c.idx())]) return false;
            if (walls && in_wall[static_cast<std::size_t>(c.idx())]) return false;
            const Vec3 centre = mesh.cell_centre(c);
            const double reach = options.staircase_reach * (transition_of.empty() ? report.size : std::cbrt(std::abs(hex_volume(mesh.cell_points(c)))));
            return length(surface->closest(centre).point - centre) < reach;
        };
    };
    const bool walls_filled = report.wall_hexes > 0;
    // The repair moves other hexes before a wall's.
    detail::SettledSolid settled = settle_solid(mesh, inside, staircase(walls_filled), [&](Cell c) {
        return walls_filled && in_wall[static_cast<std::size_t>(c.idx())] ? 0.5 : classes.score(c);
    });
    if (walls_filled) {
        detail::SettledSolid plain = settle_solid(mesh, without_walls, staircase(false), [&](Cell c) { return classes.score(c); });
        // Against the surface's genus and parts where it has them (closed, manifold, oriented);
        // otherwise fewer handles are better.
        const bool known = report.diagnosis.genus.has_value();
        const long components = static_cast<long>(report.diagnosis.components);
        auto off = [&](const detail::SettledSolid& t) {
            return std::abs(t.genus - surface_handles) + (known ? std::abs(static_cast<long>(t.components) - components) : 0);
        };
        bool leave_out = plain.repair.manifold() && (!settled.repair.manifold() || off(plain) < off(settled));
        // Unless the solid without them misses more of the surface than the solid with them, by
        // more than retry_missed cells (its default on a refined grid, whose run makes no retry):
        // a part lost whole (the ribs of a ribbed plate, boeing at 30k) is a larger error than a
        // handle through it.
        const double lost_reach = options.retry_missed > 0.0 ? options.retry_missed : SurfaceToHexOptions{}.retry_missed;
        if (leave_out && settled.repair.manifold() && grid_shape) {
            auto missed_by = [&](const std::vector<std::uint8_t>& set) {
                std::vector<Vec3> held;
                for (Cell c : mesh.cells())
                    if (set[static_cast<std::size_t>(c.idx())]) held.push_back(mesh.cell_centre(c));
                return missed_parts_of_solid(*grid_shape, *surface, held, lost_reach * grid_shape->size, options.threads).triangles;
            };
            const std::size_t with = missed_by(inside), without = missed_by(without_walls);
            if (with < without) {
                leave_out = false;
                report.walls_against_topology = true;
                report.notes.push_back("the " + count_text(report.wall_hexes) + " hexes moved inside to hold walls thinner than the cells were kept though the solid's boundary has genus " +
                                       std::to_string(settled.genus) + " in " + count_text(settled.components) + " part(s) with them and " +
                                       std::to_string(plain.genus) + " in " + count_text(plain.components) + " without" +
                                       (known ? " (the surface's " + std::to_string(surface_handles) + " in " + count_text(report.diagnosis.components) + ")" : "") +
                                       ": without them " + count_text(without) + " triangles lie more than " + std::to_string(lost_reach) +
                                       " cells from every hex of the solid, with them " + count_text(with));
                say("walls: kept (without them " + count_text(without) + " triangles are missed, with them " + count_text(with) + "; genus " +
                    std::to_string(settled.genus) + " with them, " + std::to_string(plain.genus) + " without)");
            }
        }
        if (leave_out) {
            const std::string with = settled.repair.manifold() ? "the solid's boundary had genus " + std::to_string(settled.genus) + " in " +
                                                                      count_text(settled.components) + " part(s)"
                                                                : "the interface could not be made manifold";
            report.notes.push_back("the " + count_text(report.wall_hexes) + " hexes moved inside to hold walls thinner than the cells were left out: with them " +
                                   with + ", without them the boundary has genus " + std::to_string(plain.genus) + " in " + count_text(plain.components) +
                                   " part(s)" + (known ? ", the surface's " + std::to_string(surface_handles) + " in " + count_text(report.diagnosis.components) : ""));
            say("walls: left out (" + with + "; without them genus " + std::to_string(plain.genus) + ")");
            report.wall_hexes = 0;
            inside = std::move(without_walls);
            settled = plain;
        }
    }
    classes = CellClassification{};
    winding.reset();
    report.bumps_removed = settled.staircase.removed;
    report.dents_filled = settled.staircase.added;
    if (options.staircase_reach > 0.0)
        say("staircase: " + count_text(settled.staircase.removed) + " one-cell bumps removed, " + count_text(settled.staircase.added) + " dents filled");
    const ManifoldRepairReport& repair = settled.repair;
    report.repair_added = repair.added;
    report.repair_removed = repair.removed;
    if (!repair.manifold())
        return make_error(ErrorCode::invalid, "the interface could not be made manifold: " + count_text(repair.remaining_edges) +
                                                  " non-manifold edges and " + count_text(repair.remaining_vertices) + " nodes remain");
    if (settled.islands > 0)
        report.notes.push_back(count_text(settled.islands) + " island(s) of " + count_text(settled.island_hexes) +
                               " hexes dropped: parts of the model too thin for cells of size " + std::to_string(report.size));
    if (settled.pockets > 0)
        report.notes.push_back(count_text(settled.pockets) + " pocket(s) of " + count_text(settled.pocket_hexes) +
                               " outside hexes filled: cavities or tunnels too thin for cells of size " + std::to_string(report.size));
    if (seek_missed) {
        // What the solid misses, as it stands after the repair and the islands' removal: a part
        // held only by an island that was dropped (dino's claws at 120k) counts.
        std::vector<Vec3> held;
        for (Cell c : mesh.cells())
            if (inside[static_cast<std::size_t>(c.idx())]) held.push_back(mesh.cell_centre(c));
        MissedParts missed = missed_parts_of_solid(*grid_shape, *surface, held, options.retry_missed * grid_shape->size, options.threads);
        report.missed_triangles = missed.triangles;
        if (missed_points) *missed_points = std::move(missed.points);
    }
    std::vector<Cell> solid = cells_where(mesh, inside, true);
    if (solid.empty()) return make_error(ErrorCode::invalid, "the manifold repair left no hex inside the surface");
    report.stages.push_back(clock_repair.finish(count_text(repair.added) + " hexes moved in, " + count_text(repair.removed) + " out"));
    say("repair: " + count_text(repair.added) + " hexes moved inside, " + count_text(repair.removed) + " outside, in " +
        std::to_string(repair.rounds) + " rounds");

    // --- sheets ---
    detail::StageClock clock_sheets("sheets");
    {
        Property<Cell, int> material = mesh.add_property<Cell, int>("material", 2);
        for (Cell c : solid) material[c] = 1;
    }
    std::vector<Vertex> interface_nodes, inner_copies;
    if (options.keep == KeepSides::inside) {
        std::vector<Cell> outside = cells_where(mesh, inside, false);
        cut(mesh, outside, CutOptions{true});
        std::vector<Cell> all(mesh.cells().begin(), mesh.cells().end());
        auto pillowed = pillow(mesh, all);
        if (!pillowed) return pillowed.error();
        interface_nodes = pillowed->copied_from;
        inner_copies = pillowed->new_vertices;
    } else {
        auto inner = pillow(mesh, solid);
        if (!inner) return inner.error();
        interface_nodes = inner->copied_from;
        inner_copies = inner->new_vertices;
        const std::vector<Cell> outside = cells_where_material(mesh, 2);
        if (!outside.empty()) {
            auto outer = pillow(mesh, outside);
            if (!outer) return make_error(ErrorCode::invalid, "the outside could not be pillowed (does the surface touch the background's boundary?): " +
                                                                  outer.error().message);
        }
    }
    // The last edit of the topology: the grid's and the pillow's spare capacity goes back.
    mesh.shrink_to_fit();
    report.stages.push_back(clock_sheets.finish(count_text(mesh.cell_count()) + " hexes, " + count_text(interface_nodes.size()) + " surface nodes"));
    say("sheets: " + count_text(mesh.cell_count()) + " hexes, " + count_text(interface_nodes.size()) + " nodes on the surface");

    // --- place ---
    detail::StageClock clock_place("place");
    const std::vector<Vertex> over_holes =
        place_on_surface(mesh, interface_nodes, inner_copies, *surface, find_surface_holes(surface->points(), surface->triangles()), 0.5, local_size);
    report.hole_nodes = over_holes.size();
    if (!over_holes.empty()) {
        report.notes.push_back(count_text(over_holes.size()) + " boundary nodes span holes of the surface wider than a cell: they are not on the surface " +
                               "(the mesh closes the holes where the generalised winding number does)");
        say("place: " + count_text(over_holes.size()) + " nodes over holes wider than a cell left off the surface");
    }
    // Every node off the surface free, the boundary and the material interface held.
    auto hold_surface_nodes = [&]() {
        ConstraintOptions hold;
        hold.boundary = BoundaryMode::fixed;
        hold.fixed = interface_nodes;
        hold.fixed_property.clear();
        return make_constraints(mesh, hold);
    };
    {
        // Jacobi Laplacian of every node off the surface, the surface nodes held: 20 sweeps take
        // most of the fresh sheets' inverted hexes out (1,970 -> 151 on femur.off at 30k hexes).
        const int sweeps = 20;
        auto constraints = hold_surface_nodes();
        if (!constraints) return constraints.error();
        SmoothOptions so;
        so.method = SmoothMethod::laplacian;
        so.max_iterations = sweeps;
        if (sweeps > 0) {
            auto smoothed = smooth(mesh, *constraints, so);
            if (!smoothed) return smoothed.error();
            say("place: " + smoothed->brief_report());
        }
    }
    std::vector<Vertex> pinned;
    if (options.pin_uncovered) {
        pinned = pin_uncovered(mesh, cells_where_material(mesh, 1), *surface, 0.5 * report.size, 3.0 * report.size);
        report.pinned_nodes = pinned.size();
        if (!pinned.empty()) say("place: " + count_text(pinned.size()) + " nodes pinned where the surface was not covered");
    }
    report.placed_inverted = measure_hex_quality(mesh).inverted;
    report.stages.push_back(clock_place.finish(count_text(report.placed_inverted) + " inverted"));

    // --- optimize ---
    if (options.optimize) {
        detail::StageClock clock_optimize("optimize");
        // One run of the optimisation from the placed nodes, hexes judged in their own size or not;
        // it records its released and loosened nodes, its notes and its summary in the report.
        auto run_optimizer = [&](bool own_size, double time_limit) -> Status {
            ConstraintOptions constraint_options;
            constraint_options.boundary = BoundaryMode::surface;
            constraint_options.surface = surface;
            constraint_options.feature_angle_degrees = options.feature_angle_degrees;
            constraint_options.fixed_property.clear();  // as in the place stage: the pipeline decides what is held
            if (options.keep == KeepSides::both)
                for (Vertex v : mesh.vertices())
                    if (mesh.is_boundary(v)) constraint_options.fixed.push_back(v);
            auto constraints = make_constraints(mesh, constraint_options);
            if (!constraints) return constraints.error();
            if (options.keep == KeepSides::both)
                for (Vertex v : interface_nodes) constraints->set_role(v, VertexRole::surface);
            for (Vertex v : pinned) constraints->set_role(v, VertexRole::fixed);
            // Over a hole there is no surface to slide on: those nodes move freely.
            for (Vertex v : over_holes) constraints->set_role(v, VertexRole::free);
            std::vector<std::uint8_t> held(mesh.vertex_slots(), 0);
            if (!options.slide)
                for (Vertex v : interface_nodes)
                    if (constraints->role(v) == VertexRole::surface) {
                        constraints->set_role(v, VertexRole::fixed);
                        held[static_cast<std::size_t>(v.idx())] = 1;
                    }
            if (options.tether > 0.0) constraints->tether_surface_vertices(mesh, options.tether, options.tether_free_radius);
            if (options.cover > 0.0) {
                const HexSetBoundary quads = hex_set_boundary(mesh, cells_where_material(mesh, 1));
                std::vector<std::array<Vertex, 4>> faces;
                faces.reserve(quads.quads.size());
                for (HalfFace h : quads.quads) faces.push_back(mesh.halfface_vertices(h));
                constraints->cover_surface(mesh, std::move(faces), options.cover, options.cover_tolerance,
                                           options.cover_reach > 0.0 ? options.cover_reach : std::numeric_limits<double>::infinity());
            }
            OptimizeOptions optimizer = options.optimizer;
            optimizer.time_limit_seconds = time_limit;
            // A fresh placement untangles in a few rounds or not at all with the nodes on the surface
            // (where a thin part puts both sides within a cell): the release below handles the rest.
            optimizer.max_untangle_rounds = std::min(optimizer.max_untangle_rounds, options.max_untangle_rounds);
            optimizer.threads = options.threads;
            optimizer.progress = optimizer.progress || static_cast<bool>(options.progress);
            // The lift runs once, after the volume stage (each run's shape phase would undo part of
            // what an earlier run's lift did, and the volume correction's moves cost some of it).
            optimizer.lift_rounds = 0;
            // On a refined grid the hexes differ in size by design (a third of a cell, and less in the
            // sheets over them): each is judged in its own size, or the untangling's regularisation,
            // set in the mean edge length, lets clusters of small hexes collapse (docs/benchmarks.md).
            optimizer.own_size = own_size || optimizer.own_size || report.refined_cells > 0 || report.transition_cells > 0;
            // Untangling works through the mean-ratio barrier whatever the shape objective: with the
            // condition number as the barrier bunny00's 80 placed inverted hexes stayed inverted.
            std::optional<OptimizeSummary> untangled;
            if (optimizer.objective != ShapeObjective::mean_ratio && report.placed_inverted > 0) {
                OptimizeOptions first = optimizer;
                first.objective = ShapeObjective::mean_ratio;
                auto run = untangle(mesh, *constraints, first);
                if (!run) return run.error();
                untangled = std::move(*run);
            }
            auto summary = optimize(mesh, *constraints, optimizer);
            if (!summary) return summary.error();
            if (untangled) {
                summary->before = untangled->before;
                summary->iterations += untangled->iterations;
                summary->untangle_rounds += untangled->untangle_rounds;
                summary->untangle_seconds += untangled->total_seconds;
                summary->total_seconds += untangled->total_seconds;
            }
            // Where hexes stay inverted, the surface constraint is what holds them (a node pinned to a
            // fold of the surface, a sheet squeezed against a thin wall): let the surface nodes around
            // them off the surface, one more ring of hexes each time, and untangle that region again.
            OptimizeSummary total = *summary;
            // One time limit for all the runs below: each gets what is left of it.
            const double limit = optimizer.time_limit_seconds;
            auto remaining = [&]() { return limit > 0 ? std::max(limit - total.total_seconds, 1e-3) : 0.0; };
            auto add = [&total](const OptimizeSummary& next) {
                total.after = next.after;
                total.still_inverted = next.still_inverted;
                total.iterations += next.iterations;
                total.untangle_rounds += next.untangle_rounds;
                total.total_seconds += next.total_seconds;
                total.termination = next.termination;
            };
            auto release = [&]() -> Status {
                for (int ring = 0; ring < 4 && !summary->still_inverted.empty(); ++ring) {
                    const std::vector<Cell> region = grow_by_rings(mesh, summary->still_inverted, ring + 1);
                    // Held nodes first slide on the surface; sliding ones leave it.
                    for (Cell c : region)
                        for (Vertex v : mesh.cell_vertices(c)) {
                            std::uint8_t& h = held[static_cast<std::size_t>(v.idx())];
                            if (h == 1) {
                                constraints->set_role(v, VertexRole::surface);
                                h = 2;
                            } else if (h != 2 && constraints->role(v) == VertexRole::surface) {
                                // Free to untangle (the untangler ignores ties), but tied to the
                                // surface in the shape phase after it, as a loosened node is: untied,
                                // a tip the release reaches retracts (bull at 30k: 4.9 cells short).
                                constraints->set_role(v, VertexRole::free);
                                constraints->keep_covering(v);
                                ++report.released_nodes;
                            }
                        }
                    for (std::uint8_t& h : held)
                        if (h == 2) h = 0;
                    say("optimize: " + count_text(summary->still_inverted.size()) + " hexes still inverted; " + count_text(report.released_nodes) +
                        " surface nodes released");
                    OptimizeOptions local = optimizer;
                    local.time_limit_seconds = remaining();
                    local.local_threshold = 0.2;
                    local.rings = 2 + ring;
                    summary = optimize(mesh, *constraints, local);
                    if (!summary) return summary.error();
                    add(*summary);
                }
                // What stays inverted is mostly crushed: hexes a hundredth of a cell across where a
                // wall or a wedge is thinner than the sheets (3torus at 120k). With the determinants
                // regularised in the length scale, collapsing is downhill for an inverted corner and
                // those stay; regularised in each corner's own size, they are pushed apart
                // (UntangleObjective::own_size): with two rings of hexes around them, then three, four.
                for (int rings = 2; rings <= 4; ++rings) {
                    const bool time_left = limit <= 0.0 || total.total_seconds < limit;
                    if (!options.untangle_in_own_size || optimizer.untangle_objective == UntangleObjective::own_size || !time_left ||
                        summary->still_inverted.empty())
                        break;
                    OptimizeOptions local = optimizer;
                    local.untangle_objective = UntangleObjective::own_size;
                    local.local_threshold = 0.0;
                    local.local_cells = summary->still_inverted;
                    local.rings = rings;
                    local.time_limit_seconds = remaining();
                    const std::size_t before = summary->still_inverted.size();
                    summary = optimize(mesh, *constraints, local);
                    if (!summary) return summary.error();
                    add(*summary);
                    say("optimize: " + count_text(before) + " hexes still inverted, untangled in their own size with " + std::to_string(rings) +
                        " rings around them: " + count_text(summary->still_inverted.size()) + " left");
                }
                return Ok{};
            };
            if (Status s = release(); !s) return s.error();
            if (!options.slide && options.slide_locally) {
                // The held nodes slide now, but only around the hexes still poor (below 0.35): the rest
                // of the boundary keeps the placement's fidelity.
                for (std::size_t i = 0; i < held.size(); ++i)
                    if (held[i] == 1) constraints->set_role(Vertex(static_cast<std::int32_t>(i)), VertexRole::surface);
                std::fill(held.begin(), held.end(), 0);
                OptimizeOptions local = optimizer;
                local.time_limit_seconds = remaining();
                local.local_threshold = 0.35;
                local.rings = 2;
                summary = optimize(mesh, *constraints, local);
                if (!summary) return summary.error();
                add(*summary);
                say("optimize: sliding around the poor hexes: min scaled Jacobian " + std::to_string(summary->after.min_scaled_jacobian));
                if (Status s = release(); !s) return s.error();
            }
            if (report.released_nodes > 0 && summary->still_inverted.empty()) {
                // The release's runs are local: the shape phase and the polish over the whole mesh,
                // which the first run skipped while hexes were inverted, come now.
                OptimizeOptions whole = optimizer;
                whole.time_limit_seconds = remaining();
                summary = optimize(mesh, *constraints, whole);
                if (!summary) return summary.error();
                add(*summary);
                say("optimize: the whole mesh again: min scaled Jacobian " + std::to_string(summary->after.min_scaled_jacobian));
            }
            if ((options.quality_floor > 0.0 || options.loosen_reach > 0.0) && summary->still_inverted.empty()) {
                // Two kinds of hexes are held by the surface: those still below the quality floor
                // (where the surface curves within a cell, a boundary face on it cannot be square) and
                // those where the mesh fell short of the surface (at a tip the projection fights the
                // coverage ties). Their surface nodes leave the surface but stay tied to it (to the
                // samples their quads cover, and each to its closest point), one more ring of hexes
                // each round, and the region (with the hexes below the floor) is optimised again. A
                // quality step is kept if the minimum does not drop (the optimiser's rule: else the
                // optimiser keeps its input, and the nodes stay loose); a step for the hexes short of
                // the surface only if it leaves the mesh no farther short than before anywhere: else it
                // is undone and no more such steps are made.
                const double reach = options.loosen_reach > 0.0 ? options.loosen_reach * report.size : std::numeric_limits<double>::infinity();
                bool reach_steps = options.loosen_reach > 0.0;
                std::size_t floor_loosened = 0, reach_loosened = 0;
                auto loosen = [&](std::vector<Cell> seeds, int ring) {
                    std::vector<Vertex> loosened;
                    for (Cell c : grow_by_rings(mesh, std::move(seeds), ring))
                        for (Vertex v : mesh.cell_vertices(c))
                            if (constraints->role(v) == VertexRole::surface) {
                                constraints->set_role(v, VertexRole::free);
                                constraints->keep_covering(v);
                                loosened.push_back(v);
                            }
                    return loosened;
                };
                auto optimize_around = [&](std::vector<Cell> local_cells) -> Status {
                    OptimizeOptions local = optimizer;
                    local.time_limit_seconds = remaining();
                    local.local_threshold = options.quality_floor;
                    local.local_cells = std::move(local_cells);
                    local.rings = 2;
                    summary = optimize(mesh, *constraints, local);
                    if (!summary) return summary.error();
                    return Ok{};
                };
                for (int ring = 0; ring < 3; ++ring) {
                    if (limit > 0 && total.total_seconds >= limit) break;
                    std::vector<Cell> poor;
                    if (options.quality_floor > 0.0)
                        for (Cell c : mesh.cells())
                            if (hex_scaled_jacobian(mesh.cell_points(c)) < options.quality_floor) poor.push_back(c);
                    const bool any_poor = !poor.empty();
                    if (any_poor) {
                        const double min_before = summary->after.min_scaled_jacobian;
                        const std::vector<Vertex> loosened = loosen(std::move(poor), ring);
                        if (!loosened.empty()) {
                            if (Status s = optimize_around({}); !s) return s.error();
                            add(*summary);
                            floor_loosened += loosened.size();
                            say("optimize: " + count_text(loosened.size()) + " surface nodes of the hexes below " + std::to_string(options.quality_floor) +
                                " let off the surface: min scaled Jacobian " + std::to_string(min_before) + " -> " +
                                std::to_string(summary->after.min_scaled_jacobian));
                        }
                    }
                    bool any_short = false;
                    if (reach_steps) {
                        const ShortOfTheSurface before = short_of_the_surface(mesh, cells_where_material(mesh, 1), *surface, reach);
                        any_short = !before.cells.empty();
                        std::vector<Vec3> positions_before(mesh.vertex_slots());
                        for (Vertex v : mesh.vertices()) positions_before[static_cast<std::size_t>(v.idx())] = mesh.position(v);
                        const std::vector<Vertex> loosened = any_short ? loosen(before.cells, ring) : std::vector<Vertex>{};
                        if (!loosened.empty()) {
                            const OptimizeSummary summary_before = *summary;
                            if (Status s = optimize_around(before.cells); !s) return s.error();
                            const double farthest = short_of_the_surface(mesh, cells_where_material(mesh, 1), *surface, reach).farthest;
                            const std::string cells_text = std::to_string(farthest / report.size) + " cells short of the surface at most (" +
                                                           std::to_string(before.farthest / report.size) + " before)";
                            if (farthest > before.farthest) {
                                for (Vertex v : mesh.vertices()) mesh.set_position(v, positions_before[static_cast<std::size_t>(v.idx())]);
                                for (Vertex v : loosened) constraints->set_role(v, VertexRole::surface);
                                total.total_seconds += summary->total_seconds;  // spent, for the time limit
                                summary = summary_before;
                                reach_steps = false;
                                say("optimize: letting " + count_text(loosened.size()) + " surface nodes short of the surface off it left the mesh " +
                                    cells_text + ": undone");
                            } else {
                                add(*summary);
                                reach_loosened += loosened.size();
                                say("optimize: " + count_text(loosened.size()) + " surface nodes short of the surface let off it: " + cells_text +
                                    ", min scaled Jacobian " + std::to_string(summary->after.min_scaled_jacobian));
                            }
                        }
                    }
                    if (!any_poor && !any_short) break;
                }
                report.loosened_nodes = floor_loosened + reach_loosened;
                if (floor_loosened > 0)
                    report.notes.push_back(count_text(floor_loosened) + " surface nodes were let off the surface, still tied to it, to lift the hexes below " +
                                           std::to_string(options.quality_floor));
                if (reach_loosened > 0)
                    report.notes.push_back(count_text(reach_loosened) + " surface nodes were let off the surface, still tied to it, where the mesh fell " +
                                           "more than " + std::to_string(options.loosen_reach) + " cells short of it");
            }
            if (report.released_nodes > 0)
                report.notes.push_back(count_text(report.released_nodes) + " surface nodes were let off the surface to untangle the hexes around them");
            report.optimizer = std::move(total);
            return Ok{};
        };
        const bool own_size_first = options.optimizer.own_size || report.refined_cells > 0 || report.transition_cells > 0;
        std::vector<Vec3> placed(mesh.vertex_slots());
        for (Vertex v : mesh.vertices()) placed[static_cast<std::size_t>(v.idx())] = mesh.position(v);
        const std::size_t notes_before = report.notes.size();
        const double limit = options.optimizer.time_limit_seconds;
        if (Status s = run_optimizer(own_size_first, limit); !s) return s.error();
        const double left = limit > 0.0 ? limit - report.optimizer->total_seconds : 0.0;
        if (options.retry_in_own_size && !own_size_first && report.optimizer->after.inverted > 0 && (limit <= 0.0 || left > 0.0)) {
            // Hexes left inverted are often clusters crushed to a fraction of the mean size (thin
            // wings, blade tips), where the untangling's regularisation, set in the mean edge
            // length, cannot tell them apart: optimise again from the placed nodes with every hex
            // judged in its own size, and keep whichever run leaves fewer inverted.
            const SurfaceToHexReport first = report;
            std::vector<Vec3> first_positions(mesh.vertex_slots());
            for (Vertex v : mesh.vertices()) {
                first_positions[static_cast<std::size_t>(v.idx())] = mesh.position(v);
                mesh.set_position(v, placed[static_cast<std::size_t>(v.idx())]);
            }
            report.notes.resize(notes_before);
            report.released_nodes = 0;
            report.loosened_nodes = 0;
            say("optimize: " + count_text(first.optimizer->after.inverted) + " hexes left inverted: again from the placed nodes, each hex judged in its own size");
            if (Status s = run_optimizer(true, left); !s) return s.error();
            const std::size_t again = report.optimizer->after.inverted;
            const double spent = first.optimizer->total_seconds;
            if (again < first.optimizer->after.inverted) {
                report.optimizer->total_seconds += spent;
                report.notes.push_back("the optimiser left " + count_text(first.optimizer->after.inverted) +
                                       " hexes inverted judging them in the mean size; judged each in its own size, " + count_text(again) +
                                       ": that run is kept");
            } else {
                const double seconds = report.optimizer->total_seconds;
                report = first;
                report.optimizer->total_seconds += seconds;
                for (Vertex v : mesh.vertices()) mesh.set_position(v, first_positions[static_cast<std::size_t>(v.idx())]);
                report.notes.push_back("judging each hex in its own size left " + count_text(again) + " hexes inverted, no fewer: the first run is kept");
            }
        }
        if (seek_missed) {
            // For the retry too: the points of the surface the optimised mesh fell short of by more
            // than retry_missed cells (a tip the sliding let recede: triceratops's horn at 30k, 1.8
            // cells short, where its solid missed nothing).
            ShortOfTheSurface short_points = short_of_the_surface(mesh, cells_where_material(mesh, 1), *surface, options.retry_missed * report.size);
            report.short_points = short_points.points.size();
            if (missed_points) missed_points->insert(missed_points->end(), short_points.points.begin(), short_points.points.end());
        }
        report.stages.push_back(clock_optimize.finish(report.optimizer->termination));
        say("optimize: " + report.optimizer->termination + ", " + count_text(report.optimizer->after.inverted) + " inverted, min scaled Jacobian " +
            std::to_string(report.optimizer->after.min_scaled_jacobian));
    }

    // --- volume ---
    if (options.correct_volume && report.hole_nodes > 0) {
        // The surface's enclosed volume depends on where its holes are closed, which the mesh
        // does its own way: there is no volume to match.
        report.notes.push_back("the volume is not corrected: the mesh closes holes of the surface, whose enclosed volume is then not defined "
                               "(the volume change says how the two differ)");
        say("volume: not applied (the mesh spans holes of the surface)");
    } else if (options.correct_volume) {
        detail::StageClock clock_volume("volume");
        const detail::VolumeCorrection vc = detail::correct_volume(mesh, cells_where_material(mesh, 1), *surface, std::abs(enclosed_volume(*surface)),
                                                                options.quality_floor);
        if (vc.applied) {
            report.volume_correction_scale = vc.scale;
            report.volume_correction_offset = vc.max_offset;
        }
        const std::string detail = vc.applied ? "nodes moved by " + std::to_string(vc.scale) + " of their gap (at most " + std::to_string(vc.max_offset) + ")"
                                              : "not applied";
        report.stages.push_back(clock_volume.finish(detail));
        say("volume: " + detail);
    }

    // --- lift ---
    // Last, the worst hexes are lifted by moving the nodes off the surface one at a time: the
    // boundary stays, and with it the volume and every distance to the surface.
    const double lift_limit = options.optimizer.time_limit_seconds;
    if (options.optimize && options.optimizer.lift_rounds > 0 && report.optimizer && lift_limit > 0.0 && report.optimizer->total_seconds >= lift_limit) {
        report.notes.push_back("the optimiser's time limit was spent, so the worst hexes were not lifted");
    } else if (options.optimize && options.optimizer.lift_rounds > 0 && report.optimizer && report.optimizer->after.inverted == 0) {
        detail::StageClock clock_lift("lift");
        auto constraints = hold_surface_nodes();
        if (!constraints) return constraints.error();
        const LiftSummary lifted = lift_worst_hexes(mesh, *constraints, options.optimizer.lift_threshold, options.optimizer.lift_rounds);
        const std::string detail = count_text(lifted.vertices) + " inner nodes of the hexes below " + std::to_string(options.optimizer.lift_threshold) +
                                   " moved: min scaled Jacobian " + std::to_string(lifted.min_before) + " -> " + std::to_string(lifted.min_after);
        report.stages.push_back(clock_lift.finish(detail));
        say("lift: " + detail);
    }

    // --- measure ---
    detail::StageClock clock_measure("measure");
    {
        Property<Cell, double> sj = mesh.add_property<Cell, double>("scaled_jacobian", 0.0);
        std::size_t acceptable = 0;
        for (Cell c : mesh.cells()) {
            sj[c] = hex_scaled_jacobian(mesh.cell_points(c));
            acceptable += sj[c] >= 0.5 && sj[c] <= 1.0 + 1e-12;
        }
        report.hexes = mesh.cell_count();
        report.acceptable_share = report.hexes ? static_cast<double>(acceptable) / static_cast<double>(report.hexes) : 0.0;
    }
    report.quality = measure_hex_quality(mesh);
    const std::vector<Cell> solid_now = cells_where_material(mesh, 1);
    report.solid_hexes = solid_now.size();
    SurfaceFidelityOptions fidelity_options;
    fidelity_options.threads = options.threads;
    report.fidelity = measure_surface_fidelity(mesh, solid_now, *surface, fidelity_options);
    std::tie(report.boundary_components, report.boundary_genus) = detail::boundary_topology(mesh, solid_now);
    if (report.diagnosis.genus && report.boundary_genus != *report.diagnosis.genus)
        report.notes.push_back("the mesh's boundary has genus " + std::to_string(report.boundary_genus) + ", the surface " +
                               std::to_string(*report.diagnosis.genus) + ": features thinner than the cells (size " + std::to_string(report.size) +
                               ") were closed or lost; more --cells or a smaller --size resolves them");
    report.stages.push_back(clock_measure.finish());

    report.total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const StageReport& s : report.stages) report.peak_rss_bytes = std::max(report.peak_rss_bytes, s.peak_rss_bytes);
    return result;
}

}  // namespace hexsheet
