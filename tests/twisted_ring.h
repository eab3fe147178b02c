// A test mesh shared by the dual and topology tests: a ring of hexes around the z axis whose
// square cross-section turns a quarter turn on the way round, so the ring closes on itself with
// a twist. Its cross-section edges form one self-intersecting sheet (each hex holds two of its
// directions), and its column of hexes is a closed chord that no diagonal can follow round.
#pragma once

#include <cmath>
#include <numbers>
#include <vector>

#include "hexsheet/hex/mesh.h"

namespace hexsheet::test {

inline HexMesh make_twisted_ring(int segments = 8) {
    HexMesh mesh;
    std::vector<std::array<Vertex, 4>> stations;
    for (int k = 0; k < segments; ++k) {
        double phi = 2 * std::numbers::pi * k / segments;
        double twist = 0.5 * std::numbers::pi * k / segments;
        Vec3 radial{std::cos(phi), std::sin(phi), 0}, up{0, 0, 1};
        std::array<Vertex, 4> s;
        for (int i = 0; i < 4; ++i) {
            double beta = twist + i * 0.5 * std::numbers::pi + 0.25 * std::numbers::pi;
            s[i] = mesh.add_vertex(3.0 * radial + 0.7 * (std::cos(beta) * radial + std::sin(beta) * up));
        }
        stations.push_back(s);
    }
    // After a full turn the cross-section has turned a quarter: station `segments` is station 0
    // with its corners shifted by one.
    auto station = [&](int k) {
        if (k < segments) return stations[static_cast<std::size_t>(k)];
        const auto& s = stations[0];
        return std::array<Vertex, 4>{s[1], s[2], s[3], s[0]};
    };
    for (int k = 0; k < segments; ++k) {
        auto a = station(k), b = station(k + 1);
        // Corners run from the radial direction towards +z, i.e. clockwise seen along the ring's
        // direction of travel: list them backwards for VTK's counter-clockwise bottom.
        mesh.add_cell({a[0], a[3], a[2], a[1], b[0], b[3], b[2], b[1]});
    }
    return mesh;
}

}  // namespace hexsheet::test
