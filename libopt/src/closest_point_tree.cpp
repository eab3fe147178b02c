#include "closest_point_tree.h"

#include <algorithm>
#include <array>
#include <numeric>
#include <stdexcept>
#include <string>

namespace hexsheet::opt_detail {
namespace {

constexpr std::int32_t leaf_size = 4;
// Deeper than a median split of 2^31 primitives can go.
constexpr int max_depth = 64;

double gap(double v, float lo, float hi) { return v < lo ? lo - v : (v > hi ? v - hi : 0.0); }

template <class Box>
double box_squared_distance(const Vec3& p, const Box& box) {
    const double x = gap(p.x, box.lo[0], box.hi[0]), y = gap(p.y, box.lo[1], box.hi[1]), z = gap(p.z, box.lo[2], box.hi[2]);
    return x * x + y * y + z * z;
}

/// The float at or below v, and at or above.
float down(double v) {
    const auto f = static_cast<float>(v);
    return static_cast<double>(f) > v ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}
float up(double v) {
    const auto f = static_cast<float>(v);
    return static_cast<double>(f) < v ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

Vec3 on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 ab = b - a;
    const double ab2 = squared_length(ab);
    if (!(ab2 > 0.0)) return a;
    return a + std::clamp(dot(p - a, ab) / ab2, 0.0, 1.0) * ab;
}

Vec3 on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    // The Voronoi regions of the corners, then of the edges, then the face (Ericson 5.1.5).
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0.0 && d2 <= 0.0) return a;
    const Vec3 bp = p - b;
    const double d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0.0 && d4 <= d3) return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
    const Vec3 cp = p - c;
    const double d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0.0 && d5 <= d6) return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    // The face. va + vb + vc is the squared cross product |ab x ac|^2, computed from differences
    // of products of dots, whose rounding grows as a triangle thins: on a sliver of 1e-6 (twice
    // its area over its longest edge squared) the point came out 1e-6 too far on a unit
    // triangle. Below 1e-4 the answer is the closer of that point (where it lies on the
    // triangle) and the edges' closest point (the face is within the sliver's width of them).
    const double sum = va + vb + vc, scale = 1.0 / sum;
    const double v = vb * scale, w = vc * scale;
    const Vec3 face = a + v * ab + w * ac;
    const double longest2 = std::max({dot(ab, ab), dot(ac, ac), squared_length(c - b)});
    if (sum > 1e-8 * longest2 * longest2) return face;
    Vec3 best = on_segment(p, a, b);
    for (const Vec3& q : {on_segment(p, b, c), on_segment(p, c, a)})
        if (squared_length(q - p) < squared_length(best - p)) best = q;
    if (v >= 0.0 && w >= 0.0 && v + w <= 1.0 && squared_length(face - p) < squared_length(best - p)) best = face;
    return best;
}

}  // namespace

Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) { return on_triangle(p, a, b, c); }
Vec3 closest_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) { return on_segment(p, a, b); }

ClosestPointTree::ClosestPointTree(std::vector<Primitive> primitives) : primitives_(std::move(primitives)) {
    if (primitives_.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max() / 2))
        throw std::length_error("ClosestPointTree: " + std::to_string(primitives_.size()) + " primitives are more than it indexes");
    if (primitives_.empty()) return;
    std::vector<Vec3> centres(primitives_.size());
    for (std::size_t i = 0; i < primitives_.size(); ++i) {
        const Primitive& q = primitives_[i];
        centres[i] = q.segment ? 0.5 * (q.a + q.b) : (q.a + q.b + q.c) / 3.0;
    }
    build(centres);
    std::int32_t max_id = -1;
    for (const Primitive& q : primitives_) max_id = std::max(max_id, q.id);
    position_.assign(static_cast<std::size_t>(max_id) + 1, -1);
    for (std::size_t i = 0; i < primitives_.size(); ++i)
        if (primitives_[i].id >= 0) position_[static_cast<std::size_t>(primitives_[i].id)] = static_cast<std::int32_t>(i);
}

/// Fills the nodes, root first: each splits its primitives at the median of their centres along
/// the centres' widest axis, down to leaves of at most leaf_size. Iterative, so that no recursion
/// depth depends on the input; the median split keeps the depth at log2 of the count.
void ClosestPointTree::build(const std::vector<Vec3>& centres) {
    const auto n = static_cast<std::int32_t>(primitives_.size());
    std::vector<std::int32_t> order(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    struct Task {
        std::int32_t node, first, count;
    };
    nodes_.reserve(2 * primitives_.size() / leaf_size + 2);
    nodes_.emplace_back();
    std::vector<Task> tasks{{0, 0, n}};
    while (!tasks.empty()) {
        const Task t = tasks.back();
        tasks.pop_back();
        Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
        Vec3 hi = -lo, clo = lo, chi = hi;
        for (std::int32_t i = t.first; i < t.first + t.count; ++i) {
            const auto k = static_cast<std::size_t>(order[static_cast<std::size_t>(i)]);
            const Primitive& q = primitives_[k];
            const std::array<const Vec3*, 3> ps{&q.a, &q.b, &q.c};
            for (int corner = 0; corner < (q.segment ? 2 : 3); ++corner)
                for (int j = 0; j < 3; ++j) {
                    lo[j] = std::min(lo[j], (*ps[static_cast<std::size_t>(corner)])[j]);
                    hi[j] = std::max(hi[j], (*ps[static_cast<std::size_t>(corner)])[j]);
                }
            for (int j = 0; j < 3; ++j) {
                clo[j] = std::min(clo[j], centres[k][j]);
                chi[j] = std::max(chi[j], centres[k][j]);
            }
        }
        for (int j = 0; j < 3; ++j) {
            nodes_[static_cast<std::size_t>(t.node)].lo[j] = down(lo[j]);
            nodes_[static_cast<std::size_t>(t.node)].hi[j] = up(hi[j]);
        }
        if (t.count <= leaf_size) {
            nodes_[static_cast<std::size_t>(t.node)].first = t.first;
            nodes_[static_cast<std::size_t>(t.node)].count = t.count;
            continue;
        }
        int axis = 0;
        for (int j = 1; j < 3; ++j)
            if (chi[j] - clo[j] > chi[axis] - clo[axis]) axis = j;
        const std::int32_t half = t.count / 2;
        const auto begin = order.begin() + t.first;
        std::nth_element(begin, begin + half, begin + t.count, [&](std::int32_t x, std::int32_t y) {
            const double cx = centres[static_cast<std::size_t>(x)][axis], cy = centres[static_cast<std::size_t>(y)][axis];
            return cx < cy || (cx == cy && x < y);
        });
        const auto children = static_cast<std::int32_t>(nodes_.size());
        nodes_.emplace_back();
        nodes_.emplace_back();
        nodes_[static_cast<std::size_t>(t.node)].first = children;
        nodes_[static_cast<std::size_t>(t.node)].count = 0;
        tasks.push_back({children, t.first, half});
        tasks.push_back({children + 1, t.first + half, t.count - half});
    }
    std::vector<Primitive> sorted(primitives_.size());
    for (std::size_t i = 0; i < sorted.size(); ++i) sorted[i] = primitives_[static_cast<std::size_t>(order[i])];
    primitives_ = std::move(sorted);
}

ClosestPointTree::Hit ClosestPointTree::closest(const Vec3& p, std::int32_t hint) const {
    Hit best;
    if (nodes_.empty()) return best;
    bool best_is_segment = false;
    // Boxes as far as the best are opened only while it is a segment (a triangle there may tie
    // with it and wins); else many coincident primitives would all be opened.
    const auto pruned = [&](double box) { return box > best.squared_distance || (box == best.squared_distance && best.id >= 0 && !best_is_segment); };
    std::int32_t best_primitive = -1;
    const auto consider = [&](std::int32_t primitive) {
        if (primitive == best_primitive) return;
        const Primitive& q = primitives_[static_cast<std::size_t>(primitive)];
        const Vec3 c = q.segment ? on_segment(p, q.a, q.b) : on_triangle(p, q.a, q.b, q.c);
        const double d = squared_length(c - p);
        if (d < best.squared_distance || (d == best.squared_distance && best_is_segment && !q.segment)) {
            best = {c, q.id, d};
            best_is_segment = q.segment;
            best_primitive = primitive;
        }
    };
    if (hint >= 0 && static_cast<std::size_t>(hint) < position_.size() && position_[static_cast<std::size_t>(hint)] >= 0)
        consider(position_[static_cast<std::size_t>(hint)]);
    std::array<std::int32_t, max_depth + 1> stack;
    std::array<double, max_depth + 1> stack_distance;
    int top = 0;
    stack[0] = 0;
    stack_distance[0] = box_squared_distance(p, nodes_[0]);
    ++top;
    while (top > 0) {
        --top;
        if (pruned(stack_distance[static_cast<std::size_t>(top)])) continue;
        const Node& node = nodes_[static_cast<std::size_t>(stack[static_cast<std::size_t>(top)])];
        if (node.count > 0) {
            for (std::int32_t i = node.first; i < node.first + node.count; ++i) consider(i);
            continue;
        }
        const Node& left = nodes_[static_cast<std::size_t>(node.first)];
        const Node& right = nodes_[static_cast<std::size_t>(node.first + 1)];
        const double dl = box_squared_distance(p, left);
        const double dr = box_squared_distance(p, right);
        // The nearer child on top of the stack, so it is opened first.
        const bool left_first = dl <= dr;
        const std::int32_t near = left_first ? node.first : node.first + 1, far = left_first ? node.first + 1 : node.first;
        const double dnear = left_first ? dl : dr, dfar = left_first ? dr : dl;
        if (!pruned(dfar)) {
            stack[static_cast<std::size_t>(top)] = far;
            stack_distance[static_cast<std::size_t>(top)] = dfar;
            ++top;
        }
        if (!pruned(dnear)) {
            stack[static_cast<std::size_t>(top)] = near;
            stack_distance[static_cast<std::size_t>(top)] = dnear;
            ++top;
        }
    }
    // A query with a NaN coordinate compares false with every box and primitive: it gets the
    // first primitive (a NaN distance), not "no primitive", which only an empty tree answers.
    if (best.id < 0) {
        const Primitive& q = primitives_.front();
        best = {q.segment ? on_segment(p, q.a, q.b) : on_triangle(p, q.a, q.b, q.c), q.id, std::numeric_limits<double>::quiet_NaN()};
    }
    return best;
}

}  // namespace hexsheet::opt_detail
