#include "kine/obb.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>
#include <glm/geometric.hpp>

namespace kine {

namespace {
// Added to |R| so that a cross product of near-parallel edges, whose length is lost in
// rounding, never proves a separation that is not there (Ericson, Real-Time Collision
// Detection, 4.4.1).
constexpr float kParallelEpsilon = 1e-6f;
}  // namespace

bool overlaps(const Obb& a, const Obb& b) {
  const glm::vec3& ea = a.half_extents;
  const glm::vec3& eb = b.half_extents;
  // R[i][j] = A_i . B_j: b's axes in a's frame. glm matrices are column major:
  // axes[i] is axis i.
  float R[3][3];
  float AbsR[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      R[i][j] = glm::dot(a.axes[i], b.axes[j]);
      AbsR[i][j] = std::fabs(R[i][j]) + kParallelEpsilon;
    }
  }
  const glm::vec3 d = b.center - a.center;
  const float t[3] = {glm::dot(d, a.axes[0]), glm::dot(d, a.axes[1]), glm::dot(d, a.axes[2])};

  // Face axes of a. Separation is strict (>), so touching boxes overlap.
  for (int i = 0; i < 3; ++i) {
    const float rb = eb[0] * AbsR[i][0] + eb[1] * AbsR[i][1] + eb[2] * AbsR[i][2];
    if (std::fabs(t[i]) > ea[i] + rb) return false;
  }
  // Face axes of b.
  for (int j = 0; j < 3; ++j) {
    const float ra = ea[0] * AbsR[0][j] + ea[1] * AbsR[1][j] + ea[2] * AbsR[2][j];
    const float tb = t[0] * R[0][j] + t[1] * R[1][j] + t[2] * R[2][j];
    if (std::fabs(tb) > ra + eb[j]) return false;
  }
  // Edge-edge axes A_i x B_j.
  float ra, rb;
  // A0 x B0
  ra = ea[1] * AbsR[2][0] + ea[2] * AbsR[1][0];
  rb = eb[1] * AbsR[0][2] + eb[2] * AbsR[0][1];
  if (std::fabs(t[2] * R[1][0] - t[1] * R[2][0]) > ra + rb) return false;
  // A0 x B1
  ra = ea[1] * AbsR[2][1] + ea[2] * AbsR[1][1];
  rb = eb[0] * AbsR[0][2] + eb[2] * AbsR[0][0];
  if (std::fabs(t[2] * R[1][1] - t[1] * R[2][1]) > ra + rb) return false;
  // A0 x B2
  ra = ea[1] * AbsR[2][2] + ea[2] * AbsR[1][2];
  rb = eb[0] * AbsR[0][1] + eb[1] * AbsR[0][0];
  if (std::fabs(t[2] * R[1][2] - t[1] * R[2][2]) > ra + rb) return false;
  // A1 x B0
  ra = ea[0] * AbsR[2][0] + ea[2] * AbsR[0][0];
  rb = eb[1] * AbsR[1][2] + eb[2] * AbsR[1][1];
  if (std::fabs(t[0] * R[2][0] - t[2] * R[0][0]) > ra + rb) return false;
  // A1 x B1
  ra = ea[0] * AbsR[2][1] + ea[2] * AbsR[0][1];
  rb = eb[0] * AbsR[1][2] + eb[2] * AbsR[1][0];
  if (std::fabs(t[0] * R[2][1] - t[2] * R[0][1]) > ra + rb) return false;
  // A1 x B2
  ra = ea[0] * AbsR[2][2] + ea[2] * AbsR[0][2];
  rb = eb[0] * AbsR[1][1] + eb[1] * AbsR[1][0];
  if (std::fabs(t[0] * R[2][2] - t[2] * R[0][2]) > ra + rb) return false;
  // A2 x B0
  ra = ea[0] * AbsR[1][0] + ea[1] * AbsR[0][0];
  rb = eb[1] * AbsR[2][2] + eb[2] * AbsR[2][1];
  if (std::fabs(t[1] * R[0][0] - t[0] * R[1][0]) > ra + rb) return false;
  // A2 x B1
  ra = ea[0] * AbsR[1][1] + ea[1] * AbsR[0][1];
  rb = eb[0] * AbsR[2][2] + eb[2] * AbsR[2][0];
  if (std::fabs(t[1] * R[0][1] - t[0] * R[1][1]) > ra + rb) return false;
  // A2 x B2
  ra = ea[0] * AbsR[1][2] + ea[1] * AbsR[0][2];
  rb = eb[0] * AbsR[2][1] + eb[1] * AbsR[2][0];
  if (std::fabs(t[1] * R[0][2] - t[0] * R[1][2]) > ra + rb) return false;
  return true;
}

void corners(const Obb& box, glm::vec3 (&out)[8]) {
  for (int k = 0; k < 8; ++k) {
    glm::vec3 p = box.center;
    for (int i = 0; i < 3; ++i) {
      const float s = (k >> i) & 1 ? 1.0f : -1.0f;
      p += box.axes[i] * (s * box.half_extents[i]);
    }
    out[k] = p;
  }
}

bool contains(const Obb& box, const glm::vec3& point, float tolerance) {
  const glm::vec3 d = point - box.center;
  for (int i = 0; i < 3; ++i) {
    if (std::fabs(glm::dot(d, box.axes[i])) > box.half_extents[i] + tolerance) return false;
  }
  return true;
}

Obb fitObb(std::span<const glm::vec3> points) {
  if (points.empty()) throw std::invalid_argument("fitObb: expected at least one point, got none");
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < points.size(); ++k) {
    const glm::vec3& p = points[k];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      throw std::invalid_argument("fitObb: expected finite coordinates, got a non-finite value at point " +
                                  std::to_string(k));
    }
    mean += Eigen::Vector3d(p.x, p.y, p.z);
  }
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const glm::vec3& p : points) {
    const Eigen::Vector3d d = Eigen::Vector3d(p.x, p.y, p.z) - mean;
    covariance += d * d.transpose();
  }
  covariance /= static_cast<double>(points.size());

  // Eigenvalues come in increasing order; take the largest spread first so that flat and
  // collinear inputs put their zero extents on the last axes.
  Eigen::Matrix3d basis = Eigen::Matrix3d::Identity();
  if (covariance.norm() > 0.0) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
    if (solver.info() == Eigen::Success) {
      basis.col(0) = solver.eigenvectors().col(2).normalized();
      basis.col(1) = solver.eigenvectors().col(1);
      basis.col(1) = (basis.col(1) - basis.col(1).dot(basis.col(0)) * basis.col(0)).normalized();
      basis.col(2) = basis.col(0).cross(basis.col(1));  // right-handed by construction
    }
  }

  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-INFINITY);
  for (const glm::vec3& p : points) {
    const Eigen::Vector3d q = basis.transpose() * Eigen::Vector3d(p.x, p.y, p.z);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Eigen::Vector3d mid = basis * (0.5 * (lo + hi));
  const Eigen::Vector3d half = 0.5 * (hi - lo);

  const bool allEqual = half.maxCoeff() == 0.0;
  const double scale = std::max({lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff(), 1e-30});
  Obb box;
  box.center = glm::vec3(mid.x(), mid.y(), mid.z());
  for (int i = 0; i < 3; ++i) {
    box.axes[i] = glm::vec3(basis(0, i), basis(1, i), basis(2, i));
    // Float rounding of the centre and axes could leave an input point a hair outside;
    // a relative pad of a few ulps keeps every point inside the float box (and makes the
    // zero extents of flat or collinear input a few ulps of the coordinates).
    box.half_extents[i] = allEqual ? 0.0f : static_cast<float>(half[i] + 4e-7 * scale);
  }
  return box;
}

}  // namespace kine
