// Ceres manifolds for constrained vertices: a free vertex moves in R^3, a surface vertex in the
// tangent plane of its surface, a curve vertex along its curve's tangent; after a step the point
// is projected back (VertexConstraints::project). Plus(x, 0) = x for points on their surface,
// and the Plus Jacobian at 0 is the tangent basis, which is what Ceres needs.
#pragma once

#include <ceres/manifold.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <cstdint>
#include <memory>

#include <vector>

#include "hexsheet/opt/vertex_constraints.h"

namespace hexsheet::opt_detail {

struct TangentBasis {
    int dimension = 3;  ///< 3 free, 2 surface, 1 curve
    Vec3 axis[3];
};

/// The basis at x (which should already satisfy the constraint) of vertex v's tangent space.
TangentBasis tangent_basis(const VertexConstraints& constraints, Vertex v, const Vec3& x);

/// One vertex (ambient 3) for ceres::Problem: used by the trust-region solver.
class VertexManifold final : public ceres::Manifold {
public:
    /// Coordinates are in units of `scale` (the solvers' variables); projection happens in the
    /// mesh's units.
    VertexManifold(const VertexConstraints& constraints, Vertex v, double scale);
    int AmbientSize() const override { return 3; }
    int TangentSize() const override { return dimension_; }
    bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
    bool PlusJacobian(const double* x, double* jacobian) const override;
    bool Minus(const double* y, const double* x, double* y_minus_x) const override;
    bool MinusJacobian(const double* x, double* jacobian) const override;

private:
    const VertexConstraints& constraints_;
    Vertex vertex_;
    int dimension_;
    double scale_;
};

/// All movable vertices at once (ambient 3 per vertex) for ceres::GradientProblem: used by the
/// L-BFGS solver. Caches each vertex's basis at the last point it saw, so the gradient
/// projection after a step does not query the surface again.
class MovableVerticesManifold final : public ceres::Manifold {
public:
    MovableVerticesManifold(const VertexConstraints& constraints, std::vector<Vertex> movable, double scale, int threads);
    int AmbientSize() const override { return ambient_; }
    int TangentSize() const override { return tangent_; }
    bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
    bool PlusJacobian(const double* x, double* jacobian) const override;
    bool RightMultiplyByPlusJacobian(const double* x, int num_rows, const double* ambient_matrix, double* tangent_matrix) const override;
    bool Minus(const double* y, const double* x, double* y_minus_x) const override;
    bool MinusJacobian(const double* x, double* jacobian) const override;
    /// True when every vertex is free (then Ceres' Euclidean path would do; kept for clarity).
    bool euclidean() const { return ambient_ == tangent_; }

private:
    TangentBasis basis(std::size_t i, const double* x) const;
    /// Remembers that vertex i (constrained) lies at p, where the surface normal or curve tangent
    /// is `direction`.
    void remember(std::size_t i, const Vec3& p, const Vec3& direction) const;
    const VertexConstraints& constraints_;
    std::vector<Vertex> movable_;
    std::vector<int> tangent_offset_;
    int ambient_ = 0;
    int tangent_ = 0;
    double scale_ = 1.0;
    int threads_ = 0;
    std::unique_ptr<tbb::task_arena> arena_;
    // The last `ring` points each constrained vertex was projected at, with their normal or
    // tangent (a free vertex's basis is the identity): the line search's base point and its trial
    // points, one of which Ceres accepts and asks the basis at next. cache_of_[i]: movable i's
    // first entry, or -1 when free.
    static constexpr std::size_t ring = 4;
    struct Seen {
        Vec3 at{std::nan(""), 0.0, 0.0};
        Vec3 direction;
    };
    std::vector<std::int32_t> cache_of_;
    mutable std::vector<Seen> seen_;
    mutable std::vector<std::uint8_t> next_;
};

}  // namespace hexsheet::opt_detail
