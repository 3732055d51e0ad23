#include "kine/obb.h"

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>
#include <glm/geometric.hpp>

#include "kine/detail/obb_portable.h"

namespace kine {

namespace {
// Added to |R| so that a cross product of near-parallel edges, whose length is lost in
// rounding, never proves a separation that is not there (Ericson, Real-Time Collision
// Detection, 4.4.1).
constexpr float kParallelEpsilon = 1e-6f;
}  // namespace

namespace detail {

bool overlapsPortable(const Obb& a, const Obb& b) {
  const glm::vec3& ea = a.half_extents;
  const glm::vec3& eb = b.half_extents;
  const glm::vec3 d = b.center - a.center;
  // R[i][j] = A_i . B_j: b's axes in a's frame (glm matrices are column major: axes[i] is
  // axis i). Row i is computed just before the test along A_i needs it.
  float R[3][3];
  float AbsR[3][3];
  float t[3];
  for (int i = 0; i < 3; ++i) {
    const glm::vec3& ai = a.axes[i];
    for (int j = 0; j < 3; ++j) {
      R[i][j] = glm::dot(ai, b.axes[j]);
      AbsR[i][j] = std::fabs(R[i][j]) + kParallelEpsilon;
    }
    t[i] = glm::dot(d, ai);
    const float rb = eb[0] * AbsR[i][0] + eb[1] * AbsR[i][1] + eb[2] * AbsR[i][2];
    if (std::fabs(t[i]) > ea[i] + rb) return false;  // strict: touching overlaps
  }
  for (int j = 0; j < 3; ++j) {
    const float ra = ea[0] * AbsR[0][j] + ea[1] * AbsR[1][j] + ea[2] * AbsR[2][j];
    const float tb = t[0] * R[0][j] + t[1] * R[1][j] + t[2] * R[2][j];
    if (std::fabs(tb) > ra + eb[j]) return false;
  }
  // Edge-edge axes A_i x B_j, with (i1, i2) and (j1, j2) the other two indices in cyclic order.
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const float ra = ea[i1] * AbsR[i2][j] + ea[i2] * AbsR[i1][j];
      const float rb = eb[j1] * AbsR[i][j2] + eb[j2] * AbsR[i][j1];
      if (std::fabs(t[i2] * R[i1][j] - t[i1] * R[i2][j]) > ra + rb) return false;
    }
  }
  return true;
}

}  // namespace detail

#if defined(__SSE2__)

namespace {
static_assert(sizeof(Obb) == 15 * sizeof(float), "Obb is center, axes, half_extents packed as floats");
// Lanes 0-2 from three floats; lane 3 is whatever float follows (the next member of the Obb).
// Lane 3 never reaches a result: every comparison mask is cut to its low three bits.
inline __m128 load3(const float* p) { return _mm_loadu_ps(p); }
// The half extents are the Obb's last member: load the four floats ending there and shift.
inline __m128 loadLast3(const float* p) {
  const __m128 v = _mm_loadu_ps(p - 1);
  return _mm_shuffle_ps(v, v, _MM_SHUFFLE(3, 3, 2, 1));
}
inline __m128 absolute(__m128 v) { return _mm_andnot_ps(_mm_set1_ps(-0.0f), v); }
template <int i>
inline __m128 broadcast(__m128 v) {
  return _mm_shuffle_ps(v, v, _MM_SHUFFLE(i, i, i, i));
}
// (v1, v2, v0, w) and (v2, v0, v1, w): lane j holds v[(j+1)%3] and v[(j+2)%3].
inline __m128 next1(__m128 v) { return _mm_shuffle_ps(v, v, _MM_SHUFFLE(3, 0, 2, 1)); }
inline __m128 next2(__m128 v) { return _mm_shuffle_ps(v, v, _MM_SHUFFLE(3, 1, 0, 2)); }
}  // namespace

// The same 15 tests as detail::overlapsPortable, three at a time in SSE lanes (lane 3 is
// ignored). Each group of three costs one branch: on random pairs the
// outcome is unpredictable, and fewer branches mean fewer mispredictions.
bool overlaps(const Obb& a, const Obb& b) {
  const float* A = &a.axes[0][0];
  const float* B = &b.axes[0][0];
  // Columns of a's axes transposed: ax = (A0.x, A1.x, A2.x), so A^T v = ax vx + ay vy + az vz.
  __m128 ax = load3(A), ay = load3(A + 3), az = load3(A + 6), aw = _mm_setzero_ps();
  _MM_TRANSPOSE4_PS(ax, ay, az, aw);
  auto inA = [&](__m128 v) {
    return _mm_add_ps(_mm_add_ps(_mm_mul_ps(ax, broadcast<0>(v)), _mm_mul_ps(ay, broadcast<1>(v))),
                      _mm_mul_ps(az, broadcast<2>(v)));
  };
  const __m128 eps = _mm_set1_ps(kParallelEpsilon);
  const __m128 ea = loadLast3(&a.half_extents[0]);
  const __m128 eb = loadLast3(&b.half_extents[0]);
  const __m128 t = inA(_mm_sub_ps(load3(&b.center[0]), load3(&a.center[0])));
  // Column j of R: b's axis j in a's frame.
  __m128 c0 = inA(load3(B)), c1 = inA(load3(B + 3)), c2 = inA(load3(B + 6));
  const __m128 abs0 = _mm_add_ps(absolute(c0), eps), abs1 = _mm_add_ps(absolute(c1), eps),
               abs2 = _mm_add_ps(absolute(c2), eps);

  // Face axes of a: |t_i| > ea_i + sum_j AbsR[i][j] eb_j.
  {
    const __m128 rb = _mm_add_ps(_mm_add_ps(_mm_mul_ps(abs0, broadcast<0>(eb)), _mm_mul_ps(abs1, broadcast<1>(eb))),
                                 _mm_mul_ps(abs2, broadcast<2>(eb)));
    if (_mm_movemask_ps(_mm_cmpgt_ps(absolute(t), _mm_add_ps(ea, rb))) & 7) return false;
  }
  // Rows of R (lane j = R[i][j]) for the tests over b's axes.
  __m128 r0 = c0, r1 = c1, r2 = c2, r3 = _mm_setzero_ps();
  _MM_TRANSPOSE4_PS(r0, r1, r2, r3);
  __m128 q0 = abs0, q1 = abs1, q2 = abs2, q3 = eps;
  _MM_TRANSPOSE4_PS(q0, q1, q2, q3);
  // Face axes of b: |sum_i t_i R[i][j]| > sum_i ea_i AbsR[i][j] + eb_j.
  {
    const __m128 tb = _mm_add_ps(_mm_add_ps(_mm_mul_ps(r0, broadcast<0>(t)), _mm_mul_ps(r1, broadcast<1>(t))),
                                 _mm_mul_ps(r2, broadcast<2>(t)));
    const __m128 ra = _mm_add_ps(_mm_add_ps(_mm_mul_ps(q0, broadcast<0>(ea)), _mm_mul_ps(q1, broadcast<1>(ea))),
                                 _mm_mul_ps(q2, broadcast<2>(ea)));
    if (_mm_movemask_ps(_mm_cmpgt_ps(absolute(tb), _mm_add_ps(ra, eb))) & 7) return false;
  }
  // Edge axes A_i x B_j, lanes over j:
  // |t[i2] R[i1][j] - t[i1] R[i2][j]| > ea[i1] AbsR[i2][j] + ea[i2] AbsR[i1][j]
  //                                     + eb[j1] AbsR[i][j2] + eb[j2] AbsR[i][j1].
  const __m128 eb1 = next1(eb), eb2 = next2(eb);
  auto edges = [&](__m128 ti2, __m128 Ri1, __m128 ti1, __m128 Ri2, __m128 ei1, __m128 Qi2, __m128 ei2, __m128 Qi1,
                   __m128 Qi) {
    const __m128 s = _mm_sub_ps(_mm_mul_ps(ti2, Ri1), _mm_mul_ps(ti1, Ri2));
    const __m128 ra = _mm_add_ps(_mm_mul_ps(ei1, Qi2), _mm_mul_ps(ei2, Qi1));
    const __m128 rb = _mm_add_ps(_mm_mul_ps(eb1, next2(Qi)), _mm_mul_ps(eb2, next1(Qi)));
    return _mm_cmpgt_ps(absolute(s), _mm_add_ps(ra, rb));
  };
  const __m128 t0 = broadcast<0>(t), t1 = broadcast<1>(t), t2 = broadcast<2>(t);
  const __m128 e0 = broadcast<0>(ea), e1 = broadcast<1>(ea), e2 = broadcast<2>(ea);
  const __m128 separated = _mm_or_ps(_mm_or_ps(edges(t2, r1, t1, r2, e1, q2, e2, q1, q0),    // i = 0
                                               edges(t0, r2, t2, r0, e2, q0, e0, q2, q1)),   // i = 1
                                     edges(t1, r0, t0, r1, e0, q1, e1, q0, q2));             // i = 2
  return (_mm_movemask_ps(separated) & 7) == 0;
}

#else

bool overlaps(const Obb& a, const Obb& b) { return detail::overlapsPortable(a, b); }

#endif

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
