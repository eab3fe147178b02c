// Untangling and shape optimisation of hex meshes by moving vertices: the Ceres-based optimiser.
//
// Quality is judged at the 9 Jacobians Verdict uses per hex: the 8 corner matrices
// A = [p_a - p_k, p_b - p_k, p_c - p_k] (the corner's three neighbours, right-handed) and the
// centre's principal axes. Each gives one term; the objective is their mean:
//   condition   |A|_F |adj A|_F / (3 chi(det A))             (= |A|_F |A^-1|_F / 3 when valid)
//   mean_ratio  |A|_F^2 / (3 chi(det A)^(2/3))               (= 1 / mean ratio when valid)
//   scaled_jacobian |a0| |a1| |a2| / chi(det A)               (= 1 / corner scaled Jacobian)
// with chi(d, eps) = (d + sqrt(d^2 + eps^2)) / 2, a determinant that stays positive for inverted
// corners. Untangling drives eps to 0 (Garanzha et al. 2021's schedule, after Escobar et al.
// 2003): the same objective pulls inverted corners out and then becomes a barrier that keeps
// them valid. Determinants are measured in units of the mesh's mean edge length cubed, so results
// do not change when a mesh is scaled. Knupp's untangle metric sum (|d - b| - (d - b))^3, b a
// fraction of the mean corner determinant, is available for untangling too, and so is the mean
// ratio with each corner's determinant regularised in its own size: chi(det A / s^3)^(-2/3),
// s^2 = |A|_F^2 / 3, the same at any scale of A (with one eps for all, a crushed inverted corner
// costs less the smaller it gets, and stays crushed; UntangleObjective::own_size).
//
// Two Ceres configurations: line-search L-BFGS over one gradient problem (the default: memory
// O(vertices), threaded evaluation), and trust-region Levenberg-Marquardt with sparse Cholesky
// (SuiteSparse) over one AutoDiff residual block per term, which converges in fewer iterations on
// small meshes and needs more memory. The trust region minimises the squared excess (f - 1)^2
// of the terms and ignores the polish powers. Fixed vertices are constants; surface and curve vertices
// move in their tangent spaces and are projected back after every step (a Ceres manifold).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "hexsheet/hex/mesh.h"
#include "hexsheet/hex/result.h"
#include "hexsheet/opt/hex_quality_measures.h"
#include "hexsheet/opt/vertex_constraints.h"

namespace hexsheet {

enum class ShapeObjective {
    condition,        ///< |A|_F |A^-1|_F / 3 per term
    mean_ratio,       ///< 1 / (3 det(A)^(2/3) / |A|_F^2) per term
    scaled_jacobian,  ///< |a0| |a1| |a2| / det A per term (the inverse of Verdict's corner scaled Jacobian) plus 0.1 x the mean-ratio term, which stops edges shrinking to nothing (the scaled Jacobian ignores lengths)
};
/// regularized: the shape objective with its determinants regularised by an eps that shrinks,
/// in units of the mesh's length scale; knupp: Knupp's untangle metric; own_size: the mean ratio
/// with each term's determinant regularised in the term's own size (a crushed inverted hex is
/// then pushed as hard as a large one, where with the length scale's eps collapsing is downhill).
enum class UntangleObjective { regularized, knupp, own_size };
enum class SolverKind { lbfgs, trust_region };
/// The linear solver inside the trust-region steps.
enum class TrustRegionLinearSolver { sparse_cholesky, conjugate_gradients };

struct OptimizeOptions {
    ShapeObjective objective = ShapeObjective::mean_ratio;
    UntangleObjective untangle_objective = UntangleObjective::regularized;
    SolverKind solver = SolverKind::lbfgs;
    TrustRegionLinearSolver linear_solver = TrustRegionLinearSolver::sparse_cholesky;
    /// Iterations of the solver for the shape phase (L-BFGS iterations or trust-region steps).
    int max_iterations = 400;
    /// After the shape objective converges, at most this many iterations on the scaled-Jacobian
    /// objective (the measure Verdict's acceptable range and our benchmarks judge); kept only if
    /// the minimum scaled Jacobian does not drop. 0 disables; ignored when objective is already
    /// scaled_jacobian.
    int polish_iterations = 50;
    /// After the polish, when no hex is inverted: sweeps of a vertex-by-vertex search that moves
    /// one vertex at a time to raise the minimum scaled Jacobian of the hexes around it (a compass
    /// search, each move kept only if that minimum rises), over the vertices of the hexes below
    /// `lift_threshold`. The smooth objectives weigh a poor hex as one term among many; this lifts
    /// the worst ones directly, and never lowers the mesh's minimum. 0 disables.
    int lift_rounds = 10;
    double lift_threshold = 0.5;
    /// Outer rounds of the untangling schedule (each a short solve with a smaller eps).
    int max_untangle_rounds = 60;
    /// Stop the shape phase when the relative decrease of the objective over an iteration is below
    /// this.
    double function_tolerance = 1e-9;
    /// Wall-clock limit for the whole run, seconds (0: none).
    double time_limit_seconds = 0.0;
    /// Threads for evaluation and Ceres (0: all hardware threads). With L-BFGS and no time limit
    /// the result is the same for every thread count (the objective sums in fixed blocks of
    /// cells); a time limit stops where the machine's speed puts the solver.
    int threads = 0;
    /// Local (spot) mode: when > 0, only hexes whose scaled Jacobian is below this, and `rings`
    /// layers of hexes around them, have their vertices moved. 0 (and no local_cells) optimises
    /// the whole mesh.
    double local_threshold = 0.0;
    int rings = 2;
    /// Local mode also (or, with local_threshold 0, only) around these hexes: they and `rings`
    /// layers around them have their vertices moved. Handles that are not live are ignored.
    std::vector<Cell> local_cells;
    /// Optional per-cell target Jacobian W (row-major 3x3, indexed by cell slot): the terms judge
    /// A W^-1 instead of A, so W is the shape a corner should have. Empty: the unit cube.
    std::vector<std::array<double, 9>> targets;
    /// Judge each hex in its own size: its terms see A W^-1 / s, s its mean edge length at the
    /// start over the mesh's mean, so the untangling's regularisation (an eps on determinants)
    /// weighs a hex 27 times smaller than the mean like any other instead of letting it collapse.
    /// The shape measures are scale-free, so on a mesh of even size this changes little. s is
    /// taken as at least 1/100: a hex crushed by an earlier run is judged at that size, not at its
    /// crushed one (whose terms would be too stiff for the line search).
    bool own_size = false;
    /// Also try a start from Laplacian smoothing (of the movable vertices only) and begin from
    /// whichever of it and the input has fewer inverted hexes, then the higher minimum scaled
    /// Jacobian. Cheap (a few dozen sweeps) and often untangles perturbed meshes outright.
    /// Unset: on for untangle(), off for optimize(), where a Laplacian start can leave corners so
    /// close to degenerate that the barrier phase stalls (the ball-mapped grid of
    /// docs/benchmarks.md ends at mean scaled Jacobian 0.80 from it, 0.96 without).
    std::optional<bool> smoothing_start;
    /// Progress lines on stderr (phase, iteration, objective, inverted) at most once a second.
    bool progress = false;
};

/// What a run did. Times are wall-clock seconds.
struct OptimizeSummary {
    HexQualityMeasures before;
    HexQualityMeasures after;
    std::size_t free_vertices = 0;   ///< vertices free to move in space (in the whole mesh, not only the local region)
    std::size_t surface_vertices = 0;///< vertices sliding on the surface
    std::size_t curve_vertices = 0;  ///< vertices sliding along feature curves
    std::size_t fixed_vertices = 0;
    std::size_t optimized_cells = 0; ///< hexes whose terms were in the objective
    int untangle_rounds = 0;
    int iterations = 0;              ///< solver iterations over all phases
    double objective_before = 0.0;   ///< the shape objective of the input (mean over terms; NaN if tangled)
    double objective_after = 0.0;
    double untangle_seconds = 0.0;
    double shape_seconds = 0.0;
    double total_seconds = 0.0;
    /// Why the run stopped: "converged", "iteration limit", "time limit", "no progress" (a line
    /// search failed), "nothing to do", "kept input" (the result would have been worse than the
    /// input), "failed: non-finite positions" (a solve produced NaN; the best state is kept).
    std::string termination;
    /// Cells still inverted at the end (empty when untangled), in index order.
    std::vector<Cell> still_inverted;
    /// One paragraph for people, like Ceres' BriefReport.
    std::string brief_report() const;
};

/// Untangles: moves the vertices the constraints allow until no hex has a non-positive Jacobian,
/// or the schedule runs out. A mesh with no inverted hex is left as it is ("nothing to do").
/// Never makes the mesh worse: the result is the last state with the fewest inverted hexes seen
/// that is no worse than the input (see optimize()). The result never holds NaN.
/// Errors (ErrorCode::invalid): constraints built for another mesh (sizes differ), a mesh with no
/// cells, a non-finite coordinate. A mesh that cannot be fully untangled is not an error: see
/// summary.still_inverted. Throws std::invalid_argument (a precondition, before anything moves)
/// when options.targets is not empty and does not hold one matrix per cell slot, or holds a
/// singular or left-handed one.
Result<OptimizeSummary> untangle(HexMesh& mesh, const VertexConstraints& constraints, const OptimizeOptions& options = {});

/// Untangles when needed, then minimises the shape objective, then polishes (see
/// OptimizeOptions::polish_iterations). Phases in order: an optional Laplacian start (kept when it
/// beats the input), the untangling schedule (only if a term determinant is not positive), the
/// shape objective, the whole-mesh polish with the inverse scaled Jacobian to the power 1.5 (kept
/// if the minimum scaled Jacobian does not drop) and a spot polish of the worst 1 % of the hexes
/// with its square (kept if it lifts the minimum at a cost of at most 0.1 % of the mean), and the
/// vertex-by-vertex lift of the hexes below OptimizeOptions::lift_threshold.
/// The result is the last phase result that has the fewest inverted hexes seen and is no worse
/// than the input (fewer inverted hexes, or as many and a minimum scaled Jacobian at least the
/// input's); if no phase gives one, the best state seen. So it is never worse than the input and
/// never holds NaN. Cost: O(iterations x cells), memory O(vertices) with L-BFGS.
Result<OptimizeSummary> optimize(HexMesh& mesh, const VertexConstraints& constraints, const OptimizeOptions& options = {});

/// What lift_worst_hexes did.
struct LiftSummary {
    std::size_t moves = 0;     ///< accepted vertex moves
    std::size_t vertices = 0;  ///< distinct vertices moved
    double min_before = 0.0;   ///< minimum scaled Jacobian of the mesh before and after
    double min_after = 0.0;
    double seconds = 0.0;
};

/// The last phase of optimize() on its own (OptimizeOptions::lift_rounds): moves free vertices
/// one at a time, each to raise the minimum scaled Jacobian of its hexes, over the vertices of
/// the hexes below `threshold`, for up to `rounds` sweeps. Vertices on the surface or a curve,
/// fixed ones and free ones kept covering the surface stay where they are, so the boundary (and
/// every distance to the surface) is unchanged; the mesh's minimum never drops. For a pipeline
/// that optimises in several runs, once at the end. Throws std::invalid_argument when the
/// constraints were made for a mesh with another number of vertex slots.
LiftSummary lift_worst_hexes(HexMesh& mesh, const VertexConstraints& constraints, double threshold = 0.5, int rounds = 10);

}  // namespace hexsheet
