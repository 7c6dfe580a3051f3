#include <fem/layered_mesh.h>

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/exceptions.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace interlock::fem
{
  namespace
  {
    constexpr unsigned int dim = 3;

    // Sorted, de-duplicated mesh planes within [lower, upper]; planes closer than @p tol
    // are one plane.
    std::vector<double>
    mesh_planes(const double lower, const double upper, std::vector<double> planes, const double tol)
    {
      planes.push_back(lower);
      planes.push_back(upper);
      std::vector<double> inside;
      for (const double p : planes)
        if (p >= lower - tol && p <= upper + tol)
          inside.push_back(std::clamp(p, lower, upper));
      std::sort(inside.begin(), inside.end());
      std::vector<double> unique;
      for (const double p : inside)
        if (unique.empty() || p - unique.back() > tol)
          unique.push_back(p);
      // The end points are exact (not a nearby duplicate).
      unique.front() = lower;
      unique.back()  = upper;
      return unique;
    }

    // Cell widths between consecutive planes: ⌈gap / cell_size⌉ equal cells per gap.
    std::vector<double>
    steps_between(const std::vector<double> &planes, const double cell_size)
    {
      std::vector<double> steps;
      for (std::size_t i = 0; i + 1 < planes.size(); ++i)
        {
          const double       gap = planes[i + 1] - planes[i];
          const unsigned int n =
            std::max(1u, static_cast<unsigned int>(std::ceil(gap / cell_size - 1e-6)));
          steps.insert(steps.end(), n, gap / n);
        }
      return steps;
    }

    bool
    overlaps(const dealii::BoundingBox<dim> &cell_box, const Box3 &region)
    {
      const auto  &bounds = cell_box.get_boundary_points();
      const double tol    = 1e-9 * bounds.first.distance(bounds.second);
      for (unsigned int k = 0; k < dim; ++k)
        {
          const double c0 = bounds.first[k], c1 = bounds.second[k];
          const double r0 = region.lower[k], r1 = region.upper[k];
          const bool   meets = (r1 > r0) ? (c0 < r1 - tol && c1 > r0 + tol) :
                                           (c0 - tol <= r0 && r0 <= c1 + tol);
          if (!meets)
            return false;
        }
      return true;
    }
  } // namespace



  unsigned int
  layer_at_depth(const LayeredDomainParameters &domain, const double depth)
  {
    double bottom_of_layer = 0.;
    for (unsigned int i = 0; i + 1 < domain.layers.size(); ++i)
      {
        bottom_of_layer += domain.layers[i].thickness;
        if (depth < bottom_of_layer)
          return i;
      }
    return static_cast<unsigned int>(domain.layers.size() - 1);
  }



  void
  make_layered_mesh(const LayeredDomainParameters                   &domain,
                    const std::vector<double>                       &extra_x_lines,
                    const std::vector<double>                       &extra_y_lines,
                    dealii::parallel::distributed::Triangulation<3> &triangulation)
  {
    const double depth = domain.total_thickness();
    const double size  = std::max({domain.x_range[1] - domain.x_range[0],
                                  domain.y_range[1] - domain.y_range[0],
                                  depth});
    const double tol   = 1e-9 * size;

    // Lateral planes: the domain's faces, the DEM zone's faces and the footprint edges.
    std::vector<double> x_lines = extra_x_lines, y_lines = extra_y_lines, z_zone;
    if (domain.dem_zone)
      {
        x_lines.push_back(domain.dem_zone->lower[0]);
        x_lines.push_back(domain.dem_zone->upper[0]);
        y_lines.push_back(domain.dem_zone->lower[1]);
        y_lines.push_back(domain.dem_zone->upper[1]);
        z_zone = {domain.dem_zone->lower[2], domain.dem_zone->upper[2]};
      }
    std::vector<std::vector<double>> step_sizes(dim);
    step_sizes[0] = steps_between(
      mesh_planes(domain.x_range[0], domain.x_range[1], x_lines, tol), domain.cell_size);
    step_sizes[1] = steps_between(
      mesh_planes(domain.y_range[0], domain.y_range[1], y_lines, tol), domain.cell_size);

    // Vertical: bottom-up (z increases), layer by layer, each layer split at the DEM zone's
    // planes. A given Layer::n_cells is shared among the pieces by length.
    double top_of_layer = -depth;
    for (auto layer = domain.layers.rbegin(); layer != domain.layers.rend(); ++layer)
      {
        const double              bottom = top_of_layer;
        const double              top    = bottom + layer->thickness;
        const std::vector<double> planes = mesh_planes(bottom, top, z_zone, tol);
        for (std::size_t i = 0; i + 1 < planes.size(); ++i)
          {
            const double gap = planes[i + 1] - planes[i];
            unsigned int n   = 0;
            if (layer->n_cells > 0)
              n = std::max(1u,
                           static_cast<unsigned int>(
                             std::lround(layer->n_cells * gap / layer->thickness)));
            else
              n = std::max(1u,
                           static_cast<unsigned int>(std::ceil(gap / domain.cell_size - 1e-6)));
            step_sizes[2].insert(step_sizes[2].end(), n, gap / n);
          }
        top_of_layer = top;
      }
    // Rounding in the sums must not leave the top a hair away from z = 0.
    const dealii::Point<dim> lower(domain.x_range[0], domain.y_range[0], -depth);
    const dealii::Point<dim> upper(domain.x_range[1], domain.y_range[1], 0.);

    dealii::Triangulation<dim> coarse;
    dealii::GridGenerator::subdivided_hyper_rectangle(coarse, step_sizes, lower, upper, false);

    std::set<dealii::Triangulation<dim>::active_cell_iterator> cavity;
    if (domain.dem_zone)
      for (const auto &cell : coarse.active_cell_iterators())
        {
          const dealii::Point<dim> c      = cell->center();
          bool                     inside = true;
          for (unsigned int k = 0; k < dim; ++k)
            inside = inside && c[k] > domain.dem_zone->lower[k] && c[k] < domain.dem_zone->upper[k];
          if (inside)
            cavity.insert(cell);
        }
    AssertThrow(cavity.size() < coarse.n_active_cells(),
                dealii::ExcMessage("Mesh/DEM zone removes every cell of the mesh."));
    dealii::GridGenerator::create_triangulation_with_removed_cells(coarse, cavity, triangulation);

    // Every rank holds the whole coarse mesh (artificial cells included), so every rank can
    // label all of it; children inherit the ids.
    for (const auto &cell : triangulation.active_cell_iterators())
      {
        cell->set_material_id(layer_at_depth(domain, -cell->center()[2]));
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary())
            {
              const dealii::Point<dim> c = face->center();
              unsigned int             id = boundary_id::dem_zone;
              if (std::abs(c[0] - lower[0]) < tol)
                id = boundary_id::x_min;
              else if (std::abs(c[0] - upper[0]) < tol)
                id = boundary_id::x_max;
              else if (std::abs(c[1] - lower[1]) < tol)
                id = boundary_id::y_min;
              else if (std::abs(c[1] - upper[1]) < tol)
                id = boundary_id::y_max;
              else if (std::abs(c[2] - lower[2]) < tol)
                id = boundary_id::bottom;
              else if (std::abs(c[2] - upper[2]) < tol)
                id = boundary_id::top;
              face->set_boundary_id(id);
            }
      }

    if (domain.global_refinements > 0)
      triangulation.refine_global(domain.global_refinements);

    if (domain.refinement_region)
      for (unsigned int level = 0; level < domain.refinement_levels; ++level)
        {
          for (const auto &cell : triangulation.active_cell_iterators())
            if (cell->is_locally_owned() &&
                overlaps(cell->bounding_box(), *domain.refinement_region))
              cell->set_refine_flag();
          triangulation.execute_coarsening_and_refinement();
        }

    if (domain.vertex_perturbation > 0.)
      dealii::GridTools::distort_random(domain.vertex_perturbation,
                                        triangulation,
                                        /*keep_boundary=*/true);
  }
} // namespace interlock::fem
