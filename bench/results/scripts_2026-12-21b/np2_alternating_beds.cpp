// Alternates the narrowphase between K beds (same pair-finding rule), to test whether the kernel's speed depends on a repeated hit pattern.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>
#include "world_archive.hpp"
#include "step_kernels.hpp"
using namespace rods;
using clk = std::chrono::steady_clock;
struct Case { WorldState s; WorldGeometry g; std::vector<std::uint64_t> pairs; std::vector<ContactState> contacts; std::vector<SpringRecord> queue; double range; };
int main(int argc, char** argv) {
  std::vector<Case> cases(argc - 1);
  for (int c = 0; c + 1 < argc; ++c) {
    Case& k = cases[c];
    k.s = loadWorldBinary(argv[c + 1]);
    World& w = k.s.world;
    k.g.layout(w); computeGeometry(w, k.g, 0, w.particles.size());
    k.range = w.params.detectionRange();
    const int n = w.particles.size();
    std::vector<Aabb> box(n);
    for (int i = 0; i < n; ++i) box[i] = k.g.boxOf(w, i, k.range);
    for (int i = 0; i < n; ++i) for (int j = i + 1; j < n; ++j) {
      if (i < w.particles.first_mobile && j < w.particles.first_mobile) continue;
      if (!box[i].overlaps(box[j])) continue;
      std::uint64_t p = (std::uint64_t(i) << 32) | std::uint32_t(j);
      if (!rodPairSeparated(w, k.g, p, k.range)) k.pairs.push_back(p);
    }
  }
  std::vector<std::vector<double>> ts(cases.size());
  for (int rep = 0; rep < 3000; ++rep) {
    for (std::size_t c = 0; c < cases.size(); ++c) {
      Case& k = cases[c];
      auto t0 = clk::now();
      NarrowphaseStats st;
      narrowphaseInPlace(k.s.world, k.g, k.pairs.data(), 0, k.pairs.size(), k.range, k.contacts, k.queue, st);
      auto t1 = clk::now();
      if (rep >= 100) ts[c].push_back(std::chrono::duration<double>(t1 - t0).count() * 1e9 / k.pairs.size());
    }
  }
  for (std::size_t c = 0; c < cases.size(); ++c) {
    std::sort(ts[c].begin(), ts[c].end());
    std::printf("%s: %zu pairs %zu contacts, ns per pair p10 %.2f p50 %.2f\n", argv[c + 1], cases[c].pairs.size(), cases[c].contacts.size(), ts[c][ts[c].size() / 10], ts[c][ts[c].size() / 2]);
  }
}
