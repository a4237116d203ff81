// Live faults (swarm fault) in, replies out; process orders out to the
// launchers. The policy (what is accepted, when it starts) is the core's: each
// command read goes to the Stepper (input::LiveFault), whose reply comes back here.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dds/dds.hpp"
#include "world_server/core/stepper.hpp"

namespace swarm::world {

class FaultDesk {
 public:
  /// On participant `pp`; `first_index` numbers the first live fault (after
  /// the scenario's timeline). The writers carry the world's mark for the run
  /// `key`; fault commands count only from writers with `swarm fault`'s mark.
  FaultDesk(dds_entity_t pp, const wire::RunKey& key);

  dds_entity_t reader() const { return reader_.get(); }
  /// Launchers listening for process orders.
  std::uint32_t launchers() const { return wire::matched_readers(orders_.get()); }

  /// Reads live fault commands, for the Stepper. One from an unmarked writer
  /// (from_cli false) is counted here; the Stepper neither applies nor answers it.
  std::vector<input::LiveFault> take();
  /// Answers live fault `seq`.
  void reply(std::int64_t seq, const LiveFaultReply& reply);
  /// Fault commands refused for their writer.
  std::uint64_t rejected() const { return from_cli_.rejected(); }

  /// Publishes one process order at `step`.
  void order(const ProcessOrder& o, std::int64_t step);

 private:
  wire::Entity t_fault_, t_reply_, t_order_;
  wire::Entity reader_, reply_, orders_;
  wire::SenderCheck from_cli_;
};

}  // namespace swarm::world
