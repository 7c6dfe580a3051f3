#ifndef interlock_dem_neighbor_search_h
#define interlock_dem_neighbor_search_h

#include <dem/vec3.h>

#include <cstdint>
#include <vector>

namespace interlock::dem
{
  /**
   * Candidate contact pairs from a hierarchy of cell grids (Ogarko & Luding 2012, Comput. Phys.
   * Commun. 183:931–936). Level l has cells of edge h_l = h_top / 2^(L−1−l), with
   * h_top = 2 r_max + skin; a sphere lives on the finest level whose cells are at least its
   * diameter plus the skin. A sphere searches the 27 cells around it on its own level (partners
   * with a higher local index) and on every coarser level (all partners), so each pair is found
   * exactly once, from its smaller sphere, and the work per sphere stays bounded however wide
   * the size distribution (d_max/d_min = 25 uses 5 levels instead of cells 25× too big for the
   * small spheres).
   *
   * A pair (i, j) is listed when |x_i − x_j| < r_i + r_j + skin.
   */
  class NeighborSearch
  {
  public:
    /** Pairs as compressed rows: partners of owner i are partner[offset[i] .. offset[i+1]). */
    struct PairRows
    {
      std::vector<std::uint32_t> offset;
      std::vector<std::uint32_t> partner;
    };

    /**
     * Bin the spheres. Call before locality_order() and find_pairs(). Cell counts are capped
     * at a few per sphere: a sparse cloud gets larger cells, never an oversized grid.
     */
    void bin(const std::vector<Vec3> &position, const std::vector<double> &radius, double skin);

    /** A permutation that sorts spheres by finest-level cell (z, y, x order) for locality.
     * With @p group, members of one group (a clump) stay together. */
    std::vector<std::uint32_t> locality_order(const std::vector<std::uint32_t> *group = nullptr) const;

    /** All pairs within the skin, each once, rows in owner order. OpenMP-parallel, and the
     * result does not depend on the number of threads. With @p group, spheres of the same
     * group other than 0xffffffff (members of one rigid body) are never paired. */
    void find_pairs(const std::vector<Vec3> &position, const std::vector<double> &radius,
                    PairRows &rows, const std::vector<std::uint32_t> *group = nullptr) const;

    unsigned int n_levels() const { return static_cast<unsigned int>(levels_.size()); }
    double       cell_size(const unsigned int level) const { return levels_[level].h; }

  private:
    struct Level
    {
      double                     h = 0.;
      int                        n[3]{1, 1, 1};
      std::vector<std::uint32_t> cell_start; ///< n_cells + 1
      std::vector<std::uint32_t> sphere;     ///< sphere indices in cell order

      long cell_of(const Vec3 &x, const Vec3 &lo) const;
    };

    Vec3                       lo_;
    double                     skin_ = 0.;
    std::vector<Level>         levels_;
    std::vector<std::uint8_t>  level_of_;
    std::vector<std::uint32_t> finest_cell_;
  };
} // namespace interlock::dem

#endif
