// Boussinesq: a flexible circular load q of radius a on an elastic half-space gives on its
// axis σ_z(z) = q [1 − z³/(a² + z²)^{3/2}] (verification.md; Poulos & Davis). q = 100 kPa,
// a = 0.15 m, E = 50 MPa, ν = 0.3: σ_z = 64.6 / 28.4 / 14.6 / 8.7 kPa at z = 0.15 / 0.30 /
// 0.45 / 0.60 m. Quarter model (the axis is the edge x = y = 0, symmetry rollers), domain
// 20 a = 3 m in every direction, rollers on the far sides, fixed bottom; Q2 with graded
// refinement near the load. Registered on 2 MPI ranks.

#include "fem_test_helpers.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

using namespace interlock::fem;
using namespace interlock::fem::test;

TEST(Boussinesq, AxialStressUnderCircularLoad)
{
  const double q = 100.e3, a = 0.15, E = 50.e6, nu = 0.3, L = 20. * a;
  const auto   start = std::chrono::steady_clock::now();

  ElasticSolidParameters p;
  p.degree                   = 2;
  p.domain.x_range           = {{0., L}};
  p.domain.y_range           = {{0., L}};
  p.domain.cell_size         = 0.375;
  p.domain.layers            = {layer("half-space", L, material(E, nu, 2000.))};
  // Three levels in [0, 2a]² × [−0.9 m, 0] (h = 0.047 m there, a/h = 3.2), graded by the 2:1
  // rule to h = 0.375 m in the far field.
  p.domain.refinement_region = Box3{{{0., 0., -0.9}}, {{2. * a, 2. * a, 0.}}};
  p.domain.refinement_levels = 3;
  p.gravity                  = 0.;
  SurfaceLoad load;
  load.shape    = SurfaceLoad::Shape::circle;
  load.centre   = {{0., 0.}};
  load.radius   = a;
  load.pressure = q;
  p.surface_loads.push_back(load);
  p.solver_tolerance = 1e-10;

  ElasticSolid solid(p, MPI_COMM_WORLD);
  solid.setup();
  const SolveInfo info = solid.solve_static(0.);

  // The load the mesh carries: a quarter of q π a².
  const double load_error = std::abs(-solid.total_surface_load(0.)[2] / (q * M_PI * a * a / 4.) - 1.);
  EXPECT_LT(load_error, 5e-3);

  const double        depths[] = {0.15, 0.30, 0.45, 0.60};
  std::vector<Point3> points;
  for (const double z : depths)
    points.push_back({{0., 0., -z}});
  points.push_back({{0., 0., 0.}});
  const std::vector<PointValues> values = solid.point_values(points);

  double worst = 0.;
  for (unsigned int k = 0; k < 4; ++k)
    {
      const double z        = depths[k];
      const double exact    = q * (1. - z * z * z / std::pow(a * a + z * z, 1.5));
      const double computed = -values[k].stress[2];
      const double error    = std::abs(computed / exact - 1.);
      worst                 = std::max(worst, error);
      // 3 %: the tolerance; the discretisation error at a/h = 3.2 with Q2 and the
      // finite 20 a domain (fixed base, far rollers) together stay below it.
      EXPECT_LT(error, 0.03) << "z = " << z;
      report("fem.boussinesq: z = %.2f m: sigma_z %.2f kPa (closed form %.2f kPa), error %.2f %%\n",
             z,
             computed / 1e3,
             exact / 1e3,
             100. * error);
    }
  const double w0       = -values[4].displacement[2];
  const double w0_exact = 2. * q * a * (1. - nu * nu) / E;
  const double seconds  = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report("fem.boussinesq: Q2, %llu dofs, %u CG iterations, %.1f s; load carried %.2f %% off; "
         "worst sigma_z error %.2f %% (tolerance 3 %%) -> %s; centre settlement %.3f mm "
         "(half-space %.3f mm; the 20a domain with a fixed base is stiffer, not asserted)\n",
         static_cast<unsigned long long>(solid.n_dofs()),
         info.n_iterations,
         seconds,
         100. * load_error,
         100. * worst,
         verdict(worst < 0.03),
         w0 * 1e3,
         w0_exact * 1e3);
}
