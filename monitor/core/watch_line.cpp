#include "monitor/core/watch_line.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "monitor/core/measures.hpp"

namespace swarm::monitor {
namespace {

std::string number(double v, const char* format) {
  if (std::isnan(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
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
    // Appended piece by piece: GCC 12's -Wrestrict misreads the chained operator+ here (a false positive).
    line += "/";
    line += std::to_string(steps);
    line += " (";
    line += number(100.0 * step / static_cast<double>(steps), "%.0f");
    line += "%)";
  }
  line += "  alive " + number(value("alive"), "%.0f") + "/" + number(value("robots"), "%.0f");
  line += "  components " + number(value("components"), "%.0f");
  // What the radio delivered, when the record has it: "components 1 (radio 2)" is a partition.
  const double delivered = value("delivered_components");
  if (!std::isnan(delivered)) line += " (radio " + number(delivered, "%.0f") + ")";
  const double coherent = value("coherent");
  line += std::string("  coherent ") + (std::isnan(coherent) ? "-" : coherent != 0.0 ? "yes" : "no");
  // Then each column the table shows on the line (measure_table(): watch_format), in order.
  for (std::size_t i = 0; i < columns.size() && i < values.size(); ++i) {
    const Measure* m = measure_of(columns[i]);
    if (!m || !m->watch_format) continue;
    line += "  " + (m->watch_word ? std::string(m->watch_word) : columns[i]) + " " + number(values[i], m->watch_format);
  }
  if (width > 0 && line.size() > width) line.resize(width);
  return line;
}

}  // namespace swarm::monitor
