// Timing driver for bench/coupled_split.sh (issue 7: a coupled run must not be slower than
// DEM alone plus FE alone by more than 10 %). Not a test.
//
//   coupled_overhead_bench COLUMN.prm [radius=0.005] [end_time=0.03] [repeats=5]
//
// 1. The coupled column (examples/coupled_column/column.prm with the given sphere radius,
//    without gravity): the time of its step loop, DEM + FE + exchange, as
//    run_coupled_scenario() reports it.
// 2. DEM alone, three ways, each for the same number of DEM steps:
//    a. Driven by the FE: the coupled run's DEM zone (same lattice, walls, step) with the
//       triangles' vertices moved, FE step by FE step, along the positions they had in the
//       coupled run (recorded), at constant velocity within each FE step, N DEM steps per
//       run_steps() call: the same grains doing the same work as in the coupled run, without
//       the FE and the exchange. Issue 7's bound is checked against this one.
//    b. Against the coupled run's own walls held still (the FE faces as triangles): what the
//       triangulated boundary costs by itself.
//    c. In a closed box of rigid walls, the spheres 0.1 % larger so that every lattice contact
//       is active: the cheapest DEM of these spheres (all contacts touching, none sliding).
// 3. FE alone: the same FE domain and load, the same number of Newmark steps, no DEM.
// Best of `repeats` runs each, interleaved (the machine's load varies by tens of per cent from
// one run to the next). One thread, one rank.

#include <coupling/coupled_scenario.h>
#include <coupling/interface.h>
#include <dem/simulation.h>
#include <dem/wall.h>
#include <fem/elastic_solid.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <memory>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>

using namespace interlock;

namespace
{
  using Clock = std::chrono::steady_clock;
  double seconds_since(const Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

  double dem_alone(const coupling::CoupledParameters &p, const double dt, const std::uint64_t steps)
  {
    // The coupled run's DEM (coupling::make_zone_dem) in a box of rigid walls.
    const std::unique_ptr<dem::Simulation> sim = coupling::make_zone_dem(p, 1.001);
    const fem::Box3                       &zone = *p.solid.domain.dem_zone;
    for (const dem::Wall &w : dem::box_walls({zone.lower[0], zone.lower[1], zone.lower[2]},
                                             {zone.upper[0], zone.upper[1], zone.upper[2]}))
      sim->walls().push_back(w);
    sim->setup();
    sim->set_time_step(dt);
    const Clock::time_point t0 = Clock::now();
    sim->run_steps(steps);
    return seconds_since(t0);
  }

  // The coupled run's DEM with its own walls: the FE faces of the zone as deformable triangles
  // (Interface::add_walls on the undeformed mesh) and the rigid side walls of the column's
  // zone, set up with the DEM step @p dt; radii scaled by @p radius_scale.
  std::unique_ptr<dem::Simulation> zone_dem_with_fe_walls(const coupling::CoupledParameters &p, const double dt,
                                                          const double radius_scale)
  {
    fem::ElasticSolid solid(p.solid, MPI_COMM_SELF);
    solid.setup();
    coupling::Interface              interface(solid, p.boundary_id, MPI_COMM_SELF);
    std::unique_ptr<dem::Simulation> sim  = coupling::make_zone_dem(p, radius_scale);
    const fem::Box3                 &zone = *p.solid.domain.dem_zone;
    const std::vector<dem::Wall> box = dem::box_walls({zone.lower[0], zone.lower[1], zone.lower[2]},
                                                      {zone.upper[0], zone.upper[1], zone.upper[2]});
    for (unsigned int k = 0; k < 4; ++k) // -x, +x, -y, +y: the column's zone spans its width
      sim->walls().push_back(box[k]);
    interface.add_walls(sim.get());
    sim->setup();
    sim->set_time_step(dt);
    return sim;
  }

  // DEM alone against the coupled run's own walls held still, the lattice 0.1 % larger (all
  // contacts active), the same steps. What separates the coupling's cost from the cost of a
  // triangulated boundary.
  double dem_alone_fe_walls(const coupling::CoupledParameters &p, const double dt, const std::uint64_t steps)
  {
    const std::unique_ptr<dem::Simulation> sim = zone_dem_with_fe_walls(p, dt, 1.001);
    const Clock::time_point t0 = Clock::now();
    sim->run_steps(steps);
    return seconds_since(t0);
  }

  // The deformable triangles' vertices (3 per wall, in wall order) of a DEM after each FE step.
  using WallTrajectory = std::vector<std::vector<dem::Vec3>>;
  std::vector<dem::Vec3> triangle_vertices(const dem::Simulation &sim)
  {
    std::vector<dem::Vec3> vertices;
    for (const dem::Wall &w : sim.walls())
      if (w.deformable())
        for (unsigned int k = 0; k < 3; ++k)
          vertices.push_back(w.vertex(k));
    return vertices;
  }

  // Σ |F_z| over the deformable triangles (N): the load the grains carry, to check that the
  // driven DEM does what the coupled one did.
  double triangle_load(const dem::Simulation &sim)
  {
    double load = 0.;
    for (const dem::Wall &w : sim.walls())
      if (w.deformable())
        load += std::abs(w.force.z);
    return load;
  }

  // DEM alone driven by the FE's boundary motion, recorded from a coupled run (see the header).
  // Its triangles' final load into @p final_load.
  double dem_alone_driven(const coupling::CoupledParameters &p, const double dt, const unsigned int sub_steps,
                          const double dt_fe, const WallTrajectory &trajectory, double &final_load)
  {
    const std::unique_ptr<dem::Simulation> sim = zone_dem_with_fe_walls(p, dt, 1.);
    const Clock::time_point t0 = Clock::now();
    for (const std::vector<dem::Vec3> &target : trajectory)
    {
      std::size_t j = 0;
      for (dem::Wall &w : sim->walls())
        if (w.deformable())
          for (unsigned int k = 0; k < 3; ++k, ++j)
            w.vertex_velocity[k] = (1. / dt_fe) * (target[j] - w.vertex(k));
      sim->run_steps(sub_steps);
    }
    const double seconds = seconds_since(t0);
    final_load           = triangle_load(*sim);
    return seconds;
  }

  double fe_alone(const coupling::CoupledParameters &p, const unsigned int steps)
  {
    fem::ElasticSolid solid(p.solid, MPI_COMM_SELF);
    solid.setup();
    // Timed from the first step, which builds the effective matrix and its AMG, as in the
    // coupled run's FE time.
    const Clock::time_point t0 = Clock::now();
    for (unsigned int n = 0; n < steps; ++n)
      solid.advance();
    return seconds_since(t0);
  }
} // namespace

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  if (argc < 2)
  {
    std::fprintf(stderr, "usage: coupled_overhead_bench COLUMN.prm [radius=0.005] [end_time=0.03] [repeats=5]\n");
    return 2;
  }
  dealii::ParameterHandler prm;
  coupling::CoupledParameters::declare(prm);
  prm.parse_input(argv[1], "", /*skip_undefined=*/true);
  coupling::CoupledParameters p;
  p.parse(prm);
  // The load phase only: no gravity, so no settling before it.
  p.solid.gravity    = 0.;
  p.settling_time    = 0.;
  p.sphere_radius    = argc > 2 ? std::atof(argv[2]) : 0.005;
  p.end_time         = argc > 3 ? std::atof(argv[3]) : 0.03;
  p.vtu_interval     = 0.;
  p.monitor_interval = 1000000;
  p.output_directory = (std::filesystem::temp_directory_path() / "interlock_coupled_overhead").string();

  double coupled = 1e300, dem = 1e300, dem_triangles = 1e300, dem_driven = 1e300, fe = 1e300;
  double coupled_load = 0., driven_load = 0.; // Σ |F_z| on the triangles at the end (N)
  coupling::CoupledResult r;
  const int repeats = argc > 4 ? std::max(1, std::atoi(argv[4])) : 5;
  for (int repeat = 0; repeat < repeats; ++repeat)
  {
    std::ostringstream log;
    WallTrajectory     trajectory;
    const coupling::StepObserver record = [&](const dem::Simulation *sim, const fem::ElasticSolid &) {
      trajectory.push_back(triangle_vertices(*sim));
      coupled_load = triangle_load(*sim);
    };
    const coupling::CoupledResult run = coupling::run_coupled_scenario(p, MPI_COMM_SELF, "", log, record);
    if (run.dem_seconds + run.fe_seconds + run.exchange_seconds < coupled)
    {
      r       = run; // the fastest coupled run, and its split
      coupled = run.dem_seconds + run.fe_seconds + run.exchange_seconds;
    }
    const std::uint64_t steps = std::uint64_t(r.fe_steps) * r.sub_steps;
    dem        = std::min(dem, dem_alone(p, r.dem_time_step, steps));
    dem_triangles = std::min(dem_triangles, dem_alone_fe_walls(p, r.dem_time_step, steps));
    dem_driven = std::min(dem_driven, dem_alone_driven(p, r.dem_time_step, r.sub_steps, r.fe_time_step, trajectory, driven_load));
    fe      = std::min(fe, fe_alone(p, r.fe_steps));
  }
  std::filesystem::remove_all(p.output_directory);
  std::printf("coupled column: %llu spheres, %u FE steps x %u DEM steps, %llu FE dofs\n",
              static_cast<unsigned long long>(r.n_spheres), r.fe_steps, r.sub_steps,
              static_cast<unsigned long long>(r.n_fe_dofs));
  std::printf("coupled step loop %.3f s (DEM %.3f, FE %.3f, exchange %.3f); DEM alone in a rigid box %.3f s, "
              "FE alone %.3f s\n",
              coupled, r.dem_seconds, r.fe_seconds, r.exchange_seconds, dem, fe);
  std::printf("DEM alone against the coupled run's walls (FE faces as still triangles, rigid sides) %.3f s\n",
              dem_triangles);
  std::printf("RESULT coupled / (DEM alone in a rigid box + FE alone) = %.3f; exchange / DEM = %.2f %%\n",
              coupled / (dem + fe), 100. * r.exchange_seconds / r.dem_seconds);
  std::printf("DEM alone driven by the FE (the coupled run's walls moved along their recorded path) %.3f s; "
              "the coupled run's DEM time %.3f s; the triangles' load at the end %.6g N driven, %.6g N coupled\n",
              dem_driven, r.dem_seconds, driven_load, coupled_load);
  std::printf("RESULT coupled / (DEM alone with the same walls + FE alone) = %.3f\n", coupled / (dem_triangles + fe));
  std::printf("RESULT coupled / (DEM alone driven by the FE + FE alone) = %.3f (target <= 1.10)\n",
              coupled / (dem_driven + fe));
  return 0;
}
