#include "thor/core/json_config.h"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "thor/core/file_io.h"
#include "thor/core/rng.h"

namespace thor {
namespace {

template <typename Names>
void RejectUnknown(const Json& obj, const Names& allowed, const std::string& where) {
  if (!obj.is_object()) throw Error(Str(where, ": expected a JSON object, got ", obj.type_name()));
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    const bool known = std::any_of(allowed.begin(), allowed.end(),
                                   [&](const auto& name) { return it.key() == name; });
    if (!known) {
      std::string list;
      for (const auto& name : allowed) list += std::string(list.empty() ? "" : ", ") + name;
      throw Error(Str(where, ": unknown key '", it.key(), "' (known keys: ", list, ")"));
    }
  }
}

}  // namespace

void RejectUnknownKeys(const Json& obj, std::initializer_list<const char*> allowed,
                       const std::string& where) {
  RejectUnknown(obj, allowed, where);
}

void RejectUnknownKeys(const Json& obj, const std::vector<std::string>& allowed,
                       const std::string& where) {
  RejectUnknown(obj, allowed, where);
}

bool IsValidUtf8(const std::string& text) {
  // nlohmann's serializer checks the encoding of every string it writes
  try {
    (void)Json(text).dump();
  } catch (const nlohmann::json::type_error&) {
    return false;
  }
  return true;
}

std::string DumpForMessage(const Json& j) {
  constexpr size_t kMaxLength = 200;
  std::string text = j.dump(/*indent=*/-1, ' ', /*ensure_ascii=*/false, Json::error_handler_t::replace);
  if (text.size() > kMaxLength) text = text.substr(0, kMaxLength) + "...";
  return text;
}

void ApplyOverride(Json* obj, const std::string& assignment) {
  // a JSON string must be valid UTF-8, or every later dump of the config throws
  if (!IsValidUtf8(assignment)) throw Error("--set: the assignment is not valid UTF-8 text");
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error(Str("--set expects key=value, got '", assignment, "'"));
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  Json value = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded()) value = text;
  Json* node = obj;
  size_t start = 0;
  while (true) {
    const size_t dot = path.find('.', start);
    const std::string part = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (part.empty()) throw Error(Str("--set: empty key part in '", path, "'"));
    if (!node->is_object() && !node->is_null())
      throw Error(Str("--set ", path, ": '", path.substr(0, start == 0 ? 0 : start - 1),
                      "' is not an object"));
    if (dot == std::string::npos) {
      (*node)[part] = value;
      return;
    }
    node = &(*node)[part];
    start = dot + 1;
  }
}

Json NumberOrNull(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

Json ReadJsonFile(const std::string& path) {
  const std::string text = ReadFile(path);
  try {
    return Json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for 1e99999
    throw Error(Str(path, ": invalid JSON: ", e.what()));
  }
}

std::string JsonChecksum(const Json& body) {
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016" PRIx64, HashName(body.dump()));
  return hex;
}

std::string EncodeDoubles(const double* data, size_t n) {
  static const char kDigits[] = "0123456789abcdef";
  std::string out(16 * n, '0');
  const unsigned char* bytes = reinterpret_cast<const unsigned char*>(data);
  for (size_t i = 0; i < 8 * n; ++i) {
    out[2 * i] = kDigits[bytes[i] >> 4];
    out[2 * i + 1] = kDigits[bytes[i] & 15];
  }
  return out;
}

std::vector<double> DecodeDoubles(const std::string& hex, size_t expected_n, const std::string& where) {
  if (hex.size() != 16 * expected_n)
    throw Error(Str(where, ": ", hex.size(), " hex digits, expected ", 16 * expected_n, " (", expected_n, " doubles)"));
  auto nibble = [&](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    throw Error(Str(where, ": '", c, "' is not a lowercase hex digit"));
  };
  std::vector<double> out(expected_n);
  unsigned char* bytes = reinterpret_cast<unsigned char*>(out.data());
  for (size_t i = 0; i < 8 * expected_n; ++i) bytes[i] = static_cast<unsigned char>(nibble(hex[2 * i]) << 4 | nibble(hex[2 * i + 1]));
  return out;
}

}  // namespace thor
