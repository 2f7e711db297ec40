// Load-time edits of the plant's mjModel (never the controller's model): point masses and the draws that
// make one robot (mujoco_plant.hpp, "model mismatch"). Private to sim/.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>

namespace compliant {

// Adds a point mass [kg] at `com` [m, body frame] to body b's inertial (mass, COM, principal inertia and its
// frame).
void addPointMass(mjModel* m, int b, double mass, const Eigen::Vector3d& com);

}  // namespace compliant
