#include "deckland/types.h"

namespace deckland {

std::string toString(PadMethod method) {
  switch (method) {
    case PadMethod::kAreaWeighted:
      return "area_weighted";
    case PadMethod::kJoint:
      return "joint";
  }
  return "unknown";
}

}  // namespace deckland
