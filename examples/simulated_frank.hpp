// Shared by examples 02–04: Frank's two Gen3 arms in MuJoCo, driven by the runtime's own loop. This is the
// assembly a robot program has — a HardwareInterface, one controller and one ArmRuntime per arm, a
// ControlLoop — with the MuJoCo plant standing where your robot's driver would be.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <compliant/runtime/control_loop.hpp>
#include <compliant/setup/controller_setup.hpp>
#include <compliant/sim/mujoco_plant.hpp>

namespace example {

struct SimulatedFrank {
  compliant::ControllerSetup setup;                                          // both arms' models, options, profiles
  compliant::PlantOptions plant_options;                                     // the ideal (rigid) MuJoCo plant
  std::unique_ptr<compliant::MujocoPlant> plant;                             // the HardwareInterface
  std::vector<std::unique_ptr<compliant::CompliantController>> controllers;  // one compliant law per arm
  std::vector<std::unique_ptr<compliant::ArmRuntime>> arms;                  // follower + controller + command channels
  std::unique_ptr<compliant::ControlLoop> loop;  // read → step every arm → write → advance

  // data_dir: the source tree or an installed share/compliant_control. Every arm starts with the gain
  // profile `profile` of config/frank.yaml and can blend between its "joint" and "task" profiles.
  SimulatedFrank(const std::string& data_dir, const std::string& profile)
      : setup(compliant::loadControllerSetup(data_dir + "/config/frank.yaml")) {
    plant_options.model_path = data_dir + "/models/frank.xml";
    std::vector<compliant::ArmDescription> descriptions;  // "left", "right" and their joint names
    for (const compliant::ArmSetup& a : setup.arms) descriptions.push_back({a.name, a.model.jointNames()});
    plant = std::make_unique<compliant::MujocoPlant>(plant_options, descriptions);
    plant->reset("home", {});  // both arms at the MJCF's "home" keyframe, at rest

    std::vector<compliant::ArmRuntime*> runtimes;
    for (const compliant::ArmSetup& a : setup.arms) {
      controllers.push_back(std::make_unique<compliant::CompliantController>(a.model, a.options, a.profile(profile)));
      controllers.back()->setBlendProfiles(a.profile(a.blend_joint_profile), a.profile(a.blend_task_profile));
      arms.push_back(
          std::make_unique<compliant::ArmRuntime>(a.name, *controllers.back(), compliant::followerConfigFor(a.model)));
      runtimes.push_back(arms.back().get());
    }
    compliant::LoopOptions loop_options;  // 1 kHz
    // No telemetry queue: the examples read lastSample() after each cycle instead (a robot program would
    // drain loop->telemetry() from a logging thread, e.g. with a TelemetryLogger).
    loop_options.telemetry_decimation = 0;
    loop_options.telemetry_capacity = 1;
    loop = std::make_unique<compliant::ControlLoop>(*plant, runtimes, loop_options);
  }

  // One loop cycle, run in this thread (on the simulated clock it does not sleep); returns what it read,
  // commanded and sent. A robot program would rather call loop->start() once and command the arms from
  // its own threads; the ArmRuntime channels are the same.
  const compliant::CycleSample& step() {
    loop->run(1);
    return loop->lastSample();
  }
  double period() const { return loop->options().period; }  // [s]
};

}  // namespace example
