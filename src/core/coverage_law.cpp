#include "core/coverage_law.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace covsim {

namespace {

constexpr int kLanes = 8;

// Per-row scratch; thread_local so that passes for different robots can run in parallel.
struct RowScratch {
  std::vector<float> mu, nu, hs, inside;
  void reserve(std::size_t n) {
    const std::size_t padded = (n + kLanes - 1) / kLanes * kLanes;
    if (mu.size() < padded) {
      mu.assign(padded, 0.0f);
      nu.assign(padded, 0.0f);
      hs.assign(padded, 0.0f);
      inside.assign(padded, 0.0f);
    }
  }
};

struct RowConstants {
  float dx0, h, dy, c, s, R2, alpha, alpha2, c_star, dt, apex2;
};

struct RowSums {
  double mu, nu, hs;
  std::int64_t inside;
};

// atan(t) for t in [0, 1]: t P(t^2), least-squares fit in relative error, |error| < 1e-8.
inline float atan_unit(float t) {
  const float z = t * t;
  float p = 0.002385898318830596f;
  p = p * z - 0.014100086267819056f;
  p = p * z + 0.03925355681004482f;
  p = p * z - 0.07185824360444884f;
  p = p * z + 0.10473004282145232f;
  p = p * z - 0.14153449018447017f;
  p = p * z + 0.1998467157175759f;
  p = p * z - 0.3333250940828037f;
  p = p * z + 0.9999998685690514f;
  return t * p;
}

// The footprint kernel over one row of n cells. Written branch-free over plain arrays so
// that the compiler vectorises it; the sums run in kLanes fixed lanes, so the result is the
// same whatever the vector width.
__attribute__((target_clones("avx2", "default"))) RowSums row_kernel(
    const RowConstants& k, int n, const float* q, const std::uint8_t* mask, float* dq, RowScratch& s) {
  float* mu = s.mu.data();
  float* nu = s.nu.data();
  float* hs = s.hs.data();
  float* in = s.inside.data();
  for (int i = 0; i < n; ++i) {
    const float dx = k.dx0 + static_cast<float>(i) * k.h;
    const float bx = dx * k.c + k.dy * k.s;   // body frame: along the heading
    const float by = -dx * k.s + k.dy * k.c;  // body frame: to the left
    const float rho2 = dx * dx + k.dy * k.dy;
    const float c1 = k.R2 - rho2;
    const float aby = std::fabs(by);
    const float big = std::max(bx, aby);
    const float small = std::min(std::max(bx, 0.0f), aby);
    const float t = small / std::max(big, 1e-30f);
    const float base = atan_unit(t);
    const float mag = aby > bx ? 1.5707963267948966f - base : base;
    const float phi = by < 0.0f ? -mag : mag;
    const float g = k.alpha2 - phi * phi;  // C2 C3 = alpha^2 - phi^2
    const bool inside = (c1 > 0.0f) & (g > 0.0f) & (bx > 0.0f) & (mask[i] != 0);
    const float den = g + 2.0f * k.alpha * c1;
    const float inv_den = 1.0f / (inside ? den : 1.0f);
    const float inv_rho2 = 1.0f / (inside ? rho2 : 1.0f);
    const float sv = c1 * g * inv_den;  // S = 1/(1/C1 + 1/C2 + 1/C3)
    const float gd = g * inv_den;
    const float a1 = gd * gd;                 // S^2 / C1^2
    const float cd = c1 * inv_den;
    const float b = -4.0f * k.alpha * phi * cd * cd;  // S^2 (1/C3^2 - 1/C2^2)
    const float ds_ds = 2.0f * a1 * bx + b * by * inv_rho2;  // dS/dx cos th + dS/dy sin th
    const float ds_dth = -b;
    const float w = std::max(k.c_star - q[i], 0.0f);
    const float hp = inside ? 3.0f * w * w : 0.0f;
    // The gradient has an integrable 1/rho singularity at the apex, which the midpoint rule
    // samples badly: a cell centre next to the apex would jolt u by several m/s.
    const float hp_law = rho2 > k.apex2 ? hp : 0.0f;
    mu[i] = hp_law * ds_ds;
    nu[i] = hp_law * ds_dth;
    hs[i] = hp * sv;
    in[i] = inside ? 1.0f : 0.0f;
    dq[i] = inside ? sv * k.dt : 0.0f;
  }
  const int padded = (n + kLanes - 1) / kLanes * kLanes;
  for (int i = n; i < padded; ++i) mu[i] = nu[i] = hs[i] = in[i] = 0.0f;
  float lmu[kLanes] = {}, lnu[kLanes] = {}, lhs[kLanes] = {}, lin[kLanes] = {};
  for (int i = 0; i < padded; i += kLanes) {
    for (int l = 0; l < kLanes; ++l) {
      lmu[l] += mu[i + l];
      lnu[l] += nu[i + l];
      lhs[l] += hs[i + l];
      lin[l] += in[i + l];
    }
  }
  RowSums r{0.0, 0.0, 0.0, 0};
  double cnt = 0.0;
  for (int l = 0; l < kLanes; ++l) {
    r.mu += lmu[l];
    r.nu += lnu[l];
    r.hs += lhs[l];
    cnt += lin[l];
  }
  r.inside = static_cast<std::int64_t>(cnt);
  return r;
}

}  // namespace

FootprintSums footprint_pass(const SensingParams& sp, const CoverageParams& cp, const Pose& q, double dt,
                             const CoverageMap& law_map, FootprintPatch& patch) {
  thread_local RowScratch scratch;
  patch.clear();
  FootprintSums out;
  const Grid& g = law_map.grid();
  const Bounds b = sector_bounds(sp, q);
  // Rows whose centre lies within the sector's y-extent; a cell is inside only if its centre is.
  const int iy0 = std::max(0, static_cast<int>(std::floor((b.ymin - g.ymin) / g.h - 0.5)));
  const int iy1 = std::min(g.ny - 1, static_cast<int>(std::ceil((b.ymax - g.ymin) / g.h - 0.5)));
  scratch.reserve(static_cast<std::size_t>(g.nx));
  const std::vector<float>& qv = law_map.values();
  const std::vector<std::uint8_t>& mv = law_map.mask();

  RowConstants k{};
  k.h = static_cast<float>(g.h);
  k.c = static_cast<float>(std::cos(q.theta));
  k.s = static_cast<float>(std::sin(q.theta));
  k.R2 = static_cast<float>(sp.R * sp.R);
  k.alpha = static_cast<float>(sp.alpha);
  k.alpha2 = static_cast<float>(sp.alpha * sp.alpha);
  k.c_star = static_cast<float>(cp.c_star);
  k.dt = static_cast<float>(dt);
  k.apex2 = static_cast<float>(g.h * g.h);
  double mu = 0.0, nu = 0.0, hs = 0.0;
  for (int iy = iy0; iy <= iy1; ++iy) {
    const double y = g.centre_y(iy);
    double x0 = 0.0, x1 = 0.0;
    if (!sector_row_span(sp, q, y, x0, x1)) continue;
    // One cell of slack each side: the kernel's own test decides, the span only bounds it.
    const int ix0 = std::max(0, static_cast<int>(std::ceil((x0 - g.xmin) / g.h - 0.5)) - 1);
    const int ix1 = std::min(g.nx - 1, static_cast<int>(std::floor((x1 - g.xmin) / g.h - 0.5)) + 1);
    if (ix1 < ix0) continue;
    const int n = ix1 - ix0 + 1;
    const std::size_t off = patch.dq.size();
    patch.iy.push_back(iy);
    patch.ix0.push_back(ix0);
    patch.count.push_back(n);
    patch.offset.push_back(static_cast<int>(off));
    patch.dq.resize(off + static_cast<std::size_t>(n));
    k.dx0 = static_cast<float>(g.centre_x(ix0) - q.x);
    k.dy = static_cast<float>(y - q.y);
    const std::size_t base = g.index(ix0, iy);
    const RowSums r = row_kernel(k, n, qv.data() + base, mv.data() + base, patch.dq.data() + off, scratch);
    mu += r.mu;
    nu += r.nu;
    hs += r.hs;
    out.cells_inside += r.inside;
    out.cells_visited += n;
  }
  const double area = g.cell_area();
  out.a1 = mu * area;
  out.a2 = nu * area;
  out.hS = hs * area;
  return out;
}

std::int64_t uncovered_in_patch(const CoverageMap& m, const FootprintPatch& p) {
  std::int64_t n = 0;
  const Grid& g = m.grid();
  const float c = static_cast<float>(m.c_star());
  for (std::size_t r = 0; r < p.iy.size(); ++r) {
    const std::size_t base = g.index(p.ix0[r], p.iy[r]);
    for (int k = 0; k < p.count[r]; ++k) {
      if (p.dq[p.offset[r] + k] > 0.0f && m.mask()[base + k] && m.values()[base + k] < c) ++n;
    }
  }
  return n;
}

}  // namespace covsim
