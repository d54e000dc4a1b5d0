// Shared checks that an MJCF model (what the simulator runs) and its URDF twin (what
// robot_state_publisher, tf and the joint limits use) describe the same robot. Used by
// test_planar_leg_models.cpp (hopper, walker2d), test_ant_model.cpp and
// test_model_agreement.cpp (half-cheetah); each of those also checks its MJCF against
// the model_facts.md numbers, written out literally there.
//
// Conventions the checks expect of both files (as the half-cheetah pair has them):
// - the MJCF body moved by the root joints (planar slides/hinge or a free joint) is the
//   URDF root link base_link; the root joints are not in the URDF;
// - every other body has its frame at its joint, unrotated; a body with one hinge is the
//   child of a revolute URDF joint of the same name (origin = body pos, axis = joint
//   axis, limits = range, effort = motor gear, damping), a body without joints the child
//   of a fixed URDF joint (origin = body pos);
// - link inertials are MuJoCo's compiled body inertials; each MJCF capsule is a URDF
//   cylinder plus two end spheres, each MJCF sphere a URDF sphere, in both the visual
//   and the collision arrays.
#pragma once

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <urdf_parser/urdf_parser.h>

#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#ifndef CEMRL_PACKAGE_DIR
#error "CEMRL_PACKAGE_DIR must be defined (string literal: the package root)"
#endif

namespace model_agreement {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<double, 9>;  // row-major

constexpr double kExact = 1e-9;      // numbers that are copied verbatim
constexpr double kComTol = 1e-9;     // centre of mass (printed with 12 digits)
constexpr double kInertiaTol = 1e-9;
constexpr double kSphereTol = 1e-9;  // capsule end spheres (printed with 12 digits)
constexpr double kPi = 3.14159265358979323846;
constexpr int kGearStride = 6;  // mjModel::actuator_gear is nu x 6 (no macro in 2.2.2)

inline double degrees(double deg) { return deg * kPi / 180.0; }

// ----------------------------------------------------------- small helpers
inline Vec3 toVec3(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }
inline Vec3 toVec3(const mjtNum* v) { return {v[0], v[1], v[2]}; }

inline Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline double norm(const Vec3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
inline double distance(const Vec3& a, const Vec3& b) { return norm(sub(a, b)); }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline Vec3 normalized(const Vec3& a) {
  const double n = norm(a);
  return {a[0] / n, a[1] / n, a[2] / n};
}

// Rotation matrix of a unit quaternion (w, x, y, z), independent of either library.
inline Mat3 quatToMat(double w, double x, double y, double z) {
  return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
          2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
          2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}
inline Mat3 toMat(const urdf::Rotation& r) { return quatToMat(r.w, r.x, r.y, r.z); }
inline Mat3 mjQuatToMat(const mjtNum* q) { return quatToMat(q[0], q[1], q[2], q[3]); }
inline Vec3 column(const Mat3& m, int c) { return {m[c], m[3 + c], m[6 + c]}; }

// R * diag(d) * R^T.
inline Mat3 rotateDiagonal(const Mat3& r, const Vec3& d) {
  Mat3 out{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) out[3 * i + j] += r[3 * i + k] * d[k] * r[3 * j + k];
    }
  }
  return out;
}

// R * A * R^T.
inline Mat3 rotateTensor(const Mat3& r, const Mat3& a) {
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

inline bool isIdentity(const urdf::Rotation& r) {
  return std::abs(std::abs(r.w) - 1.0) < kExact && std::abs(r.x) < kExact &&
         std::abs(r.y) < kExact && std::abs(r.z) < kExact;
}

inline std::string vecString(const Vec3& v) {
  return "(" + std::to_string(v[0]) + ", " + std::to_string(v[1]) + ", " +
         std::to_string(v[2]) + ")";
}

// Volumes MuJoCo 2.2 integrates for inertiafromgeom: a capsule is a cylinder of
// length 2 * half_length plus a sphere (its two end caps).
inline double sphereVolume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }
inline double capsuleVolume(double r, double half_length) {
  return kPi * r * r * 2.0 * half_length + sphereVolume(r);
}

// ----------------------------------------------------------- loading
struct Models {
  mjModel* mj = nullptr;
  std::string mj_error;
  urdf::ModelInterfaceSharedPtr urdf;
  std::string urdf_error;
  std::string mjcf_path;
  std::string urdf_path;

  explicit Models(const std::string& robot)
      : mjcf_path(std::string(CEMRL_PACKAGE_DIR) + "/models/" + robot + ".xml"),
        urdf_path(std::string(CEMRL_PACKAGE_DIR) + "/models/" + robot + ".urdf") {
    char error[1024] = "";
    mj = mj_loadXML(mjcf_path.c_str(), nullptr, error, sizeof(error));
    mj_error = error;
    try {
      urdf = urdf::parseURDFFile(urdf_path);
    } catch (const std::exception& e) {
      urdf_error = e.what();
    }
  }
  ~Models() {
    if (mj) mj_deleteModel(mj);
  }
  Models(const Models&) = delete;
  Models& operator=(const Models&) = delete;
};

// Call first in every test (ASSERT_NO_FATAL_FAILURE(expectLoaded(models))).
inline void expectLoaded(const Models& models) {
  ASSERT_NE(models.mj, nullptr) << "mj_loadXML(" << models.mjcf_path
                                << ") failed: " << models.mj_error;
  ASSERT_TRUE(models.urdf) << "urdf::parseURDFFile(" << models.urdf_path
                           << ") failed: " << models.urdf_error;
}

// ----------------------------------------------------------- MJCF queries
inline std::string bodyName(const mjModel* m, int id) {
  const char* name = mj_id2name(m, mjOBJ_BODY, id);
  return name ? name : "";
}

inline int bodyId(const mjModel* m, const std::string& name) {
  return mj_name2id(m, mjOBJ_BODY, name.c_str());
}

inline int jointId(const mjModel* m, const std::string& name) {
  return mj_name2id(m, mjOBJ_JOINT, name.c_str());
}

// The floating body: the one child of the world that carries the root joints.
inline bool isRootBody(const mjModel* m, int body) {
  return body > 0 && m->body_parentid[body] == 0;
}

// The MJCF root body is the URDF root link; all other names are shared.
inline std::string urdfLinkName(const mjModel* m, int body) {
  return isRootBody(m, body) ? "base_link" : bodyName(m, body);
}

inline std::vector<int> jointsOfBody(const mjModel* m, int body) {
  std::vector<int> joints;
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_bodyid[j] == body) joints.push_back(j);
  }
  return joints;
}

inline int actuatorOfJoint(const mjModel* m, int joint) {
  for (int a = 0; a < m->nu; ++a) {
    if (m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_trnid[2 * a] == joint) return a;
  }
  return -1;
}

// World positions at qpos0 (the reference pose the facts describe): a fresh mjData
// after mj_kinematics. The caller deletes it.
inline mjData* referencePose(const mjModel* m) {
  mjData* d = mj_makeData(m);
  mj_kinematics(m, d);
  return d;
}

// The two end points of a capsule geom in world coordinates of `d`.
inline std::array<Vec3, 2> capsuleEnds(const mjModel* m, const mjData* d, int g) {
  const Vec3 centre = toVec3(d->geom_xpos + 3 * g);
  const Vec3 axis = {d->geom_xmat[9 * g + 2], d->geom_xmat[9 * g + 5], d->geom_xmat[9 * g + 8]};
  const double h = m->geom_size[3 * g + 1];
  return {Vec3{centre[0] + h * axis[0], centre[1] + h * axis[1], centre[2] + h * axis[2]},
          Vec3{centre[0] - h * axis[0], centre[1] - h * axis[1], centre[2] - h * axis[2]}};
}

// True when {a, b} and the capsule's ends are the same two points (either order).
inline bool capsuleRunsBetween(const std::array<Vec3, 2>& ends, const Vec3& a, const Vec3& b,
                               double tol) {
  return (distance(ends[0], a) < tol && distance(ends[1], b) < tol) ||
         (distance(ends[0], b) < tol && distance(ends[1], a) < tol);
}

// ----------------------------------------------------------- MJCF-only checks
// Root joints: passive (no stiffness, damping, armature) and unlimited.
inline void expectPassiveRootJoints(const mjModel* m, const std::vector<std::string>& names) {
  for (const auto& name : names) {
    const int j = jointId(m, name);
    ASSERT_GE(j, 0) << "MJCF has no root joint " << name;
    EXPECT_TRUE(isRootBody(m, m->jnt_bodyid[j])) << "root joint " << name << " must move the root body";
    EXPECT_EQ(m->jnt_limited[j], 0) << "root joint " << name << " must be unlimited";
    EXPECT_NEAR(m->jnt_stiffness[j], 0.0, kExact) << "root joint " << name << " stiffness";
    const int dofs = m->jnt_type[j] == mjJNT_FREE ? 6 : 1;
    for (int k = 0; k < dofs; ++k) {
      const int dof = m->jnt_dofadr[j] + k;
      EXPECT_NEAR(m->dof_damping[dof], 0.0, kExact) << "root joint " << name << " damping";
      EXPECT_NEAR(m->dof_armature[dof], 0.0, kExact) << "root joint " << name << " armature";
    }
  }
}

// Every robot geom collides with the floor and with no other robot geom (MuJoCo's
// rule: contype of one AND conaffinity of the other, either way round).
inline void expectFloorOnlyCollisions(const mjModel* m) {
  const int floor = mj_name2id(m, mjOBJ_GEOM, "floor");
  ASSERT_GE(floor, 0) << "MJCF has no floor geom";
  auto collides = [m](int a, int b) {
    return (m->geom_contype[a] & m->geom_conaffinity[b]) != 0 ||
           (m->geom_contype[b] & m->geom_conaffinity[a]) != 0;
  };
  for (int a = 0; a < m->ngeom; ++a) {
    if (a == floor) continue;
    const char* name_a = mj_id2name(m, mjOBJ_GEOM, a);
    EXPECT_TRUE(collides(a, floor)) << "geom " << (name_a ? name_a : "?") << " must collide with the floor";
    for (int b = a + 1; b < m->ngeom; ++b) {
      if (b == floor) continue;
      const char* name_b = mj_id2name(m, mjOBJ_GEOM, b);
      EXPECT_FALSE(collides(a, b)) << "geoms " << (name_a ? name_a : "?") << " and "
                                   << (name_b ? name_b : "?") << " must not collide";
    }
  }
}

// Body masses are density x geom volume (no explicit masses in the facts).
inline void expectMassesFromDensity(const mjModel* m, double density) {
  std::vector<double> expected(m->nbody, 0.0);
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    if (b == 0) continue;
    const double r = m->geom_size[3 * g];
    if (m->geom_type[g] == mjGEOM_CAPSULE) {
      expected[b] += density * capsuleVolume(r, m->geom_size[3 * g + 1]);
    } else if (m->geom_type[g] == mjGEOM_SPHERE) {
      expected[b] += density * sphereVolume(r);
    } else {
      ADD_FAILURE() << "geom " << g << " is neither a capsule nor a sphere";
    }
  }
  for (int b = 1; b < m->nbody; ++b) {
    EXPECT_NEAR(m->body_mass[b], expected[b], 1e-9 * expected[b])
        << "body " << bodyName(m, b) << " mass must be density " << density << " x volume";
  }
}

// ----------------------------------------------------------- URDF vs MJCF
// One URDF link per MJCF body, one URDF joint per non-root body, of the right kind.
inline void expectUrdfTreeMatchesBodies(const mjModel* m, const urdf::ModelInterface& u) {
  ASSERT_TRUE(u.getRoot()) << "URDF has no root link";
  EXPECT_EQ(u.getRoot()->name, "base_link") << "URDF root link";
  std::set<std::string> expected_links;
  int non_root_bodies = 0;
  for (int b = 1; b < m->nbody; ++b) {
    expected_links.insert(urdfLinkName(m, b));
    if (!isRootBody(m, b)) ++non_root_bodies;
  }
  std::set<std::string> links;
  for (const auto& entry : u.links_) links.insert(entry.first);
  EXPECT_EQ(links, expected_links) << "URDF links and MJCF bodies differ";
  EXPECT_EQ(static_cast<int>(u.joints_.size()), non_root_bodies)
      << "URDF joint count: one per MJCF body other than the root (the root joints must "
         "not be in the URDF)";
  int roots = 0;
  for (int b = 1; b < m->nbody; ++b) roots += isRootBody(m, b) ? 1 : 0;
  EXPECT_EQ(roots, 1) << "the MJCF must have exactly one floating body";

  for (int b = 1; b < m->nbody; ++b) {
    if (isRootBody(m, b)) continue;
    const std::string link = urdfLinkName(m, b);
    const auto joints = jointsOfBody(m, b);
    ASSERT_LE(joints.size(), 1u) << "MJCF body " << bodyName(m, b) << " has several joints";
    const urdf::Joint* found = nullptr;
    for (const auto& entry : u.joints_) {
      if (entry.second->child_link_name == link) found = entry.second.get();
    }
    ASSERT_NE(found, nullptr) << "no URDF joint has link " << link << " as child";
    EXPECT_EQ(found->parent_link_name, urdfLinkName(m, m->body_parentid[b]))
        << "URDF joint " << found->name << " parent link";
    const Vec3 origin = toVec3(found->parent_to_joint_origin_transform.position);
    EXPECT_LT(distance(origin, toVec3(m->body_pos + 3 * b)), kExact)
        << "URDF joint " << found->name << " origin " << vecString(origin) << ", MJCF body pos "
        << vecString(toVec3(m->body_pos + 3 * b));
    EXPECT_TRUE(isIdentity(found->parent_to_joint_origin_transform.rotation))
        << "URDF joint " << found->name << " origin must not be rotated (MJCF bodies are not)";
    EXPECT_NEAR(m->body_quat[4 * b], 1.0, kExact) << "MJCF body " << bodyName(m, b) << " is rotated";
    if (joints.empty()) {
      EXPECT_EQ(found->type, urdf::Joint::FIXED)
          << "URDF joint " << found->name << " must be fixed: MJCF body " << bodyName(m, b)
          << " has no joint";
    } else {
      const char* jname = mj_id2name(m, mjOBJ_JOINT, joints[0]);
      EXPECT_EQ(found->name, jname ? jname : "") << "URDF joint into link " << link;
      EXPECT_EQ(found->type, urdf::Joint::REVOLUTE) << "URDF joint " << found->name << " must be revolute";
      EXPECT_EQ(m->jnt_type[joints[0]], mjJNT_HINGE) << "MJCF joint " << found->name << " must be a hinge";
    }
  }
}

inline void expectActuatedJointsAreUrdfMovableJoints(const mjModel* m, const urdf::ModelInterface& u) {
  std::set<std::string> actuated;
  for (int a = 0; a < m->nu; ++a) {
    ASSERT_EQ(m->actuator_trntype[a], mjTRN_JOINT) << "MJCF actuator " << a;
    const char* name = mj_id2name(m, mjOBJ_JOINT, m->actuator_trnid[2 * a]);
    ASSERT_NE(name, nullptr) << "MJCF actuator " << a << " drives an unnamed joint";
    actuated.insert(name);
  }
  EXPECT_EQ(static_cast<int>(actuated.size()), m->nu) << "two actuators drive the same joint";
  std::set<std::string> movable;
  for (const auto& entry : u.joints_) {
    if (entry.second->type != urdf::Joint::FIXED) movable.insert(entry.first);
  }
  EXPECT_EQ(actuated, movable) << "MJCF actuated joints and URDF movable joints differ";
}

inline void expectJointsAgree(const mjModel* m, const urdf::ModelInterface& u) {
  for (int a = 0; a < m->nu; ++a) {
    const int j = m->actuator_trnid[2 * a];
    const char* jname = mj_id2name(m, mjOBJ_JOINT, j);
    ASSERT_NE(jname, nullptr) << "MJCF actuator " << a << " drives an unnamed joint";
    const std::string name = jname;
    const int child = m->jnt_bodyid[j];
    const int dof = m->jnt_dofadr[j];

    const auto joint = u.getJoint(name);
    ASSERT_TRUE(joint) << "URDF has no joint " << name;
    EXPECT_EQ(joint->type, urdf::Joint::REVOLUTE) << "joint " << name << " must be revolute";
    EXPECT_LT(distance(toVec3(joint->axis), toVec3(m->jnt_axis + 3 * j)), kExact)
        << "joint " << name << " axis: URDF " << vecString(toVec3(joint->axis)) << ", MJCF "
        << vecString(toVec3(m->jnt_axis + 3 * j));
    EXPECT_LT(norm(toVec3(m->jnt_pos + 3 * j)), kExact)
        << "MJCF joint " << name << " must sit at its body's origin (the URDF joint origin)";
    EXPECT_EQ(joint->child_link_name, urdfLinkName(m, child)) << "joint " << name << " child link";
    EXPECT_EQ(joint->parent_link_name, urdfLinkName(m, m->body_parentid[child]))
        << "joint " << name << " parent link";

    ASSERT_TRUE(joint->limits) << "joint " << name << " has no <limit>";
    ASSERT_EQ(m->jnt_limited[j], 1) << "MJCF joint " << name << " is not limited";
    EXPECT_NEAR(joint->limits->lower, m->jnt_range[2 * j], kExact) << "joint " << name << " lower limit";
    EXPECT_NEAR(joint->limits->upper, m->jnt_range[2 * j + 1], kExact) << "joint " << name << " upper limit";
    EXPECT_NEAR(joint->limits->effort, m->actuator_gear[kGearStride * a], kExact)
        << "joint " << name << " effort limit must equal the motor gear";
    EXPECT_GT(joint->limits->velocity, 0.0) << "joint " << name << " velocity limit";
    EXPECT_EQ(m->actuator_ctrllimited[a], 1) << "motor " << name << " must be ctrllimited";
    EXPECT_NEAR(m->actuator_ctrlrange[2 * a], -1.0, kExact) << "motor " << name << " ctrlrange low";
    EXPECT_NEAR(m->actuator_ctrlrange[2 * a + 1], 1.0, kExact) << "motor " << name << " ctrlrange high";

    ASSERT_TRUE(joint->dynamics) << "joint " << name << " has no <dynamics>";
    EXPECT_NEAR(joint->dynamics->damping, m->dof_damping[dof], kExact) << "joint " << name << " damping";
  }
}

inline void expectInertialsAgree(const mjModel* m, const urdf::ModelInterface& u) {
  double urdf_mass_sum = 0.0;
  for (int b = 1; b < m->nbody; ++b) {
    const std::string link_name = urdfLinkName(m, b);
    const auto link = u.getLink(link_name);
    ASSERT_TRUE(link) << "URDF has no link " << link_name << " for MJCF body " << bodyName(m, b);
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
  EXPECT_NEAR(urdf_mass_sum, mj_getTotalmass(m), 1e-9) << "URDF total mass";
}

// What a URDF <visual> or <collision> array says about one MJCF capsule.
struct CapsuleMatch {
  int cylinders = 0;  // cylinders centred on the capsule centre
  bool cylinder_ok = false;
  int end_spheres = 0;  // spheres at the capsule's two end points
  std::string detail;
};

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
    if (element->geometry->type == urdf::Geometry::CYLINDER && distance(pos, centre) < kExact) {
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
      if (!found_a && distance(pos, end_a) < kSphereTol) {
        found_a = true;
      } else if (!found_b && distance(pos, end_b) < kSphereTol) {
        found_b = true;
      }
    }
  }
  match.end_spheres = (found_a ? 1 : 0) + (found_b ? 1 : 0);
  return match;
}

template <typename Element>
int countSpheresAt(const std::vector<std::shared_ptr<Element>>& elements, const Vec3& centre,
                   double radius) {
  int n = 0;
  for (const auto& element : elements) {
    if (!element || !element->geometry || element->geometry->type != urdf::Geometry::SPHERE) continue;
    const auto sphere = std::static_pointer_cast<urdf::Sphere>(element->geometry);
    if (std::abs(sphere->radius - radius) < kExact &&
        distance(toVec3(element->origin.position), centre) < kExact) {
      ++n;
    }
  }
  return n;
}

inline void expectGeometryAgrees(const mjModel* m, const urdf::ModelInterface& u) {
  std::map<std::string, size_t> shapes_per_link;     // URDF elements the MJCF geoms call for
  std::map<std::string, int> cylinders_per_link;
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    if (b == 0) continue;  // the floor
    const char* geom_name = mj_id2name(m, mjOBJ_GEOM, g);
    const std::string label = std::string("geom ") + (geom_name ? geom_name : "?");
    const std::string link_name = urdfLinkName(m, b);
    const auto link = u.getLink(link_name);
    ASSERT_TRUE(link) << "URDF has no link " << link_name << " for " << label;
    const Vec3 centre = toVec3(m->geom_pos + 3 * g);
    const double radius = m->geom_size[3 * g];

    if (m->geom_type[g] == mjGEOM_SPHERE) {
      shapes_per_link[link_name] += 1;
      EXPECT_EQ(countSpheresAt(link->collision_array, centre, radius), 1)
          << "link " << link_name << ": " << label << " needs one collision sphere at " << vecString(centre);
      EXPECT_EQ(countSpheresAt(link->visual_array, centre, radius), 1)
          << "link " << link_name << ": " << label << " needs one visual sphere at " << vecString(centre);
      continue;
    }
    ASSERT_EQ(m->geom_type[g], mjGEOM_CAPSULE) << label << " is neither a capsule nor a sphere";
    shapes_per_link[link_name] += 3;
    cylinders_per_link[link_name] += 1;
    const Vec3 axis = column(mjQuatToMat(m->geom_quat + 4 * g), 2);
    const double half_length = m->geom_size[3 * g + 1];
    const CapsuleMatch collision = matchCapsule(link->collision_array, centre, axis, half_length, radius);
    EXPECT_EQ(collision.cylinders, 1) << "link " << link_name << ": " << label
                                      << " needs one collision cylinder at " << vecString(centre);
    EXPECT_TRUE(collision.cylinder_ok) << "link " << link_name << ": " << label << " collision "
                                       << collision.detail;
    EXPECT_EQ(collision.end_spheres, 2)
        << "link " << link_name << ": " << label << " needs collision spheres at both ends";
    const CapsuleMatch visual = matchCapsule(link->visual_array, centre, axis, half_length, radius);
    EXPECT_EQ(visual.cylinders, 1) << "link " << link_name << ": " << label
                                   << " needs one visual cylinder at " << vecString(centre);
    EXPECT_TRUE(visual.cylinder_ok) << "link " << link_name << ": " << label << " visual " << visual.detail;
    EXPECT_EQ(visual.end_spheres, 2)
        << "link " << link_name << ": " << label << " needs visual spheres at both ends";
  }
  // Nothing extra in the URDF.
  for (const auto& entry : u.links_) {
    int cylinders = 0;
    for (const auto& collision : entry.second->collision_array) {
      if (collision && collision->geometry && collision->geometry->type == urdf::Geometry::CYLINDER) {
        ++cylinders;
      }
    }
    EXPECT_EQ(cylinders, cylinders_per_link[entry.first]) << "link " << entry.first << " collision cylinder count";
    EXPECT_EQ(entry.second->collision_array.size(), shapes_per_link[entry.first])
        << "link " << entry.first << " collision element count";
    EXPECT_EQ(entry.second->visual_array.size(), shapes_per_link[entry.first])
        << "link " << entry.first << " visual element count";
  }
}

}  // namespace model_agreement
