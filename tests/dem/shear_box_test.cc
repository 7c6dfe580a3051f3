// The direct shear box's walls: geometry of the two halves and the platen, the upper half
// moving as one (the platen with it), and the shear force read from the upper half.

#include "test_helpers.h"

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
