#include "engine/simulation/bullet_platform.hpp"

#include <btBulletDynamicsCommon.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/core/error.hpp"

namespace stewart {

namespace {

using Iso = Eigen::Isometry3d;

btVector3 bt(const Vec3& v) {
  return btVector3(v.x(), v.y(), v.z());
}
Vec3 eig(const btVector3& v) {
  return Vec3(v.x(), v.y(), v.z());
}
btTransform bt(const Iso& T) {
  const Mat3 R = T.linear();
  const btMatrix3x3 B(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
  return btTransform(B, bt(T.translation()));
}
Iso eig(const btTransform& T) {
  Iso out = Iso::Identity();
  const btMatrix3x3& B = T.getBasis();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.linear()(r, c) = B[r][c];
  out.translation() = eig(T.getOrigin());
  return out;
}

Iso frameOf(const Mat3& R, const Vec3& origin) {
  Iso T = Iso::Identity();
  T.linear() = R;
  T.translation() = origin;
  return T;
}

// A unit vector's completion to a right-handed frame whose z axis is `z`.
Mat3 frameWithZ(const Vec3& z) {
  const Vec3 helper = std::abs(z.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 x = (helper - helper.dot(z) * z).normalized();
  Mat3 R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

Mat3 rotX(double a) {
  return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix();
}
Mat3 rotY(double a) {
  return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix();
}

// Mass properties accumulated in one reference frame (inertia about the com).
struct MassProperties {
  double mass = 0.0;
  Vec3 com = Vec3::Zero();
  Mat3 inertia = Mat3::Zero();

  // Adds body b whose own frame sits at T (b's frame -> this reference frame).
  void add(const RigidBodyInertia& b, const Iso& T = Iso::Identity()) {
    if (b.mass <= 0.0 && b.inertia.isZero()) return;
    const Vec3 c_b = T * b.com;
    const Mat3 I_b = T.linear() * b.inertia * T.linear().transpose();
    const double m = mass + b.mass;
    const Vec3 c = m > 0.0 ? ((mass * com + b.mass * c_b) / m).eval() : com;
    auto shifted = [](double mi, const Vec3& d) {
      return (mi * (d.squaredNorm() * Mat3::Identity() - d * d.transpose())).eval();
    };
    inertia = inertia + shifted(mass, com - c) + I_b + shifted(b.mass, c_b - c);
    mass = m;
    com = c;
  }
};

// Bullet's view of a body: mass, principal moments and the principal frame
// (com at the origin) relative to the body's reference frame.
struct PrincipalBody {
  double mass = 0.0;
  Vec3 moments = Vec3::Zero();
  Iso com_frame = Iso::Identity();  // reference frame -> com frame
};

// Bullet needs a positive mass and positive principal moments (a zero moment
// would lock that rotation): a part the model leaves massless gets
// `fallback_mass`, and no moment falls below 1e-4 of the largest (nor below
// that of the mass at 0.1 % of the length scale), so a massless or
// point-like part stays a light, free body. Real parts are not changed.
PrincipalBody principal(const MassProperties& p, double fallback_mass, double length_scale) {
  PrincipalBody out;
  out.mass = p.mass > 0.0 ? p.mass : fallback_mass;
  Eigen::SelfAdjointEigenSolver<Mat3> solver(0.5 * (p.inertia + p.inertia.transpose()));
  Mat3 Q = solver.eigenvectors();
  if (Q.determinant() < 0.0) Q.col(2) *= -1.0;
  Vec3 moments = solver.eigenvalues();
  const double floor = std::max(1e-4 * moments.maxCoeff(), out.mass * 1e-6 * length_scale * length_scale);
  for (int k = 0; k < 3; ++k) moments[k] = std::max(moments[k], floor);
  out.moments = moments;
  out.com_frame = frameOf(Q, p.com);
  return out;
}

// The iterations of a step stop once no joint row changes its velocity by
// more than BulletSettings::residual_velocity characteristic lengths per
// second (angular rows: that number in rad/s); the default: On the moving hexapod 1e-4 takes 7 iterations
// a step and keeps the pose within 3e-8 m of the fully converged run; 1e-5
// takes 13 (3e-9 m), a fixed 10 iterations 3e-8 m with 20 times the loop
// drift (the first steps, before the warm start has the load, need more).
// Joint error reduction per step (Baumgarte). Bullet's 0.2 left 2.5 times the
// loop drift of 0.5 on a moving hexapod (0.49 against 0.19 um) with the same
// energy behaviour.
constexpr double kErp = 0.5;

// btGeneric6DofSpring2Constraint's locked axes correct with their own stop
// ERP (0.2 by default): the same as every other joint.
void setLockErp(btGeneric6DofSpring2Constraint& c) {
  for (int axis = 0; axis < 6; ++axis) c.setParam(BT_CONSTRAINT_STOP_ERP, kErp, axis);
}

double wrapToPi(double a) {
  return std::remainder(a, 2.0 * M_PI);
}

bool finiteVector(const btVector3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

// Bullet's sequential-impulse solver starts every joint row from zero impulse
// each step (it warm-starts contacts only), so a closed chain carrying a
// static load must rebuild the whole load from nothing in every step's few
// iterations and sags between steps. This solver seeds each joint row with
// the impulse it ended the previous step with (rows keyed by constraint and
// row index, clamped to the row's bounds), as contacts are seeded: the
// iterations then only correct the change, and the same iterations reach a
// much smaller residual.
class WarmStartedSolver : public btSequentialImpulseConstraintSolver {
 protected:
  btScalar solveGroupCacheFriendlySetup(btCollisionObject** bodies, int numBodies, btPersistentManifold** manifolds,
                                        int numManifolds, btTypedConstraint** constraints, int numConstraints,
                                        const btContactSolverInfo& info, btIDebugDraw* debugDrawer) override {
    const btScalar r = btSequentialImpulseConstraintSolver::solveGroupCacheFriendlySetup(
        bodies, numBodies, manifolds, numManifolds, constraints, numConstraints, info, debugDrawer);
    constraints_ = constraints;
    constraint_count_ = numConstraints;
    // convertJoints lays the rows out constraint by constraint, in this order.
    int row = 0;
    for (int i = 0; i < numConstraints; ++i) {
      const int rows = m_tmpConstraintSizesPool[i].m_numConstraintRows;
      const int id = constraints[i]->getUserConstraintId();
      if (id >= 0 && id < static_cast<int>(previous_.size()) && previous_[id].rows == rows) {
        for (int k = 0; k < rows; ++k) {
          btSolverConstraint& c = m_tmpSolverNonContactConstraintPool[row + k];
          const btScalar impulse = std::clamp(previous_[id].impulse[k], c.m_lowerLimit, c.m_upperLimit);
          if (impulse == 0.0 || !std::isfinite(impulse)) continue;
          c.m_appliedImpulse = impulse;
          btSolverBody& a = m_tmpSolverBodyPool[c.m_solverBodyIdA];
          btSolverBody& b = m_tmpSolverBodyPool[c.m_solverBodyIdB];
          a.internalApplyImpulse(c.m_contactNormal1 * a.internalGetInvMass(), c.m_angularComponentA, impulse);
          b.internalApplyImpulse(c.m_contactNormal2 * b.internalGetInvMass(), c.m_angularComponentB, impulse);
        }
      }
      row += rows;
    }
    return r;
  }

  btScalar solveGroupCacheFriendlyFinish(btCollisionObject** bodies, int numBodies,
                                         const btContactSolverInfo& info) override {
    int row = 0;
    for (int i = 0; i < constraint_count_; ++i) {
      const int rows = m_tmpConstraintSizesPool[i].m_numConstraintRows;
      const int id = constraints_[i]->getUserConstraintId();
      if (id >= 0) {
        if (id >= static_cast<int>(previous_.size())) previous_.resize(id + 1);
        Previous& p = previous_[id];
        p.rows = rows <= kMaxRows ? rows : -1;
        for (int k = 0; k < rows && k < kMaxRows; ++k)
          p.impulse[k] = m_tmpSolverNonContactConstraintPool[row + k].m_appliedImpulse;
      }
      row += rows;
    }
    return btSequentialImpulseConstraintSolver::solveGroupCacheFriendlyFinish(bodies, numBodies, info);
  }

 private:
  static constexpr int kMaxRows = 8;
  struct Previous {
    int rows = -1;
    btScalar impulse[kMaxRows] = {};
  };
  // Last step's row impulses by constraint (the user constraint id is the
  // constraint's index in the world's list).
  std::vector<Previous> previous_;
  btTypedConstraint** constraints_ = nullptr;  // of the group being solved
  int constraint_count_ = 0;
};

// btPoint2PointConstraint::buildJacobian fills Jacobian entries that only
// Bullet's obsolete solver path reads; the solver calls it for every joint
// every step. Skipped here (getInfo2 builds the rows).
class BallJoint : public btPoint2PointConstraint {
 public:
  using btPoint2PointConstraint::btPoint2PointConstraint;
  void buildJacobian() override {}
};

// A dynamics world without collision detection: the mechanism has no
// colliders, so the broadphase update, the narrow phase and the predictive
// (CCD) contacts are skipped, and so is the unconstrained transform
// prediction (only CCD and motion states read it; bodies have no damping).
class ConstraintOnlyWorld : public btDiscreteDynamicsWorld {
 public:
  using btDiscreteDynamicsWorld::btDiscreteDynamicsWorld;
  void performDiscreteCollisionDetection() override {}

 protected:
  void predictUnconstraintMotion(btScalar) override {}
  void createPredictiveContacts(btScalar) override {}
};

}  // namespace

struct BulletPlatform::World {
  // A body and where its Bullet (com, principal) frame sits in its reference frame.
  struct Body {
    std::unique_ptr<btRigidBody> rb;
    Iso com_frame = Iso::Identity();  // reference frame -> com frame
    Iso referenceFrame() const { return eig(rb->getCenterOfMassTransform()) * com_frame.inverse(); }
  };
  struct LegParts {
    Body lower;  // cylinder or crank
    Body upper;  // piston or rod
    // Joint points in the Bullet body frames (com frames).
    btVector3 lower_base_point;      // prismatic: base joint on the cylinder; rotary: pivot on the crank
    btVector3 lower_tip_point;       // rotary: crank tip on the crank
    btVector3 upper_lower_point;     // rotary: rod end at the crank tip
    btVector3 upper_platform_point;  // piston or rod end at the platform joint
    btVector3 platform_point;        // platform joint on the platform body
    btVector3 lower_axis_local;      // rotary: crank axis u x v; prismatic: leg axis (in the lower part's frame)
  };
  struct Axis {
    Body body;
    Body* parent = nullptr;
    btTransform joint_on_parent;  // unrotated joint frame in the parent's com frame
    btTransform joint_on_child;   // rotated joint frame in the child's com frame
    double unwrapped = 0.0;       // rad, relative to the parent
    double last_wrapped = 0.0;
    double reflected_inertia = 0.0;          // kg m^2: the drive's, in the body about the joint axis
    btVector3 parent_omega_before{0, 0, 0};  // the parent's angular velocity one step ago
  };

  Model model;
  BulletSettings settings;

  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btBroadphaseInterface> broadphase;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  std::unique_ptr<btDiscreteDynamicsWorld> world;
  std::unique_ptr<btEmptyShape> shape;

  Body base;
  Body platform;
  std::vector<LegParts> legs;
  std::vector<Axis> axes;
  std::vector<std::unique_ptr<btTypedConstraint>> constraints;
  btGeneric6DofSpring2Constraint* guidance = nullptr;

  double time_s = 0.0;
  bool diverged = false;

  World(const Model& m, const BulletSettings& s) : model(m), settings(s) {
    // No contacts ever: small pools instead of Bullet's 4096-entry ones
    // (which made constructing a world cost a millisecond).
    btDefaultCollisionConstructionInfo pools;
    pools.m_defaultMaxPersistentManifoldPoolSize = 16;
    pools.m_defaultMaxCollisionAlgorithmPoolSize = 16;
    collision_config = std::make_unique<btDefaultCollisionConfiguration>(pools);
    dispatcher = std::make_unique<btCollisionDispatcher>(collision_config.get());
    broadphase = std::make_unique<btDbvtBroadphase>();
    solver = std::make_unique<WarmStartedSolver>();
    world =
        std::make_unique<ConstraintOnlyWorld>(dispatcher.get(), broadphase.get(), solver.get(), collision_config.get());
    world->setGravity(bt(settings.gravity));
    btContactSolverInfo& info = world->getSolverInfo();
    // solver_iterations is the most a step may take (see residual_velocity):
    // with the warm start a step at rest needs one or two.
    info.m_numIterations = std::max(1, settings.solver_iterations);
    const double scale = model.characteristic_length > 0.0 ? model.characteristic_length : 1.0;
    info.m_leastSquaresResidualThreshold = std::pow(settings.residual_velocity * scale, 2);
    info.m_timeStep = settings.step_s;
    // Split impulse and the contact settings do not apply: there are no contacts.
    info.m_erp = kErp;
    shape = std::make_unique<btEmptyShape>();
  }

  ~World() {
    for (auto& c : constraints) world->removeConstraint(c.get());
    constraints.clear();
    for (int i = world->getNumCollisionObjects() - 1; i >= 0; --i)
      world->removeCollisionObject(world->getCollisionObjectArray()[i]);
  }

  // Creates a body whose reference frame is at `reference` (base frame) with
  // the given mass properties (in the reference frame).
  Body makeBody(const MassProperties& p, const Iso& reference, double fallback_mass, double length_scale) {
    const PrincipalBody pb = principal(p, fallback_mass, length_scale);
    Body b;
    b.com_frame = pb.com_frame;
    btRigidBody::btRigidBodyConstructionInfo ci(pb.mass, nullptr, shape.get(), bt(pb.moments));
    ci.m_startWorldTransform = bt(reference * pb.com_frame);
    ci.m_linearDamping = 0.0;
    ci.m_angularDamping = 0.0;
    ci.m_friction = 0.0;
    ci.m_linearSleepingThreshold = 0.0;
    ci.m_angularSleepingThreshold = 0.0;
    b.rb = std::make_unique<btRigidBody>(ci);
    b.rb->setActivationState(DISABLE_DEACTIVATION);
    // No colliders: group and mask 0 keep the body out of every pair.
    world->addRigidBody(b.rb.get(), 0, 0);
    return b;
  }

  template <typename C>
  C* add(std::unique_ptr<C> c) {
    C* raw = c.get();
    raw->setUserConstraintId(static_cast<int>(constraints.size()));
    world->addConstraint(raw, true);
    constraints.push_back(std::move(c));
    return raw;
  }

  // Sets a body's velocity from the velocity of its reference-frame origin
  // `v_origin` and its angular velocity `w` (base frame).
  static void setVelocity(Body& b, const Vec3& v_origin, const Vec3& w) {
    const Iso ref = b.referenceFrame();
    const Vec3 com = eig(b.rb->getCenterOfMassPosition());
    b.rb->setLinearVelocity(bt(v_origin + w.cross(com - ref.translation())));
    b.rb->setAngularVelocity(bt(w));
  }

  static Vec3 pointVelocity(const btRigidBody& rb, const btVector3& local) {
    const btVector3 r = rb.getCenterOfMassTransform().getBasis() * local;
    return eig(rb.getLinearVelocity() + rb.getAngularVelocity().cross(r));
  }
  static Vec3 point(const btRigidBody& rb, const btVector3& local) {
    return eig(rb.getCenterOfMassTransform() * local);
  }

  void build(const Pose& pose, const std::vector<double>& axis_angles_in, const Twist& twist);
  void buildPrismaticLeg(int i, const Pose& pose, double q, const Twist& twist, double fallback_mass, double scale);
  void buildRotaryLeg(int i, const Pose& pose, double q, double qdot, const Twist& twist, double fallback_mass,
                      double scale);
  void buildSerialAxes(const Pose& pose, const std::vector<double>& angles, const Twist& twist, double fallback_mass,
                       double scale);
  double axisAngleWrapped(const Axis& a) const;
  bool allFinite() const;
};

void BulletPlatform::World::build(const Pose& pose, const std::vector<double>& axis_angles_in, const Twist& twist) {
  const int n = model.legCount();
  VecN q;
  if (!actuatorCoordinates(model, pose, q)) throw InputError("Bullet world: a leg cannot close at the initial pose");
  static const char* const kCoordinate[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (int c = 0; c < 6; ++c)
    if (!model.free_coordinates[c] && std::abs(pose[c]) > 1e-9)
      throw InputError(std::string("Bullet world: the guidance holds ") + kCoordinate[c] +
                       " at 0, but the initial pose has " + kCoordinate[c] + " = " + std::to_string(pose[c]));
  VecN qd(n), qdd(n);
  if (model.isRotary() && !actuatorMotion(model, pose, twist, Twist::Zero(), q, qd, qdd))
    throw InputError("Bullet world: the initial pose is at a serial singularity of a leg");

  const double scale = model.characteristic_length > 0.0 ? model.characteristic_length : 1.0;
  // The platform and payload as one body.
  MassProperties platform_mass;
  platform_mass.add(model.platform);
  platform_mass.add(model.payload);
  double leg_mass = 0.0;
  for (const LegInertia& li : model.leg_inertia) leg_mass += li.lower_mass + li.upper_mass;
  const double reference_mass = platform_mass.mass > 0.0 ? platform_mass.mass : (leg_mass > 0.0 ? leg_mass : 1.0);
  // What a part the model leaves massless weighs in Bullet (see principal()).
  const double fallback_mass = 1e-3 * reference_mass;

  // Static base.
  {
    btRigidBody::btRigidBodyConstructionInfo ci(0.0, nullptr, shape.get(), btVector3(0, 0, 0));
    base.rb = std::make_unique<btRigidBody>(ci);
    world->addRigidBody(base.rb.get(), 0, 0);
  }

  const Iso T_platform = transformOf(pose);
  platform = makeBody(platform_mass, T_platform, reference_mass, scale);
  setVelocity(platform, twist.head<3>(), twist.tail<3>());

  legs.resize(n);
  for (int i = 0; i < n; ++i) {
    if (model.isRotary())
      buildRotaryLeg(i, pose, q[i], qd[i], twist, fallback_mass, scale);
    else
      buildPrismaticLeg(i, pose, q[i], twist, fallback_mass, scale);
  }

  if (!model.serial_axes.empty()) {
    std::vector<double> angles = axis_angles_in;
    angles.resize(model.serial_axes.size(), 0.0);
    buildSerialAxes(pose, angles, twist, fallback_mass, scale);
  }

  // Guidance for coordinates the mechanism does not own (the lift: x, y, yaw).
  bool any_fixed = false;
  for (bool f : model.free_coordinates) any_fixed = any_fixed || !f;
  if (any_fixed) {
    // Bullet's RO_XYZ decomposes the relative rotation as Rz Ry Rx with the z
    // angle first (its matrixToEulerXYZ reads the matrix transposed): exactly
    // R = Rz(yaw) Ry(pitch) Rx(roll), so locking its z angle holds our yaw
    // (RO_ZYX would lock another angle: tested). The angles come out
    // negated, which does not matter for a lock at 0. A locked roll or pitch
    // would be Bullet's angle of the same order, which is ours too.
    const btTransform frame_in_base = btTransform::getIdentity();
    const btTransform frame_in_platform = bt(platform.com_frame.inverse());
    auto g = std::make_unique<btGeneric6DofSpring2Constraint>(*base.rb, *platform.rb, frame_in_base, frame_in_platform,
                                                              RO_XYZ);
    btVector3 lin_lo(0, 0, 0), lin_hi(0, 0, 0), ang_lo(0, 0, 0), ang_hi(0, 0, 0);
    for (int c = 0; c < 3; ++c) {
      if (model.free_coordinates[c]) lin_lo[c] = 1.0, lin_hi[c] = -1.0;  // lower > upper: free
      if (model.free_coordinates[3 + c]) ang_lo[c] = 1.0, ang_hi[c] = -1.0;
    }
    g->setLinearLowerLimit(lin_lo);
    g->setLinearUpperLimit(lin_hi);
    g->setAngularLowerLimit(ang_lo);
    g->setAngularUpperLimit(ang_hi);
    setLockErp(*g);
    guidance = add(std::move(g));
  }
}

void BulletPlatform::World::buildPrismaticLeg(int i, const Pose& pose, double q, const Twist& twist,
                                              double fallback_mass, double scale) {
  const Leg& leg = model.legs[i];
  const LegInertia& li = model.leg_inertia[i];
  const Mat3 R = rotationOf(pose);
  const Vec3 rp = R * leg.platform;
  const Vec3 P = pose.head<3>() + rp;
  const Vec3 u = (P - leg.base) / q;

  // Universal joint: frame A on the base with z along the leg at home; the
  // cylinder's frame B turned from A by Ry(-beta) Rx(-alpha) (Bullet's RO_XYZ
  // with its z angle locked: a Cardan joint, y on the base, x on the leg).
  const Vec3 P_home = model.home.head<3>() + rotationOf(model.home) * leg.platform;
  const Mat3 R_A = frameWithZ((P_home - leg.base).normalized());
  const Vec3 w_in_A = R_A.transpose() * u;
  const double alpha = std::asin(std::clamp(w_in_A.y(), -1.0, 1.0));
  const double beta = std::atan2(-w_in_A.x(), w_in_A.z());
  const Mat3 R_leg = R_A * rotY(-beta) * rotX(-alpha);  // z along the leg

  // Cylinder: reference frame at the base joint, z along the leg.
  MassProperties cyl;
  cyl.mass = li.lower_mass;
  cyl.com = Vec3(0, 0, li.lower_com_distance);
  cyl.inertia = Vec3(li.lower_inertia, li.lower_inertia, 0.01 * li.lower_inertia).asDiagonal();
  // Piston: reference frame at the platform joint, z along the leg.
  MassProperties pis;
  pis.mass = li.upper_mass;
  pis.com = Vec3(0, 0, -li.upper_com_distance);
  pis.inertia = Vec3(li.upper_inertia, li.upper_inertia, 0.01 * li.upper_inertia).asDiagonal();

  LegParts& parts = legs[i];
  parts.lower = makeBody(cyl, frameOf(R_leg, leg.base), fallback_mass, scale);
  parts.upper = makeBody(pis, frameOf(R_leg, P), fallback_mass, scale);
  const Iso cyl_ref_in_com = parts.lower.com_frame.inverse();
  const Iso pis_ref_in_com = parts.upper.com_frame.inverse();
  parts.lower_base_point = bt(cyl_ref_in_com.translation());
  parts.upper_platform_point = bt(pis_ref_in_com.translation());
  parts.platform_point = bt(platform.com_frame.inverse() * leg.platform);
  parts.lower_axis_local = bt(cyl_ref_in_com.linear() * Vec3::UnitZ());

  // Velocities: the leg turns so that its tip follows P_dot; under the Cardan
  // joint its angular velocity lies in span(y_A, x_B), which adds a small spin
  // about the leg away from home (none at home, where both axes are normal to it).
  const Vec3 P_dot = twist.head<3>() + twist.tail<3>().cross(rp);
  const Vec3 u_dot = (P_dot - u * u.dot(P_dot)) / q;
  const Vec3 yA = R_A.col(1), xB = R_leg.col(0);
  Eigen::Matrix<double, 3, 2> M;
  M.col(0) = yA.cross(u);
  M.col(1) = xB.cross(u);
  const Eigen::Vector2d ab = M.colPivHouseholderQr().solve(u_dot);
  const Vec3 w_leg = ab[0] * yA + ab[1] * xB;
  setVelocity(parts.lower, Vec3::Zero(), w_leg);
  setVelocity(parts.upper, P_dot, w_leg);

  // Joints.
  const btTransform ujoint_in_base = bt(frameOf(R_A, leg.base));
  const btTransform ujoint_in_cyl = bt(cyl_ref_in_com);
  auto uj = std::make_unique<btGeneric6DofSpring2Constraint>(*base.rb, *parts.lower.rb, ujoint_in_base, ujoint_in_cyl,
                                                             RO_XYZ);
  uj->setLinearLowerLimit(btVector3(0, 0, 0));
  uj->setLinearUpperLimit(btVector3(0, 0, 0));
  uj->setAngularLowerLimit(btVector3(1, 1, 0));  // x, y free (lower > upper), z (twist) locked
  uj->setAngularUpperLimit(btVector3(-1, -1, 0));
  setLockErp(*uj);
  add(std::move(uj));

  // Slider along the leg: Bullet slides along the frames' x axis, so the
  // frames map x to the leg (z of the reference frames). Its position is then
  // the leg length itself, and the stroke limits are the end stops.
  const Iso x_to_z = frameOf(rotY(-M_PI / 2), Vec3::Zero());
  auto sl = std::make_unique<btSliderConstraint>(*parts.lower.rb, *parts.upper.rb, bt(cyl_ref_in_com * x_to_z),
                                                 bt(pis_ref_in_com * x_to_z), true);
  const ActuatorLimits& lim = model.actuator_limits[i];
  if (settings.end_stops) {
    sl->setLowerLinLimit(lim.min);
    sl->setUpperLinLimit(lim.max);
  } else {
    sl->setLowerLinLimit(1.0);
    sl->setUpperLinLimit(-1.0);
  }
  sl->setLowerAngLimit(0.0);
  sl->setUpperAngLimit(0.0);
  add(std::move(sl));

  add(std::make_unique<BallJoint>(*parts.upper.rb, *platform.rb, parts.upper_platform_point, parts.platform_point));
}

void BulletPlatform::World::buildRotaryLeg(int i, const Pose& pose, double q, double qdot, const Twist& twist,
                                           double fallback_mass, double scale) {
  const Leg& leg = model.legs[i];
  const LegInertia& li = model.leg_inertia[i];
  const Vec3 axis = leg.crank_u.cross(leg.crank_v);
  const Vec3 c_dir = std::cos(q) * leg.crank_u + std::sin(q) * leg.crank_v;
  Mat3 R_crank;
  R_crank.col(0) = c_dir;
  R_crank.col(1) = axis.cross(c_dir);
  R_crank.col(2) = axis;

  const Mat3 R = rotationOf(pose);
  const Vec3 rp = R * leg.platform;
  const Vec3 P = pose.head<3>() + rp;
  const Vec3 C = crankTip(leg, q);
  const Vec3 e = (P - C) / leg.rod_length;

  // Crank: reference frame at the pivot, x along the crank, z along u x v.
  MassProperties crank;
  crank.mass = li.lower_mass;
  crank.com = Vec3(li.lower_com_distance, 0, 0);
  crank.inertia = Vec3(0.01 * li.lower_inertia, li.lower_inertia, li.lower_inertia + li.drive_inertia).asDiagonal();
  // Rod: reference frame at the platform joint, z along the rod (crank tip to platform).
  MassProperties rod;
  rod.mass = li.upper_mass;
  rod.com = Vec3(0, 0, -li.upper_com_distance);
  rod.inertia = Vec3(li.upper_inertia, li.upper_inertia, 0.01 * li.upper_inertia).asDiagonal();

  LegParts& parts = legs[i];
  parts.lower = makeBody(crank, frameOf(R_crank, leg.base), fallback_mass, scale);
  parts.upper = makeBody(rod, frameOf(frameWithZ(e), P), fallback_mass, scale);
  const Iso crank_ref_in_com = parts.lower.com_frame.inverse();
  const Iso rod_ref_in_com = parts.upper.com_frame.inverse();
  parts.lower_base_point = bt(crank_ref_in_com.translation());
  parts.lower_tip_point = bt(crank_ref_in_com * Vec3(leg.crank_length, 0, 0));
  parts.lower_axis_local = bt(crank_ref_in_com.linear() * Vec3::UnitZ());
  parts.upper_lower_point = bt(rod_ref_in_com * Vec3(0, 0, -leg.rod_length));
  parts.upper_platform_point = bt(rod_ref_in_com.translation());
  parts.platform_point = bt(platform.com_frame.inverse() * leg.platform);

  // Velocities: crank at qdot; the rod from its two end velocities (no spin).
  const Vec3 w_crank = qdot * axis;
  setVelocity(parts.lower, Vec3::Zero(), w_crank);
  const Vec3 P_dot = twist.head<3>() + twist.tail<3>().cross(rp);
  const Vec3 C_dot = w_crank.cross(C - leg.base);
  const Vec3 w_rod = e.cross(P_dot - C_dot) / leg.rod_length;
  setVelocity(parts.upper, P_dot, w_rod);

  // Hinge to the base: frame A on the crank (x along the crank), frame B on the
  // base (u, v, u x v). Bullet's hinge angle is then the crank angle q.
  Mat3 R_uvw;
  R_uvw.col(0) = leg.crank_u;
  R_uvw.col(1) = leg.crank_v;
  R_uvw.col(2) = axis;
  auto hinge = std::make_unique<btHingeConstraint>(*parts.lower.rb, *base.rb, bt(crank_ref_in_com),
                                                   bt(frameOf(R_uvw, leg.base)), false);
  if (settings.end_stops) {
    const ActuatorLimits& lim = model.actuator_limits[i];
    // No bounce (relaxation 0): an end stop takes the energy.
    hinge->setLimit(lim.min, lim.max, 0.9, 0.3, 0.0);
  }
  add(std::move(hinge));

  add(std::make_unique<BallJoint>(*parts.lower.rb, *parts.upper.rb, parts.lower_tip_point, parts.upper_lower_point));
  add(std::make_unique<BallJoint>(*parts.upper.rb, *platform.rb, parts.upper_platform_point, parts.platform_point));
}

void BulletPlatform::World::buildSerialAxes(const Pose& pose, const std::vector<double>& angles, const Twist& twist,
                                            double fallback_mass, double scale) {
  const int count = static_cast<int>(model.serial_axes.size());
  axes.resize(count);
  for (int k = 0; k < count; ++k) {
    const SerialAxis& sa = model.serial_axes[k];
    MassProperties mp;
    mp.add(sa.moving);
    if (k == count - 1) mp.add(model.cabin);
    // The drive's rotor and gear, reflected to the axis side, turn with the
    // axis: added as inertia about the joint axis (a massless term, the same
    // about any point of the axis). That inertia would answer the axis's
    // absolute acceleration; the drive's answers the acceleration relative
    // to the parent (N^2 J qdd, as in the inverse dynamics), so step() adds
    // the difference, the reflected inertia times the parent's angular
    // acceleration about the axis, as a torque between the two.
    mp.inertia += sa.reflectedInertia() * Vec3::UnitZ() * Vec3::UnitZ().transpose();
    const Iso J = serialAxisFrame(model, pose, angles, k);
    Axis& a = axes[k];
    a.body = makeBody(mp, J, fallback_mass, scale);
    a.parent = k == 0 ? &platform : &axes[k - 1].body;
    a.joint_on_parent = bt(a.parent->com_frame.inverse() * sa.frame_on_parent);
    a.joint_on_child = bt(a.body.com_frame.inverse());
    a.unwrapped = angles[k];
    a.last_wrapped = wrapToPi(angles[k]);
    a.reflected_inertia = sa.reflectedInertia();
    // At rest relative to the platform: the platform's rigid motion.
    const Vec3 w = twist.tail<3>();
    const Vec3 v_origin = twist.head<3>() + w.cross(J.translation() - pose.head<3>());
    setVelocity(a.body, v_origin, w);
    a.parent_omega_before = a.parent->rb->getAngularVelocity();

    // Hinge: A = child (rotated joint frame), B = parent (unrotated joint
    // frame); Bullet's hinge angle is then the axis angle.
    auto hinge =
        std::make_unique<btHingeConstraint>(*a.body.rb, *a.parent->rb, a.joint_on_child, a.joint_on_parent, false);
    if (!sa.endless && settings.end_stops) hinge->setLimit(sa.min, sa.max, 0.9, 0.3, 0.0);
    add(std::move(hinge));
  }
}

double BulletPlatform::World::axisAngleWrapped(const Axis& a) const {
  const btMatrix3x3 Rp = (a.parent->rb->getCenterOfMassTransform() * a.joint_on_parent).getBasis();
  const btMatrix3x3 Rc = (a.body.rb->getCenterOfMassTransform() * a.joint_on_child).getBasis();
  const btMatrix3x3 rel = Rp.transpose() * Rc;
  return std::atan2(rel[1][0], rel[0][0]);
}

bool BulletPlatform::World::allFinite() const {
  const btCollisionObjectArray& objects = world->getCollisionObjectArray();
  for (int i = 0; i < objects.size(); ++i) {
    const btRigidBody* rb = btRigidBody::upcast(objects[i]);
    if (!rb) continue;
    const btTransform& T = rb->getCenterOfMassTransform();
    if (!finiteVector(T.getOrigin()) || !finiteVector(T.getBasis()[0]) || !finiteVector(T.getBasis()[1]) ||
        !finiteVector(T.getBasis()[2]) || !finiteVector(rb->getLinearVelocity()) ||
        !finiteVector(rb->getAngularVelocity()))
      return false;
  }
  return true;
}

BulletPlatform::BulletPlatform(const Model& model, const Pose& pose, const BulletSettings& settings,
                               const std::vector<double>& axis_angles, const Twist& twist)
    : world_(std::make_unique<World>(model, settings)) {
  if (!(settings.step_s > 0.0) || !std::isfinite(settings.step_s))
    throw InputError("Bullet world: the step must be a positive number of seconds");
  world_->build(pose, axis_angles, twist);
}

BulletPlatform::~BulletPlatform() = default;

const BulletSettings& BulletPlatform::settings() const {
  return world_->settings;
}

void BulletPlatform::step(const VecN& efforts, const std::vector<double>& axis_torques) {
  World& w = *world_;
  const int n = w.model.legCount();
  if (efforts.size() != n)
    throw std::invalid_argument("BulletPlatform::step: " + std::to_string(efforts.size()) + " efforts for " +
                                std::to_string(n) + " actuators");
  if (!axis_torques.empty() && axis_torques.size() != w.axes.size())
    throw std::invalid_argument("BulletPlatform::step: " + std::to_string(axis_torques.size()) + " axis torques for " +
                                std::to_string(w.axes.size()) + " serial axes");
  const double dt = w.settings.step_s;
  w.time_s += dt;
  if (w.diverged) return;
  bool finite_input = efforts.allFinite();
  for (double t : axis_torques) finite_input = finite_input && std::isfinite(t);
  if (!finite_input) {
    w.diverged = true;  // a NaN would only spread through the world
    return;
  }

  for (int i = 0; i < n; ++i) {
    World::LegParts& p = w.legs[i];
    if (w.model.isRotary()) {
      const btVector3 axis = p.lower.rb->getCenterOfMassTransform().getBasis() * p.lower_axis_local;
      p.lower.rb->applyTorque(efforts[i] * axis);
    } else {
      const btVector3 top = p.upper.rb->getCenterOfMassTransform() * p.upper_platform_point;
      const btVector3 bottom = p.lower.rb->getCenterOfMassTransform() * p.lower_base_point;
      const btVector3 d = top - bottom;
      const btScalar len = d.length();
      if (len > 0.0) {
        const btVector3 f = (efforts[i] / len) * d;
        p.upper.rb->applyCentralForce(f);
        p.lower.rb->applyCentralForce(-f);
      }
    }
  }
  for (std::size_t k = 0; k < w.axes.size(); ++k) {
    World::Axis& a = w.axes[k];
    const btVector3 axis = (a.body.rb->getCenterOfMassTransform() * a.joint_on_child).getBasis().getColumn(2);
    // The reflected inertia answers the relative acceleration only: the
    // parent's angular acceleration over the last step (explicit, one step
    // behind; the parent's inertia is far larger than the drive's).
    const btVector3 parent_alpha = (a.parent->rb->getAngularVelocity() - a.parent_omega_before) / dt;
    const double torque =
        (k < axis_torques.size() ? axis_torques[k] : 0.0) + a.reflected_inertia * parent_alpha.dot(axis);
    a.body.rb->applyTorque(torque * axis);
    a.parent->rb->applyTorque(-torque * axis);
    a.parent_omega_before = a.parent->rb->getAngularVelocity();
  }

  w.world->stepSimulation(dt, 1, dt);

  if (!w.allFinite()) {
    w.diverged = true;
    return;
  }
  for (World::Axis& a : w.axes) {
    const double now = w.axisAngleWrapped(a);
    a.unwrapped += wrapToPi(now - a.last_wrapped);
    a.last_wrapped = now;
  }
}

PlatformPhysicsState BulletPlatform::state() const {
  const World& w = *world_;
  PlatformPhysicsState s;
  s.time_s = w.time_s;
  const int n = w.model.legCount();
  s.actuator_positions.resize(n);
  s.actuator_velocities.resize(n);
  s.axis_angles.resize(w.axes.size());
  s.axis_velocities.resize(w.axes.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (w.diverged || !w.allFinite()) {
    s.finite = false;
    s.pose.setConstant(nan);
    s.twist.setConstant(nan);
    s.actuator_positions.setConstant(nan);
    s.actuator_velocities.setConstant(nan);
    std::fill(s.axis_angles.begin(), s.axis_angles.end(), nan);
    std::fill(s.axis_velocities.begin(), s.axis_velocities.end(), nan);
    s.loop_drift_m = s.kinetic_energy = s.potential_energy = nan;
    return s;
  }

  const btRigidBody& prb = *w.platform.rb;
  const Iso T_platform = w.platform.referenceFrame();
  s.pose = poseFromTransform(T_platform);
  const Vec3 omega = eig(prb.getAngularVelocity());
  const Vec3 v_origin =
      eig(prb.getLinearVelocity()) + omega.cross(T_platform.translation() - eig(prb.getCenterOfMassPosition()));
  s.twist << v_origin, omega;

  double drift = 0.0;
  auto gap = [&drift](const Vec3& a, const Vec3& b) { drift = std::max(drift, (a - b).norm()); };
  for (int i = 0; i < n; ++i) {
    const World::LegParts& p = w.legs[i];
    const Leg& leg = w.model.legs[i];
    const btRigidBody& lo = *p.lower.rb;
    const btRigidBody& up = *p.upper.rb;
    const Vec3 platform_joint = World::point(prb, p.platform_point);
    const Vec3 upper_top = World::point(up, p.upper_platform_point);
    const Vec3 lower_base = World::point(lo, p.lower_base_point);
    gap(lower_base, leg.base);
    gap(upper_top, platform_joint);
    if (w.model.isRotary()) {
      const Vec3 c = eig(lo.getCenterOfMassTransform().getBasis() * (p.lower_tip_point - p.lower_base_point));
      s.actuator_positions[i] = std::atan2(c.dot(leg.crank_v), c.dot(leg.crank_u));
      s.actuator_velocities[i] = eig(lo.getAngularVelocity()).dot(leg.crank_u.cross(leg.crank_v));
      gap(World::point(lo, p.lower_tip_point), World::point(up, p.upper_lower_point));
    } else {
      const Vec3 d = upper_top - lower_base;
      const double len = d.norm();
      const Vec3 u = d / len;
      s.actuator_positions[i] = len;
      s.actuator_velocities[i] =
          (World::pointVelocity(up, p.upper_platform_point) - World::pointVelocity(lo, p.lower_base_point)).dot(u);
      // Slider: how far the piston's joint point sits off the cylinder's axis.
      const Vec3 cyl_axis = eig(lo.getCenterOfMassTransform().getBasis() * p.lower_axis_local);
      const Vec3 off = d - cyl_axis * cyl_axis.dot(d);
      drift = std::max(drift, off.norm());
    }
  }
  for (std::size_t k = 0; k < w.axes.size(); ++k) {
    const World::Axis& a = w.axes[k];
    s.axis_angles[k] = a.unwrapped;
    const btTransform Jc = a.body.rb->getCenterOfMassTransform() * a.joint_on_child;
    const btTransform Jp = a.parent->rb->getCenterOfMassTransform() * a.joint_on_parent;
    const Vec3 axis = eig(Jc.getBasis().getColumn(2));
    s.axis_velocities[k] = (eig(a.body.rb->getAngularVelocity()) - eig(a.parent->rb->getAngularVelocity())).dot(axis);
    gap(eig(Jc.getOrigin()), eig(Jp.getOrigin()));
  }
  if (w.guidance) {
    for (int c = 0; c < 3; ++c)
      if (!w.model.free_coordinates[c]) drift = std::max(drift, std::abs(T_platform.translation()[c]));
  }
  s.loop_drift_m = drift;

  const btCollisionObjectArray& objects = w.world->getCollisionObjectArray();
  const Vec3 g = w.settings.gravity;
  for (int i = 0; i < objects.size(); ++i) {
    const btRigidBody* rb = btRigidBody::upcast(objects[i]);
    if (!rb || rb->getInvMass() == 0.0) continue;
    const double m = 1.0 / rb->getInvMass();
    const Vec3 v = eig(rb->getLinearVelocity());
    // Rotation: sum of principal moments times the squared body-frame rates.
    const btVector3 w_body = rb->getCenterOfMassTransform().getBasis().transpose() * rb->getAngularVelocity();
    const btVector3 I = rb->getLocalInertia();
    const double rot =
        I.x() * w_body.x() * w_body.x() + I.y() * w_body.y() * w_body.y() + I.z() * w_body.z() * w_body.z();
    s.kinetic_energy += 0.5 * m * v.squaredNorm() + 0.5 * rot;
    s.potential_energy -= m * g.dot(eig(rb->getCenterOfMassPosition()));
  }
  s.finite = std::isfinite(s.kinetic_energy) && s.pose.allFinite();
  return s;
}

}  // namespace stewart
