#pragma once
// The slow feed of a deposition: rods enter at the top with random orientation, velocity and
// spin, at a fixed rate, never overlapping anything. The insertion line is either a fixed height
// or a fixed drop height above the current deposit (the impact speed depends on it: with a fixed
// line, late rods hit the deposit slower than early ones).
#include <cstdint>
#include <string>
#include <vector>

#include "random.hpp"
#include "world.hpp"

namespace rods {

enum class FeedMode { DropHeight, FixedHeight };

struct FeedSpec {
  int count = 300;
  double aspect_ratio = 5.0;
  double box_width = 100.0;
  double box_height = 1000.0;   // top of the walls
  FeedMode mode = FeedMode::DropHeight;
  double drop_height = 2.0;     // DropHeight: in rod lengths above the deposit top
  double insert_height = 0.0;   // FixedHeight: centre height; 0: box top minus a rod length
  double rate = 200.0;          // rods per simulated second
  double max_speed = 0.5;
  double max_spin = 2.0;
  std::uint64_t seed = 1;
  // Tries are made only at steps divisible by this (40 us at the default dt): a waiting rod's
  // spot opens as the band's rods fall, far slower than a step, so trying at every step only
  // repeats failures (it cost 5 % of a small run; rods 0.7.0). 1: every step.
  int try_every_steps = 8;
};

class Feeder {
  // A particle's core as the feeder tests it: its two end points (a rod's), or its centre twice.
  struct CoreEnds {
    bool known = false;
    Vec2 q0, q1;
  };

 public:
  Feeder(const FeedSpec& spec, std::uint32_t rod_shape);
  // Inserts every rod due by time t (the k-th is due at k / rate) that finds a free spot; a rod
  // that does not (20 tries) waits for the next call. Does nothing unless w.step is a multiple of
  // spec().try_every_steps. Returns how many were inserted.
  int feed(World& w, double t);
  int inserted() const { return inserted_; }
  bool done() const { return inserted_ >= spec_.count; }
  // Lowest centre height of the next insertion (rods go up to one rod length above it).
  double insertionHeight(const World& w) const;
  // Top of the deposit: of the highest one-rod-length slab at least 30 % filled by rods that touch
  // something (0 when empty).
  double depositTop(const World& w) const;
  const FeedSpec& spec() const { return spec_; }
  // What a checkpoint needs to continue the feed exactly: the count and the generator state.
  std::string randomState() const { return rng_.state(); }
  void restore(int inserted, const std::string& random_state) {
    inserted_ = inserted;
    rng_.setState(random_state);
  }

 private:
  // The top of the highest slab at or above first_slab that is full enough, or -1 (area: scratch).
  double slabTop(const World& w, std::size_t first_slab, std::vector<double>& area) const;
  // depositTop(w), summing only the slabs near the last call's top when that decides it.
  double depositTopNear(const World& w);
  double lineFor(double deposit_top) const;  // the insertion line over a deposit of this top
  // Whether a rod core p0-p1 misses every wall, every rod this call placed and every gathered rod
  // in the columns it can reach, by the two radii and 5 % of w to spare.
  bool fits(const World& w, const Vec2& p0, const Vec2& p1);
  // Whether it misses particle i (whose core ends are `ends`, computed when first needed).
  bool misses(const World& w, int i, CoreEnds& ends, const Vec2& p0, const Vec2& p1, const Vec2& mid, double half) const;
  // The rods whose centres lie within reach of heights y_low..y_high (every other rod is too far
  // to touch a new one), filed by columns of the box, one rod length wide, so that a try tests only
  // the columns it can reach.
  void gatherNeighbours(const World& w, double y_low, double y_high);
  int columnOf(double x) const;
  std::vector<int> placed_;              // the rods this call inserted
  std::vector<CoreEnds> wall_ends_, placed_ends_;  // wall_ends_[i]: wall particle i
  std::vector<int> rods_;                // the gathered rods, by column
  std::vector<CoreEnds> rod_ends_;
  std::vector<int> column_start_;        // rods_ of column k: [column_start_[k], column_start_[k+1])
  std::vector<int> unsorted_, column_of_, fill_;  // scratch for the filing
  double column_width_ = 1.0;
  double mobile_reach_ = 0.0;            // the largest bounding radius of a mobile particle
  int reach_known_for_ = -1;             // the particle count mobile_reach_ was found for
  std::vector<double> reach_;            // each shape's bounding radius
  std::size_t top_slab_ = 0;             // the slab index of the last deposit top (a hint only)
  std::vector<double> slab_area_;        // scratch of depositTopNear()
  FeedSpec spec_;
  std::uint32_t shape_;
  Random rng_;
  int inserted_ = 0;
};

}  // namespace rods
