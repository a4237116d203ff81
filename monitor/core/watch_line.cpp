#include "monitor/core/watch_line.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace swarm::monitor {
namespace {

std::string number(double v, const char* format) {
  if (std::isnan(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

std::string watch_line(const std::vector<std::string>& columns, const std::vector<double>& values, std::int64_t steps,
                       std::size_t width) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  auto value = [&](const std::string& name) {
    for (std::size_t i = 0; i < columns.size() && i < values.size(); ++i) {
      if (columns[i] == name) return values[i];
    }
    return kNaN;
  };
  const double step = value("step");
  std::string line = "step " + number(step, "%.0f");
  if (steps > 0 && !std::isnan(step)) {
    line += "/" + std::to_string(steps) + " (" + number(100.0 * step / static_cast<double>(steps), "%.0f") + "%)";
  }
  line += "  alive " + number(value("alive"), "%.0f") + "/" + number(value("robots"), "%.0f");
  line += "  components " + number(value("components"), "%.0f");
  // What the radio delivered, when the record has it: "components 1 (radio 2)" is a partition.
  const double delivered = value("delivered_components");
  if (!std::isnan(delivered)) line += " (radio " + number(delivered, "%.0f") + ")";
  const double coherent = value("coherent");
  line += std::string("  coherent ") + (std::isnan(coherent) ? "-" : coherent != 0.0 ? "yes" : "no");
  line += "  edge " + number(value("edge_connectivity"), "%.0f");
  line += "  vertex " + number(value("vertex_connectivity"), "%.0f");
  line += "  area " + number(value("area"), "%.0f");
  line += "  axial " + number(value("axial_ratio"), "%.3g");
  line += "  forward " + number(value("forward"), "%.2f");
  // The optional columns come after the 21 base ones.
  for (std::size_t i = 21; i < columns.size() && i < values.size(); ++i) {
    const std::string& name = columns[i];
    if (ends_with(name, "_sd") || ends_with(name, "_baseline") || name.rfind("delivered_", 0) == 0) continue;
    line += "  " + name + " " + number(values[i], ends_with(name, "_share") ? "%.2f" : "%.1f");
  }
  if (width > 0 && line.size() > width) line.resize(width);
  return line;
}

}  // namespace swarm::monitor
