// libFuzzer entry for the triangle-surface readers (OFF, OBJ, STL, PLY through OpenMesh, behind
// the checks of surface_file_checks.cpp): any input must give a surface or an Error, never a
// crash, a hang or an allocation beyond what the input can justify. OpenMesh reads files, so
// the input goes to a file of this process; its first byte picks the format by its value modulo
// 4: '0' OFF, '1' PLY, '2' STL, '3' OBJ, as in the seeds of fuzz/seeds/surface/.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include <OpenMesh/Core/System/omstream.hh>

#include "hexsheet/opt/triangle_surface.h"

namespace {

std::string input_path(std::uint8_t selector) {
    static const char* const extensions[] = {".off", ".ply", ".stl", ".obj"};
    return "/tmp/hexsheet_surface_fuzz_" + std::to_string(::getpid()) + extensions[selector % 4];
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    // OpenMesh reports every rejected file on its own streams; the fuzzer's output is the report.
    omerr().disable();
    omlog().disable();
    omout().disable();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const std::string path = input_path(data[0]);
    {
        std::ofstream file(path, std::ios::binary | std::ios::trunc);
        file.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
    }
    auto surface = hexsheet::TriangleSurface::read(path);
    ::unlink(path.c_str());
    if (surface.ok()) {
        // A surface read is one the rest of the pipeline can use: indices in range, a tree that answers.
        const auto& s = surface.value();
        if (s.triangles().empty()) __builtin_trap();
        for (const auto& t : s.triangles())
            for (std::int32_t i : t)
                if (i < 0 || static_cast<std::size_t>(i) >= s.points().size()) __builtin_trap();
        const auto answer = s.closest(s.points()[static_cast<std::size_t>(s.triangles()[0][0])]);
        if (answer.triangle < 0) __builtin_trap();
    }
    return 0;
}
