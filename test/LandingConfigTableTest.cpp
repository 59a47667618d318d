// The tables that declare each key of config/landing.yaml once (landing_tables.cpp): the shipped
// file and the committed reference agree with them, and each key's range check refuses a value
// just outside its range and accepts its bounds.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "deckland/config/landing_config_reference.h"
#include "deckland/input_error.h"

namespace {

using deckland::LandingConfig;
using deckland::LandingConfigKey;
using deckland::LandingConfigSection;
using deckland::landingConfigTable;

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const LandingConfigKey* findKey(const std::string& section, const std::string& key) {
  for (const LandingConfigSection& s : landingConfigTable()) {
    if (s.name != section) continue;
    for (const LandingConfigKey& k : s.keys) {
      if (k.key == key) return &k;
    }
  }
  return nullptr;
}

TEST(LandingConfigTable, ShippedYamlHasTheTablesSectionsKeysAndDefaultsInOrder) {
  const YAML::Node root = YAML::LoadFile(std::string(DECKLAND_SOURCE_DIR) + "/config/landing.yaml");
  ASSERT_TRUE(root.IsMap());
  const std::vector<LandingConfigSection>& table = landingConfigTable();
  std::vector<std::string> file_sections;
  for (const auto& kv : root) file_sections.push_back(kv.first.as<std::string>());
  std::vector<std::string> table_sections;
  for (const LandingConfigSection& s : table) table_sections.push_back(s.name);
  ASSERT_EQ(file_sections, table_sections);
  const LandingConfig d;
  for (const LandingConfigSection& s : table) {
    SCOPED_TRACE(s.name);
    const YAML::Node sec = root[s.name];
    ASSERT_TRUE(sec.IsMap());
    std::vector<std::string> file_keys, table_keys;
    for (const auto& kv : sec) file_keys.push_back(kv.first.as<std::string>());
    for (const LandingConfigKey& k : s.keys) table_keys.push_back(k.key);
    ASSERT_EQ(file_keys, table_keys);
    for (const LandingConfigKey& k : s.keys) {
      SCOPED_TRACE(k.key);
      const YAML::Node v = sec[k.key];
      if (k.kind == "number") {
        EXPECT_EQ(v.as<double>(), k.get(d));
      } else if (k.kind == "integer") {
        EXPECT_EQ(v.as<int>(), static_cast<int>(k.get(d)));
      } else if (k.kind == "boolean") {
        EXPECT_EQ(v.as<bool>(), k.default_value == "true");
      } else {
        EXPECT_EQ(v.as<std::string>(), k.default_value);
      }
    }
  }
}

TEST(LandingConfigTable, CommittedReferenceIsTheGeneratedOne) {
  const std::string path = std::string(DECKLAND_SOURCE_DIR) + "/docs/landing_config.md";
  EXPECT_EQ(readFile(path), deckland::landingConfigReference())
      << "regenerate it: build/bin/deckland_config_reference > docs/landing_config.md";
}

TEST(LandingConfigTable, ReferenceHasATableRowPerKey) {
  const std::string ref = deckland::landingConfigReference();
  for (const LandingConfigSection& s : landingConfigTable()) {
    EXPECT_NE(ref.find("\n## " + s.name + "\n"), std::string::npos) << s.name;
    for (const LandingConfigKey& k : s.keys) {
      EXPECT_NE(ref.find("| " + k.key + " | " + k.default_value + " |"), std::string::npos)
          << s.name << "." << k.key;
      EXPECT_FALSE(k.meaning.empty()) << s.name << "." << k.key;
      EXPECT_EQ(k.meaning.find('\n'), std::string::npos) << s.name << "." << k.key;
    }
  }
}

TEST(LandingConfigTable, TheDefaultsPassEveryCheck) {
  const LandingConfig d;
  for (const LandingConfigSection& s : landingConfigTable()) {
    for (const LandingConfigKey& k : s.keys) {
      EXPECT_NO_THROW(k.check(d)) << s.name << "." << k.key;
    }
  }
  EXPECT_NO_THROW(d.validate());
}

// --- each range check, one parameter per numeric key -------------------------------------------

std::vector<std::string> numericKeys() {
  std::vector<std::string> out;
  for (const LandingConfigSection& s : landingConfigTable()) {
    for (const LandingConfigKey& k : s.keys) {
      if (k.get) out.push_back(s.name + "." + k.key);
    }
  }
  return out;
}

class RangeCheck : public ::testing::TestWithParam<std::string> {};

// The field named when `value` is refused; "" when accepted.
std::string refusal(const std::string& section, const LandingConfigKey& k, double value) {
  LandingConfig c;
  k.set(c, value);
  try {
    k.check(c);
  } catch (const deckland::InputError& e) {
    EXPECT_EQ(e.field(), section + "." + k.key);
    EXPECT_EQ(e.message().rfind("expected ", 0), 0u) << e.message();
    return e.field();
  }
  return "";
}

TEST_P(RangeCheck, RefusesJustOutsideAndAcceptsTheBounds) {
  const std::string name = GetParam();
  const std::string section = name.substr(0, name.find('.'));
  const LandingConfigKey* k = findKey(section, name.substr(name.find('.') + 1));
  ASSERT_NE(k, nullptr);
  const LandingConfig d;
  const double lo = k->lo_key.empty() ? k->lo : findKey(section, k->lo_key)->get(d);
  const double hi = k->hi_key.empty() ? k->hi : findKey(section, k->hi_key)->get(d);
  ASSERT_LT(lo, hi) << name;
  const bool integer = k->kind == "integer";
  auto step = [&](double b) { return integer ? 1.0 : 1e-9 * std::max(1.0, std::abs(b)); };
  const std::string field = name;
  // The low end: closed, accepted and refused just below; open, refused and accepted just above.
  if (k->lo_open) {
    if (!(k->zero_off && lo == 0.0)) EXPECT_EQ(refusal(section, *k, lo), field) << "at " << lo;
    EXPECT_EQ(refusal(section, *k, lo + step(lo)), "") << "just above " << lo;
  } else {
    EXPECT_EQ(refusal(section, *k, lo), "") << "at " << lo;
    if (!(k->zero_off && lo - step(lo) == 0.0)) {
      EXPECT_EQ(refusal(section, *k, lo - step(lo)), field) << "just below " << lo;
    }
  }
  if (k->hi_open) {
    EXPECT_EQ(refusal(section, *k, hi), field) << "at " << hi;
    EXPECT_EQ(refusal(section, *k, hi - step(hi)), "") << "just below " << hi;
  } else {
    EXPECT_EQ(refusal(section, *k, hi), "") << "at " << hi;
    EXPECT_EQ(refusal(section, *k, hi + step(hi)), field) << "just above " << hi;
  }
  if (k->zero_off) {
    EXPECT_EQ(refusal(section, *k, 0.0), "") << "0 (off)";
    EXPECT_EQ(refusal(section, *k, -step(0.0)), field) << "below 0";
  }
  if (!integer) {
    EXPECT_EQ(refusal(section, *k, std::numeric_limits<double>::quiet_NaN()), field) << "NaN";
    EXPECT_EQ(refusal(section, *k, std::numeric_limits<double>::infinity()), field) << "inf";
  }
}

std::string paramName(const ::testing::TestParamInfo<std::string>& info) {
  std::string s = info.param;
  for (char& c : s) {
    if (c == '.') c = '_';
  }
  return s;
}

INSTANTIATE_TEST_SUITE_P(EveryNumericKey, RangeCheck, ::testing::ValuesIn(numericKeys()),
                         paramName);

}  // namespace
