#pragma once
/// \file
/// \brief The table that declares each key of one section of config/landing.yaml once: its YAML
/// name, the struct field it fills, its unit, its range and its one-line meaning (the default is
/// the default-constructed struct's). It drives the parsing, the range checks of validate() and
/// the reference documentation (internal to libdeckland: not installed).

#include <cmath>
#include <cstdlib>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "config/config_checks.h"
#include "deckland/config/yaml_fields.h"

namespace deckland::detail {

enum class KeyKind { kNumber, kCount, kFlag, kChoice };

/// A range as written in the table: "(0, 1]", "[0.3, max_tracking_altitude_m)", "0 (off) or
/// [0.2, 5]". An end may name another numeric key of the same section (its value is the bound).
struct Interval {
  std::string text;  ///< without the "0 (off) or " prefix
  bool zero_off = false;
  double lo = 0.0, hi = 0.0;
  std::string lo_key, hi_key;
  bool lo_open = false, hi_open = false;
};

inline Interval parseInterval(const std::string& written) {
  Interval r;
  static const std::string kOff = "0 (off) or ";
  std::string t = written;
  if (t.compare(0, kOff.size(), kOff) == 0) {
    r.zero_off = true;
    t = t.substr(kOff.size());
  }
  r.text = t;
  const std::size_t comma = t.find(", ");
  if (t.size() < 5 || (t.front() != '(' && t.front() != '[') ||
      (t.back() != ')' && t.back() != ']') || comma == std::string::npos) {
    throw std::logic_error("config table: malformed range '" + written + "'");
  }
  r.lo_open = t.front() == '(';
  r.hi_open = t.back() == ')';
  auto end = [&](const std::string& s, double* v, std::string* key) {
    char* stop = nullptr;
    *v = std::strtod(s.c_str(), &stop);
    if (stop == s.c_str() || *stop != '\0') {
      *v = 0.0;
      *key = s;
    }
  };
  end(t.substr(1, comma - 1), &r.lo, &r.lo_key);
  end(t.substr(comma + 2, t.size() - comma - 3), &r.hi, &r.hi_key);
  return r;
}

/// One key of section S.
template <typename S>
struct Key {
  std::string name;
  KeyKind kind = KeyKind::kNumber;
  double S::*number = nullptr;              ///< kNumber
  int S::*count = nullptr;                  ///< kCount
  bool S::*flag = nullptr;                  ///< kFlag
  std::vector<std::string> choices;         ///< kChoice: the YAML spellings
  std::function<int(const S&)> get_choice;  ///< index into choices, -1: none
  std::function<void(S&, int)> set_choice;
  std::string unit;  ///< "" when dimensionless
  Interval range;    ///< kNumber, kCount
  std::string meaning;
  std::string noun = "a value";  ///< the range message: "<noun> in <range> <unit>"
  std::string note;              ///< appended to that message
};

/// One section of config/landing.yaml: the mapping `name:` filling the struct S.
template <typename S>
struct Section {
  std::string name;
  std::string meaning;
  std::vector<Key<S>> keys;
};

template <typename S>
Key<S> number(const char* name, double S::*m, const char* unit, const char* range,
              const char* meaning, const char* noun = "a value", const char* note = "") {
  Key<S> k;
  k.name = name;
  k.kind = KeyKind::kNumber;
  k.number = m;
  k.unit = unit;
  k.range = parseInterval(range);
  k.meaning = meaning;
  k.noun = noun;
  k.note = note;
  return k;
}

template <typename S>
Key<S> count(const char* name, int S::*m, const char* range, const char* meaning,
             const char* noun = "a count") {
  Key<S> k;
  k.name = name;
  k.kind = KeyKind::kCount;
  k.count = m;
  k.range = parseInterval(range);
  k.meaning = meaning;
  k.noun = noun;
  return k;
}

template <typename S>
Key<S> flag(const char* name, bool S::*m, const char* meaning) {
  Key<S> k;
  k.name = name;
  k.kind = KeyKind::kFlag;
  k.flag = m;
  k.meaning = meaning;
  return k;
}

/// An enum field; the spellings are toString() of the values, in the order given.
template <typename S, typename E>
Key<S> choice(const char* name, E S::*m, std::vector<E> values, const char* meaning) {
  Key<S> k;
  k.name = name;
  k.kind = KeyKind::kChoice;
  for (E e : values) k.choices.push_back(toString(e));
  k.get_choice = [m, values](const S& s) {
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (values[i] == s.*m) return static_cast<int>(i);
    }
    return -1;
  };
  k.set_choice = [m, values](S& s, int i) { s.*m = values[static_cast<std::size_t>(i)]; };
  k.meaning = meaning;
  return k;
}

/// "a or b", "a, b or c".
inline std::string choiceText(const std::vector<std::string>& c) {
  std::string s;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (i > 0) s += i + 1 == c.size() ? " or " : ", ";
    s += c[i];
  }
  return s;
}

/// What a range check expects, as its message says it.
template <typename S>
std::string expectedText(const Key<S>& k) {
  if (k.kind == KeyKind::kChoice) return choiceText(k.choices);
  if (k.kind == KeyKind::kFlag) return "true or false";
  return (k.range.zero_off ? "0 (off) or " : "") + k.noun + " in " + k.range.text +
         (k.unit.empty() ? "" : " " + k.unit) + k.note;
}

/// The value of the numeric key `name` of the section (a range's end that names a key).
template <typename S>
double numberOf(const Section<S>& t, const S& s, const std::string& name) {
  for (const Key<S>& k : t.keys) {
    if (k.name != name) continue;
    if (k.kind == KeyKind::kNumber) return s.*k.number;
    if (k.kind == KeyKind::kCount) return s.*k.count;
  }
  throw std::logic_error("config table: " + t.name + " has no numeric key '" + name + "'");
}

/// The range check of one key: throws InputError naming `section.key` when out of its range.
template <typename S>
void checkKey(const Section<S>& t, const Key<S>& k, const S& s) {
  bool ok = true;
  if (k.kind == KeyKind::kChoice) {
    ok = k.get_choice(s) >= 0;
  } else if (k.kind != KeyKind::kFlag) {
    const double v = k.kind == KeyKind::kNumber ? s.*k.number : static_cast<double>(s.*k.count);
    const Interval& r = k.range;
    const double lo = r.lo_key.empty() ? r.lo : numberOf(t, s, r.lo_key);
    const double hi = r.hi_key.empty() ? r.hi : numberOf(t, s, r.hi_key);
    ok = std::isfinite(v) && (r.lo_open ? v > lo : v >= lo) && (r.hi_open ? v < hi : v <= hi);
    if (r.zero_off && v == 0.0) ok = true;
  }
  requireField(ok, t.name, k.name.c_str(), expectedText(k));
}

/// Every key's range check, in the table's order: first the keys whose range is fixed, then those
/// whose range ends at another key (so that a key out of its own range is named, not the keys
/// bounded by it).
template <typename S>
void checkSection(const Section<S>& t, const S& s) {
  for (const bool bounded_by_key : {false, true}) {
    for (const Key<S>& k : t.keys) {
      if ((!k.range.lo_key.empty() || !k.range.hi_key.empty()) == bounded_by_key) checkKey(t, k, s);
    }
  }
}

/// The text a wrong type is refused with ("expected <this>, got ...").
inline std::string typeText(const std::string& unit) {
  if (unit == "m") return "metres";
  if (unit == "s") return "seconds";
  if (unit == "rad") return "radians";
  if (unit.empty()) return "a number";
  return unit;
}

/// Reads every key of the table present in `r` into `s` (which holds the defaults).
template <typename S>
void readKeys(FieldReader& r, const Section<S>& t, S& s) {
  for (const Key<S>& k : t.keys) {
    const std::string& key = k.name;
    switch (k.kind) {
      case KeyKind::kNumber:
        s.*k.number = r.number(key, s.*k.number, typeText(k.unit));
        break;
      case KeyKind::kCount:
        s.*k.count = r.integer(key, s.*k.count, "a count");
        break;
      case KeyKind::kFlag:
        s.*k.flag = r.boolean(key, s.*k.flag, "true or false");
        break;
      case KeyKind::kChoice: {
        const std::string expected = choiceText(k.choices);
        const int now = k.get_choice(s);
        const std::string v =
            r.string(key, now >= 0 ? k.choices[static_cast<std::size_t>(now)] : "", expected);
        int found = -1;
        for (std::size_t i = 0; i < k.choices.size(); ++i) {
          if (k.choices[i] == v) found = static_cast<int>(i);
        }
        if (found < 0) {
          std::string what = "expected ";
          what.append(expected).append(", got '").append(v).append("'");
          r.fail(key, what);
        }
        k.set_choice(s, found);
        break;
      }
    }
  }
}

}  // namespace deckland::detail
