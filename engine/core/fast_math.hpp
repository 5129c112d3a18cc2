#pragma once
// Branch-free sine and cosine for hot loops that the compiler can vectorise
// (std::sin/std::cos are library calls and block vectorisation). Accurate to a
// few ulp for |x| < 1e5: Cody-Waite reduction by pi/2 into [-pi/4, pi/4], then
// Taylor polynomials whose truncation error there is below 1e-16.

#include <cmath>

namespace stewart {

// Round to nearest integer by the 1.5 * 2^52 trick: exact for |v| < 2^51 and,
// unlike std::floor on baseline x86-64, free of library calls, so it vectorises.
__attribute__((always_inline)) inline double roundToInteger(double v) {
  constexpr double kMagic = 6755399441055744.0;
  return (v + kMagic) - kMagic;
}

__attribute__((always_inline)) inline void fastSinCos(double x, double& sin_x, double& cos_x) {
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kPiOver2Hi = 1.57079632673412561417e+00;  // pi/2 to 33 bits
  constexpr double kPiOver2Lo = 6.07710050650619224932e-11;  // pi/2 - kPiOver2Hi
  const double k = roundToInteger(x * kTwoOverPi);
  const double r = (x - k * kPiOver2Hi) - k * kPiOver2Lo;
  const double r2 = r * r;
  // sin r = r (1 - r^2/3! + r^4/5! - ... + r^16/17!)
  double ps = 1.0 / 355687428096000.0;
  ps = ps * r2 - 1.0 / 1307674368000.0;
  ps = ps * r2 + 1.0 / 6227020800.0;
  ps = ps * r2 - 1.0 / 39916800.0;
  ps = ps * r2 + 1.0 / 362880.0;
  ps = ps * r2 - 1.0 / 5040.0;
  ps = ps * r2 + 1.0 / 120.0;
  ps = ps * r2 - 1.0 / 6.0;
  const double s = r + r * r2 * ps;
  // cos r = 1 - r^2/2! + r^4/4! - ... + r^16/16!
  double pc = 1.0 / 20922789888000.0;
  pc = pc * r2 - 1.0 / 87178291200.0;
  pc = pc * r2 + 1.0 / 479001600.0;
  pc = pc * r2 - 1.0 / 3628800.0;
  pc = pc * r2 + 1.0 / 40320.0;
  pc = pc * r2 - 1.0 / 720.0;
  pc = pc * r2 + 1.0 / 24.0;
  pc = pc * r2 - 0.5;
  const double c = 1.0 + r2 * pc;
  // Quadrant q = k mod 4 selects and signs the results; arithmetic selects
  // instead of branches keep the loop vectorisable.
  const double half = roundToInteger(k * 0.5 - 0.25);                  // floor(k/2)
  const double odd = k - 2.0 * half;                                   // k mod 2
  const double high = half - 2.0 * roundToInteger(half * 0.5 - 0.25);  // floor(k/2) mod 2
  const double cos_negative = high + odd - 2.0 * high * odd;           // q is 1 or 2
  sin_x = (1.0 - 2.0 * high) * (s + odd * (c - s));
  cos_x = (1.0 - 2.0 * cos_negative) * (c + odd * (s - c));
}

}  // namespace stewart
