// runScalingBench as a library call: options out of range are refused before any bed is built,
// naming the option, the value and what is allowed (rods bench's own checks catch them earlier
// on the command line, so only this test sees these messages), and the timed points on a tiny
// bed relate as documented (speed-up and efficiency against the first point).
#include "test_dir.hpp"
#include <catch2/catch.hpp>

#include <algorithm>

#include <filesystem>

#include "scaling_bench.hpp"

using namespace rods;
namespace fs = std::filesystem;

namespace {

std::string errorOf(ScalingBenchOptions o) {
  try {
    runScalingBench(o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("bench options out of range are refused naming the option", "[bench]") {
  const fs::path cache = test::scratchDir("rods_test_scaling_bench_refused");
  fs::remove_all(cache);
  ScalingBenchOptions o;
  o.cache_dir = cache.string();
  o.progress = false;
  const auto with = [&](auto change) {
    ScalingBenchOptions bad = o;
    change(bad);
    return errorOf(bad);
  };
  CHECK(with([](auto& b) { b.count = 0; }) == "--n must be at least 1 rod, not 0");
  CHECK(with([](auto& b) { b.aspect_ratio = 0.5; }) == "--d must be between 1 and 50, not 0.500000");
  CHECK(with([](auto& b) { b.aspect_ratio = 51; }) == "--d must be between 1 and 50, not 51.000000");
  CHECK(with([](auto& b) { b.bond_number = -1; }) == "--bo must be >= 0");
  CHECK(with([](auto& b) { b.seconds = 0; }) == "--seconds must be in (0, 3600]");
  CHECK(with([](auto& b) { b.seconds = 4000; }) == "--seconds must be in (0, 3600]");
  CHECK(with([](auto& b) { b.rounds = 0; }) == "--rounds must be 1..100, not 0");
  CHECK(with([](auto& b) { b.threads = {1, 0}; }) == "--threads: each count must be 1..4096, not 0");
  CHECK(with([](auto& b) { b.threads = {5000}; }) == "--threads: each count must be 1..4096, not 5000");
  // The first bad option is the one named.
  CHECK(with([](auto& b) { b.count = 0; b.threads = {0}; }) == "--n must be at least 1 rod, not 0");
  CHECK(!fs::exists(cache));  // refused before any bed was built
}

TEST_CASE("the bench times each thread count on one settled bed", "[bench]") {
  const fs::path cache = test::scratchDir("rods_test_scaling_bench_points");
  fs::remove_all(cache);
  ScalingBenchOptions o;
  o.count = 40;
  o.aspect_ratio = 2;
  o.threads = {1, 2};
  o.seconds = 0.01;
  o.cache_dir = cache.string();
  o.progress = false;
  const ScalingResult r = runScalingBench(o);
  CHECK(r.rods == 40);
  CHECK(r.bed_built);
  CHECK(r.bed_file.rfind(cache.string(), 0) == 0);
  CHECK(fs::exists(r.bed_file));
  REQUIRE(r.points.size() == 2);
  const ScalingPoint &p1 = r.points[0], &p2 = r.points[1];
  CHECK(p1.threads == 1);
  CHECK(p2.threads == 2);
  for (const ScalingPoint& p : r.points) {
    CHECK(p.steps >= 10);
    CHECK(p.steps % 10 == 0);
    CHECK(p.seconds >= 0.01);
    CHECK(p.particle_steps_per_s == Approx(double(p.steps) * 40 / p.seconds));
  }
  CHECK(p1.speedup == 1);
  CHECK(p1.efficiency == 1);
  CHECK(p2.speedup == Approx(p2.particle_steps_per_s / p1.particle_steps_per_s));
  CHECK(p2.efficiency == Approx(p2.speedup / 2));
  for (const ScalingPoint& p : r.points) CHECK(p.round_rates == std::vector<double>{p.particle_steps_per_s});
  // Rounds: every thread count timed in each, the median round kept with every round's speed.
  o.rounds = 3;
  const ScalingResult rr = runScalingBench(o);
  CHECK_FALSE(rr.bed_built);  // the second call finds the bed in the cache
  REQUIRE(rr.points.size() == 2);
  for (const ScalingPoint& p : rr.points) {
    REQUIRE(p.round_rates.size() == 3);
    std::vector<double> sorted = p.round_rates;
    std::sort(sorted.begin(), sorted.end());
    CHECK(p.particle_steps_per_s == sorted[1]);
    CHECK(p.particle_steps_per_s == Approx(double(p.steps) * 40 / p.seconds));
  }
  CHECK(rr.points[1].speedup == Approx(rr.points[1].particle_steps_per_s / rr.points[0].particle_steps_per_s));
  const std::string table = scalingTable(rr);
  CHECK(table.find("rounds: min - max") != std::string::npos);
  CHECK(table.find("(medians of 3 rounds") != std::string::npos);
  CHECK(scalingJson(rr).find("\"rounds\": [") != std::string::npos);
  fs::remove_all(cache);
}
