// A closed or open triangle surface that mesh vertices slide on: closest-point queries through a
// bounding-box tree (our own, private: libopt/src/closest_point_tree.h), reading through OpenMesh
// (OFF, OBJ, STL, PLY).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "hexsheet/hex/mesh.h"
#include "hexsheet/hex/result.h"
#include "hexsheet/hex/vec3.h"

namespace hexsheet {

/// The closest point of a surface to a query point.
struct SurfacePoint {
    Vec3 point;                 ///< the closest point on the surface
    Vec3 normal;                ///< unit normal of the triangle holding it (its winding's side)
    std::int32_t triangle = -1; ///< index of that triangle
    double distance = 0.0;      ///< |query - point|
};

/// An immutable triangle surface with fast closest-point queries. Construction builds the search
/// tree (O(T log T)); queries are O(log T) on average and safe to run from several threads.
class TriangleSurface {
public:
    /// Reads OFF, OBJ, STL or PLY (by extension, through OpenMesh). Errors name the file and say
    /// what is wrong (unreadable, no triangles, a face that is not a triangle is split, NaN
    /// coordinates are refused).
    static Result<TriangleSurface> read(const std::string& path);

    /// From arrays. Errors: an index out of range, a non-finite coordinate, no triangles.
    /// Degenerate (zero-area) triangles are kept for distance but never give a normal.
    static Result<TriangleSurface> from_triangles(std::vector<Vec3> points, std::vector<std::array<std::int32_t, 3>> triangles);

    /// The boundary quads of a hex mesh, each split into two triangles (the mesh's own surface,
    /// for sliding boundary vertices when no other surface is given). Vertex i of the result is
    /// vertex slot i of the mesh, so slots of deleted or interior vertices are unused points.
    static TriangleSurface from_boundary(const HexMesh& mesh);

    TriangleSurface(TriangleSurface&&) noexcept;
    TriangleSurface& operator=(TriangleSurface&&) noexcept;
    ~TriangleSurface();

    /// The closest point of the surface to p.
    SurfacePoint closest(const Vec3& p) const;
    /// The same, searched from triangle `hint` (an earlier answer for a point near p): its
    /// closest point to p bounds the search, so a point that moved a little is found after a few
    /// tree nodes. The answer is a closest point whatever the hint (-1 or out of range: none);
    /// where several triangles are equally close (p's closest point on their common edge or
    /// corner) it may name another of them than closest(p).
    SurfacePoint closest(const Vec3& p, std::int32_t hint) const;

    std::span<const Vec3> points() const;
    std::span<const std::array<std::int32_t, 3>> triangles() const;
    /// Length of the diagonal of the axis-aligned bounding box of the triangles' points.
    double bounding_box_diagonal() const;
    /// Sum of triangle areas.
    double area() const;

private:
    struct Impl;
    explicit TriangleSurface(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace hexsheet
