#include <dem/neighbor_search.h>

#include <algorithm>
#include <cmath>
#include <limits>

#ifdef _OPENMP
#  include <omp.h>
#endif

namespace interlock::dem
{
  long NeighborSearch::Level::cell_of(const Vec3 &x, const Vec3 &lo) const
  {
    long c[3];
    for (int k = 0; k < 3; ++k)
      c[k] = std::clamp(static_cast<long>((x[k] - lo[k]) / h), 0L, static_cast<long>(n[k] - 1));
    return (c[2] * n[1] + c[1]) * n[0] + c[0];
  }

  void NeighborSearch::bin(const std::vector<Vec3> &x, const std::vector<double> &r,
                           const double skin)
  {
    const std::size_t n_spheres = x.size();
    skin_                       = skin;
    levels_.clear();
    level_of_.assign(n_spheres, 0);
    finest_cell_.assign(n_spheres, 0);
    if (n_spheres == 0)
      return;

    Vec3   lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
            std::numeric_limits<double>::max()};
    Vec3   hi = -lo;
    double r_min = std::numeric_limits<double>::max(), r_max = 0.;
    for (std::size_t i = 0; i < n_spheres; ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        lo[k] = std::min(lo[k], x[i][k]);
        hi[k] = std::max(hi[k], x[i][k]);
      }
      r_min = std::min(r_min, r[i]);
      r_max = std::max(r_max, r[i]);
    }
    lo_ = lo;

    const double h_top    = 2. * r_max + skin;
    const double h_finest = 2. * r_min + skin;
    const auto   n_levels = 1 + static_cast<unsigned int>(std::floor(std::log2(h_top / h_finest)));
    levels_.resize(n_levels);

    // A grid over the bounding box of the spheres; at most ~4 cells per sphere plus a floor,
    // so one sphere far away cannot blow up memory.
    const double max_cells = 4. * static_cast<double>(n_spheres) + 4096.;
    for (unsigned int l = 0; l < n_levels; ++l)
    {
      Level &level = levels_[l];
      level.h      = h_top / std::pow(2., n_levels - 1 - l);
      for (;;)
      {
        double cells = 1.;
        for (int k = 0; k < 3; ++k)
        {
          level.n[k] = std::max(1, static_cast<int>(std::ceil((hi[k] - lo[k]) / level.h + 1e-9)));
          cells *= level.n[k];
        }
        if (cells <= max_cells)
          break;
        level.h *= 1.26; // ~∛2: halve the cell count per retry
      }
    }

    for (std::size_t i = 0; i < n_spheres; ++i)
    {
      unsigned int l = 0;
      while (l + 1 < n_levels && levels_[l].h < 2. * r[i] + skin)
        ++l;
      level_of_[i] = static_cast<std::uint8_t>(l);
      finest_cell_[i] = static_cast<std::uint32_t>(levels_[0].cell_of(x[i], lo_));
    }

    // Counting sort into the cells of each level.
    for (unsigned int l = 0; l < n_levels; ++l)
    {
      Level     &level   = levels_[l];
      const long n_cells = static_cast<long>(level.n[0]) * level.n[1] * level.n[2];
      level.cell_start.assign(n_cells + 1, 0);
      std::vector<std::uint32_t> cell(n_spheres);
      std::size_t                count = 0;
      for (std::size_t i = 0; i < n_spheres; ++i)
        if (level_of_[i] == l)
        {
          cell[i] = static_cast<std::uint32_t>(level.cell_of(x[i], lo_));
          ++level.cell_start[cell[i] + 1];
          ++count;
        }
      for (long c = 0; c < n_cells; ++c)
        level.cell_start[c + 1] += level.cell_start[c];
      level.sphere.resize(count);
      std::vector<std::uint32_t> fill(level.cell_start.begin(), level.cell_start.end() - 1);
      for (std::size_t i = 0; i < n_spheres; ++i)
        if (level_of_[i] == l)
          level.sphere[fill[cell[i]]++] = static_cast<std::uint32_t>(i);
    }
  }

  std::vector<std::uint32_t> NeighborSearch::locality_order(const std::vector<std::uint32_t> *group) const
  {
    constexpr std::uint32_t no_group = 0xffffffffu;
    const std::size_t          n = finest_cell_.size();
    std::vector<std::uint32_t> order(n), key(finest_cell_);
    for (std::size_t i = 0; i < n; ++i)
      order[i] = static_cast<std::uint32_t>(i);
    if (group)
    {
      // Members of a group sort together, at the smallest cell any of them is in.
      std::vector<std::uint32_t> group_cell;
      for (std::size_t i = 0; i < n; ++i)
        if ((*group)[i] != no_group)
        {
          if ((*group)[i] >= group_cell.size())
            group_cell.resize((*group)[i] + 1, no_group);
          group_cell[(*group)[i]] = std::min(group_cell[(*group)[i]], finest_cell_[i]);
        }
      for (std::size_t i = 0; i < n; ++i)
        if ((*group)[i] != no_group)
          key[i] = group_cell[(*group)[i]];
    }
    std::stable_sort(order.begin(), order.end(), [&](const std::uint32_t a, const std::uint32_t b) {
      if (key[a] != key[b])
        return key[a] < key[b];
      return group && (*group)[a] < (*group)[b];
    });
    return order;
  }

  void NeighborSearch::find_pairs(const std::vector<Vec3> &x, const std::vector<double> &r,
                                  PairRows &rows, const std::vector<std::uint32_t> *group) const
  {
    constexpr std::uint32_t no_group = 0xffffffffu;
    const std::size_t n_spheres = x.size();
    rows.offset.assign(n_spheres + 1, 0);
    rows.partner.clear();
    if (n_spheres == 0)
      return;

    int n_threads = 1;
#ifdef _OPENMP
    n_threads = omp_get_max_threads();
#endif
    std::vector<std::vector<std::uint32_t>> partners(n_threads);

#pragma omp parallel num_threads(n_threads)
    {
      int thread = 0;
#ifdef _OPENMP
      thread = omp_get_thread_num();
#endif
      std::vector<std::uint32_t> &mine = partners[thread];
      mine.reserve(8 * n_spheres / n_threads + 64);

      // schedule(static): contiguous blocks in thread order, so concatenation is serial order.
#pragma omp for schedule(static)
      for (std::size_t i = 0; i < n_spheres; ++i)
      {
        const std::size_t before = mine.size();
        const Vec3        xi     = x[i];
        const double      ri     = r[i];
        const std::uint32_t g_i  = group ? (*group)[i] : no_group;
        for (unsigned int l = level_of_[i]; l < levels_.size(); ++l)
        {
          const Level &level = levels_[l];
          long         c[3];
          for (int k = 0; k < 3; ++k)
            c[k] = std::clamp(static_cast<long>((xi[k] - lo_[k]) / level.h), 0L,
                              static_cast<long>(level.n[k] - 1));
          const bool same_level = (l == level_of_[i]);
          for (long cz = std::max(0L, c[2] - 1); cz <= std::min<long>(level.n[2] - 1, c[2] + 1); ++cz)
            for (long cy = std::max(0L, c[1] - 1); cy <= std::min<long>(level.n[1] - 1, c[1] + 1); ++cy)
            {
              const long row = (cz * level.n[1] + cy) * level.n[0];
              const long c0  = row + std::max(0L, c[0] - 1);
              const long c1  = row + std::min<long>(level.n[0] - 1, c[0] + 1);
              for (std::uint32_t k = level.cell_start[c0]; k < level.cell_start[c1 + 1]; ++k)
              {
                const std::uint32_t j = level.sphere[k];
                if ((same_level && j <= i) || (g_i != no_group && (*group)[j] == g_i))
                  continue;
                const double cut = ri + r[j] + skin_;
                if (norm_square(x[j] - xi) < cut * cut)
                  mine.push_back(j);
              }
            }
        }
        // Row lengths first; the partners themselves are concatenated below.
        rows.offset[i + 1] = static_cast<std::uint32_t>(mine.size() - before);
      }
    }

    for (std::size_t i = 0; i < n_spheres; ++i)
      rows.offset[i + 1] += rows.offset[i];
    rows.partner.reserve(rows.offset[n_spheres]);
    for (const auto &p : partners)
      rows.partner.insert(rows.partner.end(), p.begin(), p.end());
  }
} // namespace interlock::dem
