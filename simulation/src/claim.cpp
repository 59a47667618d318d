#include "deckland_sim/claim.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace deckland::sim {
namespace fs = std::filesystem;

namespace {

std::string claimPath(const std::string& dir) { return dir + "/claim"; }

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string claimText() {
  return hostName() + " " + std::to_string(getpid()) + " " + std::to_string(std::time(nullptr)) +
         "\n";
}

// Create the claim exclusively; false when one exists.
bool createClaim(const std::string& dir) {
  const std::string path = claimPath(dir);
  const int fd = ::open(path.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0644);
  if (fd < 0) {
    if (errno == EEXIST) return false;
    throw std::runtime_error("cannot create " + path);
  }
  const std::string text = claimText();
  const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  ::close(fd);
  if (!ok) throw std::runtime_error("cannot write " + path);
  return true;
}

// Stale: not refreshed for timeout_s, or made on this host by a process that is gone.
bool isStale(const std::string& text, double age_s, double timeout_s) {
  if (age_s > timeout_s) return true;
  std::istringstream in(text);
  std::string host;
  long long pid = 0;
  if (!(in >> host >> pid) || pid <= 0) return false;  // being written: live until the timeout
  if (host != hostName()) return false;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

// The claim's text and age; false when there is none.
bool readClaim(const std::string& dir, std::string& text, double& age_s) {
  struct stat st {};
  if (::stat(claimPath(dir).c_str(), &st) != 0) return false;
  text = readAll(claimPath(dir));
  age_s = std::difftime(std::time(nullptr), st.st_mtime);
  return true;
}

}  // namespace

std::string hostName() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

ClaimResult claimSeed(const std::string& dir, double timeout_s) {
  fs::create_directories(dir);
  if (createClaim(dir)) return ClaimResult::claimed;
  std::string text;
  double age = 0;
  if (!readClaim(dir, text, age))
    return createClaim(dir) ? ClaimResult::claimed : ClaimResult::taken;
  if (!isStale(text, age, timeout_s)) return ClaimResult::taken;
  // Take the stale claim over: move it aside (one taker succeeds), check that what was moved is
  // the claim judged stale (not a new one made meanwhile), then claim anew.
  const std::string aside =
      claimPath(dir) + ".stale." + hostName() + "." + std::to_string(getpid());
  if (::rename(claimPath(dir).c_str(), aside.c_str()) != 0) return ClaimResult::taken;
  if (readAll(aside) != text) {
    ::rename(aside.c_str(), claimPath(dir).c_str());
    return ClaimResult::taken;
  }
  ::unlink(aside.c_str());
  return createClaim(dir) ? ClaimResult::claimed : ClaimResult::taken;
}

bool claimIsLive(const std::string& dir, double timeout_s) {
  std::string text;
  double age = 0;
  return readClaim(dir, text, age) && !isStale(text, age, timeout_s);
}

void refreshClaim(const std::string& dir) {
  ::utimensat(AT_FDCWD, claimPath(dir).c_str(), nullptr, 0);
}

void releaseClaim(const std::string& dir) { ::unlink(claimPath(dir).c_str()); }

}  // namespace deckland::sim
