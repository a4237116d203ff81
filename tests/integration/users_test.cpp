// Two users on one host (the suite runs as root; the second user is an unused
// uid through setpriv): each user's DDS domain locks are its own, so one user
// holding every domain blocks no one else, and a lock folder someone planted
// (a symlink, a folder of another user) is refused, never followed.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "harness.hpp"
#include "launcher/cyclone_config.hpp"

namespace swarm::test {
namespace {

namespace fs = std::filesystem;

/// A uid no account uses, different per test process (tests of other trees may run beside).
int unused_uid(int k) { return 61000 + static_cast<int>(getpid() % 900) * 4 + k; }

/// `swarm ARGS` as `uid` (and gid), without XDG_RUNTIME_DIR.
Result run_as(int uid, const std::vector<std::string>& args) {
  std::vector<std::string> a = {"-u", "XDG_RUNTIME_DIR", "setpriv", "--reuid=" + std::to_string(uid),
                                "--regid=" + std::to_string(uid), "--clear-groups", bin_dir() + "/swarm"};
  a.insert(a.end(), args.begin(), args.end());
  return run_program("/usr/bin/env", a, 120.0);
}

/// A folder `uid` may write, under the build's test area.
std::string folder_of(int uid, const std::string& name) {
  const std::string d = fresh_dir(name);
  EXPECT_EQ(chown(d.c_str(), static_cast<uid_t>(uid), static_cast<gid_t>(uid)), 0);
  return d;
}

/// This process's domain locks in a folder of its own while in scope.
struct OwnLockFolder {
  std::string dir = fresh_dir("users-first-locks");
  OwnLockFolder() {
    chmod(dir.c_str(), 0700);
    setenv("XDG_RUNTIME_DIR", dir.c_str(), 1);
  }
  ~OwnLockFolder() { unsetenv("XDG_RUNTIME_DIR"); }
};

TEST(Users, ASecondUserRunsWhileTheFirstHoldsEveryDomain) {
  const OwnLockFolder first;
  ASSERT_EQ(launcher::domain_lock_folder(), first.dir + "/swarm-locks");
  // The first user (this process) holds every domain it can take.
  std::vector<int> held;
  for (;;) {
    try {
      launcher::pick_free_domain(0, 1, held);
    } catch (const std::runtime_error&) {
      break;
    }
  }
  ASSERT_GT(held.size(), 10u);
  struct stat st{};
  ASSERT_EQ(stat((first.dir + "/swarm-locks").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0700u);
  ASSERT_EQ(stat((first.dir + "/swarm-locks/domain-1.lock").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);

  const int uid = unused_uid(0);
  const std::string lock_dir = "/tmp/swarm-locks-" + std::to_string(uid);
  fs::remove_all(lock_dir);
  const std::string out = folder_of(uid, "users-second") + "/run";
  const auto r = run_as(uid, {"run", "--robots", "2", "--steps", "20", "--quiet", "--out", out});
  EXPECT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_file(out + "/summary.json"));
  EXPECT_EQ(j["status"], "completed");
  ASSERT_EQ(stat(lock_dir.c_str(), &st), 0) << "the second user's locks are in its own folder";
  EXPECT_EQ(st.st_uid, static_cast<uid_t>(uid));
  EXPECT_EQ(st.st_mode & 0777, 0700u);
  for (int fd : held) close(fd);
  fs::remove_all(lock_dir);
}

TEST(Users, APlantedLockFolderIsRefusedAndCreatesNothing) {
  const int uid = unused_uid(1);
  const std::string lock_dir = "/tmp/swarm-locks-" + std::to_string(uid);
  const std::string trap = fresh_dir("users-trap");
  const std::string target = trap + "/planted";
  // Another user plants the victim's lock folder as a symlink to where it wants files made.
  fs::remove_all(lock_dir);
  fs::create_directory_symlink(target, lock_dir);
  const std::string out = folder_of(uid, "users-victim") + "/run";
  auto r = run_as(uid, {"run", "--robots", "2", "--steps", "20", "--quiet", "--out", out});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find(lock_dir), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("symlink"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(target)) << "nothing was made where the symlink points";
  EXPECT_TRUE(fs::is_empty(trap));
  fs::remove(lock_dir);
  // A folder of another user (here root's) in its place: refused too, nothing made in it.
  fs::create_directory(lock_dir);
  chmod(lock_dir.c_str(), 0777);
  r = run_as(uid, {"run", "--robots", "2", "--steps", "20", "--quiet", "--out", out});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("not this user's own"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(lock_dir));
  fs::remove_all(lock_dir);
}

}  // namespace
}  // namespace swarm::test
