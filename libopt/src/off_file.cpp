#include "off_file.h"

#include "surface_file_checks.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace hexsheet::opt_detail {
namespace {

// The fewest bytes one element can take: a character and a separator per value, so a vertex
// takes at least 6 ("0 0 0\n") and a face at least 8 ("3 0 1 2\n").
constexpr std::uintmax_t least_vertex = 6, least_face = 8;
// OpenMesh reads the counts and indices as unsigned int; ours are int32.
constexpr std::intmax_t most = 2147483647;

// The file's lines that are neither blank nor comments, with their numbers.
class OffLines {
public:
    explicit OffLines(std::ifstream& file) : file_(file) {}
    bool next(std::string& line) {
        while (std::getline(file_, line)) {
            ++number_;
            if (!line.empty() && line.back() == '\r') line.pop_back();
            const std::size_t first = line.find_first_not_of(" \t");
            if (first == std::string::npos || line[first] == '#') continue;
            line.erase(0, first);
            return true;
        }
        return false;
    }
    int number() const { return number_; }

private:
    std::ifstream& file_;
    int number_ = 0;
};

// For a header word of OFF with OpenMesh's prefixes [ST][C][N]: the floats a binary vertex holds
// after its coordinates (2 for ST, 4 for C, 3 for N); -1 for any other word.
int off_keyword(const std::string& word) {
    std::size_t at = 0;
    int extra = 0;
    if (word.compare(at, 2, "ST") == 0) at += 2, extra += 2;
    if (word.compare(at, 1, "C") == 0) ++at, extra += 4;
    if (word.compare(at, 1, "N") == 0) ++at, extra += 3;
    return word.compare(at, std::string::npos, "OFF") == 0 ? extra : -1;
}

// A binary OFF after its header line: big-endian 32-bit counts, floats and indices (OFF(5)).
SurfaceFile read_binary_off(const std::string& path, std::ifstream& file, std::uintmax_t size, int extra_floats) {
    SurfaceFile out;
    const std::streamoff start = file.tellg();
    const std::uintmax_t body_at = start < 0 ? size : static_cast<std::uintmax_t>(start);
    std::vector<unsigned char> body(static_cast<std::size_t>(size - std::min(body_at, size)));
    if (!body.empty() && !file.read(reinterpret_cast<char*>(body.data()), static_cast<std::streamsize>(body.size()))) {
        out.problem = path + ": the binary OFF's values could not be read";
        return out;
    }
    std::size_t at = 0;  // in `body`
    auto byte = [&](std::size_t offset) { return std::to_string(body_at + offset); };
    auto left = [&] { return body.size() - at; };
    auto word = [&] {  // the next big-endian 32-bit word; the caller checked left() >= 4
        const std::uint32_t w = (std::uint32_t{body[at]} << 24) | (std::uint32_t{body[at + 1]} << 16) | (std::uint32_t{body[at + 2]} << 8) | body[at + 3];
        at += 4;
        return w;
    };
    auto integer = [&] { return static_cast<std::intmax_t>(static_cast<std::int32_t>(word())); };
    auto refuse = [&](const std::string& why) {
        out.problem = path + ": " + why + " (a binary OFF is big-endian, each face ending with a colour count, as Geomview's OFF(5) defines it)";
        return out;
    };
    if (left() < 12) return refuse("the file ends before the vertex, face and edge counts after 'OFF BINARY'");
    const std::intmax_t vertices = integer(), faces = integer();
    word();  // edges: not used
    const std::uintmax_t vertex_bytes = 4 * (3 + static_cast<std::uintmax_t>(extra_floats)), least_face = 4 + 12 + 4;
    const std::string declares = "the binary header declares " + std::to_string(vertices) + " vertices and " + std::to_string(faces) + " faces";
    if (vertices < 0 || faces < 0) return refuse(declares + ": a count cannot be negative");
    const auto v = static_cast<std::uintmax_t>(vertices), f = static_cast<std::uintmax_t>(faces);
    if (v > left() / vertex_bytes || f > left() / least_face || v * vertex_bytes + f * least_face > left())
        return refuse(declares + ", more than its " + std::to_string(left()) + " bytes of values can hold");
    out.points.reserve(v);
    for (std::uintmax_t i = 0; i < v; ++i) {
        float c[3];
        for (float& x : c) {
            const std::uint32_t bits = word();
            std::memcpy(&x, &bits, 4);
        }
        at += 4 * static_cast<std::size_t>(extra_floats);
        out.points.push_back({c[0], c[1], c[2]});
    }
    out.triangles.reserve(f);
    std::vector<std::int32_t> corner;
    for (std::uintmax_t i = 0; i < f; ++i) {
        const std::size_t face_at = at;
        const std::string face = "face " + std::to_string(i) + " (at byte " + byte(face_at) + ")";
        if (left() < 4) return refuse("the file ends in " + face + " of the " + std::to_string(f));
        const std::intmax_t corners = integer();
        // Room for the corners and the colour count after them.
        const std::size_t room = left() >= 4 ? (left() - 4) / 4 : 0;
        if (corners < 3 || static_cast<std::uintmax_t>(corners) > room)
            return refuse(face + " has " + std::to_string(corners) + " corners: at least 3 are needed, and no more than the file holds");
        corner.clear();
        for (std::intmax_t k = 0; k < corners; ++k) {
            const std::intmax_t index = integer();
            if (index < 0 || index >= vertices)
                return refuse(face + ": corner " + std::to_string(k) + " names vertex " + std::to_string(index) + ", not one of the " +
                              std::to_string(vertices));
            corner.push_back(static_cast<std::int32_t>(index));
        }
        const std::intmax_t colours = integer();
        if (colours < 0 || colours > 4 || static_cast<std::uintmax_t>(colours) > left() / 4)
            return refuse(face + " has a colour count of " + std::to_string(colours) + ": 0 to 4 values, within the file, are expected");
        at += 4 * static_cast<std::size_t>(colours);
        for (std::size_t k = 1; k + 1 < corner.size(); ++k) out.triangles.push_back({corner[0], corner[k], corner[k + 1]});
    }
    return out;
}

}  // namespace

SurfaceFile read_off(const std::string& path) {
    SurfaceFile out;
    std::ifstream file;
    std::uintmax_t size = 0;
    if ((out.problem = open_surface_file(path, file, size))) return out;
    OffLines lines(file);
    std::string line;
    auto at_line = [&] { return path + ": line " + std::to_string(lines.number()); };
    auto refuse = [&](const std::string& why) {
        out.problem = at_line() + ": " + why;
        return out;
    };
    if (!lines.next(line)) return refuse("no OFF header: the file holds only blank and comment lines");
    std::istringstream header(line);
    std::string keyword, word;
    header >> keyword;
    const int extra_floats = off_keyword(keyword);
    if (extra_floats < 0)
        return refuse("expected an OFF header (OFF, COFF, NOFF, STOFF...; nOFF and 4OFF are not read), got '" + shown_line(line) + "'");
    if (header >> word && word == "BINARY") return read_binary_off(path, file, size, extra_floats);
    std::istringstream counts(line.substr(keyword.size()));
    counts >> std::ws;
    if (counts.eof()) {
        if (!lines.next(line)) return refuse("the file ends before the vertex and face counts of its OFF header");
        counts.clear();
        counts.str(line);
    }
    const int counts_line = lines.number();
    std::intmax_t vertices = -1, faces = -1;
    if (!(counts >> vertices >> faces)) return refuse("expected the vertex and face counts of the OFF header, got '" + shown_line(line) + "'");
    const std::string declares = " declares " + std::to_string(vertices) + " vertices and " + std::to_string(faces) + " faces";
    if (vertices < 0 || faces < 0) {
        out.problem = at_line() + declares + ": a count cannot be negative";
        return out;
    }
    // Compared by division, so no product overflows; the last line may lack its newline.
    const std::uintmax_t room = size + 1;
    const auto v = static_cast<std::uintmax_t>(vertices), f = static_cast<std::uintmax_t>(faces);
    if (vertices > most || faces > most || v > room / least_vertex || f > room / least_face || v * least_vertex + f * least_face > room) {
        out.problem = at_line() + declares + ", more than a file of " + std::to_string(size) + " bytes can hold (a corrupt header?)";
        return out;
    }

    auto ended = [&](std::intmax_t read) {
        out.problem = path + ": the file ends after " + std::to_string(read) + " of the " + std::to_string(vertices) + " vertices and " +
                      std::to_string(faces) + " faces its header declares (line " + std::to_string(counts_line) + ")";
        return out;
    };
    out.points.reserve(v);
    for (std::intmax_t i = 0; i < vertices; ++i) {
        if (!lines.next(line)) return ended(i);
        std::istringstream words(line);
        // In single precision, as OpenMesh reads every format (and read OFF before): a surface
        // gives the same points whichever format holds it. A coordinate beyond float's range fails.
        float x = 0, y = 0, z = 0;
        if (!(words >> x >> y >> z)) return refuse("vertex " + std::to_string(i) + " needs three coordinates, got '" + shown_line(line) + "'");
        out.points.push_back({x, y, z});
    }
    out.triangles.reserve(f);
    std::vector<std::int32_t> corner;
    for (std::intmax_t i = 0; i < faces; ++i) {
        if (!lines.next(line)) return ended(vertices + i);
        std::istringstream words(line);
        std::intmax_t corners = 0, index = 0;
        if (!(words >> corners) || corners < 3 || static_cast<std::uintmax_t>(corners) > (line.size() + 1) / 2)
            return refuse("face " + std::to_string(i) + " needs a corner count of at least 3 and that many vertex indices, got '" + shown_line(line) + "'");
        corner.clear();
        for (std::intmax_t k = 0; k < corners; ++k) {
            if (!(words >> index) || index < 0 || index >= vertices)
                return refuse("face " + std::to_string(i) + ": corner " + std::to_string(k) + " is not one of the " + std::to_string(vertices) +
                              " vertex indices, in '" + shown_line(line) + "'");
            corner.push_back(static_cast<std::int32_t>(index));
        }
        for (std::size_t k = 1; k + 1 < corner.size(); ++k) out.triangles.push_back({corner[0], corner[k], corner[k + 1]});
    }
    return out;
}

}  // namespace hexsheet::opt_detail
