// A fork server: a program that has loaded its libraries once forks a child
// per request instead of an exec (launcher/fleet.cpp's agents: robot_agent
// --fork-server). Each child is an OS process of its own, made to look to its
// requester as an exec'd one would: the requester's whole environment, working
// folder, niceness, signal mask and ignored signals, process group, log file
// on stdout and stderr, stdin from /dev/null, no other file descriptor, its
// command line in /proc/PID/cmdline, and the requester as its parent (the
// server forks twice; the requester is a child subreaper and reaps the child
// as it reaps its own, waitpid and all; the death signal is set once the child
// is the requester's).
//
// The pure part is the request's encoding (encode / decode, request_for); the
// edge is ForkClient (the requester's side) and serve_forks (the server's).
#pragma once

#include <signal.h>
#include <sys/types.h>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "process/process.hpp"

namespace swarm::process {

/// One child, as the server is to make it.
struct ForkRequest {
  std::vector<std::string> argv;  ///< the child's command line (argv[0] its program, as an exec would get it)
  std::vector<std::string> env;   ///< its whole environment, "K=V"
  std::string cwd;                ///< its working folder
  std::string log;                ///< stdout and stderr appended to this file ("": the server's)
  int niceness = 0;               ///< absolute
  pid_t reaper = 0;               ///< its parent once made: the requester (a child subreaper)
  pid_t group = 0;                ///< its process group (0: a group of its own)
  int death_signal = SIGKILL;     ///< sent when the reaper dies
  std::uint64_t blocked = 0;      ///< its signal mask: bit sig - 1 for signal sig (1-64)
  std::uint64_t ignored = 0;      ///< signals it ignores (SIG_IGN); every other signal has its default action
};

bool operator==(const ForkRequest& a, const ForkRequest& b);

/// The request that gives `s`'s child what an exec by spawn(s) from this
/// process would give it now: this process's environment with s.env over it,
/// its folder, its niceness plus s.nice, its thread's signal mask (plus SIGTERM
/// with hold_sigterm), its ignored signals (plus SIGINT with ignore_sigint;
/// none of SIGINT, SIGTERM, SIGHUP, SIGPIPE with default_signals), and this
/// process as the reaper. s.argv is taken as it is.
ForkRequest request_for(const Spawn& s);

/// One message (length-prefixed fields, `tag` first: the answer names it);
/// decode() is nullopt for anything else.
std::string encode(const ForkRequest& r, std::uint64_t tag = 0);
std::optional<ForkRequest> decode(std::string_view message, std::uint64_t* tag = nullptr);

/// The requester's side. The server runs with the other end of a socketpair
/// (SOCK_SEQPACKET) as one of its file descriptors; this process must be a
/// child subreaper (become_subreaper) before the first fork().
class ForkClient {
 public:
  /// `fd`: this end of the socket (owned from now on); `server`: the server's
  /// PID; `name`: how errors name it.
  ForkClient(int fd, pid_t server, std::string name);
  ~ForkClient();
  ForkClient(const ForkClient&) = delete;
  ForkClient& operator=(const ForkClient&) = delete;

  /// Has the server make `r`'s child; returns its PID (a child of this process
  /// from now on). Throws std::runtime_error with one line (the server is gone,
  /// did not answer within `timeout_s`, or could not fork).
  pid_t fork(const ForkRequest& r, double timeout_s = 30.0);
  /// One child per request, the requests sent ahead of the answers (at most
  /// `window` outstanding), so that the server forks them back to back: for
  /// each, its PID, or 0 and why not (`error`). Throws std::runtime_error with
  /// one line when the server is gone or stops answering for `timeout_s`.
  struct Forked {
    pid_t pid = 0;
    std::string error;
  };
  std::vector<Forked> fork_all(const std::vector<ForkRequest>& rs, double timeout_s = 30.0, std::size_t window = 16);
  pid_t server() const { return server_; }

 private:
  int fd_ = -1;
  pid_t server_ = 0;
  std::string name_;
  std::uint64_t next_tag_ = 1;
};

/// A socketpair for a fork server: {this end, the server's end}, both close-on-exec
/// (spawn's pass_fd hands the server's end over). Throws std::runtime_error.
std::pair<int, int> fork_socket();

/// PR_SET_CHILD_SUBREAPER for this process: orphaned descendants (a fork
/// server's children) become its children. Throws std::runtime_error.
void become_subreaper();

/// The server: serves requests on `fd` until it closes (returns 0) or fails
/// (returns 1, one line on stderr). It does not wait for a child: the child
/// answers its request itself ("pid PID TAG", on the server's socket, which it
/// closes then), and the middle processes are reaped by the kernel (SIGCHLD
/// ignored here). A child runs `run(argv)` and exits with
/// what it returns (std::exit: atexit handlers and static destructors, as a
/// main that returns). `title` is this process's own argv area (argv[0] to the
/// end of the last argument): a child writes its command line there, so that
/// /proc/PID/cmdline shows it (what does not fit is left out). Refuses (1)
/// when this process has more than one thread: a fork copies only one.
int serve_forks(int fd, char* title, std::size_t title_size,
                const std::function<int(std::vector<std::string>& argv)>& run);

}  // namespace swarm::process
