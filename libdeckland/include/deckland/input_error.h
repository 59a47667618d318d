#pragma once
/// \file
/// \brief The one exception type for malformed input files and values.

#include <stdexcept>
#include <string>

namespace deckland {

/// \brief A malformed input (pad, camera, mission, scenario, parameter): names where and what.
///
/// `what()` reads `file:line: field: message` (line omitted when unknown, file omitted for values
/// that come from no file, e.g. ROS parameters). Nothing in deckland flies on a half-read file:
/// every loader either returns a complete, validated object or throws this.
class InputError : public std::runtime_error {
 public:
  /// \param file  path of the file, or "" when the value came from no file
  /// \param line  1-based line, or 0 when unknown
  /// \param field dotted path of the offending field (e.g. `tags[2].size`), or ""
  /// \param message what was expected and what was found
  InputError(std::string file, int line, std::string field, std::string message);

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
  std::string message_;
};

}  // namespace deckland
