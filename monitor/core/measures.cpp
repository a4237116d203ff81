#include "monitor/core/measures.hpp"

#include <nlohmann/json.hpp>
#include <regex>

#include "monitor/core/metrics.hpp"

namespace swarm::monitor {
namespace {

#define SWARM_FIELD(f) [](const MetricsRow& r, std::size_t) { return static_cast<double>(r.f); }
#define SWARM_ITEM(f) [](const MetricsRow& r, std::size_t i) { return i < r.f.size() ? r.f[i] : kNoValue; }

constexpr auto A = When::kAlways;
constexpr auto E = Mean::kEveryRow;
constexpr auto V = Mean::kRowsWithValue;

// clang-format off
// name, integer, when, mean, unit, can be negative, label, watch format, watch word, value
// (built on first use: a RunMeans made during static initialisation still finds it)
const std::vector<Measure>& table() {
  static const std::vector<Measure> kMeasures = {
  {"step", true, A, Mean::kNone, "step", false, "step", nullptr, nullptr, SWARM_FIELD(step)},
  {"robots", true, A, Mean::kNone, "robots", false, "robots", nullptr, nullptr, SWARM_FIELD(robots)},
  {"alive", true, A, Mean::kNone, "robots", false, "robots alive", nullptr, nullptr, SWARM_FIELD(alive)},
  {"components", true, A, E, "count", false, "components", nullptr, nullptr, SWARM_FIELD(components)},
  {"largest", true, A, E, "robots", false, "largest component", nullptr, nullptr, SWARM_FIELD(largest)},
  {"connected", true, A, Mean::kNone, "flag", false, "connected", nullptr, nullptr, SWARM_FIELD(connected)},
  {"coherent", true, A, Mean::kNone, "flag", false, "coherent", nullptr, nullptr, SWARM_FIELD(coherent)},
  {"edge_connectivity", true, A, E, "links", false, "edge connectivity", "%.0f", "edge", SWARM_FIELD(edge_connectivity)},
  {"vertex_connectivity", true, A, E, "robots", false, "vertex connectivity", "%.0f", "vertex", SWARM_FIELD(vertex_connectivity)},
  {"area", false, A, E, "units²", false, "covered area", "%.0f", "area", SWARM_FIELD(area)},
  {"area_per_robot", false, A, E, "units²", false, "covered area per robot", nullptr, nullptr, SWARM_FIELD(area_per_robot)},
  {"area_upper", false, A, E, "units²", false, "covered area, upper estimate", nullptr, nullptr, SWARM_FIELD(area_upper)},
  {"area_packed", false, A, E, "units²", false, "covered area were neighbours packed at the IR range", nullptr, nullptr, SWARM_FIELD(area_packed)},
  {"centroid_x", false, A, Mean::kNone, "units", true, "centroid x", nullptr, nullptr, SWARM_FIELD(centroid_x)},
  {"centroid_y", false, A, Mean::kNone, "units", true, "centroid y", nullptr, nullptr, SWARM_FIELD(centroid_y)},
  {"beacon_distance", false, A, E, "units", false, "distance to the beacon", nullptr, nullptr, SWARM_FIELD(beacon_distance)},
  {"axial_ratio", false, A, E, "ratio", false, "axial ratio (north-south / east-west extent)", "%.3g", "axial", SWARM_FIELD(axial_ratio)},
  {"forward", false, A, Mean::kOdometryRows, "share", false, "moving forward", "%.2f", "forward", SWARM_FIELD(forward)},
  {"turn", false, A, Mean::kOdometryRows, "share", false, "turning", nullptr, nullptr, SWARM_FIELD(turn)},
  {"reverse", false, A, Mean::kOdometryRows, "share", false, "reversing", nullptr, nullptr, SWARM_FIELD(reverse)},
  {"stop", false, A, Mean::kOdometryRows, "share", false, "stopped", nullptr, nullptr, SWARM_FIELD(stop)},
  {"progress", false, When::kTaxis, V, "units", true, "progress toward the beacon", "%.1f", nullptr, SWARM_FIELD(progress)},
  {"swarm_distance", false, When::kSpread, V, "units", false, "whole swarm's distance to its centroid", "%.1f", nullptr, SWARM_FIELD(swarm_distance)},
  {"swarm_distance_sd", false, When::kSpread, V, "units", false, "whole swarm's distance to its centroid, standard deviation", nullptr, nullptr, SWARM_FIELD(swarm_distance_sd)},
  {"group{g}_distance", false, When::kPerGroup, V, "units", false, "group {g}'s distance to the swarm's centroid", "%.1f", nullptr, SWARM_ITEM(group_distance)},
  {"group{g}_distance_sd", false, When::kPerGroup, V, "units", false, "group {g}'s distance to the swarm's centroid, standard deviation", nullptr, nullptr, SWARM_ITEM(group_distance_sd)},
  {"mindist_{g}_{h}", false, When::kPerPair, V, "units", false, "group {g} to the nearest of group {h}", "%.1f", nullptr, SWARM_ITEM(mindist)},
  {"mindist_{g}_{h}_baseline", false, When::kPerPair, V, "units", false, "group {g} to the nearest of group {h}, at the start", nullptr, nullptr, SWARM_ITEM(mindist_baseline)},
  {"insider_share", false, When::kLocalisation, V, "share", false, "insiders", "%.2f", nullptr, SWARM_FIELD(insider_share)},
  {"outsider_share", false, When::kLocalisation, V, "share", false, "outsiders", "%.2f", nullptr, SWARM_FIELD(outsider_share)},
  {"insider_distance", false, When::kLocalisation, V, "units", false, "insiders' distance to the centroid", "%.1f", nullptr, SWARM_FIELD(insider_distance)},
  {"insider_distance_sd", false, When::kLocalisation, V, "units", false, "insiders' distance to the centroid, standard deviation", nullptr, nullptr, SWARM_FIELD(insider_distance_sd)},
  {"outsider_distance", false, When::kLocalisation, V, "units", false, "outsiders' distance to the centroid", "%.1f", nullptr, SWARM_FIELD(outsider_distance)},
  {"outsider_distance_sd", false, When::kLocalisation, V, "units", false, "outsiders' distance to the centroid, standard deviation", nullptr, nullptr, SWARM_FIELD(outsider_distance_sd)},
  {"delivered_components", true, A, V, "count", false, "delivered components", nullptr, nullptr, SWARM_FIELD(delivered_components)},
  {"delivered_edge_connectivity", true, A, V, "links", false, "delivered edge connectivity", nullptr, nullptr, SWARM_FIELD(delivered_edge_connectivity)},
  };
  return kMeasures;
}
// clang-format on

#undef SWARM_FIELD
#undef SWARM_ITEM

const char* to_string(When w) {
  switch (w) {
    case When::kAlways: return "always";
    case When::kTaxis: return "taxis";
    case When::kSpread: return "spread";
    case When::kPerGroup: return "per_group";
    case When::kPerPair: return "per_pair";
    case When::kLocalisation: return "localisation";
  }
  return "?";
}

const char* to_string(Mean m) {
  switch (m) {
    case Mean::kNone: return "none";
    case Mean::kEveryRow: return "every_row";
    case Mean::kOdometryRows: return "odometry_rows";
    case Mean::kRowsWithValue: return "rows_with_value";
  }
  return "?";
}

/// A column name's pattern as a regular expression: {g} and {h} a group number.
std::string pattern_of(const std::string& name) {
  std::string out = "^";
  for (std::size_t i = 0; i < name.size(); ++i) {
    if (name.compare(i, 3, "{g}") == 0 || name.compare(i, 3, "{h}") == 0) {
      out += "[0-9]";
      i += 2;
    } else {
      out += name[i];
    }
  }
  return out + "$";
}

}  // namespace

const std::vector<Measure>& measure_table() { return table(); }

const Measure* measure_of(const std::string& column) {
  for (const auto& m : table()) {
    if (std::regex_match(column, std::regex(pattern_of(m.name)))) return &m;
  }
  return nullptr;
}

std::string measures_json() {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const auto& m : table()) {
    list.push_back({{"name", m.name},
                    {"pattern", pattern_of(m.name)},
                    {"integer", m.integer},
                    {"when", to_string(m.when)},
                    {"mean", to_string(m.mean)},
                    {"unit", m.unit},
                    {"can_be_negative", m.can_be_negative},
                    {"label", m.label}});
  }
  nlohmann::ordered_json j = {{"version", 1}, {"measures", list}};
  return j.dump(1) + "\n";
}

}  // namespace swarm::monitor
