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
#include <iterator>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#ifndef CEMRL_PACKAGE_DIR
#error "CEMRL_PACKAGE_DIR must be defined (string literal: the package root)"
#endif

namespace {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<double, 9>;  // row-major

constexpr double kExact = 1e-9;      // numbers that are copied verbatim
constexpr double kComTol = 1e-6;     // centre of mass (printed with 12 digits)
constexpr double kInertiaTol = 1e-9;
constexpr double kSphereTol = 1e-8;  // capsule end spheres (printed with 9 decimals)
constexpr double kPi = 3.14159265358979323846;
constexpr int kGearStride = 6;   // mjModel::actuator_gear is nu x 6 (no macro in 2.2.2)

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

Vec3 toVec3(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

Vec3 toVec3(const mjtNum* v) { return {v[0], v[1], v[2]}; }

double distance(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

double norm(const Vec3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// Rotation matrix of a unit quaternion (w, x, y, z), independent of either library.
Mat3 quatToMat(double w, double x, double y, double z) {
  return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
          2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
          2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

Mat3 toMat(const urdf::Rotation& r) { return quatToMat(r.w, r.x, r.y, r.z); }

Mat3 mjQuatToMat(const mjtNum* q) { return quatToMat(q[0], q[1], q[2], q[3]); }

Vec3 column(const Mat3& m, int c) { return {m[c], m[3 + c], m[6 + c]}; }

// R * diag(d) * R^T.
Mat3 rotateDiagonal(const Mat3& r, const Vec3& d) {
  Mat3 out{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) out[3 * i + j] += r[3 * i + k] * d[k] * r[3 * j + k];
    }
  }
  return out;
}

// R * A * R^T.
Mat3 rotateTensor(const Mat3& r, const Mat3& a) {
  Mat3 out{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) {
        for (int l = 0; l < 3; ++l) out[3 * i + j] += r[3 * i + k] * a[3 * k + l] * r[3 * j + l];
      }
    }
  }
  return out;
}

bool isIdentity(const urdf::Rotation& r) {
  return std::abs(std::abs(r.w) - 1.0) < kExact && std::abs(r.x) < kExact &&
         std::abs(r.y) < kExact && std::abs(r.z) < kExact;
}

std::string vecString(const Vec3& v) {
  return "(" + std::to_string(v[0]) + ", " + std::to_string(v[1]) + ", " +
         std::to_string(v[2]) + ")";
}

// What a URDF <visual> or <collision> array says about one MJCF capsule.
struct CapsuleMatch {
  int cylinders = 0;      // cylinders centred on the capsule centre
  bool cylinder_ok = false;
  int end_spheres = 0;    // spheres at the capsule's two end points
  std::string detail;
};

// Searches the elements (urdf::Visual or urdf::Collision) of one link for the
// cylinder + two spheres that stand for an MJCF capsule.
template <typename Element>
CapsuleMatch matchCapsule(const std::vector<std::shared_ptr<Element>>& elements,
                          const Vec3& centre, const Vec3& axis, double half_length,
                          double radius) {
  CapsuleMatch match;
  const Vec3 end_a = {centre[0] + half_length * axis[0], centre[1] + half_length * axis[1],
                      centre[2] + half_length * axis[2]};
  const Vec3 end_b = {centre[0] - half_length * axis[0], centre[1] - half_length * axis[1],
                      centre[2] - half_length * axis[2]};
  bool found_a = false;
  bool found_b = false;
  for (const auto& element : elements) {
    if (!element || !element->geometry) continue;
    const Vec3 pos = toVec3(element->origin.position);
    if (element->geometry->type == urdf::Geometry::CYLINDER &&
        distance(pos, centre) < kExact) {
      ++match.cylinders;
      const auto cylinder = std::static_pointer_cast<urdf::Cylinder>(element->geometry);
      const Vec3 cyl_axis = column(toMat(element->origin.rotation), 2);
      const double misalignment = norm(cross(cyl_axis, axis));  // capsules are symmetric
      match.cylinder_ok = std::abs(cylinder->radius - radius) < kExact &&
                          std::abs(cylinder->length - 2.0 * half_length) < kExact &&
                          misalignment < kExact;
      match.detail = "cylinder radius " + std::to_string(cylinder->radius) + " length " +
                     std::to_string(cylinder->length) + " axis " + vecString(cyl_axis) +
                     ", expected radius " + std::to_string(radius) + " length " +
                     std::to_string(2.0 * half_length) + " axis +/-" + vecString(axis);
    } else if (element->geometry->type == urdf::Geometry::SPHERE) {
      const auto sphere = std::static_pointer_cast<urdf::Sphere>(element->geometry);
      if (std::abs(sphere->radius - radius) > kExact) continue;
      if (!found_a && distance(pos, end_a) < kSphereTol) found_a = true;
      else if (!found_b && distance(pos, end_b) < kSphereTol) found_b = true;
    }
  }
  match.end_spheres = (found_a ? 1 : 0) + (found_b ? 1 : 0);
  return match;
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
TEST_F(HalfCheetahModels, ActuatedJointsAreExactlyTheUrdfJoints) {
  std::set<std::string> actuated;
  for (int a = 0; a < mj_model_->nu; ++a) {
    ASSERT_EQ(mj_model_->actuator_trntype[a], mjTRN_JOINT) << "MJCF actuator " << a;
    const char* name = mj_id2name(mj_model_, mjOBJ_JOINT, mj_model_->actuator_trnid[2 * a]);
    ASSERT_NE(name, nullptr) << "MJCF actuator " << a << " drives an unnamed joint";
    actuated.insert(name);
  }
  std::set<std::string> movable;
  for (const auto& entry : urdf_model_->joints_) {
    if (entry.second->type != urdf::Joint::FIXED) movable.insert(entry.first);
  }
  EXPECT_EQ(actuated, movable) << "MJCF actuated joints and URDF movable joints differ";
  EXPECT_EQ(static_cast<int>(actuated.size()), kUrdfJointCount) << "actuated joint count";
}

TEST_F(HalfCheetahModels, JointsAgree) {
  const mjModel* m = mj_model_;
  for (int a = 0; a < m->nu; ++a) {
    const int trn = m->actuator_trnid[2 * a];
    const char* trn_name = mj_id2name(m, mjOBJ_JOINT, trn);
    ASSERT_NE(trn_name, nullptr) << "MJCF actuator " << a << " drives an unnamed joint";
    const std::string name = trn_name;
    const int j = jointId(name);  // by name, as the rest of the stack looks joints up
    ASSERT_EQ(j, trn) << "joint " << name;
    const int child = m->jnt_bodyid[j];
    const int parent = m->body_parentid[child];
    const int dof = m->jnt_dofadr[j];

    const auto joint = urdf_model_->getJoint(name);
    ASSERT_TRUE(joint) << "URDF has no joint " << name;
    EXPECT_EQ(joint->type, urdf::Joint::REVOLUTE) << "joint " << name << " must be revolute";
    EXPECT_LT(distance(toVec3(joint->axis), toVec3(m->jnt_axis + 3 * j)), kExact)
        << "joint " << name << " axis: URDF " << vecString(toVec3(joint->axis)) << ", MJCF "
        << vecString(toVec3(m->jnt_axis + 3 * j));
    EXPECT_EQ(joint->parent_link_name, urdfLinkName(bodyName(parent)))
        << "joint " << name << " parent link";
    EXPECT_EQ(joint->child_link_name, urdfLinkName(bodyName(child))) << "joint " << name << " child link";
    const Vec3 origin = toVec3(joint->parent_to_joint_origin_transform.position);
    EXPECT_LT(distance(origin, toVec3(m->body_pos + 3 * child)), kExact)
        << "joint " << name << " origin xyz " << vecString(origin) << ", MJCF body pos "
        << vecString(toVec3(m->body_pos + 3 * child));
    EXPECT_TRUE(isIdentity(joint->parent_to_joint_origin_transform.rotation))
        << "joint " << name << " origin must not be rotated (MJCF bodies are not)";
    EXPECT_NEAR(m->body_quat[4 * child], 1.0, kExact) << "MJCF body of joint " << name << " is rotated";

    ASSERT_TRUE(joint->limits) << "joint " << name << " has no <limit>";
    ASSERT_EQ(m->jnt_limited[j], 1) << "MJCF joint " << name << " is not limited";
    EXPECT_NEAR(joint->limits->lower, m->jnt_range[2 * j], kExact) << "joint " << name << " lower limit";
    EXPECT_NEAR(joint->limits->upper, m->jnt_range[2 * j + 1], kExact) << "joint " << name << " upper limit";
    EXPECT_NEAR(joint->limits->effort, m->actuator_gear[kGearStride * a], kExact)
        << "joint " << name << " effort limit must equal the motor gear";
    EXPECT_GT(joint->limits->velocity, 0.0) << "joint " << name << " velocity limit";

    ASSERT_TRUE(joint->dynamics) << "joint " << name << " has no <dynamics>";
    EXPECT_NEAR(joint->dynamics->damping, m->dof_damping[dof], kExact) << "joint " << name << " damping";
  }
}

TEST_F(HalfCheetahModels, LinkInertialsAgree) {
  const mjModel* m = mj_model_;
  double urdf_mass_sum = 0.0;
  for (int b = 1; b < m->nbody; ++b) {  // body 0 is the world
    const std::string link_name = urdfLinkName(bodyName(b));
    const auto link = urdf_model_->getLink(link_name);
    ASSERT_TRUE(link) << "URDF has no link " << link_name << " for MJCF body " << bodyName(b);
    ASSERT_TRUE(link->inertial) << "link " << link_name << " has no <inertial>";
    const auto& inertial = *link->inertial;
    urdf_mass_sum += inertial.mass;
    EXPECT_NEAR(inertial.mass, m->body_mass[b], kExact) << "link " << link_name << " mass";

    const Vec3 com = toVec3(inertial.origin.position);
    EXPECT_LT(distance(com, toVec3(m->body_ipos + 3 * b)), kComTol)
        << "link " << link_name << " centre of mass " << vecString(com) << ", MJCF body_ipos "
        << vecString(toVec3(m->body_ipos + 3 * b));

    // Both tensors about the centre of mass, expressed in the link/body frame.
    const Mat3 urdf_local = {inertial.ixx, inertial.ixy, inertial.ixz,
                             inertial.ixy, inertial.iyy, inertial.iyz,
                             inertial.ixz, inertial.iyz, inertial.izz};
    const Mat3 urdf_tensor = rotateTensor(toMat(inertial.origin.rotation), urdf_local);
    const Mat3 mj_tensor =
        rotateDiagonal(mjQuatToMat(m->body_iquat + 4 * b), toVec3(m->body_inertia + 3 * b));
    const char* labels[9] = {"xx", "xy", "xz", "yx", "yy", "yz", "zx", "zy", "zz"};
    for (int k = 0; k < 9; ++k) {
      EXPECT_NEAR(urdf_tensor[k], mj_tensor[k], kInertiaTol)
          << "link " << link_name << " inertia I" << labels[k];
    }
  }
  EXPECT_NEAR(urdf_mass_sum, kTotalMass, 1e-6) << "URDF total mass";
}

TEST_F(HalfCheetahModels, LinkGeometryMatchesMjcfCapsules) {
  const mjModel* m = mj_model_;
  std::map<std::string, int> capsules_per_link;
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    if (b == 0) continue;  // the floor
    const char* geom_name = mj_id2name(m, mjOBJ_GEOM, g);
    const std::string label = std::string("geom ") + (geom_name ? geom_name : "?");
    ASSERT_EQ(m->geom_type[g], mjGEOM_CAPSULE) << label << " is not a capsule";
    const std::string link_name = urdfLinkName(bodyName(b));
    const auto link = urdf_model_->getLink(link_name);
    ASSERT_TRUE(link) << "URDF has no link " << link_name << " for " << label;
    ++capsules_per_link[link_name];

    const Vec3 centre = toVec3(m->geom_pos + 3 * g);
    const Vec3 axis = column(mjQuatToMat(m->geom_quat + 4 * g), 2);
    const double radius = m->geom_size[3 * g];
    const double half_length = m->geom_size[3 * g + 1];

    const CapsuleMatch collision =
        matchCapsule(link->collision_array, centre, axis, half_length, radius);
    EXPECT_EQ(collision.cylinders, 1)
        << "link " << link_name << ": " << label << " needs one collision cylinder at "
        << vecString(centre);
    EXPECT_TRUE(collision.cylinder_ok) << "link " << link_name << ": " << label
                                       << " collision " << collision.detail;
    EXPECT_EQ(collision.end_spheres, 2)
        << "link " << link_name << ": " << label << " needs collision spheres at both ends";

    const CapsuleMatch visual = matchCapsule(link->visual_array, centre, axis, half_length, radius);
    EXPECT_EQ(visual.cylinders, 1)
        << "link " << link_name << ": " << label << " needs one visual cylinder at " << vecString(centre);
    EXPECT_TRUE(visual.cylinder_ok) << "link " << link_name << ": " << label << " visual "
                                    << visual.detail;
    EXPECT_EQ(visual.end_spheres, 2)
        << "link " << link_name << ": " << label << " needs visual spheres at both ends";
  }
  // No extra cylinders in the URDF: one per MJCF capsule, and three shapes per capsule.
  for (const auto& entry : urdf_model_->links_) {
    int cylinders = 0;
    for (const auto& collision : entry.second->collision_array) {
      if (collision && collision->geometry &&
          collision->geometry->type == urdf::Geometry::CYLINDER) {
        ++cylinders;
      }
    }
    EXPECT_EQ(cylinders, capsules_per_link[entry.first])
        << "link " << entry.first << " collision cylinder count";
    EXPECT_EQ(entry.second->collision_array.size(), 3u * capsules_per_link[entry.first])
        << "link " << entry.first << " collision element count";
    EXPECT_EQ(entry.second->visual_array.size(), 3u * capsules_per_link[entry.first])
        << "link " << entry.first << " visual element count";
  }
}

}  // namespace
