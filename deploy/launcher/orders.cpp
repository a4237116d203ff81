#include "launcher/orders.hpp"

#include <signal.h>

#include <fstream>
#include <optional>

#include "dds/dds.hpp"

namespace swarm::launcher {

struct ProcessOrders::Dds {
  wire::Entity domain, pp, topic, reader;  // deleted in reverse order
  std::optional<wire::SenderCheck> from_world;
};

ProcessOrders::ProcessOrders(int domain, const std::string& config_xml) : dds_(std::make_unique<Dds>()) {
  const auto d = static_cast<dds_domainid_t>(domain);
  // The domain with this configuration, for this process only (its children get their own).
  dds_->domain = wire::Entity(dds_create_domain(d, config_xml.c_str()), "dds_create_domain");
  dds_->pp = wire::make_participant(d, 10.0);
  dds_->topic = wire::make_topic(dds_->pp.get(), wire::TopicKind::kProcess);
  dds_->reader = wire::make_reader(dds_->pp.get(), dds_->topic.get(), wire::TopicKind::kProcess, "");
  // Orders count only from the run's world.
  dds_->from_world.emplace(dds_->reader.get(), wire::run_key_from_env(), wire::kWorldRole);
}

ProcessOrders::~ProcessOrders() = default;

int ProcessOrders::serve(AgentFleet& fleet, process::Children& kids, const std::string& log) {
  int done = 0;
  wire::take_each<swarm_wire_ProcessOrder>(dds_->reader.get(), 64, [&](const swarm_wire_ProcessOrder& o,
                                                                        const dds_sample_info_t& info) {
    if (!info.valid_data) return;
    if (!dds_->from_world->accepts(info)) return;
    const pid_t pid = fleet.pid_of(o.robot);
    if (pid <= 0) return;  // another launcher's robot
    std::ofstream out(log, std::ios::app);
    out << "swarm: step " << o.step << ": ";
    switch (o.action) {
      case 0:
        kids.signal(pid, SIGKILL);
        killed_.insert(pid);
        out << "killed robot " << o.robot << " (pid " << pid << ")\n";
        break;
      case 1:
        kids.signal(pid, SIGSTOP);
        stopped_[pid] = o.robot;
        out << "froze robot " << o.robot << " (pid " << pid << ")\n";
        break;
      case 2:
        kids.signal(pid, SIGCONT);
        stopped_.erase(pid);
        out << "thawed robot " << o.robot << " (pid " << pid << ")\n";
        break;
      case 3: {
        if (kids.running(pid)) kids.signal(pid, SIGKILL);
        killed_.insert(pid);
        stopped_.erase(pid);
        const pid_t fresh = fleet.start(o.robot);
        out << "restarted robot " << o.robot << " (pid " << pid << " -> " << fresh << ")\n";
        break;
      }
      default:
        out << "ignored an order with unknown action " << static_cast<int>(o.action) << "\n";
        return;
    }
    ++done;
  });
  carried_out_ += done;
  return done;
}

std::uint64_t ProcessOrders::rejected() const { return dds_->from_world->rejected(); }

void ProcessOrders::thaw_all(process::Children& kids) {
  for (const auto& [pid, robot] : stopped_) {
    if (kids.running(pid)) kids.signal(pid, SIGCONT);
  }
  stopped_.clear();
}

}  // namespace swarm::launcher
