// Whole text files (idl/common/common/text_file.hpp): read, write atomically,
// one error behaviour.
#include "common/text_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace swarm::text_file {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir() {
  const fs::path d = fs::temp_directory_path() / ("text_file_test-" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(TextFile, WritesAtomicallyAndReadsBack) {
  const fs::path d = fresh_dir();
  write_atomic(d / "a.csv", "x,y\n1,2\n");
  EXPECT_EQ(read_text(d / "a.csv"), "x,y\n1,2\n");
  write_atomic(d / "a.csv", std::string("no newline\0inside", 17));
  EXPECT_EQ(read_text(d / "a.csv").size(), 17u);
  EXPECT_FALSE(fs::exists(d / "a.csv.tmp"));
  fs::remove_all(d);
}

TEST(TextFile, AMissingFileIsOneErrorNamingIt) {
  const fs::path d = fresh_dir();
  EXPECT_FALSE(read_text_if(d / "none").has_value());
  try {
    (void)read_text(d / "none");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot read " + (d / "none").string());
  }
  try {
    write_atomic(d / "no_such_folder" / "f", "x");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write " + (d / "no_such_folder" / "f").string() + ": no such file or directory");
    EXPECT_FALSE(fs::exists(d / "no_such_folder" / "f.tmp"));
  }
  fs::remove_all(d);
}

}  // namespace
}  // namespace swarm::text_file
