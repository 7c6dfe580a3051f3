// The coupled DEM–FE scenario against closed forms (issue 7's verification): a DEM block of a
// simple cubic lattice between two FE layers of a laterally confined column under a surface
// load. Registered on 1 and 2 MPI ranks; the 2-rank run also repeats the problem on rank 0
// alone (MPI_COMM_SELF) and compares.

#include <coupling/coupled_scenario.h>

#include "../fem/fem_test_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

using namespace interlock;
using namespace interlock::fem::test;

namespace
{
  // examples/coupled_column/column.prm, shortened: a 0.2 m x 0.2 m column, upper FE layer
  // 0.1 m, DEM zone 0.1 m (10 x 10 x 5 spheres of r = 10 mm), subgrade 0.2 m, FE cells of
  // 50 mm; rollers on the sides, fixed base; q ramps to 10 kPa in 10 ms, then rests.
  coupling::CoupledParameters column(const std::string &directory)
  {
    coupling::CoupledParameters p;
    fem::ElasticSolidParameters &s = p.solid;
    s.domain.x_range   = {{0., 0.2}};
    s.domain.y_range   = {{0., 0.2}};
    s.domain.cell_size = 0.05;
    s.domain.layers    = {layer("upper", 0.1, material(100e6, 0.3, 2000.)),
                       layer("zone", 0.1, material(50e6, 0.3, 2000.)),
                       layer("subgrade", 0.2, material(30e6, 0.3, 1900.))};
    for (fem::Layer &l : s.domain.layers)
      l.material.rayleigh_alpha = 300.;
    s.domain.dem_zone = fem::Box3{{{0., 0., -0.2}}, {{0.2, 0.2, -0.1}}};
    s.gravity         = 0.;
    fem::SurfaceLoad load;
    load.rectangle        = {{0., 0.2, 0., 0.2}};
    load.pressure         = 10e3;
    load.history.kind     = fem::LoadHistory::Kind::ramp;
    load.history.duration = 0.01;
    s.surface_loads       = {load};
    s.time_step           = 1.8e-5;
    p.sphere_radius       = 0.01;
    p.local_damping       = 0.3;
    p.sub_steps           = 1;
    p.end_time            = 0.03;
    p.output_directory    = directory;
    p.monitor_interval    = 10;
    return p;
  }

  double constrained_modulus(const double E, const double nu) { return E * (1. - nu) / ((1. + nu) * (1. - 2. * nu)); }
} // namespace

TEST(Coupled, ColumnTransfersTheLoadThroughTheDemZone)
{
  const coupling::CoupledParameters p = column("coupled_test_column_np" + std::to_string(n_ranks()));
  std::ostringstream                log;
  const coupling::CoupledResult     r = coupling::run_coupled_scenario(p, MPI_COMM_WORLD, "", log);

  // Every step: Σ DEM wall forces = Σ FE interface loads (the exchange moves forces, it
  // creates none), relative to Σ |F| over the vertices. Tolerance 1e-12 (round-off of sums
  // over 50 vertices and the FE's assembly).
  EXPECT_LT(r.max_force_balance_error, 1e-12);
  report("coupling.column: max |sum DEM wall force - sum FE interface load| / sum |F| = %.2e (< 1e-12) -> %s\n",
         r.max_force_balance_error, verdict(r.max_force_balance_error < 1e-12));

  // At rest, the floor and roof carry q A each, in opposite directions: the DEM block is in
  // balance. The residual is what still vibrates (measured 0.13 % of q A); 1 %.
  const double qA = 10e3 * 0.04;
  EXPECT_LT(std::abs(r.dem_wall_force[2]), 0.01 * qA);

  // Interface energy: what the exchange created or lost, against the work of the load
  // (measured 1e-5 of it); 1 %.
  const double energy = std::abs(r.interface_energy_error) / r.surface_load_work;
  EXPECT_LT(energy, 0.01);
  report("coupling.column: interface energy error %.3g J = %.2e of the load's work %.3g J (< 1e-2) -> %s\n",
         r.interface_energy_error, energy, r.surface_load_work, verdict(energy < 0.01));

  // 1-D consolidation: the subgrade's mean top settlement is q H / M (verification.md);
  // within 1 %. The mean over the floor with the nodal weights of a uniform pressure is
  // exact for any distribution of the same total (Betti), so the grain-scale pattern of the
  // contact forces does not enter.
  const double closed = 10e3 * 0.2 / constrained_modulus(30e6, 0.3);
  const double error  = std::abs(r.floor_settlement - closed) / closed;
  EXPECT_LT(error, 0.01);
  report("coupling.column: subgrade settlement %.5g mm vs q H / M = %.5g mm: %.2f %% (< 1 %%) -> %s\n",
         1e3 * r.floor_settlement, 1e3 * closed, 100. * error, verdict(error < 0.01));
  report("coupling.column: N = %u, dt_F = %.3g s, %u FE steps; DEM %.3g s, FE %.3g s, exchange %.3g s\n",
         r.sub_steps, r.fe_time_step, r.fe_steps, r.dem_seconds, r.fe_seconds, r.exchange_seconds);
}

TEST(Coupled, TwoRanksGiveTheResultOfOne)
{
  if (n_ranks() != 2)
    GTEST_SKIP() << "registered on 2 ranks";
  coupling::CoupledParameters p = column("coupled_test_ranks_np2");
  p.end_time                    = 0.005;
  std::ostringstream            log;
  const coupling::CoupledResult two = coupling::run_coupled_scenario(p, MPI_COMM_WORLD, "", log);
  if (rank() == 0)
  {
    p.output_directory                  = "coupled_test_ranks_np1";
    const coupling::CoupledResult one   = coupling::run_coupled_scenario(p, MPI_COMM_SELF, "", log);
    const double                  scale = std::abs(one.floor_settlement);
    // CG to 1e-10 on different partitions: the states agree to the solver tolerance.
    EXPECT_LT(std::abs(two.floor_settlement - one.floor_settlement), 1e-8 * scale);
    EXPECT_LT(std::abs(two.roof_settlement - one.roof_settlement), 1e-8 * std::abs(one.roof_settlement));
    EXPECT_LT(std::abs(two.dem_wall_force[2] - one.dem_wall_force[2]), 1e-6 * 400.);
    std::printf("coupling.ranks: floor settlement on 2 ranks %.12g mm, on 1 rank %.12g mm (rel. diff %.2e)\n",
                1e3 * two.floor_settlement, 1e3 * one.floor_settlement,
                std::abs(two.floor_settlement - one.floor_settlement) / scale);
  }
}
