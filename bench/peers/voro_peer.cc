// The voro++ peer of the peer benchmark (bench/peers/run.sh), compiled by the
// script against the system's voro++ (Debian: voro++-dev).
//
//   voro_peer SITES.bin REPEATS   -> one JSON line
//
// voro++ is 3-D: the 2-D power diagram of the unit square is computed as the
// radical (power) tessellation of a thin slab [0,1]^2 x [-h/2, h/2] with every
// particle at z = 0 and radius r = sqrt(w - w_min) (power distance
// |q - p|^2 - r^2 differs from trustcov's |q - p|^2 - w by a constant), so
// every cell is a prism over the 2-D cell: volume = h x area, centroid (x, y) the
// 2-D centroid. The slab height h is the mean site spacing 1/sqrt(n): a
// thicker slab makes every cell's vertices far from its particle and voro++'s
// search for cutting particles grow towards O(n) per cell. Timed: building the container, inserting the particles, and
// computing every cell with its neighbors, volume and centroid (the same job
// as trustcov's diagram + neighbor edges + mass and centroid). Loading the
// file is outside the timed region.

#include <voro++/voro++.hh>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

using namespace voro;

static double vm_mib(const char* field) {
    std::ifstream f("/proc/self/status");
    std::string line;
    std::string key = std::string(field) + ":";
    while (std::getline(f, line)) {
        if (line.compare(0, key.size(), key) == 0) return std::stod(line.substr(key.size())) / 1024.0;
    }
    return NAN;
}

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: voro_peer SITES.bin REPEATS\n");
        return 2;
    }
    std::vector<double> v;
    {
        std::ifstream f(argv[1], std::ios::binary | std::ios::ate);
        std::streamsize bytes = f.tellg();
        f.seekg(0);
        v.resize(bytes / sizeof(double));
        f.read(reinterpret_cast<char*>(v.data()), bytes);
    }
    const int n = static_cast<int>(v.size() / 3);
    const int repeats = std::max(1, std::atoi(argv[2]));
    double wmin = INFINITY;
    for (int i = 0; i < n; i++) wmin = std::min(wmin, v[3 * i + 2]);
    std::vector<double> r(n);
    for (int i = 0; i < n; i++) r[i] = std::sqrt(v[3 * i + 2] - wmin);
    // About 5 particles per block, voro++'s advice.
    const int blocks = std::max(1, static_cast<int>(std::sqrt(n / 5.0)));
    const double h = 1.0 / std::sqrt(static_cast<double>(n));
    const double rss_before = vm_mib("VmRSS");
    std::vector<double> runs, cpu;
    auto cpu_now = [] {
        timespec ts;
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
        return ts.tv_sec + 1e-9 * ts.tv_nsec;
    };
    long nonempty = 0, edges = 0;
    double mass = 0;
    for (int k = 0; k < repeats; k++) {
        const double cpu_start = cpu_now();
        auto start = std::chrono::steady_clock::now();
        container_poly con(0, 1, 0, 1, -0.5 * h, 0.5 * h, blocks, blocks, 1, false, false, false, 8);
        for (int i = 0; i < n; i++) con.put(i, v[3 * i], v[3 * i + 1], 0.0, r[i]);
        voronoicell_neighbor c;
        std::vector<int> neigh;
        c_loop_all loop(con);
        long cells = 0, ne = 0;
        double total = 0, cx_sum = 0;
        if (loop.start()) do {
            if (con.compute_cell(c, loop)) {
                double cx, cy, cz;
                c.neighbors(neigh);
                c.centroid(cx, cy, cz);
                total += c.volume();
                cx_sum += cx;
                // Walls have negative ids: count the other cells only.
                ne += std::count_if(neigh.begin(), neigh.end(), [](int j) { return j >= 0; });
                cells++;
            }
        } while (loop.inc());
        auto stop = std::chrono::steady_clock::now();
        runs.push_back(std::chrono::duration<double>(stop - start).count());
        cpu.push_back(cpu_now() - cpu_start);
        nonempty = cells;
        edges = ne;
        mass = total / h;
        if (!std::isfinite(cx_sum)) return 1;
    }
    double best = *std::min_element(runs.begin(), runs.end());
    std::printf("{\"peer\":\"voro++\",\"threads\":1,\"n\":%d,\"best_s\":%.9g,\"runs_s\":[", n, best);
    for (size_t k = 0; k < runs.size(); k++) std::printf("%s%.9g", k ? "," : "", runs[k]);
    std::printf("],\"best_cpu_s\":%.9g,\"rss_before_mib\":%.3f,\"peak_mib\":%.3f,\"nonempty_cells\":%ld,\"neighbor_edges\":%ld,\"total_mass\":%.15g}\n",
                *std::min_element(cpu.begin(), cpu.end()), rss_before, vm_mib("VmHWM"), nonempty, edges, mass);
    return 0;
}
