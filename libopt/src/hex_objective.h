// The objective the solvers minimise: the mean over a set of hexes of their 9 Jacobian terms,
// as a function of the positions of the movable vertices. Threaded (TBB) over fixed blocks of
// cells, so the result does not depend on the thread count; allocation-free per evaluation after
// the first evaluation with a gradient.
#pragma once

#include <tbb/task_arena.h>

#include <array>
#include <limits>
#include <memory>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "hex_terms.h"
#include "surface_coverage.h"
#include "hexsheet/hex/mesh.h"
#include "hexsheet/opt/vertex_constraints.h"

namespace hexsheet::opt_detail {

struct TermSettings {
    TermKind kind = TermKind::mean_ratio;
    double eps = 1e-9;   ///< determinant regularisation, in units of length_scale^3 (own_size_mean_ratio: of the corner's own size cubed)
    double beta = 0.0;   ///< Knupp's threshold, in the same units
    double power = 1.0;  ///< each shape term is raised to this power (> 1 weighs bad corners more)
    /// With inverse_scaled_jacobian: plus this times the mean-ratio term. The scaled Jacobian
    /// ignores edge lengths, so alone it lets an edge shrink to nothing; the mean ratio does not.
    double mean_ratio_guard = 0.0;
};

/// What one evaluation saw besides the value.
struct EvaluationStats {
    double min_det = 0.0;           ///< smallest normalised term determinant
    std::size_t nonpositive = 0;    ///< terms with det <= 0
};

/// With own_size, the smallest size a hex is judged in, over the length scale.
inline constexpr double own_size_floor = 0.01;

class HexObjective {
public:
    /// Cells per block of the evaluation: the unit of parallel work and of the fixed summation
    /// order.
    static constexpr std::size_t cells_per_block = 4096;

    /// `cells`: the hexes whose terms are summed. `movable`: the vertices that are variables, in
    /// variable order (3 coordinates each). Vertices of `cells` not in `movable` are constants at
    /// their current mesh positions. `targets` as in OptimizeOptions (empty or one per cell slot).
    /// `own_size`: each hex is judged in its own size (OptimizeOptions::own_size). `threads`
    /// sets how many threads evaluate; the results do not depend on it.
    HexObjective(const HexMesh& mesh, std::vector<Cell> cells, std::vector<Vertex> movable,
                 const std::vector<std::array<double, 9>>& targets, int threads, bool own_size = false);

    std::size_t variable_count() const { return 3 * movable_.size(); }
    const std::vector<Vertex>& movable() const { return movable_; }
    const std::vector<Cell>& cells() const { return cells_; }
    double length_scale() const { return length_scale_; }
    std::size_t term_count() const { return cells_.size() * terms_per_hex; }

    /// The current positions of the movable vertices, as variables: coordinates divided by the
    /// length scale, so the solvers see the same numbers whatever the mesh's units.
    std::vector<double> variables() const;
    /// The movable vertices' positions in `mesh` (which has the same slots), as variables.
    std::vector<double> variables_of(const HexMesh& mesh) const;
    /// Writes variables back into a mesh (the one this was built from).
    void write_back(const std::vector<double>& x, HexMesh& mesh) const;

    /// Mean term value at x; gradient (size variable_count()) when not null. Non-finite values
    /// propagate (the solvers treat them as failed evaluations).
    double evaluate(const double* x, double* gradient, const TermSettings& settings, EvaluationStats* stats = nullptr) const;

    /// Springs that hold vertices near anchors: `anchors[i]` (world coordinates; NaN: none) for
    /// movable vertex i, each adding weight (|x - a| / length_scale - free_radius)^2 to the
    /// objective as if it were one more term once the vertex is farther than free_radius length
    /// scales from its anchor (nothing within). Sliding surface vertices use them so whole regions
    /// cannot drift along the surface. Empty or weight 0: none.
    void set_anchors(const std::vector<Vec3>& anchors, double weight, double free_radius = 0.0);
    /// Coverage ties (see VertexConstraints::cover_surface): each adds
    /// weight * area / length_scale^2 * (|n . (p - s)| / length_scale - tolerance)^2 once the tied
    /// point p is farther than `tolerance` length scales from the sample's tangent plane, plus
    /// weight * area / length_scale^2 * (|p - s| / length_scale - reach)^2 once p is farther than
    /// `reach` from the sample itself, for the ties marked `outside` (reach <= 0: +infinity). Ties
    /// without a movable vertex are dropped.
    void set_plane_ties(std::vector<PlaneTie> ties, double weight, double tolerance,
                        double reach = std::numeric_limits<double>::infinity());
    std::size_t plane_tie_count() const { return ties_.size(); }

    /// The 8 vertex slots of one cell of the objective: used by the trust-region solver to build
    /// residual blocks.
    std::array<std::int32_t, 8> cell_slots(std::size_t cell_index) const {
        std::array<std::int32_t, 8> s{};
        const auto& cv = mesh_.cell_vertices(cells_[cell_index]);
        for (std::size_t k = 0; k < 8; ++k) s[k] = cv[k].idx();
        return s;
    }
    /// Positions of all vertex slots (constants and the values last written by set_positions).
    const std::vector<Vec3>& positions() const { return positions_; }
    const double* target_inverse(std::size_t cell_index) const;
    /// slot -> variable index or -1
    std::int32_t variable_of(std::int32_t slot) const { return variable_of_[static_cast<std::size_t>(slot)]; }

private:
    struct alignas(64) Accumulator {
        std::vector<double> gradient;
        double sum = 0.0;
        double min_det = std::numeric_limits<double>::infinity();
        std::size_t nonpositive = 0;
    };
    std::vector<Cell> cells_;
    std::vector<Vertex> movable_;
    const HexMesh& mesh_;  // connectivity is read from it (it must outlive this and not change)
    std::vector<std::int32_t> variable_of_;
    mutable std::vector<Vec3> positions_;
    std::vector<std::array<double, 9>> target_inverse_;  // per cell index; empty when no targets and not own_size
    double length_scale_ = 1.0;
    int threads_ = 0;
    std::vector<std::pair<std::size_t, Vec3>> anchors_;  // (movable index, anchor in variable units)
    double anchor_weight_ = 0.0;
    double anchor_free_radius_ = 0.0;  // in length scales
    std::vector<PlaneTie> ties_;         // points in variable units, area as the tie's weight
    double tie_tolerance_ = 0.0;         // in length scales
    double tie_reach_ = std::numeric_limits<double>::infinity();  // in length scales
    // A task arena of the requested size, built once. The cells are cut into blocks of
    // cells_per_block, whatever the thread count, so the sums (and the mesh an optimiser makes)
    // are the same for every thread count, with the same build. Fewer cells than that make one
    // block, evaluated on one thread; n blocks use at most n threads. Each block sums its
    // gradient over the variables its cells touch (block_variables_, in first-touch order),
    // which corner_local_ indexes per cell corner (-1: a constant vertex); the buffer is
    // allocated by the first evaluation with a gradient.
    std::unique_ptr<tbb::task_arena> arena_;
    mutable std::vector<Accumulator> chunks_;  // one per block of cells (see evaluate)
    std::vector<std::vector<std::int32_t>> block_variables_;
    std::vector<std::int32_t> corner_local_;  // 8 per cell
};

}  // namespace hexsheet::opt_detail
