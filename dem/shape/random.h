#ifndef interlock_dem_shape_random_h
#define interlock_dem_shape_random_h

#include <cmath>
#include <cstdint>
#include <random>

namespace interlock::dem::shape
{
  /**
   * Random numbers that are the same on every platform: std::mt19937_64 is specified exactly by
   * the standard, the std:: distributions are not, so the conversions are written out here.
   */
  class Random
  {
  public:
    explicit Random(const std::uint64_t seed)
      : engine_(seed)
    {}

    /** Uniform in [0, 1), 53 random bits. */
    double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

    /** Uniform in [a, b). */
    double uniform(const double a, const double b) { return a + (b - a) * uniform(); }

    /** Standard normal (Box–Muller; the second value is discarded for simplicity). */
    double normal()
    {
      const double u1 = 1. - uniform(); // (0, 1]
      const double u2 = uniform();
      return std::sqrt(-2. * std::log(u1)) * std::cos(2. * M_PI * u2);
    }

  private:
    std::mt19937_64 engine_;
  };
} // namespace interlock::dem::shape

#endif
