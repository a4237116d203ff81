#include "monitor/dds/watch_node.hpp"
#include "common/run_folder.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "dds/dds.hpp"
#include "monitor/core/watch_line.hpp"

namespace swarm::monitor {
namespace {

using Clock = std::chrono::steady_clock;
using wire::Entity;
using wire::TopicKind;

/// The launcher's final status of the run, once it has written it.
std::optional<std::string> launcher_status(const std::string& run_dir) {
  // Half-written or not yet there: ask again later.
  const auto j = run_folder::read_summary(run_dir);
  if (!j || !run_folder::finished(*j)) return std::nullopt;
  return (*j)["status"].get<std::string>();
}

}  // namespace

int run_watch(const WatchOptions& opt, const std::atomic<bool>& stop) {
  // Short lease: a watcher that goes away is forgotten quickly.
  Entity pp = wire::make_participant(opt.domain, 5.0);
  Entity t_info = wire::make_topic(pp.get(), TopicKind::kRunInfo);
  Entity t_measures = wire::make_topic(pp.get(), TopicKind::kMeasures);
  Entity info_reader = wire::make_reader(pp.get(), t_info.get(), TopicKind::kRunInfo, "");
  Entity measures_reader = wire::make_reader(pp.get(), t_measures.get(), TopicKind::kMeasures, "");
  Entity t_event = wire::make_topic(pp.get(), TopicKind::kEvent);
  Entity event_reader = wire::make_reader(pp.get(), t_event.get(), TopicKind::kEvent, "");
  Entity waitset(dds_create_waitset(pp.get()), "dds_create_waitset");
  for (dds_entity_t r : {info_reader.get(), measures_reader.get(), event_reader.get()}) {
    const dds_entity_t cond = wire::check(dds_create_readcondition(r, DDS_ANY_STATE), "readcondition");
    wire::check(dds_waitset_attach(waitset.get(), cond, 0), "dds_waitset_attach");
  }

  std::vector<std::string> columns;
  std::string status, run_id;
  std::int64_t steps = 0;
  std::vector<double> values;
  std::int64_t shown_step = -1;
  bool have_info = false, have_values = false;
  const auto t_begin = Clock::now();
  auto last_file_check = t_begin;
  auto show = [&](bool final) {
    if (!have_values && !final) {
      if (opt.refresh) std::fprintf(opt.out, "\r[watch] waiting for the first sample of %s ", opt.run_dir.c_str());
      std::fflush(opt.out);
      return;
    }
    if (!have_values) return;
    const auto step = static_cast<std::int64_t>(values.empty() ? -1 : values[0]);
    if (step == shown_step && !opt.refresh) return;
    shown_step = step;
    const std::string line = watch_line(columns, values, steps, opt.width > 1 ? opt.width - 1 : 0);
    if (opt.refresh) {
      // Clear the rest of the terminal line: the previous line may have been longer.
      std::fprintf(opt.out, "\r%s\033[K", line.c_str());
    } else {
      std::fprintf(opt.out, "%s\n", line.c_str());
    }
    std::fflush(opt.out);
  };

  for (;;) {
    if (stop) {
      if (opt.refresh) std::fprintf(opt.out, "\n");
      return 130;
    }
    dds_attach_t xs[3];
    wire::check(dds_waitset_wait(waitset.get(), xs, 3, DDS_MSECS(250)), "dds_waitset_wait");
    // Events (faults, robots lost and back, ...) get a line each, above the refreshing one.
    wire::take_each<swarm_wire_RunEvent>(event_reader.get(), 64, [&](const swarm_wire_RunEvent& e, const dds_sample_info_t& info) {
      if (!info.valid_data) return;
      std::string line = "event step " + std::to_string(e.step) + " " + (e.kind ? e.kind : "");
      if (e.robot >= 0) line += " robot " + std::to_string(e.robot);
      if (e.detail && *e.detail) line += ": " + std::string(e.detail);
      std::fprintf(opt.out, "%s%s\n", opt.refresh ? "\r\033[K" : "", line.c_str());
      if (opt.refresh && have_values) shown_step = -1;  // redraw the measures line below it
    });
    wire::take_each<swarm_wire_RunInfo>(info_reader.get(), 4, [&](const swarm_wire_RunInfo& m, const dds_sample_info_t& info) {
      if (!info.valid_data) return;
      have_info = true;
      columns.clear();
      for (uint32_t i = 0; i < m.columns._length; ++i) columns.emplace_back(m.columns._buffer[i] ? m.columns._buffer[i] : "");
      status = m.status ? m.status : "";
      run_id = m.run_id ? m.run_id : "";
      steps = m.steps;
    });
    bool fresh = false;
    wire::take_each<swarm_wire_MeasuresSample>(measures_reader.get(), 16, [&](const swarm_wire_MeasuresSample& m, const dds_sample_info_t& info) {
      if (!info.valid_data) return;
      values = wire::copy_sequence<double>(m.values);
      have_values = true;
      fresh = true;
    });
    const bool ended = have_info && status != "running";
    if (fresh || ended || !have_values || shown_step < 0) show(ended);
    if (ended) {
      std::fprintf(opt.out, "%srun %s: %s\n", opt.refresh && have_values ? "\n" : "", run_id.c_str(), status.c_str());
      return 0;
    }
    const auto now = Clock::now();
    // The monitor may be gone for good (killed and not restarted): the
    // launcher's summary is the last word.
    if (now - last_file_check > std::chrono::seconds(1)) {
      last_file_check = now;
      if (auto st = launcher_status(opt.run_dir)) {
        show(true);
        std::fprintf(opt.out, "%srun %s: %s\n", opt.refresh && have_values ? "\n" : "", opt.run_dir.c_str(), st->c_str());
        return 0;
      }
    }
    if (!have_info && now - t_begin > std::chrono::duration<double>(opt.timeout_s)) {
      std::fprintf(opt.out, "%s", opt.refresh ? "\n" : "");
      std::fflush(opt.out);
      std::fprintf(stderr, "swarm_watch: no monitor answered on domain %d within %.0f s\n", opt.domain, opt.timeout_s);
      return 1;
    }
  }
}

}  // namespace swarm::monitor
