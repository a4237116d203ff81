// The exit codes of every swarm binary, in one place (README "Exit codes").
#pragma once

namespace swarm::exit_code {

inline constexpr int kOk = 0;           ///< the run (or command) completed
inline constexpr int kFailed = 1;       ///< a process of the run failed, or the command could not be carried out
inline constexpr int kBadInput = 2;     ///< bad command line, scenario or file: one line names it; nothing started
inline constexpr int kSkipped = 77;     ///< a test that cannot run on this machine (CTest's SKIP_RETURN_CODE)
inline constexpr int kInterrupted = 130;  ///< stopped by SIGINT / SIGTERM (128 + SIGINT)

}  // namespace swarm::exit_code
