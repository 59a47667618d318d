#pragma once
/// \file
/// \brief The range checks and the reading of config/landing.yaml's sections, driven by the tables
/// of landing_tables.cpp (internal to libdeckland: not installed).

namespace deckland {
struct RangeFilterConfig;
struct HorizontalPiParams;
struct GustFeedForwardParams;
struct PbvsParams;
struct VerticalParams;
struct InspectionParams;
struct StateMachineParams;
struct MissionParams;
struct DeckPredictorConfig;
struct CalmWindowParams;
struct TouchdownDetectorConfig;
struct LatencyConfig;
struct StateSmootherConfig;
struct PadMotionConfig;
struct HeightCheckParams;
struct LandingConfig;
}  // namespace deckland

namespace deckland::detail {

class FieldReader;

/// Each key's range check from its section's table (throws InputError naming section.key).
void checkRanges(const RangeFilterConfig& s);
void checkRanges(const HorizontalPiParams& s);
void checkRanges(const GustFeedForwardParams& s);
void checkRanges(const PbvsParams& s);
void checkRanges(const VerticalParams& s);
void checkRanges(const InspectionParams& s);
void checkRanges(const StateMachineParams& s);
void checkRanges(const MissionParams& s);
void checkRanges(const DeckPredictorConfig& s);
void checkRanges(const CalmWindowParams& s);
void checkRanges(const TouchdownDetectorConfig& s);
void checkRanges(const LatencyConfig& s);
void checkRanges(const StateSmootherConfig& s);
void checkRanges(const PadMotionConfig& s);
void checkRanges(const HeightCheckParams& s);

/// Every section of the root mapping `top` into c, each validated at its file and line.
void readLandingSections(FieldReader& top, LandingConfig& c);

}  // namespace deckland::detail
