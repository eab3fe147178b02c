#include "hexsheet/sheet/surface_fidelity.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_reduce.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "hexsheet/sheet/hex_set_boundary.h"

namespace hexsheet {

namespace {

// det J of the trilinear map of the unit cube onto the hex p (VTK order) at (u, v, w).
double trilinear_jacobian(const std::array<Vec3, 8>& p, double u, double v, double w) {
    const double iu = 1 - u, iv = 1 - v, iw = 1 - w;
    const Vec3 xu = iv * iw * (p[1] - p[0]) + v * iw * (p[2] - p[3]) + iv * w * (p[5] - p[4]) + v * w * (p[6] - p[7]);
    const Vec3 xv = iu * iw * (p[3] - p[0]) + u * iw * (p[2] - p[1]) + iu * w * (p[7] - p[4]) + u * w * (p[6] - p[5]);
    const Vec3 xw = iu * iv * (p[4] - p[0]) + u * iv * (p[5] - p[1]) + u * v * (p[6] - p[2]) + iu * v * (p[7] - p[3]);
    return triple_product(xu, xv, xw);
}

bool finite(const Vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

// The distance from p to the triangle (a, b, c) (Ericson, Real-Time Collision Detection 5.1.5);
// infinity for a (nearly) degenerate triangle, where the divisions below lose their accuracy: it
// then gives no bound, rather than one that might be too small.
double distance_to_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    if (!(squared_length(cross(ab, ac)) > 1e-12 * squared_length(ab) * squared_length(ac))) return std::numeric_limits<double>::infinity();
    const double d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return length(ap);
    const Vec3 bp = p - b;
    const double d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return length(bp);
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return length(ap - d1 / (d1 - d3) * ab);
    const Vec3 cp = p - c;
    const double d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return length(cp);
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return length(ap - d2 / (d2 - d6) * ac);
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return length(bp - (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b));
    const double denom = 1 / (va + vb + vc);
    return length(ap - vb * denom * ab - vc * denom * ac);
}

// The triangles the samples are measured against.
struct TriangleSet {
    std::span<const Vec3> points;
    std::span<const std::array<std::int32_t, 3>> triangles;

    double distance(const Vec3& p, std::int32_t t) const {
        const auto& [a, b, c] = triangles[static_cast<std::size_t>(t)];
        return distance_to_triangle(p, points[static_cast<std::size_t>(a)], points[static_cast<std::size_t>(b)],
                                    points[static_cast<std::size_t>(c)]);
    }
};

// A certified bound of the distance to the surface over a sampling cell (a sub-patch or a
// sub-triangle, which lies in the convex hull of its N corners), from its corners' sampled
// distances and closest triangles and `cover`, how far a point of the cell can be from all its
// corners. Two bounds, the smaller wins:
// - Lipschitz: the distance moves by at most the distance moved, so it is at most the largest
//   corner distance plus `cover` (first order in the cell size, valid anywhere);
// - convexity: the distance to one triangle is a convex function, so over the cell it is at most
//   its largest value at the corners; tried for each corner's closest triangle (tight where the
//   corners see the same or neighbouring triangles).
template <std::size_t N>
double cell_bound(const std::array<std::size_t, N>& corners, const std::vector<Vec3>& points, const std::vector<double>& distances,
                  const std::vector<std::int32_t>& closest, double cover, const TriangleSet& triangles) {
    double largest = 0;
    for (std::size_t c : corners) largest = std::max(largest, distances[c]);
    double bound = largest + cover;
    for (std::size_t k = 0; k < N; ++k) {
        const std::int32_t t = closest[corners[k]];
        if (t < 0) continue;
        bool seen = false;
        for (std::size_t l = 0; l < k; ++l) seen = seen || closest[corners[l]] == t;
        if (seen) continue;
        double over_cell = 0;
        for (std::size_t c : corners) {
            // Its own closest triangle gives the sampled distance (the query's rounding kept).
            over_cell = std::max(over_cell, closest[c] == t ? distances[c] : triangles.distance(points[c], t));
            if (over_cell >= bound) break;
        }
        bound = std::min(bound, over_cell);
    }
    return bound;
}

// The sampled maximum of one direction, where it is, its certified bound, and the weighted sums
// of the mean.
struct Accumulator {
    double max = 0;
    Vec3 at;
    double bound = 0;
    double weighted_sum = 0, weight = 0;
    double plain_sum = 0;
    std::size_t samples = 0;

    void join(const Accumulator& o) {
        // Ties keep the left (lower-index) sample: the deterministic reduce makes this reproducible.
        if (o.samples > 0 && (samples == 0 || o.max > max)) {
            max = o.max;
            at = o.at;
        }
        bound = std::max(bound, o.bound);
        weighted_sum += o.weighted_sum;
        weight += o.weight;
        plain_sum += o.plain_sum;
        samples += o.samples;
    }
    void add(double distance, const Vec3& p, double w) {
        if (distance > max || samples == 0) {
            max = distance;
            at = p;
        }
        weighted_sum += w * distance;
        weight += w;
        plain_sum += distance;
        ++samples;
    }
    double mean() const {
        if (samples == 0) return 0;
        // All-degenerate elements give no area weights: fall back to the plain mean.
        return weight > 0 ? weighted_sum / weight : plain_sum / static_cast<double>(samples);
    }
};

// Elements per task: each costs tens of closest-point queries (several microseconds), so small
// chunks balance well; the grain fixes the deterministic reduce's splitting.
constexpr std::size_t grain = 32;

template <typename Body>
Accumulator reduce(std::size_t n, Body body) {
    return tbb::parallel_deterministic_reduce(
        tbb::blocked_range<std::size_t>(0, n, grain), Accumulator{},
        [&](const tbb::blocked_range<std::size_t>& range, Accumulator acc) {
            body(range, acc);
            return acc;
        },
        [](Accumulator a, const Accumulator& b) {
            a.join(b);
            return a;
        });
}

// Mesh -> surface: every quad as a bilinear patch P(s, t) = (1-s)(1-t) p0 + s(1-t) p1 + st p2 +
// (1-s)t p3 on an (m+1) x (m+1) grid.
Accumulator measure_quads(const std::vector<std::array<Vec3, 4>>& quads, const TriangleSurface& surface, int m) {
    const auto side = static_cast<std::size_t>(m + 1);
    const TriangleSet triangles{surface.points(), surface.triangles()};
    return reduce(quads.size(), [&](const tbb::blocked_range<std::size_t>& range, Accumulator& acc) {
        std::vector<Vec3> points(side * side);
        std::vector<double> distances(side * side);
        std::vector<std::int32_t> closest(side * side);
        for (std::size_t q = range.begin(); q != range.end(); ++q) {
            const auto& [p0, p1, p2, p3] = quads[q];
            for (std::size_t j = 0; j < side; ++j) {
                const double t = static_cast<double>(j) / m;
                const double wt = (j == 0 || j == side - 1) ? 0.5 : 1.0;
                for (std::size_t i = 0; i < side; ++i) {
                    const double s = static_cast<double>(i) / m;
                    const double ws = (i == 0 || i == side - 1) ? 0.5 : 1.0;
                    const Vec3 p = (1 - s) * (1 - t) * p0 + s * (1 - t) * p1 + s * t * p2 + (1 - s) * t * p3;
                    const Vec3 ps = (1 - t) * (p1 - p0) + t * (p2 - p3);
                    const Vec3 pt = (1 - s) * (p3 - p0) + s * (p2 - p1);
                    const SurfacePoint hit = surface.closest(p);
                    points[j * side + i] = p;
                    distances[j * side + i] = hit.distance;
                    closest[j * side + i] = hit.triangle;
                    acc.add(hit.distance, p, ws * wt * length(cross(ps, pt)));
                }
            }
            for (std::size_t j = 0; j + 1 < side; ++j) {
                for (std::size_t i = 0; i + 1 < side; ++i) {
                    const std::size_t a = j * side + i, b = a + 1, c = a + side + 1, d = a + side;
                    // A sub-patch of a bilinear patch is the bilinear patch of its corners and its
                    // iso-lines are straight: a point of it is within half the longer of two
                    // opposite sides of a point on one of the other two, and that within half the
                    // longer of those of a corner.
                    const double cover = 0.5 * (std::max(length(points[b] - points[a]), length(points[c] - points[d])) +
                                                std::max(length(points[d] - points[a]), length(points[c] - points[b])));
                    acc.bound = std::max(acc.bound, cell_bound<4>({a, b, c, d}, points, distances, closest, cover, triangles));
                }
            }
        }
    });
}

// Surface -> mesh: every triangle (a, b, c) on the barycentric grid ((m-i-j) a + i b + j c) / m.
Accumulator measure_triangles(const TriangleSurface& surface, const TriangleSurface& boundary, int m) {
    const auto side = static_cast<std::size_t>(m + 1);
    const auto surface_points = surface.points();
    const auto surface_triangles = surface.triangles();
    const TriangleSet boundary_triangles{boundary.points(), boundary.triangles()};
    // Every point of a triangle is within (longest side) / sqrt(3) of one of its corners (the
    // circumradius bound of a non-obtuse triangle; half the longest side for an obtuse one).
    const double inv_sqrt3 = 1.0 / std::sqrt(3.0);
    return reduce(surface_triangles.size(), [&](const tbb::blocked_range<std::size_t>& range, Accumulator& acc) {
        std::vector<Vec3> points(side * side);
        std::vector<double> distances(side * side);
        std::vector<std::int32_t> closest(side * side);
        for (std::size_t k = range.begin(); k != range.end(); ++k) {
            const Vec3& a = surface_points[static_cast<std::size_t>(surface_triangles[k][0])];
            const Vec3& b = surface_points[static_cast<std::size_t>(surface_triangles[k][1])];
            const Vec3& c = surface_points[static_cast<std::size_t>(surface_triangles[k][2])];
            // Linear-element weights: each sub-triangle gives a third of its area to each corner.
            const double unit_weight = 0.5 * length(cross(b - a, c - a)) / (3.0 * m * m);
            for (std::size_t j = 0; j < side; ++j) {
                for (std::size_t i = 0; i + j < side; ++i) {
                    const std::size_t l = side - 1 - i - j;
                    const Vec3 p = (static_cast<double>(l) * a + static_cast<double>(i) * b + static_cast<double>(j) * c) / m;
                    const int zeros = (i == 0) + (j == 0) + (l == 0);
                    const double incident = zeros == 2 ? 1.0 : (zeros == 1 ? 3.0 : 6.0);
                    const SurfacePoint hit = boundary.closest(p);
                    points[j * side + i] = p;
                    distances[j * side + i] = hit.distance;
                    closest[j * side + i] = hit.triangle;
                    acc.add(hit.distance, p, incident * unit_weight);
                }
            }
            const double longest = std::max({length(b - a), length(c - b), length(a - c)});
            const double cover = longest / m * inv_sqrt3;
            for (std::size_t j = 0; j + 1 < side; ++j) {
                for (std::size_t i = 0; i + j + 1 < side; ++i) {
                    const std::size_t o = j * side + i;
                    // The "up" sub-triangle (i, j), (i+1, j), (i, j+1) and, where it exists, the
                    // "down" one (i+1, j), (i+1, j+1), (i, j+1).
                    acc.bound =
                        std::max(acc.bound, cell_bound<3>({o, o + 1, o + side}, points, distances, closest, cover, boundary_triangles));
                    if (i + j + 2 < side)
                        acc.bound = std::max(acc.bound, cell_bound<3>({o + 1, o + side + 1, o + side}, points, distances, closest, cover,
                                                                      boundary_triangles));
                }
            }
        }
    });
}

}  // namespace

double hex_volume(const HexMesh& mesh, Cell c) {
    mesh.require(c);
    // Gauss-Legendre points of [0, 1]: (1 -+ 1/sqrt(3)) / 2, weights 1/2 each.
    constexpr std::array<double, 2> g{0.21132486540518711775, 0.78867513459481288225};
    const std::array<Vec3, 8> p = mesh.cell_points(c);
    double sum = 0;
    for (double w : g)
        for (double v : g)
            for (double u : g) sum += trilinear_jacobian(p, u, v, w);
    return sum / 8;
}

double hex_mesh_volume(const HexMesh& mesh, std::span<const Cell> cells) {
    double sum = 0;
    if (cells.empty()) {
        for (Cell c : mesh.cells()) sum += hex_volume(mesh, c);
    } else {
        for (Cell c : cells) sum += hex_volume(mesh, c);
    }
    return sum;
}

double enclosed_volume(const TriangleSurface& surface) {
    const auto points = surface.points();
    const auto triangles = surface.triangles();
    if (triangles.empty()) return 0;
    constexpr double inf = std::numeric_limits<double>::infinity();
    Vec3 lo{inf, inf, inf}, hi{-inf, -inf, -inf};
    for (const auto& t : triangles)
        for (std::int32_t i : t) {
            const Vec3& p = points[static_cast<std::size_t>(i)];
            for (int k = 0; k < 3; ++k) {
                lo[k] = std::min(lo[k], p[k]);
                hi[k] = std::max(hi[k], p[k]);
            }
        }
    const Vec3 centre = 0.5 * (lo + hi);
    double sum = 0;
    for (const auto& t : triangles) {
        const Vec3 a = points[static_cast<std::size_t>(t[0])] - centre;
        const Vec3 b = points[static_cast<std::size_t>(t[1])] - centre;
        const Vec3 c = points[static_cast<std::size_t>(t[2])] - centre;
        sum += triple_product(a, b, c);
    }
    return sum / 6;
}

SurfaceFidelity measure_surface_fidelity(const HexMesh& mesh, std::span<const Cell> solid, const TriangleSurface& surface,
                                         const SurfaceFidelityOptions& options) {
    if (options.samples_per_edge < 0)
        throw std::invalid_argument("measure_surface_fidelity: samples_per_edge must be >= 0, got " +
                                    std::to_string(options.samples_per_edge));
    const int m = options.samples_per_edge + 1;  // intervals per edge

    // The solid as a set: each cell counted once in the volume, as in the boundary.
    std::vector<Cell> cells;
    if (solid.empty()) {
        cells.reserve(mesh.cell_count());
        for (Cell c : mesh.cells()) cells.push_back(c);
    } else {
        cells.assign(solid.begin(), solid.end());
        for (Cell c : cells) mesh.require(c);
        std::sort(cells.begin(), cells.end());
        cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    }
    solid = cells;

    SurfaceFidelity out;
    out.mesh_volume = hex_mesh_volume(mesh, solid);
    out.surface_volume = enclosed_volume(surface);
    out.volume_change =
        out.surface_volume != 0 ? (out.mesh_volume - out.surface_volume) / out.surface_volume : std::numeric_limits<double>::quiet_NaN();
    out.diagonal = surface.bounding_box_diagonal();

    const HexSetBoundary boundary = hex_set_boundary(mesh, solid);
    if (boundary.quads.empty()) throw std::invalid_argument("measure_surface_fidelity: the solid has no boundary quads");
    out.boundary_quads = boundary.quads.size();

    // The quads' corners, and the query surface: four triangles per quad around its centre.
    std::vector<std::array<Vec3, 4>> quads;
    quads.reserve(boundary.quads.size());
    std::vector<std::int32_t> point_of(mesh.vertex_slots(), -1);
    std::vector<Vec3> fan_points;
    std::vector<std::array<std::int32_t, 3>> fan_triangles;
    fan_points.reserve(boundary.quads.size() * 2);
    fan_triangles.reserve(boundary.quads.size() * 4);
    for (HalfFace h : boundary.quads) {
        const std::array<Vertex, 4> vertices = mesh.halfface_vertices(h);
        std::array<Vec3, 4> corners;
        std::array<std::int32_t, 4> index;
        for (int k = 0; k < 4; ++k) {
            const Vertex v = vertices[static_cast<std::size_t>(k)];
            corners[static_cast<std::size_t>(k)] = mesh.position(v);
            if (!finite(mesh.position(v)))
                throw std::invalid_argument("measure_surface_fidelity: boundary vertex " + std::to_string(v.idx()) +
                                            " has a non-finite position");
            std::int32_t& slot = point_of[static_cast<std::size_t>(v.idx())];
            if (slot < 0) {
                slot = static_cast<std::int32_t>(fan_points.size());
                fan_points.push_back(mesh.position(v));
            }
            index[static_cast<std::size_t>(k)] = slot;
        }
        const auto centre = static_cast<std::int32_t>(fan_points.size());
        fan_points.push_back(0.25 * (corners[0] + corners[1] + corners[2] + corners[3]));
        for (std::size_t k = 0; k < 4; ++k) fan_triangles.push_back({index[k], index[(k + 1) % 4], centre});
        // The bilinear patch minus the fans' piecewise-linear map of the same parameter square is
        // (st - its interpolant) times the twist p0 - p1 + p2 - p3, and |st - interpolant| <= 1/16.
        out.quad_fan_deviation = std::max(out.quad_fan_deviation, length(corners[0] - corners[1] + corners[2] - corners[3]) / 16);
        quads.push_back(corners);
    }
    Result<TriangleSurface> fans = TriangleSurface::from_triangles(std::move(fan_points), std::move(fan_triangles));
    if (!fans) throw std::invalid_argument("measure_surface_fidelity: " + fans.error().message);

    Accumulator to_surface, to_mesh;
    tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency());
    arena.execute([&] {
        to_surface = measure_quads(quads, surface, m);
        to_mesh = measure_triangles(surface, *fans, m);
    });

    out.mesh_to_surface = to_surface.max;
    out.mesh_to_surface_at = to_surface.at;
    out.mesh_to_surface_bound = to_surface.bound;
    out.mean_mesh_to_surface = to_surface.mean();
    out.mesh_samples = to_surface.samples;
    out.surface_to_mesh = to_mesh.max;
    out.surface_to_mesh_at = to_mesh.at;
    out.surface_to_mesh_bound = to_mesh.bound + out.quad_fan_deviation;
    out.mean_surface_to_mesh = to_mesh.mean();
    out.surface_samples = to_mesh.samples;
    out.hausdorff = std::max(out.mesh_to_surface, out.surface_to_mesh);
    out.hausdorff_bound = std::max(out.mesh_to_surface_bound, out.surface_to_mesh_bound);
    return out;
}

}  // namespace hexsheet
