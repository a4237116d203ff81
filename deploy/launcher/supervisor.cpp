#include "launcher/supervisor.hpp"

#include <algorithm>
#include <utility>

namespace swarm::launcher {

Supervisor::Supervisor(Policy policy, std::string world_log, std::string monitor_log)
    : policy_(policy), world_log_(std::move(world_log)), monitor_log_(std::move(monitor_log)) {}

void Supervisor::ask(std::vector<Order>& out, Child child, double now_s) {
  out.push_back({Order::Kind::kAskToStop, child});
  auto& when = child == Child::kWorld ? world_asked_ : monitor_asked_;
  if (!when) when = now_s;
}

void Supervisor::fail(const std::string& message) {
  outcome_.status = "failed";
  outcome_.message = message;
  outcome_.code = exit_code::kFailed;
}

std::vector<Order> Supervisor::on_stop_signal(int count, double now_s) {
  std::vector<Order> out;
  if (!interrupting_) {
    interrupting_ = true;
    outcome_.status = "interrupted";
    outcome_.code = exit_code::kInterrupted;
    // The world ends the run and tells the monitor, which records it and exits.
    if (!world_done_) ask(out, Child::kWorld, now_s);
    else ask(out, Child::kMonitor, now_s);
  }
  // A second Ctrl-C: no more waiting.
  if (count >= 2) out.push_back({Order::Kind::kKillAll});
  return out;
}

std::vector<Order> Supervisor::on_world_exit(int code, double now_s) {
  std::vector<Order> out;
  world_done_ = true;
  world_ended_ = now_s;
  if (code != 0 && outcome_.status != "interrupted") {
    fail("world_server exited with code " + std::to_string(code) + " (see " + world_log_ + ")");
  }
  if (!monitor_done_ && code != 0) ask(out, Child::kMonitor, now_s);
  return out;
}

std::vector<Order> Supervisor::on_monitor_exit(int code, double now_s) {
  std::vector<Order> out;
  if (!world_done_ && code != 0 && !monitor_asked_ && monitor_restarts_ < policy_.monitor_restarts) {
    // The monitor died mid-run: a replacement resumes the same run folder at once,
    // while the world still holds the snapshots the dead one had not acknowledged.
    ++monitor_restarts_;
    out.push_back({Order::Kind::kRestartMonitor, Child::kMonitor});
    return out;
  }
  monitor_done_ = true;
  // Exit 0 means it recorded the final snapshot; the world may still be flushing.
  if (!world_done_ && code != 0) {
    fail("monitor exited with code " + std::to_string(code) + " before the run ended (see " + monitor_log_ + ")");
    ask(out, Child::kWorld, now_s);
  }
  return out;
}

void Supervisor::on_agent_exit(int code, bool ordered) {
  // A clean exit is an agent told to stop; anything else is a robot failure,
  // which the world records as the robot's loss while the run goes on.
  if (code != 0 && !ordered) ++agents_lost_;
  if (code == exit_code::kBadInput && !ordered) ++agents_refused_;
}

std::vector<Order> Supervisor::on_monitor_restart_failed(const std::string& why, double now_s) {
  std::vector<Order> out;
  monitor_done_ = true;
  fail("could not restart the monitor: " + why);
  ask(out, Child::kWorld, now_s);
  return out;
}

std::vector<Order> Supervisor::tick(double now_s, std::optional<std::uintmax_t> record_size) {
  std::vector<Order> out;
  if (!monitor_progress_) monitor_progress_ = now_s;
  // The monitor may still be working through its queue of snapshots: wait for
  // it while its record grows, but not forever.
  if (wants_record_size()) {
    if (record_size && *record_size != record_size_) {
      record_size_ = *record_size;
      monitor_progress_ = now_s;
    }
    if (now_s - std::max(world_ended_, *monitor_progress_) > policy_.monitor_quiet_s) ask(out, Child::kMonitor, now_s);
  }
  if (world_asked_ && !world_done_ && now_s - *world_asked_ > policy_.grace_s) out.push_back({Order::Kind::kKill, Child::kWorld});
  if (monitor_asked_ && !monitor_done_ && now_s - *monitor_asked_ > policy_.grace_s) {
    out.push_back({Order::Kind::kKill, Child::kMonitor});
  }
  return out;
}

Outcome Supervisor::finish(bool record_completed) const {
  Outcome o = outcome_;
  if (agents_refused_ > 0 && o.status != "interrupted") {
    o.status = "failed";
    o.code = exit_code::kBadInput;
    o.message = "the robot program refused its input: " + std::to_string(agents_refused_) + " agent" +
                (agents_refused_ == 1 ? "" : "s") + " exited with code 2";
    return o;
  }
  if (o.status == "completed" && !record_completed) {
    o.status = "failed";
    o.code = exit_code::kFailed;
    if (o.message.empty()) o.message = "the monitor did not record the final step";
  }
  return o;
}

}  // namespace swarm::launcher
