// Eight single-precision lanes (GCC vector extensions) for the per-cell loops. The compiler
// maps them to one AVX register or two SSE registers; every operation is lane-wise IEEE
// arithmetic, so the results are the same on either, and sums kept in fixed lanes do not
// depend on the vector width. Internal to core.
#pragma once

#include <cstdint>
#include <cstring>

namespace covsim::lanes {

constexpr int kWidth = 8;
typedef float vf __attribute__((vector_size(32)));
typedef int vi __attribute__((vector_size(32)));
typedef std::uint8_t vb __attribute__((vector_size(8)));

inline vf splat(float x) { return vf{x, x, x, x, x, x, x, x}; }
inline vf vmax(vf a, vf b) { return a > b ? a : b; }
inline vf vmin(vf a, vf b) { return a < b ? a : b; }
inline vf vselect(vi m, vf a, vf b) { return m ? a : b; }
inline vf ones(vi m) { return vselect(m, splat(1.0f), splat(0.0f)); }
inline vi bits(vf v) {
  vi r;
  std::memcpy(&r, &v, sizeof r);
  return r;
}
inline vf from_bits(vi v) {
  vf r;
  std::memcpy(&r, &v, sizeof r);
  return r;
}

/// Lane masks of eight domain-mask bytes (true where the byte is non-zero).
inline vi mask_lanes(const std::uint8_t* p) {
  vb b;
  std::memcpy(&b, p, sizeof b);
  return __builtin_convertvector(b, vi) != 0;
}

/// True when some lane of m is set.
inline bool any(vi m) {
  std::uint64_t w[4];
  std::memcpy(w, &m, sizeof w);
  return (w[0] | w[1] | w[2] | w[3]) != 0;
}

inline double sum(vf v) {
  double s = 0.0;
  for (int l = 0; l < kWidth; ++l) s += static_cast<double>(v[l]);
  return s;
}

/// Q += dq on eight cells, and the change of the sums of h(C* - Q) = max(0, C* - Q)^3,
/// h'(C* - Q) and of the number of cells that reached C*.
struct CoverageDelta {
  vf dh{}, dhp{}, covered{};

  void add(vf& q, vf dq, float c_star) {
    const vf w0 = vmax(c_star - q, splat(0.0f));
    q += dq;
    const vf w1 = vmax(c_star - q, splat(0.0f));
    dh += w1 * w1 * w1 - w0 * w0 * w0;
    dhp += 3.0f * (w1 * w1 - w0 * w0);
    covered += ones((w0 > 0.0f) & (w1 <= 0.0f));
  }
};

/// Q += dq on eight cells, counting only the cells that reached C*.
struct CoveredCount {
  vf covered{};

  void add(vf& q, vf dq, float c_star) {
    const vi before = q < c_star;
    q += dq;
    covered += ones(before & (q >= c_star));
  }
};

}  // namespace covsim::lanes
