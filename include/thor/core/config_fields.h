// Config structs declared once. A struct lists its fields in one table,
//
//   template <class Self, class Visit> static void Fields(Self& self, Visit&& field) {
//     field("env", self.env);
//     field("iterations", self.iterations, AtLeast(1));
//     field("discount", self.discount, InRange(0, 1));
//   }
//
// and the helpers below derive from it ToJson, FromJson (unknown keys rejected, wrong types and
// out-of-range values refused with the source, key and value in the message), the known-key list and
// the range checks, so a key cannot be spelt in one place and missed in another. `enum class` fields
// are read and written by name through their EnumTable (thor/core/enum_names.h).
#ifndef THOR_CORE_CONFIG_FIELDS_H_
#define THOR_CORE_CONFIG_FIELDS_H_

#include <cmath>
#include <concepts>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "thor/core/enum_names.h"
#include "thor/core/error.h"
#include "thor/core/json_config.h"

namespace thor {

// Allowed values of a numeric field (or of every element of a numeric list field).
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;  // lo itself excluded
  bool hi_open = false;

  bool Contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);  // false for NaN
  }
  std::string ToString() const;
};

inline Range AtLeast(double lo) { return Range{lo, std::numeric_limits<double>::infinity(), false, false}; }
inline Range Positive() { return Range{0, std::numeric_limits<double>::infinity(), true, false}; }
inline Range InRange(double lo, double hi) { return Range{lo, hi, false, false}; }
// Any finite value.
inline Range Finite() {
  return Range{-std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), false, false};
}

// A struct with a field table (nested configs are read and written as JSON objects).
template <class T>
concept HasFieldTable = requires(T& t) { T::Fields(t, [](const char*, auto&, Range) {}); };
// A value with a JSON form of its own (ConfigOverrides): a field of it is read and written through it.
template <class T>
concept HasJsonForm = requires(const T& t, const Json& j, const std::string& where) {
  { t.ToJson() } -> std::convertible_to<Json>;
  { T::FromJson(j, where) } -> std::convertible_to<T>;
};

template <class C>
Json ConfigToJson(const C& c);
template <class C>
void ConfigFromJsonInto(const Json& j, const std::string& where, C* c);

namespace internal {

template <class T>
struct IsVector : std::false_type {};
template <class T>
struct IsVector<std::vector<T>> : std::true_type {};

template <class T>
Json FieldToJson(const T& value) {
  if constexpr (std::is_enum_v<T>) {
    return EnumName(value);
  } else if constexpr (HasFieldTable<T>) {
    return ConfigToJson(value);
  } else if constexpr (HasJsonForm<T>) {
    return value.ToJson();
  } else {
    return Json(value);
  }
}

template <class T>
void FieldFromJson(const Json& obj, const char* key, T* out, const std::string& where) {
  if constexpr (std::is_enum_v<T>) {
    auto it = obj.find(key);
    if (it == obj.end()) return;
    if (!it->is_string())
      throw Error(Str(where, ": key '", key, "' must be one of ", EnumChoices<T>(), ", got ", it->dump()));
    try {
      *out = ParseEnum<T>(it->get<std::string>());
    } catch (const Error& e) {
      throw Error(Str(where, ": key '", key, "': ", e.what()));
    }
  } else if constexpr (HasFieldTable<T>) {
    auto it = obj.find(key);
    if (it != obj.end()) ConfigFromJsonInto(*it, Str(where, ": ", key), out);
  } else if constexpr (HasJsonForm<T>) {
    auto it = obj.find(key);
    if (it != obj.end()) *out = T::FromJson(*it, Str(where, ": ", key));
  } else {
    ReadKey(obj, key, out, where);
  }
}

template <class T>
bool FieldInRange(const T& value, const Range& range) {
  if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
    return range.Contains(static_cast<double>(value));
  } else if constexpr (IsVector<T>::value) {
    for (const auto& v : value)
      if (!FieldInRange(v, range)) return false;
    return true;
  } else {
    return true;
  }
}

}  // namespace internal

// The config's keys, in table order.
template <class C>
std::vector<std::string> ConfigKeys() {
  std::vector<std::string> keys;
  C c{};
  C::Fields(c, [&](const char* key, auto&, Range = {}) { keys.emplace_back(key); });
  return keys;
}

template <class C>
Json ConfigToJson(const C& c) {
  Json j = Json::object();
  C::Fields(c, [&](const char* key, const auto& value, Range = {}) { j[key] = internal::FieldToJson(value); });
  return j;
}

// Checks every field against its range; on failure names the key, the value and the range.
template <class C>
bool CheckConfigRanges(const C& c, std::string* error) {
  bool ok = true;
  C::Fields(c, [&](const char* key, const auto& value, Range range = {}) {
    if (!ok || internal::FieldInRange(value, range)) return;
    ok = false;
    *error = Str(key, " must be ", range.ToString(), ", got ", internal::FieldToJson(value).dump());
  });
  return ok;
}

// Reads the keys present in `j` over the values of `*c`: unknown keys, wrong types and out-of-range
// values throw thor::Error naming `where` and the key. Cross-field rules are the struct's Validate.
template <class C>
void ConfigFromJsonInto(const Json& j, const std::string& where, C* c) {
  RejectUnknownKeys(j, ConfigKeys<C>(), where);
  C::Fields(*c, [&](const char* key, auto& value, Range range = {}) {
    internal::FieldFromJson(j, key, &value, where);
    if (j.contains(key) && !internal::FieldInRange(value, range))
      throw Error(Str(where, ": key '", key, "' must be ", range.ToString(), ", got ", j[key].dump()));
  });
}

template <class C>
C ConfigFromJson(const Json& j, const std::string& where) {
  C c{};
  ConfigFromJsonInto(j, where, &c);
  return c;
}

// Some fields of a config, stated with typed values: a typed override. The library builds the
// configs it runs and takes the caller's overrides as this value (an experiment's `train` section, the
// user's `--set key=value` turned into values once at the CLI's edge), never as key=value text. Read
// through C's field table, so an unknown key, a wrong type or a value out of range is refused where
// the overrides are made, naming the source and the key.
template <class C>
class ConfigOverrides {
 public:
  ConfigOverrides() = default;
  // The keys of the object `j` as C's fields; throws thor::Error naming `where` and the key.
  static ConfigOverrides FromJson(const Json& j, const std::string& where) {
    if (!j.is_object()) throw Error(Str(where, ": expected an object of config keys, got ", j.dump()));
    ConfigOverrides o;
    ConfigFromJsonInto(j, where, &o.settings_);
    // each stated key as its typed value writes it (1 for 1.0 where the field is an int, ...)
    const Json typed = ConfigToJson(o.settings_);
    for (auto it = j.begin(); it != j.end(); ++it) o.stated_[it.key()] = typed.at(it.key());
    return o;
  }
  // "key=value" texts (ApplyOverride's form), as the CLI takes them from the user.
  static ConfigOverrides FromAssignments(const std::vector<std::string>& assignments, const std::string& where) {
    Json j = Json::object();
    for (const std::string& a : assignments) ApplyOverride(&j, a);
    return FromJson(j, where);
  }
  // The stated keys and their values.
  Json ToJson() const { return stated_; }
  bool empty() const { return stated_.empty(); }
  bool Has(const std::string& key) const { return stated_.contains(key); }
  // C's defaults with the stated fields.
  const C& settings() const { return settings_; }
  // The stated fields written over `*c`; `where` names the result for its range errors.
  void ApplyTo(C* c, const std::string& where) const { ConfigFromJsonInto(stated_, where, c); }

 private:
  C settings_{};
  Json stated_ = Json::object();
};

}  // namespace thor

#endif  // THOR_CORE_CONFIG_FIELDS_H_
