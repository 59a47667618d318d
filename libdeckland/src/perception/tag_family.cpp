#include "deckland/perception/tag_family.h"

#include "perception/shared_tag_family.h"

#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagCircle21h7.h>
#include <apriltag/tagCircle49h12.h>
#include <apriltag/tagCustom48h12.h>
#include <apriltag/tagStandard41h12.h>
#include <apriltag/tagStandard52h13.h>

#include <cstdlib>
#include <memory>
#include <stdexcept>

namespace deckland {
namespace {

struct FamilyFns {
  const char* name;
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};

// The families deckland detects, with the AprilTag library's constructors.
const FamilyFns kFamilies[] = {
    {"tag36h11", tag36h11_create, tag36h11_destroy},
    {"tag25h9", tag25h9_create, tag25h9_destroy},
    {"tag16h5", tag16h5_create, tag16h5_destroy},
    {"tagCircle21h7", tagCircle21h7_create, tagCircle21h7_destroy},
    {"tagCircle49h12", tagCircle49h12_create, tagCircle49h12_destroy},
    {"tagCustom48h12", tagCustom48h12_create, tagCustom48h12_destroy},
    {"tagStandard41h12", tagStandard41h12_create, tagStandard41h12_destroy},
    {"tagStandard52h13", tagStandard52h13_create, tagStandard52h13_destroy},
};

const FamilyFns* findFamily(const std::string& name) {
  for (const auto& f : kFamilies) {
    if (name == f.name) return &f;
  }
  return nullptr;
}

using FamilyPtr = std::unique_ptr<apriltag_family_t, void (*)(apriltag_family_t*)>;

FamilyPtr makeFamily(const FamilyFns& f) { return FamilyPtr(f.create(), f.destroy); }

}  // namespace

apriltag_family_t* detail::newAprilTagFamily(const std::string& name) {
  const FamilyFns* fns = findFamily(name);
  return fns ? fns->create() : nullptr;
}

std::vector<std::string> knownTagFamilies() {
  std::vector<std::string> out;
  for (const auto& f : kFamilies) out.emplace_back(f.name);
  return out;
}

std::optional<TagFamilyInfo> tagFamilyInfo(const std::string& family) {
  const FamilyFns* fns = findFamily(family);
  if (!fns) return std::nullopt;
  FamilyPtr fam = makeFamily(*fns);
  TagFamilyInfo info;
  info.name = family;
  info.width_at_border = fam->width_at_border;
  info.total_width = fam->total_width;
  info.reversed_border = fam->reversed_border;
  info.code_count = static_cast<int>(fam->ncodes);
  return info;
}

std::vector<std::uint8_t> tagBitmap(const std::string& family, int id, int* total_width) {
  const FamilyFns* fns = findFamily(family);
  if (!fns) throw std::invalid_argument("unknown AprilTag family '" + family + "'");
  FamilyPtr fam = makeFamily(*fns);
  if (id < 0 || id >= static_cast<int>(fam->ncodes)) {
    throw std::invalid_argument("tag id " + std::to_string(id) + " is not in " + family + " (0.." +
                                std::to_string(fam->ncodes - 1) + ")");
  }
  image_u8_t* im = apriltag_to_image(fam.get(), id);
  const int w = im->width;
  std::vector<std::uint8_t> out(static_cast<std::size_t>(w) * im->height);
  for (int r = 0; r < im->height; ++r) {
    for (int c = 0; c < w; ++c)
      out[static_cast<std::size_t>(r) * w + c] = im->buf[r * im->stride + c];
  }
  // Debian's libapriltag does not export image_u8_destroy(); the image is two calloc'ed blocks.
  std::free(im->buf);
  std::free(im);
  if (total_width) *total_width = w;
  return out;
}

}  // namespace deckland
