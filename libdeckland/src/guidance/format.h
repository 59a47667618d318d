#pragma once
// Numbers in guidance's reasons and notes: three significant digits.
#include <sstream>
#include <string>

namespace deckland::detail {

inline std::string fmt(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

}  // namespace deckland::detail
