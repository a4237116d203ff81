// Codes carried in octets of the wire types (idl/swarm.idl points here): the
// wake bits of MotionCommand.wake_mask and the motion kinds of
// MotionCommand.motion / RobotTruth.motion. Shared by every process so that a
// bare 1, 2, 4 or 8 never stands for a sensor.
#pragma once

#include <cstdint>

namespace swarm::wire {

/// MotionCommand.wake_mask: a change of this sensor wakes the agent before hold_until.
inline constexpr std::uint8_t kWakeIrLeft = 1u << 0;   ///< IR front-left
inline constexpr std::uint8_t kWakeIrRight = 1u << 1;  ///< IR front-right
inline constexpr std::uint8_t kWakeIrBack = 1u << 2;   ///< IR back
inline constexpr std::uint8_t kWakeLight = 1u << 3;    ///< light sensor
/// The three IR sensors (the avoidance layer watches them at every decision).
inline constexpr std::uint8_t kWakeIr = kWakeIrLeft | kWakeIrRight | kWakeIrBack;

/// MotionCommand.motion, RobotTruth.motion: what the wheels do.
inline constexpr std::uint8_t kMotionForward = 0;
inline constexpr std::uint8_t kMotionTurn = 1;
inline constexpr std::uint8_t kMotionReverse = 2;
inline constexpr std::uint8_t kMotionStop = 3;
/// Number of motion kinds (RobotTruth's steps_* counters, one per kind).
inline constexpr int kMotionKinds = 4;

}  // namespace swarm::wire
