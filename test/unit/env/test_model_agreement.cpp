// Proves that models/half_cheetah.xml (MJCF, what the simulator runs) and
// models/half_cheetah.urdf (what robot_state_publisher, tf and the joint limits use)
// describe the same robot, and that the MJCF still holds the published half-cheetah
// facts of docs/model_facts.md. The fact tables below are literal copies of that
// document on purpose: a wrong edit to the MJCF must fail here, not be mirrored.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <urdf_parser/urdf_parser.h>

#include <array>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "model_agreement.h"

#ifndef CEMRL_PACKAGE_DIR
#error "CEMRL_PACKAGE_DIR must be defined (string literal: the package root)"
#endif

namespace {

// Vectors, tolerances and the checks every robot shares.
using namespace model_agreement;

const std::string kMjcfPath = std::string(CEMRL_PACKAGE_DIR) + "/models/half_cheetah.xml";
const std::string kUrdfPath = std::string(CEMRL_PACKAGE_DIR) + "/models/half_cheetah.urdf";

// ----------------------------------------------------------- model_facts.md tables
struct JointFact {
  const char* name;
  double lower;
  double upper;
  double stiffness;
  double damping;
  double gear;
};

constexpr JointFact kJointFacts[] = {
    {"bthigh", -0.52, 1.05, 240.0, 6.0, 120.0},
    {"bshin", -0.785, 0.785, 180.0, 4.5, 90.0},
    {"bfoot", -0.4, 0.785, 120.0, 3.0, 60.0},
    {"fthigh", -1.0, 0.7, 180.0, 4.5, 120.0},
    {"fshin", -1.2, 0.87, 120.0, 3.0, 60.0},
    {"ffoot", -0.5, 0.5, 60.0, 1.5, 30.0},
};

struct BodyFact {
  const char* name;
  const char* parent;
  Vec3 pos;
  double mass;
};

constexpr BodyFact kBodyFacts[] = {
    {"torso", "world", {0.0, 0.0, 0.7}, 6.36},
    {"bthigh", "torso", {-0.5, 0.0, 0.0}, 1.535},
    {"bshin", "bthigh", {0.16, 0.0, -0.25}, 1.581},
    {"bfoot", "bshin", {-0.28, 0.0, -0.14}, 1.069},
    {"fthigh", "torso", {0.5, 0.0, 0.0}, 1.426},
    {"fshin", "fthigh", {-0.14, 0.0, -0.24}, 1.179},
    {"ffoot", "fshin", {0.13, 0.0, -0.18}, 0.850},
};

struct GeomFact {
  const char* name;
  const char* body;
  Vec3 centre;
  double half_length;
  double tilt;  // rotation about y of the capsule's z axis
};

constexpr GeomFact kGeomFacts[] = {
    // The torso capsule runs along x (fromto -0.5 0 0 0.5 0 0): a tilt of pi/2.
    {"torso", "torso", {0.0, 0.0, 0.0}, 0.5, kPi / 2.0},
    {"head", "torso", {0.6, 0.0, 0.1}, 0.15, 0.87},
    {"bthigh", "bthigh", {0.1, 0.0, -0.13}, 0.145, -3.8},
    {"bshin", "bshin", {-0.14, 0.0, -0.07}, 0.15, -2.03},
    {"bfoot", "bfoot", {0.03, 0.0, -0.097}, 0.094, -0.27},
    {"fthigh", "fthigh", {-0.07, 0.0, -0.12}, 0.133, 0.52},
    {"fshin", "fshin", {0.065, 0.0, -0.09}, 0.106, -0.6},
    {"ffoot", "ffoot", {0.045, 0.0, -0.07}, 0.07, -0.6},
};

constexpr double kCapsuleRadius = 0.046;
constexpr double kTotalMass = 14.0;
constexpr int kUrdfLinkCount = 7;
constexpr int kUrdfJointCount = 6;

// ----------------------------------------------------------- small helpers
// The MJCF torso body is the URDF root link; all other names are shared.
std::string urdfLinkName(const std::string& mjcf_body) {
  return mjcf_body == "torso" ? "base_link" : mjcf_body;
}

// ----------------------------------------------------------- fixture
class HalfCheetahModels : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    char error[1024] = "";
    mj_model_ = mj_loadXML(kMjcfPath.c_str(), nullptr, error, sizeof(error));
    mj_error_ = error;
    try {
      urdf_model_ = urdf::parseURDFFile(kUrdfPath);
    } catch (const std::exception& e) {
      urdf_error_ = e.what();
    }
  }

  static void TearDownTestSuite() {
    if (mj_model_) mj_deleteModel(mj_model_);
    mj_model_ = nullptr;
    urdf_model_.reset();
  }

  void SetUp() override {
    ASSERT_NE(mj_model_, nullptr) << "mj_loadXML(" << kMjcfPath << ") failed: " << mj_error_;
    ASSERT_TRUE(urdf_model_) << "urdf::parseURDFFile(" << kUrdfPath
                             << ") failed: " << urdf_error_;
  }

  static int bodyId(const std::string& name) {
    return mj_name2id(mj_model_, mjOBJ_BODY, name.c_str());
  }
  static int jointId(const std::string& name) {
    return mj_name2id(mj_model_, mjOBJ_JOINT, name.c_str());
  }
  static std::string bodyName(int id) {
    const char* name = mj_id2name(mj_model_, mjOBJ_BODY, id);
    return name ? name : "";
  }

  static mjModel* mj_model_;
  static std::string mj_error_;
  static urdf::ModelInterfaceSharedPtr urdf_model_;
  static std::string urdf_error_;
};

mjModel* HalfCheetahModels::mj_model_ = nullptr;
std::string HalfCheetahModels::mj_error_;
urdf::ModelInterfaceSharedPtr HalfCheetahModels::urdf_model_;
std::string HalfCheetahModels::urdf_error_;

// ----------------------------------------------------------- MJCF vs model_facts.md
TEST_F(HalfCheetahModels, MjcfSimulationOptionsMatchFacts) {
  const mjModel* m = mj_model_;
  EXPECT_NEAR(m->opt.timestep, 0.01, kExact) << "MJCF timestep";
  EXPECT_EQ(m->opt.integrator, mjINT_EULER) << "MJCF integrator must be Euler";
  EXPECT_NEAR(m->opt.gravity[0], 0.0, kExact) << "MJCF gravity x";
  EXPECT_NEAR(m->opt.gravity[1], 0.0, kExact) << "MJCF gravity y";
  EXPECT_NEAR(m->opt.gravity[2], -9.81, kExact) << "MJCF gravity z";
  EXPECT_EQ(m->nq, 9) << "MJCF nq (rootx, rootz, rooty + 6 hinges)";
  EXPECT_EQ(m->nv, 9) << "MJCF nv (9 dofs)";
  EXPECT_EQ(m->njnt, 9) << "MJCF joint count";
  EXPECT_EQ(m->nu, 6) << "MJCF actuator count";
  EXPECT_EQ(m->nbody, 8) << "MJCF body count (world + 7)";
  EXPECT_NEAR(mj_getTotalmass(mj_model_), kTotalMass, 1e-6) << "MJCF total mass";
}

TEST_F(HalfCheetahModels, MjcfRootJointsArePlanarAndPassive) {
  struct RootFact {
    const char* name;
    int type;
    Vec3 axis;
  };
  const RootFact roots[] = {{"rootx", mjJNT_SLIDE, {1, 0, 0}},
                            {"rootz", mjJNT_SLIDE, {0, 0, 1}},
                            {"rooty", mjJNT_HINGE, {0, 1, 0}}};
  const int torso = bodyId("torso");
  for (const auto& root : roots) {
    const int j = jointId(root.name);
    ASSERT_GE(j, 0) << "MJCF has no root joint " << root.name;
    const int dof = mj_model_->jnt_dofadr[j];
    EXPECT_EQ(mj_model_->jnt_type[j], root.type) << "root joint " << root.name << " type";
    EXPECT_EQ(mj_model_->jnt_bodyid[j], torso) << "root joint " << root.name << " body";
    EXPECT_LT(distance(toVec3(mj_model_->jnt_axis + 3 * j), root.axis), kExact)
        << "root joint " << root.name << " axis";
    EXPECT_EQ(mj_model_->jnt_limited[j], 0) << "root joint " << root.name << " must be unlimited";
    EXPECT_NEAR(mj_model_->jnt_stiffness[j], 0.0, kExact) << "root joint " << root.name << " stiffness";
    EXPECT_NEAR(mj_model_->dof_damping[dof], 0.0, kExact) << "root joint " << root.name << " damping";
    EXPECT_NEAR(mj_model_->dof_armature[dof], 0.0, kExact) << "root joint " << root.name << " armature";
  }
}

TEST_F(HalfCheetahModels, MjcfLegJointsMatchFactTable) {
  const mjModel* m = mj_model_;
  for (const auto& fact : kJointFacts) {
    const int j = jointId(fact.name);
    ASSERT_GE(j, 0) << "MJCF has no joint " << fact.name;
    const int dof = m->jnt_dofadr[j];
    EXPECT_EQ(m->jnt_type[j], mjJNT_HINGE) << "joint " << fact.name << " must be a hinge";
    EXPECT_LT(distance(toVec3(m->jnt_axis + 3 * j), {0, 1, 0}), kExact)
        << "joint " << fact.name << " axis must be +y";
    EXPECT_EQ(m->jnt_limited[j], 1) << "joint " << fact.name << " must be limited";
    EXPECT_NEAR(m->jnt_range[2 * j], fact.lower, kExact) << "joint " << fact.name << " lower range";
    EXPECT_NEAR(m->jnt_range[2 * j + 1], fact.upper, kExact) << "joint " << fact.name << " upper range";
    EXPECT_NEAR(m->jnt_stiffness[j], fact.stiffness, kExact) << "joint " << fact.name << " stiffness";
    EXPECT_NEAR(m->dof_damping[dof], fact.damping, kExact) << "joint " << fact.name << " damping";
    EXPECT_NEAR(m->dof_armature[dof], 0.1, kExact) << "joint " << fact.name << " armature";
    // Limit soft constraints: solimplimit (0, 0.8, 0.03), solreflimit (0.02, 1).
    EXPECT_NEAR(m->jnt_solimp[mjNIMP * j + 0], 0.0, kExact) << "joint " << fact.name << " solimplimit[0]";
    EXPECT_NEAR(m->jnt_solimp[mjNIMP * j + 1], 0.8, kExact) << "joint " << fact.name << " solimplimit[1]";
    EXPECT_NEAR(m->jnt_solimp[mjNIMP * j + 2], 0.03, kExact) << "joint " << fact.name << " solimplimit[2]";
    EXPECT_NEAR(m->jnt_solref[mjNREF * j + 0], 0.02, kExact) << "joint " << fact.name << " solreflimit[0]";
    EXPECT_NEAR(m->jnt_solref[mjNREF * j + 1], 1.0, kExact) << "joint " << fact.name << " solreflimit[1]";

    const int a = mj_name2id(m, mjOBJ_ACTUATOR, fact.name);
    ASSERT_GE(a, 0) << "MJCF has no motor " << fact.name;
    EXPECT_EQ(m->actuator_trntype[a], mjTRN_JOINT) << "motor " << fact.name << " must drive a joint";
    EXPECT_EQ(m->actuator_trnid[2 * a], j) << "motor " << fact.name << " drives the wrong joint";
    EXPECT_NEAR(m->actuator_gear[kGearStride * a], fact.gear, kExact) << "motor " << fact.name << " gear";
    EXPECT_EQ(m->actuator_ctrllimited[a], 1) << "motor " << fact.name << " must be ctrllimited";
    EXPECT_NEAR(m->actuator_ctrlrange[2 * a], -1.0, kExact) << "motor " << fact.name << " ctrlrange low";
    EXPECT_NEAR(m->actuator_ctrlrange[2 * a + 1], 1.0, kExact) << "motor " << fact.name << " ctrlrange high";
  }
}

TEST_F(HalfCheetahModels, MjcfBodiesMatchFactTable) {
  const mjModel* m = mj_model_;
  double mass_sum = 0.0;
  for (const auto& fact : kBodyFacts) {
    const int b = bodyId(fact.name);
    ASSERT_GE(b, 0) << "MJCF has no body " << fact.name;
    EXPECT_EQ(bodyName(m->body_parentid[b]), fact.parent) << "body " << fact.name << " parent";
    EXPECT_LT(distance(toVec3(m->body_pos + 3 * b), fact.pos), kExact)
        << "body " << fact.name << " pos " << vecString(toVec3(m->body_pos + 3 * b))
        << ", expected " << vecString(fact.pos);
    EXPECT_NEAR(m->body_quat[4 * b], 1.0, kExact) << "body " << fact.name << " must not be rotated";
    EXPECT_NEAR(m->body_mass[b], fact.mass, kExact) << "body " << fact.name << " mass";
    mass_sum += fact.mass;
  }
  EXPECT_NEAR(mass_sum, kTotalMass, 1e-9) << "the fact table's masses must add up to 14 kg";
}

TEST_F(HalfCheetahModels, MjcfGeomsMatchFactTable) {
  const mjModel* m = mj_model_;
  const int floor = mj_name2id(m, mjOBJ_GEOM, "floor");
  ASSERT_GE(floor, 0) << "MJCF has no floor geom";
  EXPECT_EQ(m->ngeom, 1 + static_cast<int>(std::size(kGeomFacts))) << "MJCF geom count";
  std::vector<int> robot_geoms;
  for (const auto& fact : kGeomFacts) {
    const int g = mj_name2id(m, mjOBJ_GEOM, fact.name);
    ASSERT_GE(g, 0) << "MJCF has no geom " << fact.name;
    robot_geoms.push_back(g);
    const Vec3 axis = column(mjQuatToMat(m->geom_quat + 4 * g), 2);
    const Vec3 expected_axis = {std::sin(fact.tilt), 0.0, std::cos(fact.tilt)};
    EXPECT_EQ(m->geom_type[g], mjGEOM_CAPSULE) << "geom " << fact.name << " must be a capsule";
    EXPECT_EQ(bodyName(m->geom_bodyid[g]), fact.body) << "geom " << fact.name << " body";
    EXPECT_LT(distance(toVec3(m->geom_pos + 3 * g), fact.centre), kExact)
        << "geom " << fact.name << " centre " << vecString(toVec3(m->geom_pos + 3 * g));
    EXPECT_NEAR(m->geom_size[3 * g], kCapsuleRadius, kExact) << "geom " << fact.name << " radius";
    EXPECT_NEAR(m->geom_size[3 * g + 1], fact.half_length, kExact) << "geom " << fact.name << " half-length";
    // A capsule is symmetric end to end, so only the line of the axis matters (MuJoCo
    // points the z axis of the fromto torso capsule along -x).
    EXPECT_LT(norm(cross(axis, expected_axis)), kExact)
        << "geom " << fact.name << " axis " << vecString(axis) << ", expected +/-"
        << vecString(expected_axis);
    EXPECT_EQ(m->geom_condim[g], 3) << "geom " << fact.name << " condim";
    EXPECT_NEAR(m->geom_friction[3 * g], 0.4, kExact) << "geom " << fact.name << " sliding friction";
    EXPECT_NEAR(m->geom_friction[3 * g + 1], 0.1, kExact) << "geom " << fact.name << " torsional friction";
    EXPECT_NEAR(m->geom_friction[3 * g + 2], 0.1, kExact) << "geom " << fact.name << " rolling friction";
    EXPECT_NEAR(m->geom_solimp[mjNIMP * g + 0], 0.0, kExact) << "geom " << fact.name << " solimp[0]";
    EXPECT_NEAR(m->geom_solimp[mjNIMP * g + 1], 0.8, kExact) << "geom " << fact.name << " solimp[1]";
    EXPECT_NEAR(m->geom_solimp[mjNIMP * g + 2], 0.01, kExact) << "geom " << fact.name << " solimp[2]";
    EXPECT_NEAR(m->geom_solref[mjNREF * g + 0], 0.02, kExact) << "geom " << fact.name << " solref[0]";
    EXPECT_NEAR(m->geom_solref[mjNREF * g + 1], 1.0, kExact) << "geom " << fact.name << " solref[1]";
  }
  // Every robot geom collides with the floor and with no other robot geom
  // (MuJoCo's rule: contype of one AND conaffinity of the other, either way round).
  auto collides = [m](int a, int b) {
    return (m->geom_contype[a] & m->geom_conaffinity[b]) != 0 ||
           (m->geom_contype[b] & m->geom_conaffinity[a]) != 0;
  };
  for (size_t i = 0; i < robot_geoms.size(); ++i) {
    EXPECT_TRUE(collides(robot_geoms[i], floor))
        << "geom " << kGeomFacts[i].name << " must collide with the floor";
    for (size_t k = i + 1; k < robot_geoms.size(); ++k) {
      EXPECT_FALSE(collides(robot_geoms[i], robot_geoms[k]))
          << "geoms " << kGeomFacts[i].name << " and " << kGeomFacts[k].name
          << " must not collide with each other";
    }
  }
}

// ----------------------------------------------------------- URDF structure
TEST_F(HalfCheetahModels, UrdfHasSevenLinksAndSixRevoluteJoints) {
  ASSERT_TRUE(urdf_model_->getRoot()) << "URDF has no root link";
  EXPECT_EQ(urdf_model_->getRoot()->name, "base_link") << "URDF root link";
  EXPECT_EQ(static_cast<int>(urdf_model_->links_.size()), kUrdfLinkCount) << "URDF link count";
  EXPECT_EQ(static_cast<int>(urdf_model_->joints_.size()), kUrdfJointCount)
      << "URDF joint count (the planar root joints must not be in the URDF)";
  std::set<std::string> expected_links;
  for (const auto& fact : kBodyFacts) expected_links.insert(urdfLinkName(fact.name));
  for (const auto& entry : urdf_model_->links_) {
    EXPECT_EQ(expected_links.count(entry.first), 1u) << "unexpected URDF link " << entry.first;
  }
  std::set<std::string> expected_joints;
  for (const auto& fact : kJointFacts) expected_joints.insert(fact.name);
  for (const auto& entry : urdf_model_->joints_) {
    EXPECT_EQ(expected_joints.count(entry.first), 1u) << "unexpected URDF joint " << entry.first;
    EXPECT_EQ(entry.second->type, urdf::Joint::REVOLUTE)
        << "URDF joint " << entry.first << " must be revolute";
  }
}

// ----------------------------------------------------------- URDF vs MJCF
// The checks every robot shares (model_agreement.h), plus the cheetah's own counts.
TEST_F(HalfCheetahModels, UrdfTreeMatchesMjcfBodies) {
  model_agreement::expectUrdfTreeMatchesBodies(mj_model_, *urdf_model_);
}

TEST_F(HalfCheetahModels, ActuatedJointsAreExactlyTheUrdfJoints) {
  model_agreement::expectActuatedJointsAreUrdfMovableJoints(mj_model_, *urdf_model_);
  EXPECT_EQ(mj_model_->nu, kUrdfJointCount) << "actuated joint count";
}

TEST_F(HalfCheetahModels, JointsAgree) {
  model_agreement::expectJointsAgree(mj_model_, *urdf_model_);
  for (int a = 0; a < mj_model_->nu; ++a) {
    // By name, as the rest of the stack looks joints up.
    const char* name = mj_id2name(mj_model_, mjOBJ_JOINT, mj_model_->actuator_trnid[2 * a]);
    ASSERT_NE(name, nullptr);
    EXPECT_EQ(jointId(name), mj_model_->actuator_trnid[2 * a]) << "joint " << name;
  }
}

TEST_F(HalfCheetahModels, LinkInertialsAgree) {
  model_agreement::expectInertialsAgree(mj_model_, *urdf_model_);
  double urdf_mass_sum = 0.0;
  for (const auto& entry : urdf_model_->links_) {
    if (entry.second->inertial) urdf_mass_sum += entry.second->inertial->mass;
  }
  EXPECT_NEAR(urdf_mass_sum, kTotalMass, 1e-6) << "URDF total mass";
}

TEST_F(HalfCheetahModels, LinkGeometryMatchesMjcfCapsules) {
  for (int g = 0; g < mj_model_->ngeom; ++g) {
    if (mj_model_->geom_bodyid[g] != 0) {
      EXPECT_EQ(mj_model_->geom_type[g], mjGEOM_CAPSULE) << "the cheetah's geoms are capsules";
    }
  }
  model_agreement::expectGeometryAgrees(mj_model_, *urdf_model_);
}

}  // namespace
