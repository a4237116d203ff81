// common/suggest.hpp: edit distance and the "did you mean" of a misspelt name.
#include "common/suggest.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace swarm::suggest {
namespace {

TEST(EditDistance, InsertDeleteSubstitute) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("run", "run"), 0u);
  EXPECT_EQ(edit_distance("runn", "run"), 1u);
  EXPECT_EQ(edit_distance("betta", "beta"), 1u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("levle", "level"), 1u);  // two letters swapped: one edit
  EXPECT_EQ(edit_distance("veiw", "view"), 1u);
}

TEST(Closest, ATypoGetsItsNameAndNonsenseNothing) {
  const std::vector<std::string> commands = {"run", "agents", "fault", "watch", "view", "report", "export", "sweep"};
  EXPECT_EQ(closest("runn", commands), "run");
  EXPECT_EQ(closest("veiw", commands), "view");
  EXPECT_EQ(closest("sweeps", commands), "sweep");
  EXPECT_FALSE(closest("explode", commands));
  EXPECT_FALSE(closest("x", commands));
  EXPECT_EQ(did_you_mean("raport", commands), "; did you mean 'report'?");
  EXPECT_EQ(did_you_mean("zzzzzz", commands), "");
}

}  // namespace
}  // namespace swarm::suggest
