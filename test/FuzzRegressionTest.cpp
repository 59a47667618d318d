// Every input the fuzz targets of fuzz/ were seeded with or crashed on, through the normal build
// (and, under scripts/test --sanitize, through ASan and UBSan): fuzz/regressions/<target>/ holds
// the crashing inputs of the bugs fixed, fuzz/corpus/<target>/ the committed corpus, config/ the
// seeds. A target aborts (and this test dies) when deckland misbehaves on an input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "fuzz_targets.h"

namespace fs = std::filesystem;

namespace {

const std::string kSource = DECKLAND_SOURCE_DIR;

// The config/ files that seed each target (as scripts/common.sh's DECKLAND_FUZZ_SEEDS).
const std::map<std::string, std::vector<std::string>>& seeds() {
  static const std::map<std::string, std::vector<std::string>> s = {
      {"pad_layout", {"config/pad.yaml", "config/pad_real.yaml"}},
      {"camera_model", {"config/camera.yaml"}},
      {"scenario",
       {"config/scenarios/calm.yaml", "config/scenarios/faults.yaml",
        "config/scenarios/moving.yaml", "config/scenarios/paper.yaml",
        "config/scenarios/rough.yaml"}},
      {"mission", {"config/land.mission", "test/ros/land_here.mission"}},
      {"landing_config", {"config/landing.yaml"}},
      {"perception_config", {"config/perception.yaml"}},
      {"pad_estimator", {}},
  };
  return s;
}

std::vector<std::string> inputsOf(const std::string& target) {
  std::vector<std::string> files;
  for (const std::string& f : seeds().at(target)) files.push_back(kSource + "/" + f);
  for (const char* dir : {"fuzz/regressions", "fuzz/corpus"}) {
    const fs::path d = fs::path(kSource) / dir / target;
    if (!fs::is_directory(d)) continue;
    for (const auto& e : fs::directory_iterator(d)) {
      if (e.is_regular_file()) files.push_back(e.path().string());
    }
  }
  return files;
}

class FuzzRegression : public ::testing::TestWithParam<deckland::fuzz::Target> {};

}  // namespace

TEST_P(FuzzRegression, EverySavedInputIsHandled) {
  const deckland::fuzz::Target& target = GetParam();
  const auto files = inputsOf(target.name);
  ASSERT_FALSE(files.empty()) << "no input for " << target.name;
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    std::ifstream in(f, std::ios::binary);
    ASSERT_TRUE(in) << "cannot read " << f;
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    target.run(reinterpret_cast<const std::uint8_t*>(bytes.data()),
               bytes.size());  // aborts on a bug
  }
}

// The seed lists name files that exist (a renamed config file would silently drop its seeds).
TEST(FuzzRegression, SeedFilesExist) {
  for (const auto& [target, files] : seeds()) {
    for (const std::string& f : files)
      EXPECT_TRUE(fs::exists(kSource + "/" + f)) << target << ": " << f;
  }
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzRegression, ::testing::ValuesIn(deckland::fuzz::targets()),
                         [](const ::testing::TestParamInfo<deckland::fuzz::Target>& info) {
                           return std::string(info.param.name);
                         });
