// Single-precision lanes (GCC vector extensions) for the per-cell loops: eight (one AVX
// register or two SSE ones) or sixteen (one AVX-512 register). Every operation is lane-wise
// IEEE arithmetic with no contraction into FMA, so the results are the same on any of them;
// sums are kept in eight fixed lanes, and a sixteen-lane group adds its low then its high half
// into them, the very order of two eight-lane groups, so they do not depend on the width
// either. The sixteen-lane kernel writes its own comparisons (core/coverage_law.inc): GCC
// types a vector comparison by the target of the function it is written in. Internal to core.
#pragma once

#include <cstdint>
#include <cstring>

namespace covsim::lanes {

constexpr int kWidth = 8;
typedef float vf __attribute__((vector_size(32)));
typedef int vi __attribute__((vector_size(32)));
typedef float vf16 __attribute__((vector_size(64)));
typedef int vi16 __attribute__((vector_size(64)));

/// The lane mask type of a float vector V, and V's lane count.
template <class V>
using mask_of = decltype(V{} < V{});
template <class V>
constexpr int width_of = static_cast<int>(sizeof(V) / sizeof(float));
/// The float vector of a lane mask type.
template <class M>
struct float_for;
template <>
struct float_for<vi> {
  using type = vf;
};
template <>
struct float_for<vi16> {
  using type = vf16;
};

template <class V>
inline V splat_as(float x) {
  V v{};
  for (int l = 0; l < width_of<V>; ++l) v[l] = x;
  return v;
}
inline vf splat(float x) { return splat_as<vf>(x); }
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
inline typename float_for<M>::type ones(M m) {
  using V = typename float_for<M>::type;
  return vselect(m, splat_as<V>(1.0f), V{});
}
template <class V>
inline mask_of<V> bits(V v) {
  mask_of<V> r;
  std::memcpy(&r, &v, sizeof r);
  return r;
}
template <class M>
inline typename float_for<M>::type from_bits(M v) {
  typename float_for<M>::type r;
  std::memcpy(&r, &v, sizeof r);
  return r;
}

/// Lane masks of eight domain-mask bytes (true where the byte is non-zero): each lane tests its
/// byte in a copy of the 32-bit word that holds it (a shuffle and a test, not eight extracts).
inline vi mask_lanes(const std::uint8_t* p) {
  std::uint32_t w[2];
  std::memcpy(w, p, sizeof w);
  const int a = static_cast<int>(w[0]), b = static_cast<int>(w[1]);
  const vi v = {a, a, a, a, b, b, b, b};
  constexpr int k3 = static_cast<int>(0xff000000u);
  const vi byte = {0xff, 0xff00, 0xff0000, k3, 0xff, 0xff00, 0xff0000, k3};
  return (v & byte) != 0;
}
/// True when some lane of m is set.
template <class M>
inline bool any(M m) {
  constexpr int kWords = sizeof(M) / sizeof(std::uint64_t);
  std::uint64_t w[kWords];
  std::memcpy(w, &m, sizeof w);
  std::uint64_t r = 0;
  for (int i = 0; i < kWords; ++i) r |= w[i];
  return r != 0;
}

/// The low and high eight lanes of a sixteen-lane vector.
inline vf low(vf16 v) { return __builtin_shufflevector(v, v, 0, 1, 2, 3, 4, 5, 6, 7); }
inline vf high(vf16 v) { return __builtin_shufflevector(v, v, 8, 9, 10, 11, 12, 13, 14, 15); }
inline vi low(vi16 v) { return __builtin_shufflevector(v, v, 0, 1, 2, 3, 4, 5, 6, 7); }
inline vi high(vi16 v) { return __builtin_shufflevector(v, v, 8, 9, 10, 11, 12, 13, 14, 15); }

/// acc += x for eight lanes; for sixteen, the low half then the high half (two groups' order).
inline void add_to(vf& acc, vf x) { acc += x; }
inline void add_to(vf& acc, vf16 x) {
  acc += low(x);
  acc += high(x);
}
inline void sub_from(vf& acc, vf x) { acc -= x; }
inline void sub_from(vf& acc, vf16 x) {
  acc -= low(x);
  acc -= high(x);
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

  template <class V>
  void add(V& q, V dq, float c_star) {
    const V w0 = vmax(c_star - q, V{});
    q += dq;
    const V w1 = vmax(c_star - q, V{});
    add_to(dh, w1 * w1 * w1 - w0 * w0 * w0);
    add_to(dhp, 3.0f * (w1 * w1 - w0 * w0));
    add_to(covered, ones((w0 > 0.0f) & (w1 <= 0.0f)));
  }
};

/// Q += dq on eight cells, counting only the cells that reached C*.
struct CoveredCount {
  vf covered{};

  template <class V>
  void add(V& q, V dq, float c_star) {
    const mask_of<V> before = q < c_star;
    q += dq;
    add_to(covered, ones(before & (q >= c_star)));
  }
};

}  // namespace covsim::lanes
