#pragma once
/// \file
/// \brief The keys of config/landing.yaml as their tables declare them (one table per section,
/// libdeckland/src/config/landing_tables.cpp), and the two texts written from them: the reference
/// documentation (docs/landing_config.md) and the shipped config/landing.yaml.
///
/// \code
///   std::cout << deckland::landingConfigReference();   // deckland_config_reference
/// \endcode

#include <functional>
#include <string>
#include <vector>

#include "deckland/guidance/params.h"

namespace deckland {

/// One key of one section.
struct LandingConfigKey {
  std::string key;
  std::string kind;           ///< "number", "integer", "boolean" or "choice"
  std::string default_value;  ///< the default-constructed struct's value, as written in YAML
  std::string unit;           ///< "" when dimensionless
  std::string range;          ///< "(0, 1]", "0 (off) or [0.2, 5]", "pi or pbvs", "true or false"
  std::string meaning;        ///< one line
  /// number and integer: the range's ends; an end naming another key (lo_key, hi_key) is that
  /// key's value.
  double lo = 0.0, hi = 0.0;
  std::string lo_key, hi_key;
  bool lo_open = false, hi_open = false, zero_off = false;
  /// number and integer: read and write the value in a LandingConfig.
  std::function<double(const LandingConfig&)> get;
  std::function<void(LandingConfig&, double)> set;
  /// This key's own range check (throws InputError naming section.key); cross-field checks are
  /// the sections' validate().
  std::function<void(const LandingConfig&)> check;
};

/// One section (`name:` in the YAML), its keys in file order.
struct LandingConfigSection {
  std::string name;
  std::string meaning;
  std::vector<LandingConfigKey> keys;
};

/// Every section, in file order.
const std::vector<LandingConfigSection>& landingConfigTable();

/// Markdown: for every section `## <section>` and a table | key | default | unit | range | meaning
/// |.
std::string landingConfigReference();

/// config/landing.yaml: every key at its default, one comment each (meaning; unit; range).
std::string landingConfigYaml();

}  // namespace deckland
