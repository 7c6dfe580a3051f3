// The two contact extensions of the model-data loop's catalogue, against closed forms: rolling
// resistance type C (elastic-perfectly plastic moment, Ai et al. 2011) and stress-dependent
// friction; then in a simulation: a pour with rolling resistance keeps its energy balance and
// rests at a higher porosity.

#include "test_helpers.h"

#include <dem/contact_laws.h>
#include <dem/granular_box.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace interlock::dem;
using namespace interlock::dem::testing;

namespace
{
  // Two equal spheres (R = 5 mm, R* = 2.5 mm) pressed with overlap 1e-5 m: F_n = 10 N.
  constexpr double kn = 1e6, r_eff = 2.5e-3, overlap = 1e-5, mu_r = 0.2;

  LinearSpring rolling_law()
  {
    LinearSpring law     = linear_spring(kn, kn / 2, 0.5);
    law.rolling_friction = mu_r;
    return law;
  }
} // namespace

// A relative rolling rotation θ below the yield rotation gives M = -k_r θ with
// k_r = 2.25 k_n μ_r² R*², stored as ½ k_r θ²; far beyond it |M| = μ_r R* F_n. A full cycle
// to ±θ_a dissipates the parallelogram 4 M_y (θ_a - θ_y). 1e-12 relative for the linear
// stages (rounding), 1e-9 for the loop area (a thousand steps of rounding).
TEST(RollingResistance, ElasticStageLimitAndHysteresisLoop)
{
  const LinearSpring law = rolling_law();
  const double k_r = 2.25 * kn * mu_r * mu_r * r_eff * r_eff;
  const double m_y = mu_r * r_eff * kn * overlap;
  const double theta_y = m_y / k_r;
  const Vec3   n{0., 0., 1.};
  const double dt = 1e-6;

  ContactMemory      memory;
  ContactDissipation diss;
  // Elastic: rotate A by 0.5 θ_y about x in 100 steps.
  const double w = 0.5 * theta_y / (100 * dt);
  Vec3         m;
  for (int k = 0; k < 100; ++k)
    m = rolling_moment(law, n, overlap, r_eff, {w, 0., 0.}, dt, memory, diss);
  EXPECT_LT(std::abs(m.x + k_r * 0.5 * theta_y) / (k_r * 0.5 * theta_y), 1e-12);
  EXPECT_EQ(m.y, 0.);
  EXPECT_EQ(diss.friction, 0.);
  EXPECT_LT(std::abs(rolling_energy(law, m, overlap, r_eff) - 0.125 * k_r * theta_y * theta_y) /
              (0.125 * k_r * theta_y * theta_y), 1e-12);
  // Twisting about the normal is not resisted.
  ContactMemory twist;
  EXPECT_EQ(norm(rolling_moment(law, n, overlap, r_eff, {0., 0., 1e3}, dt, twist, diss)), 0.);

  // Cycle: θ from 0.5 θ_y to θ_a = 3 θ_y, down to -θ_a, back to θ_a, in steps of θ_y / 200.
  const double theta_a = 3. * theta_y, step = theta_y / 200.;
  const double w_step  = step / dt;
  double       theta   = 0.5 * theta_y;
  auto         go_to   = [&](const double target) {
    const double s = target > theta ? 1. : -1.;
    while (s * (target - theta) > 0.5 * step)
    {
      m = rolling_moment(law, n, overlap, r_eff, {s * w_step, 0., 0.}, dt, memory, diss);
      theta += s * step;
    }
  };
  go_to(theta_a);
  EXPECT_LT(std::abs(std::abs(m.x) - m_y) / m_y, 1e-12);
  const double before = diss.friction + rolling_energy(law, m, overlap, r_eff);
  go_to(-theta_a);
  go_to(theta_a);
  const double loop = diss.friction + rolling_energy(law, m, overlap, r_eff) - before;
  const double exact = 4. * m_y * (theta_a - theta_y);
  std::printf("rolling: M_y %.4e N m, loop %.6e J (closed form %.6e)\n", m_y, loop, exact);
  EXPECT_LT(std::abs(loop - exact) / exact, 1e-9);
}

// μ(F_n) = μ (F_n / F_ref)^(-β) above F_ref: a contact sliding at F_n = 4 F_ref with β = 0.5
// carries μ/2 × F_n tangentially; below F_ref the plain μ. 1e-12: one pow().
TEST(FrictionDecay, SlidingForceFollowsTheDecayedFriction)
{
  LinearSpring law    = linear_spring(kn, kn / 2, 0.6);
  law.friction_decay  = 0.5;
  law.reference_force = 2.5;
  const Vec3 n{0., 0., 1.};
  for (const double f_n : {1., 10.})
  {
    Vec3               xi;
    ContactMemory      memory;
    ContactDissipation diss;
    const Vec3 f = contact_force(law, n, f_n / kn, r_eff, 1., {1., 0., 0.}, 1e-3, xi, memory, diss);
    const double mu = f_n > law.reference_force ? 0.6 * std::pow(f_n / 2.5, -0.5) : 0.6;
    EXPECT_LT(std::abs(f.x - mu * f_n) / (mu * f_n), 1e-12) << "F_n = " << f_n;
  }
}

// A pour with rolling resistance (μ_r = 0.3) keeps the energy balance within 1 % of the energy
// released (rolling springs in the elastic energy, their plastic work in the friction
// dissipation), and rests looser than the same pour without it.
TEST(RollingResistance, PourEnergyBalanceAndLooserPacking)
{
  auto run = [](const double rolling, double &error, double &height) {
    GranularBoxParameters p    = pour_parameters();
    p.contact.rolling_friction = rolling;
    auto sim = build_granular_box(p, "");
    sim->setup();
    const double e_grav0 = sim->energies().gravitational;
    sim->run_steps(250000);
    const EnergyBalance e = sim->energies();
    error = std::abs(sim->energy_balance_error()) / (e_grav0 - e.gravitational);
    // Mean height of the spheres' centres: a looser pack stands higher.
    height = 0.;
    for (std::size_t i = 0; i < sim->spheres().size(); ++i)
      height += sim->spheres().position[i].z / sim->spheres().size();
  };
  double e0, h0, e1, h1;
  run(0., e0, h0);
  run(0.3, e1, h1);
  std::printf("pour: mean height %.3f mm without, %.3f mm with rolling resistance; balance error %.3f %%\n",
              1e3 * h0, 1e3 * h1, 100. * e1);
  EXPECT_LT(e1, 0.01);
  EXPECT_GT(h1, 1.01 * h0);
}
