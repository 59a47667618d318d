#include "deckland_sim/campaign_files.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>

#include "deckland_sim/campaign.h"
#include "deckland_sim/claim.h"
#include "deckland_sim/run.h"

namespace deckland::sim {
namespace fs = std::filesystem;

SeedStates seedStates(const std::string& out_dir, std::uint64_t first, std::uint64_t last,
                      double claim_timeout_s) {
  SeedStates st;
  for (std::uint64_t s = first; s <= last; ++s) {
    const std::string dir = seedDir(out_dir, s);
    std::ifstream in(dir + "/outcome.json");
    if (in) {
      ++st.done;
      try {
        const nlohmann::json o = nlohmann::json::parse(in);
        st.landed += o.value("landed", false) ? 1 : 0;
        st.unsafe += o.value("unsafe", false) ? 1 : 0;
      } catch (const nlohmann::json::exception&) {
      }
    } else if (claimIsLive(dir, claim_timeout_s)) {
      ++st.running;
    } else if (fs::exists(dir + "/error.txt")) {
      ++st.failed;
    } else {
      ++st.missing;
    }
    if (s == std::numeric_limits<std::uint64_t>::max()) break;
  }
  return st;
}

bool campaignRange(const std::string& out_dir, std::uint64_t& first, std::uint64_t& last) {
  std::ifstream in(out_dir + "/summary.json");
  if (in) {
    try {
      const nlohmann::json s = nlohmann::json::parse(in);
      first = s.at("seeds").at("first").get<std::uint64_t>();
      last = s.at("seeds").at("last").get<std::uint64_t>();
      return first <= last;
    } catch (const nlohmann::json::exception&) {
    }
  }
  const std::regex name_re(R"(^seed_(\d{6,20})$)");
  bool any = false;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out_dir, ec)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (!e.is_directory() || !std::regex_match(name, m, name_re)) continue;
    const std::uint64_t s = std::stoull(m[1]);
    first = any ? std::min(first, s) : s;
    last = any ? std::max(last, s) : s;
    any = true;
  }
  return any;
}

int collectOutcomes(const std::string& out_dir, std::uint64_t first, std::uint64_t last) {
  std::ostringstream lines;
  int n = 0;
  for (std::uint64_t s = first; s <= last; ++s) {
    std::ifstream in(seedDir(out_dir, s) + "/outcome.json");
    if (in) {
      lines << nlohmann::json::parse(in).dump() << "\n";
      ++n;
    }
    if (s == std::numeric_limits<std::uint64_t>::max()) break;
  }
  writeFileAtomic(out_dir + "/outcomes.jsonl", lines.str());
  return n;
}

}  // namespace deckland::sim
