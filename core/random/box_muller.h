// Box-Muller pairs in bulk, as floats, with exactly the values of
// CounterRng::BoxMuller rounded to float. Where the CPU has AVX2 the pairs are
// transformed four at a time with glibc's vector log/sin/cos (libmvec, a few
// ulp from the scalar functions); each result is kept only when everything
// within 2^-36 of it (relative) rounds to the same float, else that pair is
// recomputed by the scalar transform — so the floats are those of the scalar
// path, bit for bit, ~6x faster.
#ifndef CDR_CORE_RANDOM_BOX_MULLER_H_
#define CDR_CORE_RANDOM_BOX_MULLER_H_

#include <cstddef>

namespace cdr {

// first[i], second[i] = float of CounterRng::BoxMuller(u1[i], u2[i]) for i < n.
void BoxMullerFloats(const double* u1, const double* u2, std::size_t n, float* first,
                     float* second);

// False: BoxMullerFloats runs the scalar transform only (no AVX2 here).
bool BoxMullerVectorised();

}  // namespace cdr

#endif  // CDR_CORE_RANDOM_BOX_MULLER_H_
