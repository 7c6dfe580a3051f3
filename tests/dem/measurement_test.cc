// Fabric, coordination and force profiles on packings whose answers are known.

#include "test_helpers.h"

#include <dem/measurements.h>
#include <dem/particle_io.h>

#include <gtest/gtest.h>

#include <cstdio>

using namespace interlock::dem;
using namespace interlock::dem::testing;

// A simple-cubic lattice with 1 % overlaps: every interior sphere has 6 contacts along the
// axes, so the fabric tensor is diag(1/3, 1/3, 1/3) exactly and Z = 6 in the interior.
TEST(Measurements, FabricAndCoordinationOfCubicLattice)
{
  const double R = 0.005, spacing = 2 * R * 0.99;
  auto         model = ContactModel::linear(linear_spring(1e5, 5e4, 0.5), linear_spring(1e5, 5e4, 0.5));
  Simulation   sim(model, settings(1e-6));
  const auto   seeds = lattice_spheres({{0., 0., 0.}, {8 * spacing + 2 * R, 8 * spacing + 2 * R, 8 * spacing + 2 * R}}, R, spacing);
  for (std::size_t i = 0; i < seeds.size(); ++i)
    sim.spheres().add(i, seeds[i].position, R, 2000.);
  sim.setup();
  const Box  all{{-1., -1., -1.}, {1., 1., 1.}};
  const auto f = fabric_tensor(sim, all);
  EXPECT_NEAR(f[0][0] + f[1][1] + f[2][2], 1., 1e-12);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      EXPECT_NEAR(f[a][b], a == b ? 1. / 3. : 0., 1e-12);
  // Interior: centres at least one spacing from the lattice boundary.
  const double lo = R + 0.5 * spacing, hi = R + 7.5 * spacing;
  EXPECT_NEAR(coordination_number(sim, {{lo, lo, lo}, {hi, hi, hi}}), 6., 1e-12);
  EXPECT_NEAR(coordination_number(sim, all), 2. * 3 * 8 * 81 / 729., 1e-12); // 3·8·9² bonds, 9³ spheres
}

// A column of spheres resting on the floor under gravity, statically settled: the mean contact
// force in each slice equals the weight of the spheres above it (within 0.1 %).
TEST(Measurements, ForceProfileOfColumnIsHydrostatic)
{
  const double R = 0.002, density = 2000., k = 1e5, g = 9.81;
  const double m = sphere_mass(R, density);
  auto         model = ContactModel::linear(linear_spring(k, k / 2, 0.5, 0.3), linear_spring(k, k / 2, 0.5, 0.3));
  SimulationSettings s = settings(2e-6, {0., 0., -g});
  s.local_damping      = 0.7;
  Simulation sim(model, s);
  const int  n = 10;
  for (int i = 0; i < n; ++i)
    sim.spheres().add(i, {0., 0., R + 2 * R * i}, R, density);
  sim.walls().push_back(floor_wall(0.));
  sim.setup();
  sim.run_steps(200000);
  // Slices of one diameter centred on the contacts: slice k holds the contact between spheres
  // k and k + 1, which carries the weight of the n − k − 1 spheres above it.
  const auto profile = force_profile(sim, R, R + 2 * R * (n - 1), n - 1);
  for (int k2 = 0; k2 + 1 < n; ++k2)
  {
    const double expected = (n - k2 - 1) * m * g;
    EXPECT_EQ(profile.n_contacts[k2], 1u);
    EXPECT_LT(rel(profile.mean_normal_force[k2], expected), 1e-3) << "slice " << k2;
  }
  std::printf("column: top contact %.4e N (mg %.4e), bottom pair %.4e N (%.4e)\n", profile.mean_normal_force[n - 2],
              m * g, profile.mean_normal_force[0], (n - 1) * m * g);
}
