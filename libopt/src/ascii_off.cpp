#include "ascii_off.h"

#include "surface_file_checks.h"

#include <cstdint>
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

// Whether the header word is OFF with OpenMesh's prefixes [ST][C][N].
bool off_keyword(const std::string& word) {
    std::size_t at = 0;
    if (word.compare(at, 2, "ST") == 0) at += 2;
    if (word.compare(at, 1, "C") == 0) ++at;
    if (word.compare(at, 1, "N") == 0) ++at;
    return word.compare(at, std::string::npos, "OFF") == 0;
}

}  // namespace

AsciiOff read_ascii_off(const std::string& path) {
    AsciiOff out;
    std::error_code error;
    const std::uintmax_t size = std::filesystem::file_size(path, error);
    std::ifstream file(path, std::ios::binary);
    if (error || !file) {
        out.problem = path + ": cannot open the file for reading";
        return out;
    }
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
    if (!off_keyword(keyword))
        return refuse("expected an OFF header (OFF, COFF, NOFF, STOFF...; nOFF and 4OFF are not read), got '" + shown_line(line) + "'");
    if (header >> word && word == "BINARY") {
        out.binary = true;  // binary counts and values: OpenMesh's reader
        return out;
    }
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
