// Reading config structs from JSON with errors that name the file, key, value and expected type.
// Every config struct offers ToJson/FromJson built on these helpers; FromJson rejects unknown keys.
#ifndef THOR_CORE_JSON_CONFIG_H_
#define THOR_CORE_JSON_CONFIG_H_

#include <nlohmann/json.hpp>
#include <initializer_list>
#include <string>
#include <vector>

#include "thor/core/error.h"

namespace thor {

using Json = nlohmann::json;

// Reads `obj[key]` into `*out` if present (leaves the default otherwise). `where` names the source
// (file or section) for error messages. Throws thor::Error on a type mismatch.
template <typename T>
void ReadKey(const Json& obj, const char* key, T* out, const std::string& where) {
  auto it = obj.find(key);
  if (it == obj.end()) return;
  try {
    *out = it->get<T>();
  } catch (const nlohmann::json::exception&) {
    throw Error(Str(where, ": key '", key, "' has the wrong type: got ", it->dump(), " (",
                    it->type_name(), ")"));
  }
}

// Throws thor::Error if `obj` is not an object or holds a key outside `allowed`.
void RejectUnknownKeys(const Json& obj, std::initializer_list<const char*> allowed,
                       const std::string& where);
void RejectUnknownKeys(const Json& obj, const std::vector<std::string>& allowed,
                       const std::string& where);

// Applies "a.b=value" to a JSON object: the value is parsed as JSON when it parses, else taken as a
// string. Throws thor::Error if the text has no '='.
void ApplyOverride(Json* obj, const std::string& assignment);

// Parses a JSON file; errors name the path and the parse position.
Json ReadJsonFile(const std::string& path);

// FNV-1a 64 of the compact dump of `body` as 16 hex digits (nlohmann's dump is canonical: sorted
// keys, shortest round-trip doubles), the checksum of the project's JSON files.
std::string JsonChecksum(const Json& body);

}  // namespace thor

#endif  // THOR_CORE_JSON_CONFIG_H_
