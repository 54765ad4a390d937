// One packed row of four floats (x, y, z, pad) as a GCC/Clang vector: one instruction per operation
// on every target (SSE on x86-64, NEON on ARM), where the compiler would not find that on its own.
// The CPU runtime's right-hand side and solve work on these.
#pragma once
#include <cstring>

namespace tsk {

typedef float PackedRow __attribute__((vector_size(16)));

inline PackedRow load_row(const float* p) {
  PackedRow r;
  std::memcpy(&r, p, sizeof r);
  return r;
}
inline void store_row(float* p, PackedRow r) { std::memcpy(p, &r, sizeof r); }

}  // namespace tsk
