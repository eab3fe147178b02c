// Surface diagnosis: what is wrong with a triangle surface, in plain words, before the
// surface -> hex pipeline meshes it.
//
// One pass over the triangles counts what a mesher cares about: zero-area and repeated
// triangles, boundary edges and holes, non-manifold edges and vertices, edges whose two
// triangles disagree on orientation, connected components, the genus, self-intersections
// (through CGAL's box intersection and exact predicates), the signed volume (inside out?), the
// area and the bounding box. `findings()` turns the counts into one sentence each, which is what
// `hexsheet mesh SURFACE` prints before it refuses a surface it cannot mesh.
//
// Coincident vertices. Unwelded files (STL, most of all) repeat a vertex once per triangle, and
// OpenMesh (9.0, which TriangleSurface::read uses) does not drop a face it cannot add (a third
// face on an edge, one that reverses its neighbour): it gives that face three new copies of its
// vertices. Diagnosed by index, either would look like a heap of open, touching patches. So by
// default the diagnosis treats vertices at exactly the same position as one vertex (it welds them)
// and says how many it welded; the counts then describe the surface the file meant.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "hexsheet/hex/vec3.h"

namespace hexsheet {

struct SurfaceDiagnosisOptions {
    /// Look for pairs of triangles that intersect other than along a shared edge or vertex
    /// (CGAL box intersection, then exact predicates; O(T log T), parallel through TBB).
    bool self_intersections = true;
    /// Stop looking after this many intersecting pairs (a badly broken surface can have
    /// millions); SurfaceDiagnosis::self_intersections_capped then says the count is a floor.
    std::size_t max_self_intersecting_pairs = 1000;
    /// Search in parallel (CGAL's Parallel_tag, through TBB) when the current task arena has at
    /// least this many threads; 0 always, a huge value never. CGAL's parallel box intersection
    /// does about twice the work of the sequential one (it intersects four copies of the range,
    /// split four ways: 16 sub-searches), so it only pays from three or four threads: on bunny00
    /// (75k triangles) CGAL's own PMP::self_intersections takes 0.12 s sequential and 0.25 s of
    /// CPU in parallel mode. The pairs found are the same either way (below the cap).
    int parallel_from_threads = 4;
    /// Treat vertices at exactly the same position as one (see the file comment). With false,
    /// vertices are what the indices say.
    bool weld_coincident_vertices = true;
};

/// The counts. "Vertex" means a welded vertex when SurfaceDiagnosisOptions::weld_coincident_vertices
/// is set (the default), except in `vertices`, which counts the points given.
struct SurfaceDiagnosis {
    std::size_t vertices = 0;   ///< points given
    std::size_t triangles = 0;  ///< triangles given
    /// Points at exactly the position of an earlier point (welded into it unless the option is off).
    std::size_t coincident_vertices = 0;
    bool coincident_vertices_welded = false;  ///< SurfaceDiagnosisOptions::weld_coincident_vertices was set
    /// Points no triangle uses (harmless; not counted in components or genus).
    std::size_t unused_vertices = 0;
    /// Triangles of zero area: a repeated vertex, or three collinear points (exact predicate).
    /// A triangle with a repeated vertex has no edges and takes no part in the topology below;
    /// one with three distinct collinear vertices does (it is a sliver, but it connects).
    std::size_t degenerate_triangles = 0;
    /// Triangles with the same three vertices as an earlier triangle (either orientation). They
    /// take part in the topology (so a duplicate in a closed surface also makes its edges
    /// non-manifold), but not in self-intersections: a pair of duplicates is counted here only.
    std::size_t duplicate_triangles = 0;
    std::size_t boundary_edges = 0;  ///< edges with exactly one triangle
    /// Boundary curves: connected components of the boundary edges (for a manifold surface, the
    /// boundary loops; two holes pinched at one vertex count as one).
    std::size_t holes = 0;
    std::size_t non_manifold_edges = 0;  ///< edges with more than two triangles
    /// Vertices whose triangles fall into more than one fan (edge-connected through the vertex):
    /// two cones touching at their tips, or a surface pinched to a point. A vertex on a
    /// non-manifold edge is counted through that edge, not here.
    std::size_t non_manifold_vertices = 0;
    /// Edges with two triangles that both traverse the edge in the same direction.
    std::size_t inconsistent_edges = 0;
    /// Components that no choice of triangle orientations makes consistent across their
    /// two-triangle edges (a Moebius strip, a Klein bottle). The rest can be reoriented.
    std::size_t non_orientable_components = 0;
    /// Edge-connected components of the triangles that have three distinct vertices.
    std::size_t components = 0;
    /// When closed, manifold and orientable: sum over components of (2 - chi)/2.
    std::optional<int> genus;
    /// Pairs of triangles that intersect other than along a shared edge or vertex (triangles
    /// sharing an edge intersect when they are coplanar and overlap; sharing a vertex, when one
    /// meets the other beyond it). Degenerate triangles and duplicate pairs are left out (they are
    /// counted above). Zero when SurfaceDiagnosisOptions::self_intersections is off.
    std::size_t self_intersecting_pairs = 0;
    /// True when the search stopped at SurfaceDiagnosisOptions::max_self_intersecting_pairs, so
    /// `self_intersecting_pairs` is a floor.
    bool self_intersections_capped = false;
    /// True when the self-intersection test ran.
    bool self_intersections_tested = false;
    /// The intersecting pairs found (triangle indices, smaller first, sorted), at most the cap.
    std::vector<std::array<std::int32_t, 2>> intersecting_pairs;
    /// Sum over triangles of the signed volume of the tetrahedron (apex, triangle), apex at the
    /// centre of the bounding box (for a closed surface the apex does not matter, and the centre
    /// keeps rounding small). Positive when a closed, consistently oriented surface faces out.
    double signed_volume = 0;
    double area = 0;  ///< sum of triangle areas
    /// Bounding box of the points the triangles use (zero when there are no triangles).
    Vec3 box_min, box_max;

    /// An example of each problem, for the findings (-1: none): a triangle index, or the two
    /// vertex indices of an edge (the first point at the welded position), or a vertex index.
    struct Examples {
        std::int32_t degenerate_triangle = -1;
        std::int32_t duplicate_triangle = -1;
        std::array<std::int32_t, 2> boundary_edge{-1, -1};
        std::array<std::int32_t, 2> non_manifold_edge{-1, -1};
        std::size_t non_manifold_edge_triangles = 0;  ///< how many triangles that edge has
        std::int32_t non_manifold_vertex = -1;
        std::array<std::int32_t, 2> inconsistent_edge{-1, -1};
    } examples;

    /// No boundary edges, and at least one triangle.
    bool closed() const { return triangles > 0 && boundary_edges == 0; }
    /// No non-manifold edges and no non-manifold vertices.
    bool manifold() const { return non_manifold_edges == 0 && non_manifold_vertices == 0; }
    /// Closed, manifold and consistently oriented, with a negative signed volume.
    bool inside_out() const { return closed() && manifold() && inconsistent_edges == 0 && signed_volume < 0; }
    /// True when nothing stands in the way of meshing: closed, manifold, consistently oriented (or
    /// inside out, which is flipped), no self-intersections (when tested), no degenerate or
    /// duplicate triangles.
    bool meshable() const;

    /// One sentence per finding, problems first, e.g. "open: 12 boundary edges in 2 holes (one
    /// is the edge between vertices 4 and 9)", "inside out (signed volume -3.2): the pipeline
    /// flips it". Empty findings never happen: a sound surface gets one line saying so, with its
    /// size, components and genus.
    std::vector<std::string> findings() const;
};

/// Diagnoses a triangle surface.
/// @param[in] points     vertex positions, finite
/// @param[in] triangles  vertex indices into `points`, three per triangle
/// @param[in] options    what to test (self-intersections, welding)
/// @return the counts; see SurfaceDiagnosis.
/// @throws std::invalid_argument on an index out of range or a non-finite coordinate (naming it).
/// Cost: O(T log T + V log V) time, O(T + V) memory; the self-intersection test dominates. On
/// bunny00 (75k triangles, one core): about 0.06 s without it, 0.2 s with it.
SurfaceDiagnosis diagnose_surface(std::span<const Vec3> points, std::span<const std::array<std::int32_t, 3>> triangles,
                                  const SurfaceDiagnosisOptions& options = {});

/// Reverses every triangle (for an inside-out surface): (a, b, c) becomes (a, c, b).
void flip_orientation(std::vector<std::array<std::int32_t, 3>>& triangles);

/// Makes the triangles agree on their orientation across every edge exactly two triangles share
/// (vertices welded by position): in each part connected through such edges, the triangles that
/// disagree with the orientation most of the part has are reversed. A part no orientation makes
/// consistent (a Moebius strip) is left as it is. Whether a component faces out is not decided
/// here (a cavity's shell faces in). Returns how many triangles were reversed.
std::size_t orient_consistently(std::span<const Vec3> points, std::vector<std::array<std::int32_t, 3>>& triangles);

/// What a surface file declares about its faces, read without OpenMesh.
struct DeclaredFaces {
    std::size_t faces = 0;      ///< faces (polygons) as the file declares them
    std::size_t triangles = 0;  ///< those faces split into fans (a k-gon gives k - 2; fewer than 3 corners give 0)
};

/// Reads the faces a file declares: OFF header count (ASCII OFF; binary OFF gives nullopt), PLY
/// "element face N", STL binary count or ASCII "facet" blocks, OBJ "f" lines; by extension
/// (.off, .ply, .stl, .obj, any case). The file must hold every face it declares, so a truncated
/// file gives nullopt, like an unreadable, unknown or malformed one (OBJ has no counts and no end
/// marker, so a cut at a line break goes unnoticed there; an OBJ statement that is not in the OBJ
/// specification, or a file with no statement at all, is refused). Comparing `triangles` with
/// what the reader kept tells faces it dropped (OpenMesh drops faces with a repeated vertex or an
/// index out of range) from polygons it split.
/// Never crashes or hangs on garbage: reading is streamed (lines of at most 1 MiB, a PLY header of
/// at most 64 KiB), and every loop consumes input or is bounded by the file size.
/// Cost: one pass over the file (PLY and OFF stop after the faces).
std::optional<DeclaredFaces> declared_faces(const std::string& path);

/// declared_faces(path)->faces: how many faces the file declares, or nullopt.
std::optional<std::size_t> declared_face_count(const std::string& path);

}  // namespace hexsheet
