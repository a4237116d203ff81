#include "launcher/ids.hpp"

#include "scenario/faults.hpp"

namespace swarm::launcher {

std::vector<int> parse_id_spec(const std::string& spec, int robots) {
  try {
    return scenario::parse_id_list(spec, robots);
  } catch (const std::invalid_argument& e) {
    throw IdSpecError(e.what());
  }
}

std::string format_id_spec(const std::vector<int>& ids) {
  std::string out;
  for (std::size_t i = 0; i < ids.size();) {
    std::size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1) ++j;
    if (!out.empty()) out += ',';
    out += std::to_string(ids[i]);
    if (j > i) out += '-' + std::to_string(ids[j]);
    i = j + 1;
  }
  return out;
}

}  // namespace swarm::launcher
