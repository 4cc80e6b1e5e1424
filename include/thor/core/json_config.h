// Reading config structs from JSON with errors that name the file, key, value and expected type.
// Every config struct offers ToJson/FromJson built on these helpers; FromJson rejects unknown keys.
#ifndef THOR_CORE_JSON_CONFIG_H_
#define THOR_CORE_JSON_CONFIG_H_

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "thor/core/error.h"

namespace thor {

using Json = nlohmann::json;

namespace json_internal {

template <typename T>
struct IsVector : std::false_type {};
template <typename U, typename A>
struct IsVector<std::vector<U, A>> : std::true_type {};

// Whether the numbers in `v` convert to T exactly. Converting a float out of an integral type's
// range is undefined behaviour in C++ (nlohmann's get<int> does a plain cast), so an integral T takes
// an integer in its range or a float holding one; anything that is not a number is left to get<T>.
template <typename T>
bool Fits(const Json& v) {
  if constexpr (IsVector<T>::value) {
    if (!v.is_array()) return true;
    for (const Json& e : v)
      if (!Fits<typename T::value_type>(e)) return false;
    return true;
  } else if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
    using Limits = std::numeric_limits<T>;
    const auto max = static_cast<uint64_t>(Limits::max());
    if (v.is_number_unsigned()) return v.get<uint64_t>() <= max;
    if (v.is_number_integer()) {
      const int64_t x = v.get<int64_t>();
      return x >= 0 ? static_cast<uint64_t>(x) <= max : x >= static_cast<int64_t>(Limits::min());
    }
    if (!v.is_number_float()) return true;
    // the doubles that convert are the integral ones in [min, max + 1); max + 1 is a power of two
    const double x = v.get<double>();
    return std::floor(x) == x && x >= static_cast<double>(Limits::min()) &&
           x < 2.0 * static_cast<double>(Limits::max() / 2 + 1);
  } else {
    return true;
  }
}

}  // namespace json_internal

// Whether `text` is valid UTF-8, as a JSON string must be (dumping one that is not throws).
bool IsValidUtf8(const std::string& text);

// `j` as JSON text for an error message: invalid UTF-8 is replaced, long text is cut.
std::string DumpForMessage(const Json& j);

// Reads `obj[key]` into `*out` if present (leaves the default otherwise). `where` names the source
// (file or section) for error messages. Throws thor::Error on a type mismatch or a number out of the
// range of T (for integral T: not an integer in its range).
template <typename T>
void ReadKey(const Json& obj, const char* key, T* out, const std::string& where) {
  auto it = obj.find(key);
  if (it == obj.end()) return;
  if (!json_internal::Fits<T>(*it))
    throw Error(Str(where, ": key '", key, "' is not an integer in range: got ", DumpForMessage(*it)));
  try {
    *out = it->get<T>();
  } catch (const nlohmann::json::exception&) {
    throw Error(Str(where, ": key '", key, "' has the wrong type: got ", DumpForMessage(*it), " (",
                    it->type_name(), ")"));
  }
}

// Throws thor::Error if `obj` is not an object or holds a key outside `allowed`.
void RejectUnknownKeys(const Json& obj, std::initializer_list<const char*> allowed,
                       const std::string& where);
void RejectUnknownKeys(const Json& obj, const std::vector<std::string>& allowed,
                       const std::string& where);

// Applies "a.b=value" to a JSON object: the value is parsed as JSON when it parses, else taken as a
// string. Throws thor::Error if the text has no '=', is not valid UTF-8, has an empty key part, or
// names a key inside a value that is not an object.
void ApplyOverride(Json* obj, const std::string& assignment);

// Parses a JSON file; errors name the path and the parse position.
Json ReadJsonFile(const std::string& path);

// `x` as a JSON number, or null when it is NaN or infinite (JSON has neither).
Json NumberOrNull(double x);

// FNV-1a 64 of the compact dump of `body` as 16 hex digits (nlohmann's dump is canonical: sorted
// keys, shortest round-trip doubles), the checksum of the project's JSON files.
std::string JsonChecksum(const Json& body);

// Doubles bit for bit as one string of 16 hex digits each (the bytes of each double, in memory
// order): exact for every value, NaN included, and several times faster to write and read than
// decimal text, for the state files written after every iteration.
std::string EncodeDoubles(const double* data, size_t n);
// Throws thor::Error naming `where` when `hex` is not 16 * expected_n hex digits.
std::vector<double> DecodeDoubles(const std::string& hex, size_t expected_n, const std::string& where);

}  // namespace thor

#endif  // THOR_CORE_JSON_CONFIG_H_
