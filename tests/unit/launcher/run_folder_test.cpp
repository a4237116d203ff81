// common/run_folder.hpp: the names of a run folder's files, and the formats of
// summary.json, progress and world_stats.json, without a run.
#include "common/run_folder.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace rf = swarm::run_folder;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("run_folder_test-" + std::to_string(getpid()) + "-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST(RunFolder, EveryEntryHasOneUniqueNameAndItsOwnPath) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < rf::entries().size(); ++i) {
    const auto& e = rf::entries()[i];
    EXPECT_EQ(static_cast<std::size_t>(e.file), i);
    EXPECT_TRUE(names.insert(std::string(e.name)).second) << e.name;
    EXPECT_FALSE(e.writer.empty()) << e.name;
    EXPECT_FALSE(e.readers.empty()) << e.name;
  }
  EXPECT_EQ(rf::path("/r", rf::File::kWorldLog), fs::path("/r/logs/world.log"));
  EXPECT_EQ(rf::name(rf::File::kSummary), "summary.json");
}

TEST(RunFolder, TheReadmeTableListsExactlyTheTopLevelEntries) {
  // README.md, "The run folder": one row per file or folder, `name` or `name/`.
  const std::string readme = slurp(fs::path(SWARM_SOURCE_DIR) / "README.md");
  const auto at = readme.find("## The run folder");
  ASSERT_NE(at, std::string::npos);
  const auto end = readme.find("\n## ", at + 1);
  const std::string section = readme.substr(at, end - at);
  std::set<std::string> rows;
  const std::regex row(R"(\n\| `([A-Za-z0-9_.-]+)/?` \|)");
  for (auto it = std::sregex_iterator(section.begin(), section.end(), row);
       it != std::sregex_iterator(); ++it) {
    rows.insert((*it)[1]);
  }
  std::set<std::string> top;
  for (const auto& e : rf::entries()) {
    if (e.name.find('/') == std::string_view::npos) top.insert(std::string(e.name));
  }
  EXPECT_EQ(rows, top);
}

TEST(RunFolder, SummaryIsWholeOrAbsent) {
  const fs::path d = fresh_dir("summary");
  EXPECT_FALSE(rf::read_summary(d));
  nlohmann::json j = {{"robots", 3}, {"status", "completed"}};
  rf::write_summary(d, j);
  ASSERT_TRUE(rf::read_summary(d));
  EXPECT_EQ(*rf::read_summary(d), j);
  EXPECT_TRUE(rf::finished(j));
  EXPECT_FALSE(rf::finished(nlohmann::json{{"robots", 3}}));
  EXPECT_FALSE(fs::exists(rf::path(d, rf::File::kSummary).string() + ".tmp"));
  // Cut short (a crash mid-write of another tool): not a summary.
  std::ofstream(rf::path(d, rf::File::kSummary)) << "{\"robots\": 3, \"sta";
  EXPECT_FALSE(rf::read_summary(d));
  // A folder that cannot take the file: one line naming it, nothing left beside.
  const fs::path gone = d / "no-such-folder";
  try {
    rf::write_summary(gone, j);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((gone / "summary.json").string()), std::string::npos)
        << e.what();
  }
  fs::remove_all(d);
}

TEST(RunFolder, ProgressRoundTrips) {
  const fs::path d = fresh_dir("progress");
  EXPECT_FALSE(rf::read_progress(d));
  ASSERT_TRUE(rf::write_progress(d, {1200, 100000, 19}));
  EXPECT_EQ(slurp(rf::path(d, rf::File::kProgress)), "1200 100000 19\n");
  const auto p = rf::read_progress(d);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->step, 1200);
  EXPECT_EQ(p->steps, 100000);
  EXPECT_EQ(p->alive, 19);
  EXPECT_FALSE(rf::write_progress(d / "no-such-folder", {1, 2, 3}));
  fs::remove_all(d);
}

TEST(RunFolder, WorldStatsRoundTripsAndAForeignFileIsNone) {
  const fs::path d = fresh_dir("world_stats");
  rf::WorldStats w;
  w.steps = 500;
  w.wall_s = 2.0;
  w.cpu_s = 0.5;
  w.agent_wakes = 77;
  w.rejected = {{"swarm_hello", 2}};
  w.startup_s = 0.25;
  w.agents_joined = 9;
  w.startup_failure = "10 of 20 \"agents\"\tjoined";
  ASSERT_TRUE(rf::write_world_stats(d, w));
  const auto r = rf::read_world_stats(d);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->steps, 500);
  EXPECT_EQ(r->agent_wakes, 77u);
  EXPECT_EQ(r->rejected, w.rejected);
  EXPECT_EQ(r->agents_joined, 9);
  EXPECT_EQ(r->startup_failure, w.startup_failure);
  EXPECT_DOUBLE_EQ(rf::to_json(*r)["cpu_share"].get<double>(), 0.25);
  std::ofstream(rf::path(d, rf::File::kWorldStats)) << "{\"steps\": \"many\"}\n";
  EXPECT_FALSE(rf::read_world_stats(d));
  fs::remove_all(d);
}
