// Parallel bonds (Potyondy & Cundall 2004): stiffnesses of two bonded spheres against k̄A, k̄I,
// k̄J; a bonded chain as an Euler–Bernoulli cantilever; energy of a vibrating bonded beam;
// breakage exactly at the strength in tension and in shear, and the ordinary contact after it;
// saved bonds continue bit for bit. Formulas: ../shared/reference/verification.md.

#include "test_helpers.h"

#include <dem/bond_statistics.h>
#include <dem/measurements.h>

#include <deal.II/base/exceptions.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

using namespace interlock::dem;
using namespace interlock::dem::testing;

namespace
{
  constexpr double radius  = 1e-3;  // m
  constexpr double density = 800.;  // kg/m³ (the seed's geogrid density)

  ParallelBond bond_law(const double kn = 1e12, const double ks = 4e11)
  {
    ParallelBond b;
    b.radius_multiplier = 0.8;
    b.normal_stiffness  = kn;
    b.shear_stiffness   = ks;
    return b;
  }

  ContactModel contact_model() { return ContactModel::linear(linear_spring(1e5, 5e4, 0.5), linear_spring(1e5, 5e4, 0.5)); }

  /** Two touching spheres on x, bonded, both held; B gets the prescribed velocity and spin. */
  struct Pair
  {
    Simulation sim;
    double     dt;
    explicit Pair(const ParallelBond &law, const double dt = 1e-7)
      : sim(contact_model(), settings(dt))
      , dt(dt)
    {
      sim.spheres().add(0, {0., 0., 0.}, radius, density);
      sim.spheres().add(1, {2. * radius, 0., 0.}, radius, density);
      sim.spheres().fix(0);
      sim.spheres().fix(1);
      sim.add_bond(0, 1, sim.add_bond_law(law));
    }
    /** Move B (and spin A, B) for @p n steps from the set-up state. */
    void drive(const Vec3 &v_b, const Vec3 &omega_a, const Vec3 &omega_b, const int n)
    {
      sim.setup();
      sim.spheres().velocity[1]         = v_b;
      sim.spheres().angular_velocity[0] = omega_a;
      sim.spheres().angular_velocity[1] = omega_b;
      sim.run_steps(n);
    }
    const Vec3 &force_on_a() { return sim.spheres().force[0]; }
    const Vec3 &torque_on_a() { return sim.spheres().torque[0]; }
  };
} // namespace

// Each mode of deformation against its closed-form stiffness. Imposed motions of 1e-3 of the
// radius (rotations of 1e-3 rad) keep the geometric (second-order) terms below 1e-5, far
// inside the 0.5 % of the issue; what is left is round-off.
TEST(ParallelBond, StiffnessesOfTwoBondedSpheres)
{
  const ParallelBond law = bond_law();
  const BondSection  s   = BondSection::of(law.radius_multiplier, radius, radius);
  const int          n   = 100;
  const double       dt  = 1e-7;
  const double       u   = 1e-6; // m, total imposed displacement
  const double       th  = 1e-3; // rad, total imposed rotation

  {
    Pair p(law, dt);
    p.drive({u / (n * dt), 0., 0.}, {}, {}, n);
    const double k = p.force_on_a().x / u;
    std::printf("axial   k = %.5g N/m, k_n A = %.5g\n", k, law.normal_stiffness * s.area);
    EXPECT_LT(rel(k, law.normal_stiffness * s.area), 5e-3);
  }
  {
    // Pure shear: B slides along y without turning (no relative rotation: no bending).
    Pair p(law, dt);
    p.drive({0., u / (n * dt), 0.}, {}, {}, n);
    const double k = p.force_on_a().y / u;
    std::printf("shear   k = %.5g N/m, k_s A = %.5g\n", k, law.shear_stiffness * s.area);
    EXPECT_LT(rel(k, law.shear_stiffness * s.area), 5e-3);
  }
  {
    Pair p(law, dt);
    p.drive({}, {}, {th / (n * dt), 0., 0.}, n);
    const double k = p.torque_on_a().x / th;
    std::printf("twist   k = %.5g N m/rad, k_s J = %.5g\n", k, law.shear_stiffness * s.polar);
    EXPECT_LT(rel(k, law.shear_stiffness * s.polar), 5e-3);
  }
  {
    // Pure bending: equal and opposite turns about z leave the bond point in place.
    Pair p(law, dt);
    const double w = 0.5 * th / (n * dt);
    p.drive({}, {0., 0., -w}, {0., 0., w}, n);
    const double k = p.torque_on_a().z / th;
    std::printf("bending k = %.5g N m/rad, k_n I = %.5g\n", k, law.normal_stiffness * s.inertia);
    EXPECT_LT(rel(k, law.normal_stiffness * s.inertia), 5e-3);
    EXPECT_LT(std::abs(p.force_on_a().y), 1e-9 * law.normal_stiffness * s.area * u); // no shear
  }
}

namespace
{
  /** A straight chain of @p n_bonds + 1 equal touching spheres along x, sphere 0 held. */
  void build_chain(Simulation &sim, const unsigned int n_bonds, const ParallelBond &law)
  {
    const std::uint8_t l = sim.add_bond_law(law);
    for (unsigned int k = 0; k <= n_bonds; ++k)
      sim.spheres().add(k, {2. * radius * k, 0., 0.}, radius, density);
    sim.spheres().fix(0);
    for (unsigned int k = 0; k < n_bonds; ++k)
      sim.add_bond(k, k + 1, l, 0, 0);
  }
} // namespace

// A chain under its own weight is a cantilever with nodal loads P = m g at x_k = k L; with
// E I = k̄_n I L (verification.md) Euler–Bernoulli superposes w(ℓ) = Σ P x_k² (3ℓ − x_k)/(6 EI).
// 2 %: the bound. The chain differs from the beam by its discrete kinks (≈ 1/(4N²),
// 0.06 % at N = 20) and shear compliance (3 k̄_n R̄²/(4 k̄_s ℓ²), 0.03 %); the rest is
// how far local damping has brought it to rest.
TEST(ParallelBond, CantileverTipDeflectionMatchesEulerBernoulli)
{
  const unsigned int n_bonds = 20;
  const ParallelBond law     = bond_law(1e11, 4e10);
  Simulation         probe(contact_model(), settings(1e-9));
  build_chain(probe, n_bonds, law);
  probe.setup();
  SimulationSettings set = settings(0.25 * probe.critical_time_step(), {0., 0., -9.81});
  set.local_damping      = 0.7;
  Simulation run(contact_model(), set);
  build_chain(run, n_bonds, law);
  run.setup();

  const BondSection s  = BondSection::of(law.radius_multiplier, radius, radius);
  const double      L  = 2. * radius, ell = n_bonds * L;
  const double      EI = law.normal_stiffness * s.inertia * L;
  const double      P  = sphere_mass(radius, density) * 9.81;
  double            w_exact = 0.;
  for (unsigned int k = 1; k <= n_bonds; ++k)
    w_exact += P * (k * L) * (k * L) * (3. * ell - k * L) / (6. * EI);

  // Run until the tip has settled: successive checks agree to 1e-5.
  double w = 0., w_before = 1.;
  for (int round = 0; round < 400 && std::abs(w - w_before) > 1e-5 * std::abs(w); ++round)
  {
    w_before = w;
    run.run_steps(5000);
    w = 0.;
    for (std::size_t i = 0; i < run.spheres().size(); ++i)
      if (run.spheres().global_id[i] == n_bonds)
        w = -run.spheres().position[i].z;
  }
  std::printf("cantilever: tip deflection %.5g m, Euler-Bernoulli %.5g m (%.3f %%), w/l = %.2g\n", w,
              w_exact, 100. * (w / w_exact - 1.), w / ell);
  EXPECT_LT(rel(w, w_exact), 0.02);
  EXPECT_LT(w / ell, 0.01); // small deflection: the linear theory applies
}

// Undamped free vibration of the cantilever (started with the velocity of its static shape):
// kinetic plus bond energy stays within 1e-4 of its start over 1e5 steps. Velocity Verlet keeps
// a shadow energy; the energy read at full steps oscillates by O((ω Δt)²) about it and does not
// drift.
TEST(ParallelBond, VibratingBeamConservesEnergy)
{
  const unsigned int n_bonds = 10;
  const ParallelBond law     = bond_law();
  Simulation probe(contact_model(), settings(1e-9));
  build_chain(probe, n_bonds, law);
  probe.setup();
  Simulation sim(contact_model(), settings(0.1 * probe.critical_time_step()));
  build_chain(sim, n_bonds, law);
  const double ell = 2. * radius * n_bonds;
  for (std::size_t i = 1; i < sim.spheres().size(); ++i)
  {
    const double xi = sim.spheres().position[i].x / ell;
    sim.spheres().velocity[i] = {0., 0., 0.01 * xi * xi};
  }
  sim.setup();
  auto mechanical = [&]() {
    const EnergyBalance e = sim.energies();
    return e.kinetic() + e.bond_elastic;
  };
  const double e0    = mechanical();
  double       worst = 0.;
  for (int k = 0; k < 100; ++k)
  {
    sim.run_steps(1000);
    worst = std::max(worst, std::abs(mechanical() - e0) / e0);
  }
  std::printf("vibrating beam: largest |E - E0|/E0 over 1e5 steps = %.2g, bond energy now %.3g J\n", worst,
              sim.energies().bond_elastic);
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(sim.energies().bond_elastic, 1e-3 * e0); // it did vibrate
}

// Breakage: B pulled (or slid) at a constant speed; the bond must break at the first step at
// which the stress reaches the strength: the imposed displacement at breakage lies within one
// step's increment above strength / stiffness per area (σ̄ = k̄_n Δd, τ̄ = k̄_s Δs).
TEST(ParallelBond, BreaksWhenStressReachesStrength)
{
  for (const bool tension : {true, false})
  {
    ParallelBond law = bond_law();
    law.moment_contribution = 0.;
    if (tension)
      law.tensile_strength = 2e6; // Pa
    else
      law.shear_strength = 2e6;
    const double stiffness = tension ? law.normal_stiffness : law.shear_stiffness;
    const double u_break   = (tension ? law.tensile_strength : law.shear_strength) / stiffness;
    const double dt = 1e-7, v = 1e-3 * u_break / dt; // 1000 steps to breakage
    Pair         p(law, dt);
    p.sim.setup();
    p.sim.spheres().velocity[1] = tension ? Vec3{v, 0., 0.} : Vec3{0., v, 0.};
    int step = 0;
    while (p.sim.n_broken_bonds() == 0 && step < 2000)
    {
      p.sim.run_steps(1);
      ++step;
    }
    const double u = step * v * dt;
    std::printf("%s: broke at imposed displacement %.6g m, strength/stiffness %.6g m\n",
                tension ? "tension" : "shear", u, u_break);
    EXPECT_GE(u, u_break * (1. - 1e-9));
    EXPECT_LT(u, u_break + v * dt * (1. + 1e-9));
    EXPECT_EQ(norm(p.force_on_a()), 0.);                       // the bond no longer pulls
    EXPECT_GT(p.sim.energies().released_by_breakage, 0.);       // its energy is booked
  }
}

// After breakage the pair is an ordinary contact: pushed back into overlap δ, the force is the
// contact law's k_n δ (1e-9: one linear spring, round-off).
TEST(ParallelBond, BrokenBondBecomesOrdinaryContact)
{
  ParallelBond law     = bond_law();
  law.tensile_strength = 1e5;
  const double dt = 1e-7, v = 1e-2;
  Pair         p(law, dt);
  p.sim.setup();
  p.sim.spheres().velocity[1] = {v, 0., 0.};
  p.sim.run_steps(200); // breaks after k̄_n Δd = 1e5 Pa, Δd = 0.1 µm, 100 steps
  ASSERT_EQ(p.sim.n_broken_bonds(), 1u);
  p.sim.spheres().velocity[1] = {-v, 0., 0.};
  p.sim.run_steps(300); // 0.1 µm into overlap
  const double overlap = 2. * radius - norm(p.sim.spheres().position[1] - p.sim.spheres().position[0]);
  ASSERT_GT(overlap, 0.);
  const double kn = contact_model().linear_sphere[0].normal_stiffness;
  EXPECT_LT(rel(-p.force_on_a().x, kn * overlap), 1e-9);
}

// A bond whose parallel part breaks while its contact bond holds still joins its spheres: it
// pulls with the contact bond's spring alone (1e-9), is not counted as broken but as
// parallel-broken, and costs no neighbour rebuild (its pair stays out of the contacts). Only
// when the contact bond goes too does the pair become a contact candidate (one rebuild).
TEST(ParallelBond, PartlyBrokenBondHoldsWithItsContactBond)
{
  ParallelBond law             = bond_law();
  law.moment_contribution      = 0.;
  law.tensile_strength         = 1e5; // Pa: breaks after k̄_n Δd = 1e5 Pa, Δd = 0.1 µm
  law.contact_normal_stiffness = 1e4; // N/m
  law.contact_shear_stiffness  = 1e4;
  law.contact_normal_strength  = 1e4 * 0.5e-6; // N: breaks at Δd = 0.5 µm
  const double dt = 1e-7, v = 1e-2; // 0.001 µm per step
  Pair         p(law, dt);
  p.sim.setup();
  p.sim.spheres().velocity[1] = {v, 0., 0.};
  const std::uint64_t rebuilds = p.sim.n_neighbor_rebuilds();
  p.sim.run_steps(300); // Δd = 0.3 µm: the parallel part has broken, the contact bond holds
  ASSERT_EQ(p.sim.n_broken_bonds(), 0u);
  ASSERT_EQ(p.sim.bonds().intact[0], contact_intact);
  const std::vector<BondGroupStatistics> stats = bond_group_statistics(p.sim);
  ASSERT_EQ(stats.size(), 1u);
  EXPECT_EQ(stats[0].n_broken, 0u);
  EXPECT_EQ(stats[0].n_parallel_broken, 1u);
  EXPECT_EQ(p.sim.n_neighbor_rebuilds(), rebuilds);
  const double stretch = norm(p.sim.spheres().position[1] - p.sim.spheres().position[0]) - 2. * radius;
  EXPECT_LT(rel(p.force_on_a().x, law.contact_normal_stiffness * stretch), 1e-9);

  p.sim.run_steps(300); // Δd = 0.6 µm: the contact bond has broken too
  ASSERT_EQ(p.sim.n_broken_bonds(), 1u);
  EXPECT_EQ(bond_group_statistics(p.sim)[0].n_parallel_broken, 0u); // counted as broken now
  EXPECT_EQ(p.sim.n_neighbor_rebuilds(), rebuilds + 1);
  EXPECT_EQ(norm(p.force_on_a()), 0.);
}

// with_equal_breaking_separation (what the tensile calibration applies by default): the
// parallel bond's strengths follow from the contact bond's, σ̄_c = k̄_n F_n,c / k_n and
// τ̄_c = k̄_s F_s,c / k_s, so a pair pulled apart, or slid, loses both parts in one step at the
// separation F_c / k of the contact bond (within that step's increment), never the parallel
// part first. The law as given (strengths 1e5 Pa) loses the parallel part at a fifth of it.
TEST(ParallelBond, EqualBreakingSeparationBreaksBothPartsTogether)
{
  for (const bool tension : {true, false})
  {
    ParallelBond given             = bond_law();
    given.moment_contribution      = 0.;
    given.tensile_strength         = 1e5; // Pa: alone, breaks after 0.1 µm (tension), 0.25 µm (shear)
    given.shear_strength           = 1e5;
    given.contact_normal_stiffness = 1e4; // N/m
    given.contact_shear_stiffness  = 4e3;
    given.contact_normal_strength  = 1e4 * 0.5e-6; // N: breaks at 0.5 µm
    given.contact_shear_strength   = 4e3 * 1.25e-6; // N: breaks at 1.25 µm
    const ParallelBond law = with_equal_breaking_separation(given);
    EXPECT_LT(rel(law.tensile_strength, 5e5), 1e-12);
    EXPECT_LT(rel(law.shear_strength, 5e5), 1e-12);
    EXPECT_EQ(law.contact_normal_strength, given.contact_normal_strength);

    const double u_break = tension ? 0.5e-6 : 1.25e-6;
    // The threshold falls mid-step (1000.5 steps to it), so that round-off cannot split the
    // two parts' breakage over two steps.
    const double dt = 1e-7, v = u_break / (1000.5 * dt);
    Pair         p(law, dt);
    p.sim.setup();
    p.sim.spheres().velocity[1] = tension ? Vec3{v, 0., 0.} : Vec3{0., v, 0.};
    int step = 0;
    while (p.sim.bonds().intact[0] == (parallel_intact | contact_intact) && step < 2000)
    {
      p.sim.run_steps(1);
      ++step;
    }
    const double u = step * v * dt;
    std::printf("%s: both parts broke at imposed displacement %.6g m, contact strength/stiffness %.6g m\n",
                tension ? "tension" : "shear", u, u_break);
    EXPECT_EQ(p.sim.bonds().intact[0], 0) << "one part outlived the other";
    EXPECT_GE(u, u_break * (1. - 1e-6));
    EXPECT_LT(u, u_break + v * dt * (1. + 1e-6));
  }
  // Without a finite contact-bond strength there is nothing to match: the law is kept.
  ParallelBond no_contact = bond_law();
  no_contact.tensile_strength = 1e5;
  EXPECT_EQ(with_equal_breaking_separation(no_contact).tensile_strength, 1e5);
  EXPECT_EQ(with_equal_breaking_separation(no_contact).shear_strength, no_contact.shear_strength);
}

// Bond state is part of a saved state: a vibrating chain saved and loaded continues bit for bit.
TEST(ParallelBond, SavedBondsContinueBitwise)
{
  auto make = [](Simulation &sim) {
    ParallelBond law     = bond_law();
    law.softening_strain = 1e-6; // stretched below, so the saved law's softening acts
    build_chain(sim, 8, law);
    for (std::size_t i = 1; i < sim.spheres().size(); ++i)
      sim.spheres().velocity[i] = {1e-4 * i, 1e-3 * i, 2e-3 * i};
  };
  const std::string path = (std::filesystem::temp_directory_path() / "interlock_bond_state.h5").string();
  Simulation        a(contact_model(), settings(2e-8));
  make(a);
  a.setup();
  a.run_steps(500);
  a.save_state(path);
  a.run_steps(500);

  Simulation b(contact_model(), settings(2e-8));
  b.load_state(path);
  b.run_steps(500);
  std::filesystem::remove(path);
  ASSERT_EQ(a.bonds().size(), b.bonds().size());
  for (std::size_t i = 0; i < a.spheres().size(); ++i)
  {
    EXPECT_EQ(a.spheres().position[i].x, b.spheres().position[i].x);
    EXPECT_EQ(a.spheres().position[i].z, b.spheres().position[i].z);
    EXPECT_EQ(a.spheres().angular_velocity[i].y, b.spheres().angular_velocity[i].y);
  }
  for (std::size_t k = 0; k < a.bonds().size(); ++k)
    EXPECT_EQ(a.bonds().state[k].bending_moment.y, b.bonds().state[k].bending_moment.y);
}

// User errors name the entry.
// The softening extension: F_n = k δ / (1 + δ/(ε_r d₀)) in tension, linear in compression, on
// both parts. Pulled quasi-statically, the force follows the hyperbola to round-off and the
// bond energy equals the work of the force (trapezoids of the imposed motion, error O(h²));
// released from rest at a stretch, the free sphere turns at the stretch where the hyperbola's
// energy equals its kinetic energy at the rest length (solved here by bisection), and kinetic +
// bond energy stay constant.
TEST(ParallelBond, SofteningBondFollowsItsHyperbolaAndConservesEnergy)
{
  ParallelBond law = bond_law();
  law.contact_normal_stiffness = 5e5; // N/m, beside k̄_n A = 2.0e6
  law.softening_strain         = 0.05;
  const BondSection s  = BondSection::of(law.radius_multiplier, radius, radius);
  const double      k  = law.normal_stiffness * s.area + law.contact_normal_stiffness;
  const double      d0 = 2. * radius, l = law.softening_strain * d0;
  {
    // B pulled to 2 ε_r d₀ at constant speed, then pushed back to −0.2 ε_r d₀.
    Pair         p(law, 1e-8);
    const int    n = 20000;
    const double v = 2. * l / (n * 1e-8);
    p.sim.setup();
    double work = 0., worst = 0., f_before = 0.;
    for (int step = 1; step <= n + n / 10 * 11; ++step)
    {
      const bool   out   = step <= n;
      p.sim.spheres().velocity[1] = {out ? v : -v, 0., 0.};
      p.sim.run_steps(1);
      const double delta = p.sim.spheres().position[1].x - d0;
      const double f     = -p.force_on_a().x; // on B, towards A when stretched
      const double exact = delta > 0. ? -k * delta / (1. + delta / l) : -k * delta;
      worst = std::max(worst, std::abs(f - exact) / (k * l));
      work -= 0.5 * (f + f_before) * (out ? v : -v) * 1e-8;
      f_before = f;
    }
    const double delta  = p.sim.spheres().position[1].x - d0;
    const double energy = p.sim.energies().bond_elastic;
    std::printf("softening bond: largest force error %.2g k l; at delta = %.3g l, energy %.6g J, work of the "
                "force %.6g J\n", worst, delta / l, energy, work);
    EXPECT_LT(worst, 1e-9);
    EXPECT_LT(delta, 0.); // ends in compression: both branches were run
    EXPECT_LT(rel(energy, work), 1e-6);
  }
  {
    // A held, B released at the rest length moving outward at v0: it turns where
    // k l² (x − ln(1 + x)) = ½ m v0², x = δ/l.
    Simulation probe(contact_model(), settings(1e-9));
    probe.spheres().add(0, {0., 0., 0.}, radius, density);
    probe.spheres().add(1, {d0, 0., 0.}, radius, density);
    probe.add_bond(0, 1, probe.add_bond_law(law));
    probe.setup();
    Simulation sim(contact_model(), settings(0.01 * probe.critical_time_step()));
    sim.spheres().add(0, {0., 0., 0.}, radius, density);
    sim.spheres().add(1, {d0, 0., 0.}, radius, density);
    sim.spheres().fix(0);
    sim.add_bond(0, 1, sim.add_bond_law(law));
    const double m  = sim.spheres().mass[1];
    const double v0 = std::sqrt(2. * k * l * l * (1.5 - std::log1p(1.5)) / m); // turns near x = 1.5
    sim.spheres().velocity[1] = {v0, 0., 0.};
    sim.setup();
    double lo = 0., hi = 10.;
    for (int i = 0; i < 200; ++i)
    {
      const double x = 0.5 * (lo + hi);
      (k * l * l * (x - std::log1p(x)) < 0.5 * m * v0 * v0 ? lo : hi) = x;
    }
    const double e0 = 0.5 * m * v0 * v0;
    double       x_max = 0., drift = 0.;
    for (int step = 0; step < 100000; ++step)
    {
      sim.run_steps(1);
      x_max = std::max(x_max, (sim.spheres().position[1].x - d0) / l);
      if (step % 100 == 0)
      {
        const EnergyBalance e = sim.energies();
        drift = std::max(drift, std::abs(e.kinetic() + e.bond_elastic - e0) / e0);
      }
    }
    std::printf("softening bond released: turning stretch %.6f l (closed form %.6f), energy drift %.2g\n", x_max,
                lo, drift);
    EXPECT_LT(rel(x_max, lo), 1e-4);
    EXPECT_LT(drift, 1e-4);
  }
}

TEST(ParallelBond, BadParametersAreRejected)
{
  Simulation   sim(contact_model(), settings(1e-7));
  ParallelBond law = bond_law();
  law.radius_multiplier = 0.;
  try
  {
    sim.add_bond_law(law);
    ADD_FAILURE() << "a zero radius multiplier was accepted";
  }
  catch (const std::exception &e)
  {
    EXPECT_NE(std::string(e.what()).find("Bond/Radius multiplier"), std::string::npos);
  }
  law                     = bond_law();
  law.moment_contribution = 1.5;
  EXPECT_THROW(sim.add_bond_law(law), dealii::ExceptionBase);
  law                  = bond_law();
  law.softening_strain = 0.;
  EXPECT_THROW(sim.add_bond_law(law), dealii::ExceptionBase); // softening strain 0: not a law
  law = ParallelBond{};
  EXPECT_THROW(sim.add_bond_law(law), dealii::ExceptionBase); // no stiffness at all
  sim.spheres().add(0, {}, radius, density);
  const std::uint8_t l = sim.add_bond_law(bond_law());
  EXPECT_THROW(sim.add_bond(0, 0, l), dealii::ExceptionBase);
  EXPECT_THROW(sim.add_bond(0, 5, l), dealii::ExceptionBase);
}

// A sphere attached to a wall (a clamp) moves with the wall and the wall carries its reaction:
// A clamped to a wall moving at v towards B (held), bonded: after n steps A has moved v n Δt,
// the wall force is the bond force −k̄_nA δ (1e-9), and the wall's work equals the bond energy
// to O(1/n) (the work is booked with the force of the step before, 2/n).
TEST(ParallelBond, AttachedSphereMovesWithItsWallAndLoadsIt)
{
  const ParallelBond law = bond_law();
  const double       dt = 1e-7, v = 1e-3;
  const int          n  = 100;
  Simulation         sim(contact_model(), settings(dt));
  sim.walls().push_back(floor_wall(-1.));
  sim.walls()[0].velocity = {v, 0., 0.};
  sim.spheres().add(0, {0., 0., 0.}, radius, density);
  sim.spheres().add(1, {2. * radius, 0., 0.}, radius, density);
  sim.spheres().fix(1);
  sim.attach_to_wall(0, 0);
  sim.add_bond(0, 1, sim.add_bond_law(law));
  sim.setup();
  sim.run_steps(n);
  std::size_t a = sim.spheres().global_id[0] == 0 ? 0 : 1;
  const double delta = v * n * dt;
  const double k     = law.normal_stiffness * BondSection::of(law.radius_multiplier, radius, radius).area;
  EXPECT_LT(std::abs(sim.spheres().position[a].x - delta), 1e-12 * radius);
  EXPECT_LT(rel(sim.walls()[0].force.x, -k * delta), 1e-9);
  EXPECT_EQ(sim.walls()[0].force.x, sim.spheres().force[a].x);
  const EnergyBalance e = sim.energies();
  std::printf("clamp on a wall: wall work %.6g J, bond energy %.6g J\n", e.work_by_walls, e.bond_elastic);
  EXPECT_LT(rel(e.work_by_walls, e.bond_elastic), 2. / n);
}

// Bonds enter the contact stress like contacts: a pair stretched by δ in a region of volume V
// holds σ_xx = −F d / V (tension negative, compression positive), F = k̄_n A δ (1e-9).
TEST(ParallelBond, BondForcesEnterTheContactStress)
{
  const ParallelBond law = bond_law();
  Pair               p(law);
  const double       delta = 1e-6;
  const int          n     = 100;
  p.drive({delta / (n * p.dt), 0., 0.}, {}, {}, n);
  p.sim.spheres().velocity[1] = {};
  const Box     region{{-0.01, -0.01, -0.01}, {0.01, 0.01, 0.01}};
  const Tensor3 sigma = contact_stress(p.sim, region);
  const double  F     = law.normal_stiffness * BondSection::of(law.radius_multiplier, radius, radius).area * delta;
  const double  d     = 2. * radius + delta;
  EXPECT_LT(rel(sigma[0][0], -F * d / region.volume()), 1e-9);
  EXPECT_LT(std::abs(sigma[1][1]), 1e-12 * F * d / region.volume());
}
