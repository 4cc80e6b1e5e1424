// Names of `enum class` values, declared once per enum and used for every parse, print and error
// message. An enum opts in with a specialisation beside its declaration:
//
//   template <> struct EnumTable<nn::Activation> {
//     static constexpr const char* kWhat = "activation";
//     static constexpr std::array<std::pair<nn::Activation, const char*>, 2> kNames{
//         {{nn::Activation::kTanh, "tanh"}, {nn::Activation::kRelu, "relu"}}};
//   };
#ifndef THOR_CORE_ENUM_NAMES_H_
#define THOR_CORE_ENUM_NAMES_H_

#include <array>
#include <string>
#include <utility>

#include "thor/core/check.h"
#include "thor/core/error.h"

namespace thor {

template <class E>
struct EnumTable;  // specialised for each enum

// The allowed names, "'a', 'b' or 'c'".
template <class E>
std::string EnumChoices() {
  std::string out;
  const auto& names = EnumTable<E>::kNames;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
    out += Str("'", names[i].second, "'");
  }
  return out;
}

template <class E>
const char* EnumName(E value) {
  for (const auto& [v, name] : EnumTable<E>::kNames)
    if (v == value) return name;
  THOR_CHECK_MSG(false, "a value of enum '" << EnumTable<E>::kWhat << "' has no name in its EnumTable");
  return "";
}

// Throws thor::Error naming the enum's role and its allowed names.
template <class E>
E ParseEnum(const std::string& name) {
  for (const auto& [v, n] : EnumTable<E>::kNames)
    if (name == n) return v;
  throw Error(Str(EnumTable<E>::kWhat, " must be ", EnumChoices<E>(), ", got '", name, "'"));
}

}  // namespace thor

#endif  // THOR_CORE_ENUM_NAMES_H_
