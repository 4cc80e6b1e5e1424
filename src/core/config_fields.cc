#include "thor/core/config_fields.h"

#include <cmath>

namespace thor {
namespace {

std::string Bound(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return Str(v);
}

}  // namespace

std::string Range::ToString() const {
  const bool no_lo = std::isinf(lo) || lo == -std::numeric_limits<double>::max();
  const bool no_hi = std::isinf(hi) || hi == std::numeric_limits<double>::max();
  if (no_lo && no_hi) return "finite";
  if (no_hi) return Str(lo_open ? "> " : ">= ", Bound(lo));
  if (no_lo) return Str(hi_open ? "< " : "<= ", Bound(hi));
  return Str("in ", lo_open ? "(" : "[", Bound(lo), ", ", Bound(hi), hi_open ? ")" : "]");
}

}  // namespace thor
