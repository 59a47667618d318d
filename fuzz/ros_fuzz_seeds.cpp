// deckland_fuzz_ros_messages_seeds DIR: writes the seeds of the ros_messages target
// (rosMessageSeeds(): valid serialised messages and the malformed ones the nodes met) into DIR,
// one file each, as scripts/common.sh's deckland_fuzz does before fuzzing.
#include <cstdio>
#include <fstream>
#include <string>

#include "ros_fuzz_targets.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  for (const auto& [name, bytes] : deckland::fuzz::rosMessageSeeds()) {
    const std::string path = std::string(argv[1]) + "/seed_" + name;
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    if (!out) {
      std::fprintf(stderr, "cannot write %s\n", path.c_str());
      return 1;
    }
  }
  return 0;
}
