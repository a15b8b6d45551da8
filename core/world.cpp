#include "world.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "feature_key.hpp"

namespace rods {

std::uint32_t World::addShape(const Shape& s) {
  if (s.vertexCount() < 1 || s.vertexCount() > FeatureKey::kMaxVertices)
    throw std::invalid_argument("shape must have 1.." + std::to_string(FeatureKey::kMaxVertices) +
                                " vertices, got " + std::to_string(s.vertexCount()));
  if (!(s.radius >= 0.0) || !std::isfinite(s.radius))
    throw std::invalid_argument("shape sweep radius must be finite and >= 0, got " + std::to_string(s.radius));
  for (std::size_t k = 0; k < s.vertices.size(); ++k) {
    if (!std::isfinite(s.vertices[k].x()) || !std::isfinite(s.vertices[k].y()))
      throw std::invalid_argument("shape vertex " + std::to_string(k) + " is not finite");
    if (s.vertices.size() > 2 && s.vertices[k] == s.vertices[(k + 1) % s.vertices.size()])
      throw std::invalid_argument("shape vertices " + std::to_string(k) + " and " +
                                  std::to_string((k + 1) % s.vertices.size()) + " coincide (a zero-length edge)");
  }
  // A rod whose core has zero length is a disk: one vertex, no edge (an edge of zero length would
  // have no direction for its contacts).
  if (s.vertices.size() == 2 && s.vertices[0] == s.vertices[1]) {
    shapes.push_back(Shape{{s.vertices[0]}, s.radius});
    return static_cast<std::uint32_t>(shapes.size() - 1);
  }
  shapes.push_back(s);
  return static_cast<std::uint32_t>(shapes.size() - 1);
}

namespace {
std::uint32_t nextId(const World& w) {
  if (static_cast<std::size_t>(w.particles.size()) > FeatureKey::kMaxId)
    throw std::length_error("too many particles for the 24-bit contact key");
  return static_cast<std::uint32_t>(w.particles.size());
}
}  // namespace

std::uint32_t World::addParticle(std::uint32_t shape, const Vec2& pos, double angle,
                                 const Vec2& vel, double omega) {
  if (shape >= shapes.size()) throw std::out_of_range("unknown shape index");
  const AreaMoments m = areaMoments(shapes[shape]);
  const std::uint32_t pid = nextId(*this);
  particles.add(pid, shape, params.density * m.area, params.density * m.second_moment, false, pos,
                angle, vel, omega, params.dt);
  return pid;
}

std::uint32_t World::addWall(const Vec2& a, const Vec2& b, double radius) {
  const WallPlacement wp = makeWall(a, b, radius);
  const std::uint32_t shape = addShape(wp.shape);
  const std::uint32_t pid = nextId(*this);
  particles.add(pid, shape, 1.0, 1.0, true, wp.centre, wp.angle, Vec2(0, 0), 0.0, params.dt);
  return pid;
}

double World::meanMobileMass() const {
  const ParticleStore& p = particles;
  if (p.mobileCount() == 0) return 0.0;
  double sum = 0;
  for (int i = p.first_mobile; i < p.size(); ++i) sum += p.mass[i];
  return sum / p.mobileCount();
}

double World::kineticEnergy() const {
  const ParticleStore& p = particles;
  const double dt = params.dt;
  double e = 0;
  for (int i = p.first_mobile; i < p.size(); ++i) e += p.kineticEnergy(i, dt);
  return e;
}

void coreSegment(const World& w, int i, Vec2& q0, Vec2& q1) {
  const ParticleStore& p = w.particles;
  const Shape& s = w.shapes[p.shape[i]];
  const Vec2 c = p.position(i);
  if (s.vertexCount() != 2) {
    q0 = q1 = c;
    return;
  }
  const Vec2 u(std::cos(p.th[0][i]), std::sin(p.th[0][i]));
  q0 = c + s.vertices[0].x() * u;
  q1 = c + s.vertices[1].x() * u;
}

void addBox(World& w, double width, double height, double r) {
  if (!(width > 0) || !(height > 0)) throw std::invalid_argument("box width and height must be > 0");
  w.addWall(Vec2(-2 * r, -r), Vec2(width + 2 * r, -r), r);   // bottom
  w.addWall(Vec2(-r, 0), Vec2(-r, height), r);               // left
  w.addWall(Vec2(width + r, 0), Vec2(width + r, height), r); // right
}

}  // namespace rods
