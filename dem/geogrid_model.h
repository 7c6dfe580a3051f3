#ifndef interlock_dem_geogrid_model_h
#define interlock_dem_geogrid_model_h

#include <dem/geogrid.h>
#include <dem/parallel_bond.h>

#include <cstdint>
#include <vector>

namespace interlock::dem
{
  class Simulation;

  /**
   * The seed study's geogrid parameters (its Table 1) as a bond law, with our reading of the
   * units. As printed: parallel-bond radius multiplier 0.5, normal and shear stiffness
   * "5.68e5 GPa/m", normal strength "4.56e5 GPa"; contact bond normal and shear strength 75 kN
   * with the geogrid's k_n = k_s = 1.77e7 N/m.
   *
   * The printed parallel-bond units cannot be right: 5.68e5 GPa/m = 5.68e14 Pa/m gives a bond
   * between rib spheres 1.75 mm apart the modulus k̄ L ≈ 1e3 GPa (polymer ribs: 1–5 GPa), and
   * 4.56e5 GPa is beyond any material. We read "GPa" as kPa for both, the reading under which
   * the numbers are those of a polymer rib:
   *   - k̄_n = k̄_s = 5.68e5 kPa/mm = 5.68e11 Pa/m (rib modulus k̄ L ≈ 1.0 GPa at L = 1.75 mm);
   *   - σ̄_c = 4.56e5 kPa = 456 MPa (a Tensar SS20 rib carries ≈ 780 N over 1.1 × 2.2 mm,
   *     ≈ 322 MPa: shared/reference/literature.md). The shear strength is not given: we take
   *     the same value.
   * The contact bond as printed (N/m, N) is plausible and kept. Note that with the rib-sized
   * spheres of our presets its stiffness (1.77e7 N/m per bond) dominates the parallel bond's
   * (≈ 3e5 N/m): Table 1 was made for the seed's own sphere sizes, which it does not give. The
   * tensile calibration (geogrid tensile scenario) fits the bonds to a data sheet instead.
   */
  ParallelBond seed_table1_bond();

  /** Contact stiffness of geogrid spheres in the seed's Table 1 (k_n = k_s, N/m). */
  constexpr double seed_table1_geogrid_contact_stiffness = 1.77e7;
  /** Geogrid density in the seed's Table 1 (kg/m³). */
  constexpr double seed_table1_geogrid_density = 800.;

  /** Where a sheet's spheres and bonds went in a Simulation (local indices at insertion). */
  struct PlacedGeogrid
  {
    std::size_t   first_sphere = 0, n_spheres = 0;
    std::size_t   first_bond = 0, n_bonds = 0;
    std::uint32_t group = 0;
  };

  /**
   * Add the spheres of @p sheet (density @p density kg/m³, contact material @p material, global
   * ids from @p first_id) and its bonds (law @p bond_law of the simulation, group @p group, the
   * sheet's rib numbers) to @p simulation, before setup(). Returns where they went.
   */
  PlacedGeogrid add_geogrid(Simulation &simulation, const GeogridSheet &sheet, double density,
                            std::uint8_t bond_law, std::uint32_t group, std::uint64_t first_id,
                            std::uint8_t material = 0);

  /**
   * Clamp the spheres of a placed sheet flagged on_edge: fixed in place (the lab clamps the grid
   * to the fixed lower box), or moving with @p velocity (m/s; e.g. the wall they are attached
   * to). Returns the number of spheres clamped.
   */
  std::size_t clamp_geogrid_edges(Simulation &simulation, const PlacedGeogrid &placed,
                                  const GeogridSheet &sheet, const Vec3 &velocity = {});

  /**
   * Attach the spheres of a placed sheet flagged on_edge to wall @p wall of @p simulation (see
   * Simulation::attach_to_wall()): they move with it and it carries their reactions, as the shear
   * box carries a clamped geogrid. Returns the number of spheres attached.
   */
  std::size_t attach_geogrid_edges(Simulation &simulation, const PlacedGeogrid &placed,
                                   const GeogridSheet &sheet, std::uint32_t wall);

  /**
   * Axial stiffness of one rib of @p sheet (N/m): its n + 1 bonds k_b = k̄_n A + k_n^cb in
   * series, with the section of the bond law @p law between a rib sphere and its neighbour.
   */
  double rib_axial_stiffness(const GeogridSheet &sheet, std::uint32_t rib, const ParallelBond &law);
} // namespace interlock::dem

#endif
