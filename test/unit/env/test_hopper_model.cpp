// Proves that models/hopper.xml (MJCF, what the simulator runs) and
// models/hopper.urdf (robot_description, tf, joint limits) describe the same robot,
// and that the MJCF holds the hopper facts of docs/model_facts.md (walker2d's right
// leg with its own foot, joint defaults and gear). The fact tables
// below are literal copies of that document on purpose (capsules in world coordinates
// of the standing pose, angles in degrees): a wrong edit to the MJCF must fail here,
// not be mirrored.
#include "model_agreement.h"

namespace {

using namespace model_agreement;

const Models& models() {
  static const Models loaded("hopper");
  return loaded;
}

// ----------------------------------------------------------- model_facts.md
struct CapsuleFact {
  const char* geom;
  double radius;
  Vec3 from;  // world coordinates at qpos0 (standing)
  Vec3 to;
  double friction;
};

constexpr CapsuleFact kCapsules[] = {
    {"torso", 0.05, {0, 0, 1.45}, {0, 0, 1.05}, 0.9},
    {"thigh", 0.05, {0, 0, 1.05}, {0, 0, 0.6}, 0.9},
    {"leg", 0.04, {0, 0, 0.6}, {0, 0, 0.1}, 0.9},
    {"foot", 0.06, {-0.13, 0, 0.1}, {0.26, 0, 0.1}, 2.0},
};

struct JointFact {
  const char* name;
  double lower_deg;
  double upper_deg;
  Vec3 anchor;  // world position at qpos0: where the two capsules meet
};

constexpr JointFact kJoints[] = {
    {"thigh_joint", -150, 0, {0, 0, 1.05}},
    {"leg_joint", -150, 0, {0, 0, 0.6}},
    {"foot_joint", -45, 45, {0, 0, 0.1}},
};

constexpr double kGear = 200.0;
constexpr double kArmature = 1.0;
constexpr double kDamping = 1.0;
constexpr double kDensity = 1000.0;

// ----------------------------------------------------------- MJCF vs model_facts.md
TEST(HopperModel, MjcfSimulationOptionsMatchFacts) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  const mjModel* m = models().mj;
  EXPECT_NEAR(m->opt.timestep, 0.002, kExact) << "MJCF timestep";
  EXPECT_EQ(m->opt.integrator, mjINT_RK4) << "MJCF integrator must be RK4";
  EXPECT_NEAR(m->opt.gravity[2], -9.81, kExact) << "MJCF gravity z";
  EXPECT_EQ(m->nq, 6) << "MJCF nq (rootx, rootz, rooty + 3 hinges)";
  EXPECT_EQ(m->nv, 6) << "MJCF nv";
  EXPECT_EQ(m->nu, 3) << "MJCF actuator count";
  EXPECT_EQ(m->nbody, 5) << "MJCF body count (world + 4)";
  EXPECT_EQ(m->ngeom, 5) << "MJCF geom count (floor + 4 capsules)";
}

TEST(HopperModel, MjcfRootJointsArePlanarPassiveAndReadHeightAndAngle) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  const mjModel* m = models().mj;
  expectPassiveRootJoints(m, {"rootx", "rootz", "rooty"});
  struct RootFact { const char* name; int type; Vec3 axis; };
  const RootFact roots[] = {{"rootx", mjJNT_SLIDE, {1, 0, 0}},
                            {"rootz", mjJNT_SLIDE, {0, 0, 1}},
                            {"rooty", mjJNT_HINGE, {0, 1, 0}}};
  for (const auto& root : roots) {
    const int j = jointId(m, root.name);
    ASSERT_GE(j, 0) << root.name;
    EXPECT_EQ(m->jnt_type[j], root.type) << root.name;
    EXPECT_LT(distance(toVec3(m->jnt_axis + 3 * j), root.axis), kExact) << root.name << " axis";
  }
  // The health check reads qpos[rootz] as the torso height: in the standing pose it is
  // the torso frame's height, and it follows the body when the body moves.
  const int torso = bodyId(m, "torso");
  mjData* d = referencePose(m);
  const int z = m->jnt_qposadr[jointId(m, "rootz")];
  EXPECT_NEAR(d->qpos[z], d->xpos[3 * torso + 2], kExact) << "qpos[rootz] at qpos0";
  EXPECT_NEAR(d->qpos[z], 1.25, kExact);
  d->qpos[z] = 0.5;
  mj_kinematics(m, d);
  EXPECT_NEAR(d->xpos[3 * torso + 2], 0.5, kExact) << "qpos[rootz] must be the torso height";
  mj_deleteData(d);
}

TEST(HopperModel, MjcfCapsulesMatchFactTable) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  const mjModel* m = models().mj;
  mjData* d = referencePose(m);
  for (const auto& fact : kCapsules) {
    const int g = mj_name2id(m, mjOBJ_GEOM, fact.geom);
    ASSERT_GE(g, 0) << "MJCF has no geom " << fact.geom;
    EXPECT_EQ(m->geom_type[g], mjGEOM_CAPSULE) << fact.geom;
    EXPECT_NEAR(m->geom_size[3 * g], fact.radius, kExact) << fact.geom << " radius";
    const auto ends = capsuleEnds(m, d, g);
    EXPECT_TRUE(capsuleRunsBetween(ends, fact.from, fact.to, kExact))
        << fact.geom << " runs from " << vecString(ends[0]) << " to " << vecString(ends[1])
        << ", expected " << vecString(fact.from) << " to " << vecString(fact.to);
    EXPECT_NEAR(m->geom_friction[3 * g], fact.friction, kExact) << fact.geom << " friction";
    EXPECT_EQ(m->geom_condim[g], 3) << fact.geom << " condim";
  }
  mj_deleteData(d);
  expectMassesFromDensity(m, kDensity);
  expectFloorOnlyCollisions(m);
}

TEST(HopperModel, MjcfLegJointsMatchFactTable) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  const mjModel* m = models().mj;
  mjData* d = referencePose(m);
  int a = 0;
  for (const auto& fact : kJoints) {
    const int j = jointId(m, fact.name);
    ASSERT_GE(j, 0) << "MJCF has no joint " << fact.name;
    const int dof = m->jnt_dofadr[j];
    EXPECT_EQ(m->jnt_type[j], mjJNT_HINGE) << fact.name;
    EXPECT_LT(norm(cross(toVec3(m->jnt_axis + 3 * j), {0, 1, 0})), kExact)
        << fact.name << " must hinge about the y axis (planar)";
    EXPECT_EQ(m->jnt_limited[j], 1) << fact.name;
    EXPECT_NEAR(m->jnt_range[2 * j], degrees(fact.lower_deg), kExact) << fact.name << " lower";
    EXPECT_NEAR(m->jnt_range[2 * j + 1], degrees(fact.upper_deg), kExact) << fact.name << " upper";
    EXPECT_NEAR(m->dof_armature[dof], kArmature, kExact) << fact.name << " armature";
    EXPECT_NEAR(m->dof_damping[dof], kDamping, kExact) << fact.name << " damping";
    EXPECT_LT(distance(toVec3(d->xanchor + 3 * j), fact.anchor), kExact)
        << fact.name << " anchor " << vecString(toVec3(d->xanchor + 3 * j));
    // Motors in the order of the fact table (the robot class relies on it).
    EXPECT_EQ(m->actuator_trnid[2 * a], j) << "motor " << a << " must drive " << fact.name;
    EXPECT_NEAR(m->actuator_gear[kGearStride * a], kGear, kExact) << "motor " << fact.name << " gear";
    ++a;
  }
  mj_deleteData(d);
}

TEST(HopperModel, NegativeLegAnglesSwingBackwards) {
  // Our sign convention (hinges about -y): with the knee at -90 degrees the foot is
  // behind the knee, as a walker facing +x bends it.
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  const mjModel* m = models().mj;
  mjData* d = referencePose(m);
  d->qpos[m->jnt_qposadr[jointId(m, "leg_joint")]] = -kPi / 2;
  mj_kinematics(m, d);
  const int foot = bodyId(m, "foot");
  EXPECT_NEAR(d->xpos[3 * foot], -0.5, 1e-9) << "foot x with the knee at -90 degrees";
  EXPECT_NEAR(d->xpos[3 * foot + 2], 0.6, 1e-9) << "foot z with the knee at -90 degrees";
  mj_deleteData(d);
}

// ----------------------------------------------------------- URDF vs MJCF
TEST(HopperModel, UrdfTreeMatchesMjcfBodies) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  expectUrdfTreeMatchesBodies(models().mj, *models().urdf);
  EXPECT_EQ(models().urdf->links_.size(), 4u);
  EXPECT_EQ(models().urdf->joints_.size(), 3u);
}

TEST(HopperModel, ActuatedJointsAreExactlyTheUrdfMovableJoints) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  expectActuatedJointsAreUrdfMovableJoints(models().mj, *models().urdf);
}

TEST(HopperModel, JointsAgree) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  expectJointsAgree(models().mj, *models().urdf);
}

TEST(HopperModel, LinkInertialsAgree) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  expectInertialsAgree(models().mj, *models().urdf);
}

TEST(HopperModel, LinkGeometryMatchesMjcfCapsules) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  expectGeometryAgrees(models().mj, *models().urdf);
}

}  // namespace
