#include "kine/mesh/obb_fit.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include <Eigen/Eigenvalues>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace kine {

namespace {

using glm::dvec2;
using glm::dvec3;

bool finite(const glm::vec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

void requireFinite(std::span<const glm::vec3> points, const char* who) {
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (!finite(points[k])) {
      throw std::invalid_argument(std::string(who) + ": expected finite coordinates, got a non-finite value at point " +
                                  std::to_string(k));
    }
  }
}

// ---- Vertex welding and union-find ----

struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey&) const = default;
};
struct CellHash {
  std::size_t operator()(const CellKey& k) const {
    std::uint64_t h = static_cast<std::uint64_t>(k.x) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint64_t>(k.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(k.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

// weld[i] = the first vertex within `tolerance` of vertex i (itself when none came before).
std::vector<int> weldVertices(const std::vector<glm::vec3>& vertices, double tolerance) {
  const int n = static_cast<int>(vertices.size());
  std::vector<int> weld(static_cast<std::size_t>(n));
  double magnitude = 0.0;
  for (const glm::vec3& p : vertices) magnitude = std::max({magnitude, std::fabs(double(p.x)), std::fabs(double(p.y)), std::fabs(double(p.z))});
  // Cells at least `tolerance` wide, so that a match lies in one of the 27 around a vertex;
  // never so small that a cell index overflows.
  const double cell = std::max({tolerance, magnitude * 1e-12, 1e-30});
  std::unordered_map<CellKey, std::vector<int>, CellHash> grid;
  grid.reserve(static_cast<std::size_t>(n));
  const double tolerance2 = tolerance * tolerance;
  for (int i = 0; i < n; ++i) {
    const dvec3 p(vertices[static_cast<std::size_t>(i)]);
    const CellKey key{static_cast<std::int64_t>(std::floor(p.x / cell)), static_cast<std::int64_t>(std::floor(p.y / cell)),
                      static_cast<std::int64_t>(std::floor(p.z / cell))};
    int match = -1;
    for (int dx = -1; dx <= 1 && match < 0; ++dx) {
      for (int dy = -1; dy <= 1 && match < 0; ++dy) {
        for (int dz = -1; dz <= 1 && match < 0; ++dz) {
          const auto it = grid.find({key.x + dx, key.y + dy, key.z + dz});
          if (it == grid.end()) continue;
          for (const int j : it->second) {
            const dvec3 d = dvec3(vertices[static_cast<std::size_t>(j)]) - p;
            if (glm::dot(d, d) <= tolerance2) {
              match = j;
              break;
            }
          }
        }
      }
    }
    if (match < 0) {
      grid[key].push_back(i);
      match = i;
    }
    weld[static_cast<std::size_t>(i)] = match;
  }
  return weld;
}

int findRoot(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    i = parent[static_cast<std::size_t>(i)];
  }
  return i;
}

// ---- Convex hull (qhull_r) ----

struct Hull {
  std::vector<dvec3> vertices;  // the hull's vertices
  struct Face {
    dvec3 a, b, c;
    dvec3 normal;  // outward unit normal
    double area;
  };
  std::vector<Face> faces;  // triangulated ('Qt')
  double volume = 0.0;
};

// The hull of a full-dimensional point set, or false for flat input (or when qhull gives up).
bool convexHull(std::span<const dvec3> points, Hull& hull) {
  if (points.size() < 4) return false;
  std::vector<coordT> coordinates;
  coordinates.reserve(points.size() * 3);
  for (const dvec3& p : points) coordinates.insert(coordinates.end(), {p.x, p.y, p.z});
  // Qhull reports its errors on a FILE: keep them in memory, never on the user's stderr.
  char* messages = nullptr;
  std::size_t message_bytes = 0;
  FILE* errors = open_memstream(&messages, &message_bytes);
  qhT context;
  qhT* qh = &context;
  qh_zero(qh, errors);
  char command[] = "qhull Qt";
  const int status = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coordinates.data(), False, command, nullptr, errors);
  const bool ok = status == 0;
  if (ok) {
    qh_getarea(qh, qh->facet_list);
    hull.volume = qh->totvol;
    facetT* facet;
    vertexT* vertex;
    vertexT** vertexp;
    FORALLvertices {
      const pointT* p = vertex->point;
      hull.vertices.emplace_back(p[0], p[1], p[2]);
    }
    FORALLfacets {
      dvec3 corner[3];
      int k = 0;
      FOREACHvertex_(facet->vertices) {
        if (k < 3) corner[k] = dvec3(vertex->point[0], vertex->point[1], vertex->point[2]);
        ++k;
      }
      if (k != 3) continue;  // 'Qt' triangulates every facet; a degenerate one is skipped
      const dvec3 n(facet->normal[0], facet->normal[1], facet->normal[2]);
      const double area = 0.5 * glm::length(glm::cross(corner[1] - corner[0], corner[2] - corner[0]));
      hull.faces.push_back({corner[0], corner[1], corner[2], n, area});
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int still_long = 0, total_long = 0;
  qh_memfreeshort(qh, &still_long, &total_long);
  std::fclose(errors);
  std::free(messages);
  return ok && hull.volume > 0.0 && !hull.faces.empty();
}

// ---- Box evaluation ----

// An orthonormal right-handed basis (columns) and the points' extents along it.
struct Frame {
  dvec3 axis[3];
};

Frame orthonormalized(const dvec3& a0, const dvec3& a1) {
  Frame f;
  f.axis[0] = glm::normalize(a0);
  f.axis[1] = glm::normalize(a1 - glm::dot(a1, f.axis[0]) * f.axis[0]);
  f.axis[2] = glm::cross(f.axis[0], f.axis[1]);
  return f;
}

// Two unit vectors completing n to a right-handed basis.
void planeBasis(const dvec3& n, dvec3& u, dvec3& v) {
  const dvec3 helper = std::fabs(n.x) < 0.6 ? dvec3(1, 0, 0) : (std::fabs(n.y) < 0.6 ? dvec3(0, 1, 0) : dvec3(0, 0, 1));
  u = glm::normalize(glm::cross(helper, n));
  v = glm::cross(n, u);
}

// Volume with each side padded by `pad`, so that flat boxes still compare by area.
double paddedVolume(std::span<const dvec3> points, const Frame& f, double pad) {
  dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (const dvec3& p : points) {
    for (int i = 0; i < 3; ++i) {
      const double s = glm::dot(p, f.axis[i]);
      lo[i] = std::min(lo[i], s);
      hi[i] = std::max(hi[i], s);
    }
  }
  return (hi.x - lo.x + pad) * (hi.y - lo.y + pad) * (hi.z - lo.z + pad);
}

// Andrew's monotone chain: the 2D hull, counter-clockwise, without repeated points.
std::vector<dvec2> hull2d(std::vector<dvec2> p) {
  std::sort(p.begin(), p.end(), [](const dvec2& a, const dvec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<dvec2> h(2 * p.size());
  std::size_t k = 0;
  const auto cross = [](const dvec2& o, const dvec2& a, const dvec2& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// The box with `n` as one axis and, in the plane across it, the least-area rectangle around
// the points' projections: that rectangle has a side along an edge of the projected hull.
Frame flushFrame(std::span<const dvec3> points, const dvec3& n, double pad) {
  dvec3 u, v;
  planeBasis(n, u, v);
  std::vector<dvec2> projected;
  projected.reserve(points.size());
  for (const dvec3& p : points) projected.emplace_back(glm::dot(p, u), glm::dot(p, v));
  const std::vector<dvec2> h = hull2d(std::move(projected));
  dvec2 best_direction(1, 0);
  double best_area = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < h.size(); ++i) {
    const dvec2 edge = h[(i + 1) % h.size()] - h[i];
    const double length = glm::length(edge);
    if (!(length > 0.0)) continue;
    const dvec2 e = edge / length;
    const dvec2 f(-e.y, e.x);
    double lo_e = INFINITY, hi_e = -INFINITY, lo_f = INFINITY, hi_f = -INFINITY;
    for (const dvec2& q : h) {
      const double se = glm::dot(q, e), sf = glm::dot(q, f);
      lo_e = std::min(lo_e, se);
      hi_e = std::max(hi_e, se);
      lo_f = std::min(lo_f, sf);
      hi_f = std::max(hi_f, sf);
    }
    const double area = (hi_e - lo_e + pad) * (hi_f - lo_f + pad);
    if (area < best_area) {
      best_area = area;
      best_direction = e;
    }
  }
  const dvec3 a0 = best_direction.x * u + best_direction.y * v;
  return orthonormalized(a0, glm::cross(n, a0));
}

// Principal axes (largest spread first) of a symmetric 3x3 matrix.
Frame principalFrame(const Eigen::Matrix3d& covariance) {
  if (!(covariance.norm() > 0.0)) return Frame{{dvec3(1, 0, 0), dvec3(0, 1, 0), dvec3(0, 0, 1)}};
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  if (solver.info() != Eigen::Success) return Frame{{dvec3(1, 0, 0), dvec3(0, 1, 0), dvec3(0, 0, 1)}};
  const auto column = [&](int c) {
    return dvec3(solver.eigenvectors()(0, c), solver.eigenvectors()(1, c), solver.eigenvectors()(2, c));
  };
  return orthonormalized(column(2), column(1));
}

Eigen::Matrix3d pointCovariance(std::span<const dvec3> points) {
  dvec3 mean(0.0);
  for (const dvec3& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (const dvec3& p : points) {
    const Eigen::Vector3d d(p.x - mean.x, p.y - mean.y, p.z - mean.z);
    c += d * d.transpose();
  }
  return c / static_cast<double>(points.size());
}

// Gottschalk's covariance of the hull's surface: each triangle a uniform area density.
Eigen::Matrix3d surfaceCovariance(const Hull& hull) {
  double total_area = 0.0;
  dvec3 mean(0.0);
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const Hull::Face& f : hull.faces) {
    const dvec3 m = (f.a + f.b + f.c) / 3.0;
    total_area += f.area;
    mean += f.area * m;
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) {
        second(j, k) += f.area / 12.0 * (9.0 * m[j] * m[k] + f.a[j] * f.a[k] + f.b[j] * f.b[k] + f.c[j] * f.c[k]);
      }
    }
  }
  mean /= total_area;
  second /= total_area;
  for (int j = 0; j < 3; ++j) {
    for (int k = 0; k < 3; ++k) second(j, k) -= mean[j] * mean[k];
  }
  return second;
}

dvec3 rotateAbout(const dvec3& v, const dvec3& axis, double c, double s) {
  return v * c + glm::cross(axis, v) * s + axis * glm::dot(axis, v) * (1.0 - c);
}

// Small rotations about the box's own axes, kept while they lower the volume.
Frame refine(std::span<const dvec3> points, Frame frame, int rounds, double pad) {
  double best = paddedVolume(points, frame, pad);
  double step = 8.0 * 3.14159265358979323846 / 180.0;
  for (int round = 0; round < rounds; ++round, step *= 0.5) {
    bool improved = true;
    for (int tries = 0; improved && tries < 16; ++tries) {
      improved = false;
      for (int k = 0; k < 3; ++k) {
        for (const double sign : {1.0, -1.0}) {
          const double c = std::cos(step), s = sign * std::sin(step);
          const dvec3 axis = frame.axis[k];
          Frame candidate;
          for (int i = 0; i < 3; ++i) candidate.axis[i] = rotateAbout(frame.axis[i], axis, c, s);
          candidate = orthonormalized(candidate.axis[0], candidate.axis[1]);
          const double v = paddedVolume(points, candidate, pad);
          if (v < best) {
            best = v;
            frame = candidate;
            improved = true;
          }
        }
      }
    }
  }
  return frame;
}

}  // namespace

void validateMesh(const TriangleMesh& mesh) {
  for (std::size_t k = 0; k < mesh.vertices.size(); ++k) {
    if (!finite(mesh.vertices[k])) {
      throw std::invalid_argument("mesh: expected finite coordinates, got a non-finite value at vertex " + std::to_string(k));
    }
  }
  const auto n = static_cast<long long>(mesh.vertices.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (const int i : mesh.triangles[t]) {
      if (i < 0 || i >= n) {
        throw std::invalid_argument("mesh: expected vertex indices in [0, " + std::to_string(n) + "), got " +
                                    std::to_string(i) + " in triangle " + std::to_string(t));
      }
    }
  }
}

std::vector<TriangleMesh> connectedParts(const TriangleMesh& mesh, float weld_tolerance) {
  validateMesh(mesh);
  if (!std::isfinite(weld_tolerance)) {
    throw std::invalid_argument("connectedParts: expected a finite weld tolerance, got " + std::to_string(weld_tolerance));
  }
  double tolerance = weld_tolerance;
  if (tolerance < 0.0) {
    dvec3 lo(INFINITY), hi(-INFINITY);
    for (const glm::vec3& p : mesh.vertices) {
      lo = glm::min(lo, dvec3(p));
      hi = glm::max(hi, dvec3(p));
    }
    tolerance = mesh.vertices.empty() ? 0.0 : 1e-6 * glm::length(hi - lo);
  }
  const std::vector<int> weld = weldVertices(mesh.vertices, tolerance);
  std::vector<int> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& t : mesh.triangles) {
    const int r0 = findRoot(parent, weld[static_cast<std::size_t>(t[0])]);
    for (int k = 1; k < 3; ++k) {
      const int r = findRoot(parent, weld[static_cast<std::size_t>(t[k])]);
      if (r != r0) parent[static_cast<std::size_t>(r)] = r0;
    }
  }
  std::vector<TriangleMesh> parts;
  std::vector<int> part_of_root(mesh.vertices.size(), -1);
  std::vector<int> new_index(mesh.vertices.size(), -1);  // welded vertex -> index in its part
  for (const auto& t : mesh.triangles) {
    const int root = findRoot(parent, weld[static_cast<std::size_t>(t[0])]);
    int& part = part_of_root[static_cast<std::size_t>(root)];
    if (part < 0) {
      part = static_cast<int>(parts.size());
      parts.emplace_back();
    }
    TriangleMesh& out = parts[static_cast<std::size_t>(part)];
    std::array<int, 3> renumbered{};
    for (int k = 0; k < 3; ++k) {
      const int w = weld[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])];
      int& index = new_index[static_cast<std::size_t>(w)];
      if (index < 0) {
        index = static_cast<int>(out.vertices.size());
        out.vertices.push_back(mesh.vertices[static_cast<std::size_t>(w)]);
      }
      renumbered[static_cast<std::size_t>(k)] = index;
    }
    out.triangles.push_back(renumbered);
  }
  return parts;
}

double convexHullVolume(std::span<const glm::vec3> points) {
  requireFinite(points, "convexHullVolume");
  std::vector<dvec3> p(points.begin(), points.end());
  Hull hull;
  return convexHull(p, hull) ? hull.volume : 0.0;
}

Obb fitTightObb(std::span<const glm::vec3> points, const ObbFitOptions& options) {
  if (points.empty()) throw std::invalid_argument("fitTightObb: expected at least one point, got none");
  requireFinite(points, "fitTightObb");
  if (options.max_face_candidates < 0 || options.refine_rounds < 0) {
    throw std::invalid_argument("fitTightObb: expected max_face_candidates >= 0 and refine_rounds >= 0, got " +
                                std::to_string(options.max_face_candidates) + " and " + std::to_string(options.refine_rounds));
  }
  const std::vector<dvec3> all(points.begin(), points.end());
  dvec3 lo(INFINITY), hi(-INFINITY);
  double magnitude = 0.0;
  for (const dvec3& p : all) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
    magnitude = std::max({magnitude, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
  }
  const double size = glm::length(hi - lo);
  const double pad = 1e-6 * size;  // flat boxes still compare by area

  Frame frame{{dvec3(1, 0, 0), dvec3(0, 1, 0), dvec3(0, 0, 1)}};
  Hull hull;
  if (size > 0.0 && convexHull(all, hull)) {
    const std::span<const dvec3> candidates_over(hull.vertices);
    frame = principalFrame(surfaceCovariance(hull));
    double best = paddedVolume(candidates_over, frame, pad);
    std::vector<std::size_t> order(hull.faces.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    const std::size_t tries = std::min(order.size(), static_cast<std::size_t>(options.max_face_candidates));
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(tries), order.end(),
                      [&](std::size_t a, std::size_t b) { return hull.faces[a].area > hull.faces[b].area; });
    for (std::size_t k = 0; k < tries; ++k) {
      const Frame candidate = flushFrame(candidates_over, hull.faces[order[k]].normal, pad);
      const double v = paddedVolume(candidates_over, candidate, pad);
      if (v < best) {
        best = v;
        frame = candidate;
      }
    }
    frame = refine(candidates_over, frame, options.refine_rounds, pad);
  } else if (size > 0.0) {
    // Flat or collinear: the smallest principal direction is the plane's normal.
    const Frame principal = principalFrame(pointCovariance(all));
    frame = flushFrame(all, principal.axis[2], pad);
  }

  // Extents over every input point, longest axis first (kept right-handed).
  dvec3 low(INFINITY), high(-INFINITY);
  for (const dvec3& p : all) {
    for (int i = 0; i < 3; ++i) {
      const double s = glm::dot(p, frame.axis[i]);
      low[i] = std::min(low[i], s);
      high[i] = std::max(high[i], s);
    }
  }
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int a, int b) { return high[a] - low[a] > high[b] - low[b]; });
  dvec3 axes[3] = {frame.axis[order[0]], frame.axis[order[1]], frame.axis[order[2]]};
  if (glm::dot(glm::cross(axes[0], axes[1]), axes[2]) < 0.0) axes[2] = -axes[2];
  dvec3 center(0.0);
  Obb box;
  // Float rounding of the centre, the axes and the point itself: pad so that contains()
  // holds in float for every input point.
  const double margin = size > 0.0 ? 1e-6 * std::max(magnitude, size) : 0.0;
  for (int i = 0; i < 3; ++i) {
    const int k = order[i];
    center += frame.axis[k] * (0.5 * (low[k] + high[k]));
    box.axes[i] = glm::vec3(axes[i]);
    box.half_extents[i] = static_cast<float>(0.5 * (high[k] - low[k]) + margin);
  }
  box.center = glm::vec3(center);
  return box;
}

double volume(const Obb& box) {
  return 8.0 * double(box.half_extents.x) * double(box.half_extents.y) * double(box.half_extents.z);
}

double tightness(const Obb& box, std::span<const glm::vec3> points) {
  const double hull = convexHullVolume(points);
  const double v = volume(box);
  if (hull > 0.0) return v / hull;
  return v > 0.0 ? std::numeric_limits<double>::infinity() : 1.0;
}

}  // namespace kine
