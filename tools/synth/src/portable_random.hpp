#pragma once
// Internal to cort_synth: random numbers that are the same on every platform.
//
// std::mt19937's output sequence is fixed by the standard, but the distributions are not:
// std::uniform_real_distribution, std::normal_distribution, std::uniform_int_distribution and
// std::shuffle may map the same engine output to different values in libstdc++, libc++ and MSVC.
// So everything here is built from the raw 32-bit outputs with IEEE arithmetic only (+ - * / and
// sqrt are correctly rounded, hence identical everywhere). The one transcendental function the
// normal and Poisson samplers need, log, is computed here too: libm's log is not required to be
// correctly rounded and differs in the last bit between C libraries.
//
// The library is built with -ffp-contract=off so that a*b+c is never fused into an FMA, which
// would round differently on targets that have one.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

namespace cort::synth::detail {

// Natural logarithm of a finite x > 0, accurate to a few ulp, from IEEE operations only.
// x = m * 2^e with m in [sqrt(1/2), sqrt(2)) (frexp is exact), and
// log(m) = 2 atanh(s) = 2 (s + s^3/3 + s^5/5 + ...) with s = (m - 1) / (m + 1), |s| < 0.172:
// the 14 terms below leave an error far under one ulp.
inline double portableLog(double x) {
  constexpr double kLn2 = 0.693147180559945309417232121458176568;
  constexpr double kSqrtHalf = 0.707106781186547524400844362104849039;
  int exponent = 0;
  double mantissa = std::frexp(x, &exponent);  // in [0.5, 1)
  if (mantissa < kSqrtHalf) {
    mantissa *= 2.0;
    --exponent;
  }
  const double s = (mantissa - 1.0) / (mantissa + 1.0);
  const double s2 = s * s;
  // Horner form of s * sum_k s^(2k) / (2k + 1), innermost (highest) term first.
  double series = 0.0;
  for (int k = 13; k >= 0; --k) series = series * s2 + 1.0 / (2.0 * k + 1.0);
  return 2.0 * s * series + exponent * kLn2;
}

// One independent stream of random values. Every sampler consumes a fixed, documented number of
// engine outputs (the normal sampler: a variable but deterministic number), so two runs that make
// the same calls in the same order get the same values.
class PortableRandom {
 public:
  // Streams of one scene are told apart by `stream`; std::seed_seq's mixing is specified
  // exactly by the standard, so the engine state is portable too.
  PortableRandom(std::uint32_t seed, std::uint32_t stream) {
    std::seed_seq sequence{seed, stream};
    engine_.seed(sequence);
  }

  std::uint32_t next32() { return static_cast<std::uint32_t>(engine_()); }

  // Uniform in [0, 1) with 53 random bits from two engine outputs (27 + 26 bits).
  double uniform() {
    const std::uint64_t high = next32() >> 5;
    const std::uint64_t low = next32() >> 6;
    return static_cast<double>((high << 26) | low) * (1.0 / 9007199254740992.0);  // 2^-53
  }

  // Uniform in [low, high).
  double uniform(double low, double high) { return low + (high - low) * uniform(); }

  // Uniform integer in [0, n), n >= 1, without modulo bias: rejection of the top partial range.
  std::uint32_t below(std::uint32_t n) {
    const std::uint32_t limit = static_cast<std::uint32_t>(-n) % n;  // 2^32 mod n
    while (true) {
      const std::uint32_t value = next32();
      if (value >= limit) return value % n;
    }
  }

  // Uniform integer in [low, high], low <= high.
  int uniformInt(int low, int high) {
    return low + static_cast<int>(below(static_cast<std::uint32_t>(high - low) + 1u));
  }

  bool bernoulli(double probability) { return uniform() < probability; }

  // Standard normal by Box-Muller in Marsaglia's polar form: it needs only log and sqrt, no
  // sin/cos (whose libm results are not portable either). The second value of the pair is
  // discarded so that a normal is always "one call", whatever was drawn before.
  double normal() {
    while (true) {
      const double u = 2.0 * uniform() - 1.0;
      const double v = 2.0 * uniform() - 1.0;
      const double radius2 = u * u + v * v;
      if (radius2 > 0.0 && radius2 < 1.0) {
        return u * std::sqrt(-2.0 * portableLog(radius2) / radius2);
      }
    }
  }

  double normal(double mean, double stddev) { return mean + stddev * normal(); }

  // Poisson(mean): the number of arrivals in [0, 1] of a Poisson process of rate `mean`, i.e.
  // exponential gaps summed until they pass 1. Cost grows with the mean, which is fine for "a few
  // false positives per frame".
  int poisson(double mean) {
    if (!(mean > 0.0)) return 0;
    int count = 0;
    double time = 0.0;
    while (true) {
      time += -portableLog(1.0 - uniform()) / mean;  // 1 - uniform() is in (0, 1]
      if (time > 1.0) return count;
      ++count;
    }
  }

  // Fisher-Yates with our own integer sampler (std::shuffle's use of the engine is unspecified).
  template <typename T>
  void shuffle(std::vector<T>& values) {
    for (std::size_t i = values.size(); i > 1; --i) {
      const std::size_t j = below(static_cast<std::uint32_t>(i));
      std::swap(values[i - 1], values[j]);
    }
  }

 private:
  std::mt19937 engine_;
};

}  // namespace cort::synth::detail
