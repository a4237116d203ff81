#include "world_server/dds/view_stream.hpp"

#include <vector>

#include "world_server/core/world.hpp"
#include "world_server/dds/convert.hpp"

namespace swarm::world {

ViewStream::ViewStream(dds_entity_t pp, dds_entity_t snapshot_topic, std::int64_t pose_interval, const std::string& mark)
    : interval_(pose_interval < 1 ? 1 : pose_interval) {
  dds_qos_t* pq = dds_create_qos();
  const char* parts[] = {kViewPartition};
  dds_qset_partition(pq, 1, parts);
  pub_ = wire::Entity(dds_create_publisher(pp, pq, nullptr), "dds_create_publisher");
  dds_delete_qos(pq);
  // A viewer that falls behind loses poses; it never holds the world back.
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  if (!mark.empty()) dds_qset_userdata(q, mark.data(), mark.size());
  writer_ = wire::Entity(dds_create_writer(pub_.get(), snapshot_topic, q, nullptr), "dds_create_writer");
  dds_delete_qos(q);
}

void ViewStream::maybe_publish(std::int64_t step, const World& world) {
  if (step % interval_ != 0) return;
  if (wire::matched_readers(writer_.get()) == 0) return;
  const auto truth = world.truth();
  std::vector<swarm_wire_RobotTruth> rs(truth.size());
  for (std::size_t i = 0; i < truth.size(); ++i) robot_truth_to_wire(truth[i], rs[i]);
  swarm_wire_WorldSnapshot m{};
  m.step = step;
  m.wakes = world.wakes();
  wire::borrow(m.robots, rs);
  wire::write(writer_.get(), m);
}

}  // namespace swarm::world
