// The coupling-ready interface of ElasticSolid: nodal forces at vertices shared by several
// cells and ranks are applied once; the DEM-zone cavity and its vertices; 1- and 2-rank runs
// agree; points outside the mesh and unknown vertex ids are errors. Registered on 1 and 2
// MPI ranks.

#include "fem_test_helpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>

using namespace interlock::fem;
using namespace interlock::fem::test;

namespace
{
  ElasticSolidParameters
  unit_block(const double cell)
  {
    ElasticSolidParameters p;
    p.domain.x_range   = {{0., 1.}};
    p.domain.y_range   = {{0., 1.}};
    p.domain.cell_size = cell;
    p.domain.layers    = {layer("block", 1., material(50.e6, 0.3, 2000.))};
    p.gravity          = 0.;
    return p;
  }

  // Unit downward forces at top vertices (all, or those off the block's edges), given on
  // rank 0 as the coupling does; returns the number of loads (on every rank).
  unsigned long
  apply_unit_loads(ElasticSolid &solid, const bool interior_only)
  {
    std::vector<std::uint64_t> ids;
    std::vector<Point3>        forces;
    for (const InterfaceVertex &v : solid.boundary_vertices(boundary_id::top))
      if (!interior_only || (v.position[0] > 1e-9 && v.position[0] < 1. - 1e-9 &&
                             v.position[1] > 1e-9 && v.position[1] < 1. - 1e-9))
        {
          ids.push_back(v.id);
          forces.push_back({{0., 0., -1.}});
        }
    unsigned long n = ids.size();
    MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG, 0, MPI_COMM_WORLD);
    solid.set_vertex_forces(ids, forces);
    return n;
  }
} // namespace

TEST(Interface, NodalLoadsAtSharedVerticesSumToTheAppliedTotal)
{
  // 8 × 8 top faces: the 7 × 7 interior vertices each belong to 4 cells (and, on 2 ranks,
  // some to both ranks). Assembling a point load once per cell would give 196 N.
  ElasticSolid solid(unit_block(0.125), MPI_COMM_WORLD);
  solid.setup();
  const unsigned long n     = apply_unit_loads(solid, true);
  const Point3        total = solid.total_vertex_force();
  EXPECT_EQ(n, 49u);
  // Exact: each force is added once, and sums of ±1 are exact in binary.
  EXPECT_EQ(total[2], -49.);
  EXPECT_EQ(total[0], 0.);
  EXPECT_EQ(total[1], 0.);
  report("fem.interface: %lu unit loads at interior top vertices on %d rank(s): assembled total "
         "%.12g N (exact 49) -> %s\n",
         n,
         n_ranks(),
         -total[2],
         verdict(total[2] == -49.));

  // They load the solid: a static solve with them alone gives a settlement.
  solid.solve_static(0.);
  EXPECT_GT(-solid.point_values({{{0.5, 0.5, 0.}}})[0].displacement[2], 0.);
}

TEST(Interface, NodalLoadsAtHangingVerticesGoToTheirMasters)
{
  // One refinement level in a corner: the top has hanging vertices on the edges of the
  // refined region. A unit load on every top vertex (hanging ones included) must still sum
  // to the number of vertices: a hanging vertex's load is split 1/2 or 1/4 onto the vertices
  // it hangs from, which preserves the sum exactly.
  ElasticSolidParameters p   = unit_block(0.25);
  p.domain.refinement_region = Box3{{{0., 0., -0.25}}, {{0.5, 0.5, 0.}}};
  p.domain.refinement_levels = 1;
  ElasticSolid solid(p, MPI_COMM_WORLD);
  solid.setup();
  const unsigned long n     = apply_unit_loads(solid, false);
  const Point3        total = solid.total_vertex_force();
  // 5 × 5 coarse vertices plus 16 new ones in the refined 0.5 m × 0.5 m corner (5 × 5
  // there, 3 × 3 of them coarse); 4 of the new ones hang on the corner's inner edges.
  EXPECT_EQ(n, 41u);
  EXPECT_EQ(total[2], -static_cast<double>(n));
  report("fem.interface: %lu unit loads on all top vertices incl. hanging ones, %d rank(s): total %.12g N -> %s\n",
         n,
         n_ranks(),
         -total[2],
         verdict(total[2] == -static_cast<double>(n)));
}

namespace
{
  bool
  on_box_surface(const Point3 &x, const Box3 &b)
  {
    bool inside = true, on_face = false;
    for (unsigned int d = 0; d < 3; ++d)
      {
        inside  = inside && x[d] >= b.lower[d] - 1e-12 && x[d] <= b.upper[d] + 1e-12;
        on_face = on_face || std::abs(x[d] - b.lower[d]) < 1e-12 || std::abs(x[d] - b.upper[d]) < 1e-12;
      }
    return inside && on_face;
  }
} // namespace

TEST(Interface, DemZoneIsACavityWithItsOwnBoundaryId)
{
  for (const bool open_pit : {true, false})
    {
      ElasticSolidParameters p;
      p.domain.x_range   = {{0., 2.}};
      p.domain.y_range   = {{0., 2.}};
      p.domain.cell_size = 0.25;
      p.domain.layers    = {layer("capping", 0.5, material(80.e6, 0.35, 2000.)),
                         layer("subgrade", 1.5, material(30.e6, 0.4, 1900.))};
      const Box3 zone    = open_pit ? Box3{{{0.5, 0.5, -1.}}, {{1.5, 1.5, 0.}}} :
                                      Box3{{{0.5, 0.5, -1.5}}, {{1.5, 1.5, -0.5}}};
      p.domain.dem_zone  = zone;
      ElasticSolid solid(p, MPI_COMM_WORLD);
      solid.setup();

      const auto [n_faces, area] = solid.boundary_face_count_and_area(boundary_id::dem_zone);
      // Open pit: four 1 m² sides and the floor; closed: six 1 m² faces. 16 faces per m².
      const double expected_area = open_pit ? 5. : 6.;
      EXPECT_NEAR(area, expected_area, 1e-12);
      EXPECT_EQ(n_faces, static_cast<std::uint64_t>(16 * expected_area));
      EXPECT_NEAR(solid.boundary_face_count_and_area(boundary_id::top).second, open_pit ? 3. : 4., 1e-12);

      const std::vector<InterfaceVertex> vertices = solid.boundary_vertices(boundary_id::dem_zone);
      if (rank() == 0)
        {
          // Open: floor 5 × 5 plus 4 rings of 16 above it; closed: 6 × 5 × 5 − 12 × 5 + 8.
          EXPECT_EQ(vertices.size(), open_pit ? 89u : 98u);
          for (const InterfaceVertex &v : vertices)
            EXPECT_TRUE(on_box_surface(v.position, zone))
              << v.position[0] << ", " << v.position[1] << ", " << v.position[2];
          for (std::size_t i = 1; i < vertices.size(); ++i)
            EXPECT_LT(vertices[i - 1].id, vertices[i].id) << "sorted, each once";
        }
      else
        EXPECT_TRUE(vertices.empty());
      report("fem.interface: DEM zone (%s): %llu cavity faces, area %.6f m^2 (exact %.0f), %zu vertices -> %s\n",
             open_pit ? "open pit" : "closed",
             static_cast<unsigned long long>(n_faces),
             area,
             expected_area,
             vertices.size(),
             verdict(std::abs(area - expected_area) < 1e-12));
    }
}

namespace
{
  struct Snapshot
  {
    std::vector<InterfaceVertex> vertices; // cavity vertices, sorted by position (rank 0)
    std::vector<PointValues>     points;
  };

  // A layered block with an open DEM pit, local refinement, Q2, absorbing far faces, a
  // haversine footprint load and position-dependent forces on the pit's vertices: a static
  // solve, then 5 Newmark steps.
  Snapshot
  run_on(const MPI_Comm communicator)
  {
    ElasticSolidParameters p;
    p.degree           = 2;
    p.domain.x_range   = {{0., 2.}};
    p.domain.y_range   = {{0., 1.5}};
    p.domain.cell_size = 0.25;
    p.domain.layers    = {layer("capping", 0.5, material(80.e6, 0.35, 2000.)),
                       layer("subgrade", 1.0, material(30.e6, 0.4, 1900.))};
    p.domain.layers[1].material.rayleigh_beta = 1e-4;
    p.domain.dem_zone          = Box3{{{0.5, 0.25, -0.5}}, {{1., 0.75, 0.}}};
    p.domain.refinement_region = Box3{{{0.25, 0., -0.75}}, {{1.25, 1., 0.}}};
    p.domain.refinement_levels = 1;
    p.face_conditions[boundary_id::x_max]  = FaceCondition::absorbing;
    p.face_conditions[boundary_id::bottom] = FaceCondition::absorbing;
    p.gravity = 9.81;
    SurfaceLoad load;
    load.rectangle         = {{1.25, 1.75, 0.5, 1.}};
    load.pressure          = 150.e3;
    load.history.kind      = LoadHistory::Kind::haversine;
    load.history.frequency = 10.;
    p.surface_loads.push_back(load);
    p.time_step        = 2e-3;
    // Tight: two partitions give different AMG hierarchies and CG iterates, which agree to
    // about (condition number) × tolerance.
    p.solver_tolerance = 1e-14;

    ElasticSolid solid(p, communicator);
    solid.setup();
    solid.solve_geostatic();

    int r = 0;
    MPI_Comm_rank(communicator, &r);
    std::vector<std::uint64_t> ids;
    std::vector<Point3>        forces;
    if (r == 0)
      for (const InterfaceVertex &v : solid.boundary_vertices(boundary_id::dem_zone))
        {
          ids.push_back(v.id);
          forces.push_back({{10. * v.position[1], 0., -100. * (1. + v.position[0])}});
        }
    else
      solid.boundary_vertices(boundary_id::dem_zone);
    solid.set_vertex_forces(ids, forces);
    solid.solve_static(0.025);
    solid.reset_state(0.);
    for (unsigned int n = 0; n < 5; ++n)
      solid.advance();

    Snapshot s;
    s.vertices = solid.boundary_vertices(boundary_id::dem_zone);
    std::sort(s.vertices.begin(), s.vertices.end(), [](const InterfaceVertex &a, const InterfaceVertex &b) {
      return a.position < b.position;
    });
    s.points = solid.point_values(
      {{{0.1, 0.1, 0.}}, {{1.5, 0.75, 0.}}, {{1.5, 0.75, -0.3}}, {{0.75, 0.5, -0.75}}, {{1.9, 1.4, -1.4}}});
    return s;
  }
} // namespace

TEST(Interface, OneAndTwoRanksAgree)
{
  // Every rank runs the problem alone (its own communicator), then all together.
  MPI_Comm self;
  MPI_Comm_split(MPI_COMM_WORLD, rank(), 0, &self);
  const Snapshot serial = run_on(self);
  MPI_Comm_free(&self);
  const Snapshot parallel = run_on(MPI_COMM_WORLD);

  double u_scale = 0., v_scale = 0., s_scale = 0., du = 0., dv = 0., ds = 0.;
  for (std::size_t k = 0; k < serial.points.size(); ++k)
    for (unsigned int d = 0; d < 3; ++d)
      {
        u_scale = std::max(u_scale, std::abs(serial.points[k].displacement[d]));
        v_scale = std::max(v_scale, std::abs(serial.points[k].velocity[d]));
        du      = std::max(du, std::abs(serial.points[k].displacement[d] - parallel.points[k].displacement[d]));
        dv      = std::max(dv, std::abs(serial.points[k].velocity[d] - parallel.points[k].velocity[d]));
      }
  for (std::size_t k = 0; k < serial.points.size(); ++k)
    for (unsigned int c = 0; c < 6; ++c)
      {
        s_scale = std::max(s_scale, std::abs(serial.points[k].total_stress[c]));
        ds      = std::max(ds, std::abs(serial.points[k].total_stress[c] - parallel.points[k].total_stress[c]));
      }
  if (rank() == 0)
    {
      ASSERT_EQ(serial.vertices.size(), parallel.vertices.size());
      for (std::size_t k = 0; k < serial.vertices.size(); ++k)
        for (unsigned int d = 0; d < 3; ++d)
          {
            ASSERT_EQ(serial.vertices[k].position[d], parallel.vertices[k].position[d]);
            du = std::max(du, std::abs(serial.vertices[k].displacement[d] - parallel.vertices[k].displacement[d]));
            dv = std::max(dv, std::abs(serial.vertices[k].velocity[d] - parallel.vertices[k].velocity[d]));
          }
    }
  du /= u_scale;
  dv /= v_scale;
  ds /= s_scale;
  // 1e-10 relative (the figure): CG to 1e-14 on both partitions.
  EXPECT_LT(du, 1e-10);
  EXPECT_LT(dv, 1e-10);
  EXPECT_LT(ds, 1e-10);
  report("fem.interface: 1 vs %d rank(s), Q2 + hanging nodes + DEM pit + dashpots, static + 5 Newmark "
         "steps: relative differences displacement %.1e, velocity %.1e, stress %.1e (tolerance 1e-10) -> %s\n",
         n_ranks(),
         du,
         dv,
         ds,
         verdict(du < 1e-10 && dv < 1e-10 && ds < 1e-10));
}

TEST(Interface, PointsOutsideTheMeshAreErrors)
{
  ElasticSolidParameters p = unit_block(0.25);
  p.domain.dem_zone        = Box3{{{0.25, 0.25, -0.75}}, {{0.75, 0.75, -0.25}}};
  ElasticSolid solid(p, MPI_COMM_WORLD);
  solid.setup();
  for (const Point3 &x : {Point3{{0.5, 0.5, 0.1}}, Point3{{1.5, 0.5, -0.5}}, Point3{{0.5, 0.5, -0.5}}})
    {
      try
        {
          solid.point_values({{{0.5, 0.5, 0.}}, x});
          ADD_FAILURE() << "a point outside the mesh was evaluated: " << x[0] << ", " << x[1] << ", " << x[2];
        }
      catch (const std::exception &e)
        {
          const std::string what = one_line(e.what());
          EXPECT_NE(what.find("point 2"), std::string::npos) << what;
          EXPECT_NE(what.find("outside the mesh"), std::string::npos) << what;
        }
    }
  // Inside, on the cavity's face: fine.
  EXPECT_NO_THROW(solid.point_values({{{0.5, 0.5, -0.25}}}));
}

TEST(Interface, UnknownVertexIdsAreErrors)
{
  ElasticSolidParameters p = unit_block(0.5);
  p.degree                 = 2; // edge and face dofs exist that are not vertex x-dofs
  ElasticSolid solid(p, MPI_COMM_WORLD);
  solid.setup();
  const std::vector<InterfaceVertex> top = solid.boundary_vertices(boundary_id::top);
  std::vector<std::uint64_t>         ids;
  std::vector<Point3>                forces;
  if (rank() == 0)
    {
      // The largest dof index is not a vertex x-dof (it belongs to the last cell's interior
      // or a y/z component); n_dofs is no dof at all.
      ids    = {top[0].id, solid.n_dofs() - 1, solid.n_dofs() + 7};
      forces = {{{0., 0., 1.}}, {{0., 0., 1.}}, {{0., 0., 1.}}};
    }
  try
    {
      solid.set_vertex_forces(ids, forces);
      ADD_FAILURE() << "unknown vertex ids were accepted";
    }
  catch (const std::exception &e)
    {
      const std::string what = one_line(e.what());
      EXPECT_NE(what.find("2 of 3 ids are not mesh vertices"), std::string::npos) << what;
    }
}
