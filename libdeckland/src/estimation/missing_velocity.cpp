#include "deckland/estimation/missing_velocity.h"

namespace deckland {

bool MissingVelocityCheck::update(const Eigen::Vector3d& position_w,
                                  const Eigen::Vector3d& velocity_w) {
  if (velocity_w.x() == 0.0 && velocity_w.y() == 0.0 && velocity_w.z() == 0.0) {
    if (!zero_run_) {
      zero_run_ = true;
      run_from_w_ = position_w.head<2>();
    } else if ((position_w.head<2>() - run_from_w_).norm() > kMove_m) {
      missing_ = true;
    }
  } else {
    zero_run_ = false;
    missing_ = false;
  }
  return missing_;
}

void MissingVelocityCheck::reset() {
  zero_run_ = false;
  missing_ = false;
}

}  // namespace deckland
