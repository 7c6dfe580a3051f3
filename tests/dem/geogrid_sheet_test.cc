// In-plane stiffness of bonded geogrid sheets against lattice closed forms: a biaxial sheet
// pulled along MD is its rib lines in parallel, each a series of ribs; a triaxial sheet is a
// triangular truss, E_2D = 2 k_rib / √3 with ν = 1/3, isotropic (checked at 0°, 30°, 60°, 90°).
// Also: a TG1 sheet at rest stays at rest (no contacts between its spheres at bonding).

#include "test_helpers.h"

#include <dem/geogrid_model.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <algorithm>
#include <map>
#include <set>

using namespace interlock::dem;
using namespace interlock::dem::testing;

namespace
{
  ParallelBond rib_law()
  {
    ParallelBond b;
    b.radius_multiplier = 1.;
    b.normal_stiffness  = 1e12; // Pa/m
    b.shear_stiffness   = 4e11;
    return b;
  }

  ContactModel grid_contacts() { return ContactModel::linear(linear_spring(1e5, 5e4, 0.5), linear_spring(1e5, 5e4, 0.5)); }

  /** A simulation of @p sheet with law rib_law(), local damping for quasi-static loading. */
  struct Sheet
  {
    SimulationSettings settings;
    Simulation         sim;
    PlacedGeogrid      placed;

    Sheet(const GeogridSheet &sheet, const double dt)
      : settings(interlock::dem::testing::settings(dt))
      , sim(grid_contacts(), with_damping(settings))
    {
      placed = add_geogrid(sim, sheet, 800., sim.add_bond_law(rib_law()), 0, 0);
    }
    static SimulationSettings with_damping(SimulationSettings s)
    {
      s.local_damping    = 0.7;
      s.time_step_safety = 0.3;
      return s;
    }
  };

  /** The critical step of @p sheet with rib_law(). */
  double critical_step(const GeogridSheet &sheet)
  {
    Simulation probe(grid_contacts(), settings(1e-12));
    add_geogrid(probe, sheet, 800., probe.add_bond_law(rib_law()), 0, 0);
    probe.setup();
    return probe.critical_time_step();
  }

  /** Run until the bond energy changes by less than 1e-7 relative per 2000 steps. */
  void relax(Simulation &sim)
  {
    double before = -1.;
    for (int k = 0; k < 200; ++k)
    {
      sim.run_steps(2000);
      const double now = sim.energies().bond_elastic;
      if (std::abs(now - before) <= 1e-7 * now)
        return;
      before = now;
    }
    ADD_FAILURE() << "the sheet did not come to rest";
  }
} // namespace

// BG1 (SS20-like), 5 × 3 nodes, pulled along MD by its right column of nodes (and the ribs on
// it), the left column held. Biaxial lattice: ν = 0, the columns move rigidly and the XMD ribs
// carry nothing, so K = Σ_lines 1/Σ_ribs (1/k_rib) exactly in the linear limit. 5 %: the issue's
// bound; the strain (1e-4) leaves second-order terms at 1e-4 of that.
TEST(GeogridSheet, BiaxialStiffnessIsItsRibLines)
{
  const GeogridGeometry g = geogrid_preset("BG1");
  const double          p = g.pitch_md();
  const GeogridSheet    sheet = build_geogrid_sheet(g, 0., 4. * p, 0., 2. * g.pitch_xmd(), 0.);
  ASSERT_EQ(sheet.n_junctions(), 15u);
  const double dt = 0.25 * critical_step(sheet);
  Sheet        s(sheet, dt);

  // Clamps: the spheres on the first and last node columns.
  double x_min = 1e9, x_max = -1e9;
  for (const Vec3 &c : sheet.centre)
  {
    x_min = std::min(x_min, c.x);
    x_max = std::max(x_max, c.x);
  }
  const double strain = 1e-4, length = x_max - x_min;
  const int    n_pull = 4000;
  const double v      = strain * length / (n_pull * dt);
  std::set<std::uint64_t> pulled;
  for (std::size_t i = 0; i < sheet.n_spheres(); ++i)
    if (std::abs(sheet.centre[i].x - x_min) < 1e-9)
      s.sim.spheres().fix(s.placed.first_sphere + i);
    else if (std::abs(sheet.centre[i].x - x_max) < 1e-9)
    {
      s.sim.spheres().fix(s.placed.first_sphere + i, {v, 0., 0.});
      pulled.insert(s.sim.spheres().global_id[s.placed.first_sphere + i]);
    }
  s.sim.setup();
  s.sim.run_steps(n_pull);
  for (std::size_t i = 0; i < s.sim.spheres().size(); ++i)
    if (pulled.count(s.sim.spheres().global_id[i]))
      s.sim.spheres().velocity[i] = {};
  relax(s.sim);

  double force = 0.;
  for (std::size_t i = 0; i < s.sim.spheres().size(); ++i)
    if (pulled.count(s.sim.spheres().global_id[i]))
      force -= s.sim.spheres().force[i].x;
  // Expected: MD ribs (direction x) in lines of equal y.
  std::map<long, double> line_compliance;
  for (std::uint32_t r = 0; r < sheet.n_ribs(); ++r)
    if (std::abs(sheet.ribs[r].direction.x) > 0.5)
      line_compliance[std::lround(sheet.centre[sheet.ribs[r].node_a].y * 1e6)] +=
        1. / rib_axial_stiffness(sheet, r, rib_law());
  double k_expected = 0.;
  for (const auto &[y, c] : line_compliance)
    k_expected += 1. / c;
  const double k = force / (strain * length);
  std::printf("biaxial BG1 sheet: K = %.5g N/m, rib lines %.5g N/m (%.3f %%), %zu lines\n", k, k_expected,
              100. * (k / k_expected - 1.), line_compliance.size());
  EXPECT_EQ(line_compliance.size(), 3u);
  EXPECT_LT(rel(k, k_expected), 0.05);
}

// TG1 (TX160-like) under uniaxial stress at angle θ to a rib family: the boundary junctions
// (within 1.1 pitch of the rectangle's edge, so that every free junction has its six ribs)
// move with the affine field ε = e R diag(1, −1/3) Rᵀ (ν = 1/3 of the triangular truss);
// everything else relaxes (held rib spheres could not turn with their ribs, and their shear
// springs would add ≈ 13 % per rib). E_2D = (2 k_rib/√3) U/U_truss from the stored bond energy
// U against the affine pin-jointed truss of the same ribs (a finite sheet holds its rib
// families in unequal numbers, 46/42/42 here, which would bias a per-area modulus by up to
// 6 %). 5 %: the bound; rib bending and the junctions' frame action are what the
// relaxed sheet may add or release.
TEST(GeogridSheet, TriaxialIsAnIsotropicTriangularTruss)
{
  const GeogridGeometry g = geogrid_preset("TG1");
  const double          p = g.pitch;
  const double          w = 7. * p, h = 6. * p;
  std::vector<double>   moduli;
  for (const double degrees : {0., 30., 60., 90.})
  {
    const GeogridSheet sheet = build_geogrid_sheet(g, -0.5 * w, 0.5 * w, -0.5 * h, 0.5 * h, 0., 1.1 * p,
                                                   degrees * M_PI / 180.);
    const double dt = 0.25 * critical_step(sheet);
    Sheet        s(sheet, dt);
    const double e = 1e-4;
    const int    n_pull = 4000;
    const double rate   = e / (n_pull * dt);
    for (std::size_t i = 0; i < sheet.n_spheres(); ++i)
      if (sheet.on_edge[i] && sheet.role[i] == GeogridSheet::Role::junction)
      {
        const Vec3 &c = sheet.centre[i];
        s.sim.spheres().fix(s.placed.first_sphere + i, {rate * c.x, -rate / 3. * c.y, 0.});
      }
    s.sim.setup();
    s.sim.run_steps(n_pull);
    for (std::size_t i = 0; i < s.sim.spheres().size(); ++i)
      if (s.sim.spheres().motion[i] == SphereSet::Motion::fixed)
        s.sim.spheres().velocity[i] = {};
    relax(s.sim);

    // The affine truss with this sheet's ribs: U = ½ k_rib p² e² Σ_ribs (n·ε̂·n)². An infinite
    // sheet has its three families in equal numbers, Σ over a node cell's three ribs of
    // (n·ε̂·n)² = 1 at any θ, and U/A = ½ (2 k_rib/√3) e²: the truss modulus, isotropic.
    int    count[3] = {0, 0, 0};
    double sum      = 0.;
    for (const GeogridSheet::Rib &r : sheet.ribs)
    {
      const double a = std::atan2(r.direction.y, r.direction.x);
      const double c = std::cos(a), sn = std::sin(a);
      sum += (c * c - sn * sn / 3.) * (c * c - sn * sn / 3.);
      ++count[std::lround(std::fmod(a * 180. / M_PI - degrees + 360., 180.) / 60.) % 3];
    }
    const double k_rib      = rib_axial_stiffness(sheet, 0, rib_law());
    const double u_truss    = 0.5 * k_rib * p * p * e * e * sum;
    const double E_expected = 2. * k_rib / std::sqrt(3.);
    const double E          = E_expected * s.sim.energies().bond_elastic / u_truss;
    std::printf("triaxial TG1 sheet at %2.0f deg: E_2D = %.5g N/m, truss %.5g N/m (%+.2f %%), ribs per family "
                "%d/%d/%d\n",
                degrees, E, E_expected, 100. * (E / E_expected - 1.), count[0], count[1], count[2]);
    EXPECT_LT(rel(E, E_expected), 0.05);
    moduli.push_back(E);
  }
  const auto [lo, hi] = std::minmax_element(moduli.begin(), moduli.end());
  std::printf("near-isotropy: max/min over 0, 30, 60, 90 deg = %.4f\n", *hi / *lo);
  EXPECT_LT(*hi / *lo, 1.05);
}

// Bonded at its built geometry, a sheet without load stays exactly as built: no bond is
// stretched and no pair of its spheres is in contact (rib spheres of different ribs do not
// touch near the junctions).
TEST(GeogridSheet, SheetAtRestStaysAtRest)
{
  for (const char *name : {"BG1", "BG2", "TG1"})
  {
    const GeogridGeometry g     = geogrid_preset(name);
    const GeogridSheet    sheet = build_geogrid_sheet(g, 0., 0.12, 0., 0.12, 0.);
    Sheet                 s(sheet, 0.25 * critical_step(sheet));
    s.sim.setup();
    s.sim.run_steps(200);
    EXPECT_EQ(s.sim.contacts().size(), 0u) << name;
    EXPECT_EQ(s.sim.energies().kinetic(), 0.) << name;
    EXPECT_EQ(s.sim.energies().bond_elastic, 0.) << name;
  }
}
