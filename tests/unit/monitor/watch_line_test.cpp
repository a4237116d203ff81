// swarm_watch's one-line view of a metrics row.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "monitor/core/metrics.hpp"
#include "monitor/core/watch_line.hpp"

namespace swarm::monitor {
namespace {

std::vector<std::string> names(const MeasureSet& m) {
  std::vector<std::string> out;
  for (const auto& c : metrics_columns(m)) out.push_back(c.name);
  return out;
}

TEST(WatchLine, BaseMeasures) {
  MetricsRow r;
  r.step = 5000;
  r.robots = 20;
  r.alive = 19;
  r.components = 1;
  r.coherent = true;
  r.edge_connectivity = 2;
  r.vertex_connectivity = 1;
  r.area = 24512.4;
  r.axial_ratio = 1.25;
  r.forward = 0.8612;
  r.delivered_components = 2;
  const MeasureSet m;
  const auto line = watch_line(names(m), metrics_numbers(r, m), 100000, 0);
  EXPECT_EQ(line,
            "step 5000/100000 (5%)  alive 19/20  components 1 (radio 2)  coherent yes  edge 2  vertex 1  area 24512  "
            "axial 1.25  forward 0.86");
}

TEST(WatchLine, OptionalMeasuresWithoutSpreadsAndBaselines) {
  const MeasureSet m{true, 3, true};
  MetricsRow r;
  r.step = 1000;
  r.coherent = false;
  r.progress = 12.345;
  r.swarm_distance = 30.0;
  r.swarm_distance_sd = 4.0;
  r.group_distance = {10.0, 20.0, kNoValue};
  r.group_distance_sd = {1.0, 2.0, kNoValue};
  r.mindist.assign(9, 7.5);
  r.mindist_baseline.assign(9, 3.0);
  r.insider_share = 0.25;
  const auto line = watch_line(names(m), metrics_numbers(r, m), 0, 0);
  EXPECT_NE(line.find("step 1000  "), std::string::npos) << line;
  EXPECT_NE(line.find("coherent no"), std::string::npos);
  EXPECT_NE(line.find("progress 12.3"), std::string::npos);
  EXPECT_NE(line.find("group1_distance 20.0"), std::string::npos);
  EXPECT_NE(line.find("group2_distance -"), std::string::npos) << "no value shows as -";
  EXPECT_NE(line.find("mindist_2_1 7.5"), std::string::npos);
  EXPECT_NE(line.find("insider_share 0.25"), std::string::npos);
  EXPECT_EQ(line.find("_sd"), std::string::npos);
  EXPECT_EQ(line.find("baseline"), std::string::npos);
}

TEST(WatchLine, CutToTheTerminalWidthAndMissingColumns) {
  const MeasureSet m{true, 3, false};
  MetricsRow r;
  const auto line = watch_line(names(m), metrics_numbers(r, m), 100, 40);
  EXPECT_EQ(line.size(), 40u);
  // A sample shorter than its columns (or no columns yet) does not crash.
  EXPECT_EQ(watch_line({}, {}, 0, 0).substr(0, 7), "step - ");
}

}  // namespace
}  // namespace swarm::monitor
