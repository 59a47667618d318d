// Where the simulator finds deckland's config/ and its Python scripts: for an installed program,
// the share and script directories of the install it runs from (found from the executable's own
// path, so that the prefix may be moved); from the build tree, the source tree.
#include <algorithm>
#include <filesystem>
#include <string>
#include <system_error>

#include "deckland_sim/scenario.h"

#ifndef DECKLAND_CONFIG_DIR
#define DECKLAND_CONFIG_DIR "config"
#endif
#ifndef DECKLAND_SIM_SCRIPTS_DIR
#define DECKLAND_SIM_SCRIPTS_DIR "simulation/scripts"
#endif
#ifndef DECKLAND_BUILD_DIR
#define DECKLAND_BUILD_DIR ""
#endif
#ifndef DECKLAND_SHARE_DESTINATION
#define DECKLAND_SHARE_DESTINATION "share/deckland"
#endif
#ifndef DECKLAND_SCRIPTS_DESTINATION
#define DECKLAND_SCRIPTS_DESTINATION "share/deckland/scripts"
#endif

namespace deckland::sim {
namespace fs = std::filesystem;

namespace {

// The executable's path, canonical; empty when unknown.
fs::path executable() {
  std::error_code ec;
  const fs::path exe = fs::canonical("/proc/self/exe", ec);
  return ec ? fs::path() : exe;
}

// True when the program runs from outside its build tree (an install, wherever its prefix).
bool runningInstalled(const fs::path& exe) {
  std::error_code ec;
  const fs::path build = fs::weakly_canonical(DECKLAND_BUILD_DIR, ec);
  if (exe.empty() || ec || build.empty()) return false;
  const auto mismatch = std::mismatch(build.begin(), build.end(), exe.begin(), exe.end());
  return mismatch.first != build.end();  // the build dir is not a prefix of the executable
}

// `relative` under the install prefix the executable runs from (bin/ or the package's lib/
// directory, up to three levels below the prefix); else `source`.
std::string pick(const char* relative, const char* source) {
  const fs::path exe = executable();
  if (!runningInstalled(exe)) return source;
  std::error_code ec;
  fs::path prefix = exe.parent_path();
  for (int up = 0; up < 3 && !prefix.empty(); ++up, prefix = prefix.parent_path()) {
    const fs::path dir = prefix / relative;
    if (fs::is_directory(dir, ec)) return dir.string();
  }
  return source;
}

}  // namespace

std::string defaultConfigDir() {
  return pick(DECKLAND_SHARE_DESTINATION "/config", DECKLAND_CONFIG_DIR);
}

std::string scriptsDir() { return pick(DECKLAND_SCRIPTS_DESTINATION, DECKLAND_SIM_SCRIPTS_DIR); }

}  // namespace deckland::sim
