#include "launcher/fault_cli.hpp"
#include "common/run_folder.hpp"

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <thread>

#include "common/exit_codes.hpp"
#include "common/text_file.hpp"
#include "dds/dds.hpp"
#include "launcher/agents.hpp"
#include "launcher/cyclone_config.hpp"
#include "launcher/security.hpp"
#include "scenario/faults.hpp"
#include "scenario/scenario.hpp"

namespace swarm::launcher {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// A file's text; "" when it cannot be read (not a run folder, or not yet).
std::string read_text(const fs::path& p) { return text_file::read_text_if(p).value_or(""); }

bool matched(dds_entity_t writer, dds_entity_t reader) {
  dds_publication_matched_status_t w{};
  dds_subscription_matched_status_t r{};
  wire::check(dds_get_publication_matched_status(writer, &w), "publication matched status");
  wire::check(dds_get_subscription_matched_status(reader, &r), "subscription matched status");
  return w.current_count > 0 && r.current_count > 0;
}

}  // namespace

int fault_command(const std::string& run_dir, const std::vector<std::string>& words, double timeout_s) {
  const fs::path dir(run_dir);
  scenario::Scenario s;
  scenario::Fault f;
  try {
    if (!fs::exists(run_folder::path(dir, run_folder::File::kScenario))) {
      throw scenario::ScenarioError("swarm fault: key 'RUN_DIR': value '" + run_dir + "': not a run folder (no scenario.yaml)");
    }
    s = scenario::load(run_folder::path(dir, run_folder::File::kScenario).string(), {});
    f = scenario::parse_fault_words(words, "swarm fault", s.robots, 0);
  } catch (const scenario::ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return exit_code::kBadInput;
  }
  if (fs::exists(run_folder::path(dir, run_folder::File::kSummary))) {
    std::cerr << "swarm fault: " << run_dir << ": the run has ended (summary.json is written)\n";
    return exit_code::kFailed;
  }
  const std::string domain_text = read_text(run_folder::path(dir, run_folder::File::kDomain));
  std::string config = read_text(run_folder::path(dir, run_folder::File::kWatchXml));
  if (fs::exists(run_folder::path(dir, run_folder::File::kDistributed))) {
    // A distributed run: from a host other than the world's (a copy of the run
    // folder), talk to the world from this host's own address.
    try {
      const DistributedInfo info = read_distributed(run_folder::path(dir, run_folder::File::kDistributed).string());
      const std::string here = local_address_towards(info.world);
      if (!here.empty() && here != info.world) {
        config = cyclone_xml(distributed_layout(info, here), Role::kWatcher);
        if (security::run_secured(dir.string())) {
          config = security::with_security(
              config, security::security_section(fs::absolute(security::pki_dir(dir.string())).string(), security::kWatcher));
        }
      }
    } catch (const InputError& e) {
      std::cerr << "swarm fault: " << e.what() << "\n";
      return exit_code::kBadInput;
    }
  }
  if (domain_text.empty() || config.empty()) {
    std::cerr << "swarm fault: " << run_dir << ": no dds/domain or dds/watch.xml in the run folder\n";
    return exit_code::kFailed;
  }
  const auto d = static_cast<dds_domainid_t>(std::stoi(domain_text));
  try {
    wire::Entity domain(dds_create_domain(d, config.c_str()), "dds_create_domain");
    wire::Entity pp = wire::make_participant(d, 10.0);
    wire::Entity t_fault = wire::make_topic(pp.get(), wire::TopicKind::kFault);
    wire::Entity t_reply = wire::make_topic(pp.get(), wire::TopicKind::kFaultReply);
    // The run's secret (dds/secret) vouches for this writer; replies count only from the run's world.
    const wire::RunKey key = wire::read_run_key(run_folder::path(dir, run_folder::File::kSecret).string());
    wire::Entity writer =
        wire::make_writer(pp.get(), t_fault.get(), wire::TopicKind::kFault, "", wire::mark(key, wire::kFaultRole, pp.get()));
    wire::Entity reader = wire::make_reader(pp.get(), t_reply.get(), wire::TopicKind::kFaultReply, "");
    wire::SenderCheck from_world(reader.get(), key, wire::kWorldRole);
    const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (!matched(writer.get(), reader.get())) {
      if (Clock::now() > deadline) {
        std::cerr << "swarm fault: " << run_dir << ": no world answered on DDS domain " << d << " within "
                  << timeout_s << " s (has the run ended?)\n";
        return exit_code::kFailed;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::mt19937_64 rng(std::random_device{}() ^ static_cast<std::uint64_t>(getpid()));
    swarm_wire_FaultCommand c{};
    c.seq = static_cast<long long>(rng() >> 1);
    c.fault_yaml = f.yaml.data();
    wire::write(writer.get(), c);
    for (;;) {
      bool answered = false;
      int code = 0;
      wire::take_each<swarm_wire_FaultReply>(reader.get(), 16, [&](const swarm_wire_FaultReply& r,
                                                                    const dds_sample_info_t& info) {
        if (!info.valid_data || r.seq != c.seq || !from_world.accepts(info)) return;
        answered = true;
        if (r.accepted) {
          std::cout << "swarm fault: accepted: id " << (r.id ? r.id : "") << ", from step " << r.at << ": " << f.yaml
                    << "\n";
        } else {
          std::cerr << (r.message ? r.message : "swarm fault: rejected") << "\n";
          code = 2;
        }
      });
      if (answered) return code;
      if (Clock::now() > deadline) {
        std::cerr << "swarm fault: " << run_dir << ": the world did not answer within " << timeout_s << " s\n";
        return exit_code::kFailed;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  } catch (const wire::DdsError& e) {
    std::cerr << "swarm fault: " << e.what() << "\n";
    return exit_code::kFailed;
  }
}

}  // namespace swarm::launcher
