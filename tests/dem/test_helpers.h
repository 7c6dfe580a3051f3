#ifndef interlock_tests_dem_test_helpers_h
#define interlock_tests_dem_test_helpers_h

#include <dem/parameters.h>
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

  /** 400 spheres (r 2-3 mm) poured into a 50 mm box: the energy-balance and threads tests. */
  inline GranularBoxParameters pour_parameters()
  {
    GranularBoxParameters p;
    p.simulation.time_step         = 1e-6;
    p.simulation.gravity           = {0., 0., -9.81};
    p.contact.law                  = "linear";
    p.contact.sphere               = {4.82e5, 2.41e5, 0., 0., 0.5, 0.5};
    p.contact.wall                 = {4.82e5, 2.41e5, 0., 0., 0.3, 0.5};
    p.particles.density            = 2100.;
    p.particles.source             = "random";
    p.particles.count              = 400;
    p.particles.radius_min         = 0.002;
    p.particles.radius_max         = 0.003;
    p.particles.region             = {{0., 0., 0.005}, {0.05, 0.05, 0.15}};
    p.walls.box                    = {{0., 0., 0.}, {0.05, 0.05, 0.16}};
    return p;
  }
} // namespace interlock::dem::testing

#endif
