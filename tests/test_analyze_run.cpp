// `rods analyze` on a real (small) deposition: the packing read back from the run file carries
// the weight of the rods on the walls, and /analysis plus the CSV files are written.
#include "test_dir.hpp"
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "analyze_run.hpp"
#include "deposition_run.hpp"
#include "hdf5_file.hpp"

using namespace rods;

TEST_CASE("the packing of a settled run balances its weight; analyze writes its results", "[analyze]") {
  // 40 rods of d = 3 under g = 400 land within 0.13 s and come to rest by t = 1 s.
  SceneConfig c = SceneConfig::fromString(
      "[particles]\ncount = 40\naspect_ratio = 3\n[model]\ngravity = 400\nbond_number = 10\n"
      "[feed]\nrate = 1000\nmode = \"fixed\"\ninsert_height = 1.6\n"
      "[stop]\nke_orders = 12\nmax_relax_time = 1.0\n[output]\npicture = false\n",
      "settle.toml");
  const std::string dir = rods::test::scratchDir("rods-test-analyze").string();
  std::filesystem::remove_all(dir);
  DepositionOptions o;
  o.out_dir = dir;
  o.quiet = true;
  o.threads = 2;
  const DepositionResult r = runDeposition(c, o);
  INFO("KE per rod at the end " << r.kinetic_energy_per_particle);

  const analysis::Packing p = packingFromRunFile(r.run_file);
  REQUIRE(p.rodCount() == 40);
  // Balance: the walls push up with the total weight. The rods still vibrate (speeds ~0.01-0.1
  // w/s, single rods out of balance by up to ~0.8 m g in one step's forces), so the sum is only
  // checked to 10 %; a wrong sign for wall contacts would give -100 %.
  double wall_force_y = 0, weight = 0;
  for (int k = 0; k < p.contactCount(); ++k)
    if (p.b[k] < 0) wall_force_y += p.fy[k];
  for (int i = 0; i < p.rodCount(); ++i) weight += p.density * p.area[i] * p.gravity;
  CHECK(wall_force_y == Approx(weight).epsilon(0.1));

  const AnalyzeSummary s = analyzeRunFile(r.run_file);
  CHECK(s.rods == 40);
  CHECK(s.aspect_ratio == Approx(3.0));
  CHECK(s.bulk_fraction > 0.3);
  CHECK(s.bulk_fraction < 0.95);
  {
    const h5::File f(r.run_file, h5::File::ReadOnly);
    CHECK(f.attributeReal("/analysis", "bulk_fraction") == s.bulk_fraction);
    CHECK(f.length("/analysis/orientation/density") == 36);
    CHECK(f.length("/analysis/particle_stress/phi") == 40);
    CHECK(f.length("/analysis/particle_stress/sigma") == 160);
  }
  for (const char* csv : {"density", "orientation", "correlation", "principal", "pressure", "summary"})
    CHECK(std::filesystem::file_size(dir + "/analysis/" + csv + ".csv") > 10);
  analyzeRunFile(r.run_file);  // analysing again replaces /analysis
  CHECK(h5::File(r.run_file, h5::File::ReadOnly).length("/analysis/orientation/theta") == 36);

  // Pairs detected beyond d_c without force are listed in /final but are not contacts (a settled
  // packing rarely has any: this checks that everything else is kept).
  {
    const h5::File f(r.run_file, h5::File::ReadOnly);
    const auto overlap = f.readReal("/final/contacts/overlap"), force = f.readReal("/final/contacts/force");
    const auto a = f.read<std::uint64_t>("/final/contacts/a"), b = f.read<std::uint64_t>("/final/contacts/b");
    const double d_c = f.attributeReal("/scene", "model.cohesion_range");
    std::size_t kept = 0, beyond = 0;
    for (std::size_t k = 0; k < overlap.size(); ++k) {
      const bool forceless = force[2 * k] == 0.0 && force[2 * k + 1] == 0.0;
      if (overlap[k] < -d_c && forceless) ++beyond;
      else if (a[k] >= 3 || b[k] >= 3) ++kept;  // ids 0-2 are the walls: wall-wall never occurs
    }
    INFO(beyond << " forceless pairs beyond d_c, " << kept << " contacts");
    CHECK(static_cast<std::size_t>(p.contactCount()) == kept);
  }

  // The averaged analysis continues the final checkpoint and balances the settled packing.
  analysis::AnalysisOptions fine;  // the pile is a few rod widths high: load lines every 0.3 w
  fine.load_line_spacing_in_d = 0.1;
  const AnalyzeSummary avg = analyzeRunFile(r.run_file, fine, parseAveraging("auto", 2));
  CHECK(avg.averaged());
  CHECK(avg.averaging.residual_median < kAveragingTolerance);
  CHECK(avg.averaging.displacement_median < 1e-2);
  CHECK(avg.rods == 40);
  CHECK(h5::File(r.run_file, h5::File::ReadOnly).attributeReal("/analysis", "average_seconds") > 0);

  // The load across each line plus the walls' support above it is the weight above it: static
  // equilibrium of the rods above, up to the averaged network's imbalance (median < 0.05 m g
  // per rod; seen: 7e-4 m g at most). Measuring the force on the lower rod instead would miss
  // by twice the load, tens of rod weights.
  std::vector<double> vertical, support, weight_above;
  double rod_weight = 0, bulk_before = 0;
  {
    const h5::File f(r.run_file, h5::File::ReadOnly);
    vertical = f.readReal("/analysis/load/vertical_stress");
    support = f.readReal("/analysis/load/wall_support");
    weight_above = f.readReal("/analysis/load/weight");
    bulk_before = f.attributeReal("/analysis", "bulk_fraction");
    rod_weight = analysis::rodArea(3) / (f.attributeReal("/analysis", "box_width") * f.attributeReal("/analysis", "box_width"));
    CHECK(f.length("/averaged_packing/x") == 40);
    CHECK(f.length("/analysis/wall/normal_stress") == vertical.size() + 1);
  }
  REQUIRE(vertical.size() >= 3);
  CHECK(weight_above.back() > 3 * rod_weight);  // the lines reach into the pile (down to d/2 above the floor)
  for (std::size_t k = 0; k < vertical.size(); ++k) {
    INFO("line " << k << ": load " << vertical[k] << " + wall support " << support[k] << " against weight "
                 << weight_above[k] << " (one rod " << rod_weight << ")");
    CHECK(std::abs(vertical[k] + support[k] - weight_above[k]) < 0.1 * rod_weight);
  }

  // --average stored measures the stored averaged packing again without simulating: with the
  // checkpoints gone it still works and gives the same numbers.
  std::filesystem::remove_all(dir + "/checkpoints");
  const AnalyzeSummary again = analyzeRunFile(r.run_file, fine, parseAveraging("stored", 2));
  CHECK(again.averaged());
  CHECK(again.bulk_fraction == avg.bulk_fraction);
  CHECK(again.averaging.residual_median == avg.averaging.residual_median);
  CHECK(again.averaging.seconds == avg.averaging.seconds);
  {
    const h5::File f(r.run_file, h5::File::ReadOnly);
    CHECK(f.attributeReal("/analysis", "bulk_fraction") == bulk_before);
    CHECK(f.readReal("/analysis/load/vertical_stress") == vertical);
    CHECK(f.attributeReal("/analysis", "average_seconds") == avg.averaging.seconds);
    // The record reads back as it was written: what the campaign's report and rods info see.
    const AnalysisRecord back = readAnalysisRecord(f);
    CHECK(back.rods == again.rods);
    CHECK(back.seed == again.seed);
    CHECK(back.bulk_fraction == again.bulk_fraction);
    CHECK(back.bulk_y1 == again.bulk_y1);
    CHECK(back.janssen.converged == again.janssen.converged);
    CHECK(back.janssen_load.points == again.janssen_load.points);
    const bool same_error = std::isnan(again.janssen_load.h_s_error)  // fewer than 3 points
                                ? std::isnan(back.janssen_load.h_s_error)
                                : back.janssen_load.h_s_error == again.janssen_load.h_s_error;
    CHECK(same_error);
    CHECK(back.averaging.seconds == again.averaging.seconds);
    CHECK(back.averaging.steps == again.averaging.steps);
    CHECK(back.averaging.residual_p90 == again.averaging.residual_p90);
    CHECK(back.load_vertical_stress == again.load_vertical_stress);
    CHECK(back.particle_stress_sigma == again.particle_stress_sigma);
    CHECK(back.particle_stress_sigma.size() == 4 * 40);
  }
  // Analysing /final as it is keeps the stored average for later.
  analyzeRunFile(r.run_file, fine, parseAveraging("0", 2));
  CHECK(h5::File(r.run_file, h5::File::ReadOnly).attributeReal("/analysis", "average_seconds") == 0.0);
  CHECK(analyzeRunFile(r.run_file, fine, parseAveraging("stored", 2)).bulk_fraction == avg.bulk_fraction);
  // A stored average of another final state (the run was continued) is refused.
  h5::File(r.run_file, h5::File::ReadWrite).setAttribute("/averaged_packing", "state_hash", std::string("0"));
  CHECK_THROWS_WITH(analyzeRunFile(r.run_file, fine, parseAveraging("stored", 2)),
                    Catch::Contains("another final state") && Catch::Contains("--average auto"));
}

TEST_CASE("averaging needs the run's final checkpoint and says so", "[analyze]") {
  const std::string dir = rods::test::scratchDir("rods-test-analyze-nockpt").string();
  std::filesystem::remove_all(dir);
  SceneConfig c = SceneConfig::fromString(
      "[particles]\ncount = 5\naspect_ratio = 3\n[feed]\nrate = 1000\nmode = \"fixed\"\ninsert_height = 1.6\n"
      "[stop]\nmax_relax_time = 0.05\n[output]\npicture = false\n",
      "short.toml");
  DepositionOptions o;
  o.out_dir = dir;
  o.quiet = true;
  o.threads = 1;
  const DepositionResult r = runDeposition(c, o);
  std::filesystem::remove_all(dir + "/checkpoints");
  CHECK_THROWS_WITH(analyzeRunFile(r.run_file, {}, parseAveraging("auto", 1)),
                    Catch::Contains("no checkpoint") && Catch::Contains("--average 0"));
  CHECK_NOTHROW(analyzeRunFile(r.run_file, {}, parseAveraging("0", 1)));
  // Nothing was averaged, so nothing is stored to reuse.
  CHECK_THROWS_WITH(analyzeRunFile(r.run_file, {}, parseAveraging("stored", 1)),
                    Catch::Contains("no stored averaged packing") && Catch::Contains("--average auto"));
}
