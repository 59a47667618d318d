#pragma once
/// \file
/// \brief The whole library: perception, estimation, guidance and the on-board pipeline that
/// wires them (LandingPipeline). See docs/architecture.md.

#include "deckland/estimation.h"
#include "deckland/guidance.h"
#include "deckland/guidance_chain.h"
#include "deckland/landing_pipeline.h"
#include "deckland/perception.h"
