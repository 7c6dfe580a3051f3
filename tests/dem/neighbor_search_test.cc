// The hierarchical neighbour grid finds exactly the pairs a brute-force search finds, for wide
// size ratios, and contact history survives rebuilds and re-sorting.

#include "test_helpers.h"

#include <dem/granular_box.h>
#include <dem/neighbor_search.h>
#include <dem/particle_io.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <random>
#include <set>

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
  auto sim               = build_granular_box(p, "");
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
