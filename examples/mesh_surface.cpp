// Meshes the inside of a triangle surface with hexes through the library, as research code would:
//   mesh_surface SURFACE.off OUT.vtu [HEXES]
// and prints the pipeline's measures. Exit 1 if a hex is inverted.
#include <hexsheet/hex/io/formats.h>
#include <hexsheet/hex/io/mesh_conversion.h>
#include <hexsheet/sheet/surface_to_hex.h>

#include <cstdlib>
#include <iostream>

int main(int argc, char** argv) {
    if (argc < 3) {
        std::cerr << "usage: mesh_surface SURFACE OUT.vtu [HEXES]\n";
        return 2;
    }
    auto surface = hexsheet::TriangleSurface::read(argv[1]);
    if (!surface) {
        std::cerr << surface.error().message << "\n";
        return 2;
    }
    hexsheet::SurfaceToHexOptions options;
    if (argc > 3) options.target_hexes = static_cast<std::size_t>(std::strtoul(argv[3], nullptr, 10));
    auto result = hexsheet::surface_to_hex(*surface, options);
    if (!result) {
        std::cerr << result.error().message << "\n";
        return 1;
    }
    const hexsheet::SurfaceToHexReport& r = result->report;
    if (auto written = hexsheet::write_volume(argv[2], hexsheet::from_mesh(result->mesh)); !written) {
        std::cerr << written.error().message << "\n";
        return 1;
    }
    std::cout << r.hexes << " hexes, min scaled Jacobian " << r.quality.min_scaled_jacobian << ", inverted " << r.quality.inverted
              << ", volume change " << 100.0 * r.fidelity.volume_change << " %, Hausdorff " << 100.0 * r.fidelity.hausdorff_relative()
              << " % of the diagonal\n";
    return r.quality.inverted == 0 ? 0 : 1;
}
