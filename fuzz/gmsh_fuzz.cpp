// libFuzzer entry for the Gmsh MSH reader: any input must give a value or an Error, never a
// crash, a hang or a huge allocation. A successful read must also format and read back.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "hexsheet/hex/io/gmsh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string_view content(reinterpret_cast<const char*>(data), size);
    hexsheet::Result<hexsheet::VolumeData> r = hexsheet::parse_msh(content, "fuzz.msh");
    if (r.ok()) {
        for (bool binary : {false, true}) {
            hexsheet::WriteOptions options;
            options.binary = binary;
            hexsheet::Result<hexsheet::VolumeData> again = hexsheet::parse_msh(hexsheet::format_msh(r.value(), options), "again.msh");
            if (!again.ok() || again.value().hexes != r.value().hexes || again.value().points != r.value().points)
                __builtin_trap();
        }
    }
    return 0;
}
