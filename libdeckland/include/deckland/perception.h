#pragma once
/// \file
/// \brief Everything perception: the pad's layout, the camera model, tag detection and the pad's
/// pose in the camera (eq. (1)). See docs/perception.md.

#include "deckland/perception/camera_model.h"
#include "deckland/perception/pad_estimator.h"
#include "deckland/perception/pad_layout.h"
#include "deckland/perception/synthetic_view.h"
#include "deckland/perception/tag_detector.h"
#include "deckland/perception/tag_family.h"
