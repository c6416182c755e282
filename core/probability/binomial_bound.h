// One-sided Clopper–Pearson upper confidence bound of a binomial proportion,
// for the Monte Carlo confidence option: with `hits` of `samples` Monte Carlo
// runs, the true PC is below ClopperPearsonUpper(...) with probability at least
// `level`. Exact (the binomial tail itself, not a normal approximation):
// the bound p_U solves P(Bin(samples, p_U) <= hits) = 1 - level.
#ifndef CDR_CORE_PROBABILITY_BINOMIAL_BOUND_H_
#define CDR_CORE_PROBABILITY_BINOMIAL_BOUND_H_

namespace cdr {

// Regularized incomplete beta function I_x(a, b), a, b > 0, x in [0, 1]
// (continued fraction; relative accuracy ~1e-14).
double RegularizedIncompleteBeta(double a, double b, double x);

// P(Bin(samples, p) <= hits).
double BinomialCdf(int hits, int samples, double p);

// The upper bound p_U in [hits / samples, 1] (1 when hits == samples), to
// ~1e-15 by bisection. REQUIRES: 0 <= hits <= samples, 0 < level < 1.
double ClopperPearsonUpper(int hits, int samples, double level);

// The smallest hit count k whose upper bound reaches `threshold`
// (ClopperPearsonUpper(k, samples, level) >= threshold): the conflict test of
// the confidence option is hits >= k. 0 means even zero hits is a conflict —
// the case for samples < log(1 - level) / log(1 - threshold) (2995 at
// threshold 1e-3, level 0.95).
int ConfidenceThresholdHits(int samples, double threshold, double level);

// The smallest R with ConfidenceThresholdHits(R, threshold, level) > 0: below
// it zero hits still bound PC at or above `threshold`, so the confidence test
// can never decide "no conflict" (2995 at threshold 1e-3, level 0.95).
// REQUIRES: 0 < threshold <= 1, 0 < level < 1.
int ConfidenceMinSamples(double threshold, double level);

}  // namespace cdr

#endif  // CDR_CORE_PROBABILITY_BINOMIAL_BOUND_H_
