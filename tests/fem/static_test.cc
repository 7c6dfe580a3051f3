// Static verification of ElasticSolid against closed forms that lie in the FE space, so that
// the FE solution must reproduce them to solver tolerance and round-off on any mesh:
// the laterally confined layered column (verification.md), the geostatic state of a layered
// column (σ_zz = −Σ ρ g h, σ_xx = ν/(1−ν) σ_zz) and the patch tests (triaxial, and simple shear
// with its rotation) on a distorted mesh with hanging nodes. Registered on 1 and 2 MPI ranks.

#include "fem_test_helpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

using namespace interlock::fem;
using namespace interlock::fem::test;

namespace
{
  // Σ q H_i / M_i down to depth d (m).
  double
  confined_settlement_below(const ElasticSolidParameters &p, const double q, const double depth)
  {
    double s = 0., top = 0.;
    for (const Layer &l : p.domain.layers)
      {
        const double h = std::clamp(depth - top, 0., l.thickness);
        s += q * (l.thickness - h) / l.material.constrained_modulus();
        top += l.thickness;
      }
    return s;
  }

  void
  check_layered_column(const unsigned int degree, const char *label)
  {
    const double           q = 100.e3;
    ElasticSolidParameters p = layered_column(q);
    p.degree                 = degree;
    // Hanging nodes in one corner, across the ballast–capping interface.
    p.domain.refinement_region = Box3{{{0., 0., -0.6}}, {{0.5, 0.5, 0.}}};
    p.domain.refinement_levels = 1;
    ElasticSolid solid(p, MPI_COMM_WORLD);
    solid.setup();
    const SolveInfo info = solid.solve_static(0.);

    // Settlement of the top and of each interface against Σ q H_i / M_i of the layers below.
    const double closed_form = confined_settlement_below(p, q, 0.);
    EXPECT_NEAR(closed_form * 1e3, 0.111 + 0.117 + 4.667, 1e-3) << "verification.md's table";
    std::vector<Point3> points;
    std::vector<double> expected;
    for (const double depth : {0., 0.30, 0.45, 1.7})
      for (const Point3 &xy : {Point3{{0.1, 0.2, 0.}}, Point3{{0.8, 0.7, 0.}}, Point3{{0.5, 0.5, 0.}}})
        {
          points.push_back({{xy[0], xy[1], -depth}});
          expected.push_back(confined_settlement_below(p, q, depth));
        }
    const std::vector<PointValues> values = solid.point_values(points);
    double                         worst  = 0.;
    for (std::size_t k = 0; k < points.size(); ++k)
      {
        worst = std::max(worst, std::abs(-values[k].displacement[2] - expected[k]) / closed_form);
        // No lateral motion: rollers and a laterally uniform load.
        EXPECT_LT(std::abs(values[k].displacement[0]) / closed_form, 1e-8);
        // σ_zz = −q in every layer.
        EXPECT_NEAR(values[k].stress[2] / q, -1., 1e-8);
      }
    // 1e-8 relative: the exact u_z (linear per layer, kinks at the interfaces, which are mesh
    // planes) is in the FE space; only the CG stop (1e-12) and round-off remain.
    EXPECT_LT(worst, 1e-8);
    report("fem.static: layered column %s, %llu dofs, %u CG iterations: top settlement %.4f mm "
           "(closed form %.4f mm), worst relative error %.1e (tolerance 1e-8) -> %s\n",
           label,
           static_cast<unsigned long long>(solid.n_dofs()),
           info.n_iterations,
           -values[0].displacement[2] * 1e3,
           closed_form * 1e3,
           worst,
           verdict(worst < 1e-8));
  }
} // namespace

TEST(StaticVerification, LayeredColumnQ1WithHangingNodes)
{
  check_layered_column(1, "Q1");
}

TEST(StaticVerification, LayeredColumnQ2WithHangingNodes)
{
  check_layered_column(2, "Q2");
}

TEST(StaticVerification, GeostaticStressQ2)
{
  // Under gravity with rollers on the sides, σ_zz(d) = −Σ ρ_i g h_i (piecewise linear) and
  // ε_xx = ε_yy = 0 so σ_xx = σ_yy = ν/(1−ν) σ_zz (elastic K0). u_z is piecewise quadratic:
  // exact in Q2.
  ElasticSolidParameters p = layered_column();
  p.degree                 = 2;
  p.gravity                = 9.81;
  p.surface_loads.clear();
  ElasticSolid solid(p, MPI_COMM_WORLD);
  solid.setup();
  const SolveInfo info = solid.solve_geostatic();

  std::vector<Point3> points;
  std::vector<double> sigma_v;
  std::vector<double> k0;
  double              top = 0., overburden = 0.;
  for (const Layer &l : p.domain.layers)
    {
      for (const double f : {0.25, 0.5, 0.9})
        {
          points.push_back({{0.3, 0.6, -(top + f * l.thickness)}});
          sigma_v.push_back(-(overburden + l.material.density * p.gravity * f * l.thickness));
          k0.push_back(l.material.poissons_ratio / (1. - l.material.poissons_ratio));
        }
      overburden += l.material.density * p.gravity * l.thickness;
      top += l.thickness;
    }
  const std::vector<PointValues> values = solid.point_values(points);
  double                         worst  = 0.;
  for (std::size_t k = 0; k < points.size(); ++k)
    {
      worst = std::max(worst, std::abs(values[k].total_stress[2] - sigma_v[k]) / overburden);
      worst = std::max(worst, std::abs(values[k].total_stress[0] - k0[k] * sigma_v[k]) / overburden);
      // The geostatic state is not part of the load response.
      EXPECT_EQ(values[k].stress[2], 0.);
    }
  EXPECT_LT(worst, 1e-8);
  report("fem.static: geostatic Q2, %llu dofs, %u CG iterations: sigma_zz at the base %.2f kPa, "
         "worst error in sigma_zz and K0 sigma_zz %.1e of the overburden (tolerance 1e-8) -> %s\n",
         static_cast<unsigned long long>(solid.n_dofs()),
         info.n_iterations,
         -overburden / 1e3,
         worst,
         verdict(worst < 1e-8));
}

namespace
{
  // The patch tests' mesh: a unit cube [0,1]² × [−1,0] of one material (E = 50 MPa, ν = 0.3),
  // cells of 1/3, one level of local refinement in @p refined (hanging nodes), interior
  // vertices moved at random by up to 15 % of their shortest edge; no gravity.
  ElasticSolidParameters
  distorted_cube(const unsigned int degree, const Box3 &refined)
  {
    ElasticSolidParameters p;
    p.degree                     = degree;
    p.domain.x_range             = {{0., 1.}};
    p.domain.y_range             = {{0., 1.}};
    p.domain.cell_size           = 1. / 3.;
    p.domain.layers              = {layer("block", 1., material(50.e6, 0.3, 2000.))};
    p.domain.refinement_region   = refined;
    p.domain.refinement_levels   = 1;
    p.domain.vertex_perturbation = 0.15;
    p.gravity                    = 0.;
    p.solver_tolerance           = 1e-13;
    return p;
  }

  void
  check_patch_test(const unsigned int degree, const char *label)
  {
    // The distorted cube, rollers on x = 0, y = 0, z = −1 and tractions (σ_xx, 0, 0),
    // (0, σ_yy, 0), (0, 0, σ_zz) on the opposite faces: the exact solution is the uniform
    // stress σ = diag(σ_xx, σ_yy, σ_zz) with the linear displacement u = ε (x − x0),
    // ε = C⁻¹ σ. A linear field is in the isoparametric space of any such mesh (distorted,
    // with hanging nodes), so FE must reproduce it to round-off.
    ElasticSolidParameters p = distorted_cube(degree, Box3{{{0., 0., -0.4}}, {{0.4, 0.4, 0.}}});
    p.face_conditions = {{FaceCondition::roller,
                          FaceCondition::free,
                          FaceCondition::roller,
                          FaceCondition::free,
                          FaceCondition::roller,
                          FaceCondition::free}};
    const double sigma[3]      = {-100.e3, -50.e3, -200.e3};
    for (unsigned int d = 0; d < 3; ++d)
      {
        BoundaryTraction t;
        t.boundary_id          = 2 * d + 1; // x_max, y_max, top
        t.traction[d]          = sigma[d];
        p.boundary_tractions.push_back(t);
      }

    ElasticSolid solid(p, MPI_COMM_WORLD);
    solid.setup();
    solid.solve_static(0.);

    const double E = 50.e6, nu = 0.3;
    double       strain[3];
    for (unsigned int d = 0; d < 3; ++d)
      strain[d] = (sigma[d] - nu * (sigma[(d + 1) % 3] + sigma[(d + 2) % 3])) / E;
    const Point3 origin = {{0., 0., -1.}};

    const std::vector<Point3> points = grid_points({0.05, 0.21, 0.5, 0.77, 0.95},
                                                   {0.13, 0.36, 0.81},
                                                   {-0.97, -0.55, -0.31, -0.12, -0.02});
    const std::vector<PointValues> values = solid.point_values(points);
    double                         u_scale = 0., worst_u = 0., worst_sigma = 0.;
    for (std::size_t k = 0; k < points.size(); ++k)
      for (unsigned int d = 0; d < 3; ++d)
        {
          const double exact = strain[d] * (points[k][d] - origin[d]);
          u_scale            = std::max(u_scale, std::abs(exact));
          worst_u            = std::max(worst_u, std::abs(values[k].displacement[d] - exact));
          worst_sigma        = std::max(worst_sigma, std::abs(values[k].stress[d] - sigma[d]));
          worst_sigma        = std::max(worst_sigma, std::abs(values[k].stress[3 + d]));
        }
    // The vertices too (boundary ones, from the coupling interface).
    for (const unsigned int id : {boundary_id::x_max, boundary_id::top})
      for (const InterfaceVertex &v : solid.boundary_vertices(id))
        for (unsigned int d = 0; d < 3; ++d)
          worst_u = std::max(worst_u, std::abs(v.displacement[d] - strain[d] * (v.position[d] - origin[d])));
    worst_u /= u_scale;
    worst_sigma /= 200.e3;
    // 1e-9: CG stops at 1e-13 relative residual; the mesh's condition number (distorted,
    // refined cells) amplifies that by at most ~1e3 here.
    EXPECT_LT(worst_u, 1e-9);
    EXPECT_LT(worst_sigma, 1e-9);
    report("fem.static: patch test %s on a distorted mesh with hanging nodes, %llu dofs: "
           "worst displacement error %.1e, worst stress error %.1e (relative, tolerance 1e-9) -> %s\n",
           label,
           static_cast<unsigned long long>(solid.n_dofs()),
           worst_u,
           worst_sigma,
           verdict(worst_u < 1e-9 && worst_sigma < 1e-9));
  }

  void
  check_shear_patch_test(const unsigned int degree, const char *label)
  {
    // The same distorted, locally refined cube in simple shear: base fixed, traction (τ, 0, 0)
    // on the top, (0, 0, ∓τ) on x = 0 and x = 1 (σ n with σ_xz = τ), the y faces free. The
    // exact solution u = (τ/μ (z − z0), 0, 0) has a rotation besides its strain; σ_xz = τ is the
    // only stress.
    ElasticSolidParameters p = distorted_cube(degree, Box3{{{0.6, 0., -1.}}, {{1., 0.4, -0.6}}});
    p.face_conditions = base_fixed_faces();
    const double tau = 30.e3;
    const std::pair<unsigned int, std::array<double, 3>> tractions[] = {
      {boundary_id::top, {{tau, 0., 0.}}},
      {boundary_id::x_min, {{0., 0., -tau}}},
      {boundary_id::x_max, {{0., 0., tau}}}};
    for (const auto &[id, traction] : tractions)
      {
        BoundaryTraction t;
        t.boundary_id = id;
        for (unsigned int d = 0; d < 3; ++d)
          t.traction[d] = traction[d];
        p.boundary_tractions.push_back(t);
      }

    ElasticSolid solid(p, MPI_COMM_WORLD);
    solid.setup();
    solid.solve_static(0.);

    const double mu = 50.e6 / (2. * (1. + 0.3)), z0 = -1.;
    const std::vector<Point3> points = grid_points({0.03, 0.29, 0.5, 0.71, 0.97},
                                                   {0.11, 0.47, 0.89},
                                                   {-0.98, -0.66, -0.41, -0.17, -0.01});
    const std::vector<PointValues> values = solid.point_values(points);
    const double                   u_scale = tau / mu; // u_x at the top
    double                         worst_u = 0., worst_sigma = 0.;
    for (std::size_t k = 0; k < points.size(); ++k)
      {
        const double exact[3] = {tau / mu * (points[k][2] - z0), 0., 0.};
        for (unsigned int d = 0; d < 3; ++d)
          worst_u = std::max(worst_u, std::abs(values[k].displacement[d] - exact[d]));
        // Voigt order xx, yy, zz, yz, xz, xy.
        for (unsigned int c = 0; c < 6; ++c)
          worst_sigma = std::max(worst_sigma, std::abs(values[k].stress[c] - (c == 4 ? tau : 0.)));
      }
    for (const InterfaceVertex &v : solid.boundary_vertices(boundary_id::top))
      {
        worst_u = std::max(worst_u, std::abs(v.displacement[0] - tau / mu * (v.position[2] - z0)));
        worst_u = std::max(worst_u, std::max(std::abs(v.displacement[1]), std::abs(v.displacement[2])));
      }
    worst_u /= u_scale;
    worst_sigma /= tau;
    EXPECT_LT(worst_u, 1e-9);
    EXPECT_LT(worst_sigma, 1e-9);
    report("fem.static: shear patch test %s (u = tau/mu (z - z0) e_x: strain and rotation) on a distorted "
           "mesh with hanging nodes, %llu dofs: worst displacement error %.1e, worst stress error %.1e "
           "(relative, tolerance 1e-9) -> %s\n",
           label,
           static_cast<unsigned long long>(solid.n_dofs()),
           worst_u,
           worst_sigma,
           verdict(worst_u < 1e-9 && worst_sigma < 1e-9));
  }
} // namespace

TEST(StaticVerification, PatchTestQ1)
{
  check_patch_test(1, "Q1");
}

TEST(StaticVerification, ShearPatchTestQ1)
{
  check_shear_patch_test(1, "Q1");
}

TEST(StaticVerification, ShearPatchTestQ2)
{
  check_shear_patch_test(2, "Q2");
}

TEST(StaticVerification, PatchTestQ2)
{
  check_patch_test(2, "Q2");
}

TEST(StaticVerification, SurfaceLoadTotalsMatchFootprint)
{
  // The assembled load of a footprint equals pressure × area: exactly for a rectangle (its
  // edges are mesh lines), and for a circle to 0.5 % (indicator function on 8 × 8 sub-faces
  // of the faces its rim cuts, h = 0.125 m for a = 0.3 m).
  ElasticSolidParameters p = layered_column();
  p.surface_loads[0].rectangle = {{0.2, 0.7, 0.1, 0.35}};
  SurfaceLoad circle;
  circle.shape    = SurfaceLoad::Shape::circle;
  circle.centre   = {{0., 0.}};
  circle.radius   = 0.3;
  circle.pressure = 50.e3;
  p.domain.cell_size = 0.125;
  p.surface_loads.push_back(circle);
  ElasticSolid solid(p, MPI_COMM_WORLD);
  solid.setup();
  // Both loads are constant: the total is the sum (a quarter of the circle is inside).
  const Point3 total    = solid.total_surface_load(0.);
  const double expected = -(100.e3 * 0.5 * 0.25 + 50.e3 * M_PI * 0.09 / 4.);
  EXPECT_NEAR(total[2] / expected, 1., 5e-3);
  EXPECT_EQ(total[0], 0.);
  report("fem.static: footprint loads, rectangle + quarter circle: %.2f N (exact %.2f N), "
         "relative error %.1e (tolerance 5e-3) -> %s\n",
         total[2],
         expected,
         std::abs(total[2] / expected - 1.),
         verdict(std::abs(total[2] / expected - 1.) < 5e-3));
}

TEST(StaticVerification, SupportReactionBalancesWeightAndLoad)
{
  // The layered column (hanging nodes across the ballast–capping interface) under its weight
  // and q over the whole top: the fixed base's reaction from the nodal residuals
  // (ElasticSolid::support_reaction) is ρ g V + q A, with gravity as a geostatic state and as
  // a load (set_gravity_factor, the coupled scenario's way); the rollers on the sides take
  // no vertical force and, with the K0 state, balance each other. 1e-9: the CG stop (1e-12).
  const double           q = 100.e3;
  ElasticSolidParameters p = layered_column(q);
  p.gravity                = 9.81;
  p.domain.refinement_region = Box3{{{0., 0., -0.6}}, {{0.5, 0.5, 0.}}};
  p.domain.refinement_levels = 1;
  double weight = 0.;
  for (const Layer &l : p.domain.layers)
    weight += l.material.density * p.gravity * l.thickness; // per m², A = 1 m²
  const double expected = weight + q;

  for (const bool as_load : {false, true})
    {
      ElasticSolid solid(p, MPI_COMM_WORLD);
      solid.setup();
      EXPECT_NEAR(solid.weight(), weight, 1e-12 * weight);
      if (as_load)
        solid.set_gravity_factor([](double) { return 1.; });
      else
        solid.solve_geostatic();
      solid.solve_static(0.);
      const Point3 base  = solid.support_reaction(boundary_id::bottom);
      const Point3 x_min = solid.support_reaction(boundary_id::x_min);
      const Point3 x_max = solid.support_reaction(boundary_id::x_max);
      const Point3 all   = solid.support_reaction({0, 1, 2, 3, 4});
      const double error = std::abs(base[2] - expected) / expected;
      EXPECT_LT(error, 1e-9);
      EXPECT_LT(std::abs(all[2] - expected), 1e-9 * expected); // the rollers add nothing vertical
      // All supports together balance no horizontal load (each edge dof once).
      EXPECT_LT(std::abs(all[0]) + std::abs(all[1]), 1e-9 * expected);
      EXPECT_EQ(x_min[1], 0.); // a roller holds its normal component only
      EXPECT_EQ(x_min[2], 0.);
      EXPECT_GT(x_min[0], 0.); // the K0 state pushes on the walls: the wall pushes back in +x
      EXPECT_LT(x_max[0], 0.);
      report("fem.static: support reaction, gravity as %s: base %.10g N vs rho g V + q A = %.10g N: %.1e "
             "(tolerance 1e-9); side rollers %.6g N, %.6g N -> %s\n",
             as_load ? "a load" : "a geostatic state", base[2], expected, error, x_min[0], x_max[0],
             verdict(error < 1e-9));
    }

  // Only fixed and roller faces have a reaction.
  ElasticSolid solid(p, MPI_COMM_WORLD);
  solid.setup();
  EXPECT_THROW(solid.support_reaction(boundary_id::top), std::exception);
  EXPECT_THROW(solid.support_reaction(7), std::exception);
  solid.solve_geostatic();
  EXPECT_THROW(solid.set_gravity_factor([](double) { return 1.; }), std::exception);
}
