#include "hexsheet/opt/vertex_constraints.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>

namespace hexsheet {
namespace {

constexpr std::size_t role_index(VertexRole r) { return static_cast<std::size_t>(r); }
std::size_t slot(Vertex v) { return static_cast<std::size_t>(v.idx()); }

// The unit outward normal of a boundary face, from the cross product of its diagonals (exact for a
// planar quad, the usual average for a warped one); nullopt if that vanishes.
std::optional<Vec3> outward_unit_normal(const HexMesh& mesh, Face f) {
    const auto q = mesh.halfface_vertices(mesh.boundary_halfface(f));
    const Vec3 n = cross(mesh.position(q[2]) - mesh.position(q[0]), mesh.position(q[3]) - mesh.position(q[1]));
    const double len = length(n);
    if (!(len > 0.0) || !std::isfinite(len)) return std::nullopt;
    return n / len;
}

// A boundary edge is a feature when its two boundary faces bend by more than the threshold. An
// edge with another number of boundary faces (a non-manifold place of the boundary) or with a
// degenerate face has no well-defined bend and is a feature, so that its vertices are held or
// slide only along it rather than across it.
bool is_feature_edge(const HexMesh& mesh, Edge e, double cos_threshold) {
    std::array<Vec3, 2> normals;
    int boundary_faces = 0;
    for (Face f : mesh.edge_faces(e)) {
        if (!mesh.is_boundary(f)) continue;
        if (boundary_faces == 2) return true;
        const auto n = outward_unit_normal(mesh, f);
        if (!n) return true;
        normals[static_cast<std::size_t>(boundary_faces++)] = *n;
    }
    if (boundary_faces != 2) return true;
    return dot(normals[0], normals[1]) < cos_threshold;
}

Vertex other_end(const HexMesh& mesh, Edge e, Vertex v) {
    const auto& ends = mesh.edge_vertices(e);
    return ends[0] == v ? ends[1] : ends[0];
}

// Nonzero entries of a numeric vertex property set `fixed`. Errors if the property exists with
// another element type.
Status apply_fixed_property(const HexMesh& mesh, const std::string& name, std::vector<std::uint8_t>& fixed) {
    if (name.empty() || !mesh.vertex_properties().contains(name)) return Ok{};
    auto mark = [&](const auto& property) {
        for (Vertex v : mesh.vertices())
            if (property[v] != 0) fixed[slot(v)] = 1;
    };
    if (auto p = mesh.find_property<Vertex, std::uint8_t>(name)) {
        mark(*p);
    } else if (auto p = mesh.find_property<Vertex, int>(name)) {
        mark(*p);
    } else if (auto p = mesh.find_property<Vertex, double>(name)) {
        mark(*p);
    } else {
        return make_error(ErrorCode::invalid, "make_constraints: vertex property '" + name +
                                                  "' is not of type uint8, int or double, so it cannot mark fixed vertices");
    }
    return Ok{};
}

}  // namespace

std::size_t VertexConstraints::count(VertexRole r) const { return counts_[role_index(r)]; }

Vec3 VertexConstraints::project(Vertex v, const Vec3& p, Vec3* tangent_normal) const {
    if (!v.is_valid() || slot(v) >= roles_.size())
        throw std::invalid_argument("VertexConstraints::project: vertex " + std::to_string(v.idx()) + " is out of range");
    Vec3 direction{0, 0, 0};
    Vec3 result = p;
    switch (roles_[slot(v)]) {
        case VertexRole::free:
            break;
        case VertexRole::fixed:
            result = fixed_positions_[slot(v)];
            break;
        case VertexRole::surface: {
            std::atomic_ref<std::int32_t> hint(hints_[slot(v)]);
            const SurfacePoint s = surface_->closest(p, hint.load(std::memory_order_relaxed));
            hint.store(s.triangle, std::memory_order_relaxed);
            result = s.point;
            direction = s.normal;
            break;
        }
        case VertexRole::curve: {
            const auto row = static_cast<std::size_t>(curve_of_vertex_[slot(v)]);
            double best = std::numeric_limits<double>::infinity();
            for (auto i = static_cast<std::size_t>(curve_start_[row]); i < static_cast<std::size_t>(curve_start_[row + 1]); ++i) {
                const auto& [a, b] = curve_segments_[i];
                const Vec3 ab = b - a;
                const double ab2 = squared_length(ab);
                const double t = ab2 > 0.0 ? std::clamp(dot(p - a, ab) / ab2, 0.0, 1.0) : 0.0;
                const Vec3 q = a + t * ab;
                const double d2 = squared_length(p - q);
                if (d2 < best) {
                    best = d2;
                    result = q;
                    direction = ab2 > 0.0 ? ab / std::sqrt(ab2) : Vec3{0, 0, 0};
                }
            }
            break;
        }
    }
    if (tangent_normal) *tangent_normal = direction;
    return result;
}

void VertexConstraints::set_role(Vertex v, VertexRole r, std::span<const std::array<Vec3, 2>> curve_segments) {
    if (!v.is_valid() || slot(v) >= roles_.size() || !live_[slot(v)])
        throw std::invalid_argument("VertexConstraints::set_role: vertex " + std::to_string(v.idx()) + " is not a live vertex");
    if (r == VertexRole::curve && curve_segments.empty())
        throw std::invalid_argument("VertexConstraints::set_role: a curve role needs at least one segment");
    if (r == VertexRole::surface && surface_ == nullptr)
        throw std::invalid_argument(
            "VertexConstraints::set_role: a surface role needs a surface (make the constraints with BoundaryMode::surface)");
    --counts_[role_index(roles_[slot(v)])];
    ++counts_[role_index(r)];
    roles_[slot(v)] = r;
    curve_of_vertex_[slot(v)] = -1;
    if (!keep_covering_.empty()) keep_covering_[slot(v)] = 0;
    if (r == VertexRole::curve) {
        // A new row at the end; the vertex's old row, if any, stays as unused storage.
        curve_segments_.insert(curve_segments_.end(), curve_segments.begin(), curve_segments.end());
        curve_of_vertex_[slot(v)] = static_cast<std::int32_t>(curve_start_.size() - 1);
        curve_start_.push_back(static_cast<std::int32_t>(curve_segments_.size()));
    }
}

void VertexConstraints::keep_covering(Vertex v) {
    if (!v.is_valid() || slot(v) >= roles_.size() || !live_[slot(v)])
        throw std::invalid_argument("VertexConstraints::keep_covering: vertex " + std::to_string(v.idx()) + " is not a live vertex");
    if (keep_covering_.empty()) keep_covering_.assign(roles_.size(), 0);
    keep_covering_[slot(v)] = 1;
}

void VertexConstraints::tether_surface_vertices(const HexMesh& mesh, double weight, double free_radius) {
    if (!(weight >= 0.0)) throw std::invalid_argument("VertexConstraints::tether_surface_vertices: the weight must be >= 0");
    if (!(free_radius >= 0.0)) throw std::invalid_argument("VertexConstraints::tether_surface_vertices: the free radius must be >= 0");
    if (mesh.vertex_slots() != roles_.size())
        throw std::invalid_argument("VertexConstraints::tether_surface_vertices: the mesh has " + std::to_string(mesh.vertex_slots()) +
                                    " vertex slots, the constraints " + std::to_string(roles_.size()));
    tether_weight_ = weight;
    tether_free_radius_ = free_radius;
    anchors_.assign(roles_.size(), Vec3{});
    for (Vertex v : mesh.vertices()) anchors_[slot(v)] = mesh.position(v);
}

void VertexConstraints::cover_surface(const HexMesh& mesh, std::vector<std::array<Vertex, 4>> quads, double weight, double tolerance,
                                      double reach) {
    if (!(weight >= 0.0)) throw std::invalid_argument("VertexConstraints::cover_surface: the weight must be >= 0");
    if (!(tolerance >= 0.0)) throw std::invalid_argument("VertexConstraints::cover_surface: the tolerance must be >= 0");
    if (!(reach > 0.0)) throw std::invalid_argument("VertexConstraints::cover_surface: the reach must be > 0");
    if (!surface_) throw std::invalid_argument("VertexConstraints::cover_surface: the constraints have no surface");
    for (const auto& q : quads)
        for (Vertex v : q)
            if (!mesh.is_live(v) || slot(v) >= live_.size() || !live_[slot(v)])
                throw std::invalid_argument("VertexConstraints::cover_surface: quad vertex " + std::to_string(v.idx()) + " is not live");
    coverage_quads_ = std::move(quads);
    coverage_weight_ = weight;
    coverage_tolerance_ = tolerance;
    coverage_reach_ = reach;
}

Result<VertexConstraints> make_constraints(const HexMesh& mesh, const ConstraintOptions& options) {
    const std::size_t slots = mesh.vertex_slots();
    VertexConstraints c;
    c.roles_.assign(slots, VertexRole::free);
    c.live_.assign(slots, 0);
    c.curve_of_vertex_.assign(slots, -1);
    c.hints_.assign(slots, -1);
    c.curve_start_.assign(1, 0);
    c.fixed_positions_ = mesh.positions().raw();
    for (Vertex v : mesh.vertices()) c.live_[slot(v)] = 1;

    std::vector<std::uint8_t> held(slots, 0);
    for (std::size_t i = 0; i < options.fixed.size(); ++i) {
        const Vertex v = options.fixed[i];
        if (!mesh.is_live(v))
            return make_error(ErrorCode::invalid, "make_constraints: fixed[" + std::to_string(i) + "] = vertex " + std::to_string(v.idx()) +
                                                      " is not a live vertex of the mesh (" + std::to_string(slots) + " slots)");
        held[slot(v)] = 1;
    }
    if (Status s = apply_fixed_property(mesh, options.fixed_property, held); !s) return s.error();

    if (options.boundary == BoundaryMode::surface) {
        if (options.surface) {
            c.surface_ = options.surface;
        } else {
            bool has_boundary = false;
            for (Face f : mesh.faces()) has_boundary = has_boundary || mesh.is_boundary(f);
            if (!has_boundary)
                return make_error(
                    ErrorCode::invalid,
                    "make_constraints: BoundaryMode::surface without a surface, and the mesh has no boundary faces to slide on");
            c.own_surface_ = std::make_shared<const TriangleSurface>(TriangleSurface::from_boundary(mesh));
            c.surface_ = c.own_surface_.get();
        }
    }

    for (Vertex v : mesh.vertices()) {
        if (!mesh.is_boundary(v)) continue;
        switch (options.boundary) {
            case BoundaryMode::fixed:
                c.roles_[slot(v)] = VertexRole::fixed;
                break;
            case BoundaryMode::surface:
                c.roles_[slot(v)] = VertexRole::surface;
                break;
            case BoundaryMode::free:
                break;
        }
    }

    if (options.boundary == BoundaryMode::surface && options.feature_angle_degrees > 0.0) {
        const double cos_threshold = std::cos(options.feature_angle_degrees * std::numbers::pi / 180.0);
        std::vector<std::uint8_t> feature(mesh.edge_slots(), 0);
        std::vector<std::int32_t> feature_valence(slots, 0);
        for (Edge e : mesh.edges()) {
            if (!mesh.is_boundary(e) || !is_feature_edge(mesh, e, cos_threshold)) continue;
            feature[static_cast<std::size_t>(e.idx())] = 1;
            for (Vertex v : mesh.edge_vertices(e)) ++feature_valence[slot(v)];
        }
        auto is_feature = [&](Edge e) { return feature[static_cast<std::size_t>(e.idx())] != 0; };
        auto other_feature_edge = [&](Vertex v, Edge not_this) {
            for (Edge e : mesh.vertex_edges(v))
                if (e != not_this && is_feature(e)) return e;
            return Edge();
        };
        constexpr int reach = 3;  // edges along the curve on each side of a curve vertex
        std::vector<Edge> row_edges;
        for (Vertex v : mesh.vertices()) {
            const std::int32_t valence = feature_valence[slot(v)];
            if (valence == 0) continue;
            if (valence != 2) {
                c.roles_[slot(v)] = VertexRole::fixed;  // a corner, or the end of a feature line
                continue;
            }
            c.roles_[slot(v)] = VertexRole::curve;
            row_edges.clear();
            const Edge first = other_feature_edge(v, Edge());
            for (Edge start : {first, other_feature_edge(v, first)}) {
                Vertex from = v;
                Edge e = start;
                for (int step = 0; step < reach && e.is_valid(); ++step) {
                    // A short closed curve is met again from the other side: add each edge once.
                    if (std::find(row_edges.begin(), row_edges.end(), e) != row_edges.end()) break;
                    row_edges.push_back(e);
                    const Vertex to = other_end(mesh, e, from);
                    c.curve_segments_.push_back({mesh.position(from), mesh.position(to)});
                    if (to == v || feature_valence[slot(to)] != 2) break;
                    e = other_feature_edge(to, e);
                    from = to;
                }
            }
            c.curve_of_vertex_[slot(v)] = static_cast<std::int32_t>(c.curve_start_.size() - 1);
            c.curve_start_.push_back(static_cast<std::int32_t>(c.curve_segments_.size()));
        }
    }

    for (std::size_t i = 0; i < slots; ++i)
        if (held[i]) {
            c.roles_[i] = VertexRole::fixed;
            c.curve_of_vertex_[i] = -1;
        }
    for (std::size_t i = 0; i < slots; ++i)
        if (c.live_[i]) ++c.counts_[role_index(c.roles_[i])];
    return c;
}

}  // namespace hexsheet
