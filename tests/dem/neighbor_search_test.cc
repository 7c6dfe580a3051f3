// The hierarchical neighbour grid finds exactly the pairs a brute-force search finds, for wide
// size ratios, and contact history survives rebuilds and re-sorting.

#include "test_helpers.h"

#include <dem/granular_box.h>
#include <dem/neighbor_search.h>
#include <dem/particle_io.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <set>

#include <unistd.h>

using namespace interlock::dem;
using namespace interlock::dem::testing;

namespace
{
  std::set<std::pair<std::uint32_t, std::uint32_t>> brute_force(const std::vector<Vec3> &x,
                                                                const std::vector<double> &r,
                                                                const double skin)
  {
    std::set<std::pair<std::uint32_t, std::uint32_t>> pairs;
    for (std::uint32_t i = 0; i < x.size(); ++i)
      for (std::uint32_t j = i + 1; j < x.size(); ++j)
        if (norm(x[i] - x[j]) < r[i] + r[j] + skin)
          pairs.emplace(i, j);
    return pairs;
  }

  /** 300 spheres (r 2–4 mm) poured into a 50 mm box with the workload's springs: falls into a
   * heap with many sticking contacts (the history and adaptive-skin tests). */
  GranularBoxParameters heap_parameters()
  {
    GranularBoxParameters p;
    p.simulation.time_step = 1e-6;
    p.contact.law          = "linear";
    p.contact.sphere       = {4.82e5, 2.41e5, 0., 0., 0.5, 0.5};
    p.contact.wall         = {4.82e5, 2.41e5, 0., 0., 0.5, 0.5};
    p.particles.source     = "random";
    p.particles.count      = 300;
    p.particles.radius_min = 0.002;
    p.particles.radius_max = 0.004;
    p.particles.region     = {{0., 0., 0.}, {0.05, 0.05, 0.12}};
    p.walls.box            = {{0., 0., 0.}, {0.05, 0.05, 0.12}};
    return p;
  }
} // namespace

// d_max/d_min = 1 (one level), 10 and 25 (the capping PSD 0.75–19 mm): same pair set as a
// brute-force O(N²) search, each pair once.
TEST(NeighborSearch, MatchesBruteForceForWideSizeRatios)
{
  for (const double ratio : {1., 10., 25.})
  {
    std::mt19937_64                        rng(5);
    std::uniform_real_distribution<double> u(0., 1.);
    std::vector<Vec3>                      x;
    std::vector<double>                    r;
    const double                           r_min = 0.4e-3;
    for (int k = 0; k < 1500; ++k)
    {
      // Sizes log-uniform, positions dense enough that many pairs exist.
      r.push_back(r_min * std::pow(ratio, u(rng)));
      x.push_back({0.03 * u(rng), 0.03 * u(rng), 0.03 * u(rng)});
    }
    const double   skin = 0.5 * r_min;
    NeighborSearch search;
    search.bin(x, r, skin);
    NeighborSearch::PairRows rows;
    search.find_pairs(x, r, rows);

    std::set<std::pair<std::uint32_t, std::uint32_t>> found;
    std::size_t                                       listed = 0;
    for (std::uint32_t i = 0; i < x.size(); ++i)
      for (std::uint32_t p = rows.offset[i]; p < rows.offset[i + 1]; ++p, ++listed)
        found.emplace(std::min(i, rows.partner[p]), std::max(i, rows.partner[p]));
    const auto expected = brute_force(x, r, skin);
    std::printf("size ratio %4.0f: %u levels, %zu pairs (brute force %zu)\n", ratio, search.n_levels(),
                found.size(), expected.size());
    EXPECT_EQ(listed, found.size()) << "a pair was listed twice";
    EXPECT_EQ(found, expected);
  }
}

// Tangential springs are keyed to sphere identity: a forced rebuild (which re-sorts the spheres
// and renumbers local indices) hands every active contact's history over unchanged.
TEST(NeighborSearch, ContactHistorySurvivesRebuildAndResort)
{
  auto sim = build_granular_box(heap_parameters(), "");
  sim->set_sort_for_locality(false); // keep the generation order (by size, random in space)
  sim->setup();
  sim->run_steps(250000); // fallen into a heap with many sticking contacts

  auto snapshot = [&]() {
    std::map<std::pair<std::uint64_t, std::uint64_t>, Vec3> xi;
    const auto &gid = sim->spheres().global_id;
    for (const ContactRecord &c : sim->contacts())
    {
      if (c.is_wall)
        xi[{gid[c.sphere], ~std::uint64_t(c.other)}] = c.tangential_displacement;
      else if (gid[c.sphere] < gid[c.other])
        xi[{gid[c.sphere], gid[c.other]}] = c.tangential_displacement;
      else
        xi[{gid[c.other], gid[c.sphere]}] = -c.tangential_displacement;
    }
    return xi;
  };
  const auto before = snapshot();
  // Sorting by cell now renumbers nearly every sphere.
  const std::vector<std::uint64_t> ids_before = sim->spheres().global_id;
  sim->set_sort_for_locality(true);
  sim->rebuild_now();
  const auto  after    = snapshot();
  std::size_t moved    = 0;
  for (std::size_t k = 0; k < ids_before.size(); ++k)
    moved += ids_before[k] != sim->spheres().global_id[k] ? 1 : 0;
  std::printf("rebuild renumbered %zu of %zu spheres\n", moved, ids_before.size());
  EXPECT_GT(moved, ids_before.size() / 2);

  std::size_t nonzero = 0;
  for (const auto &[key, xi] : before)
    nonzero += norm(xi) > 0. ? 1 : 0;
  std::printf("history hand-over: %zu contacts, %zu with a tangential spring\n", before.size(), nonzero);
  EXPECT_GT(nonzero, 100u);
  ASSERT_EQ(before.size(), after.size());
  for (const auto &[key, xi] : before)
  {
    ASSERT_TRUE(after.count(key));
    EXPECT_EQ(norm(after.at(key) - xi), 0.);
  }
}

// The adaptive skin (SimulationSettings::adaptive_skin) only changes how many candidates the
// lists carry, never which spheres touch: a settled heap continued from one saved state with
// the full skin and with the adaptive one keeps the same contacts at every check and the same
// positions to round-off over 10,000 steps (the rows' partner order, and so the summation
// order, depends on the cell size), while the adaptive lists shrink to their floor of a tenth
// of the skin and carry fewer candidates. Saved and loaded mid-way, the adaptive run
// continues bitwise.
TEST(NeighborSearch, AdaptiveSkinKeepsEveryContactWithFewerCandidates)
{
  auto box = [](const bool adaptive) {
    GranularBoxParameters p    = heap_parameters();
    p.simulation.adaptive_skin = adaptive;
    return build_granular_box(p, "");
  };
  const std::string stem   = (std::filesystem::temp_directory_path() / "interlock_adaptive_skin_").string() +
                            std::to_string(::getpid());
  const std::string heap   = stem + "_heap.h5";
  const std::string midway = stem + "_midway.h5";
  {
    auto pour = box(false);
    pour->setup();
    pour->run_steps(250000); // fallen into a heap
    pour->save_state(heap);
  }
  auto full = box(false), adaptive = box(true);
  full->load_state(heap);
  adaptive->load_state(heap);
  const double max_skin = full->skin();
  ASSERT_EQ(adaptive->skin(), max_skin);
  const std::uint64_t full_rebuilds0     = full->n_neighbor_rebuilds();
  const std::uint64_t adaptive_rebuilds0 = adaptive->n_neighbor_rebuilds();

  auto contact_keys = [](const Simulation &sim) {
    std::set<std::pair<std::uint64_t, std::uint64_t>> keys;
    const auto &gid = sim.spheres().global_id;
    for (const ContactRecord &c : sim.contacts())
      keys.emplace(gid[c.sphere], c.is_wall ? ~std::uint64_t(c.other) : gid[c.other]);
    std::set<std::pair<std::uint64_t, std::uint64_t>> sorted;
    for (const auto &[a, b] : keys)
      sorted.emplace(std::min(a, b), std::max(a, b));
    return sorted;
  };
  auto positions_by_id = [](const Simulation &sim) {
    std::map<std::uint64_t, Vec3> x;
    for (std::size_t i = 0; i < sim.spheres().size(); ++i)
      x[sim.spheres().global_id[i]] = sim.spheres().position[i];
    return x;
  };
  std::size_t full_candidates = 0, adaptive_candidates = 0, checks = 0;
  for (int round = 0; round < 20; ++round)
  {
    full->run_steps(500);
    adaptive->run_steps(500);
    EXPECT_EQ(contact_keys(*full), contact_keys(*adaptive)) << "after " << 500 * (round + 1) << " steps";
    full_candidates += full->n_candidate_pairs();
    adaptive_candidates += adaptive->n_candidate_pairs();
    ++checks;
    if (round == 9)
      adaptive->save_state(midway);
  }
  double worst = 0.;
  const auto xf = positions_by_id(*full), xa = positions_by_id(*adaptive);
  for (const auto &[id, x] : xf)
    worst = std::max(worst, norm(x - xa.at(id)));
  std::printf("adaptive skin %.3g m (full %.3g m), %.2f against %.2f candidates per check, rebuilds %llu "
              "against %llu; largest position difference after 10,000 steps %.2e m\n",
              adaptive->skin(), max_skin, static_cast<double>(adaptive_candidates) / checks,
              static_cast<double>(full_candidates) / checks,
              static_cast<unsigned long long>(adaptive->n_neighbor_rebuilds() - adaptive_rebuilds0),
              static_cast<unsigned long long>(full->n_neighbor_rebuilds() - full_rebuilds0), worst);
  EXPECT_LT(worst, 1e-9); // radii 2–4 mm: round-off, not a missed or spurious contact
  EXPECT_DOUBLE_EQ(adaptive->skin(), 0.1 * max_skin); // a slow heap: the floor
  EXPECT_LT(static_cast<double>(adaptive_candidates), 0.85 * static_cast<double>(full_candidates));
  EXPECT_GT(adaptive->n_neighbor_rebuilds() - adaptive_rebuilds0, full->n_neighbor_rebuilds() - full_rebuilds0);

  // Continued from the mid-way save, the adaptive run repeats its second half bit for bit.
  auto again = box(true);
  again->load_state(midway);
  for (int round = 10; round < 20; ++round) // in the same calls (a call's last kick is a half kick)
    again->run_steps(500);
  std::size_t differ = 0;
  const auto  xg = positions_by_id(*again);
  for (const auto &[id, x] : xa)
    differ += !(x.x == xg.at(id).x && x.y == xg.at(id).y && x.z == xg.at(id).z);
  EXPECT_EQ(differ, 0u);
  EXPECT_EQ(again->skin(), adaptive->skin());
  std::filesystem::remove(heap);
  std::filesystem::remove(midway);
}

// With no skin given, the skin is SimulationSettings::skin_factor (Simulation/Verlet skin
// factor) times the smallest diameter: by default a quarter, bitwise r_min / 2; a factor that
// is not positive is refused by name.
TEST(NeighborSearch, SkinIsTheFactorTimesTheSmallestDiameter)
{
  const double r_small = 0.0013, r_large = 0.004;
  auto         make    = [&](const double factor) {
    SimulationSettings s = settings(1e-7);
    s.skin_factor        = factor;
    auto sim = std::make_unique<Simulation>(
      ContactModel::linear(linear_spring(2e5, 1e5, 0.5, 0.3), linear_spring(2e5, 1e5, 0.5, 0.3)), s);
    sim->spheres().add(0, {0., 0., 0.}, r_large, 2100.);
    sim->spheres().add(1, {0.02, 0., 0.}, r_small, 2100.);
    return sim;
  };
  auto by_default = make(0.25);
  by_default->setup();
  EXPECT_EQ(by_default->skin(), 0.5 * r_small);
  auto wider = make(0.6);
  wider->setup();
  EXPECT_DOUBLE_EQ(wider->skin(), 0.6 * 2. * r_small);
  auto bad = make(0.);
  try
  {
    bad->setup();
    ADD_FAILURE() << "a skin factor of 0 was accepted";
  }
  catch (const std::exception &e)
  {
    EXPECT_NE(std::string(e.what()).find("Verlet skin factor"), std::string::npos) << e.what();
  }
}
