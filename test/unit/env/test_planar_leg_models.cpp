// Proves that models/hopper.xml and models/walker2d.xml (MJCF, what the simulator runs)
// and their URDF (robot_description, tf, joint limits) describe the same robot, and that
// each MJCF holds its facts of docs/model_facts.md (the hopper: walker2d's right leg
// with its own foot, joint defaults and gear). The fact tables below are literal copies
// of that document on purpose (capsules in world coordinates of the standing pose,
// angles in degrees): a wrong edit to an MJCF must fail here, not be mirrored. The two
// robots share every check, so one test suite runs over both fact sets.
#include <vector>

#include "model_agreement.h"

namespace {

using namespace model_agreement;

// ----------------------------------------------------------- model_facts.md
struct CapsuleFact {
  const char* geom;
  double radius;
  Vec3 from;  // world coordinates at qpos0 (standing)
  Vec3 to;
  double friction;
};

struct JointFact {
  const char* name;
  double lower_deg;
  double upper_deg;
  Vec3 anchor;  // world position at qpos0: where the two capsules meet
};

struct LegRobotFacts {
  const char* robot;  // models/<robot>.xml and .urdf
  int nq, nu, nbody, ngeom;
  std::vector<CapsuleFact> capsules;
  std::vector<JointFact> joints;  // in motor order
  double gear, armature, damping;
  size_t urdf_links, urdf_joints;
};

const double kDensity = 1000.0;

const LegRobotFacts kHopper{
    "hopper", 6, 3, 5, 5,
    {
        {"torso", 0.05, {0, 0, 1.45}, {0, 0, 1.05}, 0.9},
        {"thigh", 0.05, {0, 0, 1.05}, {0, 0, 0.6}, 0.9},
        {"leg", 0.04, {0, 0, 0.6}, {0, 0, 0.1}, 0.9},
        {"foot", 0.06, {-0.13, 0, 0.1}, {0.26, 0, 0.1}, 2.0},
    },
    {
        {"thigh_joint", -150, 0, {0, 0, 1.05}},
        {"leg_joint", -150, 0, {0, 0, 0.6}},
        {"foot_joint", -45, 45, {0, 0, 0.1}},
    },
    200.0, 1.0, 1.0, 4, 3};

const LegRobotFacts kWalker2d{
    "walker2d", 9, 6, 8, 8,
    {
        {"torso", 0.05, {0, 0, 1.45}, {0, 0, 1.05}, 0.9},
        {"thigh", 0.05, {0, 0, 1.05}, {0, 0, 0.6}, 0.9},
        {"leg", 0.04, {0, 0, 0.6}, {0, 0, 0.1}, 0.9},
        {"foot", 0.06, {0, 0, 0.1}, {0.2, 0, 0.1}, 0.9},
        // The left leg mirrors the right (same plane); its foot has friction 1.9.
        {"thigh_left", 0.05, {0, 0, 1.05}, {0, 0, 0.6}, 0.9},
        {"leg_left", 0.04, {0, 0, 0.6}, {0, 0, 0.1}, 0.9},
        {"foot_left", 0.06, {0, 0, 0.1}, {0.2, 0, 0.1}, 1.9},
    },
    {
        {"thigh_joint", -150, 0, {0, 0, 1.05}},
        {"leg_joint", -150, 0, {0, 0, 0.6}},
        {"foot_joint", -45, 45, {0, 0, 0.1}},
        {"thigh_left_joint", -150, 0, {0, 0, 1.05}},
        {"leg_left_joint", -150, 0, {0, 0, 0.6}},
        {"foot_left_joint", -45, 45, {0, 0, 0.1}},
    },
    100.0, 0.01, 0.1, 7, 6};

class LegModel : public ::testing::TestWithParam<const LegRobotFacts*> {
 protected:
  const LegRobotFacts& facts() const { return *GetParam(); }
  // Loaded once per robot for the whole suite.
  const Models& models() const {
    static const Models hopper("hopper"), walker2d("walker2d");
    return &facts() == &kHopper ? hopper : walker2d;
  }
};

// ----------------------------------------------------------- MJCF vs model_facts.md
TEST_P(LegModel, MjcfSimulationOptionsMatchFacts) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  const mjModel* m = models().mj;
  EXPECT_NEAR(m->opt.timestep, 0.002, kExact) << "MJCF timestep";
  EXPECT_EQ(m->opt.integrator, mjINT_RK4) << "MJCF integrator must be RK4";
  EXPECT_NEAR(m->opt.gravity[2], -9.81, kExact) << "MJCF gravity z";
  EXPECT_EQ(m->nq, facts().nq) << "MJCF nq (rootx, rootz, rooty + hinges)";
  EXPECT_EQ(m->nv, facts().nq) << "MJCF nv";
  EXPECT_EQ(m->nu, facts().nu) << "MJCF actuator count";
  EXPECT_EQ(m->nbody, facts().nbody) << "MJCF body count (world + capsule bodies)";
  EXPECT_EQ(m->ngeom, facts().ngeom) << "MJCF geom count (floor + capsules)";
}

TEST_P(LegModel, MjcfRootJointsArePlanarPassiveAndReadHeightAndAngle) {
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

TEST_P(LegModel, MjcfCapsulesMatchFactTable) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  const mjModel* m = models().mj;
  mjData* d = referencePose(m);
  for (const auto& fact : facts().capsules) {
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

TEST_P(LegModel, MjcfLegJointsMatchFactTable) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  const mjModel* m = models().mj;
  mjData* d = referencePose(m);
  int a = 0;
  for (const auto& fact : facts().joints) {
    const int j = jointId(m, fact.name);
    ASSERT_GE(j, 0) << "MJCF has no joint " << fact.name;
    const int dof = m->jnt_dofadr[j];
    EXPECT_EQ(m->jnt_type[j], mjJNT_HINGE) << fact.name;
    EXPECT_LT(norm(cross(toVec3(m->jnt_axis + 3 * j), {0, 1, 0})), kExact)
        << fact.name << " must hinge about the y axis (planar)";
    EXPECT_EQ(m->jnt_limited[j], 1) << fact.name;
    EXPECT_NEAR(m->jnt_range[2 * j], degrees(fact.lower_deg), kExact) << fact.name << " lower";
    EXPECT_NEAR(m->jnt_range[2 * j + 1], degrees(fact.upper_deg), kExact) << fact.name << " upper";
    EXPECT_NEAR(m->dof_armature[dof], facts().armature, kExact) << fact.name << " armature";
    EXPECT_NEAR(m->dof_damping[dof], facts().damping, kExact) << fact.name << " damping";
    EXPECT_LT(distance(toVec3(d->xanchor + 3 * j), fact.anchor), kExact)
        << fact.name << " anchor " << vecString(toVec3(d->xanchor + 3 * j));
    // Motors in the order of the fact table (the robot class relies on it).
    EXPECT_EQ(m->actuator_trnid[2 * a], j) << "motor " << a << " must drive " << fact.name;
    EXPECT_NEAR(m->actuator_gear[kGearStride * a], facts().gear, kExact)
        << "motor " << fact.name << " gear";
    ++a;
  }
  mj_deleteData(d);
}

TEST_P(LegModel, NegativeLegAnglesSwingBackwards) {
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
TEST_P(LegModel, UrdfTreeMatchesMjcfBodies) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  expectUrdfTreeMatchesBodies(models().mj, *models().urdf);
  EXPECT_EQ(models().urdf->links_.size(), facts().urdf_links);
  EXPECT_EQ(models().urdf->joints_.size(), facts().urdf_joints);
}

TEST_P(LegModel, ActuatedJointsAreExactlyTheUrdfMovableJoints) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  expectActuatedJointsAreUrdfMovableJoints(models().mj, *models().urdf);
}

TEST_P(LegModel, JointsAgree) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  expectJointsAgree(models().mj, *models().urdf);
}

TEST_P(LegModel, LinkInertialsAgree) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  expectInertialsAgree(models().mj, *models().urdf);
}

TEST_P(LegModel, LinkGeometryMatchesMjcfCapsules) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  expectGeometryAgrees(models().mj, *models().urdf);
}

INSTANTIATE_TEST_SUITE_P(Robots, LegModel, ::testing::Values(&kHopper, &kWalker2d),
                         [](const auto& info) { return std::string(info.param->robot); });

}  // namespace
