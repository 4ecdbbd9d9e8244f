// The per-cell loop of the footprint pass, included twice by coverage_law.cpp: once for the
// eight-lane builds (SSE2, AVX2) and once under `#pragma GCC target("arch=x86-64-v4")` for the
// sixteen-lane one. GCC gives a vector comparison the mask type of the function it is written
// in, so the comparisons and selects must be written in AVX-512 code for AVX-512 to keep them
// in mask registers (inlined from SSE2 code they are expanded lane by lane). No include guard,
// no namespace of its own; needs core/lanes.hpp, RowConstants and Lanes.

using lanes::mask_of;
using lanes::vf;
using lanes::vf16;
using lanes::vi;
using lanes::vi16;
constexpr int kLanes = lanes::kWidth;

template <class V>
inline V splat(float x) {
  return lanes::splat_as<V>(x);
}
template <class V>
inline V vmax(V a, V b) {
  return a > b ? a : b;
}
template <class V>
inline V vmin(V a, V b) {
  return a < b ? a : b;
}
template <class M, class V>
inline V vselect(M m, V a, V b) {
  return m ? a : b;
}
template <class M>
inline typename lanes::float_for<M>::type ones(M m) {
  using V = typename lanes::float_for<M>::type;
  return m ? splat<V>(1.0f) : V{};
}
/// Lane masks of eight or sixteen domain-mask bytes (true where the byte is non-zero): each
/// lane tests its byte in a copy of the 32-bit word that holds it.
inline vi mask_lanes8(const std::uint8_t* p) {
  std::uint32_t w[2];
  std::memcpy(w, p, sizeof w);
  const int a = static_cast<int>(w[0]), b = static_cast<int>(w[1]);
  const vi v = {a, a, a, a, b, b, b, b};
  constexpr int k3 = static_cast<int>(0xff000000u);
  const vi byte = {0xff, 0xff00, 0xff0000, k3, 0xff, 0xff00, 0xff0000, k3};
  return (v & byte) != 0;
}
inline vi16 mask_lanes16(const std::uint8_t* p) {
  std::uint32_t w[4];
  std::memcpy(w, p, sizeof w);
  const int a = static_cast<int>(w[0]), b = static_cast<int>(w[1]);
  const int c = static_cast<int>(w[2]), d = static_cast<int>(w[3]);
  const vi16 v = {a, a, a, a, b, b, b, b, c, c, c, c, d, d, d, d};
  constexpr int k3 = static_cast<int>(0xff000000u);
  const vi16 byte = {0xff, 0xff00, 0xff0000, k3, 0xff, 0xff00, 0xff0000, k3,
                     0xff, 0xff00, 0xff0000, k3, 0xff, 0xff00, 0xff0000, k3};
  return (v & byte) != 0;
}

// lanes::CoverageDelta::add and lanes::CoveredCount::add, written here for the same reason.
template <class V>
inline void add_delta(lanes::CoverageDelta& acc, V& q, V dq, float c_star) {
  const V w0 = vmax(c_star - q, V{});
  q += dq;
  const V w1 = vmax(c_star - q, V{});
  lanes::add_to(acc.dh, w1 * w1 * w1 - w0 * w0 * w0);
  lanes::add_to(acc.dhp, 3.0f * (w1 * w1 - w0 * w0));
  lanes::add_to(acc.covered, ones((w0 > 0.0f) & (w1 <= 0.0f)));
}
template <class V>
inline void add_covered(lanes::CoveredCount& acc, V& q, V dq, float c_star) {
  const mask_of<V> before = q < c_star;
  q += dq;
  lanes::add_to(acc.covered, ones(before & (q >= c_star)));
}

// atan(t) for t in [0, 1]: t P(t^2) with P of degree 7, a least-squares fit in relative
// error (|error| < 4e-8, below single precision). Estrin's scheme keeps the dependency chain
// short, which is what bounds this loop.
template <class V>
inline V atan_unit(V t) {
  const V z = t * t;
  const V z2 = z * z;
  const V z4 = z2 * z2;
  const V p01 = 0.9999993347899369f - 0.3332985361684279f * z;
  const V p23 = 0.19946477179988623f - 0.1390819091076637f * z;
  const V p45 = 0.09641109126103085f - 0.05589800054340731f * z;
  const V p67 = 0.021853388923843513f - 0.004052014882595998f * z;
  const V p03 = p01 + p23 * z2;
  const V p47 = p45 + p67 * z2;
  return t * (p03 + p47 * z4);
}

// Eight or sixteen cells starting at dx: law integrands against ql, the own map qo updated in
// place, S dt into dq. Lanes with in_d false (outside D, or past the row's end) change nothing.
// The same operations in the same order on every lane, whatever the width.
template <class V>
__attribute__((always_inline)) inline void cells(const RowConstants& k, V dx, mask_of<V> in_d, V ql,
                                                 V& qo, V& dq, Lanes& acc) {
  const V bx = dx * k.c + k.dy * k.s;   // body frame: along the heading
  const V by = -dx * k.s + k.dy * k.c;  // body frame: to the left
  const V rho2 = vmax(dx * dx + k.dy * k.dy, splat<V>(1e-30f));
  const V c1 = k.R2 - rho2;
  const mask_of<V> sign = lanes::bits(by) & static_cast<int>(0x80000000u);
  const V aby = lanes::from_bits(lanes::bits(by) ^ sign);  // |by|
  // Points behind (bx <= 0) get |phi| >= pi/2 > alpha, so the cone test below rejects them.
  const V base = atan_unit(vmin(vmax(bx, V{}), aby) / vmax(vmax(bx, aby), splat<V>(1e-30f)));
  const V mag = vselect(aby > bx, 1.5707963267948966f - base, base);
  const V phi = lanes::from_bits(lanes::bits(mag) | sign);  // sign of by
  const V g = k.alpha2 - phi * phi;                         // C2 C3 = alpha^2 - phi^2
  const V inside = vselect(in_d, ones((c1 > 0.0f) & (g > 0.0f)), V{});
  // One division for two reciprocals: 1/D and 1/rho^2 from 1/(D rho^2).
  const V den = vmax(g + 2.0f * k.alpha * c1, splat<V>(1e-30f));
  const V r = 1.0f / (den * rho2);
  const V inv_den = inside * rho2 * r;  // 0 outside the sector
  const V inv_rho2 = den * r;
  const V sv = c1 * g * inv_den;  // S = 1/(1/C1 + 1/C2 + 1/C3)
  const V gd = g * inv_den;
  const V a1 = gd * gd;  // S^2 / C1^2
  const V cd = c1 * inv_den;
  const V b = -4.0f * k.alpha * phi * cd * cd;         // S^2 (1/C3^2 - 1/C2^2)
  const V ds_ds = 2.0f * a1 * bx + b * by * inv_rho2;  // dS/dx cos th + dS/dy sin th
  const V wl = vmax(k.c_star - ql, V{});
  const V hp = inside * 3.0f * wl * wl;
  // The gradient has an integrable 1/rho singularity at the apex, which the midpoint rule
  // samples badly: a cell centre next to the apex would jolt u by several m/s.
  const V hp_law = vselect(rho2 > k.apex2, hp, V{});
  lanes::add_to(acc.mu, hp_law * ds_ds);
  lanes::sub_from(acc.nu, hp_law * b);  // dS/dtheta = -b
  lanes::add_to(acc.hs, hp * sv);
  lanes::add_to(acc.inside, inside);
  dq = sv * k.dt;
  add_delta(acc.own, qo, dq, k.c_star);
}

// One row of n cells, eight at a time (sixteen when Wide, where both halves are evaluated);
// the tail goes through zero-padded copies whose extra lanes have mask 0. A group of eight
// whose cells of D all have Q_i >= C* is skipped: there h and h' vanish (no law integrand, no
// change of e_i, e^_i or E), so nothing observable depends on integrating Q_i further. Returns
// the number of cells evaluated. The constants and sums are copied in, so that they stay in
// registers (the stores into the maps could alias them).
template <bool Wide>
__attribute__((always_inline)) inline int row_kernel_lanes(const RowConstants& kin, int n,
                                                           const float* ql, float* qo, float* qg,
                                                           const std::uint8_t* mask, float* dq,
                                                           bool law_is_own, Lanes& acc_io) {
  const RowConstants k = kin;
  Lanes acc = acc_io;
  const vf step = {0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f};
  int evaluated = 0;
  // Returns whether the group was evaluated; o and d come back for the caller to store.
  auto group = [&](int i, vf& o, const vf& l, vi in_d, vf& d) __attribute__((always_inline)) {
    if (!lanes::any(in_d & (o < k.c_star))) {
      d = vf{};
      return false;
    }
    const vf dx = k.dx0 + (static_cast<float>(i) + step) * k.h;
    cells(k, dx, in_d, law_is_own ? o : l, o, d, acc);
    return true;
  };
  constexpr std::size_t kBytes = sizeof(vf);
  auto full_group = [&](int i) __attribute__((always_inline)) {
    vf o, l{}, d;
    std::memcpy(&o, qo + i, kBytes);
    if (!law_is_own) std::memcpy(&l, ql + i, kBytes);
    if (group(i, o, l, mask_lanes8(mask + i), d)) {
      std::memcpy(qo + i, &o, kBytes);
      if (qg != nullptr) {
        vf gv;
        std::memcpy(&gv, qg + i, kBytes);
        add_covered(acc.global, gv, d, k.c_star);
        std::memcpy(qg + i, &gv, kBytes);
      }
      evaluated += kLanes;
    }
    std::memcpy(dq + i, &d, kBytes);
  };
  int i = 0;
  if constexpr (Wide) {
    const vf16 step16 = {0.0f, 1.0f, 2.0f,  3.0f,  4.0f,  5.0f,  6.0f,  7.0f,
                         8.0f, 9.0f, 10.0f, 11.0f, 12.0f, 13.0f, 14.0f, 15.0f};
    constexpr std::size_t kBytes16 = sizeof(vf16);
    for (; i + 2 * kLanes <= n; i += 2 * kLanes) {
      vf16 o, l{};
      std::memcpy(&o, qo + i, kBytes16);
      if (!lanes::any(mask_lanes8(mask + i) & (lanes::low(o) < k.c_star)) ||
          !lanes::any(mask_lanes8(mask + i + kLanes) & (lanes::high(o) < k.c_star))) {
        // A half is skipped: the eight-lane groups decide each half.
        full_group(i);
        full_group(i + kLanes);
        continue;
      }
      if (!law_is_own) std::memcpy(&l, ql + i, kBytes16);
      // (i + l) is exact in float, so dx is that of the two eight-lane groups.
      const vf16 dx = k.dx0 + (static_cast<float>(i) + step16) * k.h;
      vf16 d;
      cells(k, dx, mask_lanes16(mask + i), law_is_own ? o : l, o, d, acc);
      std::memcpy(qo + i, &o, kBytes16);
      if (qg != nullptr) {
        vf16 gv;
        std::memcpy(&gv, qg + i, kBytes16);
        add_covered(acc.global, gv, d, k.c_star);
        std::memcpy(qg + i, &gv, kBytes16);
      }
      evaluated += 2 * kLanes;
      std::memcpy(dq + i, &d, kBytes16);
    }
  }
  for (; i + kLanes <= n; i += kLanes) full_group(i);
  if (i < n) {
    const std::size_t m = static_cast<std::size_t>(n - i);
    vf o{}, l{}, d;
    std::uint8_t mb[kLanes] = {};
    std::memcpy(&o, qo + i, sizeof(float) * m);
    if (!law_is_own) std::memcpy(&l, ql + i, sizeof(float) * m);
    std::memcpy(mb, mask + i, m);
    if (group(i, o, l, mask_lanes8(mb), d)) {
      std::memcpy(qo + i, &o, sizeof(float) * m);
      if (qg != nullptr) {
        vf gv{};
        std::memcpy(&gv, qg + i, sizeof(float) * m);
        add_covered(acc.global, gv, d, k.c_star);
        std::memcpy(qg + i, &gv, sizeof(float) * m);
      }
      evaluated += static_cast<int>(m);
    }
    std::memcpy(dq + i, &d, sizeof(float) * m);
  }
  acc_io = acc;
  return evaluated;
}
