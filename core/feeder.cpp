#include "feeder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "contact_geometry.hpp"

namespace rods {

Feeder::Feeder(const FeedSpec& spec, std::uint32_t rod_shape)
    : spec_(spec), shape_(rod_shape), rng_(spec.seed) {
  if (spec.try_every_steps < 1)
    throw std::invalid_argument("feeder: try_every_steps = " + std::to_string(spec.try_every_steps) +
                                "; it must be at least 1 (1: tries at every step)");
}

double Feeder::slabTop(const World& w, std::size_t first_slab, std::vector<double>& area) const {
  constexpr double kDense = 0.3;
  // The top of the highest slab (one rod length thick) in which the rods that touch something fill
  // at least 30 % of the area: freshly inserted rods (not touching) and rods flying above the
  // deposit (rarely touching, sparse) do not lift the insertion line. Only slabs from first_slab
  // on are summed (each over the same rods in the same order as a full count); -1: none of them
  // is that full.
  const ParticleStore& p = w.particles;
  const double slab = std::max(1.0, spec_.aspect_ratio);
  const double y_from = std::max(0.0, (double(first_slab) - 1.0) * slab);  // a slab below, for rounding
  area.clear();
  for (int i = p.first_mobile; i < p.size(); ++i) {
    const double y = p.y[0][i];
    if (!(y >= y_from) || p.contact_count[i] == 0) continue;
    const std::size_t k = static_cast<std::size_t>(y / slab);
    if (k < first_slab) continue;
    if (k - first_slab >= area.size()) area.resize(k - first_slab + 1, 0.0);
    area[k - first_slab] += w.area(i);
  }
  for (std::size_t k = area.size(); k-- > 0;)
    if (area[k] >= kDense * slab * spec_.box_width) return double(first_slab + k + 1) * slab;
  return -1.0;
}

double Feeder::depositTop(const World& w) const {
  std::vector<double> area;
  return std::max(0.0, slabTop(w, 0, area));
}

double Feeder::depositTopNear(const World& w) {
  // The top moves little between calls: when a slab from two below the last top on is full enough,
  // the highest such slab is the top, and the rods below need no sums.
  const double slab = std::max(1.0, spec_.aspect_ratio);
  double top = top_slab_ >= 2 ? slabTop(w, top_slab_ - 2, slab_area_) : -1.0;
  if (top < 0) top = std::max(0.0, slabTop(w, 0, slab_area_));
  top_slab_ = static_cast<std::size_t>(std::lround(top / slab));
  return top;
}

double Feeder::lineFor(double deposit_top) const {
  const double d = spec_.aspect_ratio;
  if (spec_.mode == FeedMode::FixedHeight)
    return spec_.insert_height > 0 ? spec_.insert_height : spec_.box_height - d;
  return std::min(deposit_top + spec_.drop_height * d + 0.5 * d, spec_.box_height - 0.5 * d);
}

double Feeder::insertionHeight(const World& w) const {
  return lineFor(spec_.mode == FeedMode::FixedHeight ? 0.0 : depositTop(w));
}

int Feeder::columnOf(double x) const {
  const int last = static_cast<int>(column_start_.size()) - 2;
  return std::clamp(static_cast<int>(std::floor(x / column_width_)), 0, last);
}

void Feeder::gatherNeighbours(const World& w, double y_low, double y_high) {
  const ParticleStore& p = w.particles;
  if (reach_.size() != w.shapes.size() || reach_known_for_ != p.size()) {
    reach_.resize(w.shapes.size());
    for (std::size_t k = 0; k < w.shapes.size(); ++k) reach_[k] = w.shapes[k].boundingRadius();
    double mobile_reach = 0;
    for (int i = p.first_mobile; i < p.size(); ++i) mobile_reach = std::max(mobile_reach, reach_[p.shape[i]]);
    mobile_reach_ = mobile_reach;
    reach_known_for_ = p.size();
  }
  wall_ends_.assign(p.first_mobile, CoreEnds{});  // the walls (particles 0.. first_mobile - 1): always tested
  placed_.clear();
  placed_ends_.clear();
  // A rod whose centre is farther in y than any candidate's reach plus its own cannot touch one
  // (misses() would say so): 1 w more than that, to be safe from rounding.
  const double margin = 0.5 * (spec_.aspect_ratio - 1.0) + mobile_reach_ + 0.55 + 1.0;
  const double lo = y_low - margin, hi = y_high + margin;
  const std::vector<double>& y = p.y[0];
  unsorted_.clear();
  for (int i = p.first_mobile; i < p.size(); ++i)
    if (y[i] >= lo && y[i] <= hi) unsorted_.push_back(i);
  // File them by column (a counting sort).
  column_width_ = std::max(1.0, spec_.aspect_ratio);
  const int columns = static_cast<int>(std::ceil(spec_.box_width / column_width_)) + 1;
  column_start_.assign(columns + 1, 0);
  column_of_.resize(unsorted_.size());
  for (std::size_t k = 0; k < unsorted_.size(); ++k) {
    column_of_[k] = columnOf(p.x[0][unsorted_[k]]);
    ++column_start_[column_of_[k] + 1];
  }
  for (int k = 0; k < columns; ++k) column_start_[k + 1] += column_start_[k];
  fill_.assign(column_start_.begin(), column_start_.end() - 1);
  rods_.resize(unsorted_.size());
  for (std::size_t k = 0; k < unsorted_.size(); ++k) rods_[fill_[column_of_[k]]++] = unsorted_[k];
  rod_ends_.assign(rods_.size(), CoreEnds{});
}

bool Feeder::misses(const World& w, int i, CoreEnds& ends, const Vec2& p0, const Vec2& p1, const Vec2& mid,
                    double half) const {
  const ParticleStore& p = w.particles;
  const Shape& s = w.shapes[p.shape[i]];
  const Vec2 c = p.position(i);
  const double clearance = 0.5 + s.radius + 0.05;
  const double bound = half + (reach_[p.shape[i]] - s.radius) + clearance;  // no contact beyond it
  if ((c - mid).squaredNorm() > bound * bound) return true;
  if (!ends.known) {
    coreSegment(w, i, ends.q0, ends.q1);
    ends.known = true;
  }
  return !(coreDistance(p0, p1, ends.q0, ends.q1) < clearance);
}

bool Feeder::fits(const World& w, const Vec2& p0, const Vec2& p1) {
  const Vec2 mid = 0.5 * (p0 + p1);
  const double half = 0.5 * (p1 - p0).norm();
  // Most tries fail on a rod near them: the rods of the try's own column are tested first, then
  // the other columns it can reach (1 w more than the reach, for rounding), the walls last.
  const double reach = half + mobile_reach_ + 0.55 + 1.0;
  const int own = columnOf(mid.x()), first = columnOf(mid.x() - reach), last = columnOf(mid.x() + reach);
  // Within a column the newest rods come first: those are the ones still in the band.
  for (int k = column_start_[own + 1]; k-- > column_start_[own];)
    if (!misses(w, rods_[k], rod_ends_[k], p0, p1, mid, half)) return false;
  for (int column = first; column <= last; ++column) {
    if (column == own) continue;
    for (int k = column_start_[column + 1]; k-- > column_start_[column];)
      if (!misses(w, rods_[k], rod_ends_[k], p0, p1, mid, half)) return false;
  }
  for (std::size_t k = 0; k < placed_.size(); ++k)
    if (!misses(w, placed_[k], placed_ends_[k], p0, p1, mid, half)) return false;
  // The walls too: a long rod fed low could cut the floor.
  for (std::size_t k = 0; k < wall_ends_.size(); ++k)
    if (!misses(w, static_cast<int>(k), wall_ends_[k], p0, p1, mid, half)) return false;
  return true;
}

int Feeder::feed(World& w, double t) {
  // The step number decides, not a counter of the feeder's: a resumed run tries at the same steps.
  if (spec_.try_every_steps > 1 && w.step % static_cast<std::uint64_t>(spec_.try_every_steps) != 0) return 0;
  const double d = spec_.aspect_ratio;
  const double half = 0.5 * (d - 1.0);
  const int due = std::min(spec_.count, static_cast<int>(std::floor(t * spec_.rate)) + 1);
  int added = 0;
  double gathered_for = NAN;  // the insertion line the neighbour list was gathered for
  while (inserted_ < due) {
    const double base = lineFor(spec_.mode == FeedMode::FixedHeight ? 0.0 : depositTopNear(w));
    const double top = std::min(base + d, spec_.box_height - 0.5 * d);
    if (!(base == gathered_for)) {
      gatherNeighbours(w, std::min(base, top), std::max(base, top));
      gathered_for = base;
    }
    bool placed = false;
    for (int attempt = 0; attempt < 20 && !placed; ++attempt) {
      // Every draw is taken in the same order whatever happens, so the run is reproducible.
      const double x = rng_.uniform(0.5 * d + 0.05, spec_.box_width - 0.5 * d - 0.05);
      // Spread over one rod length above the line, so that a fast feed does not crowd one height.
      const double y = std::min(base + rng_.uniform(0.0, d), spec_.box_height - 0.5 * d);
      const double angle = rng_.uniform(0.0, std::numbers::pi);
      const double dir = rng_.uniform(0.0, 2.0 * std::numbers::pi);
      const double speed = spec_.max_speed * rng_.uniform();
      const double spin = rng_.uniform(-spec_.max_spin, spec_.max_spin);
      const Vec2 c(x, y), u(std::cos(angle) * half, std::sin(angle) * half);
      if (!fits(w, c - u, c + u)) continue;
      w.addParticle(shape_, c, angle, speed * Vec2(std::cos(dir), std::sin(dir)), spin);
      placed_.push_back(w.particles.size() - 1);  // the next rod of this call must miss it too
      placed_ends_.emplace_back();
      placed = true;
    }
    if (!placed) break;
    ++inserted_;
    ++added;
  }
  return added;
}

}  // namespace rods
