#ifndef interlock_dem_bond_statistics_h
#define interlock_dem_bond_statistics_h

#include <dem/simulation.h>

#include <cstdint>
#include <vector>

namespace interlock::dem
{
  /** One bond as output shows it (both parts together). */
  struct BondReport
  {
    double normal_force;    ///< N, tension positive (0 once broken)
    double shear_force;     ///< N, magnitude
    double twisting_moment; ///< N m, magnitude
    double bending_moment;  ///< N m, magnitude
    /** σ̄/σ̄_c and τ̄/τ̄_c of the parallel bond (0 with infinite strength or when broken). */
    double tensile_ratio, shear_ratio;
    double strain;          ///< (d − d₀)/d₀
  };

  /** Reports of all bonds, in the order of Simulation::bonds(). */
  std::vector<BondReport> bond_reports(const Simulation &simulation);

  /**
   * Statistics of the bonds of one group (one geogrid). Forces are the magnitudes of the bond
   * force vectors (normal and shear together) of intact bonds. The strain of a rib is its
   * change of length over its length at bonding, Σ(d − d₀)/Σ d₀ over its bonds. A bond is
   * broken when all its parts are; one whose parallel bond broke while its contact bond holds
   * is counted in n_parallel_broken instead: it still joins its spheres, but carries no moment.
   */
  struct BondGroupStatistics
  {
    std::uint32_t group = 0;
    std::size_t   n_bonds = 0, n_broken = 0, n_parallel_broken = 0, n_ribs = 0;
    double        mean_force = 0., max_force = 0.;          ///< N
    double        mean_rib_strain = 0., max_rib_strain = 0.; ///< –, max by magnitude (signed)
  };

  /** Per group, in increasing group number. */
  std::vector<BondGroupStatistics> bond_group_statistics(const Simulation &simulation);
} // namespace interlock::dem

#endif
