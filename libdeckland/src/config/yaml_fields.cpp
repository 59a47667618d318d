#include "deckland/config/yaml_fields.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace deckland::detail {

YAML::Node loadYamlFile(const std::string& path) {
  // A directory opens as a stream on Linux and fails only when read (std::ios_base::failure).
  // The error_code overload: a path the OS refuses (a 300-byte name) is "cannot open", not a
  // filesystem_error.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path, 0, "", "is a directory, not a file");
  }
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open the file");
  try {
    return YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "not valid YAML: " + e.msg);
  } catch (const std::exception& e) {
    throw InputError(path, 0, "", std::string("cannot read the file: ") + e.what());
  }
}

int lineOf(const YAML::Node& node) {
  if (!node.IsDefined()) return 0;
  const YAML::Mark m = node.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

FieldReader::FieldReader(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    throw InputError(file_, lineOf(node_), path_, "expected a mapping of key: value");
  }
  // yaml-cpp keeps every entry of a mapping and node[key] finds the first: a repeated key would
  // silently lose its second value, and a non-scalar key could never be read.
  if (!node_.IsMap()) return;
  std::map<std::string, int> first_line;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) {
      throw InputError(file_, lineOf(kv.first), path_, "expected a plain key (a name) before ':'");
    }
    const std::string key = kv.first.Scalar();
    const auto [it, inserted] = first_line.emplace(key, lineOf(kv.first));
    if (!inserted) {
      throw InputError(file_, lineOf(kv.first), fieldPath(key),
                       "duplicate key (first given on line " + std::to_string(it->second) +
                           "); give each key once");
    }
  }
}

std::string FieldReader::fieldPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool FieldReader::has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined();
}

void FieldReader::fail(const std::string& key, const std::string& message) const {
  const int line = has(key) ? lineOf(node_[key]) : lineOf(node_);
  throw InputError(file_, line, key.empty() ? path_ : fieldPath(key), message);
}

void FieldReader::failAt(const YAML::Node& at, const std::string& field,
                         const std::string& message) const {
  throw InputError(file_, lineOf(at) ? lineOf(at) : lineOf(node_), field, message);
}

YAML::Node FieldReader::required(const std::string& key, const std::string& expected) {
  known_.insert(key);
  if (!has(key) || node_[key].IsNull()) fail(key, "missing; expected " + expected);
  return node_[key];
}

YAML::Node FieldReader::optional(const std::string& key) {
  known_.insert(key);
  if (!has(key)) return YAML::Node();
  return node_[key];
}

double FieldReader::toNumber(const YAML::Node& n, const std::string& field,
                             const std::string& expected) const {
  if (!n.IsScalar()) failAt(n, field, "expected " + expected);
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    failAt(n, field, "expected " + expected + ", got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) failAt(n, field, "expected a finite number (" + expected + ")");
  return v;
}

int FieldReader::toInteger(const YAML::Node& n, const std::string& field,
                           const std::string& expected) const {
  if (!n.IsScalar()) failAt(n, field, "expected " + expected);
  long long v = 0;
  try {
    v = n.as<long long>();
  } catch (const YAML::Exception&) {
    failAt(n, field, "expected " + expected + " (an integer), got '" + n.Scalar() + "'");
  }
  if (v < -2147483647LL || v > 2147483647LL) failAt(n, field, "integer out of range");
  return static_cast<int>(v);
}

double FieldReader::number(const std::string& key, const std::string& expected) {
  return toNumber(required(key, expected), fieldPath(key), expected);
}

double FieldReader::number(const std::string& key, double default_value,
                           const std::string& expected) {
  YAML::Node n = optional(key);
  if (!n.IsDefined() || n.IsNull()) return default_value;
  return toNumber(n, fieldPath(key), expected);
}

int FieldReader::integer(const std::string& key, const std::string& expected) {
  return toInteger(required(key, expected), fieldPath(key), expected);
}

int FieldReader::integer(const std::string& key, int default_value, const std::string& expected) {
  YAML::Node n = optional(key);
  if (!n.IsDefined() || n.IsNull()) return default_value;
  return toInteger(n, fieldPath(key), expected);
}

std::string FieldReader::string(const std::string& key, const std::string& expected) {
  YAML::Node n = required(key, expected);
  if (!n.IsScalar()) failAt(n, fieldPath(key), "expected " + expected);
  return n.Scalar();
}

std::string FieldReader::string(const std::string& key, const std::string& default_value,
                                const std::string& expected) {
  YAML::Node n = optional(key);
  if (!n.IsDefined() || n.IsNull()) return default_value;
  if (!n.IsScalar()) failAt(n, fieldPath(key), "expected " + expected);
  return n.Scalar();
}

bool FieldReader::boolean(const std::string& key, bool default_value, const std::string& expected) {
  YAML::Node n = optional(key);
  if (!n.IsDefined() || n.IsNull()) return default_value;
  if (!n.IsScalar()) failAt(n, fieldPath(key), "expected " + expected);
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    failAt(n, fieldPath(key),
           "expected true or false (" + expected + "), got '" + n.Scalar() + "'");
  }
}

namespace {
std::vector<double> readList(const FieldReader& r, const YAML::Node& n, const std::string& field,
                             std::size_t count, const std::string& expected) {
  if (!n.IsSequence()) r.failAt(n, field, "expected a list: " + expected);
  if (count != 0 && n.size() != count) {
    r.failAt(n, field,
             "expected " + std::to_string(count) + " numbers (" + expected + "), got " +
                 std::to_string(n.size()));
  }
  std::vector<double> out;
  out.reserve(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    out.push_back(r.toNumber(n[i], field + "[" + std::to_string(i) + "]", expected));
  }
  return out;
}
}  // namespace

std::vector<double> FieldReader::numbers(const std::string& key, std::size_t count,
                                         const std::string& expected) {
  return readList(*this, required(key, expected), fieldPath(key), count, expected);
}

std::vector<double> FieldReader::numbers(const std::string& key, std::size_t count,
                                         const std::vector<double>& default_value,
                                         const std::string& expected) {
  YAML::Node n = optional(key);
  if (!n.IsDefined() || n.IsNull()) return default_value;
  return readList(*this, n, fieldPath(key), count, expected);
}

FieldReader FieldReader::map(const std::string& key) {
  return FieldReader(optional(key), file_, fieldPath(key));
}

void FieldReader::finish() const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (known_.count(key)) continue;
    std::ostringstream accepted;
    bool first = true;
    for (const auto& k : known_) {
      accepted << (first ? "" : ", ") << k;
      first = false;
    }
    throw InputError(file_, lineOf(kv.first), fieldPath(key),
                     "unknown key; expected one of: " + accepted.str());
  }
}

}  // namespace deckland::detail
