#include "perception/shared_tag_family.h"

#include <map>
#include <mutex>

#include "deckland/input_error.h"
#include "deckland/perception/tag_detector.h"
#include "deckland/perception/tag_family.h"

namespace deckland {
namespace detail {
namespace {

std::mutex& familiesMutex() {
  static std::mutex m;
  return m;
}

// Made on first use, never destroyed: detectors of any thread may still hold them at exit.
std::map<std::string, apriltag_family_t*>& families() {
  static auto* m = new std::map<std::string, apriltag_family_t*>();
  return *m;
}

// The caller holds familiesMutex().
apriltag_family_t* sharedFamily(const std::string& name) {
  auto it = families().find(name);
  if (it != families().end()) return it->second;
  apriltag_family_t* fam = newAprilTagFamily(name);
  if (!fam) throw InputError("", 0, "family", "AprilTag family '" + name + "' is not known");
  // The decoding table is built when a family without one is first added to a detector.
  apriltag_detector_t* td = apriltag_detector_create();
  apriltag_detector_add_family_bits(td, fam, 2);
  destroyTagDetector(td);
  families().emplace(name, fam);
  return fam;
}

}  // namespace

apriltag_detector_t* createTagDetector(const std::string& family) {
  std::lock_guard<std::mutex> lock(familiesMutex());
  apriltag_family_t* fam = sharedFamily(family);
  apriltag_detector_t* td = apriltag_detector_create();
  apriltag_detector_add_family_bits(td, fam, 2);  // the table exists: only registers the family
  return td;
}

void destroyTagDetector(apriltag_detector_t* detector) {
  if (!detector) return;
  // apriltag_detector_destroy() frees the tables of the families still registered: unregister.
  zarray_clear(detector->tag_families);
  apriltag_detector_destroy(detector);
}

}  // namespace detail

void TagDetector::prepareFamily(const std::string& family) {
  std::lock_guard<std::mutex> lock(detail::familiesMutex());
  detail::sharedFamily(family);
}

}  // namespace deckland
