// swarm view's pose stream: the world's ground truth every view.pose_interval
// steps, on the snapshot topic in a partition of its own ("swarm_view"),
// best-effort and volatile, written only while a viewer's reader is matched.
// With no viewer it costs one matched-status query every pose_interval steps.
#pragma once

#include <cstdint>
#include <string>

#include "dds/dds.hpp"

namespace swarm::world {

class World;

/// The partition of the view stream (the monitor reads the default one only).
inline constexpr const char* kViewPartition = "swarm_view";

class ViewStream {
 public:
  /// A writer of `snapshot_topic` on participant `pp`, carrying the world's `mark`.
  ViewStream(dds_entity_t pp, dds_entity_t snapshot_topic, std::int64_t pose_interval, const std::string& mark);
  /// Writes the world's poses when `step` is due and a viewer listens.
  void maybe_publish(std::int64_t step, const World& world);

 private:
  wire::Entity pub_;
  wire::Entity writer_;
  std::int64_t interval_;
};

}  // namespace swarm::world
