// Chords: the dual curves of a hex mesh, i.e. columns of hexes.
//
// A chord is a class of topologically parallel faces: across each hex, a face is parallel to the
// opposite face. Its hexes form a column; a chord is where two sheets cross. A chord ends on the
// boundary or closes on itself; it intersects itself where one hex lies in it twice.
//
// Ids are deterministic: chords are numbered in the order of the lowest face index they hold.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "hexsheet/hex/handle_vector.h"
#include "hexsheet/hex/mesh.h"

namespace hexsheet {

struct Chord {
    std::int32_t id = -1;            ///< -1 for a chord found by chord_of_face
    std::vector<Face> faces;         ///< increasing index
    std::vector<Cell> hexes;         ///< increasing index, each once
    bool boundary = false;           ///< some face is a boundary face: the column ends there
    bool self_intersecting = false;  ///< some hex lies in the column twice
    bool closed() const { return !boundary; }
};

struct ChordSet {
    std::vector<Chord> chords;
    /// Chord id of every face slot (-1 for deleted faces).
    HandleVector<Face, std::int32_t> face_chord;
    /// The chord through each pair of opposite local faces of every cell slot: pair 0 = faces 0-1
    /// (bottom/top, the column along edge direction 2), pair 1 = faces 2-3 (direction 1),
    /// pair 2 = faces 4-5 (direction 0). {-1, -1, -1} for deleted cells.
    HandleVector<Cell, std::array<std::int32_t, 3>> cell_chords;
};

/// Enumerates every chord. Cost: linear in the mesh.
ChordSet compute_chords(const HexMesh& mesh);

/// The chord through face `f`, found by walking its column only. Cost: the length of the chord.
/// Throws std::invalid_argument if f is not live.
Chord chord_of_face(const HexMesh& mesh, Face f);

/// Stores the chord id of every face as an `int` face property named `name`.
Property<Face, int> store_chord_ids(HexMesh& mesh, const ChordSet& chords, const std::string& name = "chord");

}  // namespace hexsheet
