// libFuzzer entry for the VTK legacy reader: any input must give a mesh or an Error, never a crash,
// a hang or an allocation beyond the input's size. Build:
//   clang++ -std=c++20 -fsanitize=fuzzer,address,undefined -Ilibhex/include -Ilibhex/src \
//     libhex/src/io/vtk_legacy.cpp fuzz/vtk_legacy_fuzz.cpp -o vtk_legacy_fuzz
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "hexsheet/hex/io/vtk_legacy.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    auto result = hexsheet::parse_vtk_legacy(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.vtk");
    if (result.ok()) {
        // Whatever was read must be writable and read back the same.
        std::string again = hexsheet::format_vtk_legacy(result.value(), {});
        auto reread = hexsheet::parse_vtk_legacy(again, "again.vtk");
        if (!reread.ok() || reread.value().hexes != result.value().hexes) __builtin_trap();
    }
    return 0;
}
