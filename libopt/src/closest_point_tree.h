// A bounding-box hierarchy over triangles and segments for closest-point queries: what
// TriangleSurface answers its queries with.
//
// Our own rather than CGAL's AABB tree (used before, until 2026-12-25): the queries are the
// pipeline's largest cost (the projection of every sliding vertex at every trial step of the
// optimiser, the coverage ties, the thin-part probes, the Hausdorff distance), and CGAL's generic
// projection onto a triangle and its traversal made up more than half of a whole run's samples.
// This tree is specialised to the one query: primitives stored by value in leaf order, the
// children visited nearest box first, and the closest point of a triangle found by its Voronoi
// regions (Ericson, Real-Time Collision Detection, 5.1.5). bench/closest_point_bench.cpp measures
// it against CGAL's tree in the same run (docs/benchmarks.md).
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "hexsheet/hex/vec3.h"

namespace hexsheet::opt_detail {

/// The closest point of p on triangle (a, b, c); a non-degenerate triangle is assumed (a
/// degenerate one is searched as a segment, see ClosestPointTree::Primitive).
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);
/// The closest point of p on segment (a, b) (a itself when a == b).
Vec3 closest_on_segment(const Vec3& p, const Vec3& a, const Vec3& b);

class ClosestPointTree {
public:
    /// A triangle (a, b, c), or the segment (a, b) when `segment` is set (c is then ignored),
    /// named by `id` in the answers.
    struct Primitive {
        Vec3 a, b, c;
        std::int32_t id = -1;
        bool segment = false;
    };
    struct Hit {
        Vec3 point;
        std::int32_t id = -1;  ///< -1: the tree is empty
        double squared_distance = std::numeric_limits<double>::infinity();
    };

    ClosestPointTree() = default;
    /// Builds the tree: O(n log n). Ids need not be dense or sorted.
    explicit ClosestPointTree(std::vector<Primitive> primitives);

    /// A closest point of the primitives to p. Where a triangle and a segment are equally close,
    /// the triangle. `hint` (a primitive's id, from an earlier answer for a point near p; -1 or
    /// unknown: none) bounds the search by its own distance, so a point that moved a little is
    /// found after a few boxes; the answer is a closest point whatever the hint, though where
    /// several triangles are equally close it may name another of them. A query with a NaN
    /// coordinate gets some primitive and a NaN distance. Safe from several threads.
    Hit closest(const Vec3& p, std::int32_t hint = -1) const;

    bool empty() const { return primitives_.empty(); }
    std::size_t size() const { return primitives_.size(); }

private:
    struct Node {
        /// The box, rounded outwards to floats: half the memory of doubles, and still a lower
        /// bound on the distance to what it holds.
        float lo[3], hi[3];
        /// A leaf: primitives [first, first + count); an inner node (count 0): children first and
        /// first + 1.
        std::int32_t first = 0;
        std::int32_t count = 0;
    };
    void build(const std::vector<Vec3>& centres);

    std::vector<Primitive> primitives_;    // in leaf order
    std::vector<std::int32_t> position_;   // id -> its index in primitives_, or -1 (dense over 0..max id)
    std::vector<Node> nodes_;              // nodes_[0] is the root
};

}  // namespace hexsheet::opt_detail
