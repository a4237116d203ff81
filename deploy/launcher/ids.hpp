// Robot id specs of `swarm run --local-ids` and `swarm agents --ids`: a comma
// list of ids and inclusive ranges, "0-9,12,20-29".
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace swarm::launcher {

struct IdSpecError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The ids of `spec`, sorted, each once, all in 0..robots-1. An empty spec is
/// no ids. Throws IdSpecError (what(): why, naming the offending part) on a
/// malformed part, a reversed range ("5-2"), a repeated id or an id outside the run.
std::vector<int> parse_id_spec(const std::string& spec, int robots);

/// The shortest spec of sorted, distinct `ids`: {0,1,2,5} -> "0-2,5".
std::string format_id_spec(const std::vector<int>& ids);

}  // namespace swarm::launcher
