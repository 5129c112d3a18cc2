#include "engine/optimization/worst_case_problem.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <unsupported/Eigen/AutoDiff>
#include <utility>

#include "engine/dynamics/leg_dynamics.hpp"
#include "engine/kinematics/kinematics.hpp"
#include "engine/optimization/pose_derivatives.hpp"
#include "engine/optimization/worst_case_eval.hpp"

namespace stewart::optimization_detail {
namespace {

using AD18 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 18, 1>>;
// Pose coordinates, their rates and accelerations (18), then angle, rate and
// acceleration of up to two serial axes.
constexpr int kValueDerivatives = 24;
using AD24 = Eigen::AutoDiffScalar<Eigen::Matrix<double, kValueDerivatives, 1>>;

// The pose rates P = (p, p', p'') from the legs' rates at pose p by two
// linear solves (lu: of d q / d p there), d G / d P of the leg motion
// L = (q, q', q'') = G(P) (legMotionT), and the platform's motion as a
// function of P (AutoDiff by P).
struct PoseRates {
  Vec6 pd, pdd;
  Eigen::Matrix<double, 18, 18> dG;
  ChainPlatformMotion<AD18> motion;
};

PoseRates poseRates(const Model& model, const Pose& p, const Eigen::PartialPivLU<Mat6>& lu, const Eigen::VectorXd& qd,
                    const Eigen::VectorXd& qdd) {
  PoseRates r;
  r.pd = lu.solve(Vec6(qd.head<6>()));
  Vec6 q0, qd0, bias;
  legMotionT<double>(model, chainPlatformMotionFromPoseRates<double>(p, r.pd, Vec6::Zero()), q0, qd0, bias);
  r.pdd = lu.solve(Vec6(qdd.head<6>() - bias));
  Vec6T<AD18> pa, pda, pdda, qa, qda, qdda;
  for (int c = 0; c < 6; ++c) {
    pa[c] = AD18(p[c], 18, c);
    pda[c] = AD18(r.pd[c], 18, 6 + c);
    pdda[c] = AD18(r.pdd[c], 18, 12 + c);
  }
  r.motion = chainPlatformMotionFromPoseRates<AD18>(pa, pda, pdda);
  legMotionT<AD18>(model, r.motion, qa, qda, qdda);
  for (int i = 0; i < 6; ++i) {
    r.dG.row(i) = qa[i].derivatives().transpose();
    r.dG.row(6 + i) = qda[i].derivatives().transpose();
    r.dG.row(12 + i) = qdda[i].derivatives().transpose();
  }
  return r;
}

// The platform's twist and twist derivative (v, w, a, alpha) and their
// derivatives by the legs' (q, q', q''): d y / d L = (d y / d P) (d G / d P)^-1.
void motionAndDerivatives(const PoseRates& r, Eigen::Matrix<double, 12, 1>& motion,
                          Eigen::Matrix<double, 12, 18>& motion_by_legs) {
  const ChainPlatformMotion<AD18>& m = r.motion;
  Eigen::Matrix<double, 12, 18> by_pose;
  for (int c = 0; c < 3; ++c) {
    const AD18* parts[4] = {&m.velocity[c], &m.angular_velocity[c], &m.acceleration[c], &m.angular_acceleration[c]};
    for (int k = 0; k < 4; ++k) {
      const int row = (k / 2) * 6 + (k % 2) * 3 + c;  // v, w, then a, alpha
      motion[row] = parts[k]->value();
      by_pose.row(row) = parts[k]->derivatives().transpose();
    }
  }
  motion_by_legs = r.dG.transpose().partialPivLu().solve(by_pose.transpose()).transpose();
}

// The platform's motion from pose coordinates P = (p, p', p'') and the axes'
// angles, rates and accelerations (motors leg_count.. of q, qd, qdd) as
// AutoDiff variables: P is 0..17, axis k's (angle, rate, acceleration) 18 + 3 k.
struct ChainInputs {
  ChainPlatformMotion<AD24> platform;
  std::vector<AD24> angle, rate, acceleration;
};

ChainInputs chainInputs(const Vec6& p, const Vec6& pd, const Vec6& pdd, const Eigen::VectorXd& q,
                        const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd, int leg_count, int axes) {
  Vec6T<AD24> pa, pda, pdda;
  for (int c = 0; c < 6; ++c) {
    pa[c] = AD24(p[c], kValueDerivatives, c);
    pda[c] = AD24(pd[c], kValueDerivatives, 6 + c);
    pdda[c] = AD24(pdd[c], kValueDerivatives, 12 + c);
  }
  ChainInputs in;
  in.platform = chainPlatformMotionFromPoseRates<AD24>(pa, pda, pdda);
  for (int k = 0; k < axes; ++k) {
    const int m = leg_count + k;
    in.angle.push_back(AD24(q[m], kValueDerivatives, 18 + 3 * k));
    in.rate.push_back(AD24(qd[m], kValueDerivatives, 19 + 3 * k));
    in.acceleration.push_back(AD24(qdd[m], kValueDerivatives, 20 + 3 * k));
  }
  return in;
}

SerialChainResult<AD24> chainDynamics(const Model& model, const ChainInputs& in, const Vec3& gravity) {
  return serialChainDynamics<AD24>(model.serial_axes, model.cabin, in.platform, in.angle, in.rate, in.acceleration,
                                   gravity);
}

// The legs' forces f = J^-T F (leg_dynamics.hpp's generalised force F with
// the legs' masses; 6-UPS: J's rows are [u_i, (R p_i) x u_i]) and their
// derivatives by the 24 variables of chainInputs: df = J^-T (dF - dJ^T f).
struct LegForces {
  Vec6 value;
  Eigen::Matrix<double, 6, kValueDerivatives> derivatives;
};

LegForces legForces(const Model& model, const ChainInputs& in, const SerialChainResult<AD24>& chain,
                    const Vec3& gravity) {
  static const LegInertia kMassless{};
  std::array<leg_dynamics::LegMotion<AD24>, 6> legs;
  std::array<leg_dynamics::LegLoad<AD24>, 6> loads;
  Vec6T<AD24> direct;
  const AD24 unused(0.0);  // the actuator coordinate: rotary legs only
  for (int i = 0; i < 6; ++i) {
    const LegInertia& li = i < static_cast<int>(model.leg_inertia.size()) ? model.leg_inertia[i] : kMassless;
    legs[i] = leg_dynamics::legMotion<AD24>(model, i, li, in.platform, unused, unused, unused);
  }
  const Vec3T<AD24> g = detail::toScalar<AD24>(gravity);
  const Vec6T<AD24> F =
      leg_dynamics::generalisedLegForce(model, in.platform, chain.on_platform, g, legs, loads, direct);
  Eigen::Matrix<AD24, 6, 6> A;  // J^T
  for (int i = 0; i < 6; ++i) {
    A.block<3, 1>(0, i) = legs[i].u;
    A.block<3, 1>(3, i) = legs[i].rp.cross(legs[i].u);
  }
  Mat6 A_value;
  Vec6 F_value;
  for (int r = 0; r < 6; ++r) {
    F_value[r] = F[r].value();
    for (int c = 0; c < 6; ++c) A_value(r, c) = A(r, c).value();
  }
  const Eigen::PartialPivLU<Mat6> lu(A_value);
  LegForces out;
  out.value = lu.solve(F_value);
  Eigen::Matrix<double, 6, kValueDerivatives> rhs;
  for (int r = 0; r < 6; ++r) {
    rhs.row(r) = F[r].derivatives().transpose();
    for (int c = 0; c < 6; ++c) rhs.row(r) -= out.value[c] * A(r, c).derivatives().transpose();
  }
  out.derivatives = lu.solve(rhs);
  return out;
}

// The legs' forces at pose p moving as `rates` with the axes' motion in q,
// qd, qdd, and their derivatives: by the legs' motion L through P
// (d f / d L = (d f / d P) (d G / d P)^-1) and by the axes directly.
struct LegForcesByMotion {
  Vec6 force;
  Eigen::Matrix<double, 6, 18> by_legs;
  Eigen::Matrix<double, 6, 6> by_axes;
};

LegForcesByMotion legForcesByMotion(const Model& model, const Pose& p, const PoseRates& rates, const Eigen::VectorXd& q,
                                    const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd, int leg_count, int axes,
                                    const Vec3& gravity) {
  const ChainInputs in = chainInputs(p, rates.pd, rates.pdd, q, qd, qdd, leg_count, axes);
  const LegForces f = legForces(model, in, chainDynamics(model, in, gravity), gravity);
  LegForcesByMotion out;
  out.force = f.value;
  out.by_legs = rates.dG.transpose().partialPivLu().solve(f.derivatives.leftCols<18>().transpose()).transpose();
  out.by_axes = f.derivatives.rightCols<6>();
  return out;
}

bool solvePose(const Model& model, const Eigen::VectorXd& q_all, Pose& pose) {
  VecN q(6);
  for (int i = 0; i < 6; ++i) q[i] = q_all[i];
  const FkResult fk = forwardKinematics(model, q, pose);
  if (fk.status != FkStatus::Converged) return false;
  pose = fk.pose;
  return true;
}

}  // namespace

WorstCaseProblem::WorstCaseProblem(const Model& model, const MotorInputs& inputs, const WorstCaseObjective& objective,
                                   int sign, double peak_time, double objective_scale, std::vector<double> path_times,
                                   const Vec3& gravity, bool limit_leg_forces)
    : model_(model),
      inputs_(inputs),
      objective_(objective),
      sign_(sign),
      peak_time_(peak_time),
      scale_(objective_scale),
      path_times_(std::move(path_times)),
      gravity_(gravity),
      leg_forces_limited_(limit_leg_forces),
      peak_pose_(model.home) {
  assert(inputs.axisCount() <= 2);
  const int n = inputs_.spline.controlPointCount();
  variable_index_ = Eigen::MatrixXi::Constant(n, inputs_.motorCount(), -1);
  for (int m = 0; m < inputs_.motorCount(); ++m) {
    if (!inputs_.motors[m].moving) continue;
    for (int k = CubicBSpline::kRestControlPoints; k < n - CubicBSpline::kRestControlPoints; ++k) {
      variable_index_(k, m) = static_cast<int>(variables_.size());
      variables_.push_back({m, k});
    }
  }
  addLinearRows();
  addPathRows();
  peak_gradient_.assign(variables_.size(), 0.0);
}

void WorstCaseProblem::addLinearRow(std::vector<Term> terms, double lower, double upper) {
  bool any_free = false;
  for (Term& t : terms) {
    t.variable = variable_index_(t.point, t.motor);
    any_free = any_free || t.variable >= 0;
  }
  if (!any_free) return;
  row_jacobian_begin_.push_back(static_cast<int>(jacobian_rows_.size()));
  for (const Term& t : terms)
    if (t.variable >= 0) {
      jacobian_rows_.push_back(static_cast<int>(rows_.size()));
      jacobian_cols_.push_back(t.variable);
    }
  Row row;
  row.lower = lower;
  row.upper = upper;
  row.terms = std::move(terms);
  rows_.push_back(std::move(row));
}

// Velocity: the derivative's control points 3 (c_{i+1} - c_i) / (u_{i+4} -
// u_{i+1}) within +-limit (convex hull, sufficient). Acceleration: its value
// at every knot (exact: piecewise linear). Both divided by the limit.
void WorstCaseProblem::addLinearRows() {
  const CubicBSpline& spline = inputs_.spline;
  const int n = spline.controlPointCount();
  for (int m = 0; m < inputs_.motorCount(); ++m) {
    const MotorInput& motor = inputs_.motors[m];
    if (!motor.moving) continue;
    if (motor.max_velocity > 0.0)
      for (int i = 0; i + 1 < n; ++i) {
        const double a = 3.0 / ((spline.knot(i + 4) - spline.knot(i + 1)) * motor.max_velocity);
        addLinearRow({{m, i, -a, -1}, {m, i + 1, a, -1}}, -1.0, 1.0);
      }
    if (motor.max_acceleration > 0.0)
      for (int j = 1; j < spline.spanCount(); ++j) {
        int first = 0;
        double N[4], dN[4], ddN[4];
        spline.basis(spline.knot(j + CubicBSpline::kDegree), first, N, dN, ddN);
        std::vector<Term> terms;
        for (int k = 0; k < 4; ++k) terms.push_back({m, first + k, ddN[k] / motor.max_acceleration, -1});
        addLinearRow(std::move(terms), -1.0, 1.0);
      }
  }
}

void WorstCaseProblem::addPathRow(Row row, const std::vector<int>& columns) {
  row_jacobian_begin_.push_back(static_cast<int>(jacobian_rows_.size()));
  for (int c : columns)
    if (c >= 0) {
      jacobian_rows_.push_back(static_cast<int>(rows_.size()));
      jacobian_cols_.push_back(c);
    }
  rows_.push_back(std::move(row));
}

// At every path instant: the joint cones (cosine >= cos limit), the pose
// range (offset from home), the twist and twist-derivative components (over
// their limit, in [-1, 1]), the inverse condition number (>= 1 / bound) and
// the legs' force and force-speed limits.
void WorstCaseProblem::addPathRows() {
  const JointLimits& lim = model_.joint_limits;
  const MotionLimits& ml = model_.motion_limits;
  const bool legs_move = inputs_.leg_count > 0 && inputs_.motors[0].moving;
  const bool cones = lim.lower_cone_max > 0.0 || lim.upper_cone_max > 0.0;
  rates_limited_ = legs_move && ml.anyRate();
  bool any_force = false;
  for (int i = 0; i < inputs_.leg_count; ++i) any_force = any_force || model_.actuator_limits[i].max_force > 0.0;
  leg_forces_limited_ = leg_forces_limited_ && legs_move && any_force;
  if (!legs_move || (!cones && !ml.any() && !leg_forces_limited_)) {
    path_times_.clear();
    return;
  }
  for (double t : path_times_) {
    PathSample sample;
    inputs_.spline.basis(t, sample.first, sample.basis, sample.basis_rate, sample.basis_acceleration);
    sample.pose = model_.home;
    const int s = static_cast<int>(samples_.size());
    std::vector<int> all_columns(4 * inputs_.motorCount(), -1);
    for (int m = 0; m < inputs_.motorCount(); ++m)
      for (int j = 0; j < 4; ++j) all_columns[m * 4 + j] = variable_index_(sample.first + j, m);
    const std::vector<int> columns(all_columns.begin(), all_columns.begin() + 24);  // the legs'

    for (int upper = 0; upper < 2; ++upper) {
      const double limit = upper ? lim.upper_cone_max : lim.lower_cone_max;
      if (limit <= 0.0) continue;
      for (int i = 0; i < 6; ++i) {
        Row row;
        row.type = RowType::Cone;
        row.lower = std::cos(limit);
        row.upper = kNoBound;
        row.sample = s;
        row.leg = i;
        row.upper_joint = upper == 1;
        row.cone_limit = limit;
        addPathRow(std::move(row), columns);
      }
    }
    for (int c = 0; c < 6; ++c) {
      if (!ml.rangeLimited(c)) continue;
      Row row;
      row.type = RowType::PoseRange;
      row.lower = std::isfinite(ml.min[c]) ? ml.min[c] : -kNoBound;
      row.upper = std::isfinite(ml.max[c]) ? ml.max[c] : kNoBound;
      row.sample = s;
      row.coordinate = c;
      row.scale = ml.rangeScale(c);
      addPathRow(std::move(row), columns);
    }
    // A row whose value is a quantity over its limit, in [-1, 1].
    const auto addUnitRow = [&](RowType type, int coordinate, int leg, const std::vector<int>& row_columns) {
      Row row;
      row.type = type;
      row.lower = -1.0;
      row.upper = 1.0;
      row.sample = s;
      row.coordinate = coordinate;
      row.leg = leg;
      addPathRow(std::move(row), row_columns);
    };
    for (int acceleration = 0; acceleration < 2; ++acceleration)
      for (int c = 0; c < 6; ++c)
        if ((acceleration ? ml.max_acceleration[c] : ml.max_velocity[c]) > 0.0)
          addUnitRow(acceleration ? RowType::Acceleration : RowType::Velocity, c, 0, columns);
    if (ml.max_condition_number > 0.0) {
      Row row;
      row.type = RowType::Condition;
      row.lower = 1.0 / ml.max_condition_number;
      row.upper = kNoBound;
      row.sample = s;
      addPathRow(std::move(row), columns);
    }
    if (leg_forces_limited_)
      for (int speed = 0; speed < 2; ++speed)
        for (int i = 0; i < 6; ++i) {
          const ActuatorLimits& a = model_.actuator_limits[i];
          if (a.max_force > 0.0 && (!speed || a.max_velocity > 0.0))
            addUnitRow(speed ? RowType::LegForceSpeed : RowType::LegForce, 0, i, all_columns);
        }
    samples_.push_back(sample);
    sample_columns_.push_back(std::move(all_columns));
  }
}

void WorstCaseProblem::variableBounds(double* lower, double* upper) const {
  for (std::size_t v = 0; v < variables_.size(); ++v) {
    const MotorInput& motor = inputs_.motors[variables_[v].first];
    lower[v] = motor.bounded ? motor.min : -kNoBound;
    upper[v] = motor.bounded ? motor.max : kNoBound;
  }
}

void WorstCaseProblem::constraintBounds(double* lower, double* upper) const {
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    lower[r] = rows_[r].lower;
    upper[r] = rows_[r].upper;
  }
}

void WorstCaseProblem::jacobianStructure(int* rows, int* cols) const {
  for (std::size_t k = 0; k < jacobian_rows_.size(); ++k) {
    rows[k] = jacobian_rows_[k];
    cols[k] = jacobian_cols_[k];
  }
}

Eigen::MatrixXd WorstCaseProblem::controlPoints(const double* x) const {
  Eigen::MatrixXd control = inputs_.neutralControlPoints();
  for (std::size_t v = 0; v < variables_.size(); ++v) control(variables_[v].second, variables_[v].first) = x[v];
  return control;
}

void WorstCaseProblem::variables(const Eigen::MatrixXd& control, double* x) const {
  for (std::size_t v = 0; v < variables_.size(); ++v) x[v] = control(variables_[v].second, variables_[v].first);
}

bool WorstCaseProblem::sameAsCached(const double* x, std::vector<double>& cache) const {
  if (cache.size() == variables_.size() && std::equal(cache.begin(), cache.end(), x)) return true;
  cache.assign(x, x + variables_.size());
  return false;
}

bool WorstCaseProblem::updateSamples(const double* x) {
  if (sameAsCached(x, samples_x_)) return samples_ok_;
  samples_ok_ = false;
  const Eigen::MatrixXd control = controlPoints(x);
  const MotionLimits& ml = model_.motion_limits;
  const int motors = inputs_.motorCount();
  Eigen::VectorXd q(motors), qd(motors), qdd(motors);
  for (PathSample& s : samples_) {
    for (int i = 0; i < motors; ++i) {
      q[i] = qd[i] = qdd[i] = 0.0;
      for (int j = 0; j < 4; ++j) {
        const double c = control(s.first + j, i);
        q[i] += s.basis[j] * c;
        qd[i] += s.basis_rate[j] * c;
        qdd[i] += s.basis_acceleration[j] * c;
      }
    }
    if (!solvePose(model_, q, s.pose)) return false;
    Mat6 dq_dp;
    Eigen::Matrix<double, 6, 12> dcos_dp;
    lengthsAndCosines(model_, s.pose, dq_dp, dcos_dp, s.lower_cos, s.upper_cos);
    // d y / d q = (d y / d p) (d q / d p)^-1 (implicit function theorem).
    const Eigen::PartialPivLU<Mat6> lu(dq_dp);
    s.pose_by_length = lu.inverse();
    s.cos_by_length = dcos_dp.transpose() * s.pose_by_length;
    if (ml.max_condition_number > 0.0) {
      const Eigen::Matrix<double, 1, 6> by_pose = inverseConditionGradient(model_, s.pose, s.inverse_condition);
      s.inverse_condition_by_length = by_pose * s.pose_by_length;
    }
    if (!rates_limited_ && !leg_forces_limited_) continue;
    const PoseRates rates = poseRates(model_, s.pose, lu, qd, qdd);
    if (rates_limited_) motionAndDerivatives(rates, s.motion, s.motion_by_legs);
    if (!leg_forces_limited_) continue;
    const LegForcesByMotion f =
        legForcesByMotion(model_, s.pose, rates, q, qd, qdd, inputs_.leg_count, inputs_.axisCount(), gravity_);
    s.leg_force = f.force;
    s.leg_rate = qd.head<6>();
    s.leg_force_by_legs = f.by_legs;
    s.leg_force_by_axes = f.by_axes;
  }
  samples_ok_ = true;
  return true;
}

// value(t*) and its gradient. Pose coordinates P = (p, p', p'') follow from
// the leg motion L = (q, q', q'') through L = G(P) (legMotionT): P by forward
// kinematics and two linear solves, dP/dL = (dG/dP)^-1.
bool WorstCaseProblem::updatePeak(const double* x) {
  if (sameAsCached(x, peak_x_)) return peak_ok_;
  peak_ok_ = false;
  const Eigen::MatrixXd control = controlPoints(x);
  Eigen::VectorXd q, qd, qdd;
  inputs_.sample(control, peak_time_, q, qd, qdd);
  int first = 0;
  double N[4], dN[4], ddN[4];
  inputs_.spline.basis(peak_time_, first, N, dN, ddN);

  const bool legs_move = inputs_.motors[0].moving;
  Vec6 p = model_.home, pd = Vec6::Zero(), pdd = Vec6::Zero();
  Eigen::Matrix<double, 18, 18> dG = Eigen::Matrix<double, 18, 18>::Identity();
  if (legs_move) {
    if (!solvePose(model_, q, peak_pose_)) return false;
    p = peak_pose_;
    const Eigen::PartialPivLU<Mat6> lu(lengthJacobian(model_, p));
    const PoseRates rates = poseRates(model_, p, lu, qd, qdd);
    pd = rates.pd;
    pdd = rates.pdd;
    dG = rates.dG;
  }

  const int axes = inputs_.axisCount();
  const ChainInputs in = chainInputs(p, pd, pdd, q, qd, qdd, inputs_.leg_count, axes);
  const AD24 v = objectiveValueT(objective_, in.platform, chainDynamics(model_, in, gravity_));
  if (!std::isfinite(v.value())) return false;
  peak_value_ = v.value();

  std::fill(peak_gradient_.begin(), peak_gradient_.end(), 0.0);
  auto addMotor = [&](int m, double by_q, double by_qd, double by_qdd) {
    for (int j = 0; j < 4; ++j) {
      const int var = variable_index_(first + j, m);
      if (var >= 0) peak_gradient_[var] += by_q * N[j] + by_qd * dN[j] + by_qdd * ddN[j];
    }
  };
  if (legs_move) {
    const Eigen::Matrix<double, 18, 1> dv_dP = v.derivatives().head<18>();
    const Eigen::Matrix<double, 18, 1> dv_dL = dG.transpose().partialPivLu().solve(dv_dP);
    for (int i = 0; i < 6; ++i) addMotor(i, dv_dL[i], dv_dL[6 + i], dv_dL[12 + i]);
  }
  for (int k = 0; k < axes; ++k) {
    const int m = inputs_.leg_count + k;
    if (inputs_.motors[m].moving)
      addMotor(m, v.derivatives()[18 + 3 * k], v.derivatives()[19 + 3 * k], v.derivatives()[20 + 3 * k]);
  }
  peak_ok_ = true;
  return true;
}

bool WorstCaseProblem::objective(const double* x, double& f) {
  if (!updatePeak(x)) return false;
  f = -sign_ * peak_value_ / scale_;
  return true;
}

bool WorstCaseProblem::objectiveGradient(const double* x, double* gradient) {
  if (!updatePeak(x)) return false;
  for (std::size_t v = 0; v < variables_.size(); ++v) gradient[v] = -sign_ * peak_gradient_[v] / scale_;
  return true;
}

double WorstCaseProblem::value(const double* x) {
  return updatePeak(x) ? peak_value_ : std::numeric_limits<double>::quiet_NaN();
}

double WorstCaseProblem::pathRowValue(const Row& row) const {
  const PathSample& s = samples_[row.sample];
  const MotionLimits& ml = model_.motion_limits;
  switch (row.type) {
    case RowType::Cone:
      return row.upper_joint ? s.upper_cos[row.leg] : s.lower_cos[row.leg];
    case RowType::PoseRange: {
      const double offset = s.pose[row.coordinate] - model_.home[row.coordinate];
      return row.coordinate >= 3 ? wrapAngle(offset) : offset;
    }
    case RowType::Velocity:
      return s.motion[row.coordinate] / ml.max_velocity[row.coordinate];
    case RowType::Acceleration:
      return s.motion[6 + row.coordinate] / ml.max_acceleration[row.coordinate];
    case RowType::Condition:
      return s.inverse_condition;
    case RowType::LegForce:
    case RowType::LegForceSpeed: {
      const ActuatorLimits& a = model_.actuator_limits[row.leg];
      const double force = s.leg_force[row.leg] / a.max_force;
      return row.type == RowType::LegForce ? force : force + s.leg_rate[row.leg] / a.max_velocity;
    }
    case RowType::Linear:
      break;
  }
  return 0.0;
}

bool WorstCaseProblem::constraints(const double* x, double* g) {
  const Eigen::MatrixXd control = controlPoints(x);
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    const Row& row = rows_[r];
    if (row.sample >= 0) continue;
    double sum = 0.0;
    for (const Term& t : row.terms) sum += t.coefficient * control(t.point, t.motor);
    g[r] = sum;
  }
  if (samples_.empty()) return true;
  if (!updateSamples(x)) return false;
  for (std::size_t r = 0; r < rows_.size(); ++r)
    if (rows_[r].sample >= 0) g[r] = pathRowValue(rows_[r]);
  return true;
}

bool WorstCaseProblem::constraintJacobian(const double* x, double* values) {
  if (!samples_.empty() && !updateSamples(x)) return false;
  const MotionLimits& ml = model_.motion_limits;
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    const Row& row = rows_[r];
    int k = row_jacobian_begin_[r];
    if (row.sample < 0) {
      for (const Term& t : row.terms)
        if (t.variable >= 0) values[k++] = t.coefficient;
      continue;
    }
    const PathSample& s = samples_[row.sample];
    // d g / d (q_i, q'_i, q''_i): pose-only rows depend on q alone.
    Eigen::Matrix<double, 1, 18> by_legs = Eigen::Matrix<double, 1, 18>::Zero();
    Eigen::Matrix<double, 1, 6> by_axes = Eigen::Matrix<double, 1, 6>::Zero();
    const bool force_row = row.type == RowType::LegForce || row.type == RowType::LegForceSpeed;
    switch (row.type) {
      case RowType::Cone:
        by_legs.head<6>() = s.cos_by_length.row((row.upper_joint ? 6 : 0) + row.leg);
        break;
      case RowType::PoseRange:
        by_legs.head<6>() = s.pose_by_length.row(row.coordinate);
        break;
      case RowType::Condition:
        by_legs.head<6>() = s.inverse_condition_by_length;
        break;
      case RowType::Velocity:
        by_legs = s.motion_by_legs.row(row.coordinate) / ml.max_velocity[row.coordinate];
        break;
      case RowType::Acceleration:
        by_legs = s.motion_by_legs.row(6 + row.coordinate) / ml.max_acceleration[row.coordinate];
        break;
      case RowType::LegForce:
      case RowType::LegForceSpeed: {
        const ActuatorLimits& a = model_.actuator_limits[row.leg];
        by_legs = s.leg_force_by_legs.row(row.leg) / a.max_force;
        by_axes = s.leg_force_by_axes.row(row.leg) / a.max_force;
        if (row.type == RowType::LegForceSpeed) by_legs[6 + row.leg] += 1.0 / a.max_velocity;
        break;
      }
      case RowType::Linear:
        break;
    }
    const std::vector<int>& columns = sample_columns_[row.sample];
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 4; ++j)
        if (columns[i * 4 + j] >= 0)
          values[k++] =
              by_legs[i] * s.basis[j] + by_legs[6 + i] * s.basis_rate[j] + by_legs[12 + i] * s.basis_acceleration[j];
    if (!force_row) continue;
    for (int a = 0; a < inputs_.axisCount(); ++a)
      for (int j = 0; j < 4; ++j)
        if (columns[(6 + a) * 4 + j] >= 0)
          values[k++] = by_axes[3 * a] * s.basis[j] + by_axes[3 * a + 1] * s.basis_rate[j] +
                        by_axes[3 * a + 2] * s.basis_acceleration[j];
  }
  return true;
}

double WorstCaseProblem::relativeViolation(const double* g) const {
  double worst = 0.0;
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    const Row& row = rows_[r];
    switch (row.type) {
      case RowType::Cone: {
        const double angle = std::acos(std::clamp(g[r], -1.0, 1.0));
        worst = std::max(worst, angle / row.cone_limit - 1.0);
        break;
      }
      case RowType::Condition:
        // condition / bound - 1, the condition number being 1 / g.
        worst = std::max(worst, g[r] > 0.0 ? row.lower / g[r] - 1.0 : 1e300);
        break;
      default:
        worst = std::max({worst, (g[r] - row.upper) / row.scale, (row.lower - g[r]) / row.scale});
    }
  }
  return worst;
}

}  // namespace stewart::optimization_detail
