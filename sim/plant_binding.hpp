// Binding an arm of the plant to the MJCF: its joints, actuators, rotor hinges and spring tendons found and
// checked, and the model edits that make the MJCF the plant the options describe (rotor inertia, joint
// springs, no MJCF friction). Load time only. Private to sim/.
#pragma once

#include <mujoco/mujoco.h>

#include <optional>
#include <string>

#include "compliant/sim/mujoco_plant.hpp"

namespace compliant {

// The MuJoCo indices and effective joint parameters of arm `desc` in `m` (loaded from `path`, for the
// messages), with the arm's state vectors sized and at rest; edits `m` where the options override the MJCF.
// `flexible_so_far`: whether the arms bound before this one are flexible (none yet: empty), since all arms
// of a plant must be alike. Throws SimError naming what is missing or malformed.
PlantArm bindArm(mjModel* m, const PlantOptions& options, const ArmDescription& desc, const std::string& path,
                 std::optional<bool> flexible_so_far);

}  // namespace compliant
