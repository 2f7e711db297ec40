// 03 — blend and gains at runtime: from joint to task compliance, then stiffer, without a torque jump.
//
// The left arm of the simulated Frank holds its pose while a hand pushes its tool down with 20 N, so its
// springs are loaded. At 2 s ArmRuntime::sendBlend(1, 0.5) moves the law from the "joint" profile (stiff
// joints) to the "task" profile (a spring on the tool, the elbow free in the null space) over 0.5 s; at
// 3.5 s sendGains() doubles the task stiffness over 0.5 s. The law's torque is linear in the gains and the
// controller ramps the gains along a smoothstep, so the torque changes a lot in total but little per 1 ms
// cycle. The program prints, for each phase, the largest per-cycle change of any joint's torque.
//
//     build/examples/example_03_blend_and_gains [DATA_DIR]   (the source tree by default)
#include <algorithm>
#include <cstdio>

#include "simulated_frank.hpp"

namespace {

// What one phase of the run did to the left arm's torque command τ (7) [N·m].
struct Phase {
  const char* what;
  double largest_step = 0.0;  // max over cycles and joints of |τ_k − τ_{k−1}| [N·m]
  Eigen::VectorXd tau_begin, tau_end;
};

// Runs the loop until `t_end` [s], measuring the torque steps of arm 0.
Phase run(example::SimulatedFrank& frank, double t_end, const char* what) {
  Phase p{what, 0.0, frank.loop->lastSample().arms[0].tau, {}};
  Eigen::VectorXd previous = p.tau_begin;
  while (frank.loop->lastSample().t < t_end - 0.5 * frank.period()) {
    const Eigen::VectorXd& tau = frank.step().arms[0].tau;
    p.largest_step = std::max(p.largest_step, (tau - previous).cwiseAbs().maxCoeff());
    previous = tau;
  }
  p.tau_end = previous;
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  example::SimulatedFrank frank(argc > 1 ? argv[1] : COMPLIANT_SOURCE_DIR, "joint");  // blend 0: joint profile
  compliant::ArmRuntime& left = *frank.arms[0];
  compliant::MujocoPlant& plant = *frank.plant;
  frank.step();  // the first cycle: hold the home pose

  // A hand on the tool: 20 N down (world z) from 0.5 s until the end. (On the forearm instead, the task
  // profile would let the elbow sink: it holds the tool only.)
  const int tool = plant.bodyId("left_tool_frame");
  const Eigen::Vector3d tool0 = plant.bodyPosition(tool);
  auto sag = [&] { return 1e3 * (plant.bodyPosition(tool) - tool0).norm(); };  // [mm]
  run(frank, 0.5, "");
  plant.applyForce(tool, Eigen::Vector3d(0, 0, -20), plant.bodyPosition(tool));

  Phase phases[3];
  phases[0] = run(frank, 2.0, "the push, for scale (joint profile)");  // settles under the push
  const double sag_joint = sag();
  left.sendBlend(1.0, 0.5);  // 0 = joint profile, 1 = task profile; ramped over 0.5 s
  phases[1] = run(frank, 3.5, "blend joint -> task over 0.5 s");
  const double sag_task = sag();

  // A gain change: the task profile with twice its task stiffness (any GainSet of the arm's shape will do).
  compliant::GainSet stiffer = frank.setup.arms[0].profile("task");
  stiffer.task_stiffness *= 2.0;
  left.sendGains(stiffer, 0.5);
  phases[2] = run(frank, 5.0, "task stiffness x2 over 0.5 s");
  const double sag_stiff = sag();

  for (const Phase& p : phases)
    std::printf("%-36s torque moved up to %6.3f N·m in total, at most %.4f N·m in one cycle\n", p.what,
                (p.tau_end - p.tau_begin).cwiseAbs().maxCoeff(), p.largest_step);
  const double cap = frank.controllers[0]->options().torque_rate_limit * frank.period();
  std::printf("(the torque-rate limit would cap a step at %.1f N·m per cycle; the ramps stay far below it)\n", cap);
  std::printf("the tool gave way %.1f mm (joint profile), %.1f mm (task profile), %.1f mm (task stiffness x2)\n",
              sag_joint, sag_task, sag_stiff);
  return 0;
}
