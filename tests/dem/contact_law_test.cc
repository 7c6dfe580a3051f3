// Single-contact verification against closed forms (../shared/reference/verification.md):
// Chung & Ooi (2011) tests 1–4 and the linear-spring contact duration.

#include "test_helpers.h"

#include <dem/contact_model.h>
#include <dem/simulation.h>

#include <gtest/gtest.h>

#include <cstdio>

using namespace interlock::dem;
using namespace interlock::dem::testing;

namespace
{
  struct ImpactHistory
  {
    double max_force   = 0.; ///< N
    double max_overlap = 0.; ///< m
    double duration    = 0.; ///< s, time with overlap > 0
  };

  /** Step until the contact has opened and closed again, recording the peaks. */
  ImpactHistory record_impact(Simulation &sim, const double dt, const std::uint64_t max_steps)
  {
    ImpactHistory h;
    bool          started = false;
    for (std::uint64_t s = 0; s < max_steps; ++s)
    {
      sim.run_steps(1);
      const auto contacts = sim.contacts();
      if (contacts.empty())
      {
        if (started)
          break;
        continue;
      }
      started = true;
      h.duration += dt;
      for (const ContactRecord &c : contacts)
      {
        h.max_force   = std::max(h.max_force, norm(c.force_on_a));
        h.max_overlap = std::max(h.max_overlap, c.overlap);
      }
    }
    return h;
  }

  struct HertzCase
  {
    const char *name;
    double      young, poisson, density, radius, speed;
    double      f_max, delta_max, t_c; // targets: N, m, s
  };
} // namespace

// Test 1: two equal elastic spheres, head-on, each at 10 m/s. E* = E/(2(1−ν²)), R* = R/2,
// m* = m/2. 1 % tolerance: peak force and overlap come from the Hertz solution; at
// t_c/2000 per step the Verlet error is ~1e-6 and the duration count resolves 5e-4 t_c.
TEST(ChungOoi, Test1HeadOnSpheres)
{
  for (const HertzCase &c : {HertzCase{"glass", 48e9, 0.20, 2800., 0.01, 10., 10.70e3, 274.1e-6, 40.4e-6},
                            HertzCase{"limestone", 20e9, 0.25, 2500., 0.01, 10., 7.11e3, 368.3e-6, 54.2e-6}})
  {
    const double dt  = c.t_c / 2000.;
    auto         m   = ContactModel::hertz_mindlin({c.young, c.poisson}, {}, 0., 0., 1., 1.);
    Simulation   sim(m, settings(dt));
    const double gap = 1e-6;
    sim.spheres().add(0, {-c.radius - gap, 0., 0.}, c.radius, c.density, {c.speed, 0., 0.});
    sim.spheres().add(1, {c.radius + gap, 0., 0.}, c.radius, c.density, {-c.speed, 0., 0.});
    sim.setup();
    const ImpactHistory h = record_impact(sim, dt, 100000);
    std::printf("test 1 %-9s F_max %.3f kN (%.2f)  delta_max %.1f um (%.1f)  t_c %.2f us (%.1f)\n", c.name,
                1e-3 * h.max_force, 1e-3 * c.f_max, 1e6 * h.max_overlap, 1e6 * c.delta_max,
                1e6 * h.duration, 1e6 * c.t_c);
    EXPECT_LT(rel(h.max_force, c.f_max), 0.01) << c.name;
    EXPECT_LT(rel(h.max_overlap, c.delta_max), 0.01) << c.name;
    EXPECT_LT(rel(h.duration, c.t_c), 0.01) << c.name;
  }
}

// Test 2: a sphere on a rigid plane (wall Young's modulus 0: E* = E/(1−ν²)). Tolerance as test 1.
TEST(ChungOoi, Test2SphereOnRigidPlane)
{
  for (const HertzCase &c : {HertzCase{"Al alloy", 70e9, 0.30, 2699., 0.10, 0.2, 11.37e3, 49.72e-6, 0.732e-3},
                            HertzCase{"Mg alloy", 40e9, 0.35, 1800., 0.10, 0.2, 7.23e3, 52.12e-6, 0.768e-3}})
  {
    const double dt = c.t_c / 2000.;
    auto         m  = ContactModel::hertz_mindlin({c.young, c.poisson}, {0., 0.}, 0., 0., 1., 1.);
    Simulation   sim(m, settings(dt));
    sim.spheres().add(0, {0., 0., c.radius + 1e-7}, c.radius, c.density, {0., 0., -c.speed});
    sim.walls().push_back(floor_wall(0.));
    sim.setup();
    const ImpactHistory h = record_impact(sim, dt, 100000);
    std::printf("test 2 %-8s F_max %.3f kN (%.2f)  delta_max %.2f um (%.2f)  t_c %.4f ms (%.3f)\n", c.name,
                1e-3 * h.max_force, 1e-3 * c.f_max, 1e6 * h.max_overlap, 1e6 * c.delta_max,
                1e3 * h.duration, 1e3 * c.t_c);
    EXPECT_LT(rel(h.max_force, c.f_max), 0.01) << c.name;
    EXPECT_LT(rel(h.max_overlap, c.delta_max), 0.01) << c.name;
    EXPECT_LT(rel(h.duration, c.t_c), 0.01) << c.name;
  }
}

namespace
{
  /** Rebound speed / impact speed of a sphere dropped normally on a plane. */
  double rebound_ratio(const ContactModel &model, const double radius, const double density,
                       const double speed, const double dt, double *duration = nullptr)
  {
    Simulation sim(model, settings(dt));
    sim.spheres().add(0, {0., 0., radius + 1e-8}, radius, density, {0., 0., -speed});
    sim.walls().push_back(floor_wall(0.));
    sim.setup();
    const ImpactHistory h = record_impact(sim, dt, 1000000);
    if (duration)
      *duration = h.duration;
    return sim.spheres().velocity[0].z / speed;
  }
} // namespace

// Test 3: restitution on a plane, e from 0.2 to 1 (Al oxide and cast iron spheres, R 2.5 mm,
// 3.9 m/s), Hertz with Tsuji-type damping. 1 % on e: velocity Verlet at ~600 steps per contact.
TEST(ChungOoi, Test3RestitutionHertz)
{
  struct Material
  {
    const char *name;
    double      young, poisson, density, t_c;
  };
  for (const Material &mat : {Material{"Al oxide", 380e9, 0.23, 4000., 6.11e-6},
                             Material{"cast iron", 100e9, 0.25, 7000., 12.98e-6}})
  {
    const double dt = mat.t_c / 600.;
    double       duration = 0.;
    for (const double e : {0.2, 0.4, 0.6, 0.8, 1.0})
    {
      auto         model = ContactModel::hertz_mindlin({mat.young, mat.poisson}, {0., 0.}, 0., 0., e, e);
      const double ratio = rebound_ratio(model, 2.5e-3, mat.density, 3.9, dt, e == 1. ? &duration : nullptr);
      std::printf("test 3 %-9s e %.1f  rebound/impact %.4f\n", mat.name, e, ratio);
      EXPECT_LT(rel(ratio, e), 0.01) << mat.name << " e = " << e;
    }
    std::printf("test 3 %-9s elastic t_c %.2f us (%.2f)\n", mat.name, 1e6 * duration, 1e6 * mat.t_c);
    EXPECT_LT(rel(duration, mat.t_c), 0.01) << mat.name;
  }
}

// The linear spring–dashpot: e from ζ = −ln e/√(π² + ln² e) exactly, and the undamped
// contact lasts π √(m*/k_n). 1 %: 200 steps per contact.
TEST(LinearSpring, RestitutionAndContactDuration)
{
  const double radius = 5e-3, density = 2500., kn = 1e5;
  const double m      = sphere_mass(radius, density);
  const double t_c    = M_PI * std::sqrt(m / kn); // sphere on a wall: m* = m
  for (const double e : {0.2, 0.5, 0.8, 1.0})
  {
    auto         model = ContactModel::linear(linear_spring(kn, kn / 2, 0., e), linear_spring(kn, kn / 2, 0., e));
    double       duration = 0.;
    const double ratio = rebound_ratio(model, radius, density, 1., t_c / 200., &duration);
    std::printf("linear e %.1f  rebound/impact %.4f\n", e, ratio);
    EXPECT_LT(rel(ratio, e), 0.01) << "e = " << e;
    if (e == 1.)
    {
      std::printf("linear contact duration %.4f ms (pi sqrt(m/k) = %.4f ms)\n", 1e3 * duration, 1e3 * t_c);
      EXPECT_LT(rel(duration, t_c), 0.01);
    }
  }

  // Two equal spheres: m* = m/2.
  auto       model = ContactModel::linear(linear_spring(kn, kn / 2, 0.), linear_spring(kn, kn / 2, 0.));
  const double t_pair = M_PI * std::sqrt(0.5 * m / kn);
  Simulation sim(model, settings(t_pair / 200.));
  sim.spheres().add(0, {-radius - 1e-7, 0., 0.}, radius, density, {0.5, 0., 0.});
  sim.spheres().add(1, {radius + 1e-7, 0., 0.}, radius, density, {-0.5, 0., 0.});
  sim.setup();
  const ImpactHistory h = record_impact(sim, t_pair / 200., 100000);
  std::printf("linear pair contact duration %.4f ms (pi sqrt(m*/k) = %.4f ms)\n", 1e3 * h.duration, 1e3 * t_pair);
  EXPECT_LT(rel(h.duration, t_pair), 0.01);
}

// Test 4: oblique impact on a plane in the gross-sliding range (tan θ > 3.5 μ (1 + e)):
// rigid-body limit e_t = 1 − μ(1+e)/tan θ and ω' = 5 μ (1+e) V cos θ /(2R). Tolerance 2 %:
// the elastic (Mindlin) tangential compliance the rigid-body limit ignores.
TEST(ChungOoi, Test4ObliqueImpactGrossSliding)
{
  const double R = 2.5e-3, V = 3.9, mu = 0.092, e = 0.98, density = 4000.;
  const double dt = 6.11e-6 / 600.;
  for (const double theta_deg : {45., 60., 75., 85.})
  {
    const double theta = theta_deg * M_PI / 180.;
    auto         model = ContactModel::hertz_mindlin({380e9, 0.23}, {0., 0.}, mu, mu, e, e);
    Simulation   sim(model, settings(dt));
    const double vt = V * std::sin(theta), vn = V * std::cos(theta);
    sim.spheres().add(0, {0., 0., R + 1e-8}, R, density, {vt, 0., -vn});
    sim.walls().push_back(floor_wall(0.));
    sim.setup();
    record_impact(sim, dt, 1000000);
    const double e_t       = sim.spheres().velocity[0].x / vt;
    const double omega     = std::abs(sim.spheres().angular_velocity[0].y);
    const double e_t_rigid = 1. - mu * (1. + e) / std::tan(theta);
    const double w_rigid   = 5. * mu * (1. + e) * V * std::cos(theta) / (2. * R);
    std::printf("test 4 theta %2.0f deg  e_t %.4f (%.4f)  omega %.1f rad/s (%.1f)\n", theta_deg, e_t,
                e_t_rigid, omega, w_rigid);
    EXPECT_LT(rel(e_t, e_t_rigid), 0.02) << theta_deg;
    EXPECT_LT(rel(omega, w_rigid), 0.02) << theta_deg;
  }
}

// The damping coefficient map of the Hertz law is monotonic and neutral at e = 1.
TEST(HertzDamping, CoefficientMap)
{
  EXPECT_EQ(hertz_damping_coefficient(1.), 0.);
  double previous = 0.;
  for (const double e : {0.95, 0.8, 0.5, 0.2, 0.05})
  {
    const double c = hertz_damping_coefficient(e);
    EXPECT_GT(c, previous) << e;
    previous = c;
  }
  EXPECT_THROW(hertz_damping_coefficient(0.), std::exception);
  EXPECT_THROW(linear_damping_ratio(1.5), std::exception);
}
