#pragma once
/// \file
/// \brief Everything guidance: parameters, laws, the landing state machine and its calm-window
/// planner, missions.
/// See docs/guidance.md.

#include "deckland/guidance/calm_window_planner.h"
#include "deckland/guidance/laws.h"
#include "deckland/guidance/mission.h"
#include "deckland/guidance/params.h"
#include "deckland/guidance/state_machine.h"
#include "deckland/estimation/range_filter.h"
