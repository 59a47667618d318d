#pragma once
/// \file
/// \brief Strict reading of YAML mappings: every key typed, range-checked, and accounted for.
///
/// Internal helper shared by the core's loaders and the simulator's scenario loader; it includes
/// yaml-cpp, so keep it out of public headers. Every error is an InputError naming the file, the
/// line (1-based) and the dotted field path, with what was expected.

#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

#include "deckland/input_error.h"

namespace deckland::detail {

/// Load a YAML file; a missing file or a syntax error becomes an InputError with the line.
YAML::Node loadYamlFile(const std::string& path);

/// 1-based line of a node, or 0 when yaml-cpp has no mark for it.
int lineOf(const YAML::Node& node);

/// Reads one YAML mapping. Call finish() when done: any key that was not read is refused as
/// unknown, with the list of the keys this mapping accepts.
class FieldReader {
 public:
  /// \param node the mapping (a null node is read as an empty mapping, so that every key defaults)
  /// \param file the file it came from, for messages
  /// \param path dotted path of this mapping inside the file ("" for the root)
  FieldReader(YAML::Node node, std::string file, std::string path);

  bool has(const std::string& key) const;

  /// The raw node of a required key (marks the key as known and read).
  YAML::Node required(const std::string& key, const std::string& expected);
  /// The raw node of an optional key, or a null node; marks the key as known.
  YAML::Node optional(const std::string& key);

  double number(const std::string& key, const std::string& expected);
  double number(const std::string& key, double default_value, const std::string& expected);
  int integer(const std::string& key, const std::string& expected);
  int integer(const std::string& key, int default_value, const std::string& expected);
  std::string string(const std::string& key, const std::string& expected);
  std::string string(const std::string& key, const std::string& default_value,
                     const std::string& expected);
  bool boolean(const std::string& key, bool default_value, const std::string& expected);
  /// A list of exactly `count` finite numbers (count 0: any length).
  std::vector<double> numbers(const std::string& key, std::size_t count,
                              const std::string& expected);
  std::vector<double> numbers(const std::string& key, std::size_t count,
                              const std::vector<double>& default_value,
                              const std::string& expected);
  /// A nested mapping (optional: absent gives an empty mapping whose keys all default).
  FieldReader map(const std::string& key);

  /// Refuse every key that was present but not read.
  void finish() const;

  /// Throw an InputError located at `key` of this mapping (or at the mapping itself when absent).
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
  /// Throw an InputError located at an arbitrary node, naming `field`.
  [[noreturn]] void failAt(const YAML::Node& at, const std::string& field,
                           const std::string& message) const;

  /// `path.key`, for messages.
  std::string fieldPath(const std::string& key) const;
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  const YAML::Node& node() const { return node_; }

  /// Convert a scalar node to a finite double, or fail naming `field`.
  double toNumber(const YAML::Node& n, const std::string& field, const std::string& expected) const;
  int toInteger(const YAML::Node& n, const std::string& field, const std::string& expected) const;

 private:
  YAML::Node node_;
  std::string file_;
  std::string path_;
  mutable std::set<std::string> known_;
};

}  // namespace deckland::detail
