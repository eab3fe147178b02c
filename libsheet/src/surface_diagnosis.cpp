#include "hexsheet/sheet/surface_diagnosis.h"

// CGAL's parallel box intersection is compiled only with CGAL_LINKED_WITH_TBB, which the
// CGAL::TBB_support target would define; libsheet links TBB::tbb itself (privately), so this file
// defines it. Every CGAL template it instantiates in parallel mode takes a callback type local to
// this file, so no other translation unit can hold a differently compiled copy of it.
#ifndef CGAL_LINKED_WITH_TBB
#define CGAL_LINKED_WITH_TBB
#endif

#include <CGAL/Bbox_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "weld_points.h"

namespace hexsheet {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalPoint = Kernel::Point_3;
using CgalTriangle = Kernel::Triangle_3;
using CgalSegment = Kernel::Segment_3;
using Triangle = std::array<std::int32_t, 3>;

// ------------------------------------------------------------------------------------------------
// Diagnosis

class UnionFind {
   public:
    explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), std::uint32_t{0}); }
    std::uint32_t find(std::uint32_t x) {
        while (parent_[x] != x) {
            parent_[x] = parent_[parent_[x]];  // path halving
            x = parent_[x];
        }
        return x;
    }
    void unite(std::uint32_t a, std::uint32_t b) {
        a = find(a);
        b = find(b);
        if (a != b) parent_[std::max(a, b)] = std::min(a, b);
    }

   private:
    std::vector<std::uint32_t> parent_;
};

// Union-find that also keeps, per element, whether it is flipped relative to its root; uniting
// two elements with a required relation that contradicts the known one marks the set.
class ParityUnionFind {
   public:
    explicit ParityUnionFind(std::size_t n) : parent_(n), flip_(n, 0), conflict_(n, 0) {
        std::iota(parent_.begin(), parent_.end(), std::uint32_t{0});
    }
    std::pair<std::uint32_t, std::uint8_t> find(std::uint32_t x) {
        std::uint8_t parity = 0;
        std::uint32_t root = x;
        while (parent_[root] != root) {
            parity ^= flip_[root];
            root = parent_[root];
        }
        // Compress: point every element of the path straight at the root.
        std::uint8_t remaining = parity;
        while (parent_[x] != root && parent_[x] != x) {
            const std::uint32_t next = parent_[x];
            const std::uint8_t step = flip_[x];
            parent_[x] = root;
            flip_[x] = remaining;
            remaining ^= step;
            x = next;
        }
        return {root, parity};
    }
    /// Requires flip(a) ^ flip(b) == relation.
    void unite(std::uint32_t a, std::uint32_t b, std::uint8_t relation) {
        const auto [ra, pa] = find(a);
        const auto [rb, pb] = find(b);
        if (ra == rb) {
            if ((pa ^ pb) != relation) conflict_[ra] = 1;
            return;
        }
        const std::uint32_t keep = std::min(ra, rb), moved = std::max(ra, rb);
        parent_[moved] = keep;
        flip_[moved] = static_cast<std::uint8_t>(pa ^ pb ^ relation);
        conflict_[keep] = static_cast<std::uint8_t>(conflict_[keep] | conflict_[moved]);
    }
    bool conflict(std::uint32_t x) { return conflict_[find(x).first] != 0; }

   private:
    std::vector<std::uint32_t> parent_;
    std::vector<std::uint8_t> flip_;
    std::vector<std::uint8_t> conflict_;
};

bool is_finite(const Vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }
CgalPoint to_cgal(const Vec3& p) { return {p.x, p.y, p.z}; }
bool proper(const Triangle& t) { return t[0] != t[1] && t[1] != t[2] && t[2] != t[0]; }

Triangle sorted(Triangle t) {
    std::sort(t.begin(), t.end());
    return t;
}

using detail::edge_key;
using detail::edge_vertices;
using detail::EdgeSide;

std::size_t corner_of(const std::vector<Triangle>& welded, std::uint32_t t, std::int32_t v) {
    const Triangle& tri = welded[t];
    const std::size_t i = tri[0] == v ? 0 : (tri[1] == v ? 1 : 2);
    return 3 * std::size_t{t} + i;
}

// --- self-intersections ---

using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::uint32_t, CGAL::Box_intersection_d::ID_FROM_BOX_ADDRESS>;

struct CapReached : std::exception {
    const char* what() const noexcept override { return "self-intersection cap reached"; }
};

struct IntersectionSearch {
    std::span<const Vec3> points;
    const std::vector<Triangle>* welded;
    std::size_t cap;
    std::mutex mutex;
    std::vector<std::array<std::int32_t, 2>> pairs;
    std::atomic<std::size_t> count{0};

    CgalPoint point(std::int32_t v) const { return to_cgal(points[static_cast<std::size_t>(v)]); }

    // Mirrors CGAL PMP's do_faces_intersect (self_intersections.h, 5.5), on vertex indices
    // instead of halfedges, so that it works on any soup: a shared edge is an intersection only
    // when the triangles are coplanar and on the same side of it; a shared vertex only when an
    // opposite edge meets the other triangle.
    bool intersect(std::uint32_t a, std::uint32_t b) const {
        const Triangle& ta = (*welded)[a];
        const Triangle& tb = (*welded)[b];
        int shared = 0;
        int a_shared[3] = {0, 0, 0}, b_shared[3] = {0, 0, 0};
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                if (ta[static_cast<std::size_t>(i)] == tb[static_cast<std::size_t>(j)]) {
                    a_shared[i] = 1;
                    b_shared[j] = 1;
                    ++shared;
                }
        if (shared >= 3) return false;  // duplicates: counted as such
        if (shared == 2) {
            int a_third = 0, b_third = 0;
            while (a_shared[a_third]) ++a_third;
            while (b_shared[b_third]) ++b_third;
            const CgalPoint p = point(ta[static_cast<std::size_t>((a_third + 1) % 3)]);
            const CgalPoint q = point(ta[static_cast<std::size_t>((a_third + 2) % 3)]);
            const CgalPoint r = point(ta[static_cast<std::size_t>(a_third)]);
            const CgalPoint s = point(tb[static_cast<std::size_t>(b_third)]);
            return CGAL::coplanar(p, q, r, s) && CGAL::coplanar_orientation(p, q, r, s) == CGAL::POSITIVE;
        }
        const CgalTriangle triangle_a(point(ta[0]), point(ta[1]), point(ta[2]));
        const CgalTriangle triangle_b(point(tb[0]), point(tb[1]), point(tb[2]));
        if (shared == 1) {
            int i = 0, j = 0;
            while (!a_shared[i]) ++i;
            while (!b_shared[j]) ++j;
            const CgalSegment opposite_a(point(ta[static_cast<std::size_t>((i + 1) % 3)]),
                                         point(ta[static_cast<std::size_t>((i + 2) % 3)]));
            const CgalSegment opposite_b(point(tb[static_cast<std::size_t>((j + 1) % 3)]),
                                         point(tb[static_cast<std::size_t>((j + 2) % 3)]));
            return CGAL::do_intersect(triangle_a, opposite_b) || CGAL::do_intersect(triangle_b, opposite_a);
        }
        return CGAL::do_intersect(triangle_a, triangle_b);
    }

    void report(std::uint32_t a, std::uint32_t b) {
        {
            std::lock_guard lock(mutex);
            if (pairs.size() < cap) pairs.push_back({static_cast<std::int32_t>(std::min(a, b)), static_cast<std::int32_t>(std::max(a, b))});
        }
        if (count.fetch_add(1) + 1 >= cap) throw CapReached();
    }
};

// Copied into CGAL's tasks, so it only points at the shared search.
struct IntersectionCallback {
    IntersectionSearch* search;
    void operator()(const Box* a, const Box* b) const {
        if (search->intersect(a->info(), b->info())) search->report(a->info(), b->info());
    }
};

void find_self_intersections(std::span<const Vec3> points, const std::vector<Triangle>& welded, const std::vector<std::uint8_t>& degenerate,
                             const SurfaceDiagnosisOptions& options, SurfaceDiagnosis& out) {
    out.self_intersections_tested = true;
    if (options.max_self_intersecting_pairs == 0) return;
    std::vector<Box> boxes;
    boxes.reserve(welded.size());
    for (std::uint32_t t = 0; t < welded.size(); ++t) {
        // Degenerate triangles are counted already, and CGAL's triangle predicates require proper ones.
        if (degenerate[t]) continue;
        CGAL::Bbox_3 box;
        for (std::int32_t v : welded[t]) {
            const Vec3& p = points[static_cast<std::size_t>(v)];
            box += CGAL::Bbox_3(p.x, p.y, p.z, p.x, p.y, p.z);
        }
        boxes.emplace_back(box, t);
    }
    std::vector<const Box*> box_pointers;
    box_pointers.reserve(boxes.size());
    for (const Box& box : boxes) box_pointers.push_back(&box);
    // In parallel, CGAL splits the range into blocks for its tasks; shuffling balances them (as
    // PMP does). A fixed seed keeps the run reproducible.
    std::shuffle(box_pointers.begin(), box_pointers.end(), std::mt19937(0));

    IntersectionSearch search{points, &welded, options.max_self_intersecting_pairs, {}, {}, {}};
    // Below this many boxes CGAL stops splitting and compares all pairs (PMP's value).
    constexpr std::ptrdiff_t cutoff = 2000;
    try {
        if (tbb::this_task_arena::max_concurrency() >= options.parallel_from_threads)
            CGAL::box_self_intersection_d<CGAL::Parallel_tag>(box_pointers.begin(), box_pointers.end(), IntersectionCallback{&search},
                                                              cutoff);
        else
            CGAL::box_self_intersection_d<CGAL::Sequential_tag>(box_pointers.begin(), box_pointers.end(), IntersectionCallback{&search},
                                                                cutoff);
    } catch (const CapReached&) {
        out.self_intersections_capped = true;
    }
    std::sort(search.pairs.begin(), search.pairs.end());
    out.self_intersecting_pairs = std::min(search.count.load(), options.max_self_intersecting_pairs);
    out.intersecting_pairs = std::move(search.pairs);
}

// --- findings ---

std::string number(double x) {
    std::ostringstream s;
    s.precision(6);
    s << x;
    return s.str();
}
std::string count(std::size_t n, const std::string& singular, const std::string& plural) {
    return std::to_string(n) + " " + (n == 1 ? singular : plural);
}
std::string point_text(const Vec3& p) {
    std::ostringstream s;
    s.precision(6);
    s << '(' << p.x << ", " << p.y << ", " << p.z << ')';
    return s.str();
}
std::string edge_text(const std::array<std::int32_t, 2>& e) {
    return "the edge between vertices " + std::to_string(e[0]) + " and " + std::to_string(e[1]);
}

}  // namespace

SurfaceDiagnosis diagnose_surface(std::span<const Vec3> points, std::span<const std::array<std::int32_t, 3>> triangles,
                                  const SurfaceDiagnosisOptions& options) {
    if (points.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
        throw std::invalid_argument("diagnose_surface: more points than 32-bit indices address");
    // Corners (3 per triangle) are numbered in 32 bits.
    if (triangles.size() > std::numeric_limits<std::uint32_t>::max() / 3)
        throw std::invalid_argument("diagnose_surface: more than " + std::to_string(std::numeric_limits<std::uint32_t>::max() / 3) +
                                    " triangles");
    for (std::size_t i = 0; i < points.size(); ++i)
        if (!is_finite(points[i]))
            throw std::invalid_argument("diagnose_surface: point " + std::to_string(i) + " has a non-finite coordinate");
    for (std::size_t t = 0; t < triangles.size(); ++t)
        for (std::int32_t v : triangles[t])
            if (v < 0 || static_cast<std::size_t>(v) >= points.size())
                throw std::invalid_argument("diagnose_surface: triangle " + std::to_string(t) + " has vertex index " + std::to_string(v) +
                                            ", out of range for " + std::to_string(points.size()) + " points");

    SurfaceDiagnosis d;
    d.vertices = points.size();
    d.triangles = triangles.size();
    const std::size_t n_triangles = triangles.size();

    std::size_t coincident = 0;
    const std::vector<std::int32_t> representative = detail::weld_map(points, coincident);
    d.coincident_vertices = coincident;
    d.coincident_vertices_welded = options.weld_coincident_vertices;
    std::vector<Triangle> welded(triangles.begin(), triangles.end());
    if (options.weld_coincident_vertices)
        for (Triangle& t : welded)
            for (std::int32_t& v : t) v = representative[static_cast<std::size_t>(v)];

    // Geometry: box, area, volume, degeneracy.
    std::vector<std::uint8_t> used(points.size(), 0);
    for (const Triangle& t : triangles)
        for (std::int32_t v : t) used[static_cast<std::size_t>(v)] = 1;
    d.unused_vertices = static_cast<std::size_t>(std::count(used.begin(), used.end(), std::uint8_t{0}));
    if (n_triangles > 0) {
        constexpr double inf = std::numeric_limits<double>::infinity();
        Vec3 lo{inf, inf, inf}, hi{-inf, -inf, -inf};
        for (std::size_t v = 0; v < points.size(); ++v) {
            if (!used[v]) continue;
            for (int i = 0; i < 3; ++i) {
                lo[i] = std::min(lo[i], points[v][i]);
                hi[i] = std::max(hi[i], points[v][i]);
            }
        }
        d.box_min = lo;
        d.box_max = hi;
    }
    const Vec3 centre = 0.5 * (d.box_min + d.box_max);
    std::vector<std::uint8_t> degenerate(n_triangles, 0);
    for (std::size_t t = 0; t < n_triangles; ++t) {
        const Vec3& a = points[static_cast<std::size_t>(triangles[t][0])];
        const Vec3& b = points[static_cast<std::size_t>(triangles[t][1])];
        const Vec3& c = points[static_cast<std::size_t>(triangles[t][2])];
        d.area += 0.5 * length(cross(b - a, c - a));
        d.signed_volume += triple_product(a - centre, b - centre, c - centre) / 6.0;
        if (!proper(welded[t]) || CGAL::collinear(to_cgal(a), to_cgal(b), to_cgal(c))) {
            degenerate[t] = 1;
            if (d.degenerate_triangles++ == 0) d.examples.degenerate_triangle = static_cast<std::int32_t>(t);
        }
    }

    // Duplicates: the same vertex set as an earlier triangle.
    {
        std::vector<std::pair<Triangle, std::uint32_t>> keyed(n_triangles);
        for (std::uint32_t t = 0; t < n_triangles; ++t) keyed[t] = {sorted(welded[t]), t};
        std::sort(keyed.begin(), keyed.end());
        for (std::size_t i = 1; i < keyed.size(); ++i)
            if (keyed[i].first == keyed[i - 1].first) {
                ++d.duplicate_triangles;
                const auto t = static_cast<std::int32_t>(keyed[i].second);
                if (d.examples.duplicate_triangle < 0 || t < d.examples.duplicate_triangle) d.examples.duplicate_triangle = t;
            }
    }

    // Topology, on the triangles with three distinct (welded) vertices.
    const std::vector<EdgeSide> sides = detail::edge_sides(welded);

    UnionFind triangle_components(n_triangles);
    UnionFind corner_fans(3 * n_triangles);
    UnionFind boundary_curves(points.size());
    ParityUnionFind orientation(n_triangles);
    std::vector<std::uint32_t> edge_triangle;  // one triangle of each edge, for the Euler characteristic
    std::vector<std::uint64_t> boundary_keys;
    for (std::size_t begin = 0, end = 0; begin < sides.size(); begin = end) {
        end = begin + 1;
        while (end < sides.size() && sides[end].key == sides[begin].key) ++end;
        edge_triangle.push_back(sides[begin].triangle);
        const std::size_t k = end - begin;
        const auto [u, v] = edge_vertices(sides[begin].key);
        if (k == 1) {
            if (d.boundary_edges++ == 0) d.examples.boundary_edge = {u, v};
            boundary_curves.unite(static_cast<std::uint32_t>(u), static_cast<std::uint32_t>(v));
            boundary_keys.push_back(sides[begin].key);
            continue;
        }
        if (k == 2) {
            const EdgeSide& a = sides[begin];
            const EdgeSide& b = sides[begin + 1];
            // Consistent neighbours run the edge in opposite directions: same flip state.
            const bool same_direction = a.forward == b.forward;
            if (same_direction && d.inconsistent_edges++ == 0) d.examples.inconsistent_edge = {u, v};
            orientation.unite(a.triangle, b.triangle, same_direction ? 1 : 0);
        } else if (d.non_manifold_edges++ == 0) {
            d.examples.non_manifold_edge = {u, v};
            d.examples.non_manifold_edge_triangles = k;
        }
        for (std::size_t i = begin + 1; i < end; ++i) {
            triangle_components.unite(sides[begin].triangle, sides[i].triangle);
            for (std::int32_t w : {u, v})
                corner_fans.unite(static_cast<std::uint32_t>(corner_of(welded, sides[begin].triangle, w)),
                                  static_cast<std::uint32_t>(corner_of(welded, sides[i].triangle, w)));
        }
    }
    {
        std::vector<std::uint8_t> on_boundary_root(points.size(), 0);
        for (std::uint64_t key : boundary_keys) {
            const std::uint32_t root = boundary_curves.find(static_cast<std::uint32_t>(key >> 32));
            if (!on_boundary_root[root]) {
                on_boundary_root[root] = 1;
                ++d.holes;
            }
        }
    }

    // Fans: a vertex whose corners fall into more than one set is pinched.
    {
        std::vector<std::int64_t> first_fan(points.size(), -1);
        std::vector<std::uint8_t> pinched(points.size(), 0);
        for (std::uint32_t t = 0; t < n_triangles; ++t) {
            if (!proper(welded[t])) continue;
            for (std::size_t i = 0; i < 3; ++i) {
                const auto v = static_cast<std::size_t>(welded[t][i]);
                const std::int64_t fan = corner_fans.find(static_cast<std::uint32_t>(3 * std::size_t{t} + i));
                if (first_fan[v] < 0) {
                    first_fan[v] = fan;
                } else if (first_fan[v] != fan && !pinched[v]) {
                    pinched[v] = 1;
                    ++d.non_manifold_vertices;
                    if (d.examples.non_manifold_vertex < 0 || static_cast<std::int32_t>(v) < d.examples.non_manifold_vertex)
                        d.examples.non_manifold_vertex = static_cast<std::int32_t>(v);
                }
            }
        }
    }

    // Components, orientability and the Euler characteristic per component.
    std::vector<std::int64_t> component_of_root(n_triangles, -1);
    std::vector<std::int64_t> chi;  // V - E + F per component
    std::vector<std::uint8_t> non_orientable;
    std::vector<std::int64_t> triangle_component(n_triangles, -1);
    for (std::uint32_t t = 0; t < n_triangles; ++t) {
        if (!proper(welded[t])) continue;
        const std::uint32_t root = triangle_components.find(t);
        if (component_of_root[root] < 0) {
            component_of_root[root] = static_cast<std::int64_t>(chi.size());
            chi.push_back(0);
            non_orientable.push_back(0);
        }
        const auto c = static_cast<std::size_t>(component_of_root[root]);
        triangle_component[t] = static_cast<std::int64_t>(c);
        chi[c] += 1;
        if (orientation.conflict(t)) non_orientable[c] = 1;
    }
    d.components = chi.size();
    d.non_orientable_components = static_cast<std::size_t>(std::count(non_orientable.begin(), non_orientable.end(), std::uint8_t{1}));
    if (d.closed() && d.manifold() && d.non_orientable_components == 0 && d.components > 0) {
        for (std::uint32_t t : edge_triangle) chi[static_cast<std::size_t>(triangle_component[t])] -= 1;
        // Manifold: each vertex is in one fan, so in one component.
        std::vector<std::uint8_t> counted(points.size(), 0);
        for (std::uint32_t t = 0; t < n_triangles; ++t) {
            if (!proper(welded[t])) continue;
            for (std::int32_t v : welded[t])
                if (!counted[static_cast<std::size_t>(v)]) {
                    counted[static_cast<std::size_t>(v)] = 1;
                    chi[static_cast<std::size_t>(triangle_component[t])] += 1;
                }
        }
        int genus = 0;
        for (std::int64_t c : chi) genus += static_cast<int>((2 - c) / 2);
        d.genus = genus;
    }

    if (options.self_intersections) find_self_intersections(points, welded, degenerate, options, d);
    return d;
}

bool SurfaceDiagnosis::meshable() const {
    return closed() && manifold() && inconsistent_edges == 0 && self_intersecting_pairs == 0 && duplicate_triangles == 0;
}

std::vector<std::string> SurfaceDiagnosis::findings() const {
    std::vector<std::string> out;
    if (triangles == 0) {
        out.push_back(count(vertices, "vertex", "vertices") + " and no triangles: nothing to mesh");
        return out;
    }
    out.push_back(count(vertices, "vertex", "vertices") + ", " + count(triangles, "triangle", "triangles") + " in " +
                  count(components, "component", "components") + "; area " + number(area) + ", bounding box " + point_text(box_min) +
                  " to " + point_text(box_max));

    // What stands in the way of meshing.
    if (boundary_edges > 0)
        out.push_back("open: " + count(boundary_edges, "boundary edge", "boundary edges") + " in " + count(holes, "hole", "holes") +
                      " (e.g. " + edge_text(examples.boundary_edge) + ")");
    if (non_manifold_edges > 0)
        out.push_back("non-manifold: " + count(non_manifold_edges, "edge has", "edges have") + " more than two triangles (e.g. " +
                      edge_text(examples.non_manifold_edge) + ", with " + std::to_string(examples.non_manifold_edge_triangles) +
                      " triangles)");
    if (non_manifold_vertices > 0)
        out.push_back("non-manifold: " + count(non_manifold_vertices, "vertex joins", "vertices join") +
                      " fans of triangles that share no edge (e.g. vertex " + std::to_string(examples.non_manifold_vertex) + ")");
    if (inconsistent_edges > 0) {
        std::string s = "inconsistently oriented: on " + count(inconsistent_edges, "edge", "edges") +
                        " both triangles run the same way (e.g. " + edge_text(examples.inconsistent_edge) + ")";
        if (non_orientable_components > 0)
            s += "; " + count(non_orientable_components, "component is", "components are") +
                 " one-sided (like a Moebius strip) and cannot be oriented";
        else
            s += "; reorienting triangles would make it consistent";
        out.push_back(s);
    }
    if (self_intersecting_pairs > 0) {
        const auto& e = intersecting_pairs.front();
        out.push_back(std::string("self-intersecting: ") + (self_intersections_capped ? "at least " : "") +
                      count(self_intersecting_pairs, "pair", "pairs") + " of triangles cross (e.g. triangles " + std::to_string(e[0]) +
                      " and " + std::to_string(e[1]) + ")" + (self_intersections_capped ? "; the search stopped there" : ""));
    }
    if (duplicate_triangles > 0)
        out.push_back(count(duplicate_triangles, "duplicate triangle", "duplicate triangles") +
                      " with the same three vertices as an earlier one (e.g. triangle " + std::to_string(examples.duplicate_triangle) +
                      ")");

    // What the pipeline can live with.
    if (inside_out()) out.push_back("inside out (signed volume " + number(signed_volume) + "): the pipeline flips it");
    if (degenerate_triangles > 0)
        out.push_back(count(degenerate_triangles, "degenerate triangle", "degenerate triangles") + " with zero area (e.g. triangle " +
                      std::to_string(examples.degenerate_triangle) + "): no normal, no inside");
    if (coincident_vertices > 0)
        out.push_back(count(coincident_vertices, "vertex lies", "vertices lie") + " exactly on another" +
                      (coincident_vertices_welded ? "; the diagnosis treats each such group as one vertex" : " (not welded)"));
    if (unused_vertices > 0) out.push_back(count(unused_vertices, "vertex is", "vertices are") + " used by no triangle (ignored)");
    if (!self_intersections_tested) out.push_back("self-intersections not tested");

    // The verdict.
    if (meshable()) {
        out.push_back(std::string("ready to mesh: closed, manifold, consistently oriented") +
                      (genus ? ", genus " + std::to_string(*genus) : std::string()) +
                      (self_intersections_tested ? ", no self-intersections" : ""));
    } else {
        std::vector<std::string> reasons;
        if (!closed()) reasons.push_back("open");
        if (!manifold()) reasons.push_back("non-manifold");
        if (inconsistent_edges > 0) reasons.push_back("inconsistently oriented");
        if (self_intersecting_pairs > 0) reasons.push_back("self-intersecting");
        if (duplicate_triangles > 0) reasons.push_back("duplicate triangles");
        std::string s = "not ready to mesh: ";
        for (std::size_t i = 0; i < reasons.size(); ++i) s += (i ? ", " : "") + reasons[i];
        out.push_back(s);
    }
    return out;
}

void flip_orientation(std::vector<std::array<std::int32_t, 3>>& triangles) {
    for (auto& t : triangles) std::swap(t[1], t[2]);
}

std::size_t orient_consistently(std::span<const Vec3> points, std::vector<std::array<std::int32_t, 3>>& triangles) {
    std::size_t coincident = 0;
    const std::vector<std::int32_t> weld = detail::weld_map(points, coincident);
    const auto n = static_cast<std::uint32_t>(triangles.size());
    std::vector<Triangle> welded(triangles.begin(), triangles.end());
    for (Triangle& t : welded)
        for (std::int32_t& v : t) v = weld[static_cast<std::size_t>(v)];
    const std::vector<EdgeSide> sides = detail::edge_sides(welded);
    ParityUnionFind orientation(n);
    for (std::size_t begin = 0, end = 0; begin < sides.size(); begin = end) {
        end = begin + 1;
        while (end < sides.size() && sides[end].key == sides[begin].key) ++end;
        if (end - begin != 2) continue;  // a boundary or non-manifold edge relates nothing
        const EdgeSide& a = sides[begin];
        const EdgeSide& b = sides[begin + 1];
        orientation.unite(a.triangle, b.triangle, a.forward == b.forward ? 1 : 0);
    }
    // Per component (set), the triangles flipped relative to its root, and all of them.
    std::vector<std::uint32_t> flipped_count(n, 0), count(n, 0);
    std::vector<std::uint32_t> root(n);
    std::vector<std::uint8_t> parity(n);
    for (std::uint32_t t = 0; t < n; ++t) {
        const auto [r, p] = orientation.find(t);
        root[t] = r;
        parity[t] = p;
        ++count[r];
        flipped_count[r] += p;
    }
    std::size_t reversed = 0;
    for (std::uint32_t t = 0; t < n; ++t) {
        const std::uint32_t r = root[t];
        if (orientation.conflict(r)) continue;  // no orientation agrees everywhere: left as it is
        // The orientation most of the component's triangles already have wins.
        const bool majority_flipped = 2 * flipped_count[r] > count[r];
        if ((parity[t] != 0) != majority_flipped) {
            std::swap(triangles[t][1], triangles[t][2]);
            ++reversed;
        }
    }
    return reversed;
}

// ------------------------------------------------------------------------------------------------
// Declared face counts

namespace {

constexpr std::size_t max_line = std::size_t{1} << 20;
constexpr std::size_t max_ply_header = std::size_t{1} << 16;

// A buffered reader that knows the file size, so that skips and declared sizes can be checked
// against what is left instead of trusted.
class FileReader {
   public:
    bool open(const std::string& path) {
        std::error_code error;
        const auto size = std::filesystem::file_size(path, error);
        if (error) return false;
        size_ = size;
        in_.open(path, std::ios::binary);
        return static_cast<bool>(in_);
    }
    std::uintmax_t remaining() const { return size_ - position_; }
    std::uintmax_t size() const { return size_; }

    int get() {
        if (cursor_ == filled_ && !refill()) return -1;
        ++position_;
        return static_cast<unsigned char>(buffer_[cursor_++]);
    }
    bool read(void* out, std::size_t n) {
        auto* bytes = static_cast<char*>(out);
        while (n > 0) {
            if (cursor_ == filled_ && !refill()) return false;
            const std::size_t take = std::min(n, filled_ - cursor_);
            std::memcpy(bytes, buffer_.data() + cursor_, take);
            cursor_ += take;
            position_ += take;
            bytes += take;
            n -= take;
        }
        return true;
    }
    bool skip(std::uintmax_t n) {
        if (n > remaining()) return false;
        const std::size_t in_buffer = filled_ - cursor_;
        if (n <= in_buffer) {
            cursor_ += static_cast<std::size_t>(n);
            position_ += n;
            return true;
        }
        position_ += n;
        cursor_ = filled_ = 0;
        in_.clear();
        in_.seekg(static_cast<std::streamoff>(position_));
        return static_cast<bool>(in_);
    }

    enum class Line { ok, end, bad };
    // A text line without its "\n" or "\r\n". Refuses a NUL byte (not text) and lines longer
    // than max_line; `end` only when nothing was left to read.
    Line line(std::string& out) {
        out.clear();
        int c = get();
        if (c < 0) return Line::end;
        while (c >= 0 && c != '\n') {
            if (c == 0 || out.size() >= max_line) return Line::bad;
            out.push_back(static_cast<char>(c));
            c = get();
        }
        if (!out.empty() && out.back() == '\r') out.pop_back();
        return Line::ok;
    }

   private:
    bool refill() {
        if (!in_) return false;
        in_.read(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
        filled_ = static_cast<std::size_t>(in_.gcount());
        cursor_ = 0;
        return filled_ > 0;
    }

    std::ifstream in_;
    std::uintmax_t size_ = 0;
    std::uintmax_t position_ = 0;
    std::vector<char> buffer_ = std::vector<char>(std::size_t{1} << 16);
    std::size_t cursor_ = 0, filled_ = 0;
};

std::vector<std::string_view> split(std::string_view s) {
    std::vector<std::string_view> tokens;
    std::size_t i = 0;
    while (i < s.size()) {
        while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
        const std::size_t start = i;
        while (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i]))) ++i;
        if (i > start) tokens.push_back(s.substr(start, i - start));
    }
    return tokens;
}

std::string_view strip_comment(std::string_view s) {
    const std::size_t hash = s.find('#');
    return hash == std::string_view::npos ? s : s.substr(0, hash);
}

template <class T>
std::optional<T> parse_number(std::string_view token) {
    T value{};
    const char* begin = token.data();
    if (!token.empty() && token.front() == '+') ++begin;
    const auto [end, error] = std::from_chars(begin, token.data() + token.size(), value);
    if (error != std::errc() || end != token.data() + token.size()) return std::nullopt;
    return value;
}

std::size_t fan_triangles(std::size_t corners) { return corners >= 3 ? corners - 2 : 0; }

// Text lines with comments removed and blank lines skipped.
class OffLines {
   public:
    explicit OffLines(FileReader& reader) : reader_(reader) {}
    // Next non-blank line's tokens; false at the end or on a bad line.
    bool next(std::vector<std::string_view>& tokens) {
        while (true) {
            if (reader_.line(line_) != FileReader::Line::ok) return false;
            tokens = split(strip_comment(line_));
            if (!tokens.empty()) return true;
        }
    }

   private:
    FileReader& reader_;
    std::string line_;
};

// "[ST][C][N][4][n]OFF"; returns whether `n` (a dimension follows) was given.
std::optional<bool> off_keyword(std::string_view token) {
    if (token.size() < 3 || token.substr(token.size() - 3) != "OFF") return std::nullopt;
    std::string_view prefix = token.substr(0, token.size() - 3);
    for (std::string_view part : {"ST", "C", "N", "4"})
        if (prefix.substr(0, part.size()) == part) prefix.remove_prefix(part.size());
    bool dimension = false;
    if (!prefix.empty() && prefix.front() == 'n') {
        dimension = true;
        prefix.remove_prefix(1);
    }
    if (!prefix.empty()) return std::nullopt;
    return dimension;
}

std::optional<DeclaredFaces> read_off(FileReader& reader) {
    OffLines lines(reader);
    std::vector<std::string_view> tokens;
    if (!lines.next(tokens)) return std::nullopt;
    const auto dimension = off_keyword(tokens.front());
    if (!dimension) return std::nullopt;
    std::size_t cursor = 1;
    if (cursor < tokens.size() && tokens[cursor] == "BINARY") return std::nullopt;  // not supported
    // The header numbers may share the keyword's line or follow on later lines; a line's tokens
    // stay valid until the next call to lines.next.
    auto next_number = [&]() -> std::optional<std::size_t> {
        while (cursor >= tokens.size()) {
            if (!lines.next(tokens)) return std::nullopt;
            cursor = 0;
        }
        return parse_number<std::size_t>(tokens[cursor++]);
    };
    if (*dimension && !next_number()) return std::nullopt;
    const auto vertex_count = next_number();
    if (!vertex_count) return std::nullopt;
    const auto face_count = next_number();
    if (!face_count) return std::nullopt;
    // The edge count, if any, is ignored; it ends the header line.

    for (std::size_t v = 0; v < *vertex_count; ++v) {
        if (!lines.next(tokens) || tokens.size() < 3) return std::nullopt;
        for (std::size_t i = 0; i < 3; ++i)
            if (!parse_number<double>(tokens[i])) return std::nullopt;
    }
    DeclaredFaces declared;
    for (std::size_t f = 0; f < *face_count; ++f) {
        if (!lines.next(tokens)) return std::nullopt;
        const auto corners = parse_number<std::size_t>(tokens[0]);
        if (!corners || tokens.size() - 1 < *corners) return std::nullopt;
        for (std::size_t i = 1; i <= *corners; ++i)
            if (!parse_number<long long>(tokens[i])) return std::nullopt;
        ++declared.faces;
        declared.triangles += fan_triangles(*corners);
    }
    return declared;
}

bool obj_keyword(std::string_view keyword) {
    // The statements of the OBJ specification (Wavefront, version 3.0): anything else is not OBJ.
    static constexpr std::string_view known[] = {"v",         "vt",    "vn",    "vp",     "f",        "l",        "p",    "o",
                                                 "g",         "s",     "mg",    "usemtl", "mtllib",   "cstype",   "deg",  "bmat",
                                                 "step",      "curv",  "curv2", "surf",   "parm",     "trim",     "hole", "scrv",
                                                 "sp",        "end",   "con",   "bevel",  "c_interp", "d_interp", "lod",  "shadow_obj",
                                                 "trace_obj", "ctech", "stech", "maplib", "usemap",   "call",     "csh"};
    return std::find(std::begin(known), std::end(known), keyword) != std::end(known);
}

std::optional<DeclaredFaces> read_obj(FileReader& reader) {
    DeclaredFaces declared;
    bool any_statement = false;
    // False when the statement is not OBJ.
    auto statement = [&](std::string_view text) {
        const auto tokens = split(strip_comment(text));
        if (tokens.empty()) return true;
        if (!obj_keyword(tokens.front())) return false;
        any_statement = true;
        if (tokens.front() != "f") return true;
        for (std::size_t i = 1; i < tokens.size(); ++i) {
            // v, v/vt, v//vn or v/vt/vn; negative indices count back from the last vertex.
            const std::string_view index = tokens[i].substr(0, tokens[i].find('/'));
            if (!parse_number<long long>(index)) return false;
        }
        ++declared.faces;
        declared.triangles += fan_triangles(tokens.size() - 1);
        return true;
    };
    std::string line, continued;
    while (true) {
        const auto status = reader.line(line);
        if (status == FileReader::Line::bad) return std::nullopt;
        if (status == FileReader::Line::end) {
            if (!statement(continued)) return std::nullopt;  // a continuation cut off by the end
            break;
        }
        // A backslash at the end of a line continues the statement on the next.
        const bool continues = !line.empty() && line.back() == '\\';
        if (continues) line.pop_back();
        if (continued.size() + line.size() > max_line) return std::nullopt;
        continued += line;
        if (continues) {
            continued += ' ';
            continue;
        }
        if (!statement(continued)) return std::nullopt;
        continued.clear();
    }
    if (!any_statement) return std::nullopt;
    return declared;
}

// Binary when the size matches the count exactly: ASCII files begin with "solid", but some binary
// ones do too, and the size tells them apart.
std::optional<DeclaredFaces> read_stl_binary(FileReader& reader) {
    std::array<unsigned char, 84> head{};
    if (reader.size() < head.size() || !reader.read(head.data(), head.size())) return std::nullopt;
    const std::uint32_t count =
        std::uint32_t{head[80]} | (std::uint32_t{head[81]} << 8) | (std::uint32_t{head[82]} << 16) | (std::uint32_t{head[83]} << 24);
    if (reader.size() != 84 + 50 * std::uintmax_t{count}) return std::nullopt;
    return DeclaredFaces{count, count};
}

// ASCII: "facet" ... "endfacet" blocks inside "solid" ... "endsolid" (one solid or several).
std::optional<DeclaredFaces> read_stl_ascii(FileReader& reader) {
    std::size_t facets = 0, ends = 0;
    bool in_solid = false, saw_solid = false;
    std::string line;
    while (true) {
        const auto status = reader.line(line);
        if (status == FileReader::Line::end) break;
        if (status == FileReader::Line::bad) return std::nullopt;
        const auto tokens = split(line);
        if (tokens.empty()) continue;
        const std::string_view keyword = tokens.front();
        if (keyword == "solid") {
            if (in_solid) return std::nullopt;
            in_solid = saw_solid = true;
        } else if (keyword == "endsolid") {
            if (!in_solid || facets != ends) return std::nullopt;
            in_solid = false;
        } else if (keyword == "facet") {
            if (!in_solid || facets != ends) return std::nullopt;
            ++facets;
        } else if (keyword == "endfacet") {
            if (!in_solid || ends + 1 != facets) return std::nullopt;
            ++ends;
        } else if (!in_solid || (keyword != "outer" && keyword != "endloop" && keyword != "vertex")) {
            return std::nullopt;
        }
    }
    // A file cut short ends inside a solid.
    if (!saw_solid || in_solid) return std::nullopt;
    return DeclaredFaces{facets, facets};
}

// --- PLY ---

enum class PlyType { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

std::optional<PlyType> ply_type(std::string_view name) {
    if (name == "char" || name == "int8") return PlyType::int8;
    if (name == "uchar" || name == "uint8") return PlyType::uint8;
    if (name == "short" || name == "int16") return PlyType::int16;
    if (name == "ushort" || name == "uint16") return PlyType::uint16;
    if (name == "int" || name == "int32") return PlyType::int32;
    if (name == "uint" || name == "uint32") return PlyType::uint32;
    if (name == "float" || name == "float32") return PlyType::float32;
    if (name == "double" || name == "float64") return PlyType::float64;
    return std::nullopt;
}

std::size_t ply_size(PlyType type) {
    switch (type) {
        case PlyType::int8:
        case PlyType::uint8:
            return 1;
        case PlyType::int16:
        case PlyType::uint16:
            return 2;
        case PlyType::int32:
        case PlyType::uint32:
        case PlyType::float32:
            return 4;
        case PlyType::float64:
            return 8;
    }
    return 0;
}

struct PlyProperty {
    bool list = false;
    PlyType type = PlyType::uint8;  // the value, or a list's count
    PlyType item = PlyType::uint8;  // a list's items
    std::string name;
};

struct PlyElement {
    std::string name;
    std::uintmax_t count = 0;
    std::vector<PlyProperty> properties;
};

// A list length read from a binary file: a non-negative integer, whatever its declared type.
std::optional<std::uintmax_t> read_ply_length(FileReader& reader, PlyType type, bool big_endian) {
    std::array<unsigned char, 8> bytes{};
    const std::size_t size = ply_size(type);
    if (size > bytes.size() || !reader.read(bytes.data(), size)) return std::nullopt;
    if (big_endian) std::reverse(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(size));
    auto as = [&](auto value) {
        std::memcpy(&value, bytes.data(), sizeof(value));
        return value;
    };
    double value = 0;
    switch (type) {
        case PlyType::int8:
            value = as(std::int8_t{});
            break;
        case PlyType::uint8:
            value = as(std::uint8_t{});
            break;
        case PlyType::int16:
            value = as(std::int16_t{});
            break;
        case PlyType::uint16:
            value = as(std::uint16_t{});
            break;
        case PlyType::int32:
            value = as(std::int32_t{});
            break;
        case PlyType::uint32:
            value = as(std::uint32_t{});
            break;
        case PlyType::float32:
            value = as(float{});
            break;
        case PlyType::float64:
            value = as(double{});
            break;
    }
    if (!(value >= 0) || value > 1e15 || value != std::floor(value)) return std::nullopt;
    return static_cast<std::uintmax_t>(value);
}

std::optional<DeclaredFaces> read_ply(FileReader& reader) {
    std::string line;
    if (reader.line(line) != FileReader::Line::ok || line != "ply") return std::nullopt;
    enum class Format { ascii, little, big } format = Format::ascii;
    bool have_format = false;
    std::vector<PlyElement> elements;
    while (true) {
        if (reader.size() - reader.remaining() > max_ply_header) return std::nullopt;
        if (reader.line(line) != FileReader::Line::ok) return std::nullopt;
        const auto tokens = split(line);
        if (tokens.empty()) continue;
        const std::string_view keyword = tokens.front();
        if (keyword == "end_header") break;
        if (keyword == "comment" || keyword == "obj_info") continue;
        if (keyword == "format") {
            if (tokens.size() != 3 || have_format) return std::nullopt;
            if (tokens[1] == "ascii")
                format = Format::ascii;
            else if (tokens[1] == "binary_little_endian")
                format = Format::little;
            else if (tokens[1] == "binary_big_endian")
                format = Format::big;
            else
                return std::nullopt;
            have_format = true;
        } else if (keyword == "element") {
            if (tokens.size() != 3) return std::nullopt;
            const auto n = parse_number<std::uintmax_t>(tokens[2]);
            if (!n) return std::nullopt;
            elements.push_back({std::string(tokens[1]), *n, {}});
        } else if (keyword == "property") {
            if (elements.empty()) return std::nullopt;
            PlyProperty property;
            if (tokens.size() == 5 && tokens[1] == "list") {
                const auto count_type = ply_type(tokens[2]), item_type = ply_type(tokens[3]);
                if (!count_type || !item_type) return std::nullopt;
                property = {true, *count_type, *item_type, std::string(tokens[4])};
            } else if (tokens.size() == 3) {
                const auto type = ply_type(tokens[1]);
                if (!type) return std::nullopt;
                property = {false, *type, *type, std::string(tokens[2])};
            } else {
                return std::nullopt;
            }
            elements.back().properties.push_back(std::move(property));
        } else {
            return std::nullopt;
        }
    }
    if (!have_format) return std::nullopt;

    const auto face = std::find_if(elements.begin(), elements.end(), [](const PlyElement& e) { return e.name == "face"; });
    if (face == elements.end()) return DeclaredFaces{};
    std::size_t index_list = face->properties.size();
    for (std::size_t p = 0; p < face->properties.size(); ++p)
        if (face->properties[p].list && (face->properties[p].name == "vertex_indices" || face->properties[p].name == "vertex_index")) {
            index_list = p;
            break;
        }
    if (index_list == face->properties.size())
        for (std::size_t p = 0; p < face->properties.size() && index_list == face->properties.size(); ++p)
            if (face->properties[p].list) index_list = p;
    if (index_list == face->properties.size()) return std::nullopt;

    DeclaredFaces declared;
    declared.faces = static_cast<std::size_t>(face->count);
    const auto face_index = static_cast<std::size_t>(face - elements.begin());

    if (format == Format::ascii) {
        std::vector<std::string_view> tokens;
        std::size_t cursor = 0;
        auto next_token = [&]() -> std::optional<std::string_view> {
            while (cursor >= tokens.size()) {
                if (reader.line(line) != FileReader::Line::ok) return std::nullopt;
                tokens = split(line);
                cursor = 0;
            }
            return tokens[cursor++];
        };
        for (std::size_t e = 0; e <= face_index; ++e) {
            const PlyElement& element = elements[e];
            if (element.properties.empty()) continue;  // consumes nothing, however many records
            // Every record takes at least one token, so this loop ends with the file.
            for (std::uintmax_t r = 0; r < element.count; ++r)
                for (std::size_t p = 0; p < element.properties.size(); ++p) {
                    const auto token = next_token();
                    if (!token || !parse_number<double>(*token)) return std::nullopt;
                    if (!element.properties[p].list) continue;
                    const auto length = parse_number<std::uintmax_t>(*token);
                    if (!length) return std::nullopt;
                    for (std::uintmax_t i = 0; i < *length; ++i) {
                        const auto item = next_token();
                        if (!item || !parse_number<double>(*item)) return std::nullopt;
                    }
                    if (e == face_index && p == index_list) declared.triangles += fan_triangles(static_cast<std::size_t>(*length));
                }
        }
        return declared;
    }

    const bool big_endian = format == Format::big;
    for (std::size_t e = 0; e <= face_index; ++e) {
        const PlyElement& element = elements[e];
        const bool has_list =
            std::any_of(element.properties.begin(), element.properties.end(), [](const PlyProperty& p) { return p.list; });
        if (!has_list) {
            std::uintmax_t record = 0;
            for (const PlyProperty& p : element.properties) record += ply_size(p.type);
            if (record > 0 && element.count > reader.remaining() / record) return std::nullopt;
            if (!reader.skip(record * element.count)) return std::nullopt;
            continue;
        }
        // Every record reads at least one list length, so this loop ends with the file.
        for (std::uintmax_t r = 0; r < element.count; ++r)
            for (std::size_t p = 0; p < element.properties.size(); ++p) {
                const PlyProperty& property = element.properties[p];
                if (!property.list) {
                    if (!reader.skip(ply_size(property.type))) return std::nullopt;
                    continue;
                }
                const auto length = read_ply_length(reader, property.type, big_endian);
                if (!length || *length > reader.remaining() / ply_size(property.item)) return std::nullopt;
                if (!reader.skip(*length * ply_size(property.item))) return std::nullopt;
                if (e == face_index && p == index_list) declared.triangles += fan_triangles(static_cast<std::size_t>(*length));
            }
    }
    return declared;
}

std::string lower_extension(const std::string& path) {
    std::string extension = std::filesystem::path(path).extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return extension;
}

}  // namespace

std::optional<DeclaredFaces> declared_faces(const std::string& path) {
    // Nothing here should throw on garbage, but an allocation failure or a filesystem error
    // must not escape as a crash of the caller either.
    try {
        const std::string extension = lower_extension(path);
        FileReader reader;
        if (extension != ".off" && extension != ".obj" && extension != ".stl" && extension != ".ply") return std::nullopt;
        if (!reader.open(path)) return std::nullopt;
        if (extension == ".off") return read_off(reader);
        if (extension == ".obj") return read_obj(reader);
        if (extension == ".ply") return read_ply(reader);
        if (const auto binary = read_stl_binary(reader)) return binary;
        FileReader text;
        if (!text.open(path)) return std::nullopt;
        return read_stl_ascii(text);
    } catch (const std::exception&) {
        return std::nullopt;
    }
}

std::optional<std::size_t> declared_face_count(const std::string& path) {
    const auto declared = declared_faces(path);
    if (!declared) return std::nullopt;
    return declared->faces;
}

}  // namespace hexsheet
