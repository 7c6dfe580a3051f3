// The coupled DEM–FE scenario against closed forms (issue 7's verification): a DEM block of a
// simple cubic lattice between two FE layers of a laterally confined column under a surface
// load. Registered on 1 and 2 MPI ranks; the 2-rank run also repeats the problem on rank 0
// alone (MPI_COMM_SELF) and compares.

#include <coupling/coupled_scenario.h>
#include <dem/geogrid.h>
#include <dem/particle_io.h>
#include <dem/simulation.h>
#include <fem/elastic_solid.h>

#include "../fem/fem_test_helpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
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
    s.time_step           = 2e-4;
    s.lumped_mass         = true;
    p.sphere_radius       = 0.01;
    p.local_damping       = 0.3;
    p.sub_steps           = 0; // 11 DEM steps per FE step
    p.end_time            = 0.03;
    p.output_directory    = directory;
    p.monitor_interval    = 1;
    return p;
  }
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
  // balance. The residual is what still vibrates (measured 0.4 % of q A); 1 %.
  const double qA = 10e3 * 0.04;
  EXPECT_LT(std::abs(r.dem_wall_force[2]), 0.01 * qA);

  // Interface energy: what the exchange created or lost, against the work of the load
  // (measured 1.8e-3 of it at N = 11); 1 %.
  const double energy = std::abs(r.interface_energy_error) / r.load_work;
  EXPECT_LT(energy, 0.01);
  report("coupling.column: interface energy error %.3g J = %.2e of the load's work %.3g J (< 1e-2) -> %s\n",
         r.interface_energy_error, energy, r.load_work, verdict(energy < 0.01));

  // 1-D consolidation: the subgrade's mean top settlement is q H / M (verification.md);
  // within 1 %. The mean over the floor with the nodal weights of a uniform pressure is
  // exact for any distribution of the same total (Betti), so the grain-scale pattern of the
  // contact forces does not enter.
  const double closed = 10e3 * 0.2 / p.solid.domain.layers[2].material.constrained_modulus();
  const double error  = std::abs(r.floor_settlement - closed) / closed;
  EXPECT_LT(error, 0.01);
  report("coupling.column: subgrade settlement %.5g mm vs q H / M = %.5g mm: %.2f %% (< 1 %%) -> %s\n",
         1e3 * r.floor_settlement, 1e3 * closed, 100. * error, verdict(error < 0.01));
  // What the scenario promises to write, and every file coupled.pvd names exists.
  if (rank() == 0)
  {
    const std::filesystem::path dir(p.output_directory);
    for (const char *file : {"coupled.pvd", "monitors.csv", "summary.txt", "used_parameters.prm", "fe/solution.pvd",
                             "dem/particles.pvd", "dem/walls.pvd"})
      EXPECT_TRUE(std::filesystem::exists(dir / file)) << file;
    std::ifstream     pvd(dir / "coupled.pvd");
    const std::string text((std::istreambuf_iterator<char>(pvd)), std::istreambuf_iterator<char>());
    const std::regex  entry("file=\"([^\"]+)\"");
    unsigned int      n = 0;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), entry); it != std::sregex_iterator(); ++it, ++n)
      EXPECT_TRUE(std::filesystem::exists(dir / (*it)[1].str())) << (*it)[1].str();
    EXPECT_EQ(n, 6u); // first and last state, three parts each
  }
  report("coupling.column: N = %u, dt_F = %.3g s, %u FE steps; DEM %.3g s, FE %.3g s, exchange %.3g s\n",
         r.sub_steps, r.fe_time_step, r.fe_steps, r.dem_seconds, r.fe_seconds, r.exchange_seconds);
}

TEST(Coupled, InterfaceEnergyErrorFallsWithTheFeStep)
{
  // Same column, FE steps of 2e-4 s (N = 11) and 1e-4 s (N = 6): the staggered exchange's
  // energy error must shrink (measured: by 9.7x, about Δt_F^3.3).
  std::ostringstream          log;
  coupling::CoupledParameters p = column("coupled_test_energy_np" + std::to_string(n_ranks()));
  const coupling::CoupledResult coarse = coupling::run_coupled_scenario(p, MPI_COMM_WORLD, "", log);
  p.solid.time_step                    = 1e-4;
  const coupling::CoupledResult fine   = coupling::run_coupled_scenario(p, MPI_COMM_WORLD, "", log);
  const double ratio = std::abs(coarse.interface_energy_error) / std::abs(fine.interface_energy_error);
  EXPECT_GT(ratio, 2.);
  report("coupling.energy: interface energy error %.3g J (dt_F = %.0e s, N = %u), %.3g J (dt_F = %.0e s, N = %u): "
         "ratio %.3g (> 2) -> %s\n",
         coarse.interface_energy_error, coarse.fe_time_step, coarse.sub_steps, fine.interface_energy_error,
         fine.fe_time_step, fine.sub_steps, ratio, verdict(ratio > 2.));
}

TEST(Coupled, InterfaceEnergyErrorIsSmallUnderACyclicLoad)
{
  // The column under three cycles of a 25 Hz haversine, 0 to 10 kPa and back: each cycle
  // unloads it, so the lattice lifts off the floor and lands again. The load's net work
  // returns to nearly 0 each cycle, so the scale is its gross work Σ |ΔW| over the FE steps.
  // Issue 7: the interface energy error E_int below 1 % of it (measured 7.9e-4), and falling
  // with Δt_F (2e-4 s, N = 11 against 1e-4 s, N = 6; measured 9.7 x).
  coupling::CoupledParameters p = column("coupled_test_cyclic_np" + std::to_string(n_ranks()));
  fem::LoadHistory &history     = p.solid.surface_loads[0].history;
  history.kind                  = fem::LoadHistory::Kind::haversine;
  history.frequency             = 25.;
  p.end_time                    = 3. / history.frequency;
  std::ostringstream            log;
  const coupling::CoupledResult coarse = coupling::run_coupled_scenario(p, MPI_COMM_WORLD, "", log);
  p.solid.time_step = 1e-4;
  p.output_directory += "_fine";
  const coupling::CoupledResult fine = coupling::run_coupled_scenario(p, MPI_COMM_WORLD, "", log);

  const double share_coarse = std::abs(coarse.interface_energy_error) / coarse.load_work_gross;
  const double share_fine   = std::abs(fine.interface_energy_error) / fine.load_work_gross;
  EXPECT_GT(coarse.load_work_gross, 10. * std::abs(coarse.load_work)); // it is cyclic
  EXPECT_LT(share_coarse, 0.01);
  EXPECT_LT(share_fine, share_coarse);
  EXPECT_LT(coarse.max_force_balance_error, 1e-12);
  report("coupling.cyclic: E_int %.3g J of gross load work %.3g J (net %.3g J): %.2e (< 1e-2) -> %s; at dt_F = %.0e s "
         "%.2e: %.3g x smaller (falls) -> %s\n",
         coarse.interface_energy_error, coarse.load_work_gross, coarse.load_work, share_coarse,
         verdict(share_coarse < 0.01), fine.fe_time_step, share_fine, share_coarse / share_fine,
         verdict(share_fine < share_coarse));
}

TEST(Coupled, RigidTranslationChangesNoContactForceAndDoesNoInterfaceWork)
{
  // The patch test of the coupling (issue 7, verification.md's coupling invariants). The
  // column floats in z: rollers on its sides, its base free, squeezed between the surface
  // load and an equal traction on the base, both ramped to 10 kPa over 10 ms and held to
  // 30 ms. The FE encloses its DEM zone (x, y in [0.05, 0.15] m, 5 x 5 x 5 spheres) on all six
  // faces. Run it at rest, and again with all of it, FE and grains, moving at 0.05 m/s in z
  // from the start (1.5 mm by the end, several hundred times the contacts' overlaps). A rigid
  // translation must be invisible to the physics: the grains' loads on the FE, every contact
  // (their elastic energy) and the interface energy error E_int must be those at rest.
  // - No damping that acts on absolute velocity: no Rayleigh α, no local damping.
  // - No contact dashpots either (restitution 1). The lattice's lateral contacts sit at zero
  //   overlap, so a dashpot force switches on and off with round-off in their distance: with
  //   restitution 0.5 the roof load differs by 1.4 % (a 5 nm shift already changes loads by
  //   1 %). That is the lattice's knife edge, not the coupling.
  coupling::CoupledParameters p = column("coupled_test_rigid_np" + std::to_string(n_ranks()));
  fem::ElasticSolidParameters &s = p.solid;
  s.domain.dem_zone              = fem::Box3{{{0.05, 0.05, -0.2}}, {{0.15, 0.15, -0.1}}};
  for (fem::Layer &l : s.domain.layers)
    l.material.rayleigh_alpha = 0.;
  s.face_conditions[4] = fem::FaceCondition::free;
  fem::BoundaryTraction base;
  base.boundary_id     = 4;
  base.traction        = {{0., 0., 10e3}};
  base.history         = s.surface_loads[0].history;
  s.boundary_tractions = {base};
  p.local_damping      = 0.;
  p.restitution        = 1.;
  p.end_time           = 0.03;
  std::ostringstream            log;
  const coupling::CoupledResult rest = coupling::run_coupled_scenario(p, MPI_COMM_WORLD, "", log);
  p.initial_velocity                 = {{0., 0., 0.05}};
  p.output_directory += "_moving";
  const coupling::CoupledResult moving = coupling::run_coupled_scenario(p, MPI_COMM_WORLD, "", log);

  // Contact forces: the grains' load on the floor and the roof, and the elastic energy of all
  // contacts. Round-off only (measured 5e-12 to 4e-11); 1e-8.
  auto relative = [](const double a, const double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); };
  const double floor = relative(moving.floor_force, rest.floor_force), roof = relative(moving.roof_force, rest.roof_force);
  const double elastic = relative(moving.dem_elastic_energy, rest.dem_elastic_energy);
  EXPECT_GT(std::abs(rest.floor_force), 0.5 * 10e3 * 0.01); // the zone carries its share of the load
  EXPECT_LT(floor, 1e-8);
  EXPECT_LT(roof, 1e-8);
  EXPECT_LT(elastic, 1e-8);
  // Interface work: the translation adds v·(impulse) to the FE's and the grains' side alike,
  // so E_int stays; its change within 1e-8 of the external work (issue 7).
  const double work = std::abs(moving.interface_energy_error - rest.interface_energy_error) / rest.load_work;
  EXPECT_LT(work, 1e-8);
  // The DEM's own energy balance, undamped: an enclosed zone ran away here before contacts
  // with deformable triangles were chosen by their closest points (Simulation::
  // choose_face_contacts); 1e-6 of the load's work.
  const double dem_balance = std::abs(rest.dem_energy_balance_error) / rest.load_work;
  EXPECT_LT(dem_balance, 1e-6);
  // And the zone moved as a whole: the floor's mean settlement is the rest run's minus v t.
  const double shift = relative(rest.floor_settlement - moving.floor_settlement, 0.05 * p.end_time);
  EXPECT_LT(shift, 1e-8);
  report("coupling.rigid: moving at 0.05 m/s vs at rest: floor load %.6g N (rel. diff %.1e), roof %.1e, contact "
         "energy %.1e (< 1e-8); E_int change %.1e of the load's work %.3g J (< 1e-8); floor moved v t to %.1e; DEM "
         "energy balance %.1e of the load's work (< 1e-6) -> %s\n",
         rest.floor_force, floor, roof, elastic, work, rest.load_work, shift, dem_balance,
         verdict(floor < 1e-8 && roof < 1e-8 && elastic < 1e-8 && work < 1e-8 && shift < 1e-8 && dem_balance < 1e-6));
}

TEST(Coupled, EquivalentContinuumGivesTheSameSurfaceSettlement)
{
  // Replace the DEM block by an FE layer of its homogenised stiffness: each column of the
  // lattice is a chain of n_z − 1 sphere contacts and 2 wall contacts, all k_n, over the
  // height H = n_z d, so M = k_n H / ((n_z + 1) d²) = 41.67 MPa (ν = 0, no lateral coupling).
  // The far-field settlement (top surface centre) must agree within 5 % (issue 7).
  std::ostringstream            log;
  const coupling::CoupledParameters p = column("coupled_test_equivalent_np" + std::to_string(n_ranks()));
  const coupling::CoupledResult     r = coupling::run_coupled_scenario(p, MPI_COMM_WORLD, "", log);

  const double d = 2. * p.sphere_radius, h = 0.1, n_z = h / d;
  const double m_zone = p.normal_stiffness * h / ((n_z + 1.) * d * d);
  fem::ElasticSolidParameters fe = p.solid;
  fe.domain.dem_zone.reset();
  fe.domain.layers[1].material = material(m_zone, 0., 2000.);
  fem::ElasticSolid solid(fe, MPI_COMM_WORLD);
  solid.setup();
  solid.solve_static(p.solid.surface_loads[0].history.peak_time());
  const double equivalent = -solid.point_values({{{0.1, 0.1, 0.}}})[0].displacement[2];
  const double difference = std::abs(r.surface_settlement - equivalent) / equivalent;
  EXPECT_LT(difference, 0.05);
  report("coupling.equivalent: surface settlement coupled %.5g mm, FE with the zone as M = %.4g MPa %.5g mm: "
         "%.2f %% (< 5 %%) -> %s\n",
         1e3 * r.surface_settlement, 1e-6 * m_zone, 1e3 * equivalent, 100. * difference, verdict(difference < 0.05));
}

TEST(Coupled, SettlesUnderGravityAndCarriesItsWeightToTheBase)
{
  // The column with gravity on both sides (issue 7): it settles for 0.2 s before the load
  // (gravity ramps over the first 0.1 s; t runs from -0.2 s to 0), then q ramps to 10 kPa
  // over 20 ms and rests to 0.1 s. At rest the FE base carries the FE's weight, the grains'
  // and the load, and the subgrade settles as a laterally confined column.
  coupling::CoupledParameters p = column("coupled_test_gravity_np" + std::to_string(n_ranks()));
  p.solid.gravity                          = 9.81;
  p.settling_time                          = 0.2;
  p.solid.surface_loads[0].history.duration = 0.02;
  p.end_time                               = 0.1;
  std::ostringstream            log;
  const coupling::CoupledResult r = coupling::run_coupled_scenario(p, MPI_COMM_WORLD, "", log);

  // The weights against ρ g V per layer and Σ m g (500 spheres); to round-off.
  const double g = 9.81, area = 0.04, r_s = p.sphere_radius;
  const double fe_weight  = g * area * (2000. * 0.1 + 1900. * 0.2);
  const double dem_weight = 500. * p.density * 4. / 3. * M_PI * r_s * r_s * r_s * g;
  EXPECT_NEAR(r.fe_weight, fe_weight, 1e-12 * fe_weight);
  EXPECT_NEAR(r.dem_weight, dem_weight, 1e-12 * dem_weight);

  // At rest the base reaction (from the FE's nodal residuals at the fixed base) equals the
  // weight plus the applied load within 1e-6 (issue 7), after settling (t = 0) and at the end.
  // The frictionless rigid side walls of the zone carry nothing vertical.
  const double weight = fe_weight + dem_weight, qA = 10e3 * area;
  const double settled = std::abs(r.settled_support_reaction_z + r.settled_rigid_wall_force_z - weight) / weight;
  const double loaded  = std::abs(r.support_reaction_z + r.rigid_wall_force_z - weight - qA) / (weight + qA);
  EXPECT_LT(settled, 1e-6);
  EXPECT_LT(loaded, 1e-6);
  report("coupling.gravity: base reaction %.10g N vs weight %.10g N after settling: %.2e (< 1e-6) -> %s; "
         "%.10g N vs weight + qA %.10g N at the end: %.2e (< 1e-6) -> %s\n",
         r.settled_support_reaction_z, weight, settled, verdict(settled < 1e-6), r.support_reaction_z, weight + qA,
         loaded, verdict(loaded < 1e-6));

  // The subgrade's top (the zone's floor) under what rests on it, (W_upper + W_grains) / A + q,
  // and its own weight: s = (p H + ρ g H² / 2) / M (1-D consolidation, verification.md);
  // linear elements give the nodal values of a 1-D bar exactly, so at rest what remains is
  // the residual motion (measured 1.1e-7; the load-only column above, still ringing at its
  // end, 0.55 %). 1e-4.
  const double M       = p.solid.domain.layers[2].material.constrained_modulus(), H = 0.2;
  const double above   = (g * area * 2000. * 0.1 + dem_weight) / area + 10e3;
  const double closed  = (above * H + 0.5 * 1900. * g * H * H) / M;
  const double error   = std::abs(r.floor_settlement - closed) / closed;
  EXPECT_LT(error, 1e-4);
  report("coupling.gravity: subgrade settlement %.6g mm vs (p H + rho g H^2/2) / M = %.6g mm: %.2e (< 1e-4) -> %s\n",
         1e3 * r.floor_settlement, 1e3 * closed, error, verdict(error < 1e-4));

  // The exchange stays exact in force and small in energy with gravity on both sides, and the
  // DEM's own balance (ramped gravity booked) stays small against the load work.
  EXPECT_LT(r.max_force_balance_error, 1e-12);
  const double energy = std::abs(r.interface_energy_error) / r.load_work_gross;
  EXPECT_LT(energy, 0.01);
  report("coupling.gravity: kinetic energy at t = 0: grains %.2e J, FE %.2e J; E_int %.3g J = %.2e of the gross "
         "load work %.4g J (< 1e-2) -> %s; DEM energy balance %.2e J\n",
         r.settled_dem_kinetic, r.settled_fe_kinetic, r.interface_energy_error, energy, r.load_work_gross,
         verdict(energy < 0.01), r.dem_energy_balance_error);
}

TEST(Coupled, AGeogridZoneSettlesAndCarriesItsTrueWeightToTheBase)
{
  // A 0.1 m x 0.1 m column whose zone holds a BG1 sheet (bonded spheres, mass-scaled x 1e3)
  // between 1 and 2 lattice layers, in a gap of its junction thickness: the grains above drop
  // onto the sheet while gravity settles the column (0.3 s, local damping 0.7). The DEM's
  // weight is the grains' and the sheet's true weight (g / S on the scaled sheet), to
  // round-off, and the FE base carries it with the FE's. The zone does not come to rest to
  // issue 7's 1e-6 here (the column without a sheet does: SettlesUnderGravityAndCarriesItsWeightToTheBase): its
  // kinetic energy stays near 2e-7 J, and the base reaction rings by up to 2e-4 in the last
  // 50 ms (2.8e-5 at t = 0). 1e-4 catches a sheet weighing S times its weight (0.12), not one
  // weighing nothing (1.2e-4); the DEM weight's check above does. The exchange stays exact.
  coupling::CoupledParameters p = column("coupled_test_geogrid_np" + std::to_string(n_ranks()));
  const dem::GeogridGeometry  bg1 = dem::geogrid_preset("BG1");
  const double                d = 2. * p.sphere_radius, t = bg1.junction_sphere_diameter();
  const double                zone_height = 3. * d + t;
  fem::ElasticSolidParameters &s = p.solid;
  s.domain.x_range  = {{0., 0.1}};
  s.domain.y_range  = {{0., 0.1}};
  s.domain.layers[1].thickness = zone_height;
  s.domain.dem_zone = fem::Box3{{{0., 0., -0.1 - zone_height}}, {{0.1, 0.1, -0.1}}};
  s.surface_loads[0].rectangle = {{0., 0.1, 0., 0.1}};
  s.gravity                    = 9.81;
  p.settling_time              = 0.3;
  p.end_time                   = 2e-4; // one step of the load's ramp
  p.reinforcement              = "geogrid";
  p.geogrid.preset             = "BG1";
  p.geogrid_height             = -0.1 - zone_height + d + 0.5 * t;
  p.geogrid_mass_scaling       = 1e3;
  p.local_damping              = 0.7; // to rest sooner
  std::ostringstream            log;
  const coupling::CoupledResult r = coupling::run_coupled_scenario(p, MPI_COMM_WORLD, "", log);

  // The sheet's true mass from its spheres (density 800 kg/m³), not S times it.
  const double g = 9.81, area = 0.01;
  const dem::GeogridSheet sheet = dem::build_geogrid_sheet(bg1, 0.5 * t, 0.1 - 0.5 * t, 0.5 * t, 0.1 - 0.5 * t, 0.);
  double sheet_mass = 0.;
  for (const double radius : sheet.radius)
    sheet_mass += p.geogrid.density * 4. / 3. * M_PI * radius * radius * radius;
  const double grains     = 75. * p.density * 4. / 3. * M_PI * std::pow(p.sphere_radius, 3) * g;
  const double fe_weight  = g * area * (2000. * 0.1 + 1900. * 0.2);
  const double dem_weight = grains + sheet_mass * g;
  EXPECT_EQ(r.n_spheres, 75u + sheet.n_spheres());
  EXPECT_NEAR(r.dem_weight, dem_weight, 1e-12 * dem_weight);
  EXPECT_NEAR(r.fe_weight, fe_weight, 1e-12 * fe_weight);
  const double weight  = fe_weight + dem_weight;
  const double settled = std::abs(r.settled_support_reaction_z + r.settled_rigid_wall_force_z - weight) / weight;
  EXPECT_LT(settled, 1e-4);
  EXPECT_LT(r.max_force_balance_error, 1e-12);
  report("coupling.geogrid: %llu spheres (%zu of BG1); DEM weight %.10g N (sheet %.4g N of it); base reaction "
         "%.10g N vs weight %.10g N after settling: %.2e (< 1e-4) -> %s; grains' and sheet's kinetic energy %.2e J; "
         "force balance %.1e (< 1e-12)\n",
         static_cast<unsigned long long>(r.n_spheres), sheet.n_spheres(), r.dem_weight, sheet_mass * g,
         r.settled_support_reaction_z, weight, settled, verdict(settled < 1e-4), r.settled_dem_kinetic,
         r.max_force_balance_error);
}

TEST(Coupled, APackingFromAFileRunsAsTheSamePackingBuiltIn)
{
  // The lattice written to a CSV (dem::write_spheres_csv, in the lattice's order) and
  // read back with Packing = file: the same spheres, so the same run, to the last bit.
  coupling::CoupledParameters p = column("coupled_test_file_np" + std::to_string(n_ranks()));
  p.end_time                    = 0.005;
  std::ostringstream            log;
  const coupling::CoupledResult lattice = coupling::run_coupled_scenario(p, MPI_COMM_WORLD, "", log);

  const std::string csv = "coupled_test_file_np" + std::to_string(n_ranks()) + "_lattice.csv";
  if (rank() == 0)
  {
    const std::unique_ptr<dem::Simulation> sim = coupling::make_zone_dem(p);
    std::vector<dem::SphereSeed>           lattice_spheres(sim->spheres().size());
    for (std::size_t i = 0; i < lattice_spheres.size(); ++i)
      lattice_spheres[i] = {sim->spheres().position[i], sim->spheres().radius[i], {}};
    dem::write_spheres_csv(csv, lattice_spheres, "the column's lattice");
  }
  MPI_Barrier(MPI_COMM_WORLD);
  p.packing          = "file";
  p.sphere_file      = csv;
  p.sphere_radius    = 0.0123; // unused with a file
  p.output_directory += "_from_file";
  const coupling::CoupledResult file = coupling::run_coupled_scenario(p, MPI_COMM_WORLD, "", log);
  EXPECT_EQ(file.n_spheres, 500u);
  EXPECT_EQ(file.floor_settlement, lattice.floor_settlement);
  EXPECT_EQ(file.roof_settlement, lattice.roof_settlement);
  EXPECT_EQ(file.dem_wall_force[2], lattice.dem_wall_force[2]);
  report("coupling.file: 500 spheres from a CSV: floor settlement %.12g mm vs the built-in lattice's %.12g mm -> %s\n",
         1e3 * file.floor_settlement, 1e3 * lattice.floor_settlement,
         verdict(file.floor_settlement == lattice.floor_settlement));

  // A sphere that reaches out of the zone is refused, naming the file and the row.
  if (rank() == 0)
  {
    std::ofstream out(csv, std::ios::app);
    out << "0.1,0.1,-0.095,0.01,0,0,0\n"; // its centre 5 mm above the roof
  }
  MPI_Barrier(MPI_COMM_WORLD);
  try
  {
    coupling::run_coupled_scenario(p, MPI_COMM_WORLD, "", log);
    ADD_FAILURE() << "a sphere outside the zone was accepted";
  }
  catch (const std::exception &e)
  {
    // deal.II wraps its messages: compare with the whitespace collapsed.
    const std::string what = std::regex_replace(std::string(e.what()), std::regex("\\s+"), " ");
    EXPECT_NE(what.find("DEM zone/Sphere file '" + csv + "': the sphere of data row 501"), std::string::npos) << what;
    EXPECT_NE(what.find("through its +z face"), std::string::npos) << what;
  }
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
    // Issue 7: identical to 1e-10 (measured 1e-13; CG stops at 1e-10 on different partitions).
    EXPECT_LT(std::abs(two.floor_settlement - one.floor_settlement), 1e-10 * scale);
    EXPECT_LT(std::abs(two.roof_settlement - one.roof_settlement), 1e-10 * std::abs(one.roof_settlement));
    EXPECT_LT(std::abs(two.dem_wall_force[2] - one.dem_wall_force[2]), 1e-6 * 400.);
    std::printf("coupling.ranks: floor settlement on 2 ranks %.12g mm, on 1 rank %.12g mm (rel. diff %.2e)\n",
                1e3 * two.floor_settlement, 1e3 * one.floor_settlement,
                std::abs(two.floor_settlement - one.floor_settlement) / scale);
  }
}
