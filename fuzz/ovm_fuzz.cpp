// libFuzzer entry for the OpenVolumeMesh ASCII reader: any input must give a mesh or an Error,
// never a crash, a hang or a huge allocation. A mesh that parses must also survive a write and
// read back to the same hexes (up to the documented rotation of hexes sharing a bottom face,
// so only the counts are compared).
//
//   clang++-14 -std=c++20 -g -O1 -fsanitize=fuzzer,address,undefined -Ilibhex/include -Ilibhex/src \
//       libhex/src/io/ovm.cpp fuzz/ovm_fuzz.cpp -o ovm_fuzz && ./ovm_fuzz -max_total_time=180
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "hexsheet/hex/io/ovm.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string_view text(reinterpret_cast<const char*>(data), size);
    auto r = hexsheet::parse_ovm(text, "fuzz.ovm");
    if (!r.ok()) {
        if (r.error().message.rfind("fuzz.ovm: ", 0) != 0) std::abort();  // every message names the source
        return 0;
    }
    const hexsheet::VolumeData& d = r.value();
    bool degenerate = false;  // parse_ovm only returns hexes with 8 distinct vertices
    for (const auto& h : d.hexes)
        for (int i = 0; i < 8; ++i)
            for (int j = 0; j < i; ++j) degenerate = degenerate || h[i] == h[j];
    if (degenerate) std::abort();
    auto again = hexsheet::parse_ovm(hexsheet::format_ovm(d, {}), "again.ovm");
    if (!again.ok() || again.value().hexes.size() != d.hexes.size() || again.value().points.size() != d.points.size() ||
        again.value().cell_data.size() != d.cell_data.size() || again.value().point_data.size() != d.point_data.size())
        std::abort();
    return 0;
}
