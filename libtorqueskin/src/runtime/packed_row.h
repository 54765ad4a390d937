// One packed row of four floats (x, y, z, pad) as a GCC/Clang vector: one instruction per operation
// on every target (SSE on x86-64, NEON on ARM), where the compiler would not find that on its own.
// The CPU runtime's right-hand side and solve work on these.
#pragma once
#include <cstddef>
#include <cstring>
#if defined(__SSE__)
#include <xmmintrin.h>
#endif

namespace tsk {

typedef float PackedRow __attribute__((vector_size(16)));

inline PackedRow load_row(const float* p) {
  PackedRow r;
  std::memcpy(&r, p, sizeof r);
  return r;
}
inline void store_row(float* p, PackedRow r) { std::memcpy(p, &r, sizeof r); }

// Lanes to four rows: rows[stride·j .. stride·j + 4) = (x[j], y[j], z[j], 0).
inline void lanes_to_rows(const float* x, const float* y, const float* z, float* rows, size_t stride = 4) {
#if defined(__SSE__)
  __m128 r0 = _mm_loadu_ps(x), r1 = _mm_loadu_ps(y), r2 = _mm_loadu_ps(z), r3 = _mm_setzero_ps();
  _MM_TRANSPOSE4_PS(r0, r1, r2, r3);
  _mm_storeu_ps(rows, r0);
  _mm_storeu_ps(rows + stride, r1);
  _mm_storeu_ps(rows + 2 * stride, r2);
  _mm_storeu_ps(rows + 3 * stride, r3);
#else
  for (int j = 0; j < 4; ++j) {
    rows[stride * j] = x[j];
    rows[stride * j + 1] = y[j];
    rows[stride * j + 2] = z[j];
    rows[stride * j + 3] = 0.f;
  }
#endif
}

// (a × b) of two rows, with the same products and differences as the component formula; the pad
// comes out 0 for finite pads.
inline PackedRow cross_rows(PackedRow a, PackedRow b) {
#if defined(__clang__)
  const PackedRow a1 = __builtin_shufflevector(a, a, 1, 2, 0, 3), b1 = __builtin_shufflevector(b, b, 1, 2, 0, 3);
  const PackedRow c = a * b1 - a1 * b;  // (z, x, y) of the cross product
  return __builtin_shufflevector(c, c, 1, 2, 0, 3);
#else
  typedef int Mask __attribute__((vector_size(16)));
  const Mask yzx = {1, 2, 0, 3};
  const PackedRow c = a * __builtin_shuffle(b, yzx) - __builtin_shuffle(a, yzx) * b;  // (z, x, y) of the cross product
  return __builtin_shuffle(c, yzx);
#endif
}

// Four rows to lanes in registers: x[j], y[j], z[j] = rows[j]'s components (the pads are dropped).
inline void rows_to_lanes(const PackedRow* rows, PackedRow& x, PackedRow& y, PackedRow& z) {
#if defined(__SSE__)
  __m128 r0 = rows[0], r1 = rows[1], r2 = rows[2], r3 = rows[3];
  _MM_TRANSPOSE4_PS(r0, r1, r2, r3);
  x = r0;
  y = r1;
  z = r2;
#else
  for (int j = 0; j < 4; ++j) {
    x[j] = rows[j][0];
    y[j] = rows[j][1];
    z[j] = rows[j][2];
  }
#endif
}

// Two rows stored as eight consecutive floats with one 8-wide store where the target has one. Lanes
// built in registers and then read back by an 8-wide load must be written this way: a load spanning
// two narrower stores is not forwarded from them and waits until both reach the cache.
inline void store_eight(float* p, PackedRow lo, PackedRow hi) {
#if defined(__clang__) || __GNUC__ >= 12
  typedef float Eight __attribute__((vector_size(32)));
  const Eight v = __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7);
  std::memcpy(p, &v, sizeof v);
#else
  std::memcpy(p, &lo, sizeof lo);
  std::memcpy(p + 4, &hi, sizeof hi);
#endif
}

}  // namespace tsk
