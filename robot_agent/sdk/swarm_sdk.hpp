// The robot SDK: a controller of your own as one class, run as the robot
// processes of a swarm run with one scenario key (agent_command). The class
// sees what the built-in controller sees (robot_agent/core/controller.hpp:
// Observation in, Decision out) and runs on the same DDS edge, so the world,
// the monitor, the launcher's supervision and the faults treat it exactly as
// the built-in robot_agent. See robot_agent/README.md, "Writing your own robot
// program", and robot_agent/examples/neighbour_keeper.hpp.
//
//   #include "robot_agent/sdk/swarm_sdk.hpp"
//   class MyController {
//    public:
//     explicit MyController(const swarm::sdk::Context& ctx);
//     swarm::sdk::Decision step(const swarm::sdk::Observation& obs);  // required
//     swarm::sdk::Status status() const;                              // optional: for poses.csv
//   };
//   int main(int argc, char** argv) { return swarm::sdk::run<MyController>(argc, argv); }
//
// CMake: target_link_libraries(my_robot PRIVATE swarm_sdk).
#pragma once

#include <concepts>
#include <cstdint>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "robot_agent/core/controller.hpp"
#include "robot_agent/dds/agent_main.hpp"
#include "scenario/scenario.hpp"

namespace swarm::sdk {

// The types of the built-in controller (robot_agent/core/controller.hpp).
using agent::Decision;     ///< wheels, hold_until, wake_mask, optional broadcast
using agent::Message;      ///< a radio message: sender, round, flags, neighbours, tfs
using agent::MotionKind;   ///< forward, turn, reverse, stop (odometry shares in metrics.csv)
using agent::Observation;  ///< step, the three IR sensors, the light sensor, messages heard since the last call
using agent::State;        ///< the state recorded in poses.csv
using agent::Status;       ///< what the record shows of the robot (poses.csv)
using agent::Wheels;       ///< wheel speeds in units per step
using agent::kFlagRed;
using agent::kWakeIrBack;
using agent::kWakeIrLeft;
using agent::kWakeIrRight;
using agent::kWakeLight;

/// A bad program argument (Context::integer etc.): the program exits 2 with this one line.
using agent::BadArgument;

/// What a controller is made from: the robot's id and seed, the run's scenario,
/// motion helpers at the scenario's speed and turn rate, and the program's own
/// arguments. It outlives the controller (a reference may be kept).
class Context {
 public:
  /// `args`: the program's own arguments, `--name value`, `--name=value` or a
  /// bare `--name` (a flag). Throws BadArgument for anything else.
  Context(int id, const scenario::Scenario& s, std::uint64_t seed, const std::vector<std::string>& args);

  int id() const { return id_; }
  /// The robot's own seed, derived from the run seed as the built-in
  /// controller's: draw every random number from it and the records stay a
  /// function of the seed (lockstep).
  std::uint64_t seed() const { return seed_; }
  const scenario::Scenario& scenario() const { return *s_; }
  int robots() const { return s_->robots; }
  int cadence() const { return s_->cadence; }   ///< steps between two broadcasts of the built-in robots
  double speed() const { return s_->speed; }    ///< forward speed, units per step
  double turn_rate() const;                     ///< radians per step, turning on the spot
  double wheelbase() const { return 2.0 * s_->body_radius; }

  /// Wheel speeds as the built-in controller sets them: forward at speed x
  /// `factor`, turning on the spot at the turn rate (direction +1
  /// counter-clockwise, -1 clockwise), reversing at speed, stopped.
  Wheels forward(double factor = 1.0) const;
  Wheels turn(int direction) const;
  Wheels reverse() const;
  Wheels stop() const;
  /// Steps a turn by `angle_rad` takes at the turn rate (rounded, >= 0).
  std::int64_t turn_steps(double angle_rad) const;

  /// The program's own arguments: the value of --name, or `fallback` when it
  /// is absent. A value that does not parse is a BadArgument.
  long long integer(const std::string& name, long long fallback) const;
  double number(const std::string& name, double fallback) const;
  std::string text(const std::string& name, const std::string& fallback) const;
  /// --name, --name=true|false|1|0.
  bool flag(const std::string& name) const;
  /// Arguments given but never asked for (the SDK refuses them after construction).
  std::vector<std::string> unused() const;

 private:
  const std::string* find(const std::string& name) const;

  int id_;
  const scenario::Scenario* s_;
  std::uint64_t seed_;
  std::vector<std::pair<std::string, std::string>> args_;  // name (without --), value ("" for a bare flag)
  mutable std::set<std::string> asked_;
};

namespace detail {

template <class C>
concept HasStatus = requires(const C& c) {
  { c.status() } -> std::convertible_to<Status>;
};

/// A user's class behind the edge's Brain interface.
template <class C>
class Adapter final : public agent::Brain {
 public:
  explicit Adapter(const Context& ctx) : c_(ctx) {}
  Decision step(const Observation& obs) override { return c_.step(obs); }
  Status status() const override {
    if constexpr (HasStatus<C>) {
      return c_.status();
    } else {
      return Status{};
    }
  }

 private:
  C c_;
};

using Factory = std::function<std::unique_ptr<agent::Brain>(const Context&)>;
/// The SDK's main: the shared agent main (robot_agent/dds/agent_main.hpp) with
/// the program's own arguments, a Context, and `make`.
int run_program(int argc, char** argv, const Factory& make);

}  // namespace detail

/// The whole `main` of a robot program: `return swarm::sdk::run<MyController>(argc, argv);`.
/// C needs a constructor from `const Context&` and `Decision step(const Observation&)`;
/// `Status status() const` is optional (default: State::kForward, degree 0).
template <class C>
int run(int argc, char** argv) {
  static_assert(std::is_constructible_v<C, const Context&>, "the controller needs a constructor C(const swarm::sdk::Context&)");
  static_assert(requires(C& c, const Observation& o) {
    { c.step(o) } -> std::convertible_to<Decision>;
  }, "the controller needs Decision step(const Observation&)");
  return detail::run_program(argc, argv,
                             [](const Context& ctx) -> std::unique_ptr<agent::Brain> { return std::make_unique<detail::Adapter<C>>(ctx); });
}

}  // namespace swarm::sdk
