// Sphere filling of closed surfaces, the fidelity report, and the clump-shape file format.

#include "shape_test_helpers.h"

#include <dem/shape/sphere_fill.h>

#include <gtest/gtest.h>

#include <cstdio>

using namespace interlock::dem;
using namespace interlock::dem::testing;

namespace
{
  /** An ellipsoid with semi-axes a, b, c (m): an icosphere stretched along the axes. */
  SurfaceMesh ellipsoid(const double a, const double b, const double c, const unsigned int subdivisions = 3)
  {
    SurfaceMesh m = icosphere(1., subdivisions);
    m.transform({{{{a, 0., 0.}}, {{0., b, 0.}}, {{0., 0., c}}}}, {});
    m.set_name("ellipsoid");
    return m;
  }

  SphereFillParameters spheres(const unsigned int n)
  {
    SphereFillParameters p;
    p.max_spheres       = n;
    p.n_surface_samples = 2000;
    return p;
  }
} // namespace

// A sphere is one sphere: the fill stops after the first (the voxels left uncovered, between
// the inscribed sphere and the facets, are < 3 % of the solid) and that sphere is the
// inscribed sphere of the 5120-triangle icosphere, whose radius is 0.9988 r — within 0.3 % of
// r and with its centre within 0.3 % of r of the true centre (centre refinement to h/64).
TEST(SphereFill, SphereMeshGivesOneSphereOfTheRightRadius)
{
  const double         r = 0.01;
  const Vec3           centre{0.3, -0.2, 0.1};
  SphereFillParameters p = spheres(10);
  p.volume_tolerance     = 0.03;
  const ClumpShape s     = fill_with_spheres(icosphere(r, 4, centre), p);
  ASSERT_EQ(s.n_spheres(), 1u);
  EXPECT_LT(rel(s.radii[0], r), 3e-3);
  EXPECT_LT(norm(s.centres[0] - centre), 3e-3 * r);
  EXPECT_LT(s.fidelity.volume_error(), 0.);
  EXPECT_GT(s.fidelity.volume_error(), -0.01);
  EXPECT_LT(s.fidelity.relative_max_deviation(), 2e-3);
  std::printf("sphere: 1 sphere, r/R = %.5f, volume error %.4f, max deviation %.5f d_eq\n", s.radii[0] / r,
              s.fidelity.volume_error(), s.fidelity.relative_max_deviation());
}

// Every sphere is inscribed: its centre is inside and its radius equals the exact distance to
// the surface (tree query against brute force, to round-off).
TEST(SphereFill, SpheresAreInscribed)
{
  const SurfaceMesh m = ellipsoid(0.02, 0.012, 0.008);
  const ClumpShape  s = fill_with_spheres(m, spheres(12));
  ASSERT_EQ(s.n_spheres(), 12u);
  for (unsigned int k = 0; k < s.n_spheres(); ++k)
  {
    EXPECT_TRUE(is_inside(m, s.centres[k])) << k;
    EXPECT_NEAR(s.radii[k], distance_to_surface(m, s.centres[k]), 1e-14) << k;
  }
  EXPECT_EQ(s.equivalent_diameter, m.equivalent_diameter());
}

// The union volume of the report against closed forms: one sphere, and two overlapping spheres
// (lens volume π (4R + d)(2R − d)² / 12 counted once), within 0.1 %: the z-column quadrature
// with 384 columns across has an error of that order at the silhouettes.
TEST(SphereFill, UnionVolumeMatchesClosedForms)
{
  const SurfaceMesh m = icosphere(1., 2);
  const double      R = 0.4, d = 0.3;
  const double      one = 4. / 3. * M_PI * R * R * R;
  ShapeFidelity     f   = measure_fidelity(m, {{0.1, 0., 0.}}, {R}, 100);
  EXPECT_LT(rel(f.union_volume, one), 1e-3);
  EXPECT_LT(f.union_volume_uncertainty, 1e-3 * one);
  f = measure_fidelity(m, {{-d / 2, 0., 0.}, {d / 2, 0., 0.}}, {R, R}, 100);
  const double lens = M_PI * (4. * R + d) * (2. * R - d) * (2. * R - d) / 12.;
  EXPECT_LT(rel(f.union_volume, 2. * one - lens), 1e-3);
  std::printf("union volume: sphere %.2e, pair %.2e relative error\n", rel(measure_fidelity(m, {{0.1, 0., 0.}}, {R}, 100).union_volume, one),
              rel(f.union_volume, 2. * one - lens));
}

// Filling converges: the fills for increasing counts are prefixes of one greedy sequence, so
// the volume error can only shrink; the test checks that it shrinks usefully (the 32-sphere
// clump misses less than half of what the 4-sphere clump misses) and that the surface
// deviation falls too, for a box (the hard case: corners are never reached) and an ellipsoid.
TEST(SphereFill, VolumeErrorDecreasesWithCount)
{
  for (const SurfaceMesh &m : {box_mesh({0., 0., 0.}, {0.02, 0.01, 0.006}), ellipsoid(0.01, 0.006, 0.004)})
  {
    double                     previous = -1.;
    std::vector<ShapeFidelity> f;
    const ClumpShape           all   = fill_with_spheres(m, spheres(32));
    const ClumpShape           eight = fill_with_spheres(m, spheres(8));
    ASSERT_EQ(all.n_spheres(), 32u);
    for (unsigned int k = 0; k < 8; ++k)
      EXPECT_EQ(eight.radii[k], all.radii[k]); // deterministic, and a prefix of the longer fill
    for (const unsigned int n : {4u, 8u, 16u, 32u})
    {
      const std::vector<Vec3>   c(all.centres.begin(), all.centres.begin() + n);
      const std::vector<double> r(all.radii.begin(), all.radii.begin() + n);
      f.push_back(measure_fidelity(m, c, r, 2000));
      EXPECT_GE(f.back().volume_error(), previous);
      previous = f.back().volume_error();
      std::printf("%s: %2u spheres, volume error %+.3f, mean deviation %.4f d_eq, max %.3f d_eq\n", m.name().c_str(), n,
                  f.back().volume_error(), f.back().relative_mean_deviation(), f.back().relative_max_deviation());
    }
    EXPECT_LT(std::abs(f[3].volume_error()), 0.5 * std::abs(f[0].volume_error()));
    EXPECT_LT(f[3].mean_surface_deviation, 0.5 * f[0].mean_surface_deviation);
    EXPECT_LE(f[3].volume_error(), 0.);
  }
}

// Stopping on a volume tolerance: an ellipsoid filled until at most 10 % of its voxels are
// uncovered needs fewer than the 200 spheres allowed, and the union then holds ≥ 88 % of the
// volume (the voxel fraction and the quadrature agree to about one voxel layer).
TEST(SphereFill, StopsAtVolumeTolerance)
{
  SphereFillParameters p = spheres(200);
  p.volume_tolerance     = 0.10;
  const ClumpShape s     = fill_with_spheres(ellipsoid(0.01, 0.006, 0.004), p);
  EXPECT_LT(s.n_spheres(), 200u);
  EXPECT_GT(s.fidelity.volume_error(), -0.12);
  EXPECT_TRUE(contains(s.provenance.back(), "stopped by volume_tolerance")) << s.provenance.back();
  std::printf("ellipsoid to 10 %% voxel tolerance: %u spheres, volume error %+.3f\n", s.n_spheres(),
              s.fidelity.volume_error());
}

// Volume matching: the inflated union has the mesh volume to the quadrature's 0.1 %, every
// radius grows by the same factor, and the clump now protrudes (surface points inside it).
TEST(SphereFill, MatchVolumeInflatesToTheMeshVolume)
{
  const SurfaceMesh    m = ellipsoid(0.01, 0.006, 0.004);
  SphereFillParameters p = spheres(8);
  const ClumpShape     a = fill_with_spheres(m, p);
  p.match_volume         = true;
  const ClumpShape b     = fill_with_spheres(m, p);
  ASSERT_EQ(a.n_spheres(), b.n_spheres());
  EXPECT_LT(std::abs(b.fidelity.volume_error()), 1e-3);
  const double f = b.radii[0] / a.radii[0];
  EXPECT_GT(f, 1.);
  for (unsigned int k = 0; k < a.n_spheres(); ++k)
    EXPECT_LT(rel(b.radii[k], f * a.radii[k]), 1e-12);
  EXPECT_GT(distance_to_surface(m, b.centres[0]), 0.);
  EXPECT_LT(distance_to_surface(m, b.centres[0]), b.radii[0]); // the largest sphere now sticks out
  std::printf("ellipsoid, 8 spheres: inscribed volume error %+.3f, matched: radii x %.4f, error %+.4f, mean "
              "deviation %.4f -> %.4f d_eq\n",
              a.fidelity.volume_error(), f, b.fidelity.volume_error(), a.fidelity.relative_mean_deviation(),
              b.fidelity.relative_mean_deviation());
}

TEST(SphereFill, BadParametersAndOpenMesh)
{
  const SurfaceMesh    m = icosphere(1., 1);
  SphereFillParameters p;
  p.max_spheres = 0;
  EXPECT_TRUE(contains(error_of([&] { fill_with_spheres(m, p); }), "max_spheres 0 is outside 1..1000"));
  p             = {};
  p.resolution  = 5;
  EXPECT_TRUE(contains(error_of([&] { fill_with_spheres(m, p); }), "resolution 5 is outside 10..200"));
  auto t = m.triangles();
  t.pop_back();
  EXPECT_TRUE(contains(error_of([&] { fill_with_spheres(SurfaceMesh(m.vertices(), t, "holey"), {}); }),
                       "Surface mesh 'holey' is open: 3 boundary edges"));
}

// --- The clump-shape file format ----------------------------------------------------------

// Written with 17 digits, read back bit-identical; scaling to a sieve size scales lengths
// linearly and volumes with the cube, relative figures unchanged.
TEST(ClumpShapeFile, RoundTripAndScaling)
{
  ClumpShape s = fill_with_spheres(ellipsoid(0.01, 0.006, 0.004), spheres(6));
  s.name       = "test_ellipsoid";
  s.provenance.push_back("unit test");
  const std::string path = temp_path("shape.csv");
  write_clump_shape(s, path);
  const ClumpShape r = read_clump_shape(path);
  EXPECT_EQ(r.name, "test_ellipsoid");
  ASSERT_EQ(r.n_spheres(), 6u);
  for (unsigned int k = 0; k < 6; ++k)
  {
    EXPECT_EQ(r.radii[k], s.radii[k]);
    EXPECT_EQ(norm(r.centres[k] - s.centres[k]), 0.);
  }
  EXPECT_EQ(r.equivalent_diameter, s.equivalent_diameter);
  EXPECT_LT(rel(r.fidelity.union_volume, s.fidelity.union_volume), 1e-9);
  EXPECT_EQ(r.provenance.back(), "unit test");

  const ClumpShape big = scaled_to_size(r, 0.019);
  EXPECT_NEAR(big.equivalent_diameter, 0.019, 1e-17);
  EXPECT_LT(rel(big.radii[0], r.radii[0] * 0.019 / r.equivalent_diameter), 1e-15);
  EXPECT_LT(rel(big.fidelity.volume_error(), r.fidelity.volume_error()), 1e-12);
  EXPECT_LT(rel(big.fidelity.relative_mean_deviation(), r.fidelity.relative_mean_deviation()), 1e-12);
}

TEST(ClumpShapeFile, ErrorsNameFileAndLine)
{
  const std::string path = temp_path("bad.csv");
  EXPECT_TRUE(contains(error_of([&] { read_clump_shape(path + ".none"); }), "Cannot open the clump shape file"));

  write_file(path, "# equivalent_diameter_m = 1\nx,y,z,r\n0,0,0,0.1\n");
  EXPECT_TRUE(contains(error_of([&] { read_clump_shape(path); }),
                       "Clump shape file '" + path + "', line 2: expected the header 'x_m,y_m,z_m,radius_m'"));

  write_file(path, "# equivalent_diameter_m = 1\nx_m,y_m,z_m,radius_m\n0,0,0,0.1\n0,abc,0,0.1\n");
  EXPECT_TRUE(contains(error_of([&] { read_clump_shape(path); }), "line 4: 'abc' is not a finite number"));

  write_file(path, "# equivalent_diameter_m = 1\nx_m,y_m,z_m,radius_m\n0,0,0,-0.1\n");
  EXPECT_TRUE(contains(error_of([&] { read_clump_shape(path); }), "line 3: radius -0.1 is not > 0"));

  write_file(path, "x_m,y_m,z_m,radius_m\n0,0,0,0.1\n");
  EXPECT_TRUE(contains(error_of([&] { read_clump_shape(path); }), "lacks the line '# equivalent_diameter_m = <value>'"));

  write_file(path, "# equivalent_diameter_m = 1\n# n_spheres = 3\nx_m,y_m,z_m,radius_m\n0,0,0,0.1\n0,0,0.1,0.1\n");
  EXPECT_TRUE(contains(error_of([&] { read_clump_shape(path); }), "line 2: n_spheres = 3 but the file holds 2 sphere rows"));

  write_file(path, "# equivalent_diameter_m = 1\nx_m,y_m,z_m,radius_m\n");
  EXPECT_TRUE(contains(error_of([&] { read_clump_shape(path); }), "holds no spheres"));
}
