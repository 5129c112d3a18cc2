#include "engine/optimization/pose_derivatives.hpp"

#include <Eigen/SVD>
#include <unsupported/Eigen/AutoDiff>

#include "engine/optimization/worst_case_eval.hpp"

namespace stewart::optimization_detail {
namespace {

using AD6 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 6, 1>>;

AD6 variable(double value, int index) {
  return AD6(value, 6, index);
}

}  // namespace

void lengthsAndCosines(const Model& model, const Pose& p, Mat6& dq_dp, Eigen::Matrix<double, 6, 12>& dcos_dp,
                       Eigen::Matrix<double, 6, 1>& lower, Eigen::Matrix<double, 6, 1>& upper) {
  Vec6T<AD6> pa, q, lc, uc;
  for (int c = 0; c < 6; ++c) pa[c] = variable(p[c], c);
  legLengthsAndConeCosinesT(model, pa, q, lc, uc);
  for (int i = 0; i < 6; ++i) {
    dq_dp.row(i) = q[i].derivatives().transpose();
    dcos_dp.col(i) = lc[i].derivatives();
    dcos_dp.col(6 + i) = uc[i].derivatives();
    lower[i] = lc[i].value();
    upper[i] = uc[i].value();
  }
}

Mat6 lengthJacobian(const Model& model, const Pose& p) {
  Mat6 J;
  Eigen::Matrix<double, 6, 12> unused;
  Eigen::Matrix<double, 6, 1> l, u;
  lengthsAndCosines(model, p, J, unused, l, u);
  return J;
}

Eigen::Matrix<double, 1, 6> inverseConditionGradient(const Model& model, const Pose& p, double& inverse_condition) {
  Vec6T<AD6> pa;
  for (int c = 0; c < 6; ++c) pa[c] = variable(p[c], c);
  const Eigen::Matrix<AD6, 6, 6> Ja = homogenisedJacobianT<AD6>(model, pa);
  Mat6 J;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) J(r, c) = Ja(r, c).value();
  const Eigen::JacobiSVD<Mat6> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec6 sigma = svd.singularValues();
  const Eigen::Matrix<double, 6, 1> u_max = svd.matrixU().col(0), v_max = svd.matrixV().col(0);
  const Eigen::Matrix<double, 6, 1> u_min = svd.matrixU().col(5), v_min = svd.matrixV().col(5);
  inverse_condition = sigma[5] / sigma[0];
  Eigen::Matrix<double, 1, 6> gradient;
  for (int k = 0; k < 6; ++k) {
    Mat6 dJ;
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) dJ(r, c) = Ja(r, c).derivatives()[k];
    const double d_max = u_max.dot(dJ * v_max), d_min = u_min.dot(dJ * v_min);
    gradient[k] = (d_min * sigma[0] - sigma[5] * d_max) / (sigma[0] * sigma[0]);
  }
  return gradient;
}

}  // namespace stewart::optimization_detail
