// "Did you mean ...?" for a misspelt name (a subcommand, a scenario key): the
// closest known name by edit distance, when it is close enough to be a typo.
// Header-only; link swarm_common.
#pragma once

#include <algorithm>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace swarm::suggest {

/// Edit distance with a swap of two neighbouring letters as one edit (optimal
/// string alignment): insertions, deletions, substitutions and "levle" for "level".
inline std::size_t edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = b.size();
  std::vector<std::size_t> before(n + 1), prev(n + 1), row(n + 1);
  for (std::size_t j = 0; j <= n; ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    row[0] = i;
    for (std::size_t j = 1; j <= n; ++j) {
      row[j] = std::min({prev[j] + 1, row[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) row[j] = std::min(row[j], before[j - 2] + 1);
    }
    before.swap(prev);
    prev.swap(row);
  }
  return prev[n];
}

/// The known name closest to `name`, when at most a third of its letters (at
/// least one) differ; the first of equals in `known`'s order. Nothing otherwise.
template <class Names>
std::optional<std::string> closest(std::string_view name, const Names& known) {
  const std::size_t limit = std::max<std::size_t>(1, name.size() / 3);
  std::optional<std::string> best;
  std::size_t best_d = limit + 1;
  for (const auto& k : known) {
    const std::string_view kv(k);
    if (kv == name) continue;
    const std::size_t d = edit_distance(name, kv);
    if (d < best_d) {
      best_d = d;
      best = std::string(kv);
    }
  }
  return best;
}

/// "; did you mean 'NAME'?" or "" (for the end of an error line).
template <class Names>
std::string did_you_mean(std::string_view name, const Names& known) {
  const auto c = closest(name, known);
  return c ? "; did you mean '" + *c + "'?" : std::string();
}

}  // namespace swarm::suggest
