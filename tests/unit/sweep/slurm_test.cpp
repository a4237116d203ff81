// swarm sweep --slurm's pure part: chunks, the array spec, the sbatch command
// line, squeue's array indices and the tasks' end records.
#include <gtest/gtest.h>

#include <algorithm>

#include "sweep/slurm.hpp"
#include "sweep/sweep.hpp"

namespace s = swarm::sweep::slurm;

TEST(SweepSlurm, ChunksCoverEveryRunOnceInOrder) {
  const auto c = s::chunks(7, 3);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0], (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(c[2], (std::vector<int>{6}));
  EXPECT_TRUE(s::chunks(0, 4).empty());
  EXPECT_EQ(s::chunks(3, 10).size(), 1u);
  EXPECT_EQ(s::chunks(3, 0).size(), 3u);  // a chunk of at least one run
}

TEST(SweepSlurm, ArraySpec) {
  EXPECT_EQ(s::array_spec(1, std::nullopt), "0");
  EXPECT_EQ(s::array_spec(10, std::nullopt), "0-9");
  EXPECT_EQ(s::array_spec(10, 4), "0-9%4");
}

TEST(SweepSlurm, SbatchArgvTakesTheWholeNodeUnlessTheOptionsChooseTheCpus) {
  s::Submit sub;
  sub.script = "/d/slurm/submit-1.sh";
  sub.log_pattern = "/d/slurm/task-%A_%a.log";
  sub.tasks = 3;
  sub.parallel = 2;
  sub.options = {"--partition=main", "--time=1:00:00"};
  auto a = s::sbatch_argv(sub);
  EXPECT_EQ(a.front(), "sbatch");
  EXPECT_EQ(a.back(), "/d/slurm/submit-1.sh");
  EXPECT_NE(std::find(a.begin(), a.end(), "--exclusive"), a.end());
  EXPECT_NE(std::find(a.begin(), a.end(), "--array=0-2%2"), a.end());
  EXPECT_NE(std::find(a.begin(), a.end(), "--output=/d/slurm/task-%A_%a.log"), a.end());
  // The user's options come after the defaults: sbatch lets the later one win.
  EXPECT_LT(std::find(a.begin(), a.end(), "--nodes=1"), std::find(a.begin(), a.end(), "--partition=main"));
  EXPECT_EQ(std::find(a.begin(), a.end(), "--test-only"), a.end());
  sub.options = {"--cpus-per-task=4"};
  a = s::sbatch_argv(sub);
  EXPECT_EQ(std::find(a.begin(), a.end(), "--exclusive"), a.end());
  EXPECT_TRUE(s::options_choose_cpus({"-c8"}));
  EXPECT_TRUE(s::options_choose_cpus({"-c", "8"}));
  EXPECT_FALSE(s::options_choose_cpus({"--constraint=x"}));
  sub.test_only = true;
  a = s::sbatch_argv(sub);
  EXPECT_NE(std::find(a.begin(), a.end(), "--test-only"), a.end());
}

TEST(SweepSlurm, JobIdOfParsableOutput) {
  EXPECT_EQ(s::parse_job_id("123\n"), "123");
  EXPECT_EQ(s::parse_job_id("sbatch: warning: x\n456;cluster\n"), "456");
  EXPECT_EQ(s::parse_job_id("sbatch: error: no\n"), "");
  EXPECT_EQ(s::parse_job_id(""), "");
}

TEST(SweepSlurm, SqueueArrayIndices) {
  EXPECT_EQ(s::array_indices("12_3"), (std::vector<int>{3}));
  EXPECT_EQ(s::array_indices("12_[4-6,9%2]"), (std::vector<int>{4, 5, 6, 9}));
  EXPECT_TRUE(s::array_indices("12").empty());
  const auto q = s::parse_squeue("12_0 RUNNING\n12_1 RUNNING\n12_[2-4%2] PENDING\n");
  ASSERT_EQ(q.size(), 5u);
  EXPECT_EQ(q.at(0), "RUNNING");
  EXPECT_EQ(q.at(4), "PENDING");
}

TEST(SweepSlurm, EndRecordRoundTrip) {
  s::TaskEnd e{1, "node2", 3, 1, 2};
  const auto back = s::parse_end(s::end_line(e));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->code, 1);
  EXPECT_EQ(back->host, "node2");
  EXPECT_EQ(back->completed, 3);
  EXPECT_EQ(back->failed, 1);
  EXPECT_EQ(back->interrupted, 2);
  EXPECT_FALSE(s::parse_end("exit"));
  EXPECT_FALSE(s::parse_end(""));
}

TEST(SweepSlurm, SlurmBlockOfTheSweepFile) {
  const auto sw = swarm::sweep::parse("vary: {beta: [1]}\nseeds: [1]\nslurm: {options: [--partition=main], chunk: 4, parallel: 2}\n",
                                      "s.yaml", "");
  EXPECT_EQ(sw.slurm_options, (std::vector<std::string>{"--partition=main"}));
  EXPECT_EQ(sw.slurm_chunk, 4);
  EXPECT_EQ(sw.slurm_parallel, 2);
  for (const char* bad : {"slurm: {chunk: 0}", "slurm: {nodes: 3}", "slurm: {options: partition}", "slurm: {options: [main]}"}) {
    try {
      swarm::sweep::parse(std::string("vary: {beta: [1]}\nseeds: [1]\n") + bad + "\n", "s.yaml", "");
      ADD_FAILURE() << bad << " was accepted";
    } catch (const swarm::sweep::ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find("s.yaml"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("slurm"), std::string::npos) << e.what();
    }
  }
}
