#pragma once
// Settled beds for the benchmarks, built once per process and reused by every benchmark.
#include "packed_bed.hpp"
#include "serial_stepper.hpp"

namespace rods::bench {

// A packed bed settled for `settle_time` at a coarse step, then returned at the paper's dt.
inline World settledBed(int count, double d, double bo, double mu = 0.5) {
  PackedBedSpec spec;
  spec.count = count;
  spec.aspect_ratio = d;
  spec.bond_number = bo;
  ModelParams p;
  p.mu = mu;
  World w = makePackedBed(spec, p);
  const double paper_dt = w.params.dt;
  changeTimeStep(w, 2e-5);
  SerialStepper s(w);
  s.run(10000);  // 0.2 s: the weight compresses the contacts; the compression wave decays
  changeTimeStep(w, paper_dt);
  w.step = 0;
  w.time = 0;
  return w;
}

}  // namespace rods::bench
