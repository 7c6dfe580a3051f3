// Smoke test: Open MPI runs, and deal.II's MPI utilities see the same world as raw MPI.
// Registered to run on 2 ranks.

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <mpi.h>

#include <iostream>

TEST(SmokeMpi, TwoRanksAndAllreduceOfRankIds)
{
  const MPI_Comm     comm    = MPI_COMM_WORLD;
  const unsigned int n_ranks = dealii::Utilities::MPI::n_mpi_processes(comm);
  const unsigned int rank    = dealii::Utilities::MPI::this_mpi_process(comm);
  ASSERT_EQ(n_ranks, 2u) << "register this test with mpiexec -n 2";

  int raw_size = 0;
  MPI_Comm_size(comm, &raw_size);
  EXPECT_EQ(static_cast<unsigned int>(raw_size), n_ranks);

  // Σ_{r<n} r = n(n−1)/2; integers, so exact.
  const int expected_sum = static_cast<int>(n_ranks * (n_ranks - 1) / 2);
  int       raw_sum      = -1;
  const int my_rank      = static_cast<int>(rank);
  MPI_Allreduce(&my_rank, &raw_sum, 1, MPI_INT, MPI_SUM, comm);
  EXPECT_EQ(raw_sum, expected_sum);
  EXPECT_EQ(dealii::Utilities::MPI::sum(my_rank, comm), expected_sum);
  EXPECT_EQ(dealii::Utilities::MPI::max(my_rank, comm), static_cast<int>(n_ranks) - 1);

  if (rank == 0)
    std::cout << "smoke.mpi: " << n_ranks << " ranks, sum of rank ids " << raw_sum
              << " (expected " << expected_sum << ") -> "
              << (raw_sum == expected_sum ? "PASS" : "FAIL") << std::endl;
}
