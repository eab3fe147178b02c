// HexMesh: the all-hexahedral topology kernel.
//
// Storage is a struct of arrays: one array per field, fixed-size records (8 vertices and
// 6 half-faces per cell, 4 half-edges per face, 2 vertices per edge), all of them properties in
// one PropertyContainer per entity kind (see properties.h), so user data follows every edit.
// Reverse adjacency (vertex → cells, vertex → edges, edge → faces, face → its two cells) is always
// maintained, as intrusive linked lists threaded through the fixed-size records: no per-entity
// std::vector anywhere.
//
// Orientation: a cell's six half-faces point outward (hex_tables.h gives their order and vertex
// cycles). A face's half-face 0 is oriented as it was first created; a face shared by two cells
// is used by each through opposite half-faces. `add_cell` keeps this consistent and refuses a
// cell that would break it.
//
// Deletion marks entities and never reuses slots; `collect_garbage()` compacts every array and
// returns the old → new maps. Handles of deleted entities stay invalid-to-use until then.
//
// Misuse (a deleted or out-of-range handle, a malformed cell) throws std::invalid_argument.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hexsheet/hex/handle_vector.h"
#include "hexsheet/hex/handles.h"
#include "hexsheet/hex/properties.h"
#include "hexsheet/hex/ranges.h"
#include "hexsheet/hex/vec3.h"

namespace hexsheet {

/// Old → new handle maps returned by `collect_garbage()`; deleted entities map to invalid handles.
struct GarbageMaps {
    HandleVector<Vertex, Vertex> vertices;
    HandleVector<Edge, Edge> edges;
    HandleVector<Face, Face> faces;
    HandleVector<Cell, Cell> cells;
};

struct DeleteOptions {
    /// Also delete vertices that no cell uses any more.
    bool delete_isolated_vertices = true;
};

class HexMesh {
public:
    HexMesh();
    HexMesh(const HexMesh& other);
    HexMesh& operator=(const HexMesh& other);
    HexMesh(HexMesh&& other) noexcept;
    HexMesh& operator=(HexMesh&& other) noexcept;
    ~HexMesh() = default;

    // ---- counts ----
    /// Live entities (not deleted).
    std::size_t vertex_count() const { return live_vertices_; }
    std::size_t edge_count() const { return live_edges_; }
    std::size_t face_count() const { return live_faces_; }
    std::size_t cell_count() const { return live_cells_; }
    /// Slots, including deleted entities (the bound for raw indices).
    std::size_t vertex_slots() const { return vertex_props_.size(); }
    std::size_t edge_slots() const { return edge_props_.size(); }
    std::size_t face_slots() const { return face_props_.size(); }
    std::size_t cell_slots() const { return cell_props_.size(); }
    /// Reserves room for about n vertices and m cells (edges and faces estimated as 3 per cell).
    void reserve(std::size_t vertices, std::size_t cells);
    /// Gives back the arrays' spare capacity (left by reserve, growth, or collect_garbage, which
    /// keeps it for the edits that usually follow): after the last edit of a big mesh.
    void shrink_to_fit();

    // ---- ranges of live entities ----
    EntityRange<Vertex> vertices() const { return EntityRange<Vertex>(vertex_deleted_.raw()); }
    EntityRange<Edge> edges() const { return EntityRange<Edge>(edge_deleted_.raw()); }
    EntityRange<Face> faces() const { return EntityRange<Face>(face_deleted_.raw()); }
    EntityRange<Cell> cells() const { return EntityRange<Cell>(cell_deleted_.raw()); }

    bool is_deleted(Vertex v) const { return vertex_deleted_[v] != 0; }
    bool is_deleted(Edge e) const { return edge_deleted_[e] != 0; }
    bool is_deleted(Face f) const { return face_deleted_[f] != 0; }
    bool is_deleted(Cell c) const { return cell_deleted_[c] != 0; }
    /// In range and not deleted.
    bool is_live(Vertex v) const { return v.is_valid() && static_cast<std::size_t>(v.idx()) < vertex_slots() && !is_deleted(v); }
    bool is_live(Edge e) const { return e.is_valid() && static_cast<std::size_t>(e.idx()) < edge_slots() && !is_deleted(e); }
    bool is_live(Face f) const { return f.is_valid() && static_cast<std::size_t>(f.idx()) < face_slots() && !is_deleted(f); }
    bool is_live(Cell c) const { return c.is_valid() && static_cast<std::size_t>(c.idx()) < cell_slots() && !is_deleted(c); }

    // ---- geometry ----
    const Vec3& position(Vertex v) const { return positions_[v]; }
    void set_position(Vertex v, const Vec3& p) { require(v); positions_[v] = p; }
    /// The positions as a vertex property (named "position").
    Property<Vertex, Vec3> positions() const { return positions_; }
    std::array<Vec3, 8> cell_points(Cell c) const;
    /// The mean of the cell's eight corners.
    Vec3 cell_centre(Cell c) const;

    // ---- fixed-valence adjacency (by value) ----
    const std::array<Vertex, 8>& cell_vertices(Cell c) const { return cell_vertices_[c]; }
    /// Outward half-faces in hex_tables::face_vertices order.
    const std::array<HalfFace, 6>& cell_halffaces(Cell c) const { return cell_halffaces_[c]; }
    std::array<Face, 6> cell_faces(Cell c) const;
    /// The 12 edges in hex_tables::edge_vertices order (derived, not stored).
    std::array<Edge, 12> cell_edges(Cell c) const;
    /// The cell across each of the six local faces (invalid on the boundary).
    std::array<Cell, 6> cell_neighbors(Cell c) const;

    const std::array<HalfEdge, 4>& face_halfedges(Face f) const { return face_halfedges_[f]; }
    /// The four vertices of half-face 0 (the stored orientation).
    std::array<Vertex, 4> face_vertices(Face f) const;
    /// The four vertices of a half-face, in its orientation.
    std::array<Vertex, 4> halfface_vertices(HalfFace h) const;
    std::array<Edge, 4> face_edges(Face f) const;
    /// {cell of half-face 0, cell of half-face 1}; invalid where there is none.
    const std::array<Cell, 2>& face_cells(Face f) const { return face_cells_[f]; }
    Cell halfface_cell(HalfFace h) const { return face_cells_[face_of(h)][side_of(h)]; }
    bool is_boundary(Face f) const { return !face_cells_[f][0].is_valid() || !face_cells_[f][1].is_valid(); }
    /// For a boundary face: its half-face that has a cell (points out of the mesh).
    HalfFace boundary_halfface(Face f) const;

    const std::array<Vertex, 2>& edge_vertices(Edge e) const { return edge_vertices_[e]; }
    Vertex from_vertex(HalfEdge h) const { return edge_vertices_[edge_of(h)][side_of(h)]; }
    Vertex to_vertex(HalfEdge h) const { return edge_vertices_[edge_of(h)][1 - side_of(h)]; }
    /// True if the edge lies on a boundary face.
    bool is_boundary(Edge e) const;
    /// True if the vertex lies on a boundary face.
    bool is_boundary(Vertex v) const;

    // ---- variable-valence adjacency (ranges) ----
    /// Cells using v. Iterators also give `local_index()`, v's corner in the cell.
    IncidenceRange<Cell, 8> vertex_cells(Vertex v) const { return {cell_next_slot_.raw(), vertex_first_cell_[v]}; }
    IncidenceRange<Edge, 2> vertex_edges(Vertex v) const { return {edge_next_slot_.raw(), vertex_first_edge_[v]}; }
    /// Faces holding e (any order). `local_index()` is e's position in the face.
    IncidenceRange<Face, 4> edge_faces(Edge e) const { return {face_next_slot_.raw(), edge_first_face_[e]}; }
    /// Cells around e in radial order: consecutive cells share a face holding e; for a boundary
    /// edge the list starts and ends at the boundary. Cost: the valence of e.
    std::vector<Cell> edge_cells(Edge e) const;

    // ---- lookup ----
    /// The edge joining a and b, or an invalid handle. Cost: the valence of a.
    Edge find_edge(Vertex a, Vertex b) const;
    /// The face with these four vertices (in any order and orientation), or invalid.
    Face find_face(const std::array<Vertex, 4>& vertices) const;
    /// Corner of v in c (0..7), or -1.
    int local_vertex_index(Cell c, Vertex v) const;
    /// Local face (0..5) of the face f in c, or -1.
    int local_face_index(Cell c, Face f) const;

    // ---- edits ----
    Vertex add_vertex(const Vec3& p);
    /// Adds a hexahedron on 8 distinct live vertices in VTK order, creating or reusing its faces
    /// and edges. Throws std::invalid_argument (leaving the mesh unchanged) if a vertex is not
    /// live, vertices repeat, a face would be shared by three cells, or a shared face would be
    /// used with the same orientation as its existing cell (mirrored or overlapping cells).
    Cell add_cell(const std::array<Vertex, 8>& vertices);
    /// Marks a cell deleted, and its faces and edges that no other cell uses.
    void delete_cell(Cell c, const DeleteOptions& options = {});
    /// Batch deletion; the same as deleting each in turn. Duplicates are allowed.
    void delete_cells(std::span<const Cell> cells, const DeleteOptions& options = {});
    /// Deletes an isolated vertex (one no cell uses); throws otherwise.
    void delete_vertex(Vertex v);
    /// Compacts every array, dropping deleted entities, keeping the order of the live ones.
    /// All handles are renumbered: use the returned maps. Cost: linear in the mesh.
    GarbageMaps collect_garbage();

    // ---- properties ----
    PropertyContainer<Vertex>& vertex_properties() { return vertex_props_; }
    PropertyContainer<Edge>& edge_properties() { return edge_props_; }
    PropertyContainer<Face>& face_properties() { return face_props_; }
    PropertyContainer<Cell>& cell_properties() { return cell_props_; }
    const PropertyContainer<Vertex>& vertex_properties() const { return vertex_props_; }
    const PropertyContainer<Edge>& edge_properties() const { return edge_props_; }
    const PropertyContainer<Face>& face_properties() const { return face_props_; }
    const PropertyContainer<Cell>& cell_properties() const { return cell_props_; }

    /// The container for handle type H.
    template <typename H> PropertyContainer<H>& properties();
    template <typename H> const PropertyContainer<H>& properties() const;

    /// Creates a named property with an explicit default; throws if the name is taken.
    template <typename H, typename T>
    Property<H, T> add_property(std::string name, T default_value) { return properties<H>().template add<T>(std::move(name), std::move(default_value)); }
    /// The property of that name and element type, or nullopt.
    template <typename H, typename T>
    std::optional<Property<H, T>> find_property(std::string_view name) const { return properties<H>().template find<T>(name); }
    template <typename H>
    bool remove_property(std::string_view name) { return properties<H>().remove(name); }

    /// Throws std::invalid_argument unless h is live. Public so that algorithms can validate input.
    void require(Vertex v) const;
    void require(Edge e) const;
    void require(Face f) const;
    void require(Cell c) const;

private:
    void bind_builtins();
    void create_builtins();
    Edge add_edge(Vertex a, Vertex b);
    Face add_face(const std::array<Vertex, 4>& cycle);
    void unlink_cell(Cell c);
    void unlink_face(Face f);
    void unlink_edge(Edge e);
    void rebuild_incidence();

    PropertyContainer<Vertex> vertex_props_;
    PropertyContainer<Edge> edge_props_;
    PropertyContainer<Face> face_props_;
    PropertyContainer<Cell> cell_props_;

    Property<Vertex, Vec3> positions_;
    Property<Vertex, std::uint8_t> vertex_deleted_;
    Property<Vertex, std::int32_t> vertex_first_cell_;  // slot cell*8+corner
    Property<Vertex, std::int32_t> vertex_first_edge_;  // slot edge*2+end
    Property<Edge, std::array<Vertex, 2>> edge_vertices_;
    Property<Edge, std::array<std::int32_t, 2>> edge_next_slot_;
    Property<Edge, std::int32_t> edge_first_face_;  // slot face*4+position
    Property<Edge, std::uint8_t> edge_deleted_;
    Property<Face, std::array<HalfEdge, 4>> face_halfedges_;
    Property<Face, std::array<std::int32_t, 4>> face_next_slot_;
    Property<Face, std::array<Cell, 2>> face_cells_;
    Property<Face, std::uint8_t> face_deleted_;
    Property<Cell, std::array<Vertex, 8>> cell_vertices_;
    Property<Cell, std::array<HalfFace, 6>> cell_halffaces_;
    Property<Cell, std::array<std::int32_t, 8>> cell_next_slot_;
    Property<Cell, std::uint8_t> cell_deleted_;

    std::size_t live_vertices_ = 0, live_edges_ = 0, live_faces_ = 0, live_cells_ = 0;
};

template <> inline PropertyContainer<Vertex>& HexMesh::properties<Vertex>() { return vertex_props_; }
template <> inline PropertyContainer<Edge>& HexMesh::properties<Edge>() { return edge_props_; }
template <> inline PropertyContainer<Face>& HexMesh::properties<Face>() { return face_props_; }
template <> inline PropertyContainer<Cell>& HexMesh::properties<Cell>() { return cell_props_; }
template <> inline const PropertyContainer<Vertex>& HexMesh::properties<Vertex>() const { return vertex_props_; }
template <> inline const PropertyContainer<Edge>& HexMesh::properties<Edge>() const { return edge_props_; }
template <> inline const PropertyContainer<Face>& HexMesh::properties<Face>() const { return face_props_; }
template <> inline const PropertyContainer<Cell>& HexMesh::properties<Cell>() const { return cell_props_; }

/// A property that removes itself when it goes out of scope (for algorithm-local data).
/// The name is made unique; the mesh must outlive it.
template <typename H, typename T>
class ScopedProperty {
public:
    ScopedProperty(HexMesh& mesh, T default_value, std::string prefix = "tmp")
        : mesh_(&mesh), name_(unique_name(mesh, prefix)), property_(mesh.add_property<H, T>(name_, std::move(default_value))) {}
    ~ScopedProperty() { if (mesh_) mesh_->remove_property<H>(name_); }
    ScopedProperty(const ScopedProperty&) = delete;
    ScopedProperty& operator=(const ScopedProperty&) = delete;
    T& operator[](H h) const { return property_[h]; }
    const Property<H, T>& property() const { return property_; }
    const std::string& name() const { return name_; }

private:
    static std::string unique_name(const HexMesh& mesh, const std::string& prefix) {
        for (int i = 0;; ++i) {
            std::string n = "hexsheet:scoped:" + prefix + ":" + std::to_string(i);
            if (!mesh.properties<H>().contains(n)) return n;
        }
    }
    HexMesh* mesh_;
    std::string name_;
    Property<H, T> property_;
};

}  // namespace hexsheet
