#include "hexsheet/sheet/winding_number.h"

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace hexsheet {

double triangle_solid_angle(const Vec3& a_, const Vec3& b_, const Vec3& c_, const Vec3& p) {
    const Vec3 a = a_ - p, b = b_ - p, c = c_ - p;
    const double det = triple_product(a, b, c);
    // In the plane of the triangle (det = 0) the solid angle is 0 outside it and jumps from -2 pi to
    // 2 pi across it; 0, the mean of the two sides, is what makes a point on a closed surface 1/2.
    // atan2 would instead give +-pi depending on the sign of the zero.
    if (det == 0.0) return 0.0;
    const double la = length(a), lb = length(b), lc = length(c);
    const double den = la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb;
    return 2.0 * std::atan2(det, den);
}

namespace {

constexpr double inv_four_pi = 0.25 * std::numbers::inv_pi;

/// A node of the tree with its far-field expansion, in two cache lines. The expansion about the
/// centre c, for r = c - p, rho = |r|, u = r / rho and s = radius / rho, is
///   w = s^2 (dipole.u + s (u.quadratic.u + s cubic(u))),
/// the sum of the Taylor terms of orders 0, 1 and 2 in radius / rho. The coefficients are
/// dimensionless (the moments over powers of the radius, with 1/(4 pi) and the factors of the
/// kernel's derivatives folded in) and of order 1 whatever the size of the mesh, so floats hold
/// them without overflow and with a relative error (6e-8) far below the expansion's own. Terms
/// that are constant or linear in u are folded into the quadratic and cubic forms (u.u = 1).
struct alignas(64) Node {
    Vec3 centre;                       ///< the centre of the box of the node's vertices
    double radius = 0.0;               ///< the furthest vertex from the centre
    std::int32_t first = 0;            ///< leaf: first triangle; inner node: index of the right child (left = this + 1)
    std::int32_t count = 0;            ///< leaf: number of triangles; inner node: 0
    std::array<float, 3> dipole{};     ///< D / (4 pi radius^2): D = sum of area-weighted normals
    std::array<float, 6> quadratic{};  ///< coefficients of xx, xy, xz, yy, yz, zz
    std::array<float, 10> cubic{};     ///< coefficients of xxx, xxy, xxz, xyy, xyz, xzz, yyy, yyz, yzz, zzz
};
static_assert(sizeof(Node) == 128);

/// Raw moments about a centre c of a set of triangles t with area-weighted normals m_t = a_t n_t:
///   D_i = sum m_i,  N_ij = sum int_t n_i (x - c)_j,  H_ijk = sum int_t n_i (x - c)_j (x - c)_k.
struct Moments {
    std::array<double, 3> d{};
    std::array<std::array<double, 3>, 3> n{};
    std::array<std::array<std::array<double, 3>, 3>, 3> h{};
};

struct Triangle {
    Vec3 a, b, c;
};

/// Index of the monomial x_i x_j (i <= j) among xx, xy, xz, yy, yz, zz.
constexpr int quadratic_index(int i, int j) {
    if (i > j) std::swap(i, j);
    return i == 0 ? j : (i == 1 ? 2 + j : 5);
}

/// Index of the monomial x_i x_j x_k among xxx, xxy, xxz, xyy, xyz, xzz, yyy, yyz, yzz, zzz.
constexpr int cubic_index(int i, int j, int k) {
    if (i > j) std::swap(i, j);
    if (j > k) std::swap(j, k);
    if (i > j) std::swap(i, j);
    constexpr int table[3][3][3] = {
        {{0, 1, 2}, {-1, 3, 4}, {-1, -1, 5}}, {{-1, -1, -1}, {-1, 6, 7}, {-1, -1, 8}}, {{-1, -1, -1}, {-1, -1, -1}, {-1, -1, 9}}};
    return table[i][j][k];
}

using Array3 = std::array<double, 3>;

Array3 array(const Vec3& v) { return {v.x, v.y, v.z}; }

/// Adds the moments of triangle t about `centre` to m.
void add_triangle(Moments& m, const Triangle& t, const Vec3& centre) {
    const Array3 area_normal = array(0.5 * cross(t.b - t.a, t.c - t.a));
    const Array3 d[3] = {array(t.a - centre), array(t.b - centre), array(t.c - centre)};
    const Array3 s = array(t.a + t.b + t.c - 3.0 * centre);
    // int_t (x - c) dA = area * (centroid - c); int_t (x - c)(x - c)^T dA = area/12 (sum d d^T + s s^T).
    std::array<Array3, 3> second{};
    for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) second[j][k] = (d[0][j] * d[0][k] + d[1][j] * d[1][k] + d[2][j] * d[2][k] + s[j] * s[k]) / 12.0;
    for (int i = 0; i < 3; ++i) {
        m.d[i] += area_normal[i];
        for (int j = 0; j < 3; ++j) {
            m.n[i][j] += area_normal[i] * s[j] / 3.0;
            for (int k = 0; k < 3; ++k) m.h[i][j][k] += area_normal[i] * second[j][k];
        }
    }
}

/// Adds moments taken about `from` to `to`, as moments about `centre`: with delta = from - centre,
/// (x - centre) = (x - from) + delta.
void add_shifted(Moments& to, const Moments& m, const Vec3& from, const Vec3& centre) {
    const Array3 delta = array(from - centre);
    for (int i = 0; i < 3; ++i) {
        to.d[i] += m.d[i];
        for (int j = 0; j < 3; ++j) {
            to.n[i][j] += m.n[i][j] + m.d[i] * delta[j];
            for (int k = 0; k < 3; ++k)
                to.h[i][j][k] += m.h[i][j][k] + m.n[i][j] * delta[k] + m.n[i][k] * delta[j] + m.d[i] * delta[j] * delta[k];
        }
    }
}

/// Fills the expansion of `node` from its raw moments. The kernel f(x) = (x - p) / |x - p|^3 has, at
/// x = c with r = c - p,
///   d_j f_i = delta_ij / rho^3 - 3 r_i r_j / rho^5,
///   d_k d_j f_i = -3 (delta_ij r_k + delta_ik r_j + delta_jk r_i) / rho^5 + 15 r_i r_j r_k / rho^7,
/// and w = (D.f + N_ij d_j f_i + 1/2 H_ijk d_k d_j f_i) / (4 pi), that is, in u = r / rho,
///   w = D.u / rho^2 + (tr N - 3 u.N.u) / rho^3 + (-3/2 (2 H_iik + H_kjj) u_k + 15/2 H_ijk u_i u_j u_k) / rho^4.
void fold(const Moments& m, int order, Node& node) {
    const double r = node.radius, scale0 = inv_four_pi / (r * r), scale1 = scale0 / r, scale2 = scale1 / r;
    for (int i = 0; i < 3; ++i) node.dipole[i] = static_cast<float>(m.d[i] * scale0);
    std::array<double, 6> quadratic{};
    std::array<double, 10> cubic{};
    if (order >= 1) {
        const double trace = m.n[0][0] + m.n[1][1] + m.n[2][2];
        for (int i = 0; i < 3; ++i) {
            quadratic[quadratic_index(i, i)] += trace;  // tr N = tr N (u.u)
            for (int j = 0; j < 3; ++j) quadratic[quadratic_index(i, j)] += -3.0 * m.n[i][j];
        }
    }
    if (order >= 2) {
        for (int k = 0; k < 3; ++k) {
            double linear = 0.0;
            for (int i = 0; i < 3; ++i) linear += 2.0 * m.h[i][i][k] + m.h[k][i][i];
            for (int i = 0; i < 3; ++i) cubic[cubic_index(k, i, i)] += -1.5 * linear;  // u_k = u_k (u.u)
        }
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                for (int k = 0; k < 3; ++k) cubic[cubic_index(i, j, k)] += 7.5 * m.h[i][j][k];
    }
    for (int i = 0; i < 6; ++i) node.quadratic[i] = static_cast<float>(quadratic[i] * scale1);
    for (int i = 0; i < 10; ++i) node.cubic[i] = static_cast<float>(cubic[i] * scale2);
}

/// The expansion of `node` at r = centre - p (see Node).
inline double evaluate(const Node& node, const Vec3& r, double rho_squared) {
    const double inv = 1.0 / std::sqrt(rho_squared), s = node.radius * inv;
    const double x = r.x * inv, y = r.y * inv, z = r.z * inv;
    const auto& d = node.dipole;
    const auto& q = node.quadratic;
    const auto& k = node.cubic;
    const double dipole = d[0] * x + d[1] * y + d[2] * z;
    const double quadratic = x * (q[0] * x + q[1] * y + q[2] * z) + y * (q[3] * y + q[4] * z) + q[5] * z * z;
    const double cubic = x * (x * (k[0] * x + k[1] * y + k[2] * z) + y * (k[3] * y + k[4] * z) + k[5] * z * z) +
                         y * (y * (k[6] * y + k[7] * z) + k[8] * z * z) + k[9] * z * z * z;
    return s * s * (dipole + s * (quadratic + s * cubic));
}

}  // namespace

struct WindingNumber::Impl {
    WindingNumberOptions options;
    std::vector<Triangle> triangles;  ///< non-degenerate triangles, in tree order
    std::vector<Node> nodes;          ///< depth-first, left child first
    double accuracy_squared = 0.0;

    double at(const Vec3& p) const;
};

namespace {

/// Builds the tree over the triangles (and puts them in tree order), filling the nodes' geometry
/// and their raw moments about their centres. Subtrees are built in parallel: a median split makes
/// the size of every subtree a function of its triangle count alone, so each subtree knows where
/// its nodes go before it is built, and the result does not depend on the scheduling.
class TreeBuilder {
public:
    TreeBuilder(std::vector<Triangle>& triangles, std::vector<Node>& nodes, std::vector<Moments>& moments,
                const WindingNumberOptions& options)
        : triangles_(triangles), nodes_(nodes), moments_(moments), options_(options) {
        centroids_.reserve(triangles.size());
        for (const Triangle& t : triangles) centroids_.push_back((t.a + t.b + t.c) / 3.0);
        order_.resize(triangles.size());
        for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<std::int32_t>(i);
    }

    void build() {
        if (triangles_.empty()) return;
        const auto count = static_cast<std::int32_t>(triangles_.size());
        const std::int64_t nodes = subtree_nodes(count);
        if (nodes > std::numeric_limits<std::int32_t>::max())
            throw std::invalid_argument("WindingNumber: " + std::to_string(nodes) + " tree nodes (too many triangles for leaf_size " +
                                        std::to_string(options_.leaf_size) + ")");
        nodes_.resize(static_cast<std::size_t>(nodes));
        moments_.resize(static_cast<std::size_t>(nodes));
        build(0, count, 0);
        std::vector<Triangle> sorted;
        sorted.reserve(triangles_.size());
        for (std::int32_t i : order_) sorted.push_back(triangles_[static_cast<std::size_t>(i)]);
        triangles_ = std::move(sorted);
    }

private:
    const Triangle& triangle(std::int32_t position) const {
        return triangles_[static_cast<std::size_t>(order_[static_cast<std::size_t>(position)])];
    }
    const Vec3& centroid(std::int32_t position) const {
        return centroids_[static_cast<std::size_t>(order_[static_cast<std::size_t>(position)])];
    }

    /// Nodes of the subtree over `count` triangles, f(n) = 1 if n <= leaf_size, else
    /// 1 + f(floor(n/2)) + f(ceil(n/2)). The counts at one depth are all floor or ceiling of
    /// count / 2^depth, so carrying the pair (f(n), f(n + 1)) makes it O(log count).
    std::int64_t subtree_nodes(std::int64_t count) const { return subtree_nodes_pair(count).first; }

    std::pair<std::int64_t, std::int64_t> subtree_nodes_pair(std::int64_t n) const {
        const std::int64_t leaf = options_.leaf_size;
        if (n + 1 <= leaf) return {1, 1};
        const auto [half, half_plus_one] = subtree_nodes_pair(n / 2);
        const bool even = n % 2 == 0;
        return {n <= leaf ? 1 : (even ? 1 + 2 * half : 1 + half + half_plus_one), even ? 1 + half + half_plus_one : 1 + 2 * half_plus_one};
    }

    /// Builds the subtree over positions [begin, end) of order_ into nodes_[index, ...).
    void build(std::int32_t begin, std::int32_t end, std::int32_t index) {
        // The expansion centre is the centre of the box of the triangles' vertices; the radius is
        // the exact distance to the furthest vertex (a looser bound would open more nodes).
        constexpr double infinity = std::numeric_limits<double>::infinity();
        Vec3 low{infinity, infinity, infinity}, high{-infinity, -infinity, -infinity};
        auto extend = [&](const Vec3& v) {
            low = {std::min(low.x, v.x), std::min(low.y, v.y), std::min(low.z, v.z)};
            high = {std::max(high.x, v.x), std::max(high.y, v.y), std::max(high.z, v.z)};
        };
        for (std::int32_t i = begin; i < end; ++i) {
            const Triangle& t = triangle(i);
            extend(t.a);
            extend(t.b);
            extend(t.c);
        }
        const Vec3 centre = 0.5 * (low + high);
        double radius_squared = 0.0;
        for (std::int32_t i = begin; i < end; ++i) {
            const Triangle& t = triangle(i);
            radius_squared =
                std::max({radius_squared, squared_length(t.a - centre), squared_length(t.b - centre), squared_length(t.c - centre)});
        }
        nodes_[static_cast<std::size_t>(index)].centre = centre;
        nodes_[static_cast<std::size_t>(index)].radius = std::sqrt(radius_squared);

        Moments moments;
        if (end - begin <= options_.leaf_size) {
            Node& node = nodes_[static_cast<std::size_t>(index)];
            node.first = begin;
            node.count = end - begin;
            for (std::int32_t i = begin; i < end; ++i) add_triangle(moments, triangle(i), centre);
        } else {
            // Median split along the longest axis of the centroids' box: balanced, so the depth is
            // at most log2(T) + 1 whatever the geometry (the query stack relies on it).
            Vec3 clow = high, chigh = low;  // the centroids lie in [low, high]
            for (std::int32_t i = begin; i < end; ++i) {
                const Vec3& c = centroid(i);
                clow = {std::min(clow.x, c.x), std::min(clow.y, c.y), std::min(clow.z, c.z)};
                chigh = {std::max(chigh.x, c.x), std::max(chigh.y, c.y), std::max(chigh.z, c.z)};
            }
            const Vec3 extent = chigh - clow;
            const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
            const std::int32_t middle = begin + (end - begin) / 2;
            std::nth_element(order_.begin() + begin, order_.begin() + middle, order_.begin() + end, [&](std::int32_t l, std::int32_t r) {
                return centroids_[static_cast<std::size_t>(l)][axis] < centroids_[static_cast<std::size_t>(r)][axis];
            });
            const std::int32_t left = index + 1, right = left + static_cast<std::int32_t>(subtree_nodes(middle - begin));
            assert(right + subtree_nodes(end - middle) == index + subtree_nodes(end - begin));
            // Below a few thousand triangles a task costs more than it saves.
            if (end - begin > 4096) {
                tbb::parallel_invoke([&] { build(begin, middle, left); }, [&] { build(middle, end, right); });
            } else {
                build(begin, middle, left);
                build(middle, end, right);
            }
            nodes_[static_cast<std::size_t>(index)].first = right;
            nodes_[static_cast<std::size_t>(index)].count = 0;
            add_shifted(moments, moments_[static_cast<std::size_t>(left)], nodes_[static_cast<std::size_t>(left)].centre, centre);
            add_shifted(moments, moments_[static_cast<std::size_t>(right)], nodes_[static_cast<std::size_t>(right)].centre, centre);
        }
        moments_[static_cast<std::size_t>(index)] = moments;
    }

    std::vector<Triangle>& triangles_;
    std::vector<Node>& nodes_;
    std::vector<Moments>& moments_;
    const WindingNumberOptions& options_;
    std::vector<Vec3> centroids_;
    std::vector<std::int32_t> order_;  ///< position in tree order -> index into triangles_
};

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

WindingNumber::WindingNumber(std::span<const Vec3> points, std::span<const std::array<std::int32_t, 3>> triangles,
                             const WindingNumberOptions& options)
    : impl_(std::make_unique<Impl>()) {
    if (!(options.accuracy >= 1.0))
        throw std::invalid_argument("WindingNumber: accuracy must be >= 1, got " + std::to_string(options.accuracy));
    if (options.leaf_size < 1)
        throw std::invalid_argument("WindingNumber: leaf_size must be >= 1, got " + std::to_string(options.leaf_size));
    if (options.order < 0 || options.order > 2)
        throw std::invalid_argument("WindingNumber: order must be 0, 1 or 2, got " + std::to_string(options.order));
    if (triangles.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
        throw std::invalid_argument("WindingNumber: more than 2^31 - 1 triangles");
    impl_->options = options;

    auto& kept = impl_->triangles;
    kept.reserve(triangles.size());
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        const auto& tri = triangles[t];
        for (std::int32_t v : tri)
            if (v < 0 || static_cast<std::size_t>(v) >= points.size())
                throw std::invalid_argument("WindingNumber: triangle " + std::to_string(t) + " has vertex index " + std::to_string(v) +
                                            ", outside [0, " + std::to_string(points.size()) + ")");
        const Triangle corners{points[static_cast<std::size_t>(tri[0])], points[static_cast<std::size_t>(tri[1])],
                               points[static_cast<std::size_t>(tri[2])]};
        if (!finite(corners.a) || !finite(corners.b) || !finite(corners.c))
            throw std::invalid_argument("WindingNumber: triangle " + std::to_string(t) + " has a non-finite vertex coordinate");
        if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0]) continue;
        if (cross(corners.b - corners.a, corners.c - corners.a) == Vec3{}) continue;
        kept.push_back(corners);
    }

    std::vector<Moments> moments;
    TreeBuilder(kept, impl_->nodes, moments, options).build();
    for (std::size_t i = 0; i < moments.size(); ++i) fold(moments[i], options.order, impl_->nodes[i]);
    impl_->accuracy_squared = options.accuracy * options.accuracy;
}

WindingNumber::WindingNumber(WindingNumber&&) noexcept = default;
WindingNumber& WindingNumber::operator=(WindingNumber&&) noexcept = default;
WindingNumber::~WindingNumber() = default;

double WindingNumber::Impl::at(const Vec3& p) const {
    if (nodes.empty()) return 0.0;
    // Depth <= log2(2^31) + 1 (median splits), so 64 entries always suffice.
    std::int32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    double far = 0.0, near = 0.0;
    while (top > 0) {
        const std::int32_t index = stack[--top];
        const Node& node = nodes[static_cast<std::size_t>(index)];
        const Vec3 r = node.centre - p;
        const double rho_squared = squared_length(r);
        // With infinite accuracy never true: the radius of a node with a non-degenerate triangle is > 0.
        if (rho_squared > accuracy_squared * (node.radius * node.radius)) {
            far += evaluate(node, r, rho_squared);
        } else if (node.count > 0) {
            const Triangle* t = triangles.data() + node.first;
            for (std::int32_t i = 0; i < node.count; ++i) near += triangle_solid_angle(t[i].a, t[i].b, t[i].c, p);
        } else {
            assert(top + 2 <= 64);
            stack[top++] = node.first;
            stack[top++] = index + 1;
        }
    }
    return far + near * inv_four_pi;
}

double WindingNumber::at(const Vec3& p) const { return impl_->at(p); }

void WindingNumber::at(std::span<const Vec3> ps, std::span<double> out, int threads) const {
    if (out.size() != ps.size())
        throw std::invalid_argument("WindingNumber::at: " + std::to_string(ps.size()) + " points but " + std::to_string(out.size()) +
                                    " outputs");
    const Impl& impl = *impl_;
    auto body = [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t i = range.begin(); i != range.end(); ++i) out[i] = impl.at(ps[i]);
    };
    // Queries cost a microsecond or so: chunks of 256 keep scheduling overhead negligible.
    const tbb::blocked_range<std::size_t> all(0, ps.size(), 256);
    if (threads <= 0) {
        tbb::parallel_for(all, body);
    } else {
        // More threads than cores would only oversubscribe (and make TBB warn).
        tbb::task_arena arena(std::min(threads, tbb::info::default_concurrency()));
        arena.execute([&] { tbb::parallel_for(all, body); });
    }
}

std::vector<double> WindingNumber::at(std::span<const Vec3> ps, int threads) const {
    std::vector<double> out(ps.size());
    at(ps, out, threads);
    return out;
}

double WindingNumber::exact(const Vec3& p) const {
    double sum = 0.0;
    for (const Triangle& t : impl_->triangles) sum += triangle_solid_angle(t.a, t.b, t.c, p);
    return sum * inv_four_pi;
}

std::size_t WindingNumber::triangle_count() const { return impl_->triangles.size(); }
std::size_t WindingNumber::node_count() const { return impl_->nodes.size(); }
const WindingNumberOptions& WindingNumber::options() const { return impl_->options; }

}  // namespace hexsheet
