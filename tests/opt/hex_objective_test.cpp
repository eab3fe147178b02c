// HexObjective, the sum the solvers minimise: its gradient against finite differences across
// the blocks it is cut into, and the same numbers (and so the same optimised mesh) for every
// thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "hex_objective.h"
#include "opt/opt_cases.h"
#include "hexsheet/hex/mesh.h"
#include "hexsheet/opt/optimize.h"
#include "hexsheet/opt/vertex_constraints.h"

namespace hexsheet {
namespace {

using opt_detail::HexObjective;

// 17^3 = 4,913 hexes: two blocks of the evaluation, the second partly filled.
constexpr int grid_n = 17;
static_assert(grid_n * grid_n * grid_n > static_cast<int>(HexObjective::cells_per_block));

struct Evaluation {
    double value = 0.0;
    std::vector<double> gradient;
};

// Every other vertex slot is movable, so blocks hold constants as well as variables, and the
// vertices on the plane between the two blocks get terms from both.
Evaluation evaluate(const HexMesh& mesh, int threads) {
    std::vector<Vertex> movable;
    for (Vertex v : mesh.vertices())
        if (v.idx() % 2 == 0) movable.push_back(v);
    const HexObjective objective(mesh, std::vector<Cell>(mesh.cells().begin(), mesh.cells().end()), movable, {}, threads);
    const std::vector<double> x = objective.variables();
    Evaluation e;
    e.gradient.resize(objective.variable_count());
    e.value = objective.evaluate(x.data(), e.gradient.data(), {opt_detail::TermKind::mean_ratio, 1e-9, 0.0});
    return e;
}

TEST(HexObjective, TheSameNumbersForEveryThreadCount) {
    const HexMesh mesh = cases::perturbed_grid(grid_n, 0.3);
    const Evaluation one = evaluate(mesh, 1);
    ASSERT_TRUE(std::isfinite(one.value));
    for (int threads : {2, 3}) {
        const Evaluation other = evaluate(mesh, threads);
        // Bit for bit: a difference in the last place is amplified by the optimiser.
        EXPECT_EQ(std::memcmp(&other.value, &one.value, sizeof(double)), 0) << threads << " threads: " << other.value << " vs " << one.value;
        ASSERT_EQ(other.gradient.size(), one.gradient.size());
        EXPECT_EQ(std::memcmp(other.gradient.data(), one.gradient.data(), one.gradient.size() * sizeof(double)), 0) << threads << " threads";
    }
}

TEST(HexObjective, GradientMatchesFiniteDifferencesAcrossBlocks) {
    const HexMesh mesh = cases::perturbed_grid(grid_n, 0.2);
    ASSERT_EQ(cases::inverted_hex_count(mesh), 0u);  // no term near its singularity
    std::vector<Vertex> movable;
    for (Vertex v : mesh.vertices())
        if (v.idx() % 2 == 0) movable.push_back(v);
    const HexObjective objective(mesh, std::vector<Cell>(mesh.cells().begin(), mesh.cells().end()), movable, {}, 2);
    const opt_detail::TermSettings settings{opt_detail::TermKind::mean_ratio, 1e-9, 0.0};
    std::vector<double> x = objective.variables();
    std::vector<double> gradient(x.size());
    objective.evaluate(x.data(), gradient.data(), settings);
    // Variables at both ends, in the middle, and of the vertices shared by the last cell of the
    // first block and the first of the second (their terms come from both blocks).
    const std::size_t n = x.size();
    std::vector<std::size_t> checked = {0, 1, n / 3, n / 2, n - 1};
    const auto& last = mesh.cell_vertices(objective.cells()[HexObjective::cells_per_block - 1]);
    const auto& next = mesh.cell_vertices(objective.cells()[HexObjective::cells_per_block]);
    for (Vertex v : last)
        if (std::find(next.begin(), next.end(), v) != next.end() && objective.variable_of(v.idx()) >= 0)
            for (std::size_t d = 0; d < 3; ++d) checked.push_back(3 * static_cast<std::size_t>(objective.variable_of(v.idx())) + d);
    ASSERT_GT(checked.size(), 5u) << "the two blocks share no movable vertex";
    for (std::size_t i : checked) {
        const double h = 1e-6, saved = x[i];
        x[i] = saved + h;
        const double up = objective.evaluate(x.data(), nullptr, settings);
        x[i] = saved - h;
        const double down = objective.evaluate(x.data(), nullptr, settings);
        x[i] = saved;
        const double numeric = (up - down) / (2 * h);
        // The value is about 1 and the gradient about 1e-5 (a mean over 44,217 terms): the
        // round-off of the difference is near 1e-10.
        ASSERT_GT(std::abs(numeric), 1e-8) << "variable " << i;
        EXPECT_NEAR(gradient[i], numeric, 1e-3 * std::abs(numeric) + 1e-9) << "variable " << i;
    }
}

TEST(HexObjective, OptimiseGivesTheSameMeshForEveryThreadCount) {
    const HexMesh input = cases::perturbed_grid(grid_n, 0.45);
    ASSERT_GT(cases::inverted_hex_count(input), 0u);
    OptimizeOptions options;
    options.max_iterations = 40;
    std::vector<HexMesh> results;
    for (int threads : {1, 2}) {
        HexMesh mesh = input;
        options.threads = threads;
        auto constraints = make_constraints(mesh, {});  // the boundary fixed
        ASSERT_TRUE(constraints) << constraints.error().message;
        auto r = optimize(mesh, *constraints, options);
        ASSERT_TRUE(r) << r.error().message;
        results.push_back(std::move(mesh));
    }
    std::size_t differing = 0;
    for (Vertex v : input.vertices()) {
        const Vec3 a = results[0].position(v), b = results[1].position(v);
        if (std::memcmp(&a, &b, sizeof(Vec3)) != 0) ++differing;
    }
    EXPECT_EQ(differing, 0u) << "of " << input.vertex_count() << " vertices";
}

}  // namespace
}  // namespace hexsheet
