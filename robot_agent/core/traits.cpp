#include "robot_agent/core/traits.hpp"

#include <array>
#include <cstddef>

#include "common/assert.hpp"

namespace swarm::agent {
namespace {

using A = scenario::Algorithm;
using T = AlgorithmTraits;

// One row per algorithm, in the order of the enum (checked below).
constexpr std::array<AlgorithmTraits, 9> kTraits = {{
    //  algorithm        rule          beta              group              red               speed              loc    evo
    {A::kBasic,        T::Rule::kBasic, T::Beta::kNone,      T::Group::kNone,       T::Red::kNever,     T::Speed::kNominal,   false, false},
    {A::kAlpha,        T::Rule::kAlpha, T::Beta::kNone,      T::Group::kNone,       T::Red::kNever,     T::Speed::kNominal,   false, false},
    {A::kBeta,         T::Rule::kBeta,  T::Beta::kFixed,     T::Group::kNone,       T::Red::kNever,     T::Speed::kNominal,   false, false},
    {A::kLocalisation, T::Rule::kBeta,  T::Beta::kFixed,     T::Group::kNone,       T::Red::kNever,     T::Speed::kNominal,   true,  false},
    {A::kTaxis,        T::Rule::kBeta,  T::Beta::kFixed,     T::Group::kNone,       T::Red::kLight,     T::Speed::kNominal,   false, false},
    {A::kConcentric,   T::Rule::kBeta,  T::Beta::kGroup,     T::Group::kConcentric, T::Red::kNever,     T::Speed::kNominal,   false, false},
    {A::kRadial,       T::Rule::kBeta,  T::Beta::kMatrix,    T::Group::kIdMod3,     T::Red::kNever,     T::Speed::kNominal,   false, false},
    {A::kAxis,         T::Rule::kBeta,  T::Beta::kFixed,     T::Group::kNone,       T::Red::kLight,     T::Speed::kAxis,      false, false},
    {A::kEvolution,    T::Rule::kBeta,  T::Beta::kPhenotype, T::Group::kNone,       T::Red::kPhenotype, T::Speed::kPhenotype, false, true},
}};

constexpr bool in_enum_order() {
  for (std::size_t i = 0; i < kTraits.size(); ++i) {
    if (static_cast<std::size_t>(kTraits[i].algorithm) != i) return false;
  }
  return true;
}
static_assert(in_enum_order(), "kTraits rows must follow the order of scenario::Algorithm");

}  // namespace

const AlgorithmTraits& traits(scenario::Algorithm a) {
  const auto i = static_cast<std::size_t>(a);
  SWARM_ASSERT(i < kTraits.size());
  return kTraits[i];
}

}  // namespace swarm::agent
