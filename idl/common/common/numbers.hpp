// The one definition of pi in the tree.
#pragma once

#include <numbers>

namespace swarm {

inline constexpr double kPi = std::numbers::pi;

}  // namespace swarm
