#include "world_server/dds/shards.hpp"

#include <algorithm>

#include "world_server/dds/run_files.hpp"

namespace swarm::world {

using wire::TopicKind;

std::vector<Shard> make_shards(const NodeOptions& opt, int n, int shard_size) {
  std::vector<Shard> shards(static_cast<std::size_t>(std::max(1, (n + shard_size - 1) / shard_size)));
  for (std::size_t k = 0; k < shards.size(); ++k) {
    auto& sh = shards[k];
    sh.pp = wire::make_participant(static_cast<dds_domainid_t>(opt.domain + static_cast<int>(k)), opt.lease_s);
    sh.t_cmd = wire::make_topic(sh.pp.get(), TopicKind::kCommand);
    sh.t_frame = wire::make_topic(sh.pp.get(), TopicKind::kFrame);
    sh.t_hello = wire::make_topic(sh.pp.get(), TopicKind::kHello);
    sh.cmd_reader = wire::make_reader(sh.pp.get(), sh.t_cmd.get(), TopicKind::kCommand, "");
    sh.hello_reader = wire::make_reader(sh.pp.get(), sh.t_hello.get(), TopicKind::kHello, "r*");
    // Every writer the domain's discovery finds: those of the world's own topics must be the world's.
    sh.publications = wire::Entity(dds_create_reader(sh.pp.get(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr),
                                   "dds_create_reader DCPSPublication");
  }
  write_world_ready(opt.run_dir);
  return shards;
}

std::vector<wire::Entity> make_frame_writers(const std::vector<Shard>& shards, int n, int shard_size, const wire::RunKey& key) {
  std::vector<wire::Entity> ws;
  ws.reserve(static_cast<std::size_t>(n));
  std::vector<std::string> marks;  // one per shard: a mark names its participant
  for (const auto& sh : shards) marks.push_back(wire::mark(key, wire::kWorldRole, sh.pp.get()));
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i / shard_size);
    const auto& sh = shards[k];
    // A write never blocks (max_blocking_time 0): it may be made in a receive
    // thread, which must stay free to take the acknowledgements it would wait
    // for. World_node's send() waits for a full history itself, in the main thread.
    ws.push_back(
        wire::make_writer(sh.pp.get(), sh.t_frame.get(), TopicKind::kFrame, wire::robot_partition(i), marks[k], 0));
  }
  return ws;
}

}  // namespace swarm::world
