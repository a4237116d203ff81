#include "view/live.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/run_folder.hpp"
#include "common/text_file.hpp"
#include "dds/dds.hpp"
#include "monitor/core/metrics.hpp"

namespace swarm::view {
namespace {

namespace fs = std::filesystem;
using wire::Entity;
using wire::TopicKind;

/// A file's text; "" when it cannot be read (the run has not written it yet).
std::string read_text(const fs::path& p) { return text_file::read_text_if(p).value_or(""); }

/// The partition of the world's view stream (world_server/dds/view_stream.hpp).
constexpr const char* kViewPartition = "swarm_view";

}  // namespace

LiveRun::LiveRun(std::string run_dir) : run_dir_(std::move(run_dir)), thread_([this] { loop(); }) {}

LiveRun::~LiveRun() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

nlohmann::json LiveRun::state(std::size_t measures_from, std::size_t events_from) const {
  std::lock_guard<std::mutex> lock(mu_);
  nlohmann::json j;
  j["step"] = step_;
  j["steps"] = steps_;
  j["status"] = status_;
  if (!error_.empty()) j["error"] = error_;
  j["robots"] = robots_;
  j["columns"] = columns_;
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t i = measures_from; i < measures_.size(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (double v : measures_[i]) row.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json());
    rows.push_back(std::move(row));
  }
  j["measures"] = std::move(rows);
  j["measures_total"] = measures_.size();
  nlohmann::json ev = nlohmann::json::array();
  for (std::size_t i = events_from; i < events_.size(); ++i) ev.push_back(events_[i]);
  j["events"] = std::move(ev);
  j["events_total"] = events_.size();
  return j;
}

void LiveRun::loop() {
  auto fail = [&](const std::string& what) {
    std::lock_guard<std::mutex> lock(mu_);
    error_ = what;
    status_ = "error";
  };
  // The launcher writes the domain and the watcher's configuration before it starts anything.
  const fs::path domain_file = run_folder::path(run_dir_, run_folder::File::kDomain);
  const fs::path watch_xml = run_folder::path(run_dir_, run_folder::File::kWatchXml);
  int domain = -1;
  while (!stop_) {
    std::ifstream in(domain_file);
    if (in >> domain && fs::exists(watch_xml)) break;
    domain = -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  if (stop_) return;
  try {
    // A domain of its own configuration per run: several runs can be watched at once.
    const std::string xml = read_text(watch_xml);
    Entity dom(dds_create_domain(static_cast<dds_domainid_t>(domain), xml.c_str()), "dds_create_domain");
    Entity pp = wire::make_participant(static_cast<dds_domainid_t>(domain), 5.0);
    Entity t_info = wire::make_topic(pp.get(), TopicKind::kRunInfo);
    Entity t_measures = wire::make_topic(pp.get(), TopicKind::kMeasures);
    Entity t_event = wire::make_topic(pp.get(), TopicKind::kEvent);
    Entity t_snap = wire::make_topic(pp.get(), TopicKind::kSnapshot);
    Entity info_reader = wire::make_reader(pp.get(), t_info.get(), TopicKind::kRunInfo, "");
    Entity measures_reader = wire::make_reader(pp.get(), t_measures.get(), TopicKind::kMeasures, "");
    Entity event_reader = wire::make_reader(pp.get(), t_event.get(), TopicKind::kEvent, "");
    // The pose stream: best-effort, volatile, the latest only; it never holds the world back.
    dds_qos_t* sq = dds_create_qos();
    const char* parts[] = {kViewPartition};
    dds_qset_partition(sq, 1, parts);
    Entity sub(dds_create_subscriber(pp.get(), sq, nullptr), "dds_create_subscriber");
    dds_delete_qos(sq);
    dds_qos_t* rq = dds_create_qos();
    dds_qset_reliability(rq, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_history(rq, DDS_HISTORY_KEEP_LAST, 1);
    dds_qset_durability(rq, DDS_DURABILITY_VOLATILE);
    Entity snap_reader(dds_create_reader(sub.get(), t_snap.get(), rq, nullptr), "dds_create_reader");
    dds_delete_qos(rq);

    Entity waitset(dds_create_waitset(pp.get()), "dds_create_waitset");
    for (dds_entity_t r : {info_reader.get(), measures_reader.get(), event_reader.get(), snap_reader.get()}) {
      const dds_entity_t cond = wire::check(dds_create_readcondition(r, DDS_ANY_STATE), "readcondition");
      wire::check(dds_waitset_attach(waitset.get(), cond, 0), "dds_waitset_attach");
    }
    {
      std::lock_guard<std::mutex> lock(mu_);
      status_ = "joining";
    }
    while (!stop_) {
      dds_attach_t xs[4];
      wire::check(dds_waitset_wait(waitset.get(), xs, 4, DDS_MSECS(200)), "dds_waitset_wait");
      std::lock_guard<std::mutex> lock(mu_);
      wire::take_each<swarm_wire_RunInfo>(info_reader.get(), 4, [&](const swarm_wire_RunInfo& m, const dds_sample_info_t& info) {
        if (!info.valid_data) return;
        columns_.clear();
        for (uint32_t i = 0; i < m.columns._length; ++i) columns_.emplace_back(m.columns._buffer[i] ? m.columns._buffer[i] : "");
        status_ = m.status ? m.status : "";
        steps_ = m.steps;
      });
      wire::take_each<swarm_wire_MeasuresSample>(measures_reader.get(), 64, [&](const swarm_wire_MeasuresSample& m, const dds_sample_info_t& info) {
        if (!info.valid_data) return;
        measures_.push_back(wire::copy_sequence<double>(m.values));
      });
      wire::take_each<swarm_wire_RunEvent>(event_reader.get(), 64, [&](const swarm_wire_RunEvent& e, const dds_sample_info_t& info) {
        if (!info.valid_data) return;
        events_.push_back({{"step", e.step}, {"kind", e.kind ? e.kind : ""}, {"robot", e.robot}, {"detail", e.detail ? e.detail : ""}});
      });
      wire::take_each<swarm_wire_WorldSnapshot>(snap_reader.get(), 4, [&](const swarm_wire_WorldSnapshot& s, const dds_sample_info_t& info) {
        if (!info.valid_data || s.step < step_) return;
        step_ = s.step;
        // The delivered graph's components, as the monitor records them in poses.csv.
        std::vector<monitor::RobotSample> heard(s.robots._length);
        for (uint32_t i = 0; i < s.robots._length; ++i) {
          heard[i].robot = s.robots._buffer[i].robot;
          heard[i].alive = s.robots._buffer[i].alive;
          heard[i].heard = wire::copy_sequence<int>(s.robots._buffer[i].heard);
        }
        const auto delivered = monitor::delivered_components(heard);
        nlohmann::json rs = nlohmann::json::array();
        for (uint32_t i = 0; i < s.robots._length; ++i) {
          const auto& r = s.robots._buffer[i];
          rs.push_back({r.robot, r.x, r.y, r.theta, r.state, r.red ? 1 : 0, r.group, r.degree, r.alive ? 1 : 0, r.beta,
                        delivered[i]});
        }
        robots_ = std::move(rs);
      });
    }
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

}  // namespace swarm::view
