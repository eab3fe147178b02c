// libFuzzer entry for the .vtu reader: any input must give a mesh or an Error, never a crash, a
// hang or an allocation beyond what the input can justify. Build:
//   clang++ -std=c++20 -fsanitize=fuzzer,address,undefined -Ilibhex/include -Ilibhex/src \
//     libhex/src/io/vtu.cpp fuzz/vtu_fuzz.cpp -lz -o vtu_fuzz
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "hexsheet/hex/io/vtu.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    auto result = hexsheet::parse_vtu(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.vtu");
    if (result.ok()) {
        hexsheet::WriteOptions binary;
        binary.binary = true;
        auto reread = hexsheet::parse_vtu(hexsheet::format_vtu(result.value(), binary), "again.vtu");
        if (!reread.ok() || reread.value().hexes != result.value().hexes) __builtin_trap();
    }
    return 0;
}
