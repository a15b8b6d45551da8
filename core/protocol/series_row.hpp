#pragma once
// One row of a deposition's time series (the run file's /series).
namespace rods {

struct SeriesRow {
  double time, inserted, kinetic_energy, contacts, max_overlap, steps_per_second;
  // In-situ columns, written only when the scene asks for them (output.in_situ).
  double coordination = 0, kinetic_rotational = 0;
};

}  // namespace rods
