// Live faults (swarm fault) in, replies out; process orders out to the
// launchers. The policy (what is accepted, when it starts) is the core's
// take_live_fault (world_server/core/live_faults.hpp).
#pragma once

#include <cstdint>
#include <string>

#include "dds/dds.hpp"
#include "world_server/core/world.hpp"

namespace swarm::world {

class FaultDesk {
 public:
  /// On participant `pp`; `first_index` numbers the first live fault (after
  /// the scenario's timeline). The writers carry the world's mark for the run
  /// `key`; fault commands count only from writers with `swarm fault`'s mark.
  FaultDesk(dds_entity_t pp, int robots, int first_index, const wire::RunKey& key);

  dds_entity_t reader() const { return reader_.get(); }
  /// Launchers listening for process orders.
  std::uint32_t launchers() const { return wire::matched_readers(orders_.get()); }

  /// Reads live fault commands: each is scheduled or rejected, answered and
  /// recorded; the run goes on. One from an unmarked writer is neither applied
  /// nor answered: a message_rejected row (the first 20) and a count.
  void take(World& world);
  /// Fault commands refused for their writer.
  std::uint64_t rejected() const { return from_cli_.rejected(); }

  /// Publishes one process order at `step`.
  void order(const ProcessOrder& o, std::int64_t step);

 private:
  int robots_;
  int index_;
  wire::Entity t_fault_, t_reply_, t_order_;
  wire::Entity reader_, reply_, orders_;
  wire::SenderCheck from_cli_;
};

}  // namespace swarm::world
