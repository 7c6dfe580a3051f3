// ElasticSolid: the coupling interface (boundary vertices, vertex forces), point values and
// pvtu/pvd output. Setup and solvers are in elastic_solid.cc.

#include <fem/elastic_solid_implementation.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature.h>

#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/fe_values_extractors.h>

#include <deal.II/grid/grid_tools.h>

#include <deal.II/lac/vector.h>

#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

namespace interlock::fem
{
  namespace
  {
    constexpr unsigned int dim = ElasticSolid::Implementation::dim;

    // The six independent components of a symmetric tensor: xx, yy, zz, yz, xz, xy.
    std::array<double, 6>
    voigt(const dealii::SymmetricTensor<2, dim> &s)
    {
      return {{s[0][0], s[1][1], s[2][2], s[1][2], s[0][2], s[0][1]}};
    }


    // Stress σ (from the strain of the displacement it is given, per layer) and strain ε,
    // as full 3 × 3 tensors so that ParaView shows them as tensors, or as scalars.
    class StressStrainPostprocessor : public dealii::DataPostprocessor<dim>
    {
    public:
      /**
       * @p as_tensors: stress and strain as two 3 × 3 tensors (VTU); otherwise as the twelve
       * scalars stress_xx, …, strain_xy, because deal.II 9.4's XDMF writer keeps at most
       * three components of a field.
       */
      StressStrainPostprocessor(const ElasticSolid::Implementation &solid, const bool as_tensors)
        : solid(solid)
        , as_tensors(as_tensors)
      {}

      void
      evaluate_vector_field(const dealii::DataPostprocessorInputs::Vector<dim> &inputs,
                            std::vector<dealii::Vector<double>> &computed) const override
      {
        const auto         cell     = inputs.template get_cell<dim>();
        const unsigned int material = cell->material_id();
        for (unsigned int q = 0; q < inputs.solution_gradients.size(); ++q)
          {
            dealii::SymmetricTensor<2, dim> strain;
            for (unsigned int i = 0; i < dim; ++i)
              for (unsigned int j = i; j < dim; ++j)
                strain[i][j] = 0.5 * (inputs.solution_gradients[q][i][j] +
                                      inputs.solution_gradients[q][j][i]);
            const dealii::SymmetricTensor<2, dim> stress = solid.stress(material, strain);
            if (as_tensors)
              for (unsigned int i = 0; i < dim; ++i)
                for (unsigned int j = 0; j < dim; ++j)
                  {
                    computed[q](dim * i + j)             = stress[i][j];
                    computed[q](dim * dim + dim * i + j) = strain[i][j];
                  }
            else
              {
                const std::array<double, 6> s = voigt(stress), e = voigt(strain);
                for (unsigned int k = 0; k < 6; ++k)
                  {
                    computed[q](k)     = s[k];
                    computed[q](6 + k) = e[k];
                  }
              }
          }
      }

      std::vector<std::string>
      get_names() const override
      {
        if (!as_tensors)
          {
            std::vector<std::string> names;
            for (const char *field : {"stress_", "strain_"})
              for (const char *component : {"xx", "yy", "zz", "yz", "xz", "xy"})
                names.push_back(std::string(field) + component);
            return names;
          }
        std::vector<std::string> names(dim * dim, "stress");
        names.insert(names.end(), dim * dim, "strain");
        return names;
      }

      std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation>
      get_data_component_interpretation() const override
      {
        if (!as_tensors)
          return std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation>(
            12, dealii::DataComponentInterpretation::component_is_scalar);
        return std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation>(
          2 * dim * dim, dealii::DataComponentInterpretation::component_is_part_of_tensor);
      }

      dealii::UpdateFlags
      get_needed_update_flags() const override
      {
        return dealii::update_gradients;
      }

    private:
      const ElasticSolid::Implementation &solid;
      const bool                          as_tensors;
    };

  } // namespace



  std::vector<InterfaceVertex>
  ElasticSolid::Implementation::boundary_vertices(const unsigned int boundary_id) const
  {
    // Every rank lists the vertices of the boundary faces of its own cells (values from the
    // ghosted vectors, which hold every dof of those cells); rank 0 merges them by id, so a
    // vertex shared by cells or ranks appears once.
    constexpr unsigned int per_vertex = 16;
    std::vector<double>    local;
    std::map<dealii::types::global_dof_index, bool> listed;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary() && face->boundary_id() == boundary_id)
            for (const unsigned int v : face->vertex_indices())
              {
                const dealii::types::global_dof_index x = face->vertex_dof_index(v, 0);
                if (!listed.emplace(x, true).second)
                  continue;
                const dealii::Point<dim> p = face->vertex(v);
                local.push_back(static_cast<double>(x));
                for (unsigned int d = 0; d < dim; ++d)
                  local.push_back(p[d]);
                for (unsigned int d = 0; d < dim; ++d)
                  local.push_back(ghosted_displacement[face->vertex_dof_index(v, d)]);
                for (unsigned int d = 0; d < dim; ++d)
                  local.push_back(ghosted_velocity[face->vertex_dof_index(v, d)]);
                for (unsigned int d = 0; d < dim; ++d)
                  local.push_back(ghosted_acceleration[face->vertex_dof_index(v, d)]);
                for (unsigned int d = 0; d < dim; ++d)
                  local.push_back(ghosted_mass_diagonal[face->vertex_dof_index(v, d)]);
              }

    const std::vector<std::vector<double>> all =
      dealii::Utilities::MPI::gather(mpi_communicator, local, 0);
    std::map<std::uint64_t, InterfaceVertex> merged;
    for (const std::vector<double> &from_rank : all)
      for (std::size_t i = 0; i + per_vertex <= from_rank.size(); i += per_vertex)
        {
          InterfaceVertex vertex;
          vertex.id = static_cast<std::uint64_t>(from_rank[i]);
          for (unsigned int d = 0; d < dim; ++d)
            {
              vertex.position[d]     = from_rank[i + 1 + d];
              vertex.displacement[d] = from_rank[i + 4 + d];
              vertex.velocity[d]     = from_rank[i + 7 + d];
              vertex.acceleration[d] = from_rank[i + 10 + d];
              vertex.mass[d]         = from_rank[i + 13 + d];
            }
          merged.emplace(vertex.id, vertex);
        }
    std::vector<InterfaceVertex> result;
    result.reserve(merged.size());
    for (const auto &entry : merged)
      result.push_back(entry.second);
    return result;
  }



  std::vector<InterfaceFace>
  ElasticSolid::Implementation::boundary_faces(const unsigned int boundary_id) const
  {
    // Each active boundary face belongs to exactly one (locally owned) cell. Per face: the
    // centre and the four vertex ids in cyclic order (deal.II numbers a face's vertices
    // lexicographically: 0, 1, 3, 2 go around it).
    constexpr unsigned int per_face = 7;
    std::vector<double>    local;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary() && face->boundary_id() == boundary_id)
            {
              const dealii::Point<dim> c = face->center();
              local.insert(local.end(), {c[0], c[1], c[2]});
              for (const unsigned int v : {0u, 1u, 3u, 2u})
                local.push_back(static_cast<double>(face->vertex_dof_index(v, 0)));
            }
    const std::vector<std::vector<double>> all =
      dealii::Utilities::MPI::gather(mpi_communicator, local, 0);
    std::vector<std::pair<std::array<double, 3>, InterfaceFace>> faces;
    for (const std::vector<double> &from_rank : all)
      for (std::size_t i = 0; i + per_face <= from_rank.size(); i += per_face)
        {
          InterfaceFace face;
          for (unsigned int k = 0; k < 4; ++k)
            face.vertex_ids[k] = static_cast<std::uint64_t>(from_rank[i + 3 + k]);
          faces.push_back({{{from_rank[i + 2], from_rank[i + 1], from_rank[i]}}, face});
        }
    std::sort(faces.begin(), faces.end(), [](const auto &a, const auto &b) { return a.first < b.first; });
    std::vector<InterfaceFace> result;
    result.reserve(faces.size());
    for (const auto &f : faces)
      result.push_back(f.second);
    return result;
  }



  void
  ElasticSolid::Implementation::set_vertex_forces(const std::vector<std::uint64_t> &ids,
                                                  const std::vector<Point3>        &forces)
  {
    AssertThrow(ids.size() == forces.size(),
                dealii::ExcMessage("ElasticSolid::set_vertex_forces: " + std::to_string(ids.size()) +
                                   " ids but " + std::to_string(forces.size()) + " forces."));
    // Ids are dof indices, exact in a double below 2^53.
    std::vector<double> local;
    local.reserve(4 * ids.size());
    for (std::size_t i = 0; i < ids.size(); ++i)
      {
        local.push_back(static_cast<double>(ids[i]));
        local.insert(local.end(), forces[i].begin(), forces[i].end());
      }
    const std::vector<std::vector<double>> all =
      dealii::Utilities::MPI::all_gather(mpi_communicator, local);

    // Each vertex's force is added once, by the rank that owns its x-dof; the hanging-node
    // constraints send a force on a hanging vertex to its masters (possibly on other ranks,
    // which Epetra_FEVector collects at compress()).
    vertex_force = 0.;
    std::uint64_t                                given = 0, applied = 0;
    double                                       unknown_id = -1.;
    dealii::Vector<double>                       f(dim);
    std::vector<dealii::types::global_dof_index> dofs(dim);
    for (const std::vector<double> &from_rank : all)
      for (std::size_t i = 0; i + 4 <= from_rank.size(); i += 4)
        {
          ++given;
          const auto id = static_cast<dealii::types::global_dof_index>(from_rank[i]);
          if (id >= dof_handler.n_dofs() || !locally_owned_dofs.is_element(id))
            continue;
          const auto vertex = owned_vertex_dofs.find(id);
          if (vertex == owned_vertex_dofs.end())
            {
              unknown_id = from_rank[i];
              continue;
            }
          for (unsigned int d = 0; d < dim; ++d)
            {
              f[d]    = from_rank[i + 1 + d];
              dofs[d] = vertex->second[d];
            }
          hanging_node_constraints.distribute_local_to_global(f, dofs, vertex_force);
          ++applied;
        }
    vertex_force.compress(dealii::VectorOperation::add);

    applied    = dealii::Utilities::MPI::sum(applied, mpi_communicator);
    unknown_id = dealii::Utilities::MPI::max(unknown_id, mpi_communicator);
    AssertThrow(applied == given,
                dealii::ExcMessage("ElasticSolid::set_vertex_forces: " + std::to_string(given - applied) +
                                   " of " + std::to_string(given) +
                                   " ids are not mesh vertices" +
                                   (unknown_id >= 0. ? " (e.g. id " +
                                                         std::to_string(static_cast<std::uint64_t>(unknown_id)) + ")" :
                                                       "") +
                                   "; take the ids from boundary_vertices()."));
  }



  Point3
  ElasticSolid::Implementation::total_vertex_force() const
  {
    return component_sums(vertex_force);
  }



  std::vector<PointValues>
  ElasticSolid::Implementation::point_values(const std::vector<Point3> &points) const
  {
    const unsigned int rank    = dealii::Utilities::MPI::this_mpi_process(mpi_communicator);
    const unsigned int n_ranks = dealii::Utilities::MPI::n_mpi_processes(mpi_communicator);

    if (points != cached_points)
      {
        // Locate each point in a locally owned cell; the lowest rank that finds one evaluates.
        cached_cells.assign(points.size(), {dof_handler.end(), dealii::Point<dim>()});
        std::vector<unsigned int> finder(points.size(), n_ranks);
        for (std::size_t k = 0; k < points.size(); ++k)
          {
            const dealii::Point<dim> p(points[k][0], points[k][1], points[k][2]);
            try
              {
                const auto found = dealii::GridTools::find_active_cell_around_point(mapping, dof_handler, p);
                if (found.first.state() == dealii::IteratorState::valid && found.first->is_locally_owned())
                  {
                    cached_cells[k] = found;
                    finder[k]       = rank;
                  }
              }
            catch (const std::exception &)
              {
                // Not in this rank's part of the mesh (nor in any, if no rank finds it).
              }
          }
        std::vector<unsigned int> lowest(points.size());
        dealii::Utilities::MPI::min(finder, mpi_communicator, lowest);
        for (std::size_t k = 0; k < points.size(); ++k)
          {
            std::ostringstream message;
            message << "ElasticSolid::point_values: point " << k + 1 << " at (" << points[k][0] << ", "
                    << points[k][1] << ", " << points[k][2]
                    << ") m lies outside the mesh (or in the DEM zone cavity). The domain is x in ["
                    << parameters.domain.x_range[0] << ", " << parameters.domain.x_range[1] << "], y in ["
                    << parameters.domain.y_range[0] << ", " << parameters.domain.y_range[1] << "], z in ["
                    << -parameters.domain.total_thickness() << ", 0].";
            AssertThrow(lowest[k] < n_ranks, dealii::ExcMessage(message.str()));
          }
        cached_owned.assign(points.size(), false);
        for (std::size_t k = 0; k < points.size(); ++k)
          cached_owned[k] = (lowest[k] == rank);
        cached_points = points;
      }

    constexpr unsigned int per_point = 19;
    std::vector<double>    local(per_point * points.size(), 0.);
    const dealii::FEValuesExtractors::Vector extractor(0);
    for (std::size_t k = 0; k < points.size(); ++k)
      if (cached_owned[k])
        {
          const auto &[cell, reference] = cached_cells[k];
          const dealii::Quadrature<dim> at_point(std::vector<dealii::Point<dim>>(1, reference));
          dealii::FEValues<dim>         fe_values(mapping,
                                          fe,
                                          at_point,
                                          dealii::update_values | dealii::update_gradients);
          fe_values.reinit(cell);
          std::vector<dealii::Tensor<1, dim>>          u(1), v(1);
          std::vector<dealii::SymmetricTensor<2, dim>> strain(1), geostatic_strain(1);
          fe_values[extractor].get_function_values(ghosted_displacement, u);
          fe_values[extractor].get_function_values(ghosted_velocity, v);
          fe_values[extractor].get_function_symmetric_gradients(ghosted_displacement, strain);
          fe_values[extractor].get_function_symmetric_gradients(ghosted_geostatic_displacement,
                                                                geostatic_strain);
          const unsigned int    m      = cell->material_id();
          const auto            sigma  = voigt(stress(m, strain[0]));
          const auto            total  = voigt(stress(m, strain[0] + geostatic_strain[0]));
          double               *values = &local[per_point * k];
          for (unsigned int d = 0; d < dim; ++d)
            {
              values[d]     = u[0][d];
              values[3 + d] = v[0][d];
            }
          for (unsigned int c = 0; c < 6; ++c)
            {
              values[6 + c]  = sigma[c];
              values[12 + c] = total[c];
            }
          values[18] = m;
        }
    std::vector<double> global(local.size());
    dealii::Utilities::MPI::sum(local, mpi_communicator, global);

    std::vector<PointValues> result(points.size());
    for (std::size_t k = 0; k < points.size(); ++k)
      {
        const double *values = &global[per_point * k];
        for (unsigned int d = 0; d < dim; ++d)
          {
            result[k].displacement[d] = values[d];
            result[k].velocity[d]     = values[3 + d];
          }
        for (unsigned int c = 0; c < 6; ++c)
          {
            result[k].stress[c]       = values[6 + c];
            result[k].total_stress[c] = values[12 + c];
          }
        result[k].material_id = static_cast<unsigned int>(values[18]);
      }
    return result;
  }



  void
  ElasticSolid::Implementation::write_output(const std::string &directory_in,
                                             const unsigned int index) const
  {
    const std::string directory =
      directory_in.empty() ? "./" : (directory_in.back() == '/' ? directory_in : directory_in + "/");

    // Stress and strain of the total field (geostatic + loads).
    Vector total(locally_owned_dofs, mpi_communicator);
    total = displacement;
    total += geostatic_displacement;
    Vector ghosted_total(locally_owned_dofs, locally_relevant_dofs, mpi_communicator);
    ghosted_total = total;

    dealii::Vector<float> material(triangulation.n_active_cells());
    dealii::Vector<float> rank(triangulation.n_active_cells());
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          material(cell->active_cell_index()) = cell->material_id();
          rank(cell->active_cell_index())     = triangulation.locally_owned_subdomain();
        }

    // The fields of one snapshot; stress and strain as tensors or as scalars.
    const StressStrainPostprocessor stress_tensors(*this, true), stress_scalars(*this, false);
    const auto fill = [&](dealii::DataOut<dim> &data_out, const StressStrainPostprocessor &stress_strain) {
      data_out.attach_dof_handler(dof_handler);
      const std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation>
        vector_field(dim, dealii::DataComponentInterpretation::component_is_part_of_vector);
      data_out.add_data_vector(ghosted_displacement,
                               std::vector<std::string>(dim, "displacement"),
                               dealii::DataOut<dim>::type_dof_data,
                               vector_field);
      data_out.add_data_vector(ghosted_velocity,
                               std::vector<std::string>(dim, "velocity"),
                               dealii::DataOut<dim>::type_dof_data,
                               vector_field);
      data_out.add_data_vector(ghosted_total, stress_strain);
      data_out.add_data_vector(material, "material_id");
      data_out.add_data_vector(rank, "mpi_rank");
      data_out.build_patches(mapping, parameters.degree);
    };

    dealii::DataOut<dim> data_out;
    fill(data_out, stress_tensors);
    const std::string pvtu =
      data_out.write_vtu_with_pvtu_record(directory, "solution", index, mpi_communicator, 4, 0);

    pvd_records.emplace_back(current_time, pvtu);
    if (dealii::Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
      {
        std::ofstream pvd(directory + "solution.pvd");
        AssertThrow(pvd, dealii::ExcMessage("Cannot write " + directory + "solution.pvd."));
        dealii::DataOutBase::write_pvd_record(pvd, pvd_records);
      }

    if (parameters.write_xdmf)
      {
        // One HDF5 file per snapshot, written by all ranks together, and the XDMF index of
        // all snapshots so far, rewritten each time like the pvd. Vertices are kept per cell
        // (not merged), so cell fields (material, rank) and the cell-wise stress stay exact,
        // as in the VTU.
        dealii::DataOut<dim> xdmf_out;
        fill(xdmf_out, stress_scalars);
        dealii::DataOutBase::DataOutFilter filter(
          dealii::DataOutBase::DataOutFilterFlags(/*filter_duplicate_vertices=*/false, /*xdmf_hdf5_output=*/true));
        xdmf_out.write_filtered_data(filter);
        const std::string h5 = "solution_" + dealii::Utilities::int_to_string(index, 4) + ".h5";
        xdmf_out.write_hdf5_parallel(filter, directory + h5, mpi_communicator);
        xdmf_entries.push_back(xdmf_out.create_xdmf_entry(filter, h5, current_time, mpi_communicator));
        xdmf_out.write_xdmf_file(xdmf_entries, directory + "solution.xdmf", mpi_communicator);
      }
  }



  std::pair<std::uint64_t, double>
  ElasticSolid::Implementation::boundary_face_count_and_area(const unsigned int boundary_id) const
  {
    std::uint64_t count = 0;
    double        area  = 0.;
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary() && face->boundary_id() == boundary_id)
            {
              ++count;
              area += face->measure();
            }
    return {dealii::Utilities::MPI::sum(count, mpi_communicator),
            dealii::Utilities::MPI::sum(area, mpi_communicator)};
  }



  double
  ElasticSolid::Implementation::minimum_cell_diameter() const
  {
    double h = std::numeric_limits<double>::max();
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        h = std::min(h, cell->diameter());
    return dealii::Utilities::MPI::min(h, mpi_communicator);
  }
} // namespace interlock::fem
