// Benchmark of interlock_fem's static and Newmark solves (never a test): a layered block
// L × L × 1 m (ballast 0.25 m, capping 0.25 m, subgrade 0.5 m; coarse cells of 0.25 m refined
// three times, h = 1/32 m; L = 0.5, 1, 1.75 m), Q1, rollers on the sides, fixed base, a
// uniform pressure on the top; CG + ML AMG with the six rigid-body modes, to 1e-8 relative
// (the reference program's tolerance). Per size: mesh, dof setup, assembly, AMG setup,
// CG solve and iterations; a re-solve with the AMG reused; the Newmark effective matrix and
// its AMG; then the mean of 10 Newmark steps with the AMG reused, in µs per dof.
//
//   mpirun -np 2 bench/fem_static_bench [30k|100k|300k ...] [--threshold=0.02] [--sweeps=2] [--verbose]
//   [--translations-only]
//   (default: all three sizes, the ElasticSolidParameters defaults of the AMG settings)
//
// Prints one line per size and a machine-readable RESULT line per size (rank 0).

#include <fem/elastic_solid.h>
#include <fem/huge_pages.h>

#include <deal.II/base/mpi.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

namespace
{
  using namespace interlock::fem;

  double
  now()
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }

  Layer
  layer(const std::string &name, const double thickness, const double E, const double nu, const double rho)
  {
    Layer l;
    l.name                    = name;
    l.thickness               = thickness;
    l.material.youngs_modulus = E;
    l.material.poissons_ratio = nu;
    l.material.density        = rho;
    return l;
  }

  // 3 (32 L + 1)² · 33 dofs.
  void
  run(const std::string &label,
      const double       width,
      const double       threshold,
      const unsigned int sweeps,
      const bool         verbose,
      const bool         rotations,
      const MPI_Comm     comm)
  {
    ElasticSolidParameters p;
    p.domain.x_range            = {{0., width}};
    p.domain.y_range            = {{0., width}};
    p.domain.cell_size          = 0.25;
    p.domain.global_refinements = 3;
    p.domain.layers             = {layer("ballast", 0.25, 200.e6, 0.3, 1700.),
                       layer("capping", 0.25, 80.e6, 0.35, 2000.),
                       layer("subgrade", 0.5, 30.e6, 0.4, 1900.)};
    p.gravity                   = 0.;
    SurfaceLoad load;
    load.rectangle = {{0., width, 0., width}};
    load.pressure  = 100.e3;
    p.surface_loads.push_back(load);
    p.solver_tolerance          = 1e-8;
    p.amg_aggregation_threshold = threshold;
    p.amg_smoother_sweeps       = sweeps;
    p.time_step                 = 1e-3;
    p.verbose                   = verbose;
    p.amg_rotational_modes      = rotations;

    MPI_Barrier(comm);
    const double t0 = now();
    ElasticSolid solid(p, comm);
    solid.setup();
    const SetupTimes setup = solid.setup_times();
    const SolveInfo  first = solid.solve_static(0.);
    MPI_Barrier(comm);
    const double total = now() - t0;

    const SolveInfo resolve = solid.solve_static(0.);

    solid.reset_state(0.);
    const SolveInfo    newmark_first = solid.advance(); // builds the effective matrix and AMG
    const unsigned int n_steps       = 10;
    unsigned int       iterations    = 0;
    MPI_Barrier(comm);
    const double t1 = now();
    for (unsigned int n = 0; n < n_steps; ++n)
      iterations += solid.advance().n_iterations;
    MPI_Barrier(comm);
    const double step = (now() - t1) / n_steps;

    const double n_dofs = static_cast<double>(solid.n_dofs());
    if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
      {
        const int ranks = dealii::Utilities::MPI::n_mpi_processes(comm);
        std::printf("%-5s AMG threshold %g, sweeps %u, near-null space %s\n",
                    label.c_str(),
                    threshold,
                    sweeps,
                    rotations ? "translations + rotations" : "translations");
        std::printf("%-5s %8.0f dofs, %d rank(s): mesh %.2f s, dofs %.2f s, assembly %.2f s, AMG %.2f s, "
                    "CG %.2f s (%u it); total %.2f s = %.1f us/dof | re-solve %.2f s (%u it) = %.1f us/dof | "
                    "Newmark: effective matrix %.2f s + AMG %.2f s, step %.3f s (%.1f it) = %.2f us/dof\n",
                    label.c_str(),
                    n_dofs,
                    ranks,
                    setup.mesh,
                    setup.dofs,
                    setup.assembly,
                    first.preconditioner_seconds,
                    first.solve_seconds,
                    first.n_iterations,
                    total,
                    total / n_dofs * 1e6,
                    resolve.solve_seconds,
                    resolve.n_iterations,
                    resolve.solve_seconds / n_dofs * 1e6,
                    newmark_first.assembly_seconds,
                    newmark_first.preconditioner_seconds,
                    step,
                    double(iterations) / n_steps,
                    step / n_dofs * 1e6);
        std::printf("RESULT size=%s ranks=%d dofs=%.0f mesh_s=%.3f dofs_s=%.3f assembly_s=%.3f amg_s=%.3f "
                    "cg_s=%.3f cg_it=%u total_s=%.3f total_us_per_dof=%.2f resolve_s=%.3f "
                    "resolve_us_per_dof=%.2f newmark_step_s=%.4f newmark_it=%.1f newmark_us_per_dof=%.2f\n",
                    label.c_str(),
                    ranks,
                    n_dofs,
                    setup.mesh,
                    setup.dofs,
                    setup.assembly,
                    first.preconditioner_seconds,
                    first.solve_seconds,
                    first.n_iterations,
                    total,
                    total / n_dofs * 1e6,
                    resolve.solve_seconds,
                    resolve.solve_seconds / n_dofs * 1e6,
                    step,
                    double(iterations) / n_steps,
                    step / n_dofs * 1e6);
        std::fflush(stdout);
      }
  }
} // namespace

int
main(int argc, char **argv)
{
  use_huge_pages(argv);
  try
    {
      dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
      std::vector<std::string> sizes;
      double                   threshold = ElasticSolidParameters().amg_aggregation_threshold;
      unsigned int             sweeps    = ElasticSolidParameters().amg_smoother_sweeps;
      bool                     verbose   = false;
      bool                     rotations = true;
      for (int i = 1; i < argc; ++i)
        {
          const std::string a = argv[i];
          if (a.rfind("--threshold=", 0) == 0)
            threshold = std::stod(a.substr(12));
          else if (a.rfind("--sweeps=", 0) == 0)
            sweeps = std::stoul(a.substr(9));
          else if (a == "--verbose")
            verbose = true;
          else if (a == "--translations-only")
            rotations = false;
          else
            sizes.push_back(a);
        }
      if (sizes.empty())
        sizes = {"30k", "100k", "300k"};
      for (const std::string &size : sizes)
        {
          // 3 (32 L + 1)² · 33 dofs: L = 0.5 → 28.6k, 1 → 108k, 1.75 → 322k.
          const double width = size == "30k" ? 0.5 : size == "100k" ? 1. : size == "300k" ? 1.75 : 0.;
          if (width == 0.)
            {
              std::cerr << "fem_static_bench: unknown size '" << size << "' (30k, 100k, 300k)\n";
              return 2;
            }
          run(size, width, threshold, sweeps, verbose, rotations, MPI_COMM_WORLD);
        }
    }
  catch (const std::exception &e)
    {
      std::cerr << "fem_static_bench: " << e.what() << std::endl;
      return 1;
    }
  return 0;
}
