#include "kine/ik.h"


#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Dense>
#include <glm/gtc/quaternion.hpp>
#include <glm/geometric.hpp>

#include "kine/rotation.h"

namespace kine {

namespace {

using dvec3 = glm::dvec3;
using dmat3 = glm::dmat3;
using dquat = glm::dquat;

dvec3 toD(const glm::vec3& v) { return dvec3(v); }
dquat toD(const glm::quat& q) { return dquat(q.w, q.x, q.y, q.z); }

dmat3 rotationAbout(const dvec3& u, double a) { return glm::mat3_cast(glm::angleAxis(a, u)); }

// Any unit vector perpendicular to v (|v| = 1).
dvec3 perpendicular(const dvec3& v) {
  const dvec3 helper = std::fabs(v.x) < 0.9 ? dvec3(1, 0, 0) : dvec3(0, 1, 0);
  return glm::normalize(glm::cross(v, helper));
}

// How far the angles are outside their limits, summed (0 when inside).
double limitExcess(std::span<const Dof> dofs, const double* a) {
  double e = 0.0;
  for (std::size_t k = 0; k < dofs.size(); ++k) {
    e += std::max(0.0, dofs[k].min_radians - a[k]) + std::max(0.0, a[k] - dofs[k].max_radians);
  }
  return e;
}

// The angle plus or minus a turn, whichever lies in (or nearest) the DOF's limits: a limit
// at 180 degrees and an angle wrapped to -179.99 are the same rotation.
double nearestRepresentative(double a, const Dof& dof) {
  const double turn = 2.0 * std::numbers::pi;
  auto excess = [&](double x) { return std::max(0.0, dof.min_radians - x) + std::max(0.0, x - dof.max_radians); };
  double best = a;
  for (const double x : {a - turn, a + turn}) {
    if (excess(x) < excess(best)) best = x;
  }
  return best;
}

// At gimbal lock (middle angle +-90 degrees) (a0 + t, a1, a2 + k t) is one rotation for every
// t, with k = +1 or -1: choose t so that the outer angles sit within their limits.
void tradeAtGimbalLock(std::span<const Dof> dofs, const dvec3 (&u)[3], const dmat3& R, double* x) {
  if (std::fabs(std::cos(x[1])) > 1e-6) return;
  auto error = [&](double k) {
    const dmat3 M = composeRotation(dvec3(x[0] + 0.1, x[1], x[2] + 0.1 * k), u[0], u[1], u[2]);
    double e = 0;
    for (int c = 0; c < 3; ++c) e += glm::length(M[c] - R[c]);
    return e;
  };
  const double k = error(1.0) < error(-1.0) ? 1.0 : -1.0;
  double lo = dofs[0].min_radians - x[0], hi = dofs[0].max_radians - x[0];
  const double lo2 = k > 0 ? dofs[2].min_radians - x[2] : x[2] - dofs[2].max_radians;
  const double hi2 = k > 0 ? dofs[2].max_radians - x[2] : x[2] - dofs[2].min_radians;
  lo = std::max(lo, lo2);
  hi = std::min(hi, hi2);
  const double t = lo <= hi ? std::clamp(0.0, lo, hi) : 0.5 * (lo + hi);
  x[0] += t;
  x[2] += k * t;
}

// Angles of a joint's DOFs reproducing `relative` (the rotation after the rest rotation).
void anglesOf(std::span<const Dof> dofs, const dquat& relative, double* out) {
  const std::size_t n = dofs.size();
  if (n == 0) return;
  if (n == 1) {
    const dvec3 u = toD(dofs[0].axis);
    // Swing-twist: the twist about u of the relative rotation.
    const double along = relative.x * u.x + relative.y * u.y + relative.z * u.z;
    out[0] = wrapAngle(2.0 * std::atan2(along, relative.w));
    return;
  }
  dvec3 u[3] = {toD(dofs[0].axis), toD(dofs[1].axis), dvec3(0)};
  if (n >= 3) u[2] = toD(dofs[2].axis);
  else u[2] = glm::normalize(glm::cross(u[0], u[1]));
  const EulerAngles e = decomposeRotation(glm::mat3_cast(relative), u[0], u[1], u[2]);
  double a[3] = {e.first.x, e.first.y, e.first.z};
  double b[3] = {e.second.x, e.second.y, e.second.z};
  for (std::size_t k = 0; k < n; ++k) {
    a[k] = nearestRepresentative(a[k], dofs[k]);
    b[k] = nearestRepresentative(b[k], dofs[k]);
  }
  if (n == 3) {
    const dmat3 R = glm::mat3_cast(relative);
    tradeAtGimbalLock(dofs, u, R, a);
    tradeAtGimbalLock(dofs, u, R, b);
  }
  // Two DOFs: the third angle is dropped, so prefer the branch that needs less of it.
  double scoreA = limitExcess(dofs, a), scoreB = limitExcess(dofs, b);
  if (n == 2) {
    scoreA += std::fabs(a[2]);
    scoreB += std::fabs(b[2]);
  }
  const double* best = scoreB < scoreA ? b : a;
  for (std::size_t k = 0; k < n; ++k) out[k] = best[k];
}

void clampToLimits(std::span<const Dof> dofs, double* a) {
  for (std::size_t k = 0; k < dofs.size(); ++k) a[k] = std::clamp<double>(a[k], dofs[k].min_radians, dofs[k].max_radians);
}

// The chain's geometry in double, with the parent's world transform fixed.
struct ChainGeometry {
  dquat parent_rotation;
  dvec3 shoulder;  // world position of the upper joint
  dvec3 o_f;       // middle joint in the upper joint's frame
  dvec3 g;         // rest_m * end offset: end joint relative to the middle joint, in the upper frame at theta 0
  dvec3 h;         // hinge axis in the upper frame
};

dvec3 endInUpper(const ChainGeometry& c, double theta) { return c.o_f + rotationAbout(c.h, theta) * c.g; }

// World end position and the Jacobian columns for the upper DOFs then the hinge.
dvec3 endWorld(const Skeleton& s, const TwoBoneChain& chain, const ChainGeometry& c, const double* a,
               Eigen::Matrix<double, 3, 4>* jacobian) {
  const std::span<const Dof> dofs = s.dofs(chain.upper);
  const int n = static_cast<int>(dofs.size());
  dquat q = c.parent_rotation * toD(s.restRotation(chain.upper));
  dvec3 axes[3];
  for (int k = 0; k < n; ++k) {
    axes[k] = q * toD(dofs[k].axis);
    q = q * glm::angleAxis(a[k], toD(dofs[k].axis));
  }
  const double theta = a[n];
  const dvec3 end = c.shoulder + q * endInUpper(c, theta);
  if (jacobian) {
    jacobian->setZero();
    for (int k = 0; k < n; ++k) {
      const dvec3 col = glm::cross(axes[k], end - c.shoulder);
      jacobian->col(k) << col.x, col.y, col.z;
    }
    const dvec3 elbow = c.shoulder + q * c.o_f;
    const dvec3 col = glm::cross(q * c.h, end - elbow);
    jacobian->col(n) << col.x, col.y, col.z;
  }
  return end;
}

}  // namespace

void validateChain(const Skeleton& s, const TwoBoneChain& c) {
  const int n = s.jointCount();
  auto valid = [n](int j) { return j >= 0 && j < n; };
  if (!valid(c.upper) || !valid(c.middle) || !valid(c.end)) {
    throw std::invalid_argument("two-bone chain: expected three joints of the skeleton");
  }
  if (s.parent(c.middle) != c.upper || s.parent(c.end) != c.middle) {
    throw std::invalid_argument("two-bone chain '" + s.name(c.upper) + "' > '" + s.name(c.middle) + "' > '" +
                                s.name(c.end) + "': expected each joint to be the child of the one before");
  }
  if (s.dofs(c.middle).size() != 1) {
    throw std::invalid_argument("two-bone chain: expected '" + s.name(c.middle) + "' to be a hinge with one DOF, got " +
                                std::to_string(s.dofs(c.middle).size()));
  }
  const std::span<const Dof> u = s.dofs(c.upper);
  if (u.empty() || u.size() > 3) {
    throw std::invalid_argument("two-bone chain: expected '" + s.name(c.upper) + "' to have 1 to 3 DOFs, got " +
                                std::to_string(u.size()));
  }
  for (std::size_t i = 0; i < u.size(); ++i) {
    for (std::size_t k = i + 1; k < u.size(); ++k) {
      if (std::fabs(glm::dot(u[i].axis, u[k].axis)) > 1e-4f) {
        throw std::invalid_argument("two-bone chain: expected the DOF axes of '" + s.name(c.upper) + "' to be perpendicular");
      }
    }
  }
}

void jointAngles(const Skeleton& s, const Pose& pose, int joint, float* radians) {
  const dquat relative = glm::inverse(toD(s.restRotation(joint))) * toD(pose.local_rotations[joint]);
  double a[3] = {0, 0, 0};
  anglesOf(s.dofs(joint), relative, a);
  for (std::size_t k = 0; k < s.dofs(joint).size() && k < 3; ++k) radians[k] = static_cast<float>(a[k]);
}

namespace {
// Step 1 of solveTwoBoneIk: the hinge angle within [lo, hi] that puts the end joint at
// distance d from the upper joint. |o_f + R(h, t) g|^2 = d^2 reduces to
// (A - C) cos t + B sin t = K; of its roots, the limits and the extremes, the closest.
double hingeForDistance(const ChainGeometry& c, double lo, double hi, double d) {
  const double A = glm::dot(c.o_f, c.g), B = glm::dot(c.o_f, glm::cross(c.h, c.g));
  const double C = glm::dot(c.o_f, c.h) * glm::dot(c.g, c.h);
  const double K = 0.5 * (d * d - glm::dot(c.o_f, c.o_f) - glm::dot(c.g, c.g)) - C;
  const double M = std::hypot(A - C, B), phi = std::atan2(B, A - C);
  double candidates[6];
  int count = 0;
  candidates[count++] = lo;
  candidates[count++] = hi;
  if (M > 0.0) {
    const double r = std::acos(std::clamp(K / M, -1.0, 1.0));
    candidates[count++] = wrapAngle(phi + r);
    candidates[count++] = wrapAngle(phi - r);
    candidates[count++] = wrapAngle(phi);
    candidates[count++] = wrapAngle(phi + std::numbers::pi);
  }
  double theta = std::clamp(0.5 * (lo + hi), lo, hi), bestGap = INFINITY;
  for (int k = 0; k < count; ++k) {
    double t = candidates[k];
    // Angles may be represented 2 pi apart from the limit interval.
    if (t < lo - 1e-12) t += 2.0 * std::numbers::pi;
    if (t > hi + 1e-12) t -= 2.0 * std::numbers::pi;
    t = std::clamp(t, lo, hi);
    const double gap = std::fabs(glm::length(endInUpper(c, t)) - d);
    if (gap < bestGap - 1e-15) {
      bestGap = gap;
      theta = t;
    }
  }
  return theta;
}

// Step 3 of solveTwoBoneIk: a bounded damped least-squares search of the angles (the upper
// joint's, then the hinge's, within their limits) from `angles`, toward the target.
void searchWithinLimits(const Skeleton& s, const TwoBoneChain& chain, const ChainGeometry& c, std::span<const Dof> upperDofs, double lo,
                        double hi, const dvec3& target, const IkOptions& options, double (&angles)[4]) {
  const int nu = static_cast<int>(upperDofs.size());
  Eigen::Matrix<double, 3, 4> J;
  double trial[4];
  double lambda = 1e-3;
  dvec3 end = endWorld(s, chain, c, angles, &J);
  double err = glm::length(target - end);
  const int nv = nu + 1;
  for (int it = 0; it < options.max_iterations && err > 1e-10; ++it) {
    const dvec3 e = target - end;
    // Columns of DOFs pinned at a limit and pushed outward do not move.
    Eigen::Matrix<double, 3, 4> Ja = J;
    const Eigen::Vector3d ev(e.x, e.y, e.z);
    for (int k = 0; k < nv; ++k) {
      const double lo_k = k < nu ? upperDofs[k].min_radians : lo;
      const double hi_k = k < nu ? upperDofs[k].max_radians : hi;
      const double push = Ja.col(k).dot(ev);
      if ((angles[k] <= lo_k && push < 0) || (angles[k] >= hi_k && push > 0)) Ja.col(k).setZero();
    }
    const Eigen::Matrix3d JJt = Ja * Ja.transpose() + lambda * lambda * Eigen::Matrix3d::Identity();
    const Eigen::Vector4d step = Ja.transpose() * JJt.ldlt().solve(ev);
    for (int k = 0; k < 4; ++k) trial[k] = k < nv ? angles[k] + step[k] : 0.0;
    clampToLimits(upperDofs, trial);
    trial[nu] = std::clamp(trial[nu], lo, hi);
    Eigen::Matrix<double, 3, 4> Jt;
    const dvec3 endT = endWorld(s, chain, c, trial, &Jt);
    const double errT = glm::length(target - endT);
    if (errT < err) {
      std::copy(trial, trial + 4, angles);
      end = endT;
      J = Jt;
      err = errT;
      lambda = std::max(lambda * 0.3, 1e-9);
    } else {
      lambda *= 10.0;
      if (lambda > 1e3) break;
    }
  }
}
}  // namespace

IkResult solveTwoBoneIk(const Skeleton& s, Pose& pose, const TwoBoneChain& chain, const glm::vec3& target_f,
                        const glm::vec3& pole_f, const IkOptions& options) {
  forwardKinematics(s, pose);
  const std::span<const Dof> upperDofs = s.dofs(chain.upper);
  const Dof& hinge = s.dofs(chain.middle)[0];
  const int nu = static_cast<int>(upperDofs.size());
  const int parent = s.parent(chain.upper);

  ChainGeometry c;
  c.parent_rotation = parent >= 0 ? toD(pose.world[parent].rotation) : dquat(1, 0, 0, 0);
  c.shoulder = toD(pose.world[chain.upper].translation);
  const dquat restM = toD(s.restRotation(chain.middle));
  c.o_f = toD(s.restOffset(chain.middle));
  c.g = restM * toD(s.restOffset(chain.end));
  c.h = glm::normalize(restM * toD(hinge.axis));
  const double lo = hinge.min_radians, hi = hinge.max_radians;
  const dvec3 target = toD(target_f);

  // 1. Hinge angle from the distance (hingeForDistance).
  const double d = glm::length(target - c.shoulder);
  const double theta = hingeForDistance(c, lo, hi, d);

  // 2. Upper joint: turn its frame so that the end points at the target and the middle
  //    joint swings toward the pole. Basis e in the upper frame maps onto basis f in the world.
  auto basis = [&](double t, dvec3& e1, dvec3& e2, dvec3& e3) {
    e1 = glm::normalize(endInUpper(c, t));
    e3 = c.h - glm::dot(c.h, e1) * e1;
    e3 = glm::length(e3) > 1e-9 ? glm::normalize(e3) : perpendicular(e1);
    e2 = glm::cross(e3, e1);
  };
  dvec3 e1, e2, e3;
  basis(theta, e1, e2, e3);
  // Which side of the upper-to-end line the middle joint bulges to, in e2 terms. A straight
  // chain bulges nowhere; take the side it bends to, from a bent configuration.
  double side = glm::dot(c.o_f - glm::dot(c.o_f, e1) * e1, e2);
  if (std::fabs(side) < 1e-9) {
    dvec3 m1, m2, m3;
    const double bent = std::fabs(hi) > std::fabs(lo) ? 0.5 * hi : 0.5 * lo;
    basis(bent, m1, m2, m3);
    side = glm::dot(c.o_f - glm::dot(c.o_f, m1) * m1, m2);
  }
  const double sign = side < 0.0 ? -1.0 : 1.0;

  const dquat upperWorldNow = toD(pose.world[chain.upper].rotation);
  dvec3 f1 = target - c.shoulder;
  f1 = d > 1e-12 ? f1 / d : glm::normalize(upperWorldNow * endInUpper(c, theta));
  dvec3 poleDir = toD(pole_f);
  dvec3 pole = poleDir - glm::dot(poleDir, f1) * f1;
  if (glm::length(pole) < 1e-9) {
    const dvec3 elbowNow = upperWorldNow * c.o_f;
    pole = elbowNow - glm::dot(elbowNow, f1) * f1;
  }
  pole = glm::length(pole) > 1e-9 ? glm::normalize(pole) : perpendicular(f1);
  const dvec3 f2 = sign * pole, f3 = glm::cross(f1, f2);
  const dmat3 F(f1, f2, f3), E(e1, e2, e3);
  const dmat3 upperWorld = F * glm::transpose(E);
  const dquat upperLocal = glm::inverse(c.parent_rotation) * glm::quat_cast(upperWorld);
  const dquat upperRelative = glm::inverse(toD(s.restRotation(chain.upper))) * upperLocal;

  double angles[4] = {0, 0, 0, 0};
  anglesOf(upperDofs, upperRelative, angles);
  angles[nu] = theta;

  // 3. Keep the analytic pose if it reproduces the target direction within the limits;
  //    otherwise search the bounded box of angles from its clamped version.
  const double kLimitSlack = 1e-9;
  const bool insideLimits = limitExcess(upperDofs, angles) <= kLimitSlack;
  clampToLimits(upperDofs, angles);
  dvec3 end = endWorld(s, chain, c, angles, nullptr);
  const dvec3 analyticEnd = c.shoulder + upperWorld * endInUpper(c, theta);
  const bool exact = insideLimits && glm::length(end - analyticEnd) < 1e-9;
  if (!exact) searchWithinLimits(s, chain, c, upperDofs, lo, hi, target, options, angles);

  float upperF[3] = {0, 0, 0};
  for (int k = 0; k < nu; ++k) upperF[k] = static_cast<float>(angles[k]);
  const float hingeF = static_cast<float>(angles[nu]);
  pose.local_rotations[chain.upper] = dofRotation(s, chain.upper, std::span<const float>(upperF, nu));
  pose.local_rotations[chain.middle] = dofRotation(s, chain.middle, std::span<const float>(&hingeF, 1));
  forwardKinematics(s, pose);
  IkResult result;
  std::copy(upperF, upperF + 3, result.upper_radians);
  result.middle_radians = hingeF;
  result.residual = glm::length(pose.world[chain.end].translation - target_f);
  result.reached = result.residual <= options.tolerance;
  return result;
}

}  // namespace kine

namespace kine {

float solveTwoBoneIkUnconstrained(const Skeleton& s, Pose& pose, const TwoBoneChain& chain, const glm::vec3& target,
                                  const glm::vec3& pole) {
  forwardKinematics(s, pose);
  const glm::dvec3 a(pose.world[chain.upper].translation), b(pose.world[chain.middle].translation), c(pose.world[chain.end].translation);
  const glm::dvec3 t(target);
  const double lab = glm::length(b - a), lcb = glm::length(c - b);
  if (lab < 1e-9 || lcb < 1e-9) return glm::distance(pose.world[chain.end].translation, target);
  const double eps = 1e-6;
  const double lat = std::clamp(glm::length(t - a), std::fabs(lab - lcb) + eps, lab + lcb - eps);
  auto angle = [](glm::dvec3 u, glm::dvec3 v) {
    const double lu = glm::length(u), lv = glm::length(v);
    if (lu < 1e-12 || lv < 1e-12) return 0.0;
    return std::acos(std::clamp(glm::dot(u / lu, v / lv), -1.0, 1.0));
  };
  // The current bend plane; a straight chain bends toward the pole.
  glm::dvec3 axis0 = glm::cross(c - a, b - a);
  if (glm::length(axis0) < 1e-9 * lab * lab) axis0 = glm::cross(c - a, glm::dvec3(pole));
  if (glm::length(axis0) < 1e-12) return glm::distance(pose.world[chain.end].translation, target);
  axis0 = glm::normalize(axis0);
  const double ac_ab0 = angle(c - a, b - a), ba_bc0 = angle(a - b, c - b);
  const double ac_ab1 = std::acos(std::clamp((lcb * lcb - lab * lab - lat * lat) / (-2.0 * lab * lat), -1.0, 1.0));
  const double ba_bc1 = std::acos(std::clamp((lat * lat - lab * lab - lcb * lcb) / (-2.0 * lab * lcb), -1.0, 1.0));
  // Bend in the plane: turning about axis0 = (c - a) x (b - a) opens the angle at a (and at b).
  const glm::dquat r0 = glm::angleAxis(ac_ab1 - ac_ab0, axis0);
  const glm::dquat r1 = glm::angleAxis(ba_bc1 - ba_bc0, axis0);
  // Then swing the whole chain from a-c onto a-t.
  glm::dvec3 axis1 = glm::cross(c - a, t - a);
  glm::dquat r2(1, 0, 0, 0);
  if (glm::length(axis1) > 1e-12) r2 = glm::angleAxis(angle(c - a, t - a), glm::normalize(axis1));
  const glm::dquat upperW = toD(pose.world[chain.upper].rotation), middleW = toD(pose.world[chain.middle].rotation);
  const glm::dquat newUpper = r2 * r0 * upperW;
  const glm::dquat newMiddle = r2 * r0 * r1 * middleW;
  const int parent = s.parent(chain.upper);
  const glm::dquat parentW = parent >= 0 ? toD(pose.world[parent].rotation) : glm::dquat(1, 0, 0, 0);
  const glm::dquat lu = glm::normalize(glm::inverse(parentW) * newUpper), lm = glm::normalize(glm::inverse(newUpper) * newMiddle);
  pose.local_rotations[chain.upper] = glm::quat(static_cast<float>(lu.w), static_cast<float>(lu.x), static_cast<float>(lu.y), static_cast<float>(lu.z));
  pose.local_rotations[chain.middle] = glm::quat(static_cast<float>(lm.w), static_cast<float>(lm.x), static_cast<float>(lm.y), static_cast<float>(lm.z));
  forwardKinematics(s, pose);
  return glm::distance(pose.world[chain.end].translation, target);
}

}  // namespace kine
