#include "world_server/dds/fault_desk.hpp"


namespace swarm::world {

using wire::TopicKind;

FaultDesk::FaultDesk(dds_entity_t pp, const wire::RunKey& key)
    : t_fault_(wire::make_topic(pp, TopicKind::kFault)),
      t_reply_(wire::make_topic(pp, TopicKind::kFaultReply)),
      t_order_(wire::make_topic(pp, TopicKind::kProcess)),
      reader_(wire::make_reader(pp, t_fault_.get(), TopicKind::kFault, "")),
      reply_(wire::make_writer(pp, t_reply_.get(), TopicKind::kFaultReply, "", wire::mark(key, wire::kWorldRole, pp))),
      orders_(wire::make_writer(pp, t_order_.get(), TopicKind::kProcess, "", wire::mark(key, wire::kWorldRole, pp))),
      from_cli_(reader_.get(), key, wire::kFaultRole) {}

std::vector<input::LiveFault> FaultDesk::take() {
  std::vector<input::LiveFault> faults;
  wire::take_each<swarm_wire_FaultCommand>(reader_.get(), 16, [&](const swarm_wire_FaultCommand& c,
                                                                   const dds_sample_info_t& info) {
    if (!info.valid_data) return;
    input::LiveFault f{c.seq, c.fault_yaml ? c.fault_yaml : "", from_cli_.accepts(info), ""};
    if (!f.from_cli && from_cli_.rejected() <= 20) {
      const auto p = wire::publisher_of(reader_.get(), info.publication_handle);
      f.sender = p ? wire::guid_prefix_hex(p->participant) : std::string("(gone)");
    }
    faults.push_back(std::move(f));
  });
  return faults;
}

void FaultDesk::reply(std::int64_t seq, const LiveFaultReply& reply) {
  swarm_wire_FaultReply r{};
  r.seq = seq;
  r.accepted = reply.accepted;
  r.at = reply.at;
  r.id = const_cast<char*>(reply.id.c_str());
  r.message = const_cast<char*>(reply.message.c_str());
  wire::write(reply_.get(), r);
}

void FaultDesk::order(const ProcessOrder& o, std::int64_t step) {
  swarm_wire_ProcessOrder m{};
  m.robot = o.robot;
  m.action = static_cast<uint8_t>(o.action);
  m.step = step;
  wire::write(orders_.get(), m);
}

}  // namespace swarm::world
