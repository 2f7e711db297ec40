// Push tests of the pin/hole contact (models/frank.xml, class "pinhole"): the right arm, gravity-compensated,
// pushes the pin tip down with a Cartesian impedance (1500 N/m, target moving down at 2 cm/s from the home
// hover to 40 mm below hole_top) while a rotational spring holds a given tilt. Properties, not outputs:
//   aligned            → full depth (the head lands on the block)
//   1 mm lateral error → the chamfer guides it in, full depth
//   3 mm lateral error → outside the chamfer's capture (1.75 mm): the tip stays on the block face
//   5° tilt            → the pin wedges (jams) well short of full depth
// The same harness gives the numbers in models/README.md. COMPLIANT_PINHOLE_MODEL=path runs it on another
// MJCF (e.g. an older frank.xml, to compare hole geometries); COMPLIANT_PINHOLE_DEBUG=1 lists the final contacts.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <cstdlib>

#include "support/frank_plant.hpp"

namespace compliant {
namespace {

constexpr double kFullDepth = 0.0302;  // [m] shaft length below the head: the head rests on the block

std::string modelPath() {
  const char* env = std::getenv("COMPLIANT_PINHOLE_MODEL");
  return env && *env ? std::string(env) : test::repoPath("models/frank.xml");
}

struct PushResult {
  double depth = 0.0;            // [m] hole_top z − tip z at the end (> 0: below the top face)
  double max_depth = 0.0;        // [m]
  double max_force = 0.0;        // [N] largest contact force on the pin
  double max_penetration = 0.0;  // [m] deepest contact (−dist)
  std::uint64_t warnings = 0;
};

// lateral: hole moved by this in world x [m]; tilt: pin rotated about the tool x axis [rad].
PushResult push(double lateral, double tilt, double seconds = 6.0) {
  PlantOptions po;
  po.model_path = modelPath();
  po.friction_scale = 0.0;  // the contact is under test: no joint friction to bend the Cartesian spring
  const test::FrankPlant frank(po);
  MujocoPlant& plant = *frank.plant;
  plant.offsetBody("hole_block", Eigen::Vector3d(lateral, 0.0, 0.0));
  const mjModel* m = plant.model();
  mjData* d = plant.data();
  const int tip = plant.siteId("right_pin_tip");
  const int hole = plant.siteId("hole_top");
  const int pin = plant.bodyId("right_pin");
  const Eigen::Vector3d p0 = plant.sitePosition(tip);
  const Eigen::Matrix3d R0 = plant.siteRotation(tip);
  // Tilt about the tool x axis, about the tip.
  const Eigen::Matrix3d Rd = Eigen::AngleAxisd(tilt, R0.col(0)).toRotationMatrix() * R0;
  const double hole_z = plant.sitePosition(hole).z();
  const double K = 1500.0, D = 80.0, Kr = 60.0, Dr = 3.0, Dj = 0.5;

  std::vector<JointState> s(2, JointState(7));
  std::vector<Eigen::VectorXd> tau(2, Eigen::VectorXd::Zero(7));
  std::vector<double> jacp(3 * m->nv), jacr(3 * m->nv);
  PushResult r;
  const double dt = 0.001;
  for (int k = 0; k < static_cast<int>(seconds / dt); ++k) {
    const double t = k * dt;
    plant.read(s);
    Eigen::Vector3d pd = p0;
    pd.z() = std::max(p0.z() - 0.02 * t, hole_z - 0.040);
    mj_jacSite(m, d, jacp.data(), jacr.data(), tip);
    const Eigen::Vector3d p = plant.sitePosition(tip);
    const Eigen::Matrix3d R = plant.siteRotation(tip);
    const Eigen::AngleAxisd aa(Rd * R.transpose());
    const Eigen::Vector3d e_rot = aa.angle() * aa.axis();
    for (std::size_t i = 0; i < 2; ++i) {
      const PlantArm& a = plant.arm(i);
      Eigen::MatrixXd Jp(3, 7), Jr(3, 7);
      for (int j = 0; j < 7; ++j) {
        for (int r3 = 0; r3 < 3; ++r3) {
          Jp(r3, j) = jacp[r3 * m->nv + a.dof_adr[j]];
          Jr(r3, j) = jacr[r3 * m->nv + a.dof_adr[j]];
        }
      }
      for (int j = 0; j < 7; ++j) tau[i][j] = d->qfrc_bias[a.dof_adr[j]] - Dj * s[i].dq[j];
      if (a.description.name == "right") {
        const Eigen::Vector3d v = Jp * s[i].dq, w = Jr * s[i].dq;
        const Eigen::Vector3d f = K * (pd - p) - D * v;
        const Eigen::Vector3d mom = Kr * e_rot - Dr * w;
        tau[i] += Jp.transpose() * f + Jr.transpose() * mom;
      }
    }
    plant.write(tau);
    plant.advance(dt);
    const double depth = hole_z - plant.sitePosition(tip).z();
    r.max_depth = std::max(r.max_depth, depth);
    r.max_force = std::max(r.max_force, plant.contactForceOn(pin).norm());
    for (int c = 0; c < d->ncon; ++c) r.max_penetration = std::max(r.max_penetration, -d->contact[c].dist);
    r.depth = depth;
  }
  r.warnings = plant.warnings();
  if (std::getenv("COMPLIANT_PINHOLE_DEBUG"))
    for (int c = 0; c < d->ncon; ++c)
      std::printf("  contact %s - %s dist %.2e\n", mj_id2name(m, mjOBJ_GEOM, d->contact[c].geom1),
                  mj_id2name(m, mjOBJ_GEOM, d->contact[c].geom2), d->contact[c].dist);
  std::printf(
      "[push] lateral %.1f mm, tilt %.1f deg: depth %.2f mm (max %.2f), max contact force %.1f N, "
      "max penetration %.1f um\n",
      lateral * 1e3, tilt * 180.0 / M_PI, r.depth * 1e3, r.max_depth * 1e3, r.max_force, r.max_penetration * 1e6);
  return r;
}

TEST(PlantPinHole, AlignedPinGoesInToFullDepth) {
  const PushResult r = push(0.0, 0.0);
  EXPECT_NEAR(r.depth, kFullDepth, 0.5e-3);
  EXPECT_EQ(r.warnings, 0u);
}

TEST(PlantPinHole, ChamferCapturesOneMillimetreLateralError) {
  const PushResult r = push(1.0e-3, 0.0);
  EXPECT_NEAR(r.depth, kFullDepth, 0.5e-3);
}

TEST(PlantPinHole, ThreeMillimetresOffStaysOnTheBlockFace) {
  const PushResult r = push(3.0e-3, 0.0);
  // The chamfer (3 mm long) may dip over the rim, but the shaft does not enter.
  EXPECT_LT(r.depth, 3.5e-3);
  EXPECT_LT(r.max_penetration, 0.1e-3);  // a hard face: well under the 0.2 mm clearance
  EXPECT_GT(r.max_force, 40.0);          // the spring pushes ~60 N against it
}

TEST(PlantPinHole, FiveDegreeTiltJams) {
  const PushResult r = push(0.0, 5.0 * M_PI / 180.0);
  EXPECT_LT(r.depth, 0.6 * kFullDepth);
  EXPECT_GT(r.depth, 0.0);  // it enters the hole (chamfer), then wedges
}

TEST(PlantPinHole, TwoDegreeTiltIsReported) {
  // Between aligned and jammed: the number goes into models/README.md; only sanity is asserted.
  const PushResult r = push(0.0, 2.0 * M_PI / 180.0);
  EXPECT_GT(r.depth, 0.0);
  EXPECT_LE(r.depth, kFullDepth + 0.5e-3);
}

}  // namespace
}  // namespace compliant
