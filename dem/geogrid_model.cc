#include <dem/geogrid_model.h>
#include <dem/simulation.h>

namespace interlock::dem
{
  ParallelBond seed_table1_bond()
  {
    ParallelBond b;
    b.radius_multiplier        = 0.5;
    b.normal_stiffness         = 5.68e11; // Pa/m, printed "5.68e5 GPa/m", read as kPa/mm
    b.shear_stiffness          = 5.68e11;
    b.tensile_strength         = 4.56e8;  // Pa, printed "4.56e5 GPa", read as kPa
    b.shear_strength           = 4.56e8;  // not given: taken equal to the tensile strength
    b.contact_normal_stiffness = seed_table1_geogrid_contact_stiffness;
    b.contact_shear_stiffness  = seed_table1_geogrid_contact_stiffness;
    b.contact_normal_strength  = 75e3; // N
    b.contact_shear_strength   = 75e3; // N
    return b;
  }

  PlacedGeogrid add_geogrid(Simulation &simulation, const GeogridSheet &sheet, const double density,
                            const std::uint8_t bond_law, const std::uint32_t group, const std::uint64_t first_id,
                            const std::uint8_t material)
  {
    PlacedGeogrid placed;
    placed.first_sphere = simulation.spheres().size();
    placed.n_spheres    = sheet.n_spheres();
    placed.first_bond   = simulation.bonds().size();
    placed.n_bonds      = sheet.n_bonds();
    placed.group        = group;
    for (std::size_t i = 0; i < sheet.n_spheres(); ++i)
      simulation.spheres().add(first_id + i, sheet.centre[i], sheet.radius[i], density, {}, {}, material);
    for (const GeogridSheet::Bond &b : sheet.bonds)
      simulation.add_bond(placed.first_sphere + b.a, placed.first_sphere + b.b, bond_law, group, b.rib);
    return placed;
  }

  std::size_t clamp_geogrid_edges(Simulation &simulation, const PlacedGeogrid &placed,
                                  const GeogridSheet &sheet, const Vec3 &velocity)
  {
    std::size_t n = 0;
    for (std::size_t i = 0; i < sheet.n_spheres(); ++i)
      if (sheet.on_edge[i])
      {
        simulation.spheres().fix(placed.first_sphere + i, velocity);
        ++n;
      }
    return n;
  }

  std::size_t attach_geogrid_edges(Simulation &simulation, const PlacedGeogrid &placed,
                                   const GeogridSheet &sheet, const std::uint32_t wall)
  {
    std::size_t n = 0;
    for (std::size_t i = 0; i < sheet.n_spheres(); ++i)
      if (sheet.on_edge[i])
      {
        simulation.attach_to_wall(placed.first_sphere + i, wall);
        ++n;
      }
    return n;
  }

  double rib_axial_stiffness(const GeogridSheet &sheet, const std::uint32_t rib, const ParallelBond &law)
  {
    double compliance = 0.;
    for (const GeogridSheet::Bond &b : sheet.bonds)
      if (b.rib == rib)
      {
        const BondSection s = BondSection::of(law.radius_multiplier, sheet.radius[b.a], sheet.radius[b.b]);
        compliance += 1. / (law.normal_stiffness * s.area + law.contact_normal_stiffness);
      }
    return compliance > 0. ? 1. / compliance : 0.;
  }
} // namespace interlock::dem
