// Smoke test: interlock_fem on deal.II + p4est + Trilinos — the laterally confined layered
// column of ../shared/reference/verification.md against its closed form. Registered to run
// on 2 ranks.

#include <fem/elastic_column.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

namespace
{
  // verification.md, "Laterally confined layered column": q = 100 kPa on ballast over capping
  // over subgrade.
  interlock::fem::ConfinedColumnParameters
  track_bed_column()
  {
    interlock::fem::ConfinedColumnParameters parameters;
    parameters.layers = {{"ballast", 0.30, 200.e6, 0.30},
                         {"capping", 0.15, 80.e6, 0.35},
                         {"subgrade", 3.00, 30.e6, 0.40}};
    parameters.surface_pressure  = 100.e3;
    parameters.width             = 1.;
    parameters.n_lateral_cells   = 2;
    parameters.n_cells_per_layer = 2;
    parameters.degree            = 1;
    parameters.solver_tolerance  = 1e-12;
    return parameters;
  }

  // Above 2000 dofs, so that ML builds a real hierarchy instead of solving directly on a
  // single level (deal.II sets ML's "coarse: max size" to 2000). Few cells per layer keep
  // the cells' aspect ratios at or below 6:1; at 4 × 4 × 10 per layer (17:1 in the capping)
  // CG + AMG needed three times as many iterations.
  interlock::fem::ConfinedColumnParameters
  multilevel_column()
  {
    auto parameters              = track_bed_column();
    parameters.n_lateral_cells   = 8;
    parameters.n_cells_per_layer = 4;
    return parameters;
  }

  int
  rank()
  {
    int r = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
  }

  void
  check_against_closed_form(const interlock::fem::ConfinedColumnParameters &parameters,
                            const char                                     *label)
  {
    interlock::fem::ConfinedColumn     column(parameters, MPI_COMM_WORLD);
    const interlock::fem::ConfinedColumnResult result = column.run();

    const double relative_error =
      std::abs(result.top_settlement - result.closed_form_settlement) /
      result.closed_form_settlement;
    // 1e-8 relative: the exact solution (piecewise linear in z, kinks on mesh planes) lies in
    // the FE space, so only the CG stop (relative residual 1e-12) and round-off remain.
    EXPECT_LT(relative_error, 1e-8);
    if (rank() == 0)
      std::printf("smoke.fem: %s, %llu dofs, %u CG iterations: settlement %.3f mm, closed "
                  "form %.3f mm, relative error %.1e (tolerance 1e-8) -> %s\n",
                  label,
                  static_cast<unsigned long long>(result.n_dofs),
                  result.n_cg_iterations,
                  result.top_settlement * 1e3,
                  result.closed_form_settlement * 1e3,
                  relative_error,
                  relative_error < 1e-8 ? "PASS" : "FAIL");
  }
} // namespace

TEST(SmokeFem, ClosedFormMatchesVerificationTable)
{
  // verification.md lists the layer settlements to 1 µm: 0.111 + 0.117 + 4.667 mm.
  // Tolerance 0.5 µm per layer: the table's rounding.
  const auto   parameters = track_bed_column();
  const double table_mm[] = {0.111, 0.117, 4.667};
  double       total_mm   = 0.;
  for (unsigned int i = 0; i < 3; ++i)
    {
      const auto  &layer = parameters.layers[i];
      const double s_mm  = parameters.surface_pressure * layer.thickness /
                          interlock::fem::constrained_modulus(layer.youngs_modulus,
                                                              layer.poissons_ratio) *
                          1e3;
      EXPECT_NEAR(s_mm, table_mm[i], 0.5e-3) << layer.name;
      total_mm += s_mm;
    }
  EXPECT_DOUBLE_EQ(interlock::fem::confined_column_settlement(parameters) * 1e3, total_mm);
}

TEST(SmokeFem, ConfinedColumnQ1MatchesClosedForm)
{
  check_against_closed_form(multilevel_column(), "Q1");
}

TEST(SmokeFem, ConfinedColumnQ2MatchesClosedForm)
{
  // Q2 takes the AMG's higher-order path, again above 2000 dofs; the exact solution is
  // still in the FE space.
  auto parameters              = track_bed_column();
  parameters.degree            = 2;
  parameters.n_lateral_cells   = 4;
  parameters.n_cells_per_layer = 2;
  check_against_closed_form(parameters, "Q2");
}

TEST(SmokeFem, RejectsIncompressibleLayer)
{
  auto parameters                     = track_bed_column();
  parameters.layers[2].poissons_ratio = 0.5;
  try
    {
      interlock::fem::ConfinedColumn column(parameters, MPI_COMM_WORLD);
      ADD_FAILURE() << "nu = 0.5 was accepted";
    }
  catch (const std::exception &e)
    {
      // The message must name the entry so that the user can find it.
      const std::string what = e.what();
      EXPECT_NE(what.find("layers[2] ('subgrade').poissons_ratio"), std::string::npos) << what;
    }
}

TEST(SmokeFem, RejectsEmptyLayers)
{
  auto parameters = track_bed_column();
  parameters.layers.clear();
  EXPECT_THROW(interlock::fem::confined_column_settlement(parameters), std::exception);
}

TEST(SmokeFem, ReportsNonConvergence)
{
  auto parameters                  = multilevel_column();
  parameters.max_solver_iterations = 1;
  interlock::fem::ConfinedColumn column(parameters, MPI_COMM_WORLD);
  try
    {
      column.run();
      ADD_FAILURE() << "one CG iteration was enough: the test no longer triggers the error";
    }
  catch (const std::exception &e)
    {
      const std::string what = e.what();
      EXPECT_NE(what.find("max_solver_iterations"), std::string::npos) << what;
    }
}
