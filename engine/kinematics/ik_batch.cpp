// Fast 6-UPS inverse kinematics: one pose per call, and a blocked batch whose
// inner loops run over eight poses at a time in structure-of-arrays form so the
// compiler vectorises them. Both are built for several instruction sets and
// picked at load time (target_clones), so the binary runs on any x86-64.

#include <algorithm>
#include <cassert>

#include "engine/core/fast_math.hpp"
#include "engine/kinematics/kinematics.hpp"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define STEWART_TARGET_CLONES __attribute__((target_clones("default", "arch=haswell", "arch=skylake-avx512")))
#else
#define STEWART_TARGET_CLONES
#endif

namespace stewart {

HexapodGeometry hexapodGeometry(const Model& model) {
  assert(!model.isRotary() && model.legCount() == 6);
  HexapodGeometry g;
  for (int i = 0; i < 6; ++i) {
    g.base.col(i) = model.legs[i].base;
    g.platform.col(i) = model.legs[i].platform;
  }
  return g;
}

STEWART_TARGET_CLONES
Vec6 legLengths(const HexapodGeometry& g, const Pose& pose) {
  double sr, cr, sp, cp, sy, cy;
  fastSinCos(pose[kRoll], sr, cr);
  fastSinCos(pose[kPitch], sp, cp);
  fastSinCos(pose[kYaw], sy, cy);
  const double r00 = cy * cp, r01 = cy * sp * sr - sy * cr, r02 = cy * sp * cr + sy * sr;
  const double r10 = sy * cp, r11 = sy * sp * sr + cy * cr, r12 = sy * sp * cr - cy * sr;
  const double r20 = -sp, r21 = cp * sr, r22 = cp * cr;
  Vec6 out;
  for (int i = 0; i < 6; ++i) {
    const double px = g.platform(0, i), py = g.platform(1, i), pz = g.platform(2, i);
    const double lx = pose[kX] + r00 * px + r01 * py + r02 * pz - g.base(0, i);
    const double ly = pose[kY] + r10 * px + r11 * py + r12 * pz - g.base(1, i);
    const double lz = pose[kZ] + r20 * px + r21 * py + r22 * pz - g.base(2, i);
    out[i] = std::sqrt(lx * lx + ly * ly + lz * lz);
  }
  return out;
}

namespace {

constexpr int kBlock = 8;

// Leg lengths of `count` <= kBlock poses; the loops over the block vectorise.
// Always inlined so that each instruction-set clone of the batch gets its own copy.
__attribute__((always_inline)) inline void legLengthsBlock(const HexapodGeometry& g, const Pose* poses, Vec6* out, int count) {
  alignas(64) double x[kBlock], y[kBlock], z[kBlock], ro[kBlock], pi[kBlock], ya[kBlock];
  for (int k = 0; k < kBlock; ++k) {
    const Pose& p = poses[k < count ? k : 0];
    x[k] = p[kX], y[k] = p[kY], z[k] = p[kZ];
    ro[k] = p[kRoll], pi[k] = p[kPitch], ya[k] = p[kYaw];
  }
  alignas(64) double R[9][kBlock];
  for (int k = 0; k < kBlock; ++k) {
    double sr, cr, sp, cp, sy, cy;
    fastSinCos(ro[k], sr, cr);
    fastSinCos(pi[k], sp, cp);
    fastSinCos(ya[k], sy, cy);
    R[0][k] = cy * cp, R[1][k] = cy * sp * sr - sy * cr, R[2][k] = cy * sp * cr + sy * sr;
    R[3][k] = sy * cp, R[4][k] = sy * sp * sr + cy * cr, R[5][k] = sy * sp * cr - cy * sr;
    R[6][k] = -sp, R[7][k] = cp * sr, R[8][k] = cp * cr;
  }
  alignas(64) double len[6][kBlock];
  for (int i = 0; i < 6; ++i) {
    const double px = g.platform(0, i), py = g.platform(1, i), pz = g.platform(2, i);
    const double bx = g.base(0, i), by = g.base(1, i), bz = g.base(2, i);
    for (int k = 0; k < kBlock; ++k) {
      const double lx = x[k] + R[0][k] * px + R[1][k] * py + R[2][k] * pz - bx;
      const double ly = y[k] + R[3][k] * px + R[4][k] * py + R[5][k] * pz - by;
      const double lz = z[k] + R[6][k] * px + R[7][k] * py + R[8][k] * pz - bz;
      len[i][k] = std::sqrt(lx * lx + ly * ly + lz * lz);
    }
  }
  for (int k = 0; k < count; ++k)
    for (int i = 0; i < 6; ++i) out[k][i] = len[i][k];
}

}  // namespace

STEWART_TARGET_CLONES
void legLengthsBatch(const HexapodGeometry& g, std::span<const Pose> poses, std::span<Vec6> out) {
  assert(out.size() >= poses.size());
  const size_t n = poses.size();
  for (size_t start = 0; start < n; start += kBlock) {
    const int count = static_cast<int>(std::min<size_t>(kBlock, n - start));
    legLengthsBlock(g, poses.data() + start, out.data() + start, count);
  }
}

}  // namespace stewart
