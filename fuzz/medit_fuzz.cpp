// libFuzzer entry for the MEDIT .mesh reader: any input must give a value or an Error, never a
// crash, a hang or a huge allocation. A successful read must also format and read back.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "hexsheet/hex/io/medit.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string_view content(reinterpret_cast<const char*>(data), size);
    hexsheet::Result<hexsheet::VolumeData> r = hexsheet::parse_medit(content, "fuzz.mesh");
    if (r.ok()) {
        hexsheet::Result<hexsheet::VolumeData> again = hexsheet::parse_medit(hexsheet::format_medit(r.value(), {}), "again.mesh");
        if (!again.ok() || again.value().hexes != r.value().hexes || again.value().points != r.value().points)
            __builtin_trap();
    }
    return 0;
}
