// Perturbs a grid until hexes invert, then untangles and optimises it with libopt, the boundary
// held fixed; prints the optimiser's report. Usage: untangle_grid [OUT.vtu]
#include <cstdio>
#include <random>

#include <hexsheet/hex/grid.h>
#include <hexsheet/hex/io/formats.h>
#include <hexsheet/hex/io/mesh_conversion.h>
#include <hexsheet/opt/optimize.h>

int main(int argc, char** argv) {
    using namespace hexsheet;
    const int n = 12;
    HexMesh mesh = make_grid(n, n, n);
    std::mt19937 random(7);
    std::uniform_real_distribution<double> jitter(-0.45 / n, 0.45 / n);
    for (Vertex v : mesh.vertices())
        if (!mesh.is_boundary(v)) mesh.set_position(v, mesh.position(v) + Vec3{jitter(random), jitter(random), jitter(random)});

    auto constraints = make_constraints(mesh);  // interior free, boundary fixed
    if (!constraints) {
        std::fprintf(stderr, "%s\n", constraints.error().message.c_str());
        return 1;
    }
    auto summary = optimize(mesh, *constraints);
    if (!summary) {
        std::fprintf(stderr, "%s\n", summary.error().message.c_str());
        return 1;
    }
    std::printf("%s\n", summary->brief_report().c_str());
    if (argc > 1) {
        Status written = write_volume(argv[1], from_mesh(mesh));
        if (!written) {
            std::fprintf(stderr, "%s\n", written.error().message.c_str());
            return 1;
        }
    }
    return summary->after.inverted == 0 ? 0 : 1;
}
