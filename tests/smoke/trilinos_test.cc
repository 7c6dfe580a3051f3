// Smoke test: Trilinos through deal.II — a distributed sparse matrix, CG and ML AMG.
// Registered to run on 2 ranks.
//
// Problem: the 1-D Laplacian A = tridiag(−1, 2, −1) of size n with b = 1. Its exact discrete
// solution is x_i = i (n + 1 − i) / 2 for i = 1 … n: the second difference of that
// quadratic is exactly −1 and it vanishes at i = 0 and i = n + 1, so A x = 1 holds exactly.

#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>

#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/lac/trilinos_vector.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

TEST(SmokeTrilinos, LaplacianCgAmgMatchesExactDiscreteSolution)
{
  const MPI_Comm                  comm = MPI_COMM_WORLD;
  const dealii::types::global_dof_index n    = 100;

  const dealii::IndexSet owned =
    dealii::Utilities::MPI::create_evenly_distributed_partitioning(comm, n);
  // With 100 rows on 2 ranks every rank owns some; the assembly below must not need that.
  EXPECT_GT(owned.n_elements(), 0u);

  dealii::TrilinosWrappers::SparsityPattern sparsity(owned, comm, 3);
  for (const auto i : owned)
    for (const auto j : {i - 1, i, i + 1})
      if (j < n) // i − 1 wraps around for i = 0 (unsigned)
        sparsity.add(i, j);
  sparsity.compress();

  dealii::TrilinosWrappers::SparseMatrix A;
  A.reinit(sparsity);
  dealii::TrilinosWrappers::MPI::Vector b(owned, comm);
  dealii::TrilinosWrappers::MPI::Vector x(owned, comm);
  for (const auto i : owned)
    {
      A.set(i, i, 2.);
      if (i > 0)
        A.set(i, i - 1, -1.);
      if (i + 1 < n)
        A.set(i, i + 1, -1.);
      b[i] = 1.;
    }
  A.compress(dealii::VectorOperation::insert);
  b.compress(dealii::VectorOperation::insert);

  // At n = 100 ML stops at one level (deal.II sets "coarse: max size" to 2000) and solves
  // it directly, so this checks the plumbing; smoke.fem exercises a real AMG hierarchy.
  dealii::TrilinosWrappers::PreconditionAMG                 amg;
  dealii::TrilinosWrappers::PreconditionAMG::AdditionalData amg_data;
  amg_data.elliptic = true;
  amg.initialize(A, amg_data);

  // ‖x − x*‖/‖x*‖ ≤ cond(A) ‖r‖/‖b‖ with cond(A) ≈ 4(n+1)²/π² ≈ 4.1e3: a residual
  // reduction of 1e-13 bounds the relative error by ~4e-10, well inside the 1e-8 asked.
  dealii::SolverControl control(1000, 1e-13 * b.l2_norm());
  dealii::SolverCG<dealii::TrilinosWrappers::MPI::Vector> cg(control);
  cg.solve(A, x, b, amg);

  double max_error = 0.;
  double max_exact = 0.;
  for (const auto k : owned)
    {
      const double i     = static_cast<double>(k + 1);
      const double exact = i * (static_cast<double>(n) + 1. - i) / 2.;
      max_error          = std::max(max_error, std::abs(x[k] - exact));
      max_exact          = std::max(max_exact, exact);
    }
  max_error = dealii::Utilities::MPI::max(max_error, comm);
  max_exact = dealii::Utilities::MPI::max(max_exact, comm);
  const double relative_error = max_error / max_exact;

  // Tolerance 1e-8 relative (max norm): see the bound on the CG tolerance above.
  EXPECT_LT(relative_error, 1e-8);
  if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
    std::printf("smoke.trilinos: n = %u, CG+AMG %u iterations, max relative error %.1e "
                "(tolerance 1e-8) -> %s\n",
                static_cast<unsigned int>(n),
                control.last_step(),
                relative_error,
                relative_error < 1e-8 ? "PASS" : "FAIL");
}
