#ifndef interlock_dem_bond_set_h
#define interlock_dem_bond_set_h

#include <dem/parallel_bond.h>

#include <cstdint>
#include <vector>

namespace interlock::dem
{
  /**
   * All bonds of a DEM system as a structure of arrays (see ParallelBond). A bond joins the
   * spheres with local indices a[k] and b[k]; the Simulation renumbers them when it re-sorts
   * the spheres. Broken bonds stay in the set (flag intact[k] == 0) so that output and
   * statistics can show where the network failed.
   *
   * group[k] says which structure a bond belongs to (the geogrid number, for statistics) and
   * rib[k] which rib of it (strain along ribs), or no_rib.
   */
  struct BondSet
  {
    static constexpr std::uint32_t no_rib = 0xffffffffu;

    std::vector<std::uint32_t> a, b;
    std::vector<std::uint8_t>  law;   ///< index into Simulation::bond_laws()
    std::vector<std::uint32_t> group;
    std::vector<std::uint32_t> rib;
    std::vector<BondSection>   section;
    std::vector<BondCoefficients> coefficients; ///< from law and section (not saved: recomputed)
    std::vector<double>        rest_length; ///< centre distance at bonding (m)
    std::vector<BondState>     state;
    std::vector<std::uint8_t>  intact;      ///< BondIntact flags
    std::vector<BondLoad>      load;        ///< of the last force pass

    std::size_t size() const { return a.size(); }

    std::size_t n_intact() const
    {
      std::size_t n = 0;
      for (const std::uint8_t f : intact)
        n += f != 0;
      return n;
    }

    /** Local sphere indices changed: new index of old sphere i is @p new_of_old[i]. */
    void renumber_spheres(const std::vector<std::uint32_t> &new_of_old)
    {
      for (std::size_t k = 0; k < size(); ++k)
      {
        a[k] = new_of_old[a[k]];
        b[k] = new_of_old[b[k]];
      }
    }

    std::size_t memory_consumption() const
    {
      return a.capacity() * (4 * sizeof(std::uint32_t) + 2 * sizeof(std::uint8_t) + sizeof(BondSection) +
                             sizeof(BondCoefficients) + sizeof(double) + sizeof(BondState) + sizeof(BondLoad));
    }
  };
} // namespace interlock::dem

#endif
