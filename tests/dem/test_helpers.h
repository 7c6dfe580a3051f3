#ifndef interlock_tests_dem_test_helpers_h
#define interlock_tests_dem_test_helpers_h

#include <dem/simulation.h>

#include <cmath>

namespace interlock::dem::testing
{
  /** Settings for single-contact tests: no gravity unless given, the time step chosen by the
   * test (the safety check is relaxed to 1; each test states its steps per contact). */
  inline SimulationSettings settings(const double dt, const Vec3 &gravity = {})
  {
    SimulationSettings s;
    s.time_step        = dt;
    s.gravity          = gravity;
    s.time_step_safety = 1.;
    return s;
  }

  /** A large horizontal square wall at height z (rigid plane for impact tests). */
  inline Wall floor_wall(const double z, const double half = 1.)
  {
    return Wall::parallelogram({-half, -half, z}, {half, -half, z}, {-half, half, z}, "floor");
  }

  inline double sphere_mass(const double radius, const double density)
  {
    return density * 4. / 3. * M_PI * radius * radius * radius;
  }

  /** Relative difference |a − b| / |b|. */
  inline double rel(const double a, const double b) { return std::abs(a - b) / std::abs(b); }

  /** Linear spring with dashpots for restitution e. */
  inline LinearSpring linear_spring(const double kn, const double kt, const double mu, const double e = 1.)
  {
    LinearSpring s;
    s.normal_stiffness     = kn;
    s.tangential_stiffness = kt;
    s.friction             = mu;
    s.damping              = 2. * linear_damping_ratio(e);
    return s;
  }
} // namespace interlock::dem::testing

#endif
