#include "hexsheet/hex/chords.h"

#include <algorithm>
#include <unordered_set>

#include "hexsheet/hex/hex_tables.h"

namespace hexsheet {

namespace {

/// The face of c opposite to f (f must be a face of c).
Face opposite_face_in_cell(const HexMesh& mesh, Cell c, Face f) {
    int k = mesh.local_face_index(c, f);
    return face_of(mesh.cell_halffaces(c)[hex_tables::opposite_face[static_cast<std::size_t>(k)]]);
}

}  // namespace

ChordSet compute_chords(const HexMesh& mesh) {
    ChordSet out;
    out.face_chord.resize(mesh.face_slots(), -1);
    out.cell_chords.resize(mesh.cell_slots(), {-1, -1, -1});
    std::vector<Face> stack;
    for (Face seed : mesh.faces()) {
        if (out.face_chord[seed] >= 0) continue;
        Chord chord;
        chord.id = static_cast<std::int32_t>(out.chords.size());
        out.face_chord[seed] = chord.id;
        stack.assign(1, seed);
        while (!stack.empty()) {
            Face f = stack.back();
            stack.pop_back();
            chord.faces.push_back(f);
            if (mesh.is_boundary(f)) chord.boundary = true;
            for (Cell c : mesh.face_cells(f)) {
                if (!c.is_valid()) continue;
                Face o = opposite_face_in_cell(mesh, c, f);
                if (out.face_chord[o] < 0) {
                    out.face_chord[o] = chord.id;
                    stack.push_back(o);
                }
            }
        }
        std::sort(chord.faces.begin(), chord.faces.end());
        out.chords.push_back(std::move(chord));
    }
    for (Cell c : mesh.cells()) {
        auto& ids = out.cell_chords[c];
        for (int p = 0; p < 3; ++p) ids[p] = out.face_chord[face_of(mesh.cell_halffaces(c)[2 * p])];
        for (int p = 0; p < 3; ++p) {
            bool repeated = false;
            for (int q = 0; q < p; ++q) repeated = repeated || ids[q] == ids[p];
            if (repeated) { out.chords[static_cast<std::size_t>(ids[p])].self_intersecting = true; continue; }
            out.chords[static_cast<std::size_t>(ids[p])].hexes.push_back(c);
        }
    }
    return out;
}

Chord chord_of_face(const HexMesh& mesh, Face seed) {
    mesh.require(seed);
    Chord chord;
    std::unordered_set<std::int32_t> in_chord{seed.idx()};
    std::unordered_set<std::int32_t> hexes;
    std::vector<Face> stack{seed};
    while (!stack.empty()) {
        Face f = stack.back();
        stack.pop_back();
        chord.faces.push_back(f);
        if (mesh.is_boundary(f)) chord.boundary = true;
        for (Cell c : mesh.face_cells(f)) {
            if (!c.is_valid()) continue;
            hexes.insert(c.idx());
            Face o = opposite_face_in_cell(mesh, c, f);
            if (in_chord.insert(o.idx()).second) stack.push_back(o);
        }
    }
    std::sort(chord.faces.begin(), chord.faces.end());
    for (std::int32_t h : hexes) {
        Cell c(h);
        chord.hexes.push_back(c);
        int pairs = 0;
        for (int p = 0; p < 3; ++p) pairs += in_chord.count(face_of(mesh.cell_halffaces(c)[2 * p]).idx()) ? 1 : 0;
        if (pairs > 1) chord.self_intersecting = true;
    }
    std::sort(chord.hexes.begin(), chord.hexes.end());
    return chord;
}

Property<Face, int> store_chord_ids(HexMesh& mesh, const ChordSet& chords, const std::string& name) {
    auto existing = mesh.find_property<Face, int>(name);
    Property<Face, int> p = existing ? *existing : mesh.add_property<Face, int>(name, -1);
    for (Face f : mesh.faces()) p[f] = chords.face_chord[f];
    return p;
}

}  // namespace hexsheet
