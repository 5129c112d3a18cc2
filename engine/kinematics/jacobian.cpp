// Jacobians, condition numbers and singularity measures.

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>
#include <limits>

#include "engine/kinematics/kinematics.hpp"
#include "engine/kinematics/leg_closure.hpp"

namespace stewart {

MatN6 actuatorJacobian(const Model& model, const Pose& pose, const VecN& q) {
  VecN r;
  MatN6 J;
  // Rows of the closure derivative are [s_hat, (R p) x s_hat]: the rate of the
  // leg/rod length per unit twist.
  detail::closureResiduals(model, pose, q, r, &J);
  if (!model.isRotary()) return J;
  // Rotary: d|P - c(q)| = 0 gives qdot = s_hat . Pdot / (s_hat . dc/dq).
  const Mat3 R = rotationOf(pose);
  for (int i = 0; i < model.legCount(); ++i) {
    const Leg& leg = model.legs[i];
    const Vec3 s_hat = (pose.head<3>() + R * leg.platform - crankTip(leg, q[i])).normalized();
    J.row(i) /= s_hat.dot(detail::crankTipRate(leg, q[i]));
  }
  return J;
}

namespace {

using MatSmall = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 8, 6>;

double inverseCondition(const MatSmall& M) {
  // The homogenised Jacobians are square (dof == legs), so no QR preconditioning is needed.
  const Eigen::JacobiSVD<MatSmall, Eigen::NoQRPreconditioner> svd(M);
  const auto& sv = svd.singularValues();
  if (sv.size() == 0 || !(sv[0] > 0)) return 0.0;
  return sv[sv.size() - 1] / sv[0];
}

bool isHexapod(const Model& model) {
  return !model.isRotary() && model.legCount() == 6 && model.dof() == 6;
}

// The homogenised hexapod Jacobian, rows [s_i, (R p_i) x s_i / L] (s_i the
// unit leg direction), and its condition number sqrt(lambda_max /
// lambda_min) of J^T J. A prismatic leg always closes.
double hexapodConditionNumber(const Model& model, const Pose& pose) {
  const Mat3 R = rotationOf(pose);
  Mat6 J;
  for (int i = 0; i < 6; ++i) {
    const Leg& leg = model.legs[i];
    const Vec3 rp = R * leg.platform;
    const Vec3 s = (pose.head<3>() + rp - leg.base).normalized();
    J.row(i).head<3>() = s.transpose();
    J.row(i).tail<3>() = rp.cross(s).transpose() / model.characteristic_length;
  }
  const Eigen::SelfAdjointEigenSolver<Mat6> eigen(J.transpose() * J, Eigen::EigenvaluesOnly);
  const Vec6& lambda = eigen.eigenvalues();  // increasing
  return lambda[0] > 0.0 ? std::sqrt(lambda[5] / lambda[0]) : std::numeric_limits<double>::infinity();
}

}  // namespace

double jacobianConditionNumber(const Model& model, const Pose& pose) {
  return isHexapod(model) ? hexapodConditionNumber(model, pose) : analyzeJacobian(model, pose).condition_number;
}

JacobianReport analyzeJacobian(const Model& model, const Pose& pose) {
  JacobianReport report;
  const int n = model.legCount();
  VecN q;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!actuatorCoordinates(model, pose, q)) {
    report.jacobian = MatN6::Constant(n, 6, nan);
    report.dof_jacobian = Eigen::MatrixXd::Constant(n, model.dof(), nan);
    report.condition_number = std::numeric_limits<double>::infinity();
    report.parallel_proximity = report.serial_proximity = 0.0;
    return report;
  }
  report.jacobian = actuatorJacobian(model, pose, q);
  const auto B = freeCoordinateBasis(model, pose);
  report.dof_jacobian = report.jacobian * B;

  // Homogenise: angular motion as the velocity of a point at the characteristic
  // length, rotary actuator rates as crank-tip speeds. For full 6-DOF models
  // the twist itself is the basis, so Euler-angle artefacts do not count.
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6> basis = B;
  if (model.dof() == 6) basis = Mat6::Identity();
  for (int k = 0; k < basis.cols(); ++k)
    if (basis.col(k).tail<3>().norm() > 0 && basis.col(k).head<3>().norm() == 0)
      basis.col(k) /= model.characteristic_length;
  if (isHexapod(model)) {
    report.condition_number = hexapodConditionNumber(model, pose);
  } else {
    MatSmall Jh = report.jacobian * basis;
    if (model.isRotary())
      for (int i = 0; i < n; ++i) Jh.row(i) *= model.legs[i].crank_length;
    const double ic = inverseCondition(Jh);
    report.condition_number = ic > 0 ? 1.0 / ic : std::numeric_limits<double>::infinity();
  }

  VecN r;
  MatN6 A;
  detail::closureResiduals(model, pose, q, r, &A);
  report.parallel_proximity = inverseCondition(A * basis);

  report.serial_proximity = 1.0;
  if (model.isRotary()) {
    const Mat3 R = rotationOf(pose);
    for (int i = 0; i < n; ++i) {
      const Leg& leg = model.legs[i];
      const Vec3 s_hat = (pose.head<3>() + R * leg.platform - crankTip(leg, q[i])).normalized();
      const Vec3 tip_dir = detail::crankTipRate(leg, q[i]).normalized();
      report.serial_proximity = std::min(report.serial_proximity, std::abs(s_hat.dot(tip_dir)));
    }
  }
  return report;
}

Mat6N freeCoordinateBasis(const Model& model, const Pose& pose) {
  Mat6 T = Mat6::Zero();
  T.topLeftCorner<3, 3>().setIdentity();
  T.bottomRightCorner<3, 3>() = angularVelocityMap(pose[kRoll], pose[kPitch], pose[kYaw]);
  Mat6N B(6, model.dof());
  int col = 0;
  for (int c = 0; c < 6; ++c)
    if (model.free_coordinates[c]) B.col(col++) = T.col(c);
  return B;
}

}  // namespace stewart
