#include "world_server/core/physics.hpp"

#include <box2d/box2d.h>

#include <cmath>

namespace swarm::world {

struct Physics::Impl {
  b2World world{b2Vec2(0.0f, 0.0f)};
  std::vector<b2Body*> bodies;  // owned by `world`
};

Physics::Physics(const PhysicsParams& params, std::span<const Pose> initial,
                 std::span<const scenario::Obstacle> obstacles)
    : impl_(std::make_unique<Impl>()) {
  impl_->world.SetAllowSleeping(false);
  for (const auto& o : obstacles) {
    b2BodyDef def;
    def.type = b2_staticBody;
    b2Body* body = impl_->world.CreateBody(&def);
    if (o.kind == scenario::Obstacle::Kind::kDisc) {
      b2CircleShape c;
      c.m_p.Set(static_cast<float>(o.centre.x()), static_cast<float>(o.centre.y()));
      c.m_radius = static_cast<float>(o.radius);
      body->CreateFixture(&c, 0.0f);
    } else {
      std::vector<b2Vec2> pts;
      for (const auto& v : o.vertices) pts.emplace_back(static_cast<float>(v.x()), static_cast<float>(v.y()));
      b2PolygonShape p;
      p.Set(pts.data(), static_cast<int32>(pts.size()));
      body->CreateFixture(&p, 0.0f);
    }
  }
  for (const auto& pose : initial) {
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.position.Set(static_cast<float>(pose.position.x()), static_cast<float>(pose.position.y()));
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

void Physics::step() { impl_->world.Step(1.0f, 8, 3); }

Pose Physics::pose(int i) const {
  const b2Body* b = impl_->bodies[static_cast<std::size_t>(i)];
  Pose p;
  p.position = {b->GetPosition().x, b->GetPosition().y};
  p.theta = b->GetAngle();
  return p;
}

int Physics::size() const { return static_cast<int>(impl_->bodies.size()); }

}  // namespace swarm::world
