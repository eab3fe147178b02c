// Builds a grid, twists it, checks it, reports its scaled-Jacobian range and writes it to VTU.
// Usage: grid_quality [OUT.vtu]
#include <cmath>
#include <cstdio>

#include <hexsheet/hex/check.h>
#include <hexsheet/hex/grid.h>
#include <hexsheet/hex/io/formats.h>
#include <hexsheet/hex/io/mesh_conversion.h>
#include <hexsheet/hex/quality_summary.h>

int main(int argc, char** argv) {
    using namespace hexsheet;
    HexMesh mesh = make_grid(8, 8, 8, {-1, -1, 0}, {1, 1, 2});
    // Twist about the z axis, a quarter turn over the height.
    for (Vertex v : mesh.vertices()) {
        Vec3 p = mesh.position(v);
        double angle = 0.25 * M_PI * p.z / 2.0;
        mesh.set_position(v, {p.x * std::cos(angle) - p.y * std::sin(angle), p.x * std::sin(angle) + p.y * std::cos(angle), p.z});
    }
    CheckReport report = check(mesh);
    QualitySummary quality = summarize_quality(mesh);
    const MetricSummary* sj = quality.find("scaled_jacobian");
    std::printf("%zu hexes, check %s, scaled Jacobian %.4f .. %.4f (mean %.4f), %zu inverted\n", mesh.cell_count(),
                report.ok() ? "clean" : "FAILED", sj->min, sj->max, sj->mean, quality.inverted);
    if (argc > 1) {
        Status written = write_volume(argv[1], from_mesh(mesh));
        if (!written) {
            std::fprintf(stderr, "%s\n", written.error().message.c_str());
            return 1;
        }
    }
    return report.ok() ? 0 : 1;
}
