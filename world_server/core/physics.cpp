#include "world_server/core/physics.hpp"

#include <box2d/box2d.h>
#include <link.h>
#include <sys/time.h>
#include <time.h>

#include <cmath>
#include <cstdint>
#include <cstring>

// Box2D 2.4.1 (Debian's build) times every b2World::Step and island solve for
// its b2Profile with b2Timer, which reads the wall clock (gettimeofday) several
// times per step; we never read b2Profile, and on this machine kind (a virtual
// machine) those reads were 10 % of the world's CPU in a lockstep profile
// (perf, 20 robots). This definition takes the place of libc's gettimeofday in
// every process that links the physics (world_server, swarm_floor, tests):
// calls from libbox2d's code get time zero (its profile reads zero), every
// other caller the wall clock, as libc would give it (from clock_gettime).
// Nothing Box2D computes depends on its timers: positions are unchanged.
namespace {

struct TextRange {
  std::uintptr_t lo = 0, hi = 0;
};

TextRange box2d_text() {
  TextRange r;
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void* data) -> int {
        if (info->dlpi_name == nullptr || std::strstr(info->dlpi_name, "libbox2d") == nullptr) return 0;
        auto* out = static_cast<TextRange*>(data);
        for (int i = 0; i < info->dlpi_phnum; ++i) {
          const auto& ph = info->dlpi_phdr[i];
          if (ph.p_type == PT_LOAD && (ph.p_flags & PF_X)) {
            out->lo = info->dlpi_addr + ph.p_vaddr;
            out->hi = out->lo + ph.p_memsz;
          }
        }
        return 1;
      },
      &r);
  return r;
}

}  // namespace

extern "C" int gettimeofday(struct timeval* __restrict tv, void* __restrict tz) noexcept {
  static const TextRange box2d = box2d_text();
  const auto caller = reinterpret_cast<std::uintptr_t>(__builtin_return_address(0));
  if (caller >= box2d.lo && caller < box2d.hi) {
    tv->tv_sec = 0;
    tv->tv_usec = 0;
    return 0;
  }
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  tv->tv_sec = ts.tv_sec;
  tv->tv_usec = static_cast<suseconds_t>(ts.tv_nsec / 1000);
  if (tz != nullptr) std::memset(tz, 0, sizeof(struct timezone));
  return 0;
}

namespace swarm::world {

struct Physics::Impl {
  b2World world{b2Vec2(0.0f, 0.0f)};
  std::vector<b2Body*> bodies;  // owned by `world`
  // Box2D stores positions as floats: an increment of 0.01 at 600 units loses
  // 0.3 %. The world origin therefore follows the swarm (b2World::ShiftOrigin),
  // and `origin` (double) is added back on the way out.
  Eigen::Vector2d origin{0.0, 0.0};
  std::int64_t steps = 0;

  b2Vec2 local(const Eigen::Vector2d& p) const {
    return b2Vec2(static_cast<float>(p.x() - origin.x()), static_cast<float>(p.y() - origin.y()));
  }
  void recentre() {
    if (bodies.empty()) return;
    double x = 0.0, y = 0.0;
    for (const b2Body* b : bodies) {
      x += b->GetPosition().x;
      y += b->GetPosition().y;
    }
    const double n = static_cast<double>(bodies.size());
    const b2Vec2 c(static_cast<float>(x / n), static_cast<float>(y / n));
    if (c.Length() < 16.0f) return;
    world.ShiftOrigin(c);
    origin += Eigen::Vector2d(c.x, c.y);
  }
};

Physics::Physics(const PhysicsParams& params, std::span<const Pose> initial,
                 std::span<const scenario::Obstacle> obstacles)
    : impl_(std::make_unique<Impl>()) {
  impl_->world.SetAllowSleeping(false);
  if (!initial.empty()) {
    Eigen::Vector2d c{0.0, 0.0};
    for (const auto& pose : initial) c += pose.position;
    impl_->origin = c / static_cast<double>(initial.size());
  }
  for (const auto& o : obstacles) {
    b2BodyDef def;
    def.type = b2_staticBody;
    b2Body* body = impl_->world.CreateBody(&def);
    if (o.kind == scenario::Obstacle::Kind::kDisc) {
      b2CircleShape c;
      c.m_p = impl_->local(o.centre);
      c.m_radius = static_cast<float>(o.radius);
      body->CreateFixture(&c, 0.0f);
    } else {
      std::vector<b2Vec2> pts;
      for (const auto& v : o.vertices) pts.push_back(impl_->local(v));
      b2PolygonShape p;
      p.Set(pts.data(), static_cast<int32>(pts.size()));
      body->CreateFixture(&p, 0.0f);
    }
  }
  for (const auto& pose : initial) {
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.position = impl_->local(pose.position);
    def.angle = static_cast<float>(pose.theta);
    def.allowSleep = false;
    def.bullet = false;
    b2Body* body = impl_->world.CreateBody(&def);
    b2CircleShape c;
    c.m_radius = static_cast<float>(params.body_radius);
    b2FixtureDef fd;
    fd.shape = &c;
    fd.density = static_cast<float>(params.density);
    fd.friction = 0.0f;
    fd.restitution = 0.0f;
    body->CreateFixture(&fd);
    impl_->bodies.push_back(body);
  }
}

Physics::~Physics() = default;

void Physics::drive(int i, double v, double omega) {
  b2Body* b = impl_->bodies[static_cast<std::size_t>(i)];
  const float a = b->GetAngle();
  // One step of simulated time is one Box2D second, so velocities are per step.
  b->SetLinearVelocity(b2Vec2(static_cast<float>(v) * std::cos(a), static_cast<float>(v) * std::sin(a)));
  b->SetAngularVelocity(static_cast<float>(omega));
}

void Physics::step() {
  impl_->world.Step(1.0f, 8, 3);
  if (++impl_->steps % 64 == 0) impl_->recentre();
}

Pose Physics::pose(int i) const {
  const b2Body* b = impl_->bodies[static_cast<std::size_t>(i)];
  Pose p;
  p.position = Eigen::Vector2d(b->GetPosition().x, b->GetPosition().y) + impl_->origin;
  p.theta = b->GetAngle();
  return p;
}

int Physics::size() const { return static_cast<int>(impl_->bodies.size()); }

}  // namespace swarm::world
