// Smoke test: p4est through deal.II's parallel::distributed::Triangulation. Registered to
// run on 2 ranks.

#include <deal.II/base/mpi.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/grid/grid_generator.h>

#include <gtest/gtest.h>

#include <cstdio>

TEST(SmokeP4est, DistributedCubeRefinedTwice)
{
  const MPI_Comm comm = MPI_COMM_WORLD;

  // 2 × 2 × 2 coarse cells (p4est trees), refined twice: 8 · 8² = 512 active cells.
  dealii::parallel::distributed::Triangulation<3> triangulation(comm);
  dealii::GridGenerator::subdivided_hyper_cube(triangulation, 2);
  triangulation.refine_global(2);

  const unsigned int n_owned = triangulation.n_locally_owned_active_cells();
  const unsigned int n_ranks_with_no_cells =
    dealii::Utilities::MPI::sum(n_owned == 0 ? 1u : 0u, comm);

  // Counts of cells are integers: exact.
  EXPECT_EQ(triangulation.n_global_active_cells(), 512u);
  EXPECT_EQ(dealii::Utilities::MPI::sum(n_owned, comm), 512u);
  EXPECT_GT(n_owned, 0u);

  if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
    std::printf("smoke.p4est: %u active cells on %u ranks, rank 0 owns %u, ranks owning "
                "none: %u -> %s\n",
                static_cast<unsigned int>(triangulation.n_global_active_cells()),
                dealii::Utilities::MPI::n_mpi_processes(comm),
                n_owned,
                n_ranks_with_no_cells,
                triangulation.n_global_active_cells() == 512 && n_ranks_with_no_cells == 0 ?
                  "PASS" :
                  "FAIL");
}
