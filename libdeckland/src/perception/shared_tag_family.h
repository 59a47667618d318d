#pragma once
/// \file
/// \brief AprilTag detectors over one process-wide copy of each family.
///
/// AprilTag decodes through a table of every code within 2 bit errors, built when a family is
/// first given to a detector (tens of milliseconds and ~19 MB for tag36h11). The families here are
/// made once per process, their tables built once, and every detector of the process reads the same
/// table (read only while detecting, so detectors on other threads share it safely). They live
/// until the process ends; a process that forks workers after making them hands them on.

#include <apriltag/apriltag.h>

#include <string>

namespace deckland::detail {

/// A detector (AprilTag's defaults) for `family`, with its 2-bit decoding table. Throws
/// InputError (field "family") for a family that deckland does not know.
apriltag_detector_t* createTagDetector(const std::string& family);

/// A new family object of the AprilTag library by name, or nullptr for a name deckland does not
/// know (tag_family.cpp).
apriltag_family_t* newAprilTagFamily(const std::string& name);

/// Destroys a detector of createTagDetector(), keeping the shared family and its table.
void destroyTagDetector(apriltag_detector_t* detector);

}  // namespace deckland::detail
