#include "scooter/twin/midphase.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>

namespace scooter::twin {
namespace {

thread_local const char* t_marked = nullptr;  // OnlyPairsAcross's flags, per body

/// Half extents of the geom's box in its own frame; false for planes and height fields (infinite
/// or not boxed: never dropped).
bool halfExtents(const mjModel* m, int g, double h[3]) {
  const mjtNum* s = m->geom_size + 3 * g;
  switch (m->geom_type[g]) {
    case mjGEOM_SPHERE:
      h[0] = h[1] = h[2] = s[0];
      return true;
    case mjGEOM_CAPSULE:
      h[0] = h[1] = s[0], h[2] = s[0] + s[1];
      return true;
    case mjGEOM_CYLINDER:
      h[0] = h[1] = s[0], h[2] = s[1];
      return true;
    case mjGEOM_BOX:
    case mjGEOM_ELLIPSOID:
      h[0] = s[0], h[1] = s[1], h[2] = s[2];
      return true;
    case mjGEOM_MESH:
      h[0] = h[1] = h[2] = m->geom_rbound[g];
      return true;  // the sphere's cube
    default:
      return false;
  }
}

/// Whether two oriented boxes are apart by more than `margin` (the 15 separating axes, Ericson,
/// Real-Time Collision Detection 4.4.1). Box k: centre c_k, axes the columns of the row-major R_k.
bool separated(const mjtNum* c1, const mjtNum* R1, const double* h1, const mjtNum* c2,
               const mjtNum* R2, const double* h2, double margin) {
  constexpr double kParallel = 1e-9;  // keeps near-parallel edge axes from giving false results
  double a[3], b[3], R[3][3], AbsR[3][3], t[3];
  for (int i = 0; i < 3; ++i) a[i] = h1[i] + margin, b[i] = h2[i];
  const double d[3] = {c2[0] - c1[0], c2[1] - c1[1], c2[2] - c1[2]};
  for (int i = 0; i < 3; ++i) {
    t[i] = d[0] * R1[i] + d[1] * R1[3 + i] + d[2] * R1[6 + i];  // in box 1's frame
    for (int j = 0; j < 3; ++j) {
      R[i][j] = R1[i] * R2[j] + R1[3 + i] * R2[3 + j] + R1[6 + i] * R2[6 + j];
      AbsR[i][j] = std::abs(R[i][j]) + kParallel;
    }
  }
  for (int i = 0; i < 3; ++i)  // box 1's axes
    if (std::abs(t[i]) > a[i] + b[0] * AbsR[i][0] + b[1] * AbsR[i][1] + b[2] * AbsR[i][2])
      return true;
  for (int j = 0; j < 3; ++j)  // box 2's axes
    if (std::abs(t[0] * R[0][j] + t[1] * R[1][j] + t[2] * R[2][j]) >
        a[0] * AbsR[0][j] + a[1] * AbsR[1][j] + a[2] * AbsR[2][j] + b[j])
      return true;
  for (int i = 0; i < 3; ++i) {  // the nine edge-edge axes
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = a[i1] * AbsR[i2][j] + a[i2] * AbsR[i1][j];
      const double rb = b[j1] * AbsR[i][j2] + b[j2] * AbsR[i][j1];
      if (std::abs(t[i2] * R[i1][j] - t[i1] * R[i2][j]) > ra + rb) return true;
    }
  }
  return false;
}

}  // namespace

int midphaseFilter(const mjModel* m, mjData* d, int g1, int g2) {
  // 1. What MuJoCo 2.2 filters itself when no callback is set (mj_contactFilter).
  if (!(m->geom_contype[g1] & m->geom_conaffinity[g2]) &&
      !(m->geom_contype[g2] & m->geom_conaffinity[g1]))
    return 1;
  const int w1 = m->body_weldid[m->geom_bodyid[g1]], w2 = m->body_weldid[m->geom_bodyid[g2]];
  if (w1 == w2) return 1;
  const int p1 = m->body_weldid[m->body_parentid[w1]], p2 = m->body_weldid[m->body_parentid[w2]];
  if (!(m->opt.disableflags & mjDSBL_FILTERPARENT) && w1 && w2 && (w1 == p2 || w2 == p1)) return 1;
  if (t_marked && t_marked[m->geom_bodyid[g1]] == t_marked[m->geom_bodyid[g2]]) return 1;
  // 2. The bounding spheres (MuJoCo's own test, which it runs after the callback: most pairs
  // end here, cheaply), then the oriented boxes, both grown by the larger margin MuJoCo could use.
  double margin = std::max(m->geom_margin[g1], m->geom_margin[g2]);
  if (m->opt.enableflags & mjENBL_OVERRIDE)
    margin = std::max(margin, static_cast<double>(m->opt.o_margin));
  const mjtNum *c1 = d->geom_xpos + 3 * g1, *c2 = d->geom_xpos + 3 * g2;
  const double r = m->geom_rbound[g1] + m->geom_rbound[g2] + margin + 1e-6;
  const double dx = c1[0] - c2[0], dy = c1[1] - c2[1], dz = c1[2] - c2[2];
  if (m->geom_rbound[g1] > 0 && m->geom_rbound[g2] > 0 && dx * dx + dy * dy + dz * dz > r * r)
    return 1;
  double h1[3], h2[3];
  if (!halfExtents(m, g1, h1) || !halfExtents(m, g2, h2)) return 0;
  return separated(d->geom_xpos + 3 * g1, d->geom_xmat + 9 * g1, h1, d->geom_xpos + 3 * g2,
                   d->geom_xmat + 9 * g2, h2, margin + 1e-6)
             ? 1
             : 0;
}

void useMidphase(bool on) { mjcb_contactfilter = on ? midphaseFilter : nullptr; }

OnlyPairsAcross::OnlyPairsAcross(const std::vector<char>& marked) : previous_(t_marked) {
  t_marked = marked.data();
}
OnlyPairsAcross::~OnlyPairsAcross() { t_marked = previous_; }

void installMidphase() {
  static std::once_flag once;
  std::call_once(once, [] { useMidphase(true); });
}

}  // namespace scooter::twin
