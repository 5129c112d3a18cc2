// Cubic B-spline basis with derivatives on a clamped uniform knot vector
// (Cox-de Boor recursion with derivatives, Piegl & Tiller algorithm A2.3).

#include "engine/trajectory/bspline.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <sstream>
#include <utility>

#include "engine/core/error.hpp"

namespace stewart {

CubicBSpline::CubicBSpline(int control_points, double t_end) : count_(control_points), t_end_(t_end) {
  if (control_points < kDegree + 1) {
    throw InputError("cubic B-spline: " + std::to_string(control_points) + " control points, expected at least 4");
  }
  if (!(t_end > 0.0) || !std::isfinite(t_end)) {
    std::ostringstream msg;
    msg << "cubic B-spline: end time " << t_end << " s, expected a finite time > 0";
    throw InputError(msg.str());
  }
  h_ = t_end / spanCount();
}

double CubicBSpline::knot(int k) const {
  assert(k >= 0 && k <= count_ + kDegree);
  const int j = std::clamp(k - kDegree, 0, spanCount());
  // The last knot is t_end itself, not spanCount() * h (which may round off).
  return j == spanCount() ? t_end_ : j * h_;
}

double CubicBSpline::grevilleAbscissa(int k) const {
  return (knot(k + 1) + knot(k + 2) + knot(k + 3)) / 3.0;
}

int CubicBSpline::span(double t) const {
  const int j = static_cast<int>(std::floor(t / h_));
  return kDegree + std::clamp(j, 0, spanCount() - 1);
}

void CubicBSpline::basis(double t, int& first, double N[4], double dN[4], double ddN[4]) const {
  constexpr int p = kDegree;
  t = std::clamp(t, 0.0, t_end_);
  const int s = span(t);
  first = s - p;

  // ndu: basis functions (upper triangle) and knot differences (lower triangle).
  double ndu[p + 1][p + 1];
  double left[p + 1], right[p + 1];
  ndu[0][0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = t - knot(s + 1 - j);
    right[j] = knot(s + j) - t;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const double temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }

  constexpr int n = 2;  // derivatives wanted
  double ders[n + 1][p + 1];
  for (int j = 0; j <= p; ++j) ders[0][j] = ndu[j][p];
  double a[2][p + 1];
  for (int r = 0; r <= p; ++r) {
    int s1 = 0, s2 = 1;
    a[0][0] = 1.0;
    for (int k = 1; k <= n; ++k) {
      double d = 0.0;
      const int rk = r - k, pk = p - k;
      if (r >= k) {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        d = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = rk >= -1 ? 1 : -rk;
      const int j2 = r - 1 <= pk ? k - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        d += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
        d += a[s2][k] * ndu[r][pk];
      }
      ders[k][r] = d;
      std::swap(s1, s2);
    }
  }
  for (int j = 0; j <= p; ++j) {
    N[j] = ders[0][j];
    dN[j] = p * ders[1][j];
    ddN[j] = p * (p - 1) * ders[2][j];
  }
}

void CubicBSpline::evaluate(std::span<const double> control, double t, double& q, double& qd, double& qdd) const {
  assert(static_cast<int>(control.size()) == count_);
  int first = 0;
  double N[4], dN[4], ddN[4];
  basis(t, first, N, dN, ddN);
  q = qd = qdd = 0.0;
  for (int j = 0; j < 4; ++j) {
    const double c = control[first + j];
    q += N[j] * c;
    qd += dN[j] * c;
    qdd += ddN[j] * c;
  }
}

double CubicBSpline::value(std::span<const double> control, double t) const {
  double q, qd, qdd;
  evaluate(control, t, q, qd, qdd);
  return q;
}

double CubicBSpline::derivative(std::span<const double> control, double t) const {
  double q, qd, qdd;
  evaluate(control, t, q, qd, qdd);
  return qd;
}

double CubicBSpline::secondDerivative(std::span<const double> control, double t) const {
  double q, qd, qdd;
  evaluate(control, t, q, qd, qdd);
  return qdd;
}

}  // namespace stewart
