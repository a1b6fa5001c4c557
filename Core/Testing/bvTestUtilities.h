// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file bvTestUtilities.h
 * @brief A minimal check macro and random helpers for the VTK-free core's tests.
 */
#ifndef bvTestUtilities_h
#define bvTestUtilities_h

#include <cmath>
#include <cstdio>
#include <random>

namespace bvtest
{
inline int& Failures()
{
  static int failures = 0;
  return failures;
}

inline bool Near(double a, double b, double tol)
{
  return std::fabs(a - b) <= tol && std::isfinite(a) && std::isfinite(b);
}

inline std::mt19937_64& Rng()
{
  static std::mt19937_64 rng(20261213);
  return rng;
}

inline double Uniform(double lo, double hi)
{
  return std::uniform_real_distribution<double>(lo, hi)(Rng());
}
} // namespace bvtest

#define BV_CHECK(cond, ...)                                                                        \
  do                                                                                               \
  {                                                                                                \
    if (!(cond))                                                                                   \
    {                                                                                              \
      std::fprintf(stderr, "%s:%d: check failed: %s: ", __FILE__, __LINE__, #cond);                \
      std::fprintf(stderr, __VA_ARGS__);                                                           \
      std::fprintf(stderr, "\n");                                                                  \
      ++bvtest::Failures();                                                                        \
    }                                                                                              \
  } while (0)

#define BV_CHECK_NEAR(a, b, tol, what)                                                             \
  BV_CHECK(bvtest::Near((a), (b), (tol)), "%s: %.17g vs %.17g (tol %.3g)", what, (double)(a),      \
    (double)(b), (double)(tol))

#define BV_TEST_RESULT()                                                                           \
  (bvtest::Failures() == 0 ? (std::printf("all checks passed\n"), 0)                               \
                           : (std::printf("%d checks failed\n", bvtest::Failures()), 1))

#endif
