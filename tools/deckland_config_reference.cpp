// deckland_config_reference: writes the reference of config/landing.yaml's keys (markdown, for
// docs/landing_config.md) or, with --yaml, config/landing.yaml itself, from the tables that declare
// each key once (libdeckland/src/config/landing_tables.cpp).
//
//   build/bin/deckland_config_reference > docs/landing_config.md
//   build/bin/deckland_config_reference --yaml > config/landing.yaml

#include <CLI/CLI.hpp>

#include <iostream>

#include "deckland/config/landing_config_reference.h"

int main(int argc, char** argv) {
  CLI::App app{"The keys of config/landing.yaml: markdown reference (default) or the YAML file"};
  bool yaml = false;
  app.add_flag("--yaml", yaml, "write config/landing.yaml (every key at its default) instead");
  CLI11_PARSE(app, argc, argv);
  std::cout << (yaml ? deckland::landingConfigYaml() : deckland::landingConfigReference());
  return 0;
}
