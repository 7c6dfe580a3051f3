// Surface meshes: closed-form mass properties, STL/OBJ reading and writing, and every
// validation error a user's file can trigger.

#include "shape_test_helpers.h"

#include <dem/shape/surface_mesh.h>

#include <gtest/gtest.h>

#include <cstdio>

using namespace interlock::dem;
using namespace interlock::dem::testing;

namespace
{
  using Matrix = std::array<std::array<double, 3>, 3>;

  /** Rotation about a unit axis by an angle (Rodrigues). */
  Matrix rotation(Vec3 axis, const double angle)
  {
    axis *= 1. / norm(axis);
    const double c = std::cos(angle), s = std::sin(angle);
    Matrix       r{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        r[i][j] = (1. - c) * axis[i] * axis[j] + (i == j ? c : 0.);
    r[0][1] -= s * axis.z;
    r[0][2] += s * axis.y;
    r[1][0] += s * axis.z;
    r[1][2] -= s * axis.x;
    r[2][0] -= s * axis.y;
    r[2][1] += s * axis.x;
    return r;
  }

  double max_abs(const Matrix &m)
  {
    double v = 0.;
    for (const auto &row : m)
      for (const double x : row)
        v = std::max(v, std::abs(x));
    return v;
  }

  /** A tetrahedron with outward triangles. */
  SurfaceMesh tetrahedron(const std::array<Vec3, 4> &v)
  {
    SurfaceMesh m({v[0], v[1], v[2], v[3]}, {{{0, 2, 1}}, {{0, 1, 3}}, {{1, 2, 3}}, {{0, 3, 2}}}, "tetrahedron");
    if (m.signed_volume() < 0.)
      m.flip_orientation();
    return m;
  }

  std::string cube_obj()
  {
    // Unit cube with quads, mixing the i, i/t, i//n, i/t/n forms and negative indices.
    return "# cube\n"
           "o cube\n"
           "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
           "v 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
           "vt 0 0\nvn 0 0 1\n"
           "s off\n"
           "f 1 4 3 2\n"
           "f 5/1 6/1 7/1 8/1\n"
           "f 1//1 2//1 6//1 5//1\n"
           "f 2/1/1 3/1/1 7/1/1 6/1/1\n"
           "f -6 -5 -1 -2\n" // 3 4 8 7
           "f 4 1 5 8\n";
  }

  std::string cube_stl_ascii()
  {
    const SurfaceMesh cube = box_mesh({0., 0., 0.}, {1., 1., 1.});
    std::string       s    = "solid cube\n";
    for (unsigned int t = 0; t < cube.n_triangles(); ++t)
    {
      s += "facet normal 0 0 0\nouter loop\n";
      for (int k = 0; k < 3; ++k)
      {
        const Vec3 &p = cube.corner(t, k);
        char        line[128];
        std::snprintf(line, sizeof line, "vertex %g %g %g\n", p.x, p.y, p.z);
        s += line;
      }
      s += "endloop\nendfacet\n";
    }
    return s + "endsolid cube\n";
  }
} // namespace

// A unit cube: V = 1, centroid (½, ½, ½), I = diag(1/6) per unit density — exact in binary
// floating point up to a few ulps (the sums have 12 terms).
TEST(SurfaceMesh, UnitCubeMassPropertiesAreExact)
{
  const SolidProperties s = box_mesh({0., 0., 0.}, {1., 1., 1.}).solid_properties();
  EXPECT_NEAR(s.volume, 1., 1e-15);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(s.centroid[k], 0.5, 1e-15);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(s.inertia[i][j], i == j ? 1. / 6. : 0., 1e-15);
}

// A 20 × 30 × 50 mm box, rotated and moved 1 m away: I = R diag(m (b² + c²)/12, …) Rᵀ about
// the centroid, to 1e-12 of the largest component (round-off of coordinates 50× the size).
TEST(SurfaceMesh, RotatedBoxInertiaMatchesClosedForm)
{
  const double a = 0.02, b = 0.03, c = 0.05;
  SurfaceMesh  box = box_mesh({-a / 2, -b / 2, -c / 2}, {a / 2, b / 2, c / 2});
  const Matrix r   = rotation({1., 2., 3.}, 0.7);
  const Vec3   centre{1., -0.5, 0.2};
  box.transform(r, centre);
  const SolidProperties s = box.solid_properties();
  const double          V = a * b * c;
  EXPECT_LT(rel(s.volume, V), 1e-12);
  EXPECT_LT(norm(s.centroid - centre), 1e-12 * a);
  const double d[3] = {V * (b * b + c * c) / 12., V * (a * a + c * c) / 12., V * (a * a + b * b) / 12.};
  Matrix       expected{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        expected[i][j] += r[i][k] * d[k] * r[j][k];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(s.inertia[i][j], expected[i][j], 1e-12 * max_abs(expected)) << i << j;
}

// A general tetrahedron: ∫ x xᵀ dV = V/20 (Σ v vᵀ + s sᵀ), s = Σ v (Tonon 2004, J. Math. Stat.
// 1(1):8–11), moved to the centroid s/4 — an independent closed form, to 1e-12.
TEST(SurfaceMesh, TetrahedronInertiaMatchesClosedForm)
{
  const std::array<Vec3, 4> v = {{{0.1, 0.2, -0.1}, {1.3, 0.1, 0.2}, {0.4, 1.1, 0.3}, {0.2, 0.5, 0.9}}};
  const SolidProperties     s = tetrahedron(v).solid_properties();
  const double V = std::abs(dot(v[1] - v[0], cross(v[2] - v[0], v[3] - v[0]))) / 6.;
  Vec3         sum;
  for (const Vec3 &p : v)
    sum += p;
  const Vec3 g = 0.25 * sum;
  Matrix     second{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
    {
      for (const Vec3 &p : v)
        second[i][j] += p[i] * p[j];
      second[i][j] = V / 20. * (second[i][j] + sum[i] * sum[j]) - V * g[i] * g[j]; // about the centroid
    }
  const double trace = second[0][0] + second[1][1] + second[2][2];
  EXPECT_LT(rel(s.volume, V), 1e-12);
  EXPECT_LT(norm(s.centroid - g), 1e-12);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(s.inertia[i][j], (i == j ? trace : 0.) - second[i][j], 1e-12 * trace) << i << j;
}

// An icosphere encloses its inscribed sphere (radius = the smallest face-plane distance) and is
// enclosed by its vertex sphere, so its volume lies strictly between the two. Its volume by
// Eberly's integrals equals the sum of centre-to-face pyramids A h / 3 to round-off.
TEST(SurfaceMesh, IcosphereVolumeWithinPolyhedralBounds)
{
  const double      r = 0.01;
  const SurfaceMesh s = icosphere(r, 3, {0.2, 0.1, -0.3});
  s.validate();
  EXPECT_EQ(s.n_triangles(), 1280u);
  double r_in = r, pyramids = 0.;
  for (unsigned int t = 0; t < s.n_triangles(); ++t)
  {
    const Vec3   n = s.area_normal(t);
    const double h = dot(s.corner(t, 0) - Vec3{0.2, 0.1, -0.3}, n) / norm(n);
    r_in           = std::min(r_in, h);
    pyramids += 0.5 * norm(n) * h / 3.;
  }
  const double V = s.solid_properties().volume;
  EXPECT_LT(4. / 3. * M_PI * r_in * r_in * r_in, V);
  EXPECT_LT(V, 4. / 3. * M_PI * r * r * r);
  EXPECT_LT(rel(V, pyramids), 1e-13);
  EXPECT_LT(rel(s.signed_volume(), V), 1e-13);
  std::printf("icosphere 1280 triangles: V / (4/3 pi r^3) = %.5f\n", V / (4. / 3. * M_PI * r * r * r));
}

// ASCII STL written with 17 digits reads back bit-identical (same vertices, same triangles).
TEST(SurfaceMesh, StlAsciiRoundTripIsExact)
{
  const std::string p1 = temp_path("a.stl"), p2 = temp_path("b.stl");
  write_stl_ascii(icosphere(0.013, 2, {0.1, 0.2, 0.3}), p1);
  const SurfaceMesh m1 = read_stl(p1);
  write_stl_ascii(m1, p2);
  const SurfaceMesh m2 = read_stl(p2);
  ASSERT_EQ(m1.n_vertices(), 162u); // 10 · 4² + 2: welding found every shared corner
  ASSERT_EQ(m1.n_triangles(), m2.n_triangles());
  EXPECT_EQ(m1.triangles(), m2.triangles());
  for (unsigned int v = 0; v < m1.n_vertices(); ++v)
  {
    EXPECT_EQ(m1.vertices()[v].x, m2.vertices()[v].x);
    EXPECT_EQ(m1.vertices()[v].y, m2.vertices()[v].y);
    EXPECT_EQ(m1.vertices()[v].z, m2.vertices()[v].z);
  }
  EXPECT_LT(rel(m1.signed_volume(), icosphere(0.013, 2, {0.1, 0.2, 0.3}).signed_volume()), 1e-14);
}

// Binary STL stores floats: after one write the coordinates are floats and further round trips
// are exact; the volume moves by no more than float rounding (≈ 1e-7 relative). A binary file
// whose 80-byte header begins with "solid" is still read as binary (by its size).
TEST(SurfaceMesh, StlBinaryRoundTripIsExact)
{
  const SurfaceMesh original = icosphere(0.013, 2, {0.1, 0.2, 0.3});
  const std::string p1 = temp_path("a.stl"), p2 = temp_path("b.stl"), p3 = temp_path("c.stl");
  write_stl_binary(original, p1);
  const SurfaceMesh m1 = read_stl(p1);
  write_stl_binary(m1, p2);
  const SurfaceMesh m2 = read_stl(p2);
  write_stl_binary(m2, p3);
  EXPECT_TRUE(read_file(p2) == read_file(p3)); // float coordinates and normals: same bytes
  EXPECT_EQ(m1.triangles(), m2.triangles());
  for (unsigned int v = 0; v < m1.n_vertices(); ++v)
    EXPECT_EQ(norm(m1.vertices()[v] - m2.vertices()[v]), 0.);
  EXPECT_EQ(m1.n_vertices(), 162u);
  EXPECT_LT(rel(m1.signed_volume(), original.signed_volume()), 1e-6);

  std::string bytes = read_file(p1);
  bytes.replace(0, 10, "solid fake");
  const std::string p4 = temp_path("d.stl");
  write_file(p4, bytes);
  const SurfaceMesh m3 = read_stl(p4);
  EXPECT_EQ(m3.triangles(), m1.triangles());
}

TEST(SurfaceMesh, StlAsciiCubeReadsWithUnitVolume)
{
  const std::string path = temp_path("cube.stl");
  write_file(path, cube_stl_ascii());
  const SurfaceMesh m = read_surface_mesh(path);
  EXPECT_EQ(m.n_vertices(), 8u);
  EXPECT_EQ(m.n_triangles(), 12u);
  EXPECT_NEAR(m.solid_properties().volume, 1., 1e-15);
}

// OBJ quads fan-triangulated, negative indices and v/vt/vn forms: a closed unit cube.
TEST(SurfaceMesh, ObjCubeWithQuads)
{
  const std::string path = temp_path("cube.obj");
  write_file(path, cube_obj());
  const SurfaceMesh m = read_surface_mesh(path);
  EXPECT_EQ(m.n_vertices(), 8u);
  EXPECT_EQ(m.n_triangles(), 12u);
  const SolidProperties s = m.solid_properties();
  EXPECT_NEAR(s.volume, 1., 1e-15);
  EXPECT_NEAR(s.inertia[2][2], 1. / 6., 1e-15);
  // OBJ round trip.
  const std::string again = temp_path("again.obj");
  write_obj(m, again);
  EXPECT_EQ(read_obj(again).triangles(), m.triangles());
}

// Corners that differ by 1e-9 of the size (as ASCII exporters with few digits produce) are
// merged at the default tolerance 1e-6 of the diagonal, and kept apart at tolerance 0.
TEST(SurfaceMesh, WeldsNearDuplicateVertices)
{
  const SurfaceMesh                cube = box_mesh({0., 0., 0.}, {1., 1., 1.});
  std::vector<std::array<Vec3, 3>> soup;
  for (unsigned int t = 0; t < cube.n_triangles(); ++t)
  {
    std::array<Vec3, 3> c = {{cube.corner(t, 0), cube.corner(t, 1), cube.corner(t, 2)}};
    for (Vec3 &p : c)
      p.x += 1e-9 * (t % 3);
    soup.push_back(c);
  }
  EXPECT_EQ(SurfaceMesh::from_triangle_soup(soup, 1e-6).n_vertices(), 8u);
  EXPECT_GT(SurfaceMesh::from_triangle_soup(soup, 0.).n_vertices(), 8u);
}

TEST(SurfaceMesh, PrincipalExtentsAndSphericity)
{
  SurfaceMesh box = box_mesh({-1.5, -0.5, -1.}, {1.5, 0.5, 1.}); // x 3, y 1, z 2
  box.transform(rotation({0.3, -1., 0.5}, 1.1), {5., 6., 7.});
  const PrincipalExtents e = principal_extents(box);
  EXPECT_NEAR(e.longest, 3., 1e-12);
  EXPECT_NEAR(e.intermediate, 2., 1e-12);
  EXPECT_NEAR(e.shortest, 1., 1e-12);
  EXPECT_NEAR(e.elongation(), 2. / 3., 1e-12);
  EXPECT_NEAR(e.flatness(), 0.5, 1e-12);
  // Principal frame: L along x, I along y, S along z, centroid at the origin, d_eq = 2.
  const SurfaceMesh p  = to_principal_frame(box, 2.);
  const auto        bb = p.bounding_box();
  const double      s  = 2. / std::cbrt(6. * 6. / M_PI); // scale to d_eq 2 from volume 6
  EXPECT_NEAR(bb[1].x - bb[0].x, 3. * s, 1e-12);
  EXPECT_NEAR(bb[1].y - bb[0].y, 2. * s, 1e-12);
  EXPECT_NEAR(bb[1].z - bb[0].z, 1. * s, 1e-12);
  EXPECT_NEAR(p.equivalent_diameter(), 2., 1e-12);
  EXPECT_LT(norm(p.solid_properties().centroid), 1e-12);
  // Wadell sphericity of a cube: π^(1/3) 6^(2/3) / 6 = 0.806.
  EXPECT_NEAR(sphericity(box_mesh({0., 0., 0.}, {1., 1., 1.})), std::cbrt(M_PI) * std::pow(6., 2. / 3.) / 6., 1e-14);
}

// --- Every error a file can cause, each naming the file ---------------------------------

TEST(SurfaceMeshErrors, MissingEmptyAndUnknownFiles)
{
  const std::string missing = temp_path("missing.stl");
  EXPECT_TRUE(contains(error_of([&] { read_stl(missing); }), "Cannot open the surface mesh file '" + missing));
  const std::string empty = temp_path("empty.stl");
  write_file(empty, "");
  EXPECT_TRUE(contains(error_of([&] { read_stl(empty); }), "'" + empty + "' is empty"));
  const std::string ply = temp_path("x.ply");
  write_file(ply, "ply\n");
  EXPECT_TRUE(contains(error_of([&] { read_surface_mesh(ply); }), "unknown extension"));
}

TEST(SurfaceMeshErrors, TruncatedBinaryStl)
{
  const std::string good = temp_path("good.stl"), cut = temp_path("cut.stl");
  write_stl_binary(icosphere(1., 1), good);
  const std::string bytes = read_file(good);
  write_file(cut, bytes.substr(0, bytes.size() - 30));
  const std::string msg = error_of([&] { read_stl(cut); });
  EXPECT_TRUE(contains(msg, "Binary STL '" + cut + "' announces 80 triangles")) << msg;
  EXPECT_TRUE(contains(msg, "truncated")) << msg;
  write_file(cut, bytes.substr(0, 40));
  EXPECT_TRUE(contains(error_of([&] { read_stl(cut); }), "too short for a binary STL"));
}

TEST(SurfaceMeshErrors, BadNumbersNameFileAndLine)
{
  const std::string path = temp_path("bad.stl");
  std::string       text = cube_stl_ascii();
  text.replace(text.find("vertex 1 0 0"), 12, "vertex 1 zero 0");
  write_file(path, text);
  std::string msg = error_of([&] { read_stl(path); });
  EXPECT_TRUE(contains(msg, "ASCII STL '" + path + "', line ")) << msg;
  EXPECT_TRUE(contains(msg, "'zero' is not a finite number")) << msg;

  text = cube_stl_ascii();
  text.replace(text.find("vertex 1 0 0"), 12, "vertex 1 nan 0");
  write_file(path, text);
  EXPECT_TRUE(contains(error_of([&] { read_stl(path); }), "'nan' is not a finite number"));

  const std::string obj = temp_path("bad.obj");
  std::string       o   = cube_obj();
  o.replace(o.find("v 1 1 1"), 7, "v 1 1 x");
  write_file(obj, o);
  msg = error_of([&] { read_obj(obj); });
  EXPECT_TRUE(contains(msg, "OBJ file '" + obj + "', line 9: 'x' is not a finite number")) << msg;

  o = cube_obj();
  o.replace(o.find("f 4 1 5 8"), 9, "f 4 1 5 9");
  write_file(obj, o);
  msg = error_of([&] { read_obj(obj); });
  EXPECT_TRUE(contains(msg, "vertex reference 9 is out of range")) << msg;
}

TEST(SurfaceMeshErrors, OpenMeshSaysHowManyBoundaryEdges)
{
  const std::string path = temp_path("open.stl");
  std::string       text = cube_stl_ascii();
  // Drop the first facet (7 lines after "solid cube").
  const std::size_t a = text.find("facet"), b = text.find("facet", text.find("endfacet") + 8);
  text.erase(a, b - a);
  write_file(path, text);
  const std::string msg = error_of([&] { read_stl(path); });
  EXPECT_TRUE(contains(msg, "Surface mesh '" + path + "' is open: 3 boundary edges")) << msg;
  EXPECT_TRUE(contains(msg, "line")) << msg;
}

TEST(SurfaceMeshErrors, NonManifoldEdge)
{
  // A cube with a fin: an extra triangle on the edge (0,0,0)–(1,0,0).
  const SurfaceMesh     cube = box_mesh({0., 0., 0.}, {1., 1., 1.});
  std::vector<Vec3>     v    = cube.vertices();
  auto                  t    = cube.triangles();
  v.push_back({0.5, -1., 0.});
  t.push_back({{0, 1, 8}});
  const std::string path = temp_path("fin.stl");
  write_stl_ascii(SurfaceMesh(v, t), path);
  const std::string msg = error_of([&] { read_stl(path); });
  EXPECT_TRUE(contains(msg, "Surface mesh '" + path + "': 1 non-manifold edges")) << msg;
}

TEST(SurfaceMeshErrors, InconsistentOrientation)
{
  const SurfaceMesh cube = box_mesh({0., 0., 0.}, {1., 1., 1.});
  auto              t    = cube.triangles();
  std::swap(t[3][1], t[3][2]);
  const std::string path = temp_path("twisted.obj");
  write_obj(SurfaceMesh(cube.vertices(), t), path);
  const std::string msg = error_of([&] { read_obj(path); });
  EXPECT_TRUE(contains(msg, "'" + path + "' has inconsistent orientation: 3 edges")) << msg;
  EXPECT_TRUE(contains(msg, "triangle 3 (line ")) << msg;
}

TEST(SurfaceMeshErrors, InvertedMeshErrorOrFlip)
{
  SurfaceMesh cube = box_mesh({0., 0., 0.}, {1., 1., 1.});
  cube.flip_orientation();
  const std::string path = temp_path("inverted.stl");
  write_stl_binary(cube, path);
  const std::string msg = error_of([&] { read_stl(path); });
  EXPECT_TRUE(contains(msg, "Surface mesh '" + path + "': normals point inward")) << msg;
  EXPECT_TRUE(contains(msg, "flip the triangle order")) << msg;
  MeshReadOptions flip;
  flip.flip_inverted = true;
  EXPECT_NEAR(read_stl(path, flip).signed_volume(), 1., 1e-15);
}

TEST(SurfaceMeshErrors, DegenerateTriangleAndSeparateShells)
{
  // A degenerate triangle: one with a repeated vertex (zero area).
  const SurfaceMesh cube = box_mesh({0., 0., 0.}, {1., 1., 1.});
  std::vector<Vec3> v    = cube.vertices();
  auto              t    = cube.triangles();
  t.push_back({{0, 1, 1}});
  EXPECT_TRUE(contains(error_of([&] { SurfaceMesh(v, t, "sliver").validate(); }),
                       "Surface mesh 'sliver': 1 degenerate (zero-area) triangles, the first is triangle 12"));

  // Two disjoint cubes in one file.
  std::vector<Vec3> v2 = cube.vertices();
  auto              t2 = cube.triangles();
  for (const Vec3 &p : cube.vertices())
    v2.push_back(p + Vec3{3., 0., 0.});
  for (const auto &tr : cube.triangles())
    t2.push_back({{tr[0] + 8, tr[1] + 8, tr[2] + 8}});
  const std::string path = temp_path("two.stl");
  write_stl_ascii(SurfaceMesh(v2, t2), path);
  EXPECT_TRUE(contains(error_of([&] { read_stl(path); }), "holds 2 separate closed surfaces"));
}

TEST(SurfaceMeshErrors, MalformedAsciiStl)
{
  const std::string path = temp_path("short.stl");
  std::string       text = cube_stl_ascii();
  write_file(path, text.substr(0, text.find("endloop", 200)));
  EXPECT_TRUE(contains(error_of([&] { read_stl(path); }), "ends inside a facet"));
  write_file(path, "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\nendsolid\n");
  EXPECT_TRUE(contains(error_of([&] { read_stl(path); }), "line 7: the facet has 2 vertices"));
}
