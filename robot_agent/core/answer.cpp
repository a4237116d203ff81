#include "robot_agent/core/answer.hpp"

namespace swarm::agent {

Answer answer_for(int id, std::int64_t step, const Decision& d, const Status& st) {
  Answer a;
  a.robot = id;
  a.step = step;
  a.hold_until = d.hold_until;
  a.left = static_cast<float>(d.wheels.left);
  a.right = static_cast<float>(d.wheels.right);
  a.motion = static_cast<std::uint8_t>(d.wheels.kind);
  a.wake_mask = d.wake_mask;
  a.state = static_cast<std::uint8_t>(st.state);
  a.red = st.red;
  a.group = st.group;
  a.degree = static_cast<std::int16_t>(st.degree);
  a.insider = st.insider;
  a.outsider = st.outsider;
  a.beta = static_cast<float>(st.beta);
  a.broadcast = d.broadcast;
  return a;
}

}  // namespace swarm::agent
