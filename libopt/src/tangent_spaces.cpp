#include "tangent_spaces.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cmath>

namespace hexsheet::opt_detail {
namespace {

Vec3 unit_or(const Vec3& v, const Vec3& fallback) {
    const double l = length(v);
    return l > 0.0 && std::isfinite(l) ? v / l : fallback;
}

int dimension_of(VertexRole role) {
    switch (role) {
    case VertexRole::surface: return 2;
    case VertexRole::curve: return 1;
    case VertexRole::fixed: return 0;
    case VertexRole::free: break;
    }
    return 3;
}

}  // namespace

// The basis is a function of the role and the surface normal / curve tangent only, so a point's
// basis is the same whether it comes from the cache or a fresh query.
TangentBasis basis_from_direction(VertexRole role, const Vec3& direction) {
    TangentBasis b;
    b.dimension = dimension_of(role);
    if (role == VertexRole::free || role == VertexRole::fixed) {
        b.axis[0] = {1, 0, 0};
        b.axis[1] = {0, 1, 0};
        b.axis[2] = {0, 0, 1};
        return b;
    }
    if (role == VertexRole::curve) {
        b.axis[0] = unit_or(direction, {1, 0, 0});
        return b;
    }
    const Vec3 n = unit_or(direction, {0, 0, 1});
    // The coordinate axis least aligned with n, made orthogonal to it.
    const Vec3 helper = std::abs(n.x) < std::abs(n.y) ? (std::abs(n.x) < std::abs(n.z) ? Vec3{1, 0, 0} : Vec3{0, 0, 1})
                                                      : (std::abs(n.y) < std::abs(n.z) ? Vec3{0, 1, 0} : Vec3{0, 0, 1});
    b.axis[0] = unit_or(helper - dot(helper, n) * n, {1, 0, 0});
    b.axis[1] = cross(n, b.axis[0]);
    return b;
}

TangentBasis tangent_basis(const VertexConstraints& constraints, Vertex v, const Vec3& x) {
    const VertexRole role = constraints.role(v);
    Vec3 direction;
    if (role == VertexRole::surface || role == VertexRole::curve) constraints.project(v, x, &direction);
    return basis_from_direction(role, direction);
}

VertexManifold::VertexManifold(const VertexConstraints& constraints, Vertex v, double scale)
    : constraints_(constraints), vertex_(v), dimension_(dimension_of(constraints.role(v))), scale_(scale) {}

bool VertexManifold::Plus(const double* x, const double* delta, double* out) const {
    const Vec3 p{x[0], x[1], x[2]};
    const TangentBasis b = tangent_basis(constraints_, vertex_, p * scale_);
    Vec3 q = p;
    for (int k = 0; k < b.dimension; ++k) q += delta[k] * b.axis[k];
    const Vec3 r = constraints_.project(vertex_, q * scale_) / scale_;
    out[0] = r.x;
    out[1] = r.y;
    out[2] = r.z;
    return std::isfinite(r.x) && std::isfinite(r.y) && std::isfinite(r.z);
}

bool VertexManifold::PlusJacobian(const double* x, double* jacobian) const {
    const TangentBasis b = tangent_basis(constraints_, vertex_, Vec3{x[0], x[1], x[2]} * scale_);
    for (int r = 0; r < 3; ++r)
        for (int k = 0; k < b.dimension; ++k) jacobian[r * b.dimension + k] = b.axis[k][r];
    return true;
}

bool VertexManifold::Minus(const double* y, const double* x, double* out) const {
    const TangentBasis b = tangent_basis(constraints_, vertex_, Vec3{x[0], x[1], x[2]} * scale_);
    const Vec3 d{y[0] - x[0], y[1] - x[1], y[2] - x[2]};
    for (int k = 0; k < b.dimension; ++k) out[k] = dot(d, b.axis[k]);
    return true;
}

bool VertexManifold::MinusJacobian(const double* x, double* jacobian) const {
    const TangentBasis b = tangent_basis(constraints_, vertex_, Vec3{x[0], x[1], x[2]} * scale_);
    for (int k = 0; k < b.dimension; ++k)
        for (int r = 0; r < 3; ++r) jacobian[k * 3 + r] = b.axis[k][r];
    return true;
}

MovableVerticesManifold::MovableVerticesManifold(const VertexConstraints& constraints, std::vector<Vertex> movable, double scale, int threads)
    : constraints_(constraints), movable_(std::move(movable)), scale_(scale), threads_(threads),
      arena_(std::make_unique<tbb::task_arena>(threads > 0 ? threads : tbb::this_task_arena::max_concurrency())) {
    tangent_offset_.reserve(movable_.size() + 1);
    for (Vertex v : movable_) {
        tangent_offset_.push_back(tangent_);
        tangent_ += dimension_of(constraints_.role(v));
    }
    tangent_offset_.push_back(tangent_);
    ambient_ = static_cast<int>(3 * movable_.size());
    cache_of_.resize(movable_.size());
    std::size_t constrained = 0;
    for (std::size_t i = 0; i < movable_.size(); ++i)
        cache_of_[i] = constraints_.role(movable_[i]) == VertexRole::free ? -1 : static_cast<std::int32_t>(ring * constrained++);
    seen_.resize(ring * constrained);
    next_.assign(constrained, 0);
}

void MovableVerticesManifold::remember(std::size_t i, const Vec3& p, const Vec3& direction) const {
    const std::size_t first = static_cast<std::size_t>(cache_of_[i]);
    std::uint8_t& next = next_[first / ring];
    seen_[first + next] = {p, direction};
    next = static_cast<std::uint8_t>((next + 1) % ring);
}

TangentBasis MovableVerticesManifold::basis(std::size_t i, const double* x) const {
    const VertexRole role = constraints_.role(movable_[i]);
    if (cache_of_[i] < 0) return basis_from_direction(role, {});
    const std::size_t first = static_cast<std::size_t>(cache_of_[i]);
    const Vec3 p{x[3 * i], x[3 * i + 1], x[3 * i + 2]};
    for (std::size_t k = 0; k < ring; ++k)
        if (seen_[first + k].at == p) return basis_from_direction(role, seen_[first + k].direction);
    Vec3 direction;
    if (role == VertexRole::surface || role == VertexRole::curve) constraints_.project(movable_[i], p * scale_, &direction);
    remember(i, p, direction);
    return basis_from_direction(role, direction);
}

bool MovableVerticesManifold::Plus(const double* x, const double* delta, double* out) const {
    std::atomic<bool> ok{true};
    arena_->execute([&] {
        tbb::parallel_for(std::size_t{0}, movable_.size(), [&](std::size_t i) {
            const Vertex v = movable_[i];
            const VertexRole role = constraints_.role(v);
            const double* d = delta + tangent_offset_[i];
            if (role == VertexRole::free) {
                for (int r = 0; r < 3; ++r) out[3 * i + static_cast<std::size_t>(r)] = x[3 * i + static_cast<std::size_t>(r)] + d[r];
                return;
            }
            const TangentBasis b = basis(i, x);
            Vec3 q{x[3 * i], x[3 * i + 1], x[3 * i + 2]};
            for (int k = 0; k < b.dimension; ++k) q += d[k] * b.axis[k];
            Vec3 direction;
            const Vec3 r = constraints_.project(v, q * scale_, &direction) / scale_;
            out[3 * i] = r.x;
            out[3 * i + 1] = r.y;
            out[3 * i + 2] = r.z;
            if (!std::isfinite(r.x + r.y + r.z)) ok.store(false, std::memory_order_relaxed);
            // The basis at the new point, from the projection just made (the next gradient
            // projection happens there). Safe: each i is written by one task.
            remember(i, r, direction);
        });
    });
    return ok.load();
}

bool MovableVerticesManifold::PlusJacobian(const double* x, double* jacobian) const {
    std::fill(jacobian, jacobian + static_cast<std::size_t>(ambient_) * static_cast<std::size_t>(tangent_), 0.0);
    for (std::size_t i = 0; i < movable_.size(); ++i) {
        const TangentBasis b = basis(i, x);
        for (int r = 0; r < 3; ++r)
            for (int k = 0; k < b.dimension; ++k)
                jacobian[(3 * i + static_cast<std::size_t>(r)) * static_cast<std::size_t>(tangent_) + static_cast<std::size_t>(tangent_offset_[i] + k)] = b.axis[k][r];
    }
    return true;
}

bool MovableVerticesManifold::RightMultiplyByPlusJacobian(const double* x, int num_rows, const double* ambient_matrix, double* tangent_matrix) const {
    for (int row = 0; row < num_rows; ++row) {
        const double* a = ambient_matrix + static_cast<std::size_t>(row) * static_cast<std::size_t>(ambient_);
        double* t = tangent_matrix + static_cast<std::size_t>(row) * static_cast<std::size_t>(tangent_);
        for (std::size_t i = 0; i < movable_.size(); ++i) {
            const Vec3 g{a[3 * i], a[3 * i + 1], a[3 * i + 2]};
            if (constraints_.role(movable_[i]) == VertexRole::free) {
                t[tangent_offset_[i]] = g.x;
                t[tangent_offset_[i] + 1] = g.y;
                t[tangent_offset_[i] + 2] = g.z;
                continue;
            }
            const TangentBasis b = basis(i, x);
            for (int k = 0; k < b.dimension; ++k) t[tangent_offset_[i] + k] = dot(g, b.axis[k]);
        }
    }
    return true;
}

bool MovableVerticesManifold::Minus(const double* y, const double* x, double* out) const {
    for (std::size_t i = 0; i < movable_.size(); ++i) {
        const Vec3 d{y[3 * i] - x[3 * i], y[3 * i + 1] - x[3 * i + 1], y[3 * i + 2] - x[3 * i + 2]};
        const TangentBasis b = basis(i, x);
        for (int k = 0; k < b.dimension; ++k) out[tangent_offset_[i] + k] = dot(d, b.axis[k]);
    }
    return true;
}

bool MovableVerticesManifold::MinusJacobian(const double* x, double* jacobian) const {
    std::fill(jacobian, jacobian + static_cast<std::size_t>(ambient_) * static_cast<std::size_t>(tangent_), 0.0);
    for (std::size_t i = 0; i < movable_.size(); ++i) {
        const TangentBasis b = basis(i, x);
        for (int k = 0; k < b.dimension; ++k)
            for (int r = 0; r < 3; ++r)
                jacobian[static_cast<std::size_t>(tangent_offset_[i] + k) * static_cast<std::size_t>(ambient_) + 3 * i + static_cast<std::size_t>(r)] = b.axis[k][r];
    }
    return true;
}

}  // namespace hexsheet::opt_detail
