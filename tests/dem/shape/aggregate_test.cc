// Convex hulls, generated angular aggregates, and the shipped template library.

#include "shape_test_helpers.h"

#include <dem/shape/aggregate_generator.h>
#include <dem/shape/random.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

using namespace interlock::dem;
using namespace interlock::dem::testing;

namespace
{
  /** Largest signed distance of any of @p points in front of any face plane of @p hull (m). */
  double worst_outside(const SurfaceMesh &hull, const std::vector<Vec3> &points)
  {
    double worst = -1e300;
    for (unsigned int t = 0; t < hull.n_triangles(); ++t)
    {
      const Vec3 n = (1. / norm(hull.area_normal(t))) * hull.area_normal(t);
      for (const Vec3 &p : points)
        worst = std::max(worst, dot(n, p - hull.corner(t, 0)));
    }
    return worst;
  }
} // namespace

// The hull of 500 random points is a valid closed solid with every point on or behind every
// face plane (to 1e-12 of the size: round-off of the plane equations), hence convex, and its
// vertices are input points.
TEST(ConvexHull, RandomPointsGiveValidConvexHull)
{
  shape::Random     random(7);
  std::vector<Vec3> p(500);
  for (Vec3 &x : p)
    x = {random.uniform(-1., 1.), random.uniform(-2., 2.), random.uniform(0., 0.5)};
  const SurfaceMesh h = convex_hull(p);
  h.validate();
  EXPECT_LT(worst_outside(h, p), 1e-12 * 4.6);
  EXPECT_LT(worst_outside(h, h.vertices()), 1e-12 * 4.6);
  EXPECT_LT(h.signed_volume(), 2. * 4. * 0.5);
  EXPECT_GT(h.signed_volume(), 0.9 * 2. * 4. * 0.5); // 500 points nearly fill the box
  std::printf("hull of 500 points in a box: %u vertices, volume fraction %.3f\n", h.n_vertices(), h.signed_volume() / 4.);
}

// Coplanar points on the faces: the corners of a unit cube, face centres and interior points
// give the cube (8 vertices up to coplanar face points, volume 1 to round-off).
TEST(ConvexHull, CubeWithInteriorAndFacePoints)
{
  std::vector<Vec3> p = {{0.5, 0.5, 0.5}, {0.2, 0.3, 0.4}};
  for (int k = 0; k < 8; ++k)
    p.push_back({double(k & 1), double((k >> 1) & 1), double((k >> 2) & 1)});
  p.push_back({0.5, 0.5, 1.});
  p.push_back({0.5, 0., 0.5});
  const SurfaceMesh h = convex_hull(p, "cube");
  h.validate();
  EXPECT_NEAR(h.signed_volume(), 1., 1e-15);
  EXPECT_LE(h.n_vertices(), 10u);
  EXPECT_GE(h.n_vertices(), 8u);
}

TEST(ConvexHull, DegenerateInput)
{
  EXPECT_TRUE(contains(error_of([] { convex_hull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, "three"); }),
                       "convex_hull 'three': needs at least 4 points, got 3"));
  EXPECT_TRUE(contains(error_of([] { convex_hull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.2, 0}}, "flat"); }),
                       "all points are (nearly) in one plane"));
  EXPECT_TRUE(contains(error_of([] { convex_hull({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}}, "line"); }),
                       "all points are (nearly) on one line"));
}

// The generator meets the requested elongation I/L and flatness S/I to 1e-9 (the stretch along
// principal axes is exact up to round-off and the eigen-solver's axis error) for shapes across
// the capping range and several seeds; the result is a valid, convex mesh of the requested
// equivalent diameter in its principal frame (L along x, I along y, S along z).
TEST(AggregateGenerator, MeetsRequestedElongationAndFlatness)
{
  const double requested[][2] = {{0.85, 0.85}, {0.72, 0.72}, {0.58, 0.80}, {0.80, 0.58}, {0.60, 0.60}, {0.45, 0.70}};
  for (const auto &r : requested)
    for (const std::uint64_t seed : {1u, 2u, 3u})
    {
      AggregateParameters prm;
      prm.elongation          = r[0];
      prm.flatness            = r[1];
      prm.seed                = seed;
      prm.equivalent_diameter = 0.01;
      const Aggregate a       = generate_aggregate(prm);
      EXPECT_TRUE(a.converged) << a.description();
      EXPECT_NEAR(a.achieved.elongation(), r[0], 1e-9) << a.description();
      EXPECT_NEAR(a.achieved.flatness(), r[1], 1e-9) << a.description();
      a.mesh.validate();
      EXPECT_LT(worst_outside(a.mesh, a.mesh.vertices()), 1e-12 * 0.02);
      EXPECT_NEAR(a.mesh.equivalent_diameter(), 0.01, 1e-14);
      EXPECT_LT(norm(a.mesh.solid_properties().centroid), 1e-15);
      EXPECT_GT(std::abs(a.achieved.axes[0].x), 0.999);
      EXPECT_GT(std::abs(a.achieved.axes[2].z), 0.999);
      if (seed == 1)
        std::printf("%s\n", a.description().c_str());
    }
}

TEST(AggregateGenerator, DeterministicPerSeed)
{
  AggregateParameters prm;
  const Aggregate     a = generate_aggregate(prm), b = generate_aggregate(prm);
  ASSERT_EQ(a.mesh.n_vertices(), b.mesh.n_vertices());
  for (unsigned int v = 0; v < a.mesh.n_vertices(); ++v)
    EXPECT_EQ(norm(a.mesh.vertices()[v] - b.mesh.vertices()[v]), 0.);
  prm.seed          = 2;
  const Aggregate c = generate_aggregate(prm);
  EXPECT_NE(a.mesh.signed_volume() == c.mesh.signed_volume() && a.mesh.n_vertices() == c.mesh.n_vertices(), true);
}

TEST(AggregateGenerator, BadParameters)
{
  AggregateParameters prm;
  prm.elongation = 1.2;
  EXPECT_TRUE(contains(error_of([&] { generate_aggregate(prm); }), "elongation I/L must be in (0.2, 1]"));
  prm            = {};
  prm.angularity = 0.7;
  EXPECT_TRUE(contains(error_of([&] { generate_aggregate(prm); }), "angularity must be in [0, 0.5]"));
  prm          = {};
  prm.n_points = 5;
  EXPECT_TRUE(contains(error_of([&] { generate_aggregate(prm); }), "n_points 5 is outside 8..10000"));
}

// The shipped library in data/templates/ is what the generator makes: regenerate every
// template and compare (sphere centres and radii to 1e-9 of d_eq: the files hold 17 digits,
// the margin covers a different floating-point contraction on another CPU; an isolated
// greedy tie flipping would show as a count or position mismatch and mean "regenerate").
// With INTERLOCK_WRITE_TEMPLATES=1 in the environment the test writes the files instead.
TEST(TemplateLibrary, ShippedTemplatesMatchTheGenerator)
{
  const bool        write = std::getenv("INTERLOCK_WRITE_TEMPLATES") != nullptr;
  const std::string dir   = source_path("data/templates/");
  std::printf("%-24s %3s %6s %6s %6s %8s %8s %8s\n", "template", "n", "I/L", "S/I", "psi", "dV/V", "mean/d", "max/d");
  for (const TemplateSpecification &spec : capping_template_library())
    for (const unsigned int n : spec.sphere_counts)
    {
      SurfaceMesh      hull;
      const ClumpShape made = make_template(spec, n, &hull);
      const std::string csv = dir + made.name + ".csv", stl = dir + spec.name + ".stl";
      if (write)
      {
        write_clump_shape(made, csv);
        write_stl_ascii(hull, stl);
      }
      const PrincipalExtents e = principal_extents(hull);
      std::printf("%-24s %3u %6.3f %6.3f %6.3f %+8.3f %8.4f %8.4f\n", made.name.c_str(), n, e.elongation(),
                  e.flatness(), sphericity(hull), made.fidelity.volume_error(), made.fidelity.relative_mean_deviation(),
                  made.fidelity.relative_max_deviation());
      const ClumpShape shipped = read_clump_shape(csv);
      ASSERT_EQ(shipped.n_spheres(), made.n_spheres()) << csv << ": regenerate with INTERLOCK_WRITE_TEMPLATES=1";
      for (unsigned int k = 0; k < made.n_spheres(); ++k)
      {
        EXPECT_NEAR(shipped.radii[k], made.radii[k], 1e-9) << csv << " sphere " << k;
        EXPECT_LT(norm(shipped.centres[k] - made.centres[k]), 1e-9) << csv << " sphere " << k;
      }
      EXPECT_NEAR(shipped.equivalent_diameter, 1., 1e-14);
      EXPECT_NEAR(shipped.fidelity.volume_error(), made.fidelity.volume_error(), 1e-6) << csv;
      const SurfaceMesh shipped_hull = read_stl(stl);
      EXPECT_EQ(shipped_hull.n_triangles(), hull.n_triangles()) << stl;
      EXPECT_NEAR(shipped_hull.signed_volume(), M_PI / 6., 1e-12) << stl;
      // The spheres are inside the shipped hull: every centre inside, radius ≤ distance.
      for (unsigned int k = 0; k < shipped.n_spheres(); ++k)
        EXPECT_LE(shipped.radii[k], distance_to_surface(shipped_hull, shipped.centres[k]) + 1e-12) << csv;
    }
}
