// Many-step verification: sliding to rolling, static overlaps, energy conservation and the
// energy balance, contact against wall stress, and thread-count independence.

#include "test_helpers.h"

#include <dem/granular_box.h>
#include <dem/measurements.h>
#include <dem/particle_io.h>

#include <deal.II/base/exceptions.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

using namespace interlock::dem;
using namespace interlock::dem::testing;

// A sphere launched sliding (v0, ω = 0) on a plane slips for t* = 2 v0/(7 μ g), then rolls at
// 5 v0/7. 1 %: dt = 1e-5 s resolves t* ≈ 0.1 s to 1e-4; the tangential spring's stick
// oscillation after the transition is small at k_t = 1e6 N/m.
TEST(Motion, SlidingToRolling)
{
  const double R = 0.01, density = 2500., kn = 1e6, mu = 0.3, v0 = 1., g = 9.81;
  const double m     = sphere_mass(R, density);
  auto         model = ContactModel::linear(linear_spring(kn, kn, mu, 0.3), linear_spring(kn, kn, mu, 0.3));
  Simulation   sim(model, settings(1e-5, {0., 0., -g}));
  sim.spheres().add(0, {0., 0., R - m * g / kn}, R, density, {v0, 0., 0.}); // at rest normally
  sim.walls().push_back(floor_wall(0., 10.));
  sim.setup();

  const double t_star = 2. * v0 / (7. * mu * g);
  double       t_roll = -1.;
  while (sim.time() < 2. * t_star)
  {
    sim.run_steps(1);
    const double slip = sim.spheres().velocity[0].x - R * sim.spheres().angular_velocity[0].y;
    if (t_roll < 0. && slip <= 0.)
      t_roll = sim.time();
  }
  const double v_final = sim.spheres().velocity[0].x;
  std::printf("sliding to rolling: t* %.5f s (%.5f), final v %.5f m/s (%.5f)\n", t_roll, t_star, v_final,
              5. * v0 / 7.);
  EXPECT_LT(rel(t_roll, t_star), 0.01);
  EXPECT_LT(rel(v_final, 5. * v0 / 7.), 0.01);
}

// Two spheres stacked on a plane come to rest with overlaps 2mg/k (bottom contact) and mg/k
// (top). 0.1 %: local damping removes the motion; what is left is round-off.
TEST(Motion, StackedSpheresStaticOverlaps)
{
  const double R = 0.005, density = 2000., k = 2e5, g = 9.81;
  const double m     = sphere_mass(R, density);
  auto         model = ContactModel::linear(linear_spring(k, k / 2, 0.5, 0.5), linear_spring(k, k / 2, 0.5, 0.5));
  SimulationSettings s = settings(2e-6, {0., 0., -g});
  s.local_damping      = 0.7;
  Simulation sim(model, s);
  sim.spheres().add(0, {0., 0., R}, R, density);
  sim.spheres().add(1, {0., 0., 3. * R}, R, density);
  sim.walls().push_back(floor_wall(0.));
  sim.setup();
  sim.run_steps(100000);

  double bottom = 0., top = 0.;
  for (const ContactRecord &c : sim.contacts())
    (c.is_wall ? bottom : top) = c.overlap;
  std::printf("stacked: bottom overlap %.4e m (2mg/k %.4e), top %.4e m (mg/k %.4e)\n", bottom,
              2 * m * g / k, top, m * g / k);
  EXPECT_LT(rel(bottom, 2. * m * g / k), 1e-3);
  EXPECT_LT(rel(top, m * g / k), 1e-3);
}

// Undamped, frictionless spheres bouncing in a closed box under gravity: the total energy
// (kinetic + rotational + gravitational + elastic) drifts less than 1e-4 over 1e5 steps.
// Velocity Verlet at ~60 steps per contact (dt = 0.05 sqrt(m/k)).
TEST(Energy, UndampedDriftBelow1e4)
{
  const double R = 0.004, density = 2500., k = 1e5;
  auto model = ContactModel::linear(linear_spring(k, k / 2, 0.), linear_spring(k, k / 2, 0.));
  const double dt = 0.05 * std::sqrt(sphere_mass(R, density) / k);
  Simulation   sim(model, settings(dt, {0., 0., -9.81}));
  const Box    box{{0., 0., 0.}, {0.08, 0.08, 0.08}};
  auto         seeds = random_spheres(box, 150, R, R, 7);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (std::size_t k2 = 0; k2 < seeds.size(); ++k2)
    sim.spheres().add(k2, seeds[k2].position, R, density, {u(rng), u(rng), u(rng)});
  sim.walls() = box_walls(box.lo, box.hi);
  sim.setup();
  const double e0 = sim.energies().total();
  sim.run_steps(100000);
  const double drift = std::abs(sim.energies().total() - e0) / std::abs(e0);
  std::printf("undamped drift over 1e5 steps: %.2e of the total energy (%.4f J), %llu rebuilds\n", drift, e0,
              static_cast<unsigned long long>(sim.n_neighbor_rebuilds()));
  EXPECT_LT(drift, 1e-4);
}


// A damped, frictional pour to rest: the energy balance (kinetic + gravitational + elastic +
// friction + viscous dissipation) closes within 1 % of the energy released.
TEST(Energy, DampedFrictionalPourBalanceWithin1Percent)
{
  auto sim = build_granular_box(pour_parameters(), "");
  sim->setup();
  const double e_grav0 = sim->energies().gravitational;
  sim->run_steps(250000); // 0.25 s: the spheres have fallen and settled
  const EnergyBalance e = sim->energies();
  const double released = e_grav0 - e.gravitational;
  const double error    = std::abs(sim->energy_balance_error()) / released;
  std::printf("pour: released %.4f J = friction %.4f + viscous %.4f + kinetic %.2e + elastic %.2e; "
              "balance error %.3f %%\n", released, e.dissipated_friction, e.dissipated_viscous, e.kinetic(),
              e.elastic, 100. * error);
  EXPECT_GT(e.dissipated_friction, 0.05 * released); // friction must matter in this test
  EXPECT_LT(e.kinetic(), 1e-3 * released);            // and it has settled
  EXPECT_LT(error, 0.01);
}

// The same pour on 1 and 2 threads gives bitwise identical trajectories: pair forces are
// gathered per sphere in a fixed order.
TEST(Parallel, BitwiseIdenticalAcrossThreadCounts)
{
  auto run = [](const int threads) {
    set_threads(threads);
    auto sim = build_granular_box(pour_parameters(), "");
    sim->set_min_spheres_for_threads(0); // threads however small the system
    sim->setup();
    sim->run_steps(20000);
    std::vector<std::pair<std::uint64_t, Vec3>> state;
    for (std::size_t i = 0; i < sim->spheres().size(); ++i)
      state.emplace_back(sim->spheres().global_id[i], sim->spheres().position[i]);
    std::sort(state.begin(), state.end(), [](const auto &a, const auto &b) { return a.first < b.first; });
    return state;
  };
  const auto one = run(1);
  const auto two = run(2);
  set_threads(0);
  ASSERT_EQ(one.size(), two.size());
  std::size_t differ = 0;
  for (std::size_t k = 0; k < one.size(); ++k)
    differ += (one[k].second.x != two[k].second.x || one[k].second.y != two[k].second.y ||
               one[k].second.z != two[k].second.z) ? 1 : 0;
  std::printf("1 vs 2 threads: %zu of %zu positions differ\n", differ, one.size());
  EXPECT_EQ(differ, 0u);
}

// A confined, static random pack (compressed by moving walls, no gravity): the contact stress
// in the box equals the wall stress on each axis within 2 %.
TEST(Measurements, ContactStressEqualsWallStressInStaticPack)
{
  const double L = 0.04, R = 0.002, density = 2500., k = 1e5;
  auto model = ContactModel::linear(linear_spring(k, k / 2, 0.4, 0.3), linear_spring(k, k / 2, 0.0, 0.3));
  SimulationSettings s = settings(0.1 * std::sqrt(sphere_mass(R, density) / k));
  s.local_damping      = 0.7;
  s.time_step_safety   = 0.2;
  Simulation sim(model, s);
  const Box  box{{0., 0., 0.}, {L, L, L}};
  auto       seeds = random_spheres(box, 700, 0.8 * R, R, 11);
  for (std::size_t i = 0; i < seeds.size(); ++i)
    sim.spheres().add(i, seeds[i].position, seeds[i].radius, density);
  sim.walls() = box_walls(box.lo, box.hi);
  // Squeeze: the three positive faces move inward, then stop and the pack comes to rest.
  const double v = 0.05;
  sim.walls()[1].velocity = {-v, 0, 0};
  sim.walls()[3].velocity = {0, -v, 0};
  sim.walls()[5].velocity = {0, 0, -v};
  sim.setup();
  while (sim.walls()[1].displacement.x > -0.27 * L)
    sim.run_steps(100);
  for (Wall &w : sim.walls())
    w.velocity = {};
  sim.run_steps(60000);

  const double side  = L + sim.walls()[1].displacement.x; // all three moved alike
  const Box    inner{{0., 0., 0.}, {side, side, side}};
  const auto   sigma = contact_stress(sim, inner);
  for (int a = 0; a < 3; ++a)
  {
    const Wall  &w     = sim.walls()[2 * a + 1];
    const double wall  = std::abs(dot(w.force, w.unit_normal())) / (side * side); // contact area
    std::printf("axis %d: contact stress %.1f Pa, wall stress %.1f Pa\n", a, sigma[a][a], wall);
    EXPECT_GT(wall, 0.);
    EXPECT_LT(rel(sigma[a][a], wall), 0.02) << "axis " << a;
  }
  std::printf("kinetic energy at the end %.2e J\n", sim.energies().kinetic());
}

// Mass scaling with the true weight kept: a sphere of density S ρ with weight factor 1/S rests
// on a floor with the force m g of the unscaled sphere (1e-9), and the energy balance, with
// the scaled gravitational energy, closes to 1 % of what damping dissipated while it settled.
TEST(Motion, WeightFactorKeepsTheTrueWeightOfAMassScaledSphere)
{
  const double r = 0.005, rho = 2000., scale = 50., g = 9.81;
  SimulationSettings s = settings(1e-5, {0., 0., -g});
  s.weight_factor      = {1. / scale};
  s.local_damping      = 0.3;
  Simulation sim(ContactModel::linear(linear_spring(1e5, 5e4, 0.5, 0.5), linear_spring(1e5, 5e4, 0.5, 0.5)), s);
  sim.walls().push_back(floor_wall(0.));
  sim.spheres().add(0, {0., 0., 0.99 * r}, r, scale * rho);
  sim.setup();
  sim.run_steps(200000);
  EXPECT_LT(rel(-sim.walls()[0].force.z, sphere_mass(r, rho) * g), 1e-9);
  const EnergyBalance e = sim.energies();
  const double dissipated = e.dissipated_friction + e.dissipated_viscous + e.dissipated_local_damping;
  std::printf("weight factor: balance error %.3g J of %.3g J dissipated\n", sim.energy_balance_error(), dissipated);
  EXPECT_LT(std::abs(sim.energy_balance_error()) / dissipated, 1e-2);
  SimulationSettings bad = s;
  bad.weight_factor      = {-1.};
  EXPECT_THROW(Simulation(sim.contact_model(), bad), dealii::ExceptionBase);
}
