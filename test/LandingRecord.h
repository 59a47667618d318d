#pragma once
// The landing state machine's record as the simulator's outcome.json lists it: transitions and
// events merged in the order they happened, an event as an entry from its state to itself.
#include <vector>

#include "deckland/guidance/state_machine.h"

namespace deckland_test {

inline std::vector<deckland::Transition> mergedRecord(const deckland::LandingStateMachine& sm) {
  std::vector<deckland::Transition> out;
  out.reserve(sm.record().size());
  for (const deckland::RecordEntry& e : sm.record()) {
    if (e.event) {
      const deckland::Event& ev = sm.events()[e.index];
      out.push_back({ev.stamp_s, ev.state, ev.state, ev.text});
    } else {
      out.push_back(sm.log()[e.index]);
    }
  }
  return out;
}

}  // namespace deckland_test
