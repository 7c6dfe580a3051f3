// Rigid clumps: union mass properties against closed forms, torque-free rotation, the
// intermediate-axis instability, clump contacts and their histories, resting stability, and
// thread-count independence.

#include "test_helpers.h"

#include <dem/granular_box.h>
#include <dem/specimen.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <random>

using namespace interlock::dem;
using namespace interlock::dem::testing;

namespace
{
  ClumpShape two_spheres(const double r, const double d)
  {
    ClumpShape t;
    t.name   = "pair";
    t.centres = {{0., 0., -0.5 * d}, {0., 0., 0.5 * d}};
    t.radii = {r, r};
    return t;
  }

  /**
   * Union of two equal spheres (radius r, centres ±d/2 on z) by exact 1-D integration of its
   * discs, ρ²(z) = r² − (z − d/2)² for z ≥ 0 (the nearer sphere's chord is the longer one):
   * V = 2π∫ρ², I_zz = π∫ρ⁴, I_xx = 2π∫(ρ⁴/4 + ρ² z²). 3-point Gauss–Legendre is exact here
   * (degree-4 polynomials).
   */
  struct PairMoments
  {
    double volume, axial, transverse; // per unit density
  };
  PairMoments exact_pair(const double r, const double d)
  {
    const double z_top = 0.5 * d + r, z_low = std::max(0., 0.5 * d - r);
    const double gx[3] = {-std::sqrt(0.6), 0., std::sqrt(0.6)}, gw[3] = {5. / 9., 8. / 9., 5. / 9.};
    PairMoments  m{0., 0., 0.};
    // Split at d/2 so each piece is one polynomial (the chord is continuous anyway).
    const double pieces[3] = {z_low, 0.5 * d, z_top};
    for (int piece = 0; piece < 2; ++piece)
    {
      const double a = pieces[piece], b = pieces[piece + 1];
      for (int k = 0; k < 3; ++k)
      {
        const double z   = 0.5 * (a + b) + 0.5 * (b - a) * gx[k];
        const double w   = 0.5 * (b - a) * gw[k];
        const double rho = r * r - (z - 0.5 * d) * (z - 0.5 * d);
        m.volume += 2. * M_PI * rho * w;
        m.axial += M_PI * rho * rho * w;
        m.transverse += 2. * M_PI * (0.25 * rho * rho + rho * z * z) * w;
      }
    }
    return m;
  }

  /** A free body of three unequal spheres: three distinct principal moments. */
  ClumpShape asymmetric()
  {
    ClumpShape t;
    t.name   = "asymmetric";
    t.centres = {{0., 0., 0.}, {0.012, 0., 0.}, {0.003, 0.007, 0.002}};
    t.radii = {0.006, 0.004, 0.003};
    return t;
  }

  Simulation free_space(const double dt)
  {
    // Soft springs: nothing touches, and the critical step allows large steps.
    return Simulation(ContactModel::linear(linear_spring(1e3, 1e3, 0.5), linear_spring(1e3, 1e3, 0.5)),
                      settings(dt));
  }
} // namespace

// One sphere: V = 4/3 π r³, I = 2/5 m r². The quadrature reports its own error estimate; the
// true error must lie within it (and within 0.1 %).
TEST(Clump, SingleSphereMassProperties)
{
  ClumpShape t;
  t.name   = "one";
  t.centres = {{0.01, -0.02, 0.03}};
  t.radii = {0.005};
  const ClumpBody s = make_clump_body(t);
  const double     V = 4. / 3. * M_PI * std::pow(0.005, 3), I = 0.4 * V * 0.005 * 0.005;
  std::printf("single sphere: volume error %.2e, inertia error %.2e (estimate %.1e, %u columns)\n",
              rel(s.volume, V), rel(s.principal_moments.z, I), s.relative_error,
              union_mass_properties(t).resolution);
  EXPECT_LT(rel(s.volume, V), std::max(1e-3, s.relative_error));
  for (int k = 0; k < 3; ++k)
    EXPECT_LT(rel(s.principal_moments[k], I), std::max(1e-3, s.relative_error));
  EXPECT_LT(norm(s.template_centroid - Vec3{0.01, -0.02, 0.03}), 1e-9);
}

// Dumbbell (spheres apart) and lens pair (overlapping, d = r): volume and both principal
// moments against the exact disc integrals, within 0.5 % (the figure; the quadrature
// at its default tolerance 1e-3 does better, and the printed values show by how much).
TEST(Clump, DumbbellAndLensAgainstClosedForms)
{
  const double r = 0.004;
  for (const double d : {3. * r, 1. * r, 0.4 * r})
  {
    const ClumpBody  s = make_clump_body(two_spheres(r, d));
    const PairMoments m = exact_pair(r, d);
    // Principal moments ascending: the axis of the pair has the smallest.
    const double e_v = rel(s.volume, m.volume), e_a = rel(s.principal_moments.x, m.axial),
                 e_t = rel(s.principal_moments.z, m.transverse);
    std::printf("pair d/r = %.1f: volume %.2e, axial %.2e, transverse %.2e (estimate %.1e)\n", d / r, e_v,
                e_a, e_t, s.relative_error);
    EXPECT_LT(e_v, 0.005);
    EXPECT_LT(e_a, 0.005);
    EXPECT_LT(e_t, 0.005);
    EXPECT_LT(rel(s.principal_moments.y, s.principal_moments.z), 1e-3); // symmetric top
    // The principal frame's first axis lies along the pair.
    const Vec3 axis = rotate(s.body_to_template, {1., 0., 0.});
    EXPECT_GT(std::abs(axis.z), 1. - 1e-9);
  }
  // Dumbbell volume is exactly two spheres: a check of the exact integral itself.
  EXPECT_LT(rel(exact_pair(r, 3. * r).volume, 8. / 3. * M_PI * r * r * r), 1e-12);
}

// A cube-like clump (3 × 3 × 3 overlapping spheres): the moments converge as the tolerance is
// tightened, and each result lies within the error the previous one reported.
TEST(Clump, CubeInertiaConvergesWithResolution)
{
  ClumpShape t;
  t.name = "cube";
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; ++k)
      {
        t.centres.push_back({0.003 * i, 0.003 * j, 0.003 * k});
        t.radii.push_back(0.0025);
      }
  const UnionMassProperties fine = union_mass_properties(t, 1e-5);
  double                    last = 1.;
  for (const double tol : {1e-2, 1e-3, 1e-4})
  {
    const UnionMassProperties p = union_mass_properties(t, tol);
    const double              e = std::max(rel(p.volume, fine.volume), rel(p.inertia[0][0], fine.inertia[0][0]));
    std::printf("cube clump, tolerance %.0e: %4u columns, error vs finest %.2e (estimate %.2e)\n", tol,
                p.resolution, e, p.relative_error);
    EXPECT_LT(e, last);
    EXPECT_LT(e, 2. * p.relative_error + 1e-5);
    last = e;
  }
  // Cubic symmetry: the three moments agree, and no products of inertia.
  EXPECT_LT(rel(fine.inertia[1][1], fine.inertia[0][0]), 1e-4);
  EXPECT_LT(rel(fine.inertia[2][2], fine.inertia[0][0]), 1e-4);
  EXPECT_LT(std::abs(fine.inertia[0][1]) / fine.inertia[0][0], 1e-4);
}

// Torque-free motion of an asymmetric body: angular momentum is conserved to round-off, the
// rotational energy within 1e-6 over 1e5 steps (NO_SQUISH: bounded O((ω dt)²) error, here
// ω dt = 2e-4), and the members stay rigidly at their body-frame offsets.
TEST(Clump, TorqueFreeRotationConserves)
{
  Simulation   sim = free_space(1e-5);
  const auto   shape = sim.add_clump_body(make_clump_body(asymmetric()));
  const double w     = 20.;
  sim.add_clump(shape, 2100., {0., 0., 0.}, Quaternion::from_axis_angle({0.6, 0.0, 0.8}, 0.3), 0,
                {0.1, 0., 0.}, {w * 0.3, w * 0.5, w * 0.81});
  sim.setup();
  const Vec3   L0 = sim.clumps().angular_momentum[0];
  const double E0 = sim.clumps().rotational_energy(0);
  double       worst_energy = 0.;
  for (int block = 0; block < 100; ++block)
  {
    sim.run_steps(1000);
    worst_energy = std::max(worst_energy, rel(sim.clumps().rotational_energy(0), E0));
  }
  const double dL = norm(sim.clumps().angular_momentum[0] - L0) / norm(L0);
  // Rigidity: distances between members unchanged.
  const auto  &x   = sim.spheres().position;
  const auto  &off = sim.spheres().body_offset;
  double       rigid = 0.;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j)
      rigid = std::max(rigid, std::abs(norm(x[i] - x[j]) - norm(off[i] - off[j])));
  std::printf("torque-free: |dL|/|L| %.1e, max |dE|/E %.2e over 1e5 steps, rigidity %.1e m\n", dL,
              worst_energy, rigid);
  EXPECT_LT(dL, 1e-13);
  EXPECT_LT(worst_energy, 1e-6);
  EXPECT_LT(rigid, 1e-15);
  EXPECT_LT(std::abs(sim.clumps().position[0].x - 0.1 * sim.time()), 1e-12);
}

// free_rotations() turns eight bodies at a time in SIMD lanes with the turns' libm branch taken
// out; it must give the bits of free_rotation() body by body: for a range that starts off the
// block boundary and ends in a partial block, with two bodies spinning so fast (ω dt ~ 1)
// that their turns need libm, over 200 steps.
TEST(Clump, RotationsInLanesEqualTheOneBodyForm)
{
  std::mt19937_64                        rng(11);
  std::uniform_real_distribution<double> u(0., 1.);
  ClumpSet                               set;
  const std::size_t                      n = 29, begin = 3;
  const double                           dt = 1e-4;
  for (std::size_t c = 0; c < n; ++c)
  {
    const Vec3   I{1e-7 * (1. + u(rng)), 2e-7 * (1. + u(rng)), 4e-7 * (1. + u(rng))};
    const double spin = (c == 9 || c == 20) ? 20000. : 50. * u(rng); // rad/s
    set.principal_inertia.push_back(I);
    set.orientation.push_back(uniform_rotation(u(rng), u(rng), u(rng)));
    set.angular_momentum.push_back(spin * I.y * Vec3{u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5});
  }
  std::vector<Quaternion> one_by_one = set.orientation;
  for (int step = 0; step < 200; ++step)
  {
    free_rotations(set, begin, n, dt);
    for (std::size_t c = begin; c < n; ++c)
      one_by_one[c] = free_rotation(one_by_one[c], set.angular_momentum[c], set.principal_inertia[c], dt);
  }
  int differ = 0;
  for (std::size_t c = 0; c < n; ++c)
  {
    const Quaternion &a = set.orientation[c], &b = one_by_one[c];
    differ += !(a.w == b.w && a.x == b.x && a.y == b.y && a.z == b.z);
  }
  EXPECT_EQ(differ, 0) << "bodies whose orientation differs in some bit";
  // The fast ones do take the libm branch (the branch-free form flags them), the others not.
  for (std::size_t c = begin; c < n; ++c)
  {
    int large = 0;
    internal::no_squish<false>(set.orientation[c], set.angular_momentum[c], set.principal_inertia[c], dt, large);
    EXPECT_EQ(large, c == 9 || c == 20 ? 1 : 0) << "body " << c;
  }
}

// The tennis-racket (Dzhanibekov) effect: spin about the intermediate axis with a small
// perturbation flips over (ω₂ in the body frame reverses) after about ln(ω0/ε)/λ, with
// λ = ω0 √((I2 − I1)(I3 − I2)/(I1 I3)); spin about the largest or the smallest axis stays
// within a few percent of itself. 3 s at ω dt = 3e-3 covers several flips.
TEST(Clump, IntermediateAxisInstability)
{
  const ClumpBody base = make_clump_body(asymmetric());
  for (int axis = 0; axis < 3; ++axis)
  {
    Simulation sim   = free_space(1e-4);
    const auto shape = sim.add_clump_body(base);
    Vec3       wb{0.01, 0.01, 0.01};
    wb[axis] = 30.;
    sim.add_clump(shape, 2100., {}, Quaternion{}, 0, {}, wb); // body = world frame at t = 0
    sim.setup();
    double lowest = 1.;
    for (int s = 0; s < 3000; ++s)
    {
      sim.run_steps(10);
      const Vec3 w_body = RotationMatrix(sim.clumps().orientation[0]).apply_transpose(sim.clumps().angular_velocity(0));
      lowest = std::min(lowest, w_body[axis] / 30.);
    }
    const Vec3 I = base.principal_moments;
    std::printf("spin about principal axis %d: lowest ω_axis/ω0 over 3 s = %+.3f (flip time scale 1/λ = %.3f s)\n",
                axis + 1, lowest, 1. / (30. * std::sqrt((I.y - I.x) * (I.z - I.y) / (I.x * I.z))));
    if (axis == 1)
      EXPECT_LT(lowest, -0.9); // flipped over
    else
      EXPECT_GT(lowest, 0.95);
  }
}

// The rotational part of a clump's critical step, sqrt(1/(k q·I⁻¹q)): ClumpBody::torque_compliance
// bounds q·I⁻¹q, q = c × f̂, over every contact point c on a member's surface, for a normal force
// (f̂ the surface normal n, so q = p × n with p the member's centre) and for a tangential one (f̂
// any unit vector normal to n). For a rod of three spheres (radius r, centres 0, ±s on its long
// axis) the bounds are s²/I_⊥ (normal) and r²/I_min + ((s + r)² − r²)/I_⊥ (tangential) in
// closed form. For the rod and an irregular clump each bound must lie above the largest value
// sampled over 2e4 contact points per member (the tangential direction taken exactly: the
// largest eigenvalue of the 2 × 2 form in the tangent plane), within 50 % of it, and the
// tangential one below ρ²/I_min (ρ the bounding radius), the bound it replaces.
TEST(Clump, TorqueComplianceBoundsEveryContact)
{
  const double r = 0.002, s = 0.004;
  ClumpShape   rod;
  rod.name    = "rod";
  rod.centres = {{-s, 0., 0.}, {0., 0., 0.}, {s, 0., 0.}};
  rod.radii   = {r, r, r};
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  for (const ClumpShape &t : {rod, asymmetric()})
  {
    const ClumpBody body  = make_clump_body(t);
    const Vec3      I     = 2100. * body.principal_moments;
    const auto      bound = body.torque_compliance(I);
    const auto a = [&](const Vec3 &x, const Vec3 &y) { return x.x * y.x / I.x + x.y * y.y / I.y + x.z * y.z / I.z; };
    double sampled_normal = 0., sampled_tangential = 0.;
    for (std::size_t k = 0; k < body.member_offset.size(); ++k)
      for (int m = 0; m < 20000; ++m)
      {
        Vec3 n{normal(rng), normal(rng), normal(rng)};
        n *= 1. / norm(n);
        const Vec3 p = body.member_offset[k], c = p + body.member_radius[k] * n;
        const Vec3 qn = cross(p, n);
        sampled_normal = std::max(sampled_normal, a(qn, qn));
        // The tangent plane: t = cos φ t1 + sin φ t2, q = cos φ (c × t1) + sin φ (c × t2).
        Vec3 t1 = cross(n, std::abs(n.x) < 0.9 ? Vec3{1., 0., 0.} : Vec3{0., 1., 0.});
        t1 *= 1. / norm(t1);
        const Vec3   t2 = cross(n, t1);
        const Vec3   u = cross(c, t1), v = cross(c, t2);
        const double m11 = a(u, u), m22 = a(v, v), m12 = a(u, v);
        sampled_tangential = std::max(sampled_tangential,
                                      0.5 * (m11 + m22) + std::sqrt(0.25 * (m11 - m22) * (m11 - m22) + m12 * m12));
      }
    const double old_bound = body.bounding_radius() * body.bounding_radius() / std::min({I.x, I.y, I.z});
    std::printf("%s: torque compliance normal %.4e (sampled %.4e, ratio %.3f), tangential %.4e (sampled %.4e, "
                "ratio %.3f), rho^2/I_min %.4e\n",
                t.name.c_str(), bound.normal, sampled_normal, bound.normal / sampled_normal, bound.tangential,
                sampled_tangential, bound.tangential / sampled_tangential, old_bound);
    EXPECT_GE(bound.normal, sampled_normal);
    EXPECT_LE(bound.normal, 1.5 * sampled_normal);
    EXPECT_GE(bound.tangential, sampled_tangential);
    EXPECT_LE(bound.tangential, 1.5 * sampled_tangential);
    EXPECT_LE(bound.tangential, old_bound * (1. + 1e-12));
    if (t.name == "rod")
    {
      EXPECT_NEAR(I.y, I.z, 1e-3 * I.y);
      EXPECT_NEAR(bound.normal / (s * s / I.y), 1., 1e-3); // I.y vs I.z from the quadrature
      EXPECT_NEAR(bound.tangential / (r * r / I.x + ((s + r) * (s + r) - r * r) / I.y), 1., 1e-3);
    }
  }
}

// A single-sphere clump whose shape carries the exact sphere properties moves like the free
// sphere: an oblique impact with friction on a plane, same trajectory and spin to 1e-9.
TEST(Clump, SingleSphereClumpMovesLikeASphere)
{
  const double R = 0.005, rho = 2500.;
  ClumpBody   one;
  one.name              = "exact sphere";
  one.member_offset     = {{}};
  one.member_radius     = {R};
  one.volume            = 4. / 3. * M_PI * R * R * R;
  one.solid_volume      = one.volume;
  one.principal_moments = 0.4 * one.volume * R * R * Vec3{1., 1., 1.};
  auto model = ContactModel::linear(linear_spring(1e5, 5e4, 0.4, 0.6), linear_spring(1e5, 5e4, 0.4, 0.6));
  auto run   = [&](const bool as_clump) {
    Simulation sim(model, settings(1e-6, {0., 0., -9.81}));
    sim.walls().push_back(floor_wall(0.));
    if (as_clump)
      sim.add_clump(sim.add_clump_body(one), rho, {0., 0., 1.05 * R}, Quaternion{}, 0, {0.3, 0.1, -0.5},
                    {5., 0., 0.});
    else
      sim.spheres().add(0, {0., 0., 1.05 * R}, R, rho, {0.3, 0.1, -0.5}, {5., 0., 0.});
    sim.setup();
    sim.run_steps(20000);
    return std::make_pair(sim.spheres().position[0], sim.spheres().angular_velocity[0]);
  };
  const auto [x_sphere, w_sphere] = run(false);
  const auto [x_clump, w_clump]   = run(true);
  std::printf("single-sphere clump vs sphere after an oblique bounce: |dx| %.1e m, |dω| %.1e rad/s\n",
              norm(x_clump - x_sphere), norm(w_clump - w_sphere));
  EXPECT_LT(norm(x_clump - x_sphere), 1e-9 * R);
  EXPECT_LT(norm(w_clump - w_sphere), 1e-9 * norm(w_sphere));
}

// A dumbbell spinning about the vertical, lying across another one: its two member contacts
// are separate contacts, each with its own history — the points slide in opposite directions,
// so the two tangential springs point opposite ways. Linear momentum is conserved to
// round-off (pair forces are exactly opposite, and members' forces sum to the body's).
TEST(Clump, MemberContactsKeepTheirOwnHistory)
{
  const double r = 0.004;
  auto model = ContactModel::linear(linear_spring(1e5, 1e5, 0.8), linear_spring(1e5, 1e5, 0.8));
  Simulation sim(model, settings(2e-6));
  ClumpShape flat;
  flat.name   = "flat pair";
  flat.centres = {{-r, 0., 0.}, {r, 0., 0.}}; // members touch: within each other's skin
  flat.radii = {r, r};
  const auto shape = sim.add_clump_body(make_clump_body(flat));
  // Lower: along x at z = 0. Upper: also along x, touching both members, spinning about z.
  const double h = 2. * r - 1e-5;
  sim.add_clump(shape, 2100., {0., 0., 0.}, Quaternion{}, 0);
  sim.add_clump(shape, 2100., {0., 0., h}, Quaternion{}, 10, {}, {0., 0., 2.});
  sim.setup();
  auto momentum = [&]() {
    Vec3 p;
    for (std::size_t c = 0; c < sim.clumps().size(); ++c)
      p += sim.clumps().mass[c] * sim.clumps().velocity[c];
    return p;
  };
  sim.run_steps(10); // the contacts push the clumps apart: look before they separate
  std::vector<ContactRecord> between;
  for (const ContactRecord &c : sim.contacts())
    if (!c.is_wall)
      between.push_back(c);
  ASSERT_EQ(between.size(), 2u);
  const Vec3 a = between[0].tangential_displacement, b = between[1].tangential_displacement;
  std::printf("two member contacts: xi = (%.2e, %.2e) and (%.2e, %.2e) m; |momentum| %.1e kg m/s\n", a.x,
              a.y, b.x, b.y, norm(momentum()));
  EXPECT_GT(norm(a), 1e-8);
  EXPECT_LT(norm(a + b), 1e-3 * norm(a)); // opposite, equal: the spin slides them oppositely
  EXPECT_LT(norm(momentum()), 1e-15);
  // Members of one clump never form pairs with each other: only the two across.
  EXPECT_EQ(sim.n_candidate_pairs(), 2u);
}

// A tetrahedral clump dropped on a plane with friction and damping comes to rest and stays
// there: no drift or creep of the centre over 1e5 steps after settling.
TEST(Clump, RestingOnAPlaneIsStable)
{
  const double r = 0.003;
  ClumpShape tet;
  tet.name = "tetrahedron";
  const double a = 0.6 * r;
  tet.centres = {{a, a, a}, {a, -a, -a}, {-a, a, -a}, {-a, -a, a}};
  tet.radii = {r, r, r, r};
  auto model = ContactModel::linear(linear_spring(2e5, 1e5, 0.5, 0.3), linear_spring(2e5, 1e5, 0.5, 0.3));
  SimulationSettings s = settings(2e-6, {0., 0., -9.81});
  s.local_damping      = 0.3;
  Simulation sim(model, s);
  sim.walls().push_back(floor_wall(0.));
  const ClumpBody shape = make_clump_body(tet);
  sim.add_clump(sim.add_clump_body(shape), 2100., {0., 0., shape.bounding_radius() + 0.001},
                Quaternion::from_axis_angle({1., 0., 0.}, 0.4), 0, {0.05, 0., 0.});
  sim.setup();
  sim.run_steps(100000); // 0.2 s: falls, tips onto three members, settles
  const Vec3 x0 = sim.clumps().position[0];
  sim.run_steps(100000);
  const Vec3   dx     = sim.clumps().position[0] - x0;
  const double weight = sim.clumps().mass[0] * 9.81;
  std::printf("resting clump: drift over 1e5 steps %.1e m, speed %.1e m/s, floor force / weight %.6f\n",
              norm(dx), norm(sim.clumps().velocity[0]), sim.walls()[0].force.z / weight);
  EXPECT_LT(norm(dx), 1e-9);
  EXPECT_LT(norm(sim.clumps().velocity[0]), 1e-8);
  EXPECT_LT(std::abs(sim.walls()[0].force.z / weight + 1.), 1e-6);
}

// Clumps in a heap: trajectories bitwise identical on 1 and 2 threads, and the energy balance
// closes to 1 % of the potential energy released with friction, damping and rotation.
TEST(Clump, HeapThreadIndependentAndBalanced)
{
  auto run = [](const int threads) {
    set_threads(threads);
    auto model = ContactModel::linear(linear_spring(1e5, 5e4, 0.5, 0.5), linear_spring(1e5, 5e4, 0.5, 0.5));
    Simulation sim(model, settings(5e-6, {0., 0., -9.81}));
    sim.set_min_spheres_for_threads(0); // threads however small the system
    for (const Wall &w : box_walls({-0.045, -0.045, 0.}, {0.045, 0.045, 0.3}))
      sim.walls().push_back(w);
    const auto shape = sim.add_clump_body(make_clump_body(asymmetric()));
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1., 1.);
    std::uint64_t id = 0;
    for (int k = 0; k < 40; ++k)
    {
      const Vec3 x{0.028 * (k % 3 - 1), 0.028 * ((k / 3) % 3 - 1), 0.025 + 0.028 * (k / 9)};
      sim.add_clump(shape, 2100., x, Quaternion{1., u(rng), u(rng), u(rng)}.normalized(), id,
                    {0.1 * u(rng), 0.1 * u(rng), 0.}, {10. * u(rng), 10. * u(rng), 10. * u(rng)});
      id += 3;
    }
    sim.setup();
    const double e0 = sim.energies().total();
    const double g0 = sim.energies().gravitational;
    sim.run_steps(40000);
    return std::make_tuple(sim.spheres().position, sim.energy_balance_error(), g0 - sim.energies().gravitational, e0);
  };
  const auto [x1, err1, released, e0] = run(1);
  const auto [x2, err2, released2, e02] = run(2);
  set_threads(0);
  bool identical = x1.size() == x2.size();
  for (std::size_t i = 0; identical && i < x1.size(); ++i)
    identical = x1[i].x == x2[i].x && x1[i].y == x2[i].y && x1[i].z == x2[i].z;
  std::printf("clump heap: bitwise identical on 1 and 2 threads: %s; energy balance error %.2e of %.2e J released\n",
              identical ? "yes" : "no", err1, released);
  EXPECT_TRUE(identical);
  EXPECT_GT(released, 0.);
  EXPECT_LT(std::abs(err1), 0.01 * released);
}

// Simulation::stage_times() accounts for run_steps(): every stage non-negative, the stages
// within the total, the total the caller's own clock around the call (to 10 %), the clump
// stage non-zero only with clumps, the rebuild stage non-zero when lists were rebuilt, and
// zero again after setup().
TEST(Clump, StageTimesAccountForTheRun)
{
  auto check = [](Simulation &sim, const bool with_clumps) {
    const auto start = std::chrono::steady_clock::now();
    sim.run_steps(3000);
    const double outer = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const StageTimes &t = sim.stage_times();
    std::printf("stage times (%s): total %.4f s (caller %.4f): rebuilds %.4f, pairs %.4f, bonds %.4f, spheres "
                "%.4f, clumps %.4f, other %.4f; %llu rebuilds\n",
                with_clumps ? "clumps" : "spheres", t.total, outer, t.rebuilds, t.pairs, t.bonds, t.spheres, t.clumps,
                t.other(), static_cast<unsigned long long>(sim.n_neighbor_rebuilds()));
    for (const double stage : {t.rebuilds, t.pairs, t.bonds, t.spheres, t.clumps})
      EXPECT_GE(stage, 0.);
    EXPECT_GE(t.other(), -1e-9);
    EXPECT_LE(t.total, outer);
    EXPECT_GT(t.total, 0.9 * outer);
    EXPECT_GT(t.pairs, 0.);
    EXPECT_GT(t.spheres, 0.);
    EXPECT_EQ(t.bonds, 0.);
    EXPECT_EQ(t.clumps > 0., with_clumps);
    EXPECT_GT(sim.n_neighbor_rebuilds(), 1u); // one in setup(), more while falling
    EXPECT_GT(t.rebuilds, 0.);
  };
  auto model = ContactModel::linear(linear_spring(1e5, 5e4, 0.5, 0.5), linear_spring(1e5, 5e4, 0.5, 0.5));
  for (const bool with_clumps : {true, false})
  {
    Simulation sim(model, settings(5e-6, {0., 0., -9.81}));
    for (const Wall &w : box_walls({-0.045, -0.045, 0.}, {0.045, 0.045, 0.3}))
      sim.walls().push_back(w);
    const auto    shape = sim.add_clump_body(make_clump_body(asymmetric()));
    std::uint64_t id    = 0;
    for (int k = 0; k < 27; ++k)
    {
      const Vec3 x{0.028 * (k % 3 - 1), 0.028 * ((k / 3) % 3 - 1), 0.025 + 0.028 * (k / 9)};
      if (with_clumps)
        sim.add_clump(shape, 2100., x, Quaternion{}, id, {0., 0., -1.});
      else
        sim.spheres().add(id, x, 0.01, 2100., {0., 0., -1.});
      id += 3;
    }
    sim.setup();
    EXPECT_EQ(sim.stage_times().total, 0.);
    check(sim, with_clumps);
  }
}

// Errors a user can cause: a template without members, a non-positive density.
TEST(Clump, BadInputIsRefused)
{
  ClumpShape empty;
  empty.name = "nothing";
  try
  {
    make_clump_body(empty);
    FAIL() << "an empty template was accepted";
  }
  catch (const std::exception &e)
  {
    EXPECT_NE(std::string(e.what()).find("'nothing' has no member spheres"), std::string::npos) << e.what();
  }
  Simulation sim   = free_space(1e-5);
  const auto shape = sim.add_clump_body(make_clump_body(asymmetric()));
  EXPECT_THROW(sim.add_clump(shape, -5., {}, Quaternion{}, 0), std::exception);
  EXPECT_THROW(sim.add_clump(7, 2100., {}, Quaternion{}, 0), std::exception);
}
