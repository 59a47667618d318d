#pragma once
/// \file
/// \brief The pad in the world from a PadEstimate, the camera mounting and the vehicle's state.
///
/// Frames (docs/architecture.md): `wMp = wMb * bMc * cMp`, with wMb the vehicle's pose in the world
/// (VehicleState: base_link position and attitude q_wb), bMc the camera optical frame in base_link
/// (the fixed mounting, from calibration or the URDF) and cMp the estimate. The pad's yaw, the
/// deck's roll and pitch are the Z-Y-X (yaw, pitch, roll) angles of wRp: wRp = Rz(yaw) Ry(pitch)
/// Rx(roll); roll is about the pad's x axis (the bow), pitch about its y axis.

#include <Eigen/Geometry>

#include "deckland/types.h"

namespace deckland {

/// \brief Compose `estimate` (cMp) with the mounting `bMc` and the vehicle pose `vehicle`.
///
/// `valid` is found && reliable && every number finite. `position_std_m` is the square root of the
/// larger eigenvalue of the horizontal (world x, y) block of the estimate's translation covariance
/// rotated into the world (the vehicle's own attitude error is not included).
/// The observation's stamp is the estimate's (the image's capture time); `vehicle` should be the
/// state at that time.
PadObservation padInWorld(const PadEstimate& estimate, const Eigen::Isometry3d& bMc,
                          const VehicleState& vehicle);

/// True when M is a rigid transform: finite, its rotation orthonormal with determinant 1 (to 1e-6).
/// A camera mounting bMc must be one.
bool isRigidTransform(const Eigen::Isometry3d& M);

/// The ZYX angles of a rotation: returns (yaw, pitch, roll), rad, R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Vector3d yawPitchRoll(const Eigen::Matrix3d& R);

}  // namespace deckland
