#ifndef interlock_fem_layered_mesh_h
#define interlock_fem_layered_mesh_h

// Internal to interlock_fem: the layered mesh generator. Includes deal.II's grid headers, so
// public headers do not include this one.

#include <fem/elastic_solid_parameters.h>

#include <deal.II/distributed/tria.h>

#include <vector>

namespace interlock::fem
{
  /**
   * Build the layered block of @p domain in @p triangulation (which must be empty):
   *
   * 1. a coarse brick mesh of [x_min, x_max] × [y_min, y_max] × [−ΣH_i, 0] whose mesh planes
   *    include every layer interface, the faces of the DEM zone and the lines in
   *    @p extra_x_lines / @p extra_y_lines (load footprint edges), with cells of about
   *    cell_size between those planes (Layer::n_cells through a layer if given);
   * 2. the cells inside the DEM zone removed (a cavity);
   * 3. boundary ids by position (namespace boundary_id; every face that is not on one of the
   *    six outer planes is a cavity face, id 6) and material id i for layer i;
   * 4. global_refinements uniform refinements, then refinement_levels rounds that refine
   *    every cell meeting refinement_region (p4est's 2:1 balance grades the transition);
   * 5. optionally the random vertex perturbation (verification only).
   *
   * Collective on the triangulation's communicator.
   */
  void
  make_layered_mesh(const LayeredDomainParameters                     &domain,
                    const std::vector<double>                         &extra_x_lines,
                    const std::vector<double>                         &extra_y_lines,
                    dealii::parallel::distributed::Triangulation<3> &triangulation);

  /** Layer (material id) that contains depth −z below the top surface; the lowest if below. */
  unsigned int
  layer_at_depth(const LayeredDomainParameters &domain, const double depth);
} // namespace interlock::fem

#endif
