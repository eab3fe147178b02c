// The surface -> hex pipeline (Shepherd & Johnson 2007, sections 3 and 4, done per hex): a closed
// triangle surface in, a conformal all-hex mesh of its inside out.
//
//   diagnose  the surface: closed, manifold, oriented, self-intersecting, inside out (flipped)
//   grid      a background grid of cubes 5 % larger than the bounding box (of it the cells inside
//             the surface or near it), or a given hex mesh
//   classify  each hex by the generalised winding number of its centre (or the other rules)
//   repair    one-cell bumps and dents of the staircase, then the interface until it is a
//             2-manifold (no hexes touching along an edge or a node)
//   sheets    cut away the outside and pillow the solid (one sheet), or pillow both sides
//   place     the interface nodes on the surface (closest points)
//   optimize  untangle and shape-optimise with the boundary nodes sliding on the surface
//   volume    move the boundary nodes off the surface by a share of the chord gap to keep the volume
//   measure   quality, volumes and the two-sided Hausdorff distance
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hexsheet/hex/mesh.h"
#include "hexsheet/hex/result.h"
#include "hexsheet/opt/hex_quality_measures.h"
#include "hexsheet/opt/optimize.h"
#include "hexsheet/opt/triangle_surface.h"
#include "hexsheet/sheet/classify_cells.h"
#include "hexsheet/sheet/surface_diagnosis.h"
#include "hexsheet/sheet/surface_fidelity.h"

namespace hexsheet {

enum class KeepSides {
    inside,  ///< a solid mesh of the inside (material 1)
    both,    ///< the whole background mesh, inside material 1 and outside material 2, conformal at the surface
};

struct SurfaceToHexOptions {
    /// Edge length of the background cubes; 0: sized from target_hexes.
    double size = 0.0;
    /// With size 0: about this many hexes in the result (the solid with KeepSides::inside, the
    /// whole box with KeepSides::both).
    std::size_t target_hexes = 30000;
    /// Instead of a grid, this hex mesh (copied) is the background.
    const HexMesh* background = nullptr;
    /// The grid is 3-refined (conformal templates, grid_refinement.h) around the cells holding
    /// surface where the solid or a gap is thinner than this many cells (mark_thin_parts), so such
    /// parts get cells of a third. 0: a uniform grid. Not applied (a note says so) to a given
    /// background or with KeepSides::both. Experimental: docs/benchmarks.md.
    double refine_thin = 0.0;
    /// The grid is 3-refined, as with refine_thin, around the surface a uniform grid would miss
    /// by more than this many cells: where no grid cell inside the surface comes that near
    /// (mark_missed_parts: a tail or an antler's tip thinner than a cell). 0: not. Experimental:
    /// docs/benchmarks.md.
    double refine_missed = 0.0;
    /// The grid is 3-refined, as with refine_thin, around the cells holding these points too (the
    /// retry puts there the hexes a run on the uniform grid left inverted and the points of the
    /// surface its mesh fell short of). Empty: not.
    std::vector<Vec3> refine_at;
    /// On a uniform grid of its own sizing (no background given, the inside kept, no refinement
    /// asked for): when the grid misses parts of the surface by more than this many cells
    /// (mark_missed_parts, as refine_missed), or the optimised mesh falls short of points of the
    /// surface by more than this many cells (a tip the optimisation let recede), or the mesh has
    /// hexes left inverted, the surface is meshed a second time with refine_missed at this value
    /// and refine_at those points and the inverted hexes' centres, and that mesh is kept if it is
    /// better (missed_retry_is_better, with 0.3 as the acceptable minimum). Where the uniform mesh is valid with a minimum of 0.3 or more and that
    /// refined mesh has hexes at or below 0.3 (its grid is coarser, to keep the hex count, and can
    /// hold a part too thinly that the uniform grid held well), a third run refines around their
    /// centres too (when optimised), and is kept if better than the mesh kept so far.
    /// A note says what each run gave and which was kept. Only models with such parts pay for the
    /// other runs; the optimiser's time limit, if any, covers all of them. 0: never.
    double retry_missed = 1.25;
    /// The hexes the refinement may add, as a share of target_hexes (fit_refinement_budget): the
    /// thin parts worth most per hex are refined first. 0 or less: no limit (the default: a budget
    /// of 1/4 met the contract on fewer models, docs/benchmarks.md).
    double refine_budget = 0.0;
    /// With KeepSides::inside, only the grid's cells inside the surface or within this many cells
    /// of it are built, refined or not (GridBand; the rest of the box is outside, far from
    /// the surface, and would be cut away): the same mesh for a fraction of the memory and time.
    /// 0 or less: the whole box.
    double grid_band = 3.0;
    GroupRule group = GroupRule::winding;
    KeepSides keep = KeepSides::inside;
    /// Boundary edges sharper than this (degrees from flat) become feature curves the optimiser
    /// slides nodes along. 0 (the default): every boundary node slides on the surface; sharp-feature
    /// capture is not done yet.
    double feature_angle_degrees = 0.0;
    /// Before the repair, a hex with five faces on the staircase standing on a flat layer (a
    /// one-cell bump, not a thin part's tip) or an outside hex with five inside neighbours (a
    /// dent) is moved across when the surface passes within this many cells of its centre
    /// (smooth_staircase): the pillow hexes at such bumps set the minimum quality of many
    /// models. 0: none.
    double staircase_reach = 0.5;
    /// Hexes the middle of a gap or tunnel at most this many cells wide passes through are moved
    /// outside after the classification (find_gap_cells), so the mesh does not close over it; a
    /// group of them that would split a part off or give the mesh more handles than the surface
    /// has stays inside (open_gaps). Only with GroupRule::winding or fraction (the paper's modes
    /// are kept as the paper has them). 0: none.
    double open_gaps = 1.0;
    /// A gap is opened only where the solid on both sides of it is at least this many cells thick:
    /// between thinner parts (fingers, antler tines) opening it takes their hexes away.
    double gap_walls = 1.0;
    /// Hexes outside that the middle of a wall or rod of the solid at most this many cells thick
    /// passes through are moved inside after the gaps are opened (find_wall_cells; not a gap's
    /// hexes, nor a refined grid's transition templates), so a wall thinner than the cells (a
    /// hollow part's shell) is held by a layer of hexes and the mesh gets no holes through it.
    /// Groups of them that would add a handle stay out (fill_walls). The rest are kept only if the
    /// solid, once settled (staircase, manifold repair, islands, pockets), has a boundary no
    /// farther from the surface's genus and parts than without them (genus only, against 0, where
    /// the surface's is not known; a note says when they are left out): around a thin part the
    /// repair can bore a handle through them. On a grid built (not given), where the solid without
    /// them misses more of the surface by more than retry_missed cells (1.25 where that is 0),
    /// they are kept anyway (parts lost whole: a ribbed plate's ribs; walls_against_topology),
    /// and surface_to_hex meshes the model without them too: which error weighs more shows only
    /// after the optimisation (the refined retries of that run fill walls by their own rule). The
    /// mesh with them, whose handles are a defect of their own, is kept only as
    /// walls_mesh_is_better says; a note gives both. Only with GroupRule::winding or fraction.
    /// 0: none.
    double fill_walls = 1.5;
    /// Before optimising, pin a boundary node onto every part of the surface farther than half a
    /// cell from the mesh (tips, thin protrusions), held through the optimisation.
    bool pin_uncovered = false;
    /// Springs from the surface nodes to where the placement put them, of this weight (one term of
    /// the objective's mean per node at one edge length away; see
    /// VertexConstraints::tether_surface_vertices): free sliding lets whole regions drift off ears
    /// and tips. 0: none.
    double tether = 0.0;
    /// How far (in cells) a surface node slides before its tether starts to pull.
    double tether_free_radius = 0.0;
    /// Weight of the coverage terms that keep the mesh's surface quads on every part of the
    /// surface while the nodes slide (VertexConstraints::cover_surface; 0: none), and how far (in
    /// cells) a quad may leave a sample's tangent plane before they pull.
    double cover = 10.0;
    double cover_tolerance = 0.2;
    /// How far (in cells) a quad's tied point may be from its sample before the coverage terms
    /// also pull it back point to point, where the mesh receded from the sample (a tip the quads
    /// slid off sideways; not a gap or tunnel the hexes closed over); 0 or less: never.
    double cover_reach = 0.5;
    /// Let the surface nodes slide on the surface while optimising (off: they stay where the
    /// placement put them, except around hexes that stay inverted).
    bool slide = true;
    /// With slide off: afterwards let the surface nodes slide around the hexes that are still poor
    /// (scaled Jacobian below 0.35, two rings), in the optimiser's local mode.
    bool slide_locally = true;
    /// Run the optimiser (untangle + shape); off leaves the projected mesh as it is.
    bool optimize = true;
    /// The optimiser's settings; its threads are overridden by `threads` below, and it prints its
    /// own progress on stderr when `optimizer.progress` is set or a `progress` callback is given. The pipeline's default
    /// shape phase is 60 iterations: the scaled-Jacobian polish that follows sets the minimum, and
    /// on hand.off and knot.off at 30k hexes 400 iterations gained 0.006 and 0.002 of it for 4-5x
    /// the time. Its `own_size` is turned on where the grid is refined (refine_thin): a graded
    /// mesh's hexes differ in size by design. Its lift (`lift_rounds`, `lift_threshold`) runs
    /// once, as the stage "lift" after the volume correction, on the nodes off the surface only
    /// (the boundary, and so the volume and the Hausdorff distance, stay); not once the time limit
    /// is spent.
    OptimizeOptions optimizer = [] {
        OptimizeOptions o;
        o.max_iterations = 60;
        return o;
    }();
    /// When the optimisation leaves hexes inverted and did not judge each hex in its own size
    /// (`optimizer.own_size`, or a refined grid), optimise again from the placed nodes with each
    /// hex judged in its own size, and keep the run that leaves fewer inverted (a note says which).
    bool retry_in_own_size = true;
    /// Rounds of the untangling schedule with every boundary node on the surface; hexes still
    /// inverted after them get the surface nodes around them released (up to four growing rings):
    /// free while untangling, tied to the surface in the shape phase (keep_covering).
    /// The optimiser's time limit, if any, covers all these runs together.
    int max_untangle_rounds = 15;
    /// Hexes still inverted after the release are untangled once more, with the nodes of two rings
    /// around them (then three, four while some stay inverted), by UntangleObjective::own_size (each corner's determinant regularised in its
    /// own size: a hex crushed where a wall or wedge is thinner than the sheets is pushed apart
    /// instead of left collapsed).
    bool untangle_in_own_size = true;
    /// After optimising, hexes whose scaled Jacobian is still below this floor have their surface
    /// nodes let off the surface, still tied to it (to the samples their faces cover, and each to
    /// its closest surface point), and are optimised locally again; up to three rounds, one more
    /// ring of hexes each; a round is kept if the minimum does not drop. The volume correction
    /// after it lowers no hex below the floor (nor one already below it). 0: never.
    double quality_floor = 0.4;
    /// The same for the hexes where the mesh fell short of the surface: whose boundary faces hold
    /// the closest point to a point of the surface (a vertex or a triangle centre) outside the mesh
    /// and more than this many cells from it. Such a round is undone, and ends these rounds, if it
    /// leaves the mesh farther short of the surface anywhere than before. 0: never.
    double loosen_reach = 1.0;
    /// After optimising, move the boundary nodes along their normals by a common share of the gap
    /// between their faces and the surface so the volume matches the surface's (the faces are chords
    /// of a curved surface: without this a convex model loses about the mean sagitta times its area).
    bool correct_volume = true;
    /// Test the surface for self-intersections (CGAL; about a second per 100k triangles).
    bool check_self_intersections = true;
    int threads = 0;
    /// Receives progress lines ("classify: 412,344 hexes ..."); may be empty.
    std::function<void(std::string_view)> progress;
};

/// One stage's wall-clock time and the peak resident memory of the process so far (at its end).
struct StageReport {
    std::string name;
    double seconds = 0.0;
    std::size_t peak_rss_bytes = 0;  ///< 0 when the platform cannot tell
    std::string detail;
};

struct SurfaceToHexReport {
    SurfaceDiagnosis diagnosis;
    std::vector<std::string> notes;  ///< what the pipeline assumed or did about the input
    bool flipped = false;            ///< the surface was inside out and was meshed reversed
    double size = 0.0;               ///< background cell size (mean edge length of a given background)
    std::size_t background_hexes = 0;  ///< hexes of the background built (with grid_band, those in or near the surface)
    std::size_t refined_cells = 0;     ///< grid cells split into 27 at thin parts (refine_thin)
    std::size_t transition_cells = 0;  ///< grid cells graded around them
    /// Triangles the uniform grid's solid (repaired, its islands dropped) missed by more than
    /// retry_missed cells (0 where not sought: missed_parts_of_solid); the uniform run's count,
    /// whichever run is kept.
    std::size_t missed_triangles = 0;
    /// Points of the surface (vertices and triangle centres) outside the uniform grid's optimised
    /// mesh and more than retry_missed cells from it (0 where not sought); the uniform run's count,
    /// whichever run is kept.
    std::size_t short_points = 0;
    std::size_t crossed_hexes = 0;
    std::size_t inside_hexes = 0;    ///< after classification, before repair
    std::size_t gap_hexes = 0;       ///< hexes moved outside to open thin gaps and tunnels (open_gaps)
    std::size_t wall_hexes = 0;      ///< hexes moved inside to hold walls thinner than the cells (fill_walls); 0 where they were left out (a note says why)
    /// The wall hexes were kept though the settled solid's topology is farther from the surface's
    /// with them than without (they hold parts the solid would lose); see fill_walls.
    bool walls_against_topology = false;
    std::size_t bumps_removed = 0, dents_filled = 0;  ///< by the staircase smoothing, before the repair
    std::size_t repair_added = 0, repair_removed = 0;
    std::size_t pinned_nodes = 0;    ///< nodes pinned onto uncovered parts of the surface
    /// Triangles reversed to agree with their neighbours (orient_consistently) before meshing; the
    /// diagnosis is then of the reoriented surface.
    std::size_t reoriented_triangles = 0;
    /// Boundary nodes over holes of an open surface wider than a cell, left where the grid put
    /// them and free (their closest point is on such a hole's rim, more than half a cell away, or
    /// more than a cell away anywhere; SurfaceHoles); the volume is then not corrected.
    std::size_t hole_nodes = 0;
    std::size_t placed_inverted = 0; ///< inverted hexes after placing the nodes, before optimising
    std::size_t hexes = 0;           ///< in the result
    std::size_t solid_hexes = 0;     ///< material 1
    HexQualityMeasures quality;      ///< of the result (all its hexes)
    double acceptable_share = 0.0;   ///< share of hexes with scaled Jacobian in Verdict's [0.5, 1]
    SurfaceFidelity fidelity;        ///< material 1 against the surface
    /// The boundary of material 1: its connected quad surfaces and their total genus (compare with
    /// the surface's: a tunnel thinner than the cells closes).
    std::size_t boundary_components = 0;
    int boundary_genus = 0;
    double volume_correction_scale = 0.0;  ///< share of the face gaps the boundary nodes moved by (0: not applied)
    double volume_correction_offset = 0.0; ///< the largest such move
    std::size_t released_nodes = 0;  ///< surface nodes let off the surface to untangle (see the optimize stage)
    std::size_t loosened_nodes = 0;  ///< surface nodes let off the surface, still tied to it, for the quality floor or the loosen reach
    std::optional<OptimizeSummary> optimizer;
    std::vector<StageReport> stages;
    double total_seconds = 0.0;
    std::size_t peak_rss_bytes = 0;
};

struct SurfaceToHexResult {
    /// Cell properties "material" (int: 1 inside, 2 outside) and "scaled_jacobian" (double).
    HexMesh mesh;
    SurfaceToHexReport report;
};

/// Runs the pipeline. Errors (ErrorCode::invalid) say why the surface cannot be meshed: no
/// triangles, nothing enclosed at this size, a background grid too large, an interface that could
/// not be made manifold. A mesh that stays tangled is not an error: see
/// report.quality.inverted (the caller decides; the command exits 1).
Result<SurfaceToHexResult> surface_to_hex(const TriangleSurface& surface, const SurfaceToHexOptions& options = {});

/// Whether the mesh of a grid refined around the parts a uniform grid missed (`refined`) is kept
/// over the uniform grid's (`uniform`): it leaves fewer hexes inverted, or as many and is closer
/// to the surface (two-sided Hausdorff distance) with a minimum scaled Jacobian no lower than
/// the smaller of the uniform mesh's and `acceptable` (surface_to_hex passes 0.3, below which
/// issue 5 counts a mesh as failed), or, as many inverted, it lifts the minimum from below
/// `acceptable` to it or above at a Hausdorff distance at most 5 % larger (cow at 120k: 0.239 /
/// 1.42 % uniform, 0.363 / 1.43 % refined). The refinement is for fidelity, and it can cost
/// quality: at a tip that tapers to a point the refined cells are lost too and the mesh comes
/// out worse.
bool missed_retry_is_better(const SurfaceToHexReport& uniform, const SurfaceToHexReport& refined, double acceptable);

/// Whether the mesh with wall hexes kept against the topology rule (`with`; see
/// SurfaceToHexOptions::fill_walls) is kept over the mesh with them left out (`without`). Its
/// handles are a defect of their own, so it must leave fewer hexes inverted, or as many and be
/// better by missed_retry_is_better (closer, its minimum scaled Jacobian no lower than the smaller
/// of the other's and `acceptable`) and a fifth or more closer to the surface (boeing at 30k on
/// the uniform grid: 0.234 / 2.81 % with them, 0.101 / 4.61 % without; elk: 0.236 / 1.32 % with
/// them is not kept over 0.375 / 1.54 %).
bool walls_mesh_is_better(const SurfaceToHexReport& with, const SurfaceToHexReport& without, double acceptable);

}  // namespace hexsheet
