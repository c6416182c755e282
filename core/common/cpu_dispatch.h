// CDR_TARGET_CLONES: function multiversioning for the hot kernels (an AVX-512,
// an AVX2 and a baseline build of the function, chosen once by the CPU). Under
// ThreadSanitizer it is empty: the ifunc resolver the compiler generates is
// instrumented and runs during relocation, before TSan is initialised, and the
// program crashes at startup; a TSan build runs the baseline version only.
#ifndef CDR_CORE_COMMON_CPU_DISPATCH_H_
#define CDR_CORE_COMMON_CPU_DISPATCH_H_

#if defined(__SANITIZE_THREAD__)
#define CDR_THREAD_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define CDR_THREAD_SANITIZER 1
#endif
#endif

#ifdef CDR_THREAD_SANITIZER
#define CDR_TARGET_CLONES
#else
#define CDR_TARGET_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#endif

#endif  // CDR_CORE_COMMON_CPU_DISPATCH_H_
