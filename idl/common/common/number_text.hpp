// A number read from text the one way every command-line and file reader of
// the tree reads it: the whole text is a number (std::stod's syntax, "1e3",
// "nan", "inf" included), or it is not one. Range and finiteness are the
// caller's to check, with its own words.
#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>

namespace swarm {

/// The number `text` spells in full; nothing for "", "3x", "abc" or out of double's range.
inline std::optional<double> number_from_text(const std::string& text) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used == 0 || used != text.size()) return std::nullopt;
  return v;
}

}  // namespace swarm
