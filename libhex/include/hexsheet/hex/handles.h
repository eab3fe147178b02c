// Typed entity handles of the hex kernel.
//
// Each entity kind has its own handle type: a signed 32-bit index, -1 for "invalid". Handles of
// different kinds do not compare with each other and do not convert to integers implicitly;
// `idx()` gives the index. Half-entities are encoded 2*full + side, so the opposite half is `^1`:
//   half_edge(e, 0) runs from edge_vertices(e)[0] to [1]; half_edge(e, 1) the other way;
//   half_face(f, 0) is the face as stored (its cycle of half-edges); half_face(f, 1) reversed.
// A cell's six half-faces point out of the cell.
#pragma once

#include <compare>
#include <cstdint>
#include <functional>
#include <ostream>

namespace hexsheet {

template <typename Tag>
class Handle {
public:
    constexpr Handle() = default;
    constexpr explicit Handle(std::int32_t index) : index_(index) {}
    constexpr std::int32_t idx() const { return index_; }
    constexpr bool is_valid() const { return index_ >= 0; }
    friend constexpr bool operator==(Handle, Handle) = default;
    friend constexpr auto operator<=>(Handle, Handle) = default;
    friend std::ostream& operator<<(std::ostream& out, Handle h) { return out << Tag::name << h.index_; }

private:
    std::int32_t index_ = -1;
};

struct VertexTag { static constexpr const char* name = "v"; };
struct EdgeTag { static constexpr const char* name = "e"; };
struct HalfEdgeTag { static constexpr const char* name = "he"; };
struct FaceTag { static constexpr const char* name = "f"; };
struct HalfFaceTag { static constexpr const char* name = "hf"; };
struct CellTag { static constexpr const char* name = "c"; };

using Vertex = Handle<VertexTag>;
using Edge = Handle<EdgeTag>;
using HalfEdge = Handle<HalfEdgeTag>;
using Face = Handle<FaceTag>;
using HalfFace = Handle<HalfFaceTag>;
using Cell = Handle<CellTag>;

constexpr HalfEdge half_edge(Edge e, int side) { return HalfEdge(2 * e.idx() + side); }
constexpr Edge edge_of(HalfEdge h) { return Edge(h.idx() >> 1); }
constexpr int side_of(HalfEdge h) { return h.idx() & 1; }
constexpr HalfEdge opposite(HalfEdge h) { return HalfEdge(h.idx() ^ 1); }

constexpr HalfFace half_face(Face f, int side) { return HalfFace(2 * f.idx() + side); }
constexpr Face face_of(HalfFace h) { return Face(h.idx() >> 1); }
constexpr int side_of(HalfFace h) { return h.idx() & 1; }
constexpr HalfFace opposite(HalfFace h) { return HalfFace(h.idx() ^ 1); }

}  // namespace hexsheet

template <typename Tag>
struct std::hash<hexsheet::Handle<Tag>> {
    std::size_t operator()(hexsheet::Handle<Tag> h) const noexcept { return std::hash<std::int32_t>{}(h.idx()); }
};
