// Steps a saved bed (on one thread unless told) and prints its state hash: the program that
// callgrind profiles for bench/README.md's instruction counts (instructions per step = (run with S
// steps - run with 0 steps) / S, so loading the bed cancels out; with THREADS > 1 callgrind counts
// every thread's, the work the bands add), and the stepper's bytes per rod by part.
// Usage: step_bed BED.bin STEPS [THREADS]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "graph_stepper.hpp"
#include "state_hash.hpp"
#include "world_archive.hpp"

int main(int argc, char** argv) {
  if (argc != 3 && argc != 4) {
    std::fprintf(stderr, "usage: step_bed BED.bin STEPS [THREADS] (a bed from bench/beds, e.g. "
                         "pile_n6000_d5_bo0_mu0.5_v2.bin; THREADS default 1)\n");
    return 2;
  }
  const long threads = argc == 4 ? std::strtol(argv[3], nullptr, 10) : 1;
  if (threads < 1 || threads > 4096) {
    std::fprintf(stderr, "step_bed: THREADS must be 1-4096, got %s\n", argv[3]);
    return 2;
  }
  const long steps = std::strtol(argv[2], nullptr, 10);
  if (steps < 0) {
    std::fprintf(stderr, "step_bed: STEPS must be >= 0, got %s\n", argv[2]);
    return 2;
  }
  rods::WorldState bed;
  try {
    bed = rods::loadWorldBinary(argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "step_bed: %s\n", e.what());
    return 1;
  }
  rods::GraphOptions options;
  options.threads = static_cast<int>(threads);
  options.forces_on_request = true;  // as a deposition steps: forces kept only for its output steps
  rods::GraphStepper stepper(bed.world, options, bed.contacts);
  stepper.run(steps);
  // The stepping footprint, read before contacts() builds the merged copy that output asks for.
  const auto parts = stepper.memoryParts();
  std::printf("%ld steps, state hash %016llx, %llu candidate pairs, %llu pair findings\n", steps,
              static_cast<unsigned long long>(rods::stateHash(bed.world, stepper.contacts())),
              static_cast<unsigned long long>(stepper.lastStats().candidate_pairs),
              static_cast<unsigned long long>(stepper.pairFindings()));
  const double mobile = std::max(1, bed.world.particles.mobileCount());
  std::size_t total = 0;
  for (const auto& part : parts) total += part.second;
  std::printf("bytes per mobile rod while stepping: %.0f =", double(total) / mobile);
  for (const auto& [part, b] : parts) std::printf(" %s %.0f", part.c_str(), double(b) / mobile);
  std::printf("; contacts() then adds its merged copy: %.0f\n",
              double(stepper.memoryBytes() - total) / mobile);
}
