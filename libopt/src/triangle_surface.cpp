#include "hexsheet/opt/triangle_surface.h"

#include "closest_point_tree.h"
#include "off_file.h"
#include "ply_file.h"
#include "surface_file_checks.h"

// OpenMesh: the IO header before the mesh type, so that the readers are registered with it.
// clang-format off
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
// clang-format on

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <limits>
#include <new>
#include <stdexcept>
#include <utility>

namespace hexsheet {
namespace {

// Double-precision points: OpenMesh's default TriMesh stores floats.
struct OpenMeshTraits : OpenMesh::DefaultTraits {
    using Point = OpenMesh::Vec3d;
    using Normal = OpenMesh::Vec3d;
};
using OpenMeshTriangles = OpenMesh::TriMesh_ArrayKernelT<OpenMeshTraits>;

bool is_finite(const Vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

// A triangle whose area is below this fraction of its longest edge squared is treated as the
// segment of its longest edge: the projection onto its supporting plane is not well defined, and
// the segment is within 1e-12 relative of the triangle anyway.
constexpr double degenerate_area_ratio = 1e-12;

}  // namespace

struct TriangleSurface::Impl {
    std::vector<Vec3> points;
    std::vector<std::array<std::int32_t, 3>> triangles;
    std::vector<Vec3> normals;  // unit, or zero for degenerate triangles
    double diagonal = 0.0;
    double area = 0.0;

    // Every triangle, the degenerate ones as their longest edge, named by their index.
    opt_detail::ClosestPointTree tree;

    Impl(std::vector<Vec3> points_in, std::vector<std::array<std::int32_t, 3>> triangles_in)
        : points(std::move(points_in)), triangles(std::move(triangles_in)) {
        normals.resize(triangles.size());
        std::vector<opt_detail::ClosestPointTree::Primitive> primitives;
        primitives.reserve(triangles.size());
        Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
        Vec3 hi = -lo;
        for (std::size_t t = 0; t < triangles.size(); ++t) {
            const Vec3& a = points[static_cast<std::size_t>(triangles[t][0])];
            const Vec3& b = points[static_cast<std::size_t>(triangles[t][1])];
            const Vec3& c = points[static_cast<std::size_t>(triangles[t][2])];
            for (const Vec3* p : {&a, &b, &c})
                for (int i = 0; i < 3; ++i) {
                    lo[i] = std::min(lo[i], (*p)[i]);
                    hi[i] = std::max(hi[i], (*p)[i]);
                }
            const Vec3 n = cross(b - a, c - a);
            const double twice_area = length(n);
            area += 0.5 * twice_area;
            const double longest_squared = std::max({squared_length(b - a), squared_length(c - b), squared_length(a - c)});
            if (twice_area > degenerate_area_ratio * longest_squared) {
                normals[t] = n / twice_area;
                primitives.push_back({a, b, c, static_cast<std::int32_t>(t), false});
            } else {
                // The longest edge covers a collinear triangle.
                const std::array<std::pair<const Vec3*, const Vec3*>, 3> edges{{{&a, &b}, {&b, &c}, {&c, &a}}};
                const auto longest = *std::max_element(edges.begin(), edges.end(), [](const auto& x, const auto& y) {
                    return squared_length(*x.second - *x.first) < squared_length(*y.second - *y.first);
                });
                primitives.push_back({*longest.first, *longest.second, *longest.second, static_cast<std::int32_t>(t), true});
            }
        }
        if (!triangles.empty()) diagonal = length(hi - lo);
        // Built now: later (const) queries never build anything, which makes them safe to run
        // from several threads.
        tree = opt_detail::ClosestPointTree(std::move(primitives));
    }
    Impl(const Impl&) = delete;
    Impl& operator=(const Impl&) = delete;
};

TriangleSurface::TriangleSurface(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TriangleSurface::TriangleSurface(TriangleSurface&&) noexcept = default;
TriangleSurface& TriangleSurface::operator=(TriangleSurface&&) noexcept = default;
TriangleSurface::~TriangleSurface() = default;

Result<TriangleSurface> TriangleSurface::from_triangles(std::vector<Vec3> points, std::vector<std::array<std::int32_t, 3>> triangles) {
    if (triangles.empty()) return make_error(ErrorCode::invalid, "triangle surface: no triangles");
    for (std::size_t i = 0; i < points.size(); ++i)
        if (!is_finite(points[i]))
            return make_error(ErrorCode::invalid, "triangle surface: point " + std::to_string(i) + " has a non-finite coordinate");
    for (std::size_t t = 0; t < triangles.size(); ++t)
        for (std::int32_t index : triangles[t])
            if (index < 0 || static_cast<std::size_t>(index) >= points.size())
                return make_error(ErrorCode::invalid, "triangle surface: triangle " + std::to_string(t) + " has vertex index " +
                                                          std::to_string(index) + ", out of range for " + std::to_string(points.size()) +
                                                          " points");
    return TriangleSurface(std::make_unique<Impl>(std::move(points), std::move(triangles)));
}

namespace {

struct SurfaceArrays {
    std::vector<Vec3> points;
    std::vector<std::array<std::int32_t, 3>> triangles;
};

// Through OpenMesh, after the checks of surface_file_checks.h. OpenMesh reports only a bool;
// std::bad_alloc while reading is told apart from a refused file.
Result<SurfaceArrays> read_with_openmesh(const std::string& path, const std::string& extension) {
    if (auto message = opt_detail::problem_before_reading(path, extension)) return make_error(ErrorCode::parse, *message);
    OpenMeshTriangles mesh;
    bool read = false;
    try {
        read = OpenMesh::IO::read_mesh(mesh, path);
    } catch (const std::bad_alloc&) {
        return make_error(ErrorCode::io, path + ": not enough memory to read the file");
    }
    if (!read) return make_error(ErrorCode::parse, path + ": OpenMesh could not read the file as " + extension.substr(1));
    // TriMesh has split polygons into triangle fans while reading.
    SurfaceArrays out;
    out.points.reserve(mesh.n_vertices());
    for (auto v : mesh.vertices()) {
        const auto& p = mesh.point(v);
        out.points.push_back({p[0], p[1], p[2]});
    }
    out.triangles.reserve(mesh.n_faces());
    for (auto f : mesh.faces()) {
        std::array<std::int32_t, 3> t{};
        int i = 0;
        for (auto v : f.vertices()) {
            if (i == 3) break;
            t[static_cast<std::size_t>(i++)] = v.idx();
        }
        if (i == 3) out.triangles.push_back(t);
    }
    return out;
}

}  // namespace

Result<TriangleSurface> TriangleSurface::read(const std::string& path) {
    std::string extension = std::filesystem::path(path).extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (extension != ".off" && extension != ".obj" && extension != ".stl" && extension != ".ply")
        return make_error(ErrorCode::unsupported,
                          path + ": unknown surface format '" + extension + "' (expected .off, .obj, .stl or .ply)");
    // OpenMesh only reports a bool; opening the file ourselves first tells a missing or
    // unreadable file apart from one whose content OpenMesh rejects.
    if (!std::ifstream(path, std::ios::binary)) return make_error(ErrorCode::io, path + ": cannot open the file for reading");
    SurfaceArrays arrays;
    // OFF and PLY are read here (off_file.h, ply_file.h); STL and OBJ by OpenMesh.
    if (extension == ".off" || extension == ".ply") {
        opt_detail::SurfaceFile file = extension == ".off" ? opt_detail::read_off(path) : opt_detail::read_ply(path);
        if (file.problem) return make_error(ErrorCode::parse, *file.problem);
        arrays.points = std::move(file.points);
        arrays.triangles = std::move(file.triangles);
    } else {
        auto read = read_with_openmesh(path, extension);
        if (!read.ok()) return read.error();
        arrays = std::move(read.value());
    }
    for (std::size_t v = 0; v < arrays.points.size(); ++v)
        if (!is_finite(arrays.points[v]))
            return make_error(ErrorCode::parse, path + ": vertex " + std::to_string(v) + " has a non-finite coordinate");
    if (arrays.triangles.empty()) return make_error(ErrorCode::parse, path + ": the file holds no triangles");
    return TriangleSurface(std::make_unique<Impl>(std::move(arrays.points), std::move(arrays.triangles)));
}

TriangleSurface TriangleSurface::from_boundary(const HexMesh& mesh) {
    std::vector<Vec3> points(mesh.vertex_slots());
    for (std::size_t i = 0; i < points.size(); ++i) points[i] = mesh.position(Vertex(static_cast<std::int32_t>(i)));
    std::vector<std::array<std::int32_t, 3>> triangles;
    for (Face f : mesh.faces()) {
        if (!mesh.is_boundary(f)) continue;
        const auto q = mesh.halfface_vertices(mesh.boundary_halfface(f));
        for (Vertex v : q)
            if (!is_finite(mesh.position(v)))
                throw std::invalid_argument("TriangleSurface::from_boundary: boundary vertex " + std::to_string(v.idx()) +
                                            " has a non-finite coordinate");
        // Split along the shorter diagonal: the better fit for a non-planar quad (ties: 0-2).
        const double d02 = squared_length(mesh.position(q[2]) - mesh.position(q[0]));
        const double d13 = squared_length(mesh.position(q[3]) - mesh.position(q[1]));
        if (d02 <= d13) {
            triangles.push_back({q[0].idx(), q[1].idx(), q[2].idx()});
            triangles.push_back({q[0].idx(), q[2].idx(), q[3].idx()});
        } else {
            triangles.push_back({q[0].idx(), q[1].idx(), q[3].idx()});
            triangles.push_back({q[1].idx(), q[2].idx(), q[3].idx()});
        }
    }
    return TriangleSurface(std::make_unique<Impl>(std::move(points), std::move(triangles)));
}

SurfacePoint TriangleSurface::closest(const Vec3& p) const { return closest(p, -1); }

SurfacePoint TriangleSurface::closest(const Vec3& p, std::int32_t hint) const {
    // A surface without triangles (from_boundary of an empty mesh) has no closest point. A
    // degenerate triangle wins only when strictly closer, so that a proper triangle beside it
    // gives the normal (ClosestPointTree's rule).
    const opt_detail::ClosestPointTree::Hit hit = impl_->tree.closest(p, hint);
    if (hit.id < 0) return {p, {0, 0, 0}, -1, std::numeric_limits<double>::infinity()};
    return {hit.point, impl_->normals[static_cast<std::size_t>(hit.id)], hit.id, std::sqrt(hit.squared_distance)};
}

std::span<const Vec3> TriangleSurface::points() const { return impl_->points; }
std::span<const std::array<std::int32_t, 3>> TriangleSurface::triangles() const { return impl_->triangles; }
double TriangleSurface::bounding_box_diagonal() const { return impl_->diagonal; }
double TriangleSurface::area() const { return impl_->area; }

}  // namespace hexsheet
