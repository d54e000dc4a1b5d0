// Proves that models/ant.xml (MJCF, what the simulator runs) and models/ant.urdf
// (robot_description, tf, joint limits) describe the same robot, and that the MJCF
// holds the ant facts of docs/model_facts.md. The facts below are literal copies of
// that document on purpose (lengths rounded as there, angles in degrees): a wrong edit
// to the MJCF must fail here, not be mirrored.
#include "model_agreement.h"

namespace {

using namespace model_agreement;

const Models& models() {
  static const Models loaded("ant");
  return loaded;
}

// ----------------------------------------------------------- model_facts.md
constexpr double kTorsoRadius = 0.25;
constexpr double kTorsoHeight = 0.75;
constexpr double kLegRadius = 0.08;
constexpr double kSegmentLengths[3] = {0.283, 0.283, 0.566};  // m, rounded in the facts
constexpr double kLengthTol = 5e-4;
constexpr double kHipRangeDeg = 30.0;
constexpr double kGear = 150.0;
constexpr double kDensity = 5.0;

// Our leg numbering (the facts only name legs 1-4): counter-clockwise from the front
// left, each along a 45 degree diagonal.
struct LegFact {
  int index;
  Vec3 direction;  // unnormalised diagonal in the x-y plane
  double ankle_lower_deg;
  double ankle_upper_deg;
};

constexpr LegFact kLegs[] = {
    {1, {1, 1, 0}, 30, 70},
    {2, {-1, 1, 0}, -70, -30},
    {3, {-1, -1, 0}, -70, -30},
    {4, {1, -1, 0}, 30, 70},
};

std::string legName(const char* part, int leg) { return std::string(part) + "_" + std::to_string(leg); }

// ----------------------------------------------------------- MJCF vs model_facts.md
TEST(AntModel, MjcfSimulationOptionsMatchFacts) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  const mjModel* m = models().mj;
  EXPECT_NEAR(m->opt.timestep, 0.01, kExact) << "MJCF timestep";
  EXPECT_EQ(m->opt.integrator, mjINT_RK4) << "MJCF integrator must be RK4";
  EXPECT_NEAR(m->opt.gravity[2], -9.81, kExact) << "MJCF gravity z";
  EXPECT_EQ(m->nq, 15) << "MJCF nq";
  EXPECT_EQ(m->nv, 14) << "MJCF nv";
  EXPECT_EQ(m->nu, 8) << "MJCF nu";
  EXPECT_EQ(m->nbody, 14) << "MJCF body count (world, torso, 4 x 3 leg segments)";
  EXPECT_EQ(m->ngeom, 14) << "MJCF geom count (floor, torso, 12 capsules)";
}

TEST(AntModel, MjcfTorsoIsASphereOnAPassiveFreeJoint) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  const mjModel* m = models().mj;
  const int root = jointId(m, "root");
  ASSERT_GE(root, 0) << "MJCF has no joint root";
  EXPECT_EQ(m->jnt_type[root], mjJNT_FREE);
  EXPECT_EQ(m->jnt_qposadr[root], 0) << "the free joint comes first in qpos";
  expectPassiveRootJoints(m, {"root"});
  const int torso = bodyId(m, "torso");
  ASSERT_GE(torso, 0);
  EXPECT_EQ(m->jnt_bodyid[root], torso);
  const int g = mj_name2id(m, mjOBJ_GEOM, "torso");
  ASSERT_GE(g, 0);
  EXPECT_EQ(m->geom_type[g], mjGEOM_SPHERE);
  EXPECT_NEAR(m->geom_size[3 * g], kTorsoRadius, kExact) << "torso radius";
  mjData* d = referencePose(m);
  EXPECT_LT(distance(toVec3(d->geom_xpos + 3 * g), {0, 0, kTorsoHeight}), kExact) << "torso centre";
  EXPECT_NEAR(d->qpos[2], kTorsoHeight, kExact) << "qpos[2] is the torso height";
  mj_deleteData(d);
}

TEST(AntModel, MjcfGeomDefaultsMatchFacts) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  const mjModel* m = models().mj;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] == 0) continue;
    const char* name = mj_id2name(m, mjOBJ_GEOM, g);
    EXPECT_NEAR(m->geom_friction[3 * g], 1.0, kExact) << name << " sliding friction";
    EXPECT_NEAR(m->geom_friction[3 * g + 1], 0.5, kExact) << name << " torsional friction";
    EXPECT_NEAR(m->geom_friction[3 * g + 2], 0.5, kExact) << name << " rolling friction";
    EXPECT_NEAR(m->geom_margin[g], 0.01, kExact) << name << " margin";
    EXPECT_EQ(m->geom_condim[g], 3) << name << " condim";
  }
  expectMassesFromDensity(m, kDensity);
  expectFloorOnlyCollisions(m);
}

TEST(AntModel, MjcfLegsMatchFacts) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  const mjModel* m = models().mj;
  mjData* d = referencePose(m);
  const Vec3 torso_centre = {0, 0, kTorsoHeight};
  for (const auto& leg : kLegs) {
    SCOPED_TRACE("leg " + std::to_string(leg.index));
    const Vec3 dir = normalized(leg.direction);
    const char* parts[3] = {"leg", "thigh", "shin"};
    Vec3 start = torso_centre;  // the first segment leaves the torso centre
    for (int s = 0; s < 3; ++s) {
      const int g = mj_name2id(m, mjOBJ_GEOM, legName(parts[s], leg.index).c_str());
      ASSERT_GE(g, 0) << "MJCF has no geom " << legName(parts[s], leg.index);
      EXPECT_EQ(m->geom_type[g], mjGEOM_CAPSULE);
      EXPECT_NEAR(m->geom_size[3 * g], kLegRadius, kExact) << "segment " << s << " radius";
      EXPECT_NEAR(2 * m->geom_size[3 * g + 1], kSegmentLengths[s], kLengthTol) << "segment " << s << " length";
      const auto ends = capsuleEnds(m, d, g);
      const Vec3 end = {start[0] + 2 * m->geom_size[3 * g + 1] * dir[0],
                        start[1] + 2 * m->geom_size[3 * g + 1] * dir[1], start[2]};
      EXPECT_TRUE(capsuleRunsBetween(ends, start, end, 1e-9))
          << "segment " << s << " runs from " << vecString(ends[0]) << " to " << vecString(ends[1])
          << ", expected along the diagonal " << vecString(dir) << " from " << vecString(start);
      start = end;
    }
    // The first segment is welded to the torso; the hip turns the second about z.
    EXPECT_TRUE(jointsOfBody(m, bodyId(m, legName("leg", leg.index))).empty()) << "leg segment 1 must be welded";
    const int hip = jointId(m, legName("hip", leg.index));
    ASSERT_GE(hip, 0);
    EXPECT_EQ(m->jnt_bodyid[hip], bodyId(m, legName("thigh", leg.index)));
    EXPECT_LT(distance(toVec3(m->jnt_axis + 3 * hip), {0, 0, 1}), kExact) << "hip axis";
    EXPECT_NEAR(m->jnt_range[2 * hip], degrees(-kHipRangeDeg), kExact) << "hip lower";
    EXPECT_NEAR(m->jnt_range[2 * hip + 1], degrees(kHipRangeDeg), kExact) << "hip upper";
    const int ankle = jointId(m, legName("ankle", leg.index));
    ASSERT_GE(ankle, 0);
    EXPECT_EQ(m->jnt_bodyid[ankle], bodyId(m, legName("shin", leg.index)));
    EXPECT_NEAR(m->jnt_range[2 * ankle], degrees(leg.ankle_lower_deg), kExact) << "ankle lower";
    EXPECT_NEAR(m->jnt_range[2 * ankle + 1], degrees(leg.ankle_upper_deg), kExact) << "ankle upper";
    const Vec3 ankle_axis = toVec3(m->jnt_axis + 3 * ankle);
    EXPECT_NEAR(ankle_axis[2], 0.0, kExact) << "ankle axis must be horizontal";
    EXPECT_NEAR(ankle_axis[0] * dir[0] + ankle_axis[1] * dir[1], 0.0, kExact)
        << "ankle axis must lie across the leg";
    for (int j : {hip, ankle}) {
      EXPECT_EQ(m->jnt_type[j], mjJNT_HINGE);
      EXPECT_EQ(m->jnt_limited[j], 1);
      EXPECT_NEAR(m->dof_armature[m->jnt_dofadr[j]], 1.0, kExact) << "armature";
      EXPECT_NEAR(m->dof_damping[m->jnt_dofadr[j]], 1.0, kExact) << "damping";
      const int a = actuatorOfJoint(m, j);
      ASSERT_GE(a, 0) << "no motor on joint " << j;
      EXPECT_NEAR(m->actuator_gear[kGearStride * a], kGear, kExact) << "gear";
    }
  }
  mj_deleteData(d);
}

TEST(AntModel, AnkleRangesFoldTheLowerLegDown) {
  // Our choice of ankle axes: anywhere in the facts' ranges the foot is below the
  // ankle, so the ant stands on its feet.
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  const mjModel* m = models().mj;
  mjData* d = referencePose(m);
  for (const auto& leg : kLegs) {
    const int ankle = jointId(m, legName("ankle", leg.index));
    const int g = mj_name2id(m, mjOBJ_GEOM, legName("shin", leg.index).c_str());
    for (double deg : {leg.ankle_lower_deg, leg.ankle_upper_deg}) {
      d->qpos[m->jnt_qposadr[ankle]] = degrees(deg);
      mj_kinematics(m, d);
      const auto ends = capsuleEnds(m, d, g);
      const double drop = kTorsoHeight - std::min(ends[0][2], ends[1][2]);
      EXPECT_NEAR(drop, 2 * m->geom_size[3 * g + 1] * std::sin(degrees(std::abs(deg))), 1e-9)
          << "leg " << leg.index << " at " << deg << " degrees: the foot must be that far below the ankle";
    }
    d->qpos[m->jnt_qposadr[ankle]] = 0.0;
  }
  mj_deleteData(d);
}

TEST(AntModel, MotorsInRobotOrder) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  const mjModel* m = models().mj;
  const char* order[] = {"hip_1", "ankle_1", "hip_2", "ankle_2", "hip_3", "ankle_3", "hip_4", "ankle_4"};
  for (int a = 0; a < 8; ++a) {
    EXPECT_EQ(m->actuator_trnid[2 * a], jointId(m, order[a])) << "motor " << a << " must drive " << order[a];
  }
}

// ----------------------------------------------------------- URDF vs MJCF
TEST(AntModel, UrdfTreeMatchesMjcfBodies) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  expectUrdfTreeMatchesBodies(models().mj, *models().urdf);
  EXPECT_EQ(models().urdf->links_.size(), 13u);
  EXPECT_EQ(models().urdf->joints_.size(), 12u) << "8 revolute + 4 fixed (welded first segments)";
}

TEST(AntModel, ActuatedJointsAreExactlyTheUrdfMovableJoints) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  expectActuatedJointsAreUrdfMovableJoints(models().mj, *models().urdf);
}

TEST(AntModel, JointsAgree) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  expectJointsAgree(models().mj, *models().urdf);
}

TEST(AntModel, LinkInertialsAgree) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  expectInertialsAgree(models().mj, *models().urdf);
}

TEST(AntModel, LinkGeometryMatchesMjcfGeoms) {
  ASSERT_NO_FATAL_FAILURE(expectLoaded(models()));
  expectGeometryAgrees(models().mj, *models().urdf);
}

}  // namespace
