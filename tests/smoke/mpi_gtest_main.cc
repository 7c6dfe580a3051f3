// main() for GoogleTest executables that need MPI (and so deal.II's parallel classes):
// initialise MPI once, run the tests on every rank, report from rank 0.
//
// Every rank runs every test, so tests may use collective operations. Rank 0 prints
// GoogleTest's usual report; other ranks print only their failed assertions, prefixed with
// their rank, so that a failure seen on one rank alone is not lost. The exit code is the
// same on every rank: non-zero if any rank failed.

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <iostream>

namespace
{
  class FailurePrinter : public ::testing::EmptyTestEventListener
  {
  public:
    explicit FailurePrinter(const unsigned int rank)
      : rank(rank)
    {}

    void
    OnTestPartResult(const ::testing::TestPartResult &result) override
    {
      if (result.failed())
        std::cerr << "[rank " << rank << "] " << (result.file_name() ? result.file_name() : "")
                  << ':' << result.line_number() << ": failure\n"
                  << result.summary() << std::endl;
    }

  private:
    const unsigned int rank;
  };
} // namespace

int
main(int argc, char **argv)
{
  // One thread per rank: the machines have 2 cores and the MPI tests run 2 ranks.
  dealii::Utilities::MPI::MPI_InitFinalize mpi_initialization(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);

  const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
  if (rank != 0)
    {
      ::testing::TestEventListeners &listeners =
        ::testing::UnitTest::GetInstance()->listeners();
      delete listeners.Release(listeners.default_result_printer());
      listeners.Append(new FailurePrinter(rank));
    }

  const int failed = RUN_ALL_TESTS() != 0 ? 1 : 0;
  return dealii::Utilities::MPI::max(failed, MPI_COMM_WORLD);
}
