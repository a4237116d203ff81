// swarm sweep's core without processes: parsing and its one-line errors, the
// grid (vary x zip), --quick and --set, run overrides, the tables' statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "sweep/store.hpp"
#include "sweep/sweep.hpp"

namespace swarm::sweep {
namespace {

Sweep parse_text(const std::string& text) { return parse(text, "s.yaml", SWARM_SCENARIOS_DIR); }

std::string error_of(const std::string& text) {
  try {
    parse_text(text);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

std::vector<std::vector<std::string>> table(const std::string& csv) {
  std::vector<std::vector<std::string>> out;
  std::istringstream in(csv);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::string f;
    std::istringstream ls(line);
    while (std::getline(ls, f, ',')) row.push_back(f);
    if (!line.empty() && line.back() == ',') row.push_back("");
    out.push_back(row);
  }
  return out;
}

TEST(SweepFile, GridIsTheProductFirstKeySlowestAndZipValuesGoTogether) {
  const auto s = parse_text(
      "base: default.yaml\nset: {robots: 20, noise: {level: 0.05}}\nvary: {beta: [1, 2, 5], algorithm: [alpha, beta]}\n"
      "zip: {cadence: [50, 150], coherence_cadences: [20, 7]}\nseeds: 3-5\nsteps: 1000\n");
  ASSERT_TRUE(s.base);
  EXPECT_NE(s.base->find("deploy/scenarios/default.yaml"), std::string::npos);
  EXPECT_EQ(s.set, (std::vector<std::string>{"robots=20", "noise.level=0.05"}));
  EXPECT_EQ(s.seeds, (std::vector<uint64_t>{3, 4, 5}));
  EXPECT_EQ(varied_keys(s), (std::vector<std::string>{"beta", "algorithm", "cadence", "coherence_cadences"}));
  const auto cs = cells(s);
  ASSERT_EQ(cs.size(), 12u);
  EXPECT_EQ(cs[0].name, "000_beta-1_algorithm-alpha_cadence-50");
  EXPECT_EQ(cs[1].params, (std::vector<std::pair<std::string, std::string>>{
                              {"beta", "1"}, {"algorithm", "alpha"}, {"cadence", "150"}, {"coherence_cadences", "7"}}));
  EXPECT_EQ(cs[2].params[1].second, "beta");
  EXPECT_EQ(cs[4].params[0].second, "2");
  EXPECT_EQ(cs[11].name, "011_beta-5_algorithm-beta_cadence-150");
  EXPECT_EQ(overrides(s, cs[1], 4),
            (std::vector<std::string>{"robots=20", "noise.level=0.05", "beta=1", "algorithm=alpha", "cadence=150",
                                      "coherence_cadences=7", "steps=1000", "seed=4", "mode=lockstep"}));
  EXPECT_EQ(run_rel_dir(cs[1], 4), "runs/001_beta-1_algorithm-alpha_cadence-150/4");
}

TEST(SweepFile, ListValuesAndNegativeValuesMakeDistinctFolders) {
  const auto s = parse_text("vary: {group_betas: [[7, 3, 1], [7, 1]], speed_ratio: [-10, 10]}\nseeds: [1]\n");
  const auto cs = cells(s);
  ASSERT_EQ(cs.size(), 4u);
  EXPECT_EQ(cs[0].params[0].second, "[7, 3, 1]");
  EXPECT_EQ(cs[0].name, "000_group_betas-7-3-1_speed_ratio-m10");  // at least 3 digits
  EXPECT_NE(cs[0].name, cs[1].name);
}

TEST(SweepFile, ALabelNamesZipPositionsAndIsNoScenarioKey) {
  const auto s = parse_text("zip: {label: [today, no_loss], noise.message_loss: [0.02, 0]}\nseeds: [1]\n");
  const auto cs = cells(s);
  ASSERT_EQ(cs.size(), 2u);
  EXPECT_EQ(cs[1].name, "001_label-no_loss");
  EXPECT_EQ(cs[1].params[0], (std::pair<std::string, std::string>{"label", "no_loss"}));
  EXPECT_EQ(overrides(s, cs[1], 1), (std::vector<std::string>{"noise.message_loss=0", "seed=1", "mode=lockstep"}));
}

TEST(SweepFile, SeedsAsListRangeOrMap) {
  EXPECT_EQ(parse_text("seeds: [4, 2]\n").seeds, (std::vector<uint64_t>{4, 2}));
  EXPECT_EQ(parse_text("seeds: 1-3\n").seeds, (std::vector<uint64_t>{1, 2, 3}));
  EXPECT_EQ(parse_text("seeds: {from: 7, to: 8}\n").seeds, (std::vector<uint64_t>{7, 8}));
  EXPECT_EQ(parse_text("seeds: 9\n").seeds, (std::vector<uint64_t>{9}));
}

TEST(SweepFile, BadInputIsOneLineNamingFileKeyAndValue) {
  EXPECT_EQ(error_of("seeds: [1]\nvary: {beta: [1]}\nrepeats: 3\n"), "s.yaml: key 'repeats': value '3': unknown key");
  EXPECT_EQ(error_of("vary: {beta: []}\nseeds: [1]\n"), "s.yaml: key 'vary.beta': value '[]': expected a non-empty list of values");
  EXPECT_EQ(error_of("vary: {beta: 2}\nseeds: [1]\n"), "s.yaml: key 'vary.beta': value '2': expected a non-empty list of values");
  EXPECT_EQ(error_of("vary: {beta: [1, 1]}\nseeds: [1]\n"), "s.yaml: key 'vary.beta': value '1': a value given twice");
  EXPECT_EQ(error_of("zip: {beta: [1, 2], robots: [20]}\nseeds: [1]\n"),
            "s.yaml: key 'zip.robots': value '[20]': has 1 values, the others 2");
  EXPECT_EQ(error_of("zip: {beta: [1, 1], robots: [20, 20]}\nseeds: [1]\n"),
            "s.yaml: key 'zip': value 'position 1': the same values as an earlier position");
  EXPECT_EQ(error_of("vary: {beta: [1]}\nzip: {beta: [2]}\nseeds: [1]\n"),
            "s.yaml: key 'beta': value 'beta': varied twice (in vary and zip, or in two zips)");
  EXPECT_EQ(error_of("set: {beta: 3}\nvary: {beta: [1]}\nseeds: [1]\n"), "s.yaml: key 'set.beta': value '3': also varied (vary or zip)");
  EXPECT_EQ(error_of("vary: {steps: [1, 2]}\nseeds: [1]\n"),
            "s.yaml: key 'vary.steps': value '[1, 2]': set by the sweep itself (use its own key: seeds, steps, mode)");
  EXPECT_EQ(error_of("seeds: 5-2\n"), "s.yaml: key 'seeds': value '5-2': an empty range (to below from)");
  EXPECT_EQ(error_of("seeds: [1, 1]\n"), "s.yaml: key 'seeds': value '1': a seed given twice");
  EXPECT_EQ(error_of("seeds: one\n"), "s.yaml: key 'seeds': value 'one': expected an integer");
  EXPECT_EQ(error_of("vary: {beta: [1]}\n"), "s.yaml: key 'seeds': value '': missing (a list, A-B or {from: A, to: B})");
  EXPECT_EQ(error_of("seeds: [1]\nmode: fast\n"), "s.yaml: key 'mode': value 'fast': expected lockstep or realtime");
  EXPECT_EQ(error_of("seeds: [1]\nsteps: 0\n"), "s.yaml: key 'steps': value '0': out of range [1, 1099511627776]");
  EXPECT_EQ(error_of("seeds: [1]\nbase: none.yaml\n"),
            "s.yaml: key 'base': value 'none.yaml': no such scenario file (beside the sweep file or in the working folder)");
  EXPECT_EQ(error_of("seeds: [1]\nquick: {runs: 2}\n"), "s.yaml: key 'quick.runs': value '2': unknown key (expected seeds and steps)");
  EXPECT_NE(error_of("seeds: [1\n").find("s.yaml"), std::string::npos);
}

TEST(SweepFile, QuickCutsSeedsAndStepsAndSetRefusesVariedKeys) {
  auto s = parse_text("vary: {beta: [1, 2]}\nseeds: 1-10\nsteps: 100000\n");
  apply_quick(s);
  EXPECT_EQ(s.seeds, (std::vector<uint64_t>{1, 2}));
  EXPECT_EQ(s.steps, 5000);
  auto q = parse_text("vary: {beta: [1, 2]}\nseeds: 1-10\nsteps: 100000\nquick: {seeds: [7], steps: 300}\n");
  apply_quick(q);
  EXPECT_EQ(q.seeds, (std::vector<uint64_t>{7}));
  EXPECT_EQ(q.steps, 300);
  add_sets(q, {"noise.level=0"});
  EXPECT_EQ(q.set.back(), "noise.level=0");
  const auto refused = [&](const std::string& a) {
    try {
      add_sets(q, {a});
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(refused("beta=4"), "--set: key 'beta': value '4': varied by the sweep s.yaml");
  EXPECT_EQ(refused("seed=4"), "--set: key 'seed': value '4': set by the sweep itself (the sweep file's seeds, steps, mode)");
  EXPECT_EQ(refused("beta"), "--set: key 'beta': value '': expected key=value");
}

TEST(SweepPlan, ResumeComparesWhatTheRunsDependOn) {
  const auto a = parse_text("title: a\nvary: {beta: [1, 2]}\nseeds: 1-2\nsteps: 100\n");
  auto b = parse_text("title: b\nvary: {beta: [1, 2]}\nseeds: 1-2\nsteps: 100\n");
  EXPECT_EQ(plan_mismatch(plan_json(a, {}), plan_json(b, {{"robots", "20"}})), "");
  b = parse_text("vary: {beta: [1, 2]}\nseeds: 1-3\nsteps: 100\n");
  EXPECT_EQ(plan_mismatch(plan_json(a, {}), plan_json(b, {})), "seeds");
  b = parse_text("vary: {beta: [1, 3]}\nseeds: 1-2\nsteps: 100\n");
  EXPECT_EQ(plan_mismatch(plan_json(a, {}), plan_json(b, {})), "axes");
  EXPECT_EQ(plan_mismatch("{", plan_json(b, {})), "sweep.json (unreadable)");
}

TEST(SweepRuns, FinishedOnlyWhenCompletedForThisSeedAndSteps) {
  const std::string ok = R"({"status": "completed", "seed": 3, "steps": 100})";
  EXPECT_TRUE(finished(ok, 3, 100));
  EXPECT_TRUE(finished(ok, 3, std::nullopt));
  EXPECT_FALSE(finished(ok, 4, 100));
  EXPECT_FALSE(finished(ok, 3, 200));
  EXPECT_FALSE(finished(R"({"status": "interrupted", "seed": 3, "steps": 100})", 3, 100));
  EXPECT_FALSE(finished("{half", 3, 100));
  const auto r = result_from_summary(
      R"({"status": "completed", "seed": 3, "successful": false, "coherent": false, "disconnected_at": 4100,
          "wall_s": 2.5, "means": {"rows": 5, "edge_connectivity": 1.25, "area": 100}})",
      1, 3, "runs/x/3");
  EXPECT_EQ(r.disconnected_at, 4100);
  EXPECT_EQ(r.means.size(), 2u);
  EXPECT_EQ(r.means.at("edge_connectivity"), 1.25);
  EXPECT_EQ(r.wall_s, 2.5);
  EXPECT_EQ(r.engine, "processes");
  EXPECT_EQ(result_from_summary(R"({"status": "completed", "engine": "inprocess"})", 0, 1, "r").engine, "inprocess");
}

TEST(SweepStats, MomentsUseNMinusOne) {
  const auto m = moments({1, 2, 3, 4});
  EXPECT_EQ(m.n, 4);
  EXPECT_DOUBLE_EQ(m.mean, 2.5);
  ASSERT_TRUE(m.sd);
  EXPECT_DOUBLE_EQ(*m.sd, std::sqrt(5.0 / 3.0));
  EXPECT_FALSE(moments({7}).sd);
  EXPECT_EQ(moments({}).n, 0);
  EXPECT_EQ(number(0.1), "0.1");
  EXPECT_EQ(std::stod(number(1.0 / 3.0)), 1.0 / 3.0);
  EXPECT_EQ(csv_field("[7, 1]"), "\"[7, 1]\"");
  EXPECT_EQ(csv_field("a\"b"), "\"a\"\"b\"");
}

TEST(SweepStats, CellsCountSuccessesAndAverageAllAndSuccessfulRuns) {
  const auto s = parse_text("vary: {beta: [1, 2]}\nseeds: 1-3\n");
  const auto cs = cells(s);
  auto run = [](int cell, uint64_t seed, bool ok, double ec) {
    RunResult r;
    r.cell = cell;
    r.seed = seed;
    r.status = "completed";
    r.successful = r.coherent = ok;
    r.means = {{"edge_connectivity", ec}};
    r.wall_s = 1.0;
    r.run_dir = "runs/" + std::to_string(cell) + "/" + std::to_string(seed);
    return r;
  };
  // Finished out of order, one failed run in cell 1.
  std::vector<RunResult> rs = {run(1, 2, true, 4), run(0, 3, true, 3), run(0, 1, false, 1), run(0, 2, true, 2),
                               failed_result(1, 1, "runs/1/1", "failed")};
  const auto res = table(results_csv(s, cs, rs));
  ASSERT_EQ(res.size(), 6u);
  EXPECT_EQ(res[0], (std::vector<std::string>{"cell", "beta", "seed", "status", "successful", "coherent", "disconnected_at",
                                              "edge_connectivity", "wall_s", "engine", "run_dir"}));
  EXPECT_EQ(res[1][2], "1");
  EXPECT_EQ(res[1][4], "0");
  EXPECT_EQ(res[3][2], "3");
  EXPECT_EQ(res[4], (std::vector<std::string>{"001_beta-2", "2", "1", "failed", "0", "0", "", "", "", "processes", "runs/1/1"}));
  const auto cel = table(cells_csv(s, cs, rs));
  ASSERT_EQ(cel.size(), 3u);
  EXPECT_EQ(cel[0][2], "runs");
  EXPECT_EQ(cel[0][7], "edge_connectivity_mean");
  EXPECT_EQ(cel[0][10], "edge_connectivity_sd_successful");
  // Cell 0: n 3, k 2; all: 1, 2, 3; successful: 2, 3.
  EXPECT_EQ(std::vector<std::string>(cel[1].begin(), cel[1].begin() + 11),
            (std::vector<std::string>{"000_beta-1", "1", "3", "3", "0", "2", number(2.0 / 3.0), "2", "1", "2.5",
                                      number(std::sqrt(0.5))}));
  // Cell 1: n 1 (one failed), k 1; no sd from one value.
  EXPECT_EQ(std::vector<std::string>(cel[2].begin(), cel[2].begin() + 11),
            (std::vector<std::string>{"001_beta-2", "2", "3", "1", "1", "1", "1", "4", "", "4", ""}));
}

// A synthetic metrics.csv: 8 samples every 1,000 steps; `area` is 1, 2, ..., 8
// and `progress` has an empty sample (a measure not defined at step 3000).
const char* kMetrics =
    "step,connected,area,progress\n"
    "0,1,1,10\n1000,1,2,10\n2000,1,3,20\n3000,1,4,\n4000,1,5,30\n5000,1,6,30\n6000,1,7,40\n7000,1,8,50\n";

TEST(SweepWindows, EachWindowIsTheValueComputedByHand) {
  const auto s = parse_text(
      "seeds: [1]\nwindows:\n  area: [whole, last:3, second_half, final, minus_first:2, over_first:2]\n"
      "  progress: [whole, last:4, second_half, minus_first:3]\n");
  ASSERT_EQ(s.windows.size(), 10u);
  EXPECT_EQ(s.windows[1].column(), "area_last3");
  EXPECT_EQ(s.windows[1].window_text(), "last:3");
  EXPECT_EQ(s.windows[2].column(), "area_second_half");
  EXPECT_EQ(s.windows[5].column(), "area_over_first2");
  const auto v = windowed_values(s.windows, kMetrics);
  EXPECT_DOUBLE_EQ(v.at("area_whole"), 4.5);                   // (1 + ... + 8) / 8
  EXPECT_DOUBLE_EQ(v.at("area_last3"), 7.0);                   // (6 + 7 + 8) / 3
  EXPECT_DOUBLE_EQ(v.at("area_second_half"), 6.5);             // steps >= 3500: 5, 6, 7, 8
  EXPECT_DOUBLE_EQ(v.at("area_final"), 8.0);
  EXPECT_DOUBLE_EQ(v.at("area_minus_first2"), 8.0 - 1.5);      // the last minus the mean of 1 and 2
  EXPECT_DOUBLE_EQ(v.at("area_over_first2"), 8.0 / 1.5);
  EXPECT_DOUBLE_EQ(v.at("progress_whole"), 190.0 / 7.0);           // the empty sample is not counted
  EXPECT_DOUBLE_EQ(v.at("progress_last4"), (30.0 + 30 + 40 + 50) / 4);
  EXPECT_DOUBLE_EQ(v.at("progress_second_half"), (30.0 + 30 + 40 + 50) / 4);
  EXPECT_DOUBLE_EQ(v.at("progress_minus_first3"), 50.0 - 40.0 / 3.0);
}

TEST(SweepWindows, TooFewSamplesOrAnAbsentMeasureGiveNoValue) {
  const auto s = parse_text("seeds: [1]\nwindows: {area: [last:9, minus_first:8, last:8], insider_share: final}\n");
  const auto v = windowed_values(s.windows, kMetrics);
  EXPECT_EQ(v.count("area_last9"), 0u);
  EXPECT_EQ(v.count("area_minus_first8"), 0u);  // no sample after the baseline
  EXPECT_DOUBLE_EQ(v.at("area_last8"), 4.5);
  EXPECT_EQ(v.count("insider_share_final"), 0u);
  EXPECT_THROW(windowed_values(s.windows, "step,area\n0,1,2\n"), std::runtime_error);
  EXPECT_THROW(windowed_values(s.windows, "step,area\n0,one\n"), std::runtime_error);
}

TEST(SweepWindows, OdometryOfASampleWithoutWheelTimeIsNoSample) {
  // Step 0 has no wheel time: its shares are written as 0, as the monitor writes them.
  const std::string m = "step,forward,turn,reverse,stop,area\n0,0,0,0,0,0\n1000,0.5,0.5,0,0,1\n2000,0.75,0.25,0,0,2\n";
  const auto s = parse_text("seeds: [1]\nwindows: {forward: [whole, last:2], turn: whole, area: whole}\n");
  const auto v = windowed_values(s.windows, m);
  EXPECT_DOUBLE_EQ(v.at("forward_whole"), 0.625);
  EXPECT_DOUBLE_EQ(v.at("forward_last2"), 0.625);
  EXPECT_DOUBLE_EQ(v.at("turn_whole"), 0.375);
  EXPECT_DOUBLE_EQ(v.at("area_whole"), 1.0);  // not an odometry share: step 0 counts
}

TEST(SweepWindows, BadWindowsAreOneLine) {
  EXPECT_EQ(error_of("seeds: [1]\nwindows: {area: last}\n"),
            "s.yaml: key 'windows.area': value 'last': expected last:K with K a sample count from 1 to 1000000");
  EXPECT_EQ(error_of("seeds: [1]\nwindows: {area: last:0}\n"),
            "s.yaml: key 'windows.area': value 'last:0': expected last:K with K a sample count from 1 to 1000000");
  EXPECT_EQ(error_of("seeds: [1]\nwindows: {area: final:3}\n"), "s.yaml: key 'windows.area': value 'final:3': final takes no sample count");
  EXPECT_EQ(error_of("seeds: [1]\nwindows: {area: middle}\n"),
            "s.yaml: key 'windows.area': value 'middle': unknown window (expected whole, last:K, second_half, final, "
            "minus_first:K or over_first:K)");
  EXPECT_EQ(error_of("seeds: [1]\nwindows: {area: [final, final]}\n"), "s.yaml: key 'windows.area': value 'final': a window given twice");
  EXPECT_EQ(error_of("seeds: [1]\nwindows: {arae: final}\n"),
            "s.yaml: key 'windows.arae': value 'final': not a column of metrics.csv; did you mean 'area'?");
  EXPECT_EQ(error_of("seeds: [1]\nmeasures: [area, edge_conectivity]\n"),
            "s.yaml: key 'measures[1]': value 'edge_conectivity': not a measure of a run (a column of metrics.csv, or "
            "wall_s); did you mean 'edge_connectivity'?");
  EXPECT_NO_THROW(parse_text("seeds: [1]\nmeasures: [wall_s, mindist_2_0, insider_share, progress, group2_distance_sd]\n"));
  EXPECT_EQ(error_of("seeds: [1]\nwindows: [x]\n"),
            "s.yaml: key 'windows': value '[x]': expected a map of measures to a window or a list of windows");
}

TEST(SweepWindows, CellsCarryTheWindowedValuesUnderTheWindowsName) {
  const auto s = parse_text("vary: {beta: [1]}\nseeds: 1-2\nwindows: {area: last:2}\n");
  const auto cs = cells(s);
  std::vector<RunResult> rs;
  for (uint64_t seed : {1u, 2u}) {
    RunResult r;
    r.cell = 0;
    r.seed = seed;
    r.status = "completed";
    r.successful = true;
    std::string m = "step,area\n0,0\n1000," + std::to_string(seed) + "\n2000," + std::to_string(3 * seed) + "\n";
    add_windows(s, m, r);
    rs.push_back(r);
  }
  EXPECT_DOUBLE_EQ(rs[0].means.at("area_last2"), 2.0);  // (1 + 3) / 2
  EXPECT_DOUBLE_EQ(rs[1].means.at("area_last2"), 4.0);  // (2 + 6) / 2
  const auto cel = table(cells_csv(s, cs, rs));
  ASSERT_EQ(cel.size(), 2u);
  EXPECT_EQ(cel[0][7], "area_last2_mean");
  EXPECT_EQ(cel[1][7], "3");
  EXPECT_NE(plan_json(s, {}).find("\"window\": \"last:2\""), std::string::npos);
}

TEST(SweepStore, ColumnTypesAndMainScenarioValues) {
  EXPECT_EQ(value_type({"1", "20"}), "INTEGER");
  EXPECT_EQ(value_type({"1", "0.5"}), "REAL");
  EXPECT_EQ(value_type({"1", "topology_a"}), "TEXT");
  EXPECT_EQ(value_type({"[7, 1]"}), "TEXT");
  EXPECT_EQ(column_name("noise.level"), "noise_level");
  const auto v = main_values("robots: 20\nbeta: 2\nalgorithm: beta\nnoise:\n  level: 0.02\n  ir: 0\n");
  EXPECT_EQ(v.at("robots"), "20");
  EXPECT_EQ(v.at("noise.level"), "0.02");
  EXPECT_EQ(v.at("noise.ir"), "0");
  EXPECT_EQ(v.count("cadence"), 0u);
  // The main keys are typed as the key table types them: alpha and beta are integers.
  const std::map<std::string, std::string> types(main_keys().begin(), main_keys().end());
  EXPECT_EQ(types.at("alpha"), "INTEGER");
  EXPECT_EQ(types.at("beta"), "INTEGER");
  EXPECT_EQ(types.at("comm_range"), "REAL");
  EXPECT_EQ(types.at("algorithm"), "TEXT");
  EXPECT_EQ(types.at("noise.level"), "REAL");
}

}  // namespace
}  // namespace swarm::sweep
