// Fast 6-UPS inverse kinematics: one pose per call, and a blocked batch whose
// inner loops run over eight poses at a time in structure-of-arrays form so the
// compiler vectorises them. Both are built for several instruction sets and
// picked at load time (target_clones), so the binary runs on any x86-64.

#include <algorithm>
#include <cassert>

#include "engine/core/fast_math.hpp"
#include "engine/kinematics/kinematics.hpp"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define STEWART_TARGET_CLONES __attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4")))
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
  // Written out in scalars: Eigen's expression form measures about a third slower here.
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

// Joint coordinates as plain arrays: with Eigen matrices or captured
// references inside the loop, GCC 12 does not vectorise it.
struct JointArrays {
  double p[3][6];
  double b[3][6];
};

inline double square(double v) {
  return v * v;
}

STEWART_TARGET_CLONES
void legLengthsKernel(const JointArrays& joints, std::size_t n, const double* __restrict x, const double* __restrict y,
                      const double* __restrict z, const double* __restrict roll, const double* __restrict pitch,
                      const double* __restrict yaw, double* __restrict l0, double* __restrict l1, double* __restrict l2,
                      double* __restrict l3, double* __restrict l4, double* __restrict l5) {
  double p[3][6], b[3][6];
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 3; ++j) p[j][i] = joints.p[j][i], b[j][i] = joints.b[j][i];
  for (std::size_t k = 0; k < n; ++k) {
    // Scalars, not a Mat3: the loop must stay in plain doubles to vectorise.
    double sr, cr, sp, cp, sy, cy;
    fastSinCos(roll[k], sr, cr);
    fastSinCos(pitch[k], sp, cp);
    fastSinCos(yaw[k], sy, cy);
    const double r00 = cy * cp, r01 = cy * sp * sr - sy * cr, r02 = cy * sp * cr + sy * sr;
    const double r10 = sy * cp, r11 = sy * sp * sr + cy * cr, r12 = sy * sp * cr - cy * sr;
    const double r20 = -sp, r21 = cp * sr, r22 = cp * cr;
#define STEWART_LEG_LENGTH(i)                                                        \
  std::sqrt(square(x[k] + r00 * p[0][i] + r01 * p[1][i] + r02 * p[2][i] - b[0][i]) + \
            square(y[k] + r10 * p[0][i] + r11 * p[1][i] + r12 * p[2][i] - b[1][i]) + \
            square(z[k] + r20 * p[0][i] + r21 * p[1][i] + r22 * p[2][i] - b[2][i]))
    l0[k] = STEWART_LEG_LENGTH(0);
    l1[k] = STEWART_LEG_LENGTH(1);
    l2[k] = STEWART_LEG_LENGTH(2);
    l3[k] = STEWART_LEG_LENGTH(3);
    l4[k] = STEWART_LEG_LENGTH(4);
    l5[k] = STEWART_LEG_LENGTH(5);
#undef STEWART_LEG_LENGTH
  }
}

JointArrays jointArrays(const HexapodGeometry& g) {
  JointArrays a;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 3; ++j) a.p[j][i] = g.platform(j, i), a.b[j][i] = g.base(j, i);
  return a;
}

constexpr std::size_t kBlock = 256;

}  // namespace

void legLengthsColumns(const HexapodGeometry& g, const PoseColumns& poses, const LegLengthColumns& out) {
  legLengthsKernel(jointArrays(g), poses.count, poses.x, poses.y, poses.z, poses.roll, poses.pitch, poses.yaw,
                   out.leg[0], out.leg[1], out.leg[2], out.leg[3], out.leg[4], out.leg[5]);
}

void legLengthsBatch(const HexapodGeometry& g, std::span<const Pose> poses, std::span<Vec6> out) {
  assert(out.size() >= poses.size());
  const JointArrays joints = jointArrays(g);
  alignas(64) double in[6][kBlock];
  alignas(64) double len[6][kBlock];
  for (std::size_t start = 0; start < poses.size(); start += kBlock) {
    const std::size_t count = std::min(kBlock, poses.size() - start);
    for (std::size_t k = 0; k < count; ++k)
      for (int c = 0; c < 6; ++c) in[c][k] = poses[start + k][c];
    legLengthsKernel(joints, count, in[0], in[1], in[2], in[3], in[4], in[5], len[0], len[1], len[2], len[3], len[4],
                     len[5]);
    for (std::size_t k = 0; k < count; ++k)
      for (int i = 0; i < 6; ++i) out[start + k][i] = len[i][k];
  }
}

}  // namespace stewart
