#include "scenario/key_access.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <type_traits>
#include <typeinfo>
#include <variant>

#include "common/assert.hpp"

namespace swarm::scenario {
namespace {

// A scalar key's place in a Scenario. The references are taken on a
// non-const Scenario; reading a const one goes through const_cast, never writing.
using IntRef = int& (*)(Scenario&);
using I64Ref = std::int64_t& (*)(Scenario&);
using U64Ref = std::uint64_t& (*)(Scenario&);
using RealRef = double& (*)(Scenario&);
using BoolRef = bool& (*)(Scenario&);
struct ChoiceRef {
  const std::type_info* type;  ///< the enum
  int (*get)(const Scenario&);
  void (*set)(Scenario&, int);
};
using Ref = std::variant<IntRef, I64Ref, U64Ref, RealRef, BoolRef, ChoiceRef>;

Scenario& writable(const Scenario& s) { return const_cast<Scenario&>(s); }  // read only, see above

/// The Ref of a member, from a captureless lambda `Scenario& -> member&`: an
/// enum member is a choice, any other a number or bool (a type of none of
/// these does not compile).
template <class Get>
Ref make_ref(Get get) {
  using M = std::remove_reference_t<decltype(get(std::declval<Scenario&>()))>;
  if constexpr (std::is_enum_v<M>) {
    return ChoiceRef{&typeid(M),
                     [](const Scenario& s) { return static_cast<int>(Get{}(writable(s))); },
                     [](Scenario& s, int v) { Get{}(s) = static_cast<M>(v); }};
  } else {
    return static_cast<M& (*)(Scenario&)>(get);
  }
}

/// A row's place: a scalar's Ref, or a list's codec.
struct Binding {
  Ref ref;
  const ListCodec* list = nullptr;
};

template <KeyType type, class Get>
Binding bind(Get get, const ListCodec* codec) {
  if constexpr (type == KeyType::kList) {
    return {Ref{}, codec};
  } else {
    return {make_ref(get), nullptr};
  }
}

// One binding per row of keys.hpp, in the table's order. Built on first use,
// not at start-up: a Scenario made by another file's static initializer finds
// it ready.
#define SWARM_BIND(name, type, def, lo, hi, choices, member, codec, doc, def_text, follows, alias) \
  bind<KeyType::type>([](Scenario& s) -> auto& { return s.member; }, &codecs::codec),
const std::vector<Binding>& bindings() {
  static const std::vector<Binding> b = {SWARM_SCENARIO_KEYS(SWARM_BIND)};
  return b;
}
#undef SWARM_BIND

const Binding& binding_of(const KeySpec& k) {
  const auto i = static_cast<std::size_t>(&k - kKeys);
  SWARM_ASSERT(i < std::size(kKeys) && bindings().size() == std::size(kKeys));
  return bindings()[i];
}

const Ref& ref_of(const KeySpec& k) {
  SWARM_ASSERT(k.type != KeyType::kList);
  return binding_of(k).ref;
}

std::vector<std::string_view> split_choices(std::string_view choices) {
  std::vector<std::string_view> out;
  std::size_t from = 0;
  while (from <= choices.size()) {
    const auto bar = choices.find('|', from);
    const auto end = bar == std::string_view::npos ? choices.size() : bar;
    out.push_back(choices.substr(from, end - from));
    from = end + 1;
  }
  return out;
}

std::pair<std::string_view, std::string_view> split_dotted(std::string_view dotted) {
  const auto dot = dotted.find('.');
  if (dot == std::string_view::npos) return {dotted, {}};
  return {dotted.substr(0, dot), dotted.substr(dot + 1)};
}

/// The value of a number or bool key as a double (exact for the table's bounds).
double number_of(const Ref& ref, const Scenario& s) {
  Scenario& w = writable(s);
  if (auto p = std::get_if<IntRef>(&ref)) return (*p)(w);
  if (auto p = std::get_if<I64Ref>(&ref)) return static_cast<double>((*p)(w));
  if (auto p = std::get_if<U64Ref>(&ref)) return static_cast<double>((*p)(w));
  if (auto p = std::get_if<RealRef>(&ref)) return (*p)(w);
  if (auto p = std::get_if<BoolRef>(&ref)) return (*p)(w) ? 1.0 : 0.0;
  return static_cast<double>(std::get<ChoiceRef>(ref).get(s));
}

}  // namespace

std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string choice_list(std::string_view choices) {
  const auto names = split_choices(choices);
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
    out += names[i];
  }
  return out;
}

std::string choice_name(const KeySpec& k, int index) {
  const auto names = split_choices(k.choices);
  if (index < 0 || static_cast<std::size_t>(index) >= names.size()) return "?";
  return std::string(names[static_cast<std::size_t>(index)]);
}

bool has_binding(std::string_view name) {
  const KeySpec* k = find_key(name);
  return k != nullptr && (k->type == KeyType::kList) == (binding_of(*k).list != nullptr);
}

const ListCodec& list_codec(const KeySpec& k) {
  SWARM_ASSERT(k.type == KeyType::kList);
  return *binding_of(k).list;
}

// Every scalar member at its row's default (the list members' defaults are their initializers).
Scenario::Scenario() {
  Scenario& s = *this;
  for (const KeySpec& k : keys()) {
    if (k.type == KeyType::kList) continue;
    const Ref& ref = ref_of(k);
    if (auto p = std::get_if<IntRef>(&ref))
      (*p)(s) = static_cast<int>(k.def);
    else if (auto pl = std::get_if<I64Ref>(&ref))
      (*pl)(s) = static_cast<std::int64_t>(k.def);
    else if (auto pu = std::get_if<U64Ref>(&ref))
      (*pu)(s) = static_cast<std::uint64_t>(k.def);
    else if (auto pr = std::get_if<RealRef>(&ref))
      (*pr)(s) = k.def;
    else if (auto pb = std::get_if<BoolRef>(&ref))
      (*pb)(s) = k.def != 0.0;
    else
      std::get<ChoiceRef>(ref).set(s, static_cast<int>(k.def));
  }
}

const char* choice_text(const std::type_info& type, int index) {
  // Every choice key's names as C strings, built once.
  static const auto names = [] {
    std::vector<std::pair<const std::type_info*, std::vector<std::string>>> out;
    for (const KeySpec& k : keys()) {
      if (k.type != KeyType::kChoice) continue;
      std::vector<std::string> texts;
      for (std::string_view n : split_choices(k.choices)) texts.emplace_back(n);
      out.emplace_back(std::get<ChoiceRef>(ref_of(k)).type, std::move(texts));
    }
    return out;
  }();
  for (const auto& [t, texts] : names) {
    if (*t != type) continue;
    if (index < 0 || static_cast<std::size_t>(index) >= texts.size()) return "?";
    return texts[static_cast<std::size_t>(index)].c_str();
  }
  return "?";
}

YAML::Node node_at(const YAML::Node& root, std::string_view dotted) {
  const auto [head, tail] = split_dotted(dotted);
  const YAML::Node& r = root;
  const YAML::Node top = r[std::string(head)];
  if (tail.empty() || !top || !top.IsMap())
    return tail.empty() ? top : YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& t = top;
  return t[std::string(tail)];
}

void check_known_keys(const FieldReader& r, const YAML::Node& root) {
  std::set<std::string> top;
  std::map<std::string, std::set<std::string>> sub;
  for (const KeySpec& k : keys()) {
    for (std::string_view name : {k.name, k.alias}) {
      if (name.empty()) continue;
      const auto [head, tail] = split_dotted(name);
      top.insert(std::string(head));
      if (!tail.empty()) sub[std::string(head)].insert(std::string(tail));
    }
  }
  r.map_keys("", root, top);
  for (const auto& [head, known] : sub) {
    if (auto n = root[head]) r.map_keys(head, n, known);
  }
}

void read_scalar_keys(const FieldReader& r, const YAML::Node& root, Scenario& s) {
  for (const KeySpec& k : keys()) {
    if (k.type == KeyType::kList) continue;
    std::string name(k.name);
    YAML::Node n = node_at(root, k.name);
    if (!k.alias.empty()) {
      const YAML::Node old = node_at(root, k.alias);
      if (n && old)
        r.fail(std::string(k.alias), old, "an older name of " + name + ", which is set too");
      if (old) {
        n = old;
        name = std::string(k.alias);
      }
    }
    const Ref& ref = ref_of(k);
    if (!n) {
      if (!k.follows.empty()) {
        const KeySpec* followed = find_key(k.follows);
        SWARM_ASSERT(followed != nullptr);
        const Ref& from = ref_of(*followed);
        if (auto pl = std::get_if<I64Ref>(&ref)) (*pl)(s) = std::get<I64Ref>(from)(s);
        else std::get<RealRef>(ref)(s) = std::get<RealRef>(from)(s);
      }
      continue;
    }
    switch (k.type) {
      case KeyType::kInt: {
        const auto v =
            r.integer(name, n, static_cast<std::int64_t>(k.lo), static_cast<std::int64_t>(k.hi));
        if (auto pi = std::get_if<IntRef>(&ref))
          (*pi)(s) = static_cast<int>(v);
        else if (auto pl = std::get_if<I64Ref>(&ref))
          (*pl)(s) = v;
        else
          std::get<U64Ref>(ref)(s) = static_cast<std::uint64_t>(v);
        break;
      }
      case KeyType::kReal:
        std::get<RealRef>(ref)(s) = r.real(name, n, k.lo, k.hi);
        break;
      case KeyType::kBool:
        std::get<BoolRef>(ref)(s) = r.boolean(name, n);
        break;
      case KeyType::kChoice: {
        const auto v = r.scalar<std::string>(name, n, "a string");
        const auto names = split_choices(k.choices);
        std::size_t i = 0;
        while (i < names.size() && names[i] != v) ++i;
        if (i == names.size()) r.fail(name, n, "expected " + choice_list(k.choices));
        std::get<ChoiceRef>(ref).set(s, static_cast<int>(i));
        break;
      }
      case KeyType::kList:
        break;
    }
  }
}

void emit_scalar(YAML::Emitter& e, const KeySpec& k, const Scenario& s) {
  const Ref& ref = ref_of(k);
  Scenario& w = writable(s);
  if (auto pi = std::get_if<IntRef>(&ref))
    e << (*pi)(w);
  else if (auto pl = std::get_if<I64Ref>(&ref))
    e << (*pl)(w);
  else if (auto pu = std::get_if<U64Ref>(&ref))
    e << (*pu)(w);
  else if (auto pr = std::get_if<RealRef>(&ref))
    e << shortest((*pr)(w));
  else if (auto pb = std::get_if<BoolRef>(&ref))
    e << (*pb)(w);
  else
    e << choice_name(k, std::get<ChoiceRef>(ref).get(s));
}

std::optional<std::string> scalar_text(const KeySpec& k, const Scenario& s) {
  if (k.type == KeyType::kList) return std::nullopt;
  const Ref& ref = ref_of(k);
  if (k.type == KeyType::kChoice) return choice_name(k, std::get<ChoiceRef>(ref).get(s));
  if (k.type == KeyType::kBool) return number_of(ref, s) != 0.0 ? "true" : "false";
  if (auto p = std::get_if<I64Ref>(&ref)) return std::to_string((*p)(writable(s)));
  if (auto p = std::get_if<U64Ref>(&ref)) return std::to_string((*p)(writable(s)));
  if (auto p = std::get_if<IntRef>(&ref)) return std::to_string((*p)(writable(s)));
  return shortest(number_of(ref, s));
}

std::optional<std::string> scalar_problem(const KeySpec& k, const Scenario& s) {
  const Ref& ref = ref_of(k);
  const double v = number_of(ref, s);
  switch (k.type) {
    case KeyType::kInt:
      if (v < k.lo || v > k.hi) {
        return "out of range [" + std::to_string(static_cast<std::int64_t>(k.lo)) + ", " +
               std::to_string(static_cast<std::int64_t>(k.hi)) + "]";
      }
      return std::nullopt;
    case KeyType::kReal:
      if (!std::isfinite(v) || v < k.lo || v > k.hi) {
        std::ostringstream os;
        os << "out of range [" << k.lo << ", " << k.hi << "]";
        return os.str();
      }
      return std::nullopt;
    case KeyType::kChoice:
      if (choice_name(k, static_cast<int>(v)) == "?") return "expected " + choice_list(k.choices);
      return std::nullopt;
    case KeyType::kBool:
    case KeyType::kList:
      return std::nullopt;
  }
  return std::nullopt;
}

namespace {

const char* type_name(KeyType t) {
  switch (t) {
    case KeyType::kInt:
      return "int";
    case KeyType::kReal:
      return "real";
    case KeyType::kBool:
      return "bool";
    case KeyType::kChoice:
      return "choice";
    case KeyType::kList:
      return "list";
  }
  return "?";
}

std::string json_string(std::string_view v) {
  std::string out = "\"";
  for (char c : v) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

/// A key's default as the written scenario has it.
std::string default_text(const KeySpec& k) {
  if (auto t = scalar_text(k, defaults())) return *t;
  YAML::Emitter e;
  e << YAML::Flow;
  list_codec(k).emit(e, defaults());
  return e.c_str();
}

}  // namespace

std::string keys_json() {
  std::string out = "[\n";
  for (const KeySpec& k : keys()) {
    out += std::string(&k == kKeys ? "" : ",\n") + "  {\"name\": " + json_string(k.name) +
           ", \"type\": " + json_string(type_name(k.type)) +
           ", \"default\": " + json_string(default_text(k));
    if (k.type == KeyType::kInt || k.type == KeyType::kReal)
      out += ", \"lo\": " + shortest(k.lo) + ", \"hi\": " + shortest(k.hi);
    if (k.type == KeyType::kChoice) {
      out += ", \"choices\": [";
      const auto names = split_choices(k.choices);
      for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + json_string(names[i]);
      out += "]";
    }
    if (!k.follows.empty()) out += ", \"follows\": " + json_string(k.follows);
    if (!k.alias.empty()) out += ", \"alias\": " + json_string(k.alias);
    out += ", \"doc\": " + json_string(k.doc) + "}";
  }
  return out + "\n]\n";
}

std::string keys_text() {
  std::string out;
  for (const KeySpec& k : keys()) {
    out += std::string(k.name) + " (" + type_name(k.type) + ", default " + default_text(k);
    if (k.type == KeyType::kInt || k.type == KeyType::kReal)
      out += ", " + shortest(k.lo) + " to " + shortest(k.hi);
    if (k.type == KeyType::kChoice) out += ", " + choice_list(k.choices);
    if (!k.follows.empty()) out += ", unset: " + std::string(k.follows);
    out += "): " + std::string(k.doc) + "\n";
  }
  return out;
}

}  // namespace swarm::scenario
