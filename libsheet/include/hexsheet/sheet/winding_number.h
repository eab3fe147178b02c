// Generalised winding number of a triangle surface (Jacobson, Kavan & Sorkine-Hornung 2013),
// evaluated fast with a tree of far-field expansions (after Barill, Dickson, Schmidt, Levin &
// Jacobson 2018, "Fast winding numbers for soups and clouds").
//
// The winding number of a point p is the signed solid angle the surface subtends at p, divided by
// 4 pi: 1 inside a closed surface whose triangles are oriented outwards (counter-clockwise seen
// from outside), 0 outside, 1/2 on it, -1 inside an inside-out surface, k inside k nested copies.
// Unlike a ray-parity or signed-distance test it degrades gracefully on defective input: near a
// hole it varies smoothly between 0 and 1, duplicated triangles count twice, a triangle and its
// reversed copy cancel, and no connectivity is needed at all (a soup works), so thresholding it at
// 1/2 classifies the cell centres of a background grid robustly.
//
// The triangles are put in a bounding-volume tree (median splits along the longest axis). Each
// node stores the Taylor expansion, about the centre of its box, of the solid angle its triangles
// subtend, up to second derivatives of the kernel (x - p) / (4 pi |x - p|^3). A query walks the
// tree and uses a node's expansion instead of its triangles when the point is further from the
// centre than `accuracy` times the radius of the ball around the centre holding the node's
// triangles; leaves it cannot skip it sums exactly (Van Oosterom & Strackee's atan2 formula). The
// error of an expansion is about accuracy^-(order + 1) times the solid angle of its node, and the
// nodes next to a query are summed exactly, so points near the surface are evaluated about as
// accurately as far ones.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "hexsheet/hex/vec3.h"

namespace hexsheet {

struct WindingNumberOptions {
    /// Barill's beta: a node's expansion stands for its triangles when |p - centre| > accuracy *
    /// radius. Larger is slower and more accurate. Largest |at() - exact()| measured over points
    /// in and around a sphere, a torus, a cube and a sphere with a hole (order 2): 0.3 at 1 (too
    /// coarse to classify points near the surface), 8.5e-3 at 2 (median 7e-4), 1.3e-3 at 3
    /// (median 1e-4); the error is largest deep inside, where every node around is just far
    /// enough. Must be >= 1; +infinity never uses an expansion (at() then equals exact() up to
    /// rounding).
    double accuracy = 2.0;
    /// Most triangles in a leaf of the tree (>= 1).
    int leaf_size = 8;
    /// Terms of the far-field expansion: 0 = the dipole term only, 1 adds the first derivative of
    /// the kernel, 2 the second. Lower orders cost the same per node and are much less accurate;
    /// they are there for comparison.
    int order = 2;
};

/// A triangle surface (or soup) prepared for winding-number queries. Immutable after
/// construction; every query is const and safe to run from several threads at once.
class WindingNumber {
public:
    /// Copies the triangles' coordinates and builds the tree, in parallel (TBB) above a few
    /// thousand triangles. Cost O(T log T) time (T = triangles; about 100 ms of CPU for 80k) and
    /// about 130 bytes per triangle (72 for its corners, a 128-byte node per 2-8 triangles), twice
    /// that while building; the points are not referenced afterwards. The tree does not depend on
    /// the number of threads.
    /// Degenerate triangles (a repeated index, or a cross product of edges that is exactly zero)
    /// contribute 0 and are dropped; unused points are never read.
    /// @param points     vertex coordinates
    /// @param triangles  indices into `points`, three per triangle; the orientation decides the
    ///                   sign (counter-clockwise seen from outside gives +1 inside)
    /// @param options    see WindingNumberOptions
    /// @throws std::invalid_argument  a triangle index outside [0, points.size()), a non-finite
    ///                   coordinate of a point some triangle uses, accuracy < 1 (or NaN),
    ///                   leaf_size < 1, order outside [0, 2], or a tree of more than 2^31 - 1
    ///                   nodes. Messages name the offending triangle.
    WindingNumber(std::span<const Vec3> points, std::span<const std::array<std::int32_t, 3>> triangles,
                  const WindingNumberOptions& options = {});

    /// A moved-from WindingNumber may only be assigned to or destroyed.
    WindingNumber(WindingNumber&&) noexcept;
    WindingNumber& operator=(WindingNumber&&) noexcept;
    WindingNumber(const WindingNumber&) = delete;
    WindingNumber& operator=(const WindingNumber&) = delete;
    ~WindingNumber();

    /// Generalised winding number at p: 1 inside a closed, outward-oriented surface, 0 outside,
    /// 0.5 on it, a smooth in-between near holes. Error against exact(): see
    /// WindingNumberOptions::accuracy. Cost O(log T) for points away from the surface, more near
    /// it: on one core, for a sphere of 80k triangles at accuracy 2, about 1 microsecond for
    /// points spread over its box and 4.5 within 1% of its diameter of it. No allocation. A NaN
    /// coordinate gives NaN.
    double at(const Vec3& p) const;

    /// Many points, in parallel (TBB). Each value is bit-identical to at(ps[i]).
    /// @param threads  most worker threads (at most the number of cores); <= 0: all cores.
    std::vector<double> at(std::span<const Vec3> ps, int threads = 0) const;

    /// As above, into `out`. @throws std::invalid_argument if out.size() != ps.size().
    void at(std::span<const Vec3> ps, std::span<double> out, int threads = 0) const;

    /// The exact sum of the signed solid angles of all triangles at p, over 4 pi. Cost O(T), about
    /// 20 ns per triangle: for tests, references and small inputs.
    double exact(const Vec3& p) const;

    /// Triangles kept (the non-degenerate ones).
    std::size_t triangle_count() const;
    /// Nodes of the tree (0 when no triangle is kept).
    std::size_t node_count() const;
    const WindingNumberOptions& options() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// Signed solid angle that triangle (a, b, c) subtends at p, in [-2 pi, 2 pi]: positive when p
/// sees the triangle clockwise, i.e. p is behind it with respect to its counter-clockwise normal
/// (Van Oosterom & Strackee 1983, atan2 form). 0 for a p in the plane of the triangle, including
/// on it (the mean of the two sides' limits), and, up to rounding, for a degenerate triangle.
/// Cost: three square roots and an atan2.
double triangle_solid_angle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p);

}  // namespace hexsheet
