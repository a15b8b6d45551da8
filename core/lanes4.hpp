#pragma once
// Four doubles as one value (GCC vector extensions): one AVX register when the build targets AVX
// (RODS_ISA), two SSE2 registers otherwise (plain doubles on other processors). Every lane gets
// the IEEE operation of the scalar code it mirrors (+ - * / sqrt are correctly rounded, the build
// has no fused multiply-add), so a kernel written on D4 gives bit for bit its scalar twin's
// results; it only runs four of them at once.
#include <cmath>
#include <cstdint>
#include <cstring>
#if defined(__AVX__)
#include <immintrin.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace rods::lanes {

using D4 = double __attribute__((vector_size(32)));
using M4 = std::int64_t __attribute__((vector_size(32)));  // a lane mask: all bits set or none

inline D4 splat(double x) { return D4{x, x, x, x}; }

inline D4 sqrt(D4 x) {
#if defined(__AVX__)
  return _mm256_sqrt_pd(x);
#elif defined(__SSE2__)
  const __m128d lo = _mm_sqrt_pd(__m128d{x[0], x[1]});
  const __m128d hi = _mm_sqrt_pd(__m128d{x[2], x[3]});
  return D4{lo[0], lo[1], hi[0], hi[1]};
#else
  return D4{std::sqrt(x[0]), std::sqrt(x[1]), std::sqrt(x[2]), std::sqrt(x[3])};
#endif
}

// {lo[0], lo[1], hi[0], hi[1]}: two 16-byte loads, not four scalar ones.
inline D4 loadTwoPairs(const double* lo, const double* hi) {
#if defined(__AVX__)
  return _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(lo)), _mm_loadu_pd(hi), 1);
#else
  return D4{lo[0], lo[1], hi[0], hi[1]};
#endif
}

// Four doubles from x[0..3] and to them (no alignment needed).
inline D4 load(const double* x) {
  D4 v;
  std::memcpy(&v, x, sizeof v);
  return v;
}
inline void store(double* x, D4 v) { std::memcpy(x, &v, sizeof v); }

// Lanes of a (indices 0-3) and b (4-7) in the order i0..i3.
template <int i0, int i1, int i2, int i3>
inline D4 pick(D4 a, D4 b) {
#if defined(__clang__)
  return __builtin_shufflevector(a, b, i0, i1, i2, i3);
#else
  return __builtin_shuffle(a, b, M4{i0, i1, i2, i3});
#endif
}
// {a0, b0, a1, b1} and {a2, b2, a3, b3}: two lanes' values side by side, as pairs are stored.
inline D4 interleaveLow(D4 a, D4 b) { return pick<0, 4, 1, 5>(a, b); }
inline D4 interleaveHigh(D4 a, D4 b) { return pick<2, 6, 3, 7>(a, b); }

// The lanes of x in the order i0..i3 (lane k of the result is lane i_k of x).
template <int i0, int i1, int i2, int i3>
inline D4 permute(D4 x) {
#if defined(__clang__)
  return __builtin_shufflevector(x, x, i0, i1, i2, i3);
#else
  return __builtin_shuffle(x, M4{i0, i1, i2, i3});
#endif
}

// True when some lane of m is set.
inline bool any(M4 m) {
#ifdef __AVX__
  return _mm256_movemask_pd((__m256d)m) != 0;
#else
  return (m[0] | m[1] | m[2] | m[3]) != 0;
#endif
}

// Lane k of m as bit k.
inline unsigned bits(M4 m) {
#ifdef __AVX__
  return static_cast<unsigned>(_mm256_movemask_pd((__m256d)m));
#else
  return static_cast<unsigned>((m[0] & 1) | (m[1] & 2) | (m[2] & 4) | (m[3] & 8));
#endif
}

// The number of bits set in the low four bits of m (a lane mask's bits()).
inline unsigned countBits(unsigned m) { return (0x4332322132212110ull >> (4 * (m & 15u))) & 15u; }

// m ? a : b per lane.
inline D4 select(M4 m, D4 a, D4 b) { return m ? a : b; }

// std::max(lo, x) per lane: (lo < x) ? x : lo, so a NaN x gives lo, as std::max does.
inline D4 maxOf(D4 lo, D4 x) { return select(lo < x, x, lo); }

// std::clamp(x, lo, hi) per lane: x < lo ? lo : (hi < x ? hi : x).
inline D4 clamp(D4 x, D4 lo, D4 hi) { return select(x < lo, lo, select(hi < x, hi, x)); }

// std::abs per lane: the sign bit cleared.
inline D4 abs(D4 x) {
  const M4 magnitude = M4{} + 0x7fffffffffffffffLL;
  return (D4)((M4)x & magnitude);  // vector casts reinterpret the bits
}

}  // namespace rods::lanes
