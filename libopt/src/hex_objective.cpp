#include "hex_objective.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hexsheet::opt_detail {
namespace {

bool invert3(const std::array<double, 9>& w, std::array<double, 9>& out) {
    const double det = w[0] * (w[4] * w[8] - w[5] * w[7]) - w[1] * (w[3] * w[8] - w[5] * w[6]) + w[2] * (w[3] * w[7] - w[4] * w[6]);
    // Singular or left-handed targets are refused: a mirrored W would make every valid corner
    // look inverted.
    if (!(det > 0.0) || !std::isfinite(det)) return false;
    const double s = 1.0 / det;
    out = {(w[4] * w[8] - w[5] * w[7]) * s, (w[2] * w[7] - w[1] * w[8]) * s, (w[1] * w[5] - w[2] * w[4]) * s,
           (w[5] * w[6] - w[3] * w[8]) * s, (w[0] * w[8] - w[2] * w[6]) * s, (w[2] * w[3] - w[0] * w[5]) * s,
           (w[3] * w[7] - w[4] * w[6]) * s, (w[1] * w[6] - w[0] * w[7]) * s, (w[0] * w[4] - w[1] * w[3]) * s};
    return true;
}

}  // namespace

HexObjective::HexObjective(const HexMesh& mesh, std::vector<Cell> cells, std::vector<Vertex> movable,
                           const std::vector<std::array<double, 9>>& targets, int threads, bool own_size)
    : cells_(std::move(cells)), movable_(std::move(movable)), mesh_(mesh), threads_(threads) {
    arena_ = std::make_unique<tbb::task_arena>(threads_ > 0 ? threads_ : tbb::this_task_arena::max_concurrency());
    positions_.resize(mesh.vertex_slots());
    for (Vertex v : mesh.vertices()) positions_[static_cast<std::size_t>(v.idx())] = mesh.position(v);
    variable_of_.assign(mesh.vertex_slots(), -1);
    for (std::size_t i = 0; i < movable_.size(); ++i) variable_of_[static_cast<std::size_t>(movable_[i].idx())] = static_cast<std::int32_t>(i);
    // The blocks, and each one's variables in the order its cells first touch them.
    const std::size_t blocks = std::max<std::size_t>(1, (cells_.size() + cells_per_block - 1) / cells_per_block);
    chunks_.resize(blocks);
    block_variables_.resize(blocks);
    corner_local_.assign(8 * cells_.size(), -1);
    std::vector<std::int32_t> local_of(movable_.size(), -1);
    for (std::size_t b = 0; b < blocks; ++b) {
        std::vector<std::int32_t>& vars = block_variables_[b];
        const std::size_t first = b * cells_per_block, last = std::min(cells_.size(), first + cells_per_block);
        for (std::size_t ci = first; ci < last; ++ci) {
            const auto& cv = mesh.cell_vertices(cells_[ci]);
            for (std::size_t k = 0; k < 8; ++k) {
                const std::int32_t var = variable_of_[static_cast<std::size_t>(cv[k].idx())];
                if (var < 0) continue;
                std::int32_t& local = local_of[static_cast<std::size_t>(var)];
                if (local < 0) {
                    local = static_cast<std::int32_t>(vars.size());
                    vars.push_back(var);
                }
                corner_local_[8 * ci + k] = local;
            }
        }
        for (std::int32_t var : vars) local_of[static_cast<std::size_t>(var)] = -1;
    }
    double edge_sum = 0.0;
    std::size_t edge_count = 0;
    for (Cell c : cells_) {
        const auto& cv = mesh.cell_vertices(c);
        for (const auto& e : hex_tables::edge_vertices) {
            edge_sum += length(mesh.position(cv[static_cast<std::size_t>(e[0])]) - mesh.position(cv[static_cast<std::size_t>(e[1])]));
            ++edge_count;
        }
    }
    // Determinants are compared in units of the mean edge length cubed: scale invariance.
    if (edge_count > 0 && edge_sum > 0.0 && std::isfinite(edge_sum)) length_scale_ = edge_sum / static_cast<double>(edge_count);
    if (!targets.empty()) {
        if (targets.size() != mesh.cell_slots())
            throw std::invalid_argument("optimize: targets must hold one matrix per cell slot (" + std::to_string(mesh.cell_slots()) + "), got " + std::to_string(targets.size()));
        target_inverse_.resize(cells_.size());
        for (std::size_t i = 0; i < cells_.size(); ++i)
            if (!invert3(targets[static_cast<std::size_t>(cells_[i].idx())], target_inverse_[i]))
                throw std::invalid_argument("optimize: the target matrix of cell " + std::to_string(cells_[i].idx()) +
                                            " is singular or left-handed (its determinant must be positive)");
    }
    if (own_size && !cells_.empty()) {
        // Each hex in its own size: its target (the unit cube if none) scaled by its mean edge
        // length over the length scale, so determinants, and the regularisation eps they are
        // compared with, are in units of the hex's own size cubed.
        if (target_inverse_.empty()) target_inverse_.assign(cells_.size(), {1, 0, 0, 0, 1, 0, 0, 0, 1});
        for (std::size_t i = 0; i < cells_.size(); ++i) {
            const auto& cv = mesh.cell_vertices(cells_[i]);
            double sum = 0.0;
            for (const auto& e : hex_tables::edge_vertices)
                sum += length(mesh.position(cv[static_cast<std::size_t>(e[0])]) - mesh.position(cv[static_cast<std::size_t>(e[1])]));
            // Not below a hundredth of the mean: a hex crushed by an earlier run would be judged in
            // its crushed size, its terms stiff by the inverse of it, and the line search stalls (a
            // hex at 5e-8 of the mean stopped every untangling round with a zero step). A tenth
            // clips hexes that are small by design (hand, refined at 30k, then kept 97 inverted);
            // the sizes as placed, taken once for all runs, did worse still (docs/benchmarks.md).
            const double size = std::max(sum / 12.0 / length_scale_, own_size_floor);
            if (!std::isfinite(size)) continue;  // keeps the global unit
            for (double& w : target_inverse_[i]) w /= size;
        }
    }
}

std::vector<double> HexObjective::variables() const {
    std::vector<double> x(variable_count());
    for (std::size_t i = 0; i < movable_.size(); ++i) {
        const Vec3 p = positions_[static_cast<std::size_t>(movable_[i].idx())] / length_scale_;
        x[3 * i] = p.x;
        x[3 * i + 1] = p.y;
        x[3 * i + 2] = p.z;
    }
    return x;
}

std::vector<double> HexObjective::variables_of(const HexMesh& mesh) const {
    std::vector<double> x(variable_count());
    for (std::size_t i = 0; i < movable_.size(); ++i) {
        const Vec3 p = mesh.position(movable_[i]) / length_scale_;
        x[3 * i] = p.x;
        x[3 * i + 1] = p.y;
        x[3 * i + 2] = p.z;
    }
    return x;
}

void HexObjective::write_back(const std::vector<double>& x, HexMesh& mesh) const {
    for (std::size_t i = 0; i < movable_.size(); ++i) {
        const Vec3 p = Vec3{x[3 * i], x[3 * i + 1], x[3 * i + 2]} * length_scale_;
        mesh.set_position(movable_[i], p);
        positions_[static_cast<std::size_t>(movable_[i].idx())] = p;
    }
}

const double* HexObjective::target_inverse(std::size_t cell_index) const {
    return target_inverse_.empty() ? nullptr : target_inverse_[cell_index].data();
}

void HexObjective::set_anchors(const std::vector<Vec3>& anchors, double weight, double free_radius) {
    anchors_.clear();
    anchor_weight_ = weight;
    anchor_free_radius_ = std::max(free_radius, 0.0);
    if (weight <= 0.0) return;
    for (std::size_t i = 0; i < anchors.size() && i < movable_.size(); ++i)
        if (std::isfinite(anchors[i].x)) anchors_.emplace_back(i, anchors[i] / length_scale_);
}

void HexObjective::set_plane_ties(std::vector<PlaneTie> ties, double weight, double tolerance, double reach) {
    ties_.clear();
    tie_tolerance_ = std::max(tolerance, 0.0);
    tie_reach_ = reach > 0.0 ? reach : std::numeric_limits<double>::infinity();
    if (!(weight > 0.0)) return;
    const double area_unit = length_scale_ * length_scale_;
    for (PlaneTie& t : ties) {
        bool movable = false;
        for (std::int32_t s : t.slots) movable = movable || variable_of_[static_cast<std::size_t>(s)] >= 0;
        if (!movable) continue;
        t.point = t.point / length_scale_;
        t.area = weight * t.area / area_unit;
        ties_.push_back(t);
    }
}

double HexObjective::evaluate(const double* x, double* gradient, const TermSettings& settings, EvaluationStats* stats) const {
    for (std::size_t i = 0; i < movable_.size(); ++i)
        positions_[static_cast<std::size_t>(movable_[i].idx())] = Vec3{x[3 * i], x[3 * i + 1], x[3 * i + 2]} * length_scale_;
    const std::size_t n = variable_count();
    const double inv_scale = 1.0 / length_scale_;
    // Fixed, contiguous blocks of cells_per_block cells, each summed into its own accumulator
    // and the accumulators added in block order: the result is the same on every run and for
    // every thread count, whichever thread runs which block.
    const std::size_t blocks = chunks_.size();
    auto body = [&](std::size_t block) {
        Accumulator& acc = chunks_[block];
        if (gradient) acc.gradient.assign(3 * block_variables_[block].size(), 0.0);
        double* block_gradient = acc.gradient.data();
        const std::size_t first = block * cells_per_block;
        const std::size_t last = std::min(cells_.size(), first + cells_per_block);
        // Locals in the loop, written to the accumulator once at the end.
        double sum = 0.0;
        double min_det = std::numeric_limits<double>::infinity();
        std::size_t nonpositive = 0;
        for (std::size_t ci = first; ci != last; ++ci) {
            const auto& cv = mesh_.cell_vertices(cells_[ci]);
            std::array<Vec3, 8> p;
            for (std::size_t k = 0; k < 8; ++k) p[k] = positions_[static_cast<std::size_t>(cv[k].idx())] * inv_scale;
            const double* w_inv = target_inverse(ci);
            std::array<Vec3, 8> g{};
            for (int t = 0; t < terms_per_hex; ++t) {
                double a[3][3];
                term_columns(p, t, a);
                double b[3][3];
                double m[9];
                if (w_inv) {
                    term_target_inverse(t, w_inv, m);
                    apply_target(a, m, b);
                }
                else std::copy(&a[0][0], &a[0][0] + 9, &b[0][0]);
                TermGradient tg = term_gradient(settings.kind, b, settings.eps, settings.beta);
                if (settings.power != 1.0 && settings.kind != TermKind::knupp) {
                    // f^p and p f^(p-1), without pow() for the powers the driver uses.
                    const double f = tg.value;
                    double fp, scale;
                    if (settings.power == 2.0) {
                        fp = f * f;
                        scale = 2.0 * f;
                    } else if (settings.power == 1.5) {
                        const double root = std::sqrt(f);
                        fp = f * root;
                        scale = 1.5 * root;
                    } else {
                        fp = std::pow(f, settings.power);
                        scale = f > 0.0 ? settings.power * fp / f : 0.0;
                    }
                    tg.value = fp;
                    for (auto& row : tg.grad)
                        for (double& v : row) v *= scale;
                }
                if (settings.mean_ratio_guard > 0.0 && settings.kind == TermKind::inverse_scaled_jacobian) {
                    const TermGradient guard = term_gradient(TermKind::mean_ratio, b, settings.eps, 0.0);
                    tg.value += settings.mean_ratio_guard * guard.value;
                    for (int j = 0; j < 3; ++j)
                        for (int r = 0; r < 3; ++r) tg.grad[j][r] += settings.mean_ratio_guard * guard.grad[j][r];
                }
                sum += tg.value;
                min_det = std::min(min_det, tg.det);
                if (tg.det <= 0.0) ++nonpositive;
                if (gradient) {
                    double ga[3][3];
                    if (w_inv) pull_back_target(tg.grad, m, ga);
                    else std::copy(&tg.grad[0][0], &tg.grad[0][0] + 9, &ga[0][0]);
                    // Variables are in units of the length scale, like p: no chain factor.
                    scatter_term_gradient(t, ga, 1.0, g);
                }
            }
            if (gradient) {
                for (std::size_t k = 0; k < 8; ++k) {
                    const std::int32_t local = corner_local_[8 * ci + k];
                    if (local < 0) continue;
                    double* out = block_gradient + 3 * static_cast<std::size_t>(local);
                    out[0] += g[k].x;
                    out[1] += g[k].y;
                    out[2] += g[k].z;
                }
            }
        }
        acc.sum = sum;
        acc.min_det = min_det;
        acc.nonpositive = nonpositive;
    };
    arena_->execute([&] { tbb::parallel_for(std::size_t{0}, blocks, body); });

    double sum = 0.0;
    EvaluationStats s;
    s.min_det = std::numeric_limits<double>::infinity();
    if (gradient) std::fill(gradient, gradient + n, 0.0);
    for (std::size_t b = 0; b < blocks; ++b) {
        const Accumulator& a = chunks_[b];
        sum += a.sum;
        s.min_det = std::min(s.min_det, a.min_det);
        s.nonpositive += a.nonpositive;
        if (!gradient) continue;
        const std::vector<std::int32_t>& vars = block_variables_[b];
        for (std::size_t j = 0; j < vars.size(); ++j) {
            double* out = gradient + 3 * static_cast<std::size_t>(vars[j]);
            out[0] += a.gradient[3 * j];
            out[1] += a.gradient[3 * j + 1];
            out[2] += a.gradient[3 * j + 2];
        }
    }
    // The springs: weight (|x - a| - r)^2 each beyond the free radius r, nothing within it
    // (variables are in units of the length scale). The gradient is continuous at |x - a| = r.
    for (const auto& [i, a] : anchors_) {
        const Vec3 d = Vec3{x[3 * i], x[3 * i + 1], x[3 * i + 2]} - a;
        const double distance = length(d);
        const double excess = distance - anchor_free_radius_;
        if (!(excess > 0.0)) continue;
        sum += anchor_weight_ * excess * excess;
        if (gradient) {
            const double g = 2.0 * anchor_weight_ * excess / distance;
            gradient[3 * i] += g * d.x;
            gradient[3 * i + 1] += g * d.y;
            gradient[3 * i + 2] += g * d.z;
        }
    }
    // The coverage ties: weight (|n . (p - s)| - tolerance)^2 beyond the tolerance, p the tied point
    // of a quad's triangle (its vertices variables or constants), plus weight (|p - s| - reach)^2
    // beyond the reach.
    for (const PlaneTie& t : ties_) {
        Vec3 p{};
        for (std::size_t k = 0; k < 3; ++k) p = p + positions_[static_cast<std::size_t>(t.slots[k])] * (t.weights[k] * inv_scale);
        const Vec3 d = p - t.point;
        const double distance = dot(t.normal, d);
        const double excess = std::abs(distance) - tie_tolerance_;
        const double far = length(d), beyond = t.outside ? far - tie_reach_ : 0.0;
        Vec3 g{};  // the term's gradient with respect to p
        if (excess > 0.0) {
            sum += t.area * excess * excess;
            g = t.normal * (2.0 * t.area * excess * (distance > 0.0 ? 1.0 : -1.0));
        }
        if (beyond > 0.0) {
            sum += t.area * beyond * beyond;
            g = g + d * (2.0 * t.area * beyond / far);
        }
        if (!gradient || !(excess > 0.0 || beyond > 0.0)) continue;
        for (std::size_t k = 0; k < 3; ++k) {
            const std::int32_t var = variable_of_[static_cast<std::size_t>(t.slots[k])];
            if (var < 0) continue;
            gradient[3 * var] += t.weights[k] * g.x;
            gradient[3 * var + 1] += t.weights[k] * g.y;
            gradient[3 * var + 2] += t.weights[k] * g.z;
        }
    }
    const double norm = term_count() > 0 ? 1.0 / static_cast<double>(term_count()) : 0.0;
    if (gradient)
        for (std::size_t i = 0; i < n; ++i) gradient[i] *= norm;
    if (stats) *stats = s;
    return sum * norm;
}

}  // namespace hexsheet::opt_detail
