// Shared pieces of the benchmark programs: the grid as plain vertex / hex lists (the input both
// hexsheet and the VTK peer are built from), a seeded perturbation, and memory measurement in a
// forked child so that one benchmark's freed-but-resident heap cannot hide another's growth.
#pragma once

#include <hexsheet/hex/mesh.h>

#include <malloc.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace hexsheet::bench {

/// An n × n × n grid of the unit cube as lists, numbered like make_grid: vertex (i, j, k) is
/// i + (n+1)(j + (n+1)k), hexes in VTK order.
struct GridLists {
    int n = 0;
    std::vector<Vec3> points;
    std::vector<std::array<std::int32_t, 8>> hexes;
};

/// @param perturbation  each coordinate of each vertex moves uniformly in [-p h, p h], h = 1/n,
///                      from a fixed seed (so hexsheet and VTK see the same points).
inline GridLists make_grid_lists(int n, double perturbation = 0.0, std::uint64_t seed = 20240601) {
    GridLists g;
    g.n = n;
    const int m = n + 1;
    const double h = 1.0 / n;
    g.points.reserve(static_cast<std::size_t>(m) * m * m);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> jitter(-perturbation * h, perturbation * h);
    for (int k = 0; k < m; ++k)
        for (int j = 0; j < m; ++j)
            for (int i = 0; i < m; ++i) {
                Vec3 p{i * h, j * h, k * h};
                if (perturbation > 0) { p.x += jitter(rng); p.y += jitter(rng); p.z += jitter(rng); }
                g.points.push_back(p);
            }
    auto v = [m](int i, int j, int k) { return static_cast<std::int32_t>(i + m * (j + m * k)); };
    g.hexes.reserve(static_cast<std::size_t>(n) * n * n);
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                g.hexes.push_back({v(i, j, k), v(i + 1, j, k), v(i + 1, j + 1, k), v(i, j + 1, k),
                                   v(i, j, k + 1), v(i + 1, j, k + 1), v(i + 1, j + 1, k + 1), v(i, j + 1, k + 1)});
    return g;
}

/// The perturbation the quality benchmarks use (0.2 of the spacing).
inline constexpr double quality_perturbation = 0.2;

/// Lists generated once per (n, perturbed) and kept for the whole run.
inline const GridLists& cached_grid(int n, bool perturbed) {
    static std::map<std::pair<int, bool>, GridLists> cache;
    auto it = cache.find({n, perturbed});
    if (it == cache.end()) it = cache.emplace(std::pair{n, perturbed}, make_grid_lists(n, perturbed ? quality_perturbation : 0.0)).first;
    return it->second;
}

/// Builds a HexMesh from the lists through the public edit API only.
inline HexMesh build_mesh(const GridLists& g, bool reserve) {
    HexMesh mesh;
    if (reserve) mesh.reserve(g.points.size(), g.hexes.size());
    for (const Vec3& p : g.points) mesh.add_vertex(p);
    for (const auto& h : g.hexes)
        mesh.add_cell({Vertex(h[0]), Vertex(h[1]), Vertex(h[2]), Vertex(h[3]), Vertex(h[4]), Vertex(h[5]), Vertex(h[6]), Vertex(h[7])});
    return mesh;
}

/// Resident set size in bytes (/proc/self/statm, second field).
inline double resident_bytes() {
    std::ifstream in("/proc/self/statm");
    long size = 0, resident = 0;
    in >> size >> resident;
    return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

/// Peak resident set size in bytes (VmHWM of /proc/self/status).
inline double peak_resident_bytes() {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) * 1024.0;
    return 0.0;
}

/// Bytes the allocator has handed out and not got back (heap in use plus mmapped chunks).
inline double malloc_live_bytes() {
    struct mallinfo2 mi = mallinfo2();
    return static_cast<double>(mi.uordblks + mi.hblkhd);
}

struct MemoryGrowth {
    double resident = 0;  ///< RSS after − RSS before
    double peak = 0;      ///< peak RSS during the build − RSS before
    double malloc_live = 0;  ///< live malloc bytes after − before
    double extra = 0;     ///< whatever `build` returns (e.g. a size the library reports)
    double extra2 = 0;    ///< a second figure, if `build` passes one to its `sample` callback
};

/// Runs `build` in a forked child (which keeps its result alive while measuring) and returns its
/// memory growth. The child trims the heap and resets the peak counter first, so earlier
/// benchmarks in this process do not distort the figures. `build(sample)` must call `sample()`
/// (or `sample(extra2)`) while its structure is alive, and return a double (`extra`).
template <typename Build>
MemoryGrowth measure_in_child(Build&& build) {
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
    std::fflush(nullptr);
    pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
        close(fds[0]);
        malloc_trim(0);
        { std::ofstream clear("/proc/self/clear_refs"); clear << "5"; }  // resets VmHWM
        MemoryGrowth g;
        const double rss0 = resident_bytes(), malloc0 = malloc_live_bytes();
        g.extra = build([&](double extra2 = 0) {
            g.extra2 = extra2;
            g.resident = resident_bytes() - rss0;
            g.peak = peak_resident_bytes() - rss0;
            g.malloc_live = malloc_live_bytes() - malloc0;
        });
        ssize_t written = write(fds[1], &g, sizeof g);
        _exit(written == static_cast<ssize_t>(sizeof g) ? 0 : 1);
    }
    close(fds[1]);
    MemoryGrowth g;
    ssize_t got = read(fds[0], &g, sizeof g);
    close(fds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (got != static_cast<ssize_t>(sizeof g) || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw std::runtime_error("memory measurement child failed");
    return g;
}

}  // namespace hexsheet::bench
