// Specimen preparation (deposition, compaction to a target porosity, the unreachable case),
// the porosity measure, random orientations, and saved states that continue bit for bit.

#include "test_helpers.h"

#include <dem/format.h>
#include <dem/progress.h>
#include <dem/specimen.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numeric>
#include <random>

#include <unistd.h>

using namespace interlock::dem;
using namespace interlock::dem::testing;

namespace
{
  ClumpBody tetrahedral_grain()
  {
    ClumpShape t;
    t.name = "tetrahedral grain";
    const double a = 0.35;
    t.centres = {{a, a, a}, {a, -a, -a}, {-a, a, -a}, {-a, -a, a}};
    t.radii = {0.5, 0.45, 0.4, 0.5};
    return make_clump_body(t);
  }

  /** @p n grains of 4–6 mm in a 30 mm box: small enough for a test, big enough to pack. */
  SpecimenParameters small_box(const int n = 80)
  {
    SpecimenParameters p;
    p.box_lo = {0., 0., 0.};
    p.box_hi = {0.03, 0.03, 0.03};
    p.shapes = {tetrahedral_grain()};
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> d(0.004, 0.006);
    for (int k = 0; k < n; ++k)
      p.diameters.push_back(d(rng));
    p.generation_height = 0.1;
    p.platen_speed      = 0.1;
    p.rest_criterion    = 1e-5;
    p.max_time          = 2.;
    return p;
  }

  ContactModel grain_contacts()
  {
    return ContactModel::linear(linear_spring(5e4, 2.5e4, 0.5, 0.3), linear_spring(5e4, 2.5e4, 0.3, 0.3));
  }

  SimulationSettings grain_settings()
  {
    SimulationSettings s;
    s.time_step     = 3e-6;
    s.gravity       = {0., 0., -9.81};
    s.local_damping = 0.3;
    return s;
  }

  std::string temporary(const std::string &name)
  {
    return (std::filesystem::temp_directory_path() / (name + std::to_string(::getpid()) + ".h5")).string();
  }
} // namespace

// The porosity measure: a simple-cubic lattice of spheres (diameter d, spacing d) under a
// platen at the lattice top has n = 1 − π/6 exactly.
TEST(Specimen, PlatenPorosityOfACubicLattice)
{
  const double d = 0.004;
  Simulation   sim(grain_contacts(), grain_settings());
  for (const Wall &w : box_walls({0., 0., 0.}, {5 * d, 5 * d, 4 * d}))
    sim.walls().push_back(w);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 4; ++k)
        sim.spheres().add(25 * k + 5 * j + i, {(i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d}, 0.5 * d, 2100.);
  const double n = platen_porosity(sim, {0., 0., 0.}, {5 * d, 5 * d, 4 * d});
  std::printf("cubic lattice porosity %.12f (1 - pi/6 = %.12f)\n", n, 1. - M_PI / 6.);
  EXPECT_NEAR(n, 1. - M_PI / 6., 1e-12);
}

// Coordination counts grains only: three free spheres in a row (2 contacts, Z = 2·2/3) keep
// Z = 4/3 when a fixed sphere (a geogrid held in place during deposition) touches one of them.
TEST(Specimen, CoordinationCountsGrainsOnly)
{
  const double d = 0.004, s = 0.999 * d; // spacing just under a diameter: touching
  Simulation   sim(grain_contacts(), grain_settings());
  for (int i = 0; i < 3; ++i)
    sim.spheres().add(i, {i * s, 0., 0.}, 0.5 * d, 2100.);
  const std::size_t grid = sim.spheres().add(3, {0., 0., -s}, 0.5 * d, 2100.);
  sim.spheres().fix(grid);
  sim.setup();
  EXPECT_EQ(sim.contacts().size(), 3u);
  EXPECT_NEAR(body_coordination_number(sim), 4. / 3., 1e-12);
}

// Uniform random rotations: the rotated z axis is uniform on the sphere — mean 0 and
// ⟨z²⟩ = 1/3 within 4 standard errors of 20,000 samples.
TEST(Specimen, UniformRotationsAreUniform)
{
  std::mt19937_64                        rng(11);
  std::uniform_real_distribution<double> u(0., 1.);
  const int                              n = 20000;
  Vec3                                   mean;
  double                                 zz = 0.;
  for (int k = 0; k < n; ++k)
  {
    const Vec3 e = rotate(uniform_rotation(u(rng), u(rng), u(rng)), {0., 0., 1.});
    mean += (1. / n) * e;
    zz += e.z * e.z / n;
  }
  const double se = std::sqrt(1. / 3. / n);
  std::printf("random rotations: mean axis (%.4f, %.4f, %.4f), <z^2> = %.4f\n", mean.x, mean.y, mean.z, zz);
  EXPECT_LT(norm(mean), 4. * se * std::sqrt(3.));
  EXPECT_NEAR(zz, 1. / 3., 4. * std::sqrt(4. / 45. / n));
}

// Deposition then compaction to a target 0.02 below the as-deposited porosity: the platen
// stops at the target, the grains settle a little more once their friction is restored and
// the platen follows them until it carries them again — so the porosity ends at or below the
// target, by at most 0.01 here. Then the same specimen, continued from a saved state, follows
// the same trajectory bit for bit.
TEST(Specimen, CompactsToTargetAndSavedStateContinuesBitwise)
{
  SpecimenReport loose;
  prepare_specimen(small_box(), grain_contacts(), grain_settings(), loose);
  std::printf("as deposited:\n%s", loose.summary().c_str());
  EXPECT_EQ(loose.n_grains, 80u);
  EXPECT_GT(loose.coordination_number, 2.);

  SpecimenParameters p = small_box();
  p.target_porosity    = loose.porosity - 0.02;
  SpecimenReport dense;
  auto           sim = prepare_specimen(p, grain_contacts(), grain_settings(), dense);
  std::printf("compacted to %.4f:\n%s", p.target_porosity, dense.summary().c_str());
  EXPECT_LE(dense.porosity, p.target_porosity);
  EXPECT_GT(dense.porosity, p.target_porosity - 0.01);
  // The same deposit (same seed) before compaction: the platen just above it, a little
  // looser than the as-deposited specimen pressed to contact.
  EXPECT_GE(dense.deposited_porosity, loose.porosity - 1e-3);
  EXPECT_GT(dense.deposited_porosity, p.target_porosity);
  EXPECT_GT(dense.platen_stress, 0.);
  EXPECT_NEAR(dense.dry_unit_weight, (1. - dense.porosity) * 2100. * 9.81, 1e-9 * dense.dry_unit_weight);

  // Save, continue 3000 steps; load the save into a fresh simulation, continue the same.
  const std::string file = temporary("interlock_specimen_");
  sim->save_state(file);
  sim->walls()[5].velocity = {0., 0., -0.01}; // load it a little, so that things move
  sim->run_steps(3000);
  Simulation again(grain_contacts(), grain_settings());
  again.load_state(file);
  again.walls()[5].velocity = {0., 0., -0.01};
  again.run_steps(3000);
  std::filesystem::remove(file);
  ASSERT_EQ(again.spheres().size(), sim->spheres().size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < sim->spheres().size(); ++i)
  {
    const Vec3 a = sim->spheres().position[i], b = again.spheres().position[i];
    differ += !(a.x == b.x && a.y == b.y && a.z == b.z);
  }
  std::printf("continued from the saved state: %zu of %zu positions differ; platen force %.9g vs %.9g N\n",
              differ, sim->spheres().size(), sim->walls()[5].force.z, again.walls()[5].force.z);
  EXPECT_EQ(differ, 0u);
  EXPECT_EQ(sim->walls()[5].force.z, again.walls()[5].force.z);
  EXPECT_EQ(sim->energies().total(), again.energies().total());
}

// Obstacles are placed as the lab places a geogrid: on the layer of grains below them. 240
// grains of 4–6 mm in a 30 × 30 × 45 mm box (as deposited ≈ 43 mm high) and a 4 × 4 net of
// fixed 1.5 mm spheres at mid-height: the obstacles keep ids 0 … 15 and do not move; no grain ends
// inside one (overlap below 1 % of its radius: the grains' weight presses ~1e-7 m); about half
// of the grains (by the mass share of the level, the net's underside, about 1/2) lie below the
// net, and the lower layer was deposited, struck off and tamped before the net existed, so none
// of its grains were shadowed by it.
TEST(Specimen, ObstaclesArePlacedOnTheLayerBelowThem)
{
  SpecimenParameters p = small_box(240);
  p.generation_height  = 0.3; // three times the 80 grains' region
  p.box_hi.z           = 0.045;
  const double       z_net = 0.0225, r_net = 0.00075;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
    {
      p.obstacle_centre.push_back({0.00375 + 0.0075 * i, 0.00375 + 0.0075 * j, z_net});
      p.obstacle_radius.push_back(r_net);
    }
  SpecimenReport report;
  const auto     sim = prepare_specimen(p, grain_contacts(), grain_settings(), report);
  std::printf("layered:\n%s", report.summary().c_str());
  EXPECT_TRUE(report.layered);
  EXPECT_EQ(report.n_grains, 240u);

  const SphereSet &s = sim->spheres();
  std::size_t      fixed = 0;
  double           worst = 0.;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.motion[i] == SphereSet::Motion::fixed)
    {
      ++fixed;
      ASSERT_LT(s.global_id[i], p.obstacle_centre.size());
      EXPECT_EQ(norm(s.position[i] - p.obstacle_centre[s.global_id[i]]), 0.);
    }
    else
      for (std::size_t k = 0; k < p.obstacle_centre.size(); ++k)
        worst = std::max(worst, s.radius[i] + r_net - norm(s.position[i] - p.obstacle_centre[k]));
  EXPECT_EQ(fixed, p.obstacle_centre.size());
  std::printf("deepest grain overlap with the net %.3g m\n", worst);
  EXPECT_LT(worst, 0.01 * r_net);

  std::size_t below = 0;
  for (std::size_t k = 0; k < sim->clumps().size(); ++k)
    below += sim->clumps().position[k].z < z_net;
  std::printf("%zu of %zu grains below the net, %zu moved up\n", below, sim->clumps().size(), report.n_moved_up);
  EXPECT_GT(below, 0.35 * 240);
  EXPECT_LT(below, 0.65 * 240);

  // The grading is kept: the grains moved up keep their own sizes.
  std::vector<double> made, asked = p.diameters;
  for (std::size_t k = 0; k < sim->clumps().size(); ++k)
    made.push_back(sim->clump_bodies()[sim->clumps().shape[k]].equivalent_diameter());
  std::sort(made.begin(), made.end());
  std::sort(asked.begin(), asked.end());
  ASSERT_EQ(made.size(), asked.size());
  for (std::size_t k = 0; k < made.size(); ++k)
    EXPECT_NEAR(made[k], asked[k], 1e-12 * asked[k]) << "grain " << k;
}

// The lower layer of a two-layer preparation is struck off and tamped level, as the lab fills
// the lower half of a shear box flush with its top. 240 grains of 4–6 mm, 30 × 30 × 45 mm box,
// level at mid-height. The tamper reaches the level; the lower layer's grains are those copied
// first (the lowest ids): none reaches above the level by more than the tolerance of the
// preparation (0.1 d̄: the tamper's overshoot and the soft layer's rebound when it is lifted,
// measured 0.05 d̄ here at k = 5e4 N/m); the mass below the level is its share, 1/2. The
// surface the lower grains form, sampled on a 15 × 15 grid, is printed (4-sphere grains: one
// member touches the tamper, the others lie lower).
TEST(Specimen, LowerLayerIsStruckOffAndTampedLevel)
{
  SpecimenParameters p = small_box(240);
  p.generation_height  = 0.3;
  p.box_hi.z           = 0.045;
  const double level   = 0.0225;
  p.layer_top          = level;
  SpecimenReport report;
  const auto     sim = prepare_specimen(p, grain_contacts(), grain_settings(), report);
  std::printf("%s", report.summary().c_str());
  EXPECT_TRUE(report.layered);
  EXPECT_EQ(report.n_grains, 240u);
  EXPECT_GT(report.n_struck_off, 0u);
  EXPECT_NEAR(report.tamped_to, level, 1e-4) << "the tamper stalled above the level";

  const ClumpSet  &c = sim->clumps();
  const SphereSet &s = sim->spheres();
  std::vector<std::size_t> by_id(c.size());
  std::iota(by_id.begin(), by_id.end(), 0);
  const auto first_id = [&](const std::size_t k) {
    std::uint64_t id = ~std::uint64_t{0};
    for (std::uint32_t m = c.member_offset[k]; m < c.member_offset[k + 1]; ++m)
      id = std::min<std::uint64_t>(id, s.global_id[c.member[m]]);
    return id;
  };
  std::sort(by_id.begin(), by_id.end(), [&](auto a, auto b) { return first_id(a) < first_id(b); });
  ASSERT_GT(report.n_lower, 0u);
  by_id.resize(report.n_lower);
  const double d_mean = std::accumulate(p.diameters.begin(), p.diameters.end(), 0.) / p.diameters.size();

  double top = 0., mass_below = 0., mass = 0.;
  for (std::size_t k = 0; k < c.size(); ++k)
    (c.position[k].z < level ? mass_below : mass) += c.mass[k];
  mass += mass_below;
  for (const std::size_t k : by_id)
    for (std::uint32_t m = c.member_offset[k]; m < c.member_offset[k + 1]; ++m)
      top = std::max(top, s.position[c.member[m]].z + s.radius[c.member[m]]);
  std::printf("lower layer: %zu grains, highest point %.3f mm (level %.3f mm); %.3f of the mass below the level\n",
              by_id.size(), 1e3 * top, 1e3 * level, mass_below / mass);
  EXPECT_LT(top, level + 0.1 * d_mean);
  EXPECT_NEAR(mass_below / mass, 0.5, 0.1);

  // The surface of the lower layer: the highest point of its spheres above each sample point.
  double sum = 0., sum2 = 0.;
  int    n   = 0;
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 15; ++j)
    {
      const double x = 0.003 + 0.024 * (i + 0.5) / 15., y = 0.003 + 0.024 * (j + 0.5) / 15.;
      double       z = 0.;
      for (const std::size_t k : by_id)
        for (std::uint32_t m = c.member_offset[k]; m < c.member_offset[k + 1]; ++m)
        {
          const std::uint32_t q  = c.member[m];
          const double        r2 = s.radius[q] * s.radius[q] - std::pow(s.position[q].x - x, 2) -
                                   std::pow(s.position[q].y - y, 2);
          if (r2 > 0.)
            z = std::max(z, s.position[q].z + std::sqrt(r2));
        }
      sum += level - z, sum2 += std::pow(level - z, 2), ++n;
    }
  const double depth = sum / n, rms = std::sqrt(std::max(0., sum2 / n - depth * depth));
  std::printf("surface below the level: mean %.3f d, rms %.3f d\n", depth / d_mean, rms / d_mean);
}

// A study's specimens share one lower layer (SpecimenReport::lower_layer): built on the layer
// of an earlier preparation, the specimen is the one a fresh preparation gives, bit for bit;
// a layer prepared for other grains is refused with a message.
TEST(Specimen, ReusedLowerLayerGivesTheSameSpecimen)
{
  SpecimenParameters p = small_box(120);
  p.layer_top          = 0.012;
  SpecimenReport first, second;
  const auto     a = prepare_specimen(p, grain_contacts(), grain_settings(), first);
  ASSERT_TRUE(first.lower_layer);
  SpecimenParameters q = p;
  q.lower_layer        = first.lower_layer;
  const auto b         = prepare_specimen(q, grain_contacts(), grain_settings(), second);
  EXPECT_EQ(second.lower_layer, first.lower_layer);
  EXPECT_EQ(second.n_lower, first.n_lower);
  ASSERT_EQ(b->clumps().size(), a->clumps().size());
  for (std::size_t k = 0; k < a->clumps().size(); ++k)
    for (int d = 0; d < 3; ++d)
      ASSERT_EQ(b->clumps().position[k][d], a->clumps().position[k][d]) << "grain " << k;

  SpecimenParameters other = q;
  other.diameters[0] *= 1.01;
  try
  {
    SpecimenReport r;
    prepare_specimen(other, grain_contacts(), grain_settings(), r);
    FAIL() << "a lower layer of other grains was used";
  }
  catch (const std::exception &e)
  {
    EXPECT_NE(std::string(e.what()).find("prepared for other grains"), std::string::npos) << e.what();
  }
}

// A target denser than the grains allow stops with a message that says so and what was reached.
TEST(Specimen, UnreachableTargetIsReported)
{
  SpecimenParameters p = small_box(30);
  p.target_porosity    = 0.05;
  p.max_platen_stress  = 500.;
  SpecimenReport report;
  try
  {
    prepare_specimen(p, grain_contacts(), grain_settings(), report);
    FAIL() << "an unreachable porosity was reached";
  }
  catch (const std::exception &e)
  {
    const std::string what = e.what();
    EXPECT_NE(what.find("Specimen/Target porosity = 0.05 is unreachable"), std::string::npos) << what;
  }
}

// A generation region the grains' bounding spheres would fill beyond random placement's jamming
// limit is refused before any grain is placed, naming the entry and the height that gives a 30 %
// fill; at that height the same grains are generated (fill 30 % exactly: one layer, so the
// region is the Generation height high) and the preparation finishes.
TEST(Specimen, TooLowAGenerationRegionIsRefusedWithTheHeightThatFits)
{
  SpecimenParameters p = small_box(80);
  p.generation_height  = 0.006;
  SpecimenReport report;
  double         suggested = 0.;
  try
  {
    prepare_specimen(p, grain_contacts(), grain_settings(), report);
    FAIL() << "80 grains were generated in a 6 mm high region";
  }
  catch (const std::exception &e)
  {
    // deal.II wraps the message: compare with its line breaks and indentation folded.
    std::string what;
    for (const char c : user_message(e))
      if (!(std::isspace(static_cast<unsigned char>(c)) && !what.empty() && what.back() == ' '))
        what += std::isspace(static_cast<unsigned char>(c)) ? ' ' : c;
    const std::string key = "Set Specimen/Generation height to ";
    EXPECT_NE(what.find("Specimen/Generation height = 0.006 m"), std::string::npos) << what;
    EXPECT_NE(what.find("random placement jams"), std::string::npos) << what;
    const std::size_t at = what.find(key);
    ASSERT_NE(at, std::string::npos) << what;
    suggested = std::stod(what.substr(at + key.size()));
  }
  EXPECT_GT(suggested, p.generation_height);
  p.generation_height = suggested;
  std::vector<std::string> lines;
  prepare_specimen(p, grain_contacts(), grain_settings(), report, [&](const std::string &l) { lines.push_back(l); });
  EXPECT_EQ(report.n_grains, 80u);
  const auto generating = std::find_if(lines.begin(), lines.end(), [](const std::string &l) {
    return l.find("generating 80 grains") != std::string::npos;
  });
  ASSERT_NE(generating, lines.end());
  // The suggestion is printed to three digits: the fill at that height within 1 %.
  const std::size_t fill_at = generating->find("fill ");
  ASSERT_NE(fill_at, std::string::npos) << *generating;
  EXPECT_NEAR(std::stod(generating->substr(fill_at + 5)), 30., 0.3) << *generating;
}

// The progress of a phase without a known end (PhaseProgress), on a wall clock running 600 times
// slower than the simulation (a line every 60 s for 0.1 s simulated): a deposit's kinetic energy
// decaying as E = exp(−t / 0.05 s) J comes down to 1e-6 J at t = 0.05 ln(1e6) s, so at t = 0.3 s
// the ETA, from two lines' decay rate, is 600 × 0.05 (ln 1e6 − 6) = 234.5 s of wall time; a
// platen with 0.1 s of travel left needs 60 s; a settling already at rest but with 0.05 s of its
// minimum time left, 30 s. No ETA on the first line of a phase (no rates yet), while the energy
// rises, or where the phase cannot tell (infinity).
TEST(Specimen, PhaseProgressEstimatesTheTimeLeft)
{
  std::vector<std::string> lines;
  PhaseProgress            progress([&](const std::string &l) { lines.push_back(l); }, "specimen", 30.);
  const auto eta = [&](const std::size_t k) { // in seconds; -1 where none is printed
    const std::size_t at = lines.at(k).find("ETA ~");
    if (at == std::string::npos)
      return -1.;
    std::size_t used = 0;
    const double x   = std::stod(lines[k].substr(at + 5), &used);
    return lines[k].compare(at + 5 + used, 4, " min") == 0 ? 60. * x : x;
  };
  const auto   energy = [](const double t) { return std::exp(-t / 0.05); };
  const double inf    = std::numeric_limits<double>::infinity();

  EXPECT_FALSE(progress.due(29.));
  ASSERT_TRUE(progress.due(30.));
  progress.report(60., "deposition", 0.1, 1000, 0.1 * energy(0.1), 1e-6, 0., true); // still falling
  EXPECT_FALSE(progress.due(89.));
  progress.report(120., "deposition", 0.2, 2000, energy(0.2), 1e-6, 0., true);        // rising
  progress.report(180., "deposition", 0.3, 3000, energy(0.3), 1e-6, 0., true);        // decaying
  progress.report(240., "compaction", 0.4, 4000, 1e-3, 1e-6, 0.1, false);             // a new phase
  progress.report(300., "compaction", 0.5, 5000, 1e-3, 1e-6, 0.1, false);
  progress.report(360., "compaction", 0.6, 6000, 1e-3, 1e-6, inf, false);             // no target
  progress.report(420., "settling", 0.7, 7000, 1e-7, 1e-6, 0.05, true);
  progress.report(480., "settling", 0.8, 8000, 1e-7, 1e-6, 0.05, true);               // at rest
  ASSERT_EQ(lines.size(), 8u);
  EXPECT_LT(eta(0), 0.) << lines[0];
  EXPECT_LT(eta(1), 0.) << lines[1];
  EXPECT_NEAR(eta(2), 600. * 0.05 * (std::log(1e6) - 6.), 3.) << lines[2]; // printed to 0.1 min
  EXPECT_NE(lines[2].find("17 steps/s"), std::string::npos) << lines[2];   // 1000 steps in 60 s
  EXPECT_NE(lines[2].find("specimen: deposition: t = 0.300 s simulated"), std::string::npos) << lines[2];
  EXPECT_LT(eta(3), 0.) << lines[3];
  EXPECT_NEAR(eta(4), 60., 0.5) << lines[4];
  EXPECT_LT(eta(5), 0.) << lines[5];
  EXPECT_NEAR(eta(7), 30., 0.5) << lines[7];
}

// A target looser than the deposit: the platen cannot loosen it, so the preparation warns and
// the porosity stays the deposit's, below the target.
TEST(Specimen, DepositDenserThanTargetIsWarned)
{
  SpecimenParameters p = small_box(30);
  p.target_porosity    = 0.9;
  SpecimenReport           report;
  std::vector<std::string> lines;
  prepare_specimen(p, grain_contacts(), grain_settings(), report,
                   [&](const std::string &line) { lines.push_back(line); });
  bool warned = false;
  for (const std::string &l : lines)
    warned = warned || l.find("warning: the deposit is already denser") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_LT(report.deposited_porosity, 0.9);
  EXPECT_LE(report.porosity, report.deposited_porosity + 1e-12);
}

// A looser deposit at a higher deposition friction, compacted at a lower compaction friction to
// the porosity the low-friction deposit had: the same grains (same seed) deposited at μ = 0.6
// stand looser than at 0.1 (by more than the 0.005 the compaction may overshoot), the platen
// reaches the low-friction porosity at μ = 0.1 and stops there (within 0.01, as above), so that
// specimens of different deposits can share one porosity. A negative friction is refused by name.
TEST(Specimen, LooserDepositIsCompactedAtTheCompactionFriction)
{
  SpecimenReport dense;
  prepare_specimen(small_box(), grain_contacts(), grain_settings(), dense);

  SpecimenParameters p  = small_box();
  p.deposition_friction = 0.6;
  p.compaction_friction = 0.1;
  p.target_porosity     = dense.porosity;
  SpecimenReport loose;
  prepare_specimen(p, grain_contacts(), grain_settings(), loose);
  std::printf("deposited at mu 0.1: n = %.4f; at mu 0.6: n = %.4f, compacted at mu 0.1 to %.4f\n",
              dense.deposited_porosity, loose.deposited_porosity, loose.porosity);
  EXPECT_GT(loose.deposited_porosity, dense.deposited_porosity + 0.005);
  EXPECT_LE(loose.porosity, p.target_porosity);
  EXPECT_GT(loose.porosity, p.target_porosity - 0.01);

  p.compaction_friction = -0.1;
  try
  {
    prepare_specimen(p, grain_contacts(), grain_settings(), loose);
    FAIL() << "a negative compaction friction was accepted";
  }
  catch (const std::exception &e)
  {
    EXPECT_NE(std::string(e.what()).find("Specimen/Compaction friction must be >= 0"), std::string::npos) << e.what();
  }
}

// Bad input: a missing file and a file that is not a saved state are named in the error.
TEST(Specimen, LoadingABadFileNamesIt)
{
  Simulation sim(grain_contacts(), grain_settings());
  try
  {
    sim.load_state("/nonexistent/specimen.h5");
    FAIL();
  }
  catch (const std::exception &e)
  {
    EXPECT_NE(std::string(e.what()).find("Cannot open the saved state '/nonexistent/specimen.h5'"), std::string::npos)
      << e.what();
  }
}
