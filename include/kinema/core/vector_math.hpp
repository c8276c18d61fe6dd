// sin/cos, atan2 and hypot over arrays, for the batched conversions (rotation/euler_batch.hpp,
// rotation/rotvec_batch.hpp), and the run-time choice of instruction set for their block loops.
//
// By default these loop over std::sin, std::cos, std::atan2 and std::hypot, so results equal the
// scalar core's. Compiled by GCC with KINEMA_USE_LIBMVEC (x86-64 with glibc ≥ 2.35; link with
// -lmvec) the double versions call glibc's vector math library instead, 8 lanes on CPUs with AVX-512F and
// 4 with AVX2 (chosen once at run time; KINEMA_VECTOR_MATH=scalar in the environment keeps the
// std:: loops), which is 5–8× faster per element. glibc documents those
// routines to within 4 ulp (glibc manual, "Known Maximum Errors in Math Functions"; measured here
// against std:: on 3·10⁶ arguments in [−3.2, 3.2]: sin/cos within 3.4e-16, atan2 within 4.5e-16);
// they keep IEEE special values
// (NaN in, NaN out; atan2's signed zeros). A tail shorter than the vector width is padded and
// goes through the same routine, so an element's result does not depend on its place in a batch.
// float stays scalar.
//
// The block loops around those calls (the square roots, divisions and products of the
// conversions) run through with_widest_target: on x86-64 with GCC or Clang they are compiled for
// AVX-512F, for AVX2 and for the baseline, and the widest the CPU has runs (the same choice and
// the same KINEMA_VECTOR_MATH narrowing as the vector math, with or without libmvec). Those
// functions are compiled without floating-point contraction (no fused multiply-add), and
// +, −, ×, ÷ and √ are correctly rounded in every width, so each target gives the scalar core's
// results bit for bit (the tests run each target the CPU has). Square roots vectorise only where
// the translation unit is compiled with -fno-math-errno (the Python module is).
#pragma once

#include <cmath>
#include <cstddef>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define KINEMA_HAVE_TARGET_DISPATCH 1
#include <cstdlib>
#include <string_view>
#endif

// Not with Clang: Clang 14 passes the __m256d/__m512d arguments of a call in memory (on the
// stack) in a translation unit compiled for baseline x86-64, even from a target("avx2") or
// ("avx512f") function, where libmvec reads them from registers: atan2(y, x) came out as
// atan2(y, 0) (disassembly at -O1). A call right after its arguments were loaded into the first
// registers can still come out right, which hid this.
#if defined(KINEMA_USE_LIBMVEC) && defined(KINEMA_HAVE_TARGET_DISPATCH) && defined(__GLIBC__) && !defined(__clang__)
#define KINEMA_HAVE_LIBMVEC 1
#include <immintrin.h>

// Functions that use AVX-512 or AVX2 registers, in a translation unit compiled for baseline
// x86-64. The declarations below carry them too: Clang rejects a call that passes a vector type
// to a function declared without the instruction set (its ABI would differ).
#define KINEMA_VM_AVX512 __attribute__((target("avx512f")))
#define KINEMA_VM_AVX2 __attribute__((target("avx2,fma")))

// glibc's vector ABI (libmvec): _ZGV{d: AVX2, e: AVX-512}N{lanes}{v per argument}_{name}.
extern "C" {
KINEMA_VM_AVX2 __m256d _ZGVdN4v_sin(__m256d);
KINEMA_VM_AVX2 __m256d _ZGVdN4v_cos(__m256d);
KINEMA_VM_AVX2 __m256d _ZGVdN4vv_atan2(__m256d, __m256d);
KINEMA_VM_AVX2 __m256d _ZGVdN4vv_hypot(__m256d, __m256d);
KINEMA_VM_AVX512 __m512d _ZGVeN8v_sin(__m512d);
KINEMA_VM_AVX512 __m512d _ZGVeN8v_cos(__m512d);
KINEMA_VM_AVX512 __m512d _ZGVeN8vv_atan2(__m512d, __m512d);
KINEMA_VM_AVX512 __m512d _ZGVeN8vv_hypot(__m512d, __m512d);
}
#endif

// KINEMA_LOOP_BODY marks the lambda given to with_widest_target (always inlined, so that its loops
// are compiled for each target); KINEMA_FP_CONTRACT_OFF opens the body of such a lambda. GCC
// contracts a·b + c into a fused multiply-add late, per function: the target functions below turn
// it off (optimize attribute). Clang decides per expression in the front end: the pragma turns it
// off inside the lambda.
#if defined(KINEMA_HAVE_TARGET_DISPATCH)
#define KINEMA_LOOP_BODY __attribute__((always_inline))
#if defined(__clang__)
#define KINEMA_FP_CONTRACT_OFF _Pragma("clang fp contract(off)")
#define KINEMA_TARGET_AVX512 __attribute__((target("avx512f")))
#define KINEMA_TARGET_AVX2 __attribute__((target("avx2")))
#define KINEMA_TARGET_BASELINE
#else
#define KINEMA_FP_CONTRACT_OFF
#define KINEMA_TARGET_AVX512 __attribute__((target("avx512f"), optimize("fp-contract=off")))
#define KINEMA_TARGET_AVX2 __attribute__((target("avx2"), optimize("fp-contract=off")))
#define KINEMA_TARGET_BASELINE __attribute__((optimize("fp-contract=off")))
#endif
#else
#define KINEMA_LOOP_BODY
#define KINEMA_FP_CONTRACT_OFF
#endif

namespace kinema::vector_math {

// Elements per block in the batched conversions: their buffers of a few arrays stay in L1 beside
// the lines of input and output in flight (10⁶ elements on AVX2: blocks of 64 against 256 took
// 0.9× as long for the Euler conversions and 0.6× for the rotation vectors, with their output
// written in place; rotation/rotvec_batch.hpp).
constexpr std::size_t kBlock = 64;

// ---- the portable reference: std:: per element -------------------------------------------------
template <class S>
void sincos(const S* x, S* s, S* c, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    s[i] = std::sin(x[i]);
    c[i] = std::cos(x[i]);
  }
}
template <class S>
void atan2(const S* y, const S* x, S* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = std::atan2(y[i], x[i]);
}
template <class S>
void hypot(const S* x, const S* y, S* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = std::hypot(x[i], y[i]);
}

#ifdef KINEMA_HAVE_TARGET_DISPATCH
namespace detail {

enum class Isa { scalar, avx2, avx512 };

// The widest instruction set the CPU has. KINEMA_VECTOR_MATH in the environment (read once)
// narrows it: "scalar" selects the std:: loops and the baseline block loops, e.g. to reproduce
// the scalar core's results bit for bit; "avx2" the AVX2 routines where the CPU has them (the
// tests run every width).
inline Isa isa() {
  static const Isa best = [] {
    const char* env = std::getenv("KINEMA_VECTOR_MATH");
    const std::string_view want = env ? env : "";
    if (want == "scalar") return Isa::scalar;
    __builtin_cpu_init();
    const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    if (__builtin_cpu_supports("avx512f") && want != "avx2") return Isa::avx512;
    return avx2 ? Isa::avx2 : Isa::scalar;
  }();
  return best;
}

// An instruction set's name: "avx512", "avx2", or narrowest for the x86-64 baseline (the block
// loops call it "baseline", the vector math "scalar").
inline const char* isa_name(Isa i, const char* narrowest) {
  return i == Isa::avx512 ? "avx512" : i == Isa::avx2 ? "avx2" : narrowest;
}

// f() in a function compiled for each instruction set (f, a KINEMA_LOOP_BODY lambda, is inlined
// into it).
template <class F>
KINEMA_TARGET_AVX512 auto on_avx512(const F& f) {
  return f();
}
template <class F>
KINEMA_TARGET_AVX2 auto on_avx2(const F& f) {
  return f();
}
template <class F>
KINEMA_TARGET_BASELINE auto on_baseline(const F& f) {
  return f();
}

}  // namespace detail
#endif

// Runs f, a lambda declared KINEMA_LOOP_BODY whose body starts with KINEMA_FP_CONTRACT_OFF, with
// its loops compiled for the widest instruction set the CPU has (detail::isa()), or as they are
// where there is no choice to make.
template <class F>
auto with_widest_target(const F& f) {
#ifdef KINEMA_HAVE_TARGET_DISPATCH
  switch (detail::isa()) {
    case detail::Isa::avx512:
      return detail::on_avx512(f);
    case detail::Isa::avx2:
      return detail::on_avx2(f);
    default:
      return detail::on_baseline(f);
  }
#else
  return f();
#endif
}

// The instruction set with_widest_target runs: "avx512", "avx2" or "baseline".
inline const char* block_target() {
#ifdef KINEMA_HAVE_TARGET_DISPATCH
  return detail::isa_name(detail::isa(), "baseline");
#else
  return "baseline";
#endif
}

#ifdef KINEMA_HAVE_LIBMVEC
namespace detail {

// Runs block(in, out), which processes exactly W elements at the given pointers, over n elements:
// full blocks in place, then the tail through a buffer padded with copies of its last element.
template <int W, int A, int R, class Block>
inline void blocks(const double* const (&in)[A], double* const (&out)[R], std::size_t n, Block block) {
  std::size_t i = 0;
  const double* ip[A];
  double* op[R];
  for (; i + W <= n; i += W) {
    for (int a = 0; a < A; ++a) ip[a] = in[a] + i;
    for (int r = 0; r < R; ++r) op[r] = out[r] + i;
    block(ip, op);
  }
  if (i == n) return;
  double pad[A][W], res[R][W];
  for (int a = 0; a < A; ++a) {
    for (int l = 0; l < W; ++l) pad[a][l] = in[a][i + l < n ? i + l : n - 1];
    ip[a] = pad[a];
  }
  for (int r = 0; r < R; ++r) op[r] = res[r];
  block(ip, op);
  for (int r = 0; r < R; ++r)
    for (std::size_t l = 0; i + l < n; ++l) out[r][i + l] = res[r][l];
}

// One block of W lanes per function and instruction set (vector types never cross a call).
KINEMA_VM_AVX512 inline void sincos8(const double* const* in, double* const* out) {
  const __m512d x = _mm512_loadu_pd(in[0]);
  _mm512_storeu_pd(out[0], _ZGVeN8v_sin(x));
  _mm512_storeu_pd(out[1], _ZGVeN8v_cos(x));
}
KINEMA_VM_AVX2 inline void sincos4(const double* const* in, double* const* out) {
  const __m256d x = _mm256_loadu_pd(in[0]);
  _mm256_storeu_pd(out[0], _ZGVdN4v_sin(x));
  _mm256_storeu_pd(out[1], _ZGVdN4v_cos(x));
}
KINEMA_VM_AVX512 inline void atan2_8(const double* const* in, double* const* out) {
  _mm512_storeu_pd(out[0], _ZGVeN8vv_atan2(_mm512_loadu_pd(in[0]), _mm512_loadu_pd(in[1])));
}
KINEMA_VM_AVX2 inline void atan2_4(const double* const* in, double* const* out) {
  _mm256_storeu_pd(out[0], _ZGVdN4vv_atan2(_mm256_loadu_pd(in[0]), _mm256_loadu_pd(in[1])));
}
KINEMA_VM_AVX512 inline void hypot8(const double* const* in, double* const* out) {
  _mm512_storeu_pd(out[0], _ZGVeN8vv_hypot(_mm512_loadu_pd(in[0]), _mm512_loadu_pd(in[1])));
}
KINEMA_VM_AVX2 inline void hypot4(const double* const* in, double* const* out) {
  _mm256_storeu_pd(out[0], _ZGVdN4vv_hypot(_mm256_loadu_pd(in[0]), _mm256_loadu_pd(in[1])));
}
#undef KINEMA_VM_AVX512
#undef KINEMA_VM_AVX2

}  // namespace detail

inline void sincos(const double* x, double* s, double* c, std::size_t n) {
  switch (detail::isa()) {
    case detail::Isa::avx512:
      return detail::blocks<8>({x}, {s, c}, n, &detail::sincos8);
    case detail::Isa::avx2:
      return detail::blocks<4>({x}, {s, c}, n, &detail::sincos4);
    default:
      return sincos<double>(x, s, c, n);
  }
}
inline void atan2(const double* y, const double* x, double* out, std::size_t n) {
  switch (detail::isa()) {
    case detail::Isa::avx512:
      return detail::blocks<8>({y, x}, {out}, n, &detail::atan2_8);
    case detail::Isa::avx2:
      return detail::blocks<4>({y, x}, {out}, n, &detail::atan2_4);
    default:
      return atan2<double>(y, x, out, n);
  }
}
inline void hypot(const double* x, const double* y, double* out, std::size_t n) {
  switch (detail::isa()) {
    case detail::Isa::avx512:
      return detail::blocks<8>({x, y}, {out}, n, &detail::hypot8);
    case detail::Isa::avx2:
      return detail::blocks<4>({x, y}, {out}, n, &detail::hypot4);
    default:
      return hypot<double>(x, y, out, n);
  }
}
#endif

// Which implementation the double functions use: "avx512", "avx2" (libmvec) or "scalar".
inline const char* implementation() {
#ifdef KINEMA_HAVE_LIBMVEC
  return detail::isa_name(detail::isa(), "scalar");
#else
  return "scalar";
#endif
}

}  // namespace kinema::vector_math
