#include "core/random/box_muller.h"

#include <immintrin.h>

#include <numbers>

#include "core/random/counter_rng.h"

// glibc's libmvec, x86_64 vector ABI, AVX2 variants ('d', 4 doubles). Declared
// with the target they need, so that clang accepts their __m256d arguments
// (the ABI of a vector argument depends on AVX being enabled).
#define CDR_AVX2 __attribute__((target("avx2")))
extern "C" CDR_AVX2 __m256d _ZGVdN4v_log(__m256d);
extern "C" CDR_AVX2 __m256d _ZGVdN4v_sin(__m256d);
extern "C" CDR_AVX2 __m256d _ZGVdN4v_cos(__m256d);

namespace cdr {
namespace {

void ScalarPair(double u1, double u2, float* first, float* second) {
  double a, b;
  CounterRng::BoxMuller(u1, u2, &a, &b);
  *first = static_cast<float>(a);
  *second = static_cast<float>(b);
}

// Relative distance within which the vector and scalar results surely lie
// (libmvec is documented within 4 ulp, ~2^-50; this allows ~10^5 ulp).
constexpr double kTolerance = 0x1.0p-36;

CDR_AVX2 void VectorPairs(const double* u1, const double* u2, std::size_t n, float* first,
                          float* second) {
  const __m256d minus_two = _mm256_set1_pd(-2.0);
  const __m256d two_pi = _mm256_set1_pd(2.0 * std::numbers::pi);
  const __m256d lo = _mm256_set1_pd(1.0 - kTolerance), hi = _mm256_set1_pd(1.0 + kTolerance);
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    // The scalar transform's operations, in its order (sqrt and products are
    // correctly rounded in both).
    const __m256d radius =
        _mm256_sqrt_pd(_mm256_mul_pd(minus_two, _ZGVdN4v_log(_mm256_loadu_pd(u1 + i))));
    const __m256d angle = _mm256_mul_pd(two_pi, _mm256_loadu_pd(u2 + i));
    const __m256d a = _mm256_mul_pd(radius, _ZGVdN4v_cos(angle));
    const __m256d b = _mm256_mul_pd(radius, _ZGVdN4v_sin(angle));
    const __m128 fa = _mm256_cvtpd_ps(a), fb = _mm256_cvtpd_ps(b);
    // Safe when both ends of [x (1 - tol), x (1 + tol)] round to the float of x.
    const __m128 ok = _mm_and_ps(
        _mm_and_ps(_mm_cmpeq_ps(fa, _mm256_cvtpd_ps(_mm256_mul_pd(a, lo))),
                   _mm_cmpeq_ps(fa, _mm256_cvtpd_ps(_mm256_mul_pd(a, hi)))),
        _mm_and_ps(_mm_cmpeq_ps(fb, _mm256_cvtpd_ps(_mm256_mul_pd(b, lo))),
                   _mm_cmpeq_ps(fb, _mm256_cvtpd_ps(_mm256_mul_pd(b, hi)))));
    _mm_storeu_ps(first + i, fa);
    _mm_storeu_ps(second + i, fb);
    const int mask = _mm_movemask_ps(ok);
    if (mask != 0xF)
      for (int k = 0; k < 4; ++k)
        if (!(mask & (1 << k))) ScalarPair(u1[i + k], u2[i + k], first + i + k, second + i + k);
  }
  for (; i < n; ++i) ScalarPair(u1[i], u2[i], first + i, second + i);
}

}  // namespace

bool BoxMullerVectorised() {
  static const bool avx2 = __builtin_cpu_supports("avx2");
  return avx2;
}

void BoxMullerFloats(const double* u1, const double* u2, std::size_t n, float* first,
                     float* second) {
  if (BoxMullerVectorised()) {
    VectorPairs(u1, u2, n, first, second);
    return;
  }
  for (std::size_t i = 0; i < n; ++i) ScalarPair(u1[i], u2[i], first + i, second + i);
}

}  // namespace cdr
