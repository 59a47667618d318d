// The keys of config/landing.yaml's height_check section (landing_tables.cpp's other sections).
#include "config/config_table.h"
#include "config/landing_tables.h"
#include "deckland/guidance/height_check.h"

namespace deckland::detail {

const Section<HeightCheckParams>& heightCheckTable() {
  using S = HeightCheckParams;
  static const Section<S> t{
      "height_check",
      "the range's relative height against the camera's and the odometry's height above the pad: "
      "a disagreement vetoes the entry into landing and the motor cut",
      {
          flag("enabled", &S::enabled, "the check on; false: the range alone (the paper)"),
          number("tolerance_m", &S::tolerance_m, "m", "(0, 2]",
                 "largest disagreement of range and reference, before the deck's motion since the "
                 "reference's capture is added"),
          number("range_offset_m", &S::range_offset_m, "m", "[-1, 1]",
                 "what the range reads minus the body origin's height above the pad (a "
                 "rangefinder below base_link: negative)"),
          number("camera_max_age_s", &S::camera_max_age_s, "s", "(0, 5]",
                 "a reliable camera estimate up to this old is a reference"),
          number("pad_max_age_s", &S::pad_max_age_s, "s", "(0, 10]",
                 "the pad's last observed height up to this old is the odometry's reference"),
          number("max_deck_speed_mps", &S::max_deck_speed_mps, "m/s", "[0, 10]",
                 "the deck's vertical speed at most: the allowance grows with the reference's age "
                 "by this"),
          number("heave_window_s", &S::heave_window_s, "s", "0 (off) or [2, 120]",
                 "the span of the pad heights seen over this bounds that allowance (the heave "
                 "seen)"),
          number("agreement_hold_s", &S::agreement_hold_s, "s", "[0, 10]",
                 "without a reference the last verdict stands this long; after it: veto"),
      }};
  return t;
}

void checkRanges(const HeightCheckParams& s) { checkSection(heightCheckTable(), s); }

}  // namespace deckland::detail
