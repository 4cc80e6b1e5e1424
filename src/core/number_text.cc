#include "thor/core/number_text.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "thor/core/error.h"

namespace thor {
namespace {

std::string Trim(const std::string& s) {
  const size_t begin = s.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "";
  const size_t end = s.find_last_not_of(" \t\r\n");
  return s.substr(begin, end - begin + 1);
}

std::vector<std::string> Split(const std::string& s, char separator) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t at = s.find(separator, start);
    parts.push_back(s.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) return parts;
    start = at + 1;
  }
}

std::vector<Vec> ParseItems(const std::vector<std::string>& items, const std::string& item) {
  std::vector<Vec> out;
  out.reserve(items.size());
  for (size_t i = 0; i < items.size(); ++i) out.push_back(ParseNumberList(items[i], Str(item, " ", i + 1)));
  return out;
}

}  // namespace

double ParseFiniteNumber(const std::string& text, const std::string& what) {
  const std::string t = Trim(text);
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(t.c_str(), &end);
  // `end` stops at an embedded NUL, so such text is refused too
  if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE || !std::isfinite(value))
    throw Error(Str(what, ": '", t, "' is not a finite number"));
  return value;
}

Vec ParseNumberList(const std::string& text, const std::string& what) {
  const std::vector<std::string> parts = Split(text, ',');
  Vec v(static_cast<Index>(parts.size()));
  for (size_t i = 0; i < parts.size(); ++i)
    v[static_cast<Index>(i)] = ParseFiniteNumber(parts[i], Str(what, " component ", i));
  return v;
}

std::vector<Vec> ParseNumberListSequence(const std::string& text, const std::string& item) {
  std::vector<std::string> items = Split(text, ';');
  if (!items.empty() && Trim(items.back()).empty()) items.pop_back();  // a trailing ';'
  return ParseItems(items, item);
}

std::vector<Vec> ParseNumberListLines(const std::string& text, const std::string& item) {
  std::vector<std::string> items;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const std::string t = Trim(line);
    if (!t.empty() && t[0] != '#') items.push_back(t);
  }
  return ParseItems(items, item);
}

}  // namespace thor
