// Box2D behind a plain interface: circular robot bodies driven as differential
// drives, static obstacles, fixed time step (one step of simulated time).
// No Box2D type leaves physics.cpp.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "scenario/scenario.hpp"
#include "world_server/core/medium.hpp"

namespace swarm::world {

struct PhysicsParams {
  double body_radius = 2.0;  ///< units
  double density = 1.0;
};

class Physics {
 public:
  Physics(const PhysicsParams& params, std::span<const Pose> initial,
          std::span<const scenario::Obstacle> obstacles);
  ~Physics();
  Physics(const Physics&) = delete;
  Physics& operator=(const Physics&) = delete;

  /// Commands robot i for the next step: forward speed v (units per step) along
  /// its heading and turn rate omega (radians per step, counter-clockwise).
  void drive(int i, double v, double omega);
  /// Advances one step: bodies move, contacts are resolved.
  void step();
  Pose pose(int i) const;
  int size() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarm::world
