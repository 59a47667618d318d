// pad_summary: load a pad and a camera with libdeckland, and tell from which heights each tag is
// seen whole and wide enough to be detected.
//
//   pad_summary PAD.yaml CAMERA.yaml
#include <deckland/perception/camera_model.h>
#include <deckland/input_error.h>
#include <deckland/perception/pad_layout.h>
#include <deckland/perception/tag_family.h>

#include <algorithm>
#include <cstdio>
#include <iostream>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: pad_summary PAD.yaml CAMERA.yaml\n";
    return 2;
  }
  try {
    const deckland::PadLayout pad = deckland::loadPadLayout(argv[1]);
    const deckland::CameraModel cam = deckland::loadCameraModel(argv[2]);
    const double printed = deckland::tagFamilyInfo(pad.family)->printedOverBlack();
    const double min_px = 25.0;  // a tag36h11 needs about this many pixels across at decimation 2
    std::printf("pad: %zu tags, family %s\n", pad.tags.size(), pad.family.c_str());
    for (const auto& tag : pad.tags) {
      // Straight down at height h: the tag is size * f / h pixels wide; it fits the shorter
      // side of the image while printed * size * f / h < height_px.
      const double f = std::min(cam.fx, cam.fy);
      const double highest = tag.size_m * f / min_px;
      const double lowest = printed * tag.size_m * f / std::min(cam.width_px, cam.height_px);
      std::printf("tag %d: %.2f m, seen whole and >= %.0f px from %.2f m to %.2f m\n", tag.id,
                  tag.size_m, min_px, lowest, highest);
    }
  } catch (const deckland::InputError& e) {
    std::cerr << "pad_summary: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
