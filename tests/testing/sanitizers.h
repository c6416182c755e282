// Whether this build runs under AddressSanitizer: its allocator pads and
// quarantines memory (resident sizes mean something else) and reserves
// terabytes of address space (no address-space limit applies), and its code
// runs tens of times slower.
#ifndef CDR_TESTS_TESTING_SANITIZERS_H_
#define CDR_TESTS_TESTING_SANITIZERS_H_

namespace cdr::testing {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kAddressSanitizer = true;
#else
inline constexpr bool kAddressSanitizer = false;
#endif
#else
inline constexpr bool kAddressSanitizer = false;
#endif

}  // namespace cdr::testing

#endif  // CDR_TESTS_TESTING_SANITIZERS_H_
