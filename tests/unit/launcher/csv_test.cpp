// CSV rows (idl/common/common/csv.hpp): one reader, one writer, with quoting.
#include "common/csv.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace swarm::csv {
namespace {

using Row = std::vector<std::string>;

TEST(Csv, SplitsPlainAndQuotedFields) {
  EXPECT_EQ(split_row("step,area,edge_connectivity"), (Row{"step", "area", "edge_connectivity"}));
  EXPECT_EQ(split_row("1000,,3"), (Row{"1000", "", "3"}));
  EXPECT_EQ(split_row("a,b,"), (Row{"a", "b", ""}));
  EXPECT_EQ(split_row(""), (Row{""}));
  EXPECT_EQ(split_row("x\r"), (Row{"x"}));
  EXPECT_EQ(split_row(R"(1,"a, b","say ""hi""")"), (Row{"1", "a, b", "say \"hi\""}));
}

TEST(Csv, WritesWhatItReadsBack) {
  EXPECT_EQ(field("plain"), "plain");
  EXPECT_EQ(field("a,b"), "\"a,b\"");
  EXPECT_EQ(field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(field("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(field("cr\r"), "\"cr\r\"");
  for (const std::string v : {"plain", "a,b", "say \"hi\"", "", "\"", ",,"}) {
    EXPECT_EQ(split_row(field(v) + "," + field(v)), (Row{v, v})) << v;
  }
}

}  // namespace
}  // namespace swarm::csv
