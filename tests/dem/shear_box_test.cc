// The direct shear box's walls: geometry of the two halves and the platen, the upper half
// moving as one (the platen with it), the shear force read from the upper half, and the
// geogrid sheet in the box (clamped outside it, or free inside).

#include "test_helpers.h"

#include <dem/direct_shear.h>
#include <dem/geogrid.h>
#include <dem/shear_box.h>

#include <deal.II/base/exceptions.h>

#include <gtest/gtest.h>

#include <cstdio>

using namespace interlock::dem;
using namespace interlock::dem::testing;

namespace
{
  double z_extent(const Wall &w, const bool top)
  {
    double z = top ? -1e300 : 1e300;
    for (unsigned int k = 0; k < w.n_vertices(); ++k)
      z = top ? std::max(z, w.vertex(k).z) : std::min(z, w.vertex(k).z);
    return z;
  }
} // namespace

// The seed's box, 300 × 300 × 200 mm: twelve walls; the lower sides span 0–100 mm, the upper
// sides 100 mm to 200 mm + clearance; the ledges lie in the shear plane outside the +x (lower)
// and −x (upper) sides; the platen closes the top at 200 mm (exact).
TEST(ShearBox, GeometryOfTheSeedBox)
{
  Simulation       sim(ContactModel::linear(linear_spring(1e6, 5e5, 0.5), linear_spring(1e6, 5e5, 0.5)), settings(1e-6));
  ShearBoxGeometry g;
  const ShearBox   box = add_shear_box(sim, g);
  ASSERT_EQ(sim.walls().size(), 12u);
  for (const std::uint32_t w : {box.lower_ledge, box.upper_ledge})
  {
    EXPECT_EQ(z_extent(sim.walls()[w], false), 0.1);
    EXPECT_EQ(z_extent(sim.walls()[w], true), 0.1);
    EXPECT_NEAR(sim.walls()[w].area(), 0.05 * 0.3, 1e-15);
  }
  EXPECT_NEAR(sim.walls()[box.lower_ledge].centroid().x, 0.325, 1e-15);
  EXPECT_NEAR(sim.walls()[box.upper_ledge].centroid().x, -0.025, 1e-15);
  EXPECT_EQ(g.shear_plane_z(), 0.1);
  for (const std::uint32_t w : box.lower)
  {
    EXPECT_EQ(z_extent(sim.walls()[w], false), 0.);
    EXPECT_EQ(z_extent(sim.walls()[w], true), 0.1);
    EXPECT_NEAR(sim.walls()[w].area(), 0.3 * 0.1, 1e-15);
  }
  for (const std::uint32_t w : box.upper)
  {
    EXPECT_EQ(z_extent(sim.walls()[w], false), 0.1);
    EXPECT_NEAR(z_extent(sim.walls()[w], true), 0.25, 1e-15);
  }
  EXPECT_EQ(z_extent(sim.walls()[box.platen], false), 0.2);
  EXPECT_NEAR(sim.walls()[box.platen].area(), 0.09, 1e-15);
  EXPECT_NEAR(sim.walls()[box.bottom].area(), 0.09, 1e-15);
  EXPECT_EQ(sim.walls()[box.upper[0]].name, "upper -x");
  g.height = 0.;
  EXPECT_THROW(add_shear_box(sim, g), dealii::ExceptionBase);
}

// The upper half moves as one at the shear speed, the platen with it horizontally, the lower
// half stays; the shear force is read from the upper half: a held sphere just inside the
// upper −x side, pushed by it, gives F_x = −k_n δ on the upper half and nothing on the lower
// (1e-9: one linear spring).
TEST(ShearBox, UpperHalfMovesAndCarriesTheShearForce)
{
  const double     kn = 1e6, r = 0.005, v = 0.01, dt = 1e-6;
  Simulation       sim(ContactModel::linear(linear_spring(kn, kn / 2, 0.5), linear_spring(kn, kn / 2, 0.5)), settings(dt));
  const ShearBox   box = add_shear_box(sim, ShearBoxGeometry{});
  sim.spheres().add(0, {r + 1e-6, 0.15, 0.15}, r, 2000.); // in the upper half, 1 µm from its −x side
  sim.spheres().fix(0);
  box.set_shear_velocity(sim, v);
  sim.setup();
  const int n = 1100;
  sim.run_steps(n);
  const double moved = v * n * dt;
  EXPECT_NEAR(box.shear_displacement(sim), moved, 1e-15);
  EXPECT_NEAR(sim.walls()[box.platen].displacement.x, moved, 1e-15);
  EXPECT_EQ(sim.walls()[box.lower[0]].displacement.x, 0.);
  const double overlap = moved - 1e-6;
  std::printf("shear box: upper half moved %.4g mm, force on it %.6g N (k_n delta = %.6g N)\n", 1e3 * moved,
              box.upper_half_force_x(sim), kn * overlap);
  EXPECT_LT(rel(-box.upper_half_force_x(sim), kn * overlap), 1e-9);
  EXPECT_EQ(box.lower_half_force_x(sim), 0.);
}

// The geogrid in the quick tier's 150 × 150 × 100 mm box, for each preset. Geogrid clamp = box
// sides: the clamp flags mark exactly the spheres outside the box's plan, every side has some,
// and every sphere lies in the shear plane. none: every junction lies inside the box by its
// radius (rib spheres between them), nothing is flagged.
TEST(ShearBox, GeogridClampedOutsideOrFreeInside)
{
  DirectShearParameters p;
  p.box.length = p.box.width = 0.15;
  p.box.height               = 0.1;
  for (const char *name : {"BG1", "BG2", "TG1"})
  {
    SCOPED_TRACE(name);
    const GeogridGeometry g = geogrid_preset(name);
    p.clamp_geogrid         = true;
    const GeogridSheet clamped = geogrid_sheet_in_box(g, p, name);
    int                side[4] = {0, 0, 0, 0};
    for (std::size_t i = 0; i < clamped.n_spheres(); ++i)
    {
      const Vec3 &c       = clamped.centre[i];
      const bool  outside = c.x < 0. || c.x > 0.15 || c.y < 0. || c.y > 0.15;
      EXPECT_EQ(clamped.on_edge[i] == 1, outside) << "sphere " << i;
      EXPECT_EQ(c.z, p.box.shear_plane_z());
      side[0] += c.x < 0., side[1] += c.x > 0.15, side[2] += c.y < 0., side[3] += c.y > 0.15;
    }
    for (const int n : side)
      EXPECT_GT(n, 0) << "the clamp holds every side";

    p.clamp_geogrid         = false;
    const GeogridSheet free = geogrid_sheet_in_box(g, p, name);
    const double       rj   = 0.5 * g.junction_sphere_diameter();
    for (std::size_t i = 0; i < free.n_spheres(); ++i)
    {
      const Vec3 &c = free.centre[i];
      EXPECT_EQ(free.on_edge[i], 0);
      EXPECT_GE(std::min({c.x, 0.15 - c.x, c.y, 0.15 - c.y}), rj - 1e-12) << "sphere " << i;
    }
  }
}
