#pragma once
/// \file
/// \brief Range checks of the config structs' validate() (internal to libdeckland: not installed).
/// A failed check throws InputError naming `section.field` and what was expected.

#include <cmath>
#include <string>

#include "deckland/input_error.h"

namespace deckland::detail {

/// Throws InputError("section.field: expected <expected>") unless ok.
inline void requireField(bool ok, const std::string& section, const char* field,
                         const std::string& expected) {
  if (!ok) throw InputError("", 0, section + "." + field, "expected " + expected);
}
/// v finite and in [lo, hi].
inline bool in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }
/// v finite and in (lo, hi].
inline bool inOpen(double v, double lo, double hi) { return std::isfinite(v) && v > lo && v <= hi; }

}  // namespace deckland::detail
