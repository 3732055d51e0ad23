#include "kine/rotation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace kine {

glm::quat axisAngle(const glm::vec3& axis, float radians) {
  const float h = 0.5f * radians;
  const float s = std::sin(h);
  return glm::quat(std::cos(h), axis.x * s, axis.y * s, axis.z * s);
}

double wrapAngle(double radians) {
  constexpr double kPi = std::numbers::pi;
  // radians - 2 pi round(radians / 2 pi), in [-pi, pi] up to rounding; cheaper than
  // std::remainder, which matters in per-frame Euler extraction.
  double a = radians;
  if (!(std::fabs(a) < 8.0 * kPi)) a -= 2.0 * kPi * std::nearbyint(a * (0.5 / kPi));
  while (a > kPi) a -= 2.0 * kPi;
  while (a <= -kPi) a += 2.0 * kPi;
  return a;
}

namespace {
glm::dmat3 rotationMatrix(const glm::dvec3& u, double a) {
  // Rodrigues: I + sin a [u]x + (1 - cos a) [u]x^2
  const double s = std::sin(a), c = std::cos(a), k = 1.0 - c;
  glm::dmat3 m;
  m[0] = glm::dvec3(c + u.x * u.x * k, u.y * u.x * k + u.z * s, u.z * u.x * k - u.y * s);
  m[1] = glm::dvec3(u.x * u.y * k - u.z * s, c + u.y * u.y * k, u.z * u.y * k + u.x * s);
  m[2] = glm::dvec3(u.x * u.z * k + u.y * s, u.y * u.z * k - u.x * s, c + u.z * u.z * k);
  return m;
}
}  // namespace

glm::dmat3 composeRotation(const glm::dvec3& angles, const glm::dvec3& u0, const glm::dvec3& u1,
                           const glm::dvec3& u2) {
  return rotationMatrix(u0, angles[0]) * rotationMatrix(u1, angles[1]) * rotationMatrix(u2, angles[2]);
}

EulerAngles decomposeRotation(const glm::dmat3& rotation, const glm::dvec3& u0,
                              const glm::dvec3& u1, const glm::dvec3& u2) {
  // With P = [u0 u1 u2] orthogonal, P^T R(u,a) P = R(P^T u, det(P) a), so P^T R P is a plain
  // X-Y-Z product of angles det(P) * a_i. Decompose that one. When the axes are signed basis
  // vectors (every BVH order), P^T R P only permutes and negates entries of R.
  double Rpm[3][3];
  int index[3];
  double sign[3];
  bool basis = true;
  const glm::dvec3 us[3] = {u0, u1, u2};
  for (int i = 0; i < 3 && basis; ++i) {
    index[i] = -1;
    for (int c = 0; c < 3; ++c) {
      if (std::fabs(std::fabs(us[i][c]) - 1.0) < 1e-15) {
        index[i] = c;
        sign[i] = us[i][c] > 0 ? 1.0 : -1.0;
      }
    }
    basis = index[i] >= 0;
  }
  double det;
  if (basis) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) Rpm[i][j] = sign[i] * sign[j] * rotation[index[j]][index[i]];  // row i, column j
    const glm::dmat3 P(u0, u1, u2);
    det = glm::determinant(P) < 0.0 ? -1.0 : 1.0;
  } else {
    const glm::dmat3 P(u0, u1, u2);
    det = glm::determinant(P) < 0.0 ? -1.0 : 1.0;
    const glm::dmat3 Rp = glm::transpose(P) * rotation * P;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) Rpm[i][j] = Rp[j][i];
  }
  auto r = [&](int row, int col) { return Rpm[row][col]; };
  // Rx(a) Ry(b) Rz(c) = [ cb cc, -cb sc, sb ; ..., ..., -sa cb ; ..., ..., ca cb ]
  // Rx(a) Ry(b) Rz(c) = [ cb cc, -cb sc, sb ; ..., ..., -sa cb ; ..., ..., ca cb ].
  // a from the last column; then c from entries that stay well conditioned near gimbal lock
  // (ca r10 + sa r20 = sc, ca r11 + sa r21 = cc), so a and c always rebuild R together
  // (after Day, "Extracting Euler angles from a rotation matrix").
  const double a = std::atan2(-r(1, 2), r(2, 2));
  const double b = std::atan2(std::clamp(r(0, 2), -1.0, 1.0), std::hypot(r(0, 0), r(0, 1)));
  // cos a and sin a straight from the entries (r22 = ca cb, -r12 = sa cb with cb >= 0), which
  // saves the trigonometry; at gimbal lock they vanish and a = atan2(0, 0) = 0.
  const double h = std::hypot(r(1, 2), r(2, 2));
  const double ca = h > 1e-12 ? r(2, 2) / h : std::cos(a), sa = h > 1e-12 ? -r(1, 2) / h : std::sin(a);
  const double c = std::atan2(ca * r(1, 0) + sa * r(2, 0), ca * r(1, 1) + sa * r(2, 1));
  EulerAngles out;
  out.first = glm::dvec3(a, b, c);
  out.second = glm::dvec3(a + std::numbers::pi, std::numbers::pi - b, c + std::numbers::pi);
  out.first *= det;
  out.second *= det;
  for (int i = 0; i < 3; ++i) {
    out.first[i] = wrapAngle(out.first[i]);
    out.second[i] = wrapAngle(out.second[i]);
  }
  return out;
}

FastEulerOrder fastEulerOrder(const char* order) {
  FastEulerOrder e{};
  for (int i = 0; i < 3; ++i) {
    e.index[i] = order[i] - 'X';
    e.sign[i] = 1.0f;
  }
  // det of the permutation matrix: +1 for even permutations (XYZ, YZX, ZXY).
  const bool even = (e.index[0] + 1) % 3 == e.index[1];
  e.det = even ? 1.0f : -1.0f;
  return e;
}

// atan2 to about 1e-8 rad, several times cheaper than libm's: octant reduction to [0, 1],
// then atan(x) = pi/6 + atan((x - 1/sqrt 3) / (1 + x/sqrt 3)) above tan(pi/12), and five
// terms of the series on |t| <= tan(pi/12) (remainder below t^11 / 11 = 5e-8).
namespace {
double fastAtan2(double y, double x) {
  const double ax = std::fabs(x), ay = std::fabs(y);
  if (ax == 0.0 && ay == 0.0) return 0.0;
  const bool swap = ay > ax;
  double t = swap ? ax / ay : ay / ax;  // in [0, 1]
  double base = 0.0;
  constexpr double kTan15 = 0.26794919243112270, kInvSqrt3 = 0.57735026918962576;
  if (t > kTan15) {
    t = (t - kInvSqrt3) / (1.0 + t * kInvSqrt3);
    base = std::numbers::pi / 6.0;
  }
  const double t2 = t * t;
  double a = base + t * (1.0 + t2 * (-1.0 / 3 + t2 * (1.0 / 5 + t2 * (-1.0 / 7 + t2 * (1.0 / 9 + t2 * (-1.0 / 11))))));
  if (swap) a = std::numbers::pi / 2 - a;
  if (x < 0) a = std::numbers::pi - a;
  return y < 0 ? -a : a;
}
}  // namespace

void fastEuler(const FastEulerOrder& e, const glm::quat& q, float (&first)[3], float (&second)[3]) {
  const glm::mat3 R = glm::mat3_cast(q);
  auto r = [&](int i, int j) { return static_cast<double>(R[e.index[j]][e.index[i]]); };  // (P^T R P)(i, j)
  const double h = std::sqrt(r(1, 2) * r(1, 2) + r(2, 2) * r(2, 2));
  // At gimbal lock h vanishes: a = 0 and c carries the whole rotation.
  const double a = h > 1e-7 ? fastAtan2(-r(1, 2), r(2, 2)) : 0.0;
  const double b = fastAtan2(std::clamp(r(0, 2), -1.0, 1.0), std::sqrt(r(0, 0) * r(0, 0) + r(0, 1) * r(0, 1)));
  const double ca = h > 1e-7 ? r(2, 2) / h : 1.0, sa = h > 1e-7 ? -r(1, 2) / h : 0.0;
  const double c = fastAtan2(ca * r(1, 0) + sa * r(2, 0), ca * r(1, 1) + sa * r(2, 1));
  const double pi = std::numbers::pi;
  first[0] = static_cast<float>(e.det * a);
  first[1] = static_cast<float>(e.det * b);
  first[2] = static_cast<float>(e.det * c);
  second[0] = static_cast<float>(e.det * (a > 0 ? a - pi : a + pi));
  second[1] = static_cast<float>(e.det * (b > 0 ? pi - b : -pi - b));
  second[2] = static_cast<float>(e.det * (c > 0 ? c - pi : c + pi));
}

}  // namespace kine
