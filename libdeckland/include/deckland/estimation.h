#pragma once
/// \file
/// \brief Everything estimation: the range filter (eq. (2)), latency compensation and state
/// smoothing, the deck-motion predictor, the deck estimator, the pad's motion and position in the
/// world, and the touchdown evidence. See docs/guidance.md.

#include "deckland/estimation/deck_estimator.h"
#include "deckland/estimation/deck_predictor.h"
#include "deckland/estimation/latency.h"
#include "deckland/estimation/missing_velocity.h"
#include "deckland/estimation/pad_in_world.h"
#include "deckland/estimation/pad_motion.h"
#include "deckland/estimation/range_filter.h"
#include "deckland/estimation/range_stage.h"
#include "deckland/estimation/touchdown_detector.h"
#include "deckland/estimation/vehicle_track.h"
