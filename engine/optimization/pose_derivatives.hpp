#pragma once
// Internal to engine/optimization: the hexapod's (6-UPS) leg lengths, joint
// cone cosines and the inverse condition number of its homogenised Jacobian
// at pose coordinates p, with their exact derivatives by p (Eigen's
// AutoDiff through worst_case_eval.hpp's templates). The worst-case motion
// maps them to the legs' lengths by the implicit function theorem; a
// combined excursion uses them by pose directly.

#include <Eigen/Core>

#include "engine/core/pose.hpp"
#include "engine/model/model.hpp"

namespace stewart::optimization_detail {

using Mat6 = Eigen::Matrix<double, 6, 6>;

// d q / d p (6 x 6), the cone cosines (lower, upper) and their gradients by p
// (columns: 6 lower, then 6 upper).
void lengthsAndCosines(const Model& model, const Pose& p, Mat6& dq_dp, Eigen::Matrix<double, 6, 12>& dcos_dp,
                       Eigen::Matrix<double, 6, 1>& lower, Eigen::Matrix<double, 6, 1>& upper);

// d q / d p alone.
Mat6 lengthJacobian(const Model& model, const Pose& p);

// The inverse condition number sigma_min / sigma_max of homogenisedJacobianT
// at p and its gradient by p: d sigma_k = u_k^T dJ v_k (distinct singular
// values; the derivative of J by AutoDiff).
Eigen::Matrix<double, 1, 6> inverseConditionGradient(const Model& model, const Pose& p, double& inverse_condition);

}  // namespace stewart::optimization_detail
