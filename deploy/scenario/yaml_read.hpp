// Reading checked values out of a YAML tree, one error line per bad value:
// "ORIGIN: key 'K': value 'V': reason". Shared by the scenario and its faults.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <set>
#include <sstream>
#include <string>

#include "common/suggest.hpp"
#include "scenario/scenario.hpp"
#include "scenario/yaml_text.hpp"

namespace swarm::scenario {

class FieldReader {
 public:
  /// `value_limit` > 0: a value longer than this is cut in error lines
  /// (its first value_limit - 3 characters and "..."; a genome is long).
  explicit FieldReader(std::string origin, std::size_t value_limit = 0)
      : origin_(std::move(origin)), value_limit_(value_limit) {}

  /// The source named in every error line.
  const std::string& origin() const { return origin_; }

  [[noreturn]] void fail(const std::string& key, const std::string& value, const std::string& why) const {
    throw ScenarioError(origin_ + ": key '" + key + "': value '" + value + "': " + why);
  }

  [[noreturn]] void fail(const std::string& key, const YAML::Node& value,
                         const std::string& why) const {
    std::string text = describe(value);
    if (value_limit_ > 3 && text.size() > value_limit_) text = text.substr(0, value_limit_ - 3) + "...";
    fail(key, text, why);
  }

  template <class T>
  T scalar(const std::string& key, const YAML::Node& n, const char* type_name) const {
    if (!n.IsScalar()) fail(key, n, std::string("expected ") + type_name);
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(key, n, std::string("expected ") + type_name);
    }
  }

  int64_t integer(const std::string& key, const YAML::Node& n, int64_t lo, int64_t hi) const {
    auto v = scalar<int64_t>(key, n, "an integer");
    if (v < lo || v > hi) {
      fail(key, n, "out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    return v;
  }

  double real(const std::string& key, const YAML::Node& n, double lo, double hi) const {
    auto v = scalar<double>(key, n, "a number");
    if (!std::isfinite(v) || v < lo || v > hi) {
      std::ostringstream os;
      os << "out of range [" << lo << ", " << hi << "]";
      fail(key, n, os.str());
    }
    return v;
  }

  bool boolean(const std::string& key, const YAML::Node& n) const {
    return scalar<bool>(key, n, "true or false");
  }

  /// A scalar as written.
  std::string text(const std::string& key, const YAML::Node& n) const {
    if (!n.IsScalar()) fail(key, n, "expected a string");
    return n.Scalar();
  }

  void map_keys(const std::string& key, const YAML::Node& n, const std::set<std::string>& known) const {
    if (!n.IsMap()) fail(key, n, "expected a map");
    for (const auto& kv : n) {
      const auto name = kv.first.as<std::string>();
      if (!known.count(name)) {
        fail(key.empty() ? name : key + "." + name, kv.second, "unknown key" + suggest::did_you_mean(name, known));
      }
    }
  }

 protected:
  std::string origin_;
  std::size_t value_limit_ = 0;
};

}  // namespace swarm::scenario
