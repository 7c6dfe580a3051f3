// Deformable triangles, the coupled mode's image of FE faces: a uniformly moving one is a
// rigid wall; the vertex forces split each contact force by barycentric weights, sum to the
// wall force, and carry the wall's work exactly (the coupling's energy bookkeeping).

#include "test_helpers.h"

#include <dem/simulation.h>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>

using namespace interlock::dem;
using namespace interlock::dem::testing;

namespace
{
  // A sphere pressed onto a horizontal triangle from above, sliding across it.
  Simulation sphere_on_triangle(const Wall &wall)
  {
    Simulation sim(ContactModel::linear(linear_spring(1e5, 5e4, 0.3, 0.5), linear_spring(1e5, 5e4, 0.3, 0.5)),
                   settings(2e-6, {0., 0., -9.81}));
    sim.walls().push_back(wall);
    // At rest on it under its weight (overlap m g / k_n = 1.1e-6 m), sliding.
    sim.spheres().add(0, {0.3, 0.2, 0.01 - 1.1e-6}, 0.01, 2650., {0.05, 0.02, 0.});
    sim.setup();
    return sim;
  }
} // namespace

TEST(DeformableWall, UniformVertexVelocitiesActAsARigidWall)
{
  const Vec3 a{0., 0., 0.}, b{1., 0., 0.}, c{0., 1., 0.}, v{0.01, -0.02, 0.03};
  Wall rigid = Wall::triangle(a, b, c, "rigid");
  rigid.velocity = v;
  Wall deformable = Wall::deformable_triangle(a, b, c, "deformable");
  deformable.vertex_velocity = {{v, v, v}};
  Simulation one = sphere_on_triangle(rigid), two = sphere_on_triangle(deformable);
  one.run_steps(20000);
  two.run_steps(20000);
  // Same arithmetic but Σ w_k v with Σ w_k = 1 to round-off: positions agree to 1e-12 m.
  const double dx = norm(one.spheres().position[0] - two.spheres().position[0]);
  const double df = norm(one.walls()[0].force - two.walls()[0].force);
  std::printf("deformable wall: uniform motion vs rigid wall after 20000 steps: |dx| = %.2e m, |dF| = %.2e N of %.3g N\n",
              dx, df, norm(one.walls()[0].force));
  EXPECT_LT(dx, 1e-12);
  EXPECT_LT(df, 1e-9 * norm(one.walls()[0].force));
  EXPECT_GT(norm(one.walls()[0].force), 0.); // still in contact
}

TEST(DeformableWall, VertexForcesSplitTheForceAndCarryTheWallsWork)
{
  // The triangle tilts and stretches: every vertex moves at its own velocity.
  Wall w = Wall::deformable_triangle({0., 0., 0.}, {1., 0., 0.}, {0., 1., 0.}, "deformable");
  w.vertex_velocity = {{Vec3{0., 0., 0.02}, Vec3{0.01, 0., 0.005}, Vec3{0., -0.01, 0.01}}};
  Simulation sim   = sphere_on_triangle(w);
  double     worst = 0., impulse_work = 0.;
  for (int s = 0; s < 20000; ++s)
  {
    sim.run_steps(1);
    const Wall &t = sim.walls()[0];
    const Vec3  sum = t.vertex_force[0] + t.vertex_force[1] + t.vertex_force[2];
    worst = std::max(worst, norm(sum - t.force) / std::max(norm(t.force), 1e-300));
  }
  const Wall &t = sim.walls()[0];
  for (unsigned int k = 0; k < 3; ++k)
    impulse_work += dot(t.vertex_impulse[k], t.vertex_velocity[k]);
  const EnergyBalance e = sim.energies();
  std::printf("deformable wall: max |sum vertex forces - wall force| / |F| = %.2e; spheres' work on the wall "
              "sum impulse.v = %.6g J, -W_walls = %.6g J; energy balance error %.2e J\n",
              worst, impulse_work, -e.work_by_walls, sim.energy_balance_error());
  EXPECT_LT(worst, 1e-14);
  EXPECT_GT(norm(t.force), 0.);
  // The wall's work on the spheres is −Σ_k impulse_k·v_k exactly (constant vertex velocities).
  EXPECT_NEAR(impulse_work, -e.work_by_walls, 1e-12 * std::abs(e.work_by_walls));
  // The DEM's energy balance closes with it (trapezoidal work, to the time-integration error).
  const double dissipated = e.dissipated_friction + e.dissipated_viscous + std::abs(e.work_by_walls);
  EXPECT_LT(std::abs(sim.energy_balance_error()), 1e-3 * dissipated);
}

TEST(DeformableWall, WallsDrivenBeforeEachStepMatchOneStepPerCall)
{
  // The coupling sets the vertex velocities before every DEM step. In one run_steps(n,
  // before_step) call (the kicks fused) the trajectory and the wall's impulse are those of n
  // run_steps(1) calls with the same settings between them, to round-off (1e-12 relative).
  auto velocities = [](const std::uint64_t s) {
    const double a = 0.02 * std::sin(1e-3 * double(s)); // vertex speeds vary step by step
    return std::array<Vec3, 3>{{Vec3{0., 0., a}, Vec3{0.01, 0., 0.5 * a}, Vec3{0., -0.01, 0.01}}};
  };
  const Wall     w        = Wall::deformable_triangle({0., 0., 0.}, {1., 0., 0.}, {0., 1., 0.}, "deformable");
  Simulation     per_call = sphere_on_triangle(w);
  Simulation     fused    = sphere_on_triangle(w);
  const std::uint64_t n   = 5000;
  std::uint64_t  calls    = 0;
  for (std::uint64_t s = 0; s < n; ++s)
  {
    per_call.walls()[0].vertex_velocity = velocities(s);
    per_call.run_steps(1);
  }
  fused.run_steps(n, [&](const std::uint64_t s) {
    EXPECT_EQ(s, calls++);
    fused.walls()[0].vertex_velocity = velocities(s);
  });
  EXPECT_EQ(calls, n);
  const Vec3 dx = fused.spheres().position[0] - per_call.spheres().position[0];
  const Vec3 dv = fused.spheres().velocity[0] - per_call.spheres().velocity[0];
  const Vec3 di = fused.walls()[0].vertex_impulse[0] - per_call.walls()[0].vertex_impulse[0];
  std::printf("deformable wall: driven in one call vs one step per call: |dx| = %.2e m, |dv| = %.2e m/s, "
              "|d impulse| = %.2e N s (impulse %.6g N s)\n",
              norm(dx), norm(dv), norm(di), norm(per_call.walls()[0].vertex_impulse[0]));
  EXPECT_LT(norm(dx), 1e-12 * norm(per_call.spheres().position[0]));
  EXPECT_LT(norm(dv), 1e-12 * norm(per_call.spheres().velocity[0]) + 1e-15);
  EXPECT_LT(norm(di), 1e-12 * norm(per_call.walls()[0].vertex_impulse[0]));
  EXPECT_GT(norm(per_call.walls()[0].vertex_impulse[0]), 0.);
  EXPECT_NEAR(fused.energies().work_by_walls, per_call.energies().work_by_walls,
              1e-12 * std::abs(per_call.energies().work_by_walls));
}

TEST(DeformableWall, ASphereOverASharedEdgeOrCornerTouchesOnce)
{
  // A 2 x 2 patch of unit squares, each two triangles split along its diagonal (as the
  // coupling splits FE faces): a sphere resting above the middle vertex (8 triangles meet),
  // above a shared diagonal and above an edge between squares carries its weight once.
  for (const Vec3 centre : {Vec3{1., 1., 0.}, Vec3{0.5, 0.5, 0.}, Vec3{1., 0.5, 0.}, Vec3{0.3, 0.6, 0.}})
  {
    Simulation sim(ContactModel::linear(linear_spring(1e5, 5e4, 0.3, 0.3), linear_spring(1e5, 5e4, 0.3, 0.3)),
                   settings(2e-6, {0., 0., -9.81}));
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
      {
        const Vec3 p0{1. * a, 1. * b, 0.}, p1{a + 1., 1. * b, 0.}, p2{a + 1., b + 1., 0.}, p3{1. * a, b + 1., 0.};
        sim.walls().push_back(Wall::deformable_triangle(p0, p1, p2));
        sim.walls().push_back(Wall::deformable_triangle(p0, p2, p3));
      }
    const double r = 0.01, rho = 2650.;
    sim.spheres().add(0, centre + Vec3{0., 0., r - 1e-6}, r, rho);
    sim.setup();
    sim.run_steps(100000); // settles (restitution 0.3)
    Vec3 total;
    for (const Wall &w : sim.walls())
      total += w.force;
    const double weight = sphere_mass(r, rho) * 9.81;
    std::printf("deformable wall: sphere over (%.1f, %.1f): wall force %.6g N, weight %.6g N, %zu contact(s)\n",
                centre.x, centre.y, -total.z, weight, sim.contacts().size());
    EXPECT_LT(rel(-total.z, weight), 1e-6);
    // One spring: the overlap is m g / k_n (two or eight springs would share the weight).
    ASSERT_EQ(sim.contacts().size(), 1u);
    EXPECT_LT(rel(sim.contacts()[0].overlap, weight / 1e5), 1e-6);
  }
}

TEST(DeformableWall, ASphereOverAFoldedEdgeTouchesOnce)
{
  // Two unit squares (two triangles each) meeting along the line x = 1, folded there by ±1°:
  // the FE faces of a cavity wall that bends. A sphere settling on the fold line must carry
  // its weight through one contact, with the overlap m g / k_n. Face contacts only, one per
  // point, failed both ways: over a convex fold the centre projects into neither face (the
  // sphere fell in), over a concave one into both at two points (two springs). Switching
  // between those made and lost energy; in a coupled zone the FE encloses it ran away.
  for (const double fold : {1., -1.}) // degrees; +: the faces rise away from the line (a valley)
  {
    const double rise = std::tan(fold * M_PI / 180.);
    Simulation sim(ContactModel::linear(linear_spring(1e5, 5e4, 0.3, 0.3), linear_spring(1e5, 5e4, 0.3, 0.3)),
                   settings(2e-6, {0., 0., -9.81}));
    const Vec3 q[3][2] = {{{0., 0., rise}, {0., 1., rise}}, {{1., 0., 0.}, {1., 1., 0.}}, {{2., 0., rise}, {2., 1., rise}}};
    for (int s = 0; s < 2; ++s)
    {
      sim.walls().push_back(Wall::deformable_triangle(q[s][0], q[s + 1][0], q[s + 1][1]));
      sim.walls().push_back(Wall::deformable_triangle(q[s][0], q[s + 1][1], q[s][1]));
    }
    const double r = 0.01, rho = 2650., weight = sphere_mass(r, rho) * 9.81;
    sim.spheres().add(0, {1., 0.5, r - 1e-6}, r, rho);
    sim.setup();
    sim.run_steps(100000); // settles (restitution 0.3, friction holds it on a 1° slope)
    Vec3 total;
    for (const Wall &w : sim.walls())
      total += w.force;
    std::printf("deformable wall: fold %+.0f deg: %zu contact(s), wall force %.6g N, weight %.6g N, overlap / (m g / k) "
                "= %.6f\n",
                fold, sim.contacts().size(), -total.z, weight,
                sim.contacts().empty() ? 0. : sim.contacts()[0].overlap / (weight / 1e5));
    ASSERT_EQ(sim.contacts().size(), 1u);
    // In the valley the one contact is tilted by 1° and its tangential spring holds the sphere
    // on the slope; that oscillation decays slowly (1.6e-6 of the weight after 0.2 s): 1e-5.
    EXPECT_LT(rel(-total.z, weight), 1e-5);
    // The one contact's normal is tilted by at most 1°: overlap within 2e-4 of m g / k_n.
    EXPECT_LT(rel(sim.contacts()[0].overlap, weight / 1e5), 2e-4);
  }
}
