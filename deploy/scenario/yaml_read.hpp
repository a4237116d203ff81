// Reading checked values out of a YAML tree, one error line per bad value:
// "ORIGIN: key 'K': value 'V': reason". Shared by the scenario and its faults.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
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
  explicit FieldReader(std::string origin) : origin_(std::move(origin)) {}

  /// The source named in every error line.
  const std::string& origin() const { return origin_; }

  [[noreturn]] void fail(const std::string& key, const YAML::Node& value,
                         const std::string& why) const {
    throw ScenarioError(origin_ + ": key '" + key + "': value '" + describe(value) + "': " + why);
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
};

}  // namespace swarm::scenario
