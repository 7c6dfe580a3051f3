// ElasticSolid: setup, assembly, static and Newmark solves. Output, point values and the
// coupling interface are in elastic_solid_io.cc.

#include <fem/elastic_solid_implementation.h>
#include <fem/layered_mesh.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/fe_values_extractors.h>

#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/vector.h>

#include <deal.II/numerics/vector_tools_boundary.h>

#include <Epetra_MultiVector.h>
#include <Teuchos_ParameterList.hpp>

#include <array>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace interlock::fem
{
  namespace
  {
    constexpr unsigned int dim = ElasticSolid::Implementation::dim;

    double
    seconds_since(const std::chrono::steady_clock::time_point start)
    {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }

    const ElasticSolidParameters &
    checked(const ElasticSolidParameters &parameters)
    {
      parameters.check();
      return parameters;
    }

    // True where a point of the top surface lies in the footprint of @p load.
    bool
    in_footprint(const SurfaceLoad &load, const dealii::Point<dim> &p)
    {
      if (load.shape == SurfaceLoad::Shape::rectangle)
        return p[0] >= load.rectangle[0] && p[0] <= load.rectangle[1] &&
               p[1] >= load.rectangle[2] && p[1] <= load.rectangle[3];
      const double dx = p[0] - load.centre[0], dy = p[1] - load.centre[1];
      return dx * dx + dy * dy <= load.radius * load.radius;
    }
  } // namespace



  ElasticSolid::Implementation::Implementation(const ElasticSolidParameters &parameters_in,
                                               const MPI_Comm mpi_communicator_in)
    : parameters(checked(parameters_in))
    , mpi_communicator(mpi_communicator_in)
    , pcout(std::cout,
            parameters.verbose &&
              dealii::Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
    , triangulation(mpi_communicator)
    , fe(dealii::FE_Q<dim>(parameters.degree), dim)
    , dof_handler(triangulation)
  {
    for (const Layer &layer : parameters.domain.layers)
      {
        lame_lambda.push_back(layer.material.lame_lambda());
        lame_mu.push_back(layer.material.shear_modulus());
        if (layer.material.rayleigh_alpha > 0. || layer.material.rayleigh_beta > 0.)
          has_damping = true;
      }
    for (const FaceCondition c : parameters.face_conditions)
      if (c == FaceCondition::absorbing)
        has_absorbing_faces = has_damping = true;
  }



  dealii::SymmetricTensor<2, ElasticSolid::Implementation::dim>
  ElasticSolid::Implementation::stress(const unsigned int                     material_id,
                                       const dealii::SymmetricTensor<2, dim> &strain) const
  {
    return lame_lambda[material_id] * dealii::trace(strain) *
             dealii::unit_symmetric_tensor<dim>() +
           2. * lame_mu[material_id] * strain;
  }



  void
  ElasticSolid::Implementation::make_mesh()
  {
    // Rectangular footprints' edges become mesh lines, so their load is integrated exactly.
    std::vector<double> x_lines, y_lines;
    for (const SurfaceLoad &load : parameters.surface_loads)
      if (load.shape == SurfaceLoad::Shape::rectangle)
        {
          x_lines.insert(x_lines.end(), {load.rectangle[0], load.rectangle[1]});
          y_lines.insert(y_lines.end(), {load.rectangle[2], load.rectangle[3]});
        }
    make_layered_mesh(parameters.domain, x_lines, y_lines, triangulation);
  }



  void
  ElasticSolid::Implementation::setup_dofs()
  {
    // Wall times of the pieces, for the verbose report.
    std::ostringstream pieces;
    pieces << std::setprecision(3) << "ElasticSolid: dof setup:";
    auto       start = std::chrono::steady_clock::now();
    const auto lap   = [&](const char *what) {
      pieces << ' ' << what << ' ' << seconds_since(start) << " s";
      start = std::chrono::steady_clock::now();
    };

    dof_handler.distribute_dofs(fe);
    locally_owned_dofs    = dof_handler.locally_owned_dofs();
    locally_relevant_dofs = dealii::DoFTools::extract_locally_relevant_dofs(dof_handler);

    // Component, support point and vertex dofs of the owned dofs.
    const unsigned int n_owned = locally_owned_dofs.n_elements();
    owned_dof_component.assign(n_owned, 0);
    owned_dof_support_point.assign(n_owned, dealii::Point<dim>());
    owned_vertex_dofs.clear();
    {
      const dealii::Quadrature<dim> support(fe.get_unit_support_points());
      dealii::FEValues<dim> fe_values(mapping, fe, support, dealii::update_quadrature_points);
      std::vector<dealii::types::global_dof_index> dofs(fe.n_dofs_per_cell());
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            cell->get_dof_indices(dofs);
            for (unsigned int i = 0; i < dofs.size(); ++i)
              if (locally_owned_dofs.is_element(dofs[i]))
                {
                  const auto k             = locally_owned_dofs.index_within_set(dofs[i]);
                  owned_dof_component[k]   = fe.system_to_component_index(i).first;
                  owned_dof_support_point[k] = fe_values.quadrature_point(i);
                }
            for (const unsigned int v : cell->vertex_indices())
              {
                const auto x = cell->vertex_dof_index(v, 0);
                if (locally_owned_dofs.is_element(x))
                  owned_vertex_dofs[x] = {{x, cell->vertex_dof_index(v, 1), cell->vertex_dof_index(v, 2)}};
              }
          }
    }

    lap("distribute + support points");

    hanging_node_constraints.clear();
    hanging_node_constraints.reinit(locally_relevant_dofs);
    dealii::DoFTools::make_hanging_node_constraints(dof_handler, hanging_node_constraints);
    hanging_node_constraints.close();

    // Hanging nodes first, then the faces: interpolate_boundary_values leaves dofs that are
    // already constrained alone, and a hanging dof on a fixed face hangs from fixed dofs.
    const dealii::Functions::ZeroFunction<dim> zero(dim);
    for (const bool static_case : {true, false})
      {
        dealii::AffineConstraints<double> &c = static_case ? static_constraints : dynamic_constraints;
        c.clear();
        c.reinit(locally_relevant_dofs);
        dealii::DoFTools::make_hanging_node_constraints(dof_handler, c);
        for (unsigned int f = 0; f < 6; ++f)
          {
            FaceCondition condition = parameters.face_conditions[f];
            if (condition == FaceCondition::absorbing)
              condition = static_case ? FaceCondition::roller : FaceCondition::free;
            if (condition == FaceCondition::fixed)
              dealii::VectorTools::interpolate_boundary_values(mapping, dof_handler, f, zero, c);
            else if (condition == FaceCondition::roller)
              {
                // Faces 2d, 2d+1 are normal to axis d.
                const dealii::FEValuesExtractors::Scalar normal_component(f / 2);
                dealii::VectorTools::interpolate_boundary_values(
                  mapping, dof_handler, f, zero, c, fe.component_mask(normal_component));
              }
          }
        c.close();
      }

    lap("constraints");

    // One Trilinos sparsity pattern (Epetra graph) for every matrix: built once, then each
    // matrix only allocates its values. Rows of ghost dofs are sent to their owners at compress().
    dealii::TrilinosWrappers::SparsityPattern sparsity(locally_owned_dofs,
                                                       locally_owned_dofs,
                                                       locally_relevant_dofs,
                                                       mpi_communicator);
    dealii::DoFTools::make_sparsity_pattern(dof_handler,
                                            sparsity,
                                            hanging_node_constraints,
                                            /*keep_constrained_dofs=*/true,
                                            dealii::Utilities::MPI::this_mpi_process(mpi_communicator));
    sparsity.compress();
    lap("sparsity pattern");
    stiffness.reinit(sparsity);
    mass.reinit(sparsity);
    if (has_absorbing_faces)
      static_stiffness.reinit(sparsity);
    if (has_damping)
      damping.reinit(sparsity);
    lap("matrices");

    for (Vector *v : {&gravity_load,
                      &vertex_force,
                      &displacement,
                      &velocity,
                      &acceleration,
                      &geostatic_displacement,
                      &work_rhs,
                      &work_m,
                      &work_c,
                      &previous_load,
                      &current_load,
                      &old_displacement,
                      &old_velocity,
                      &vertex_force_in_state,
                      &mass_diagonal})
      v->reinit(locally_owned_dofs, mpi_communicator);
    surface_load_vectors.assign(parameters.surface_loads.size(), gravity_load);
    traction_load_vectors.assign(parameters.boundary_tractions.size(), gravity_load);
    for (Vector *v : {&ghosted_displacement, &ghosted_velocity, &ghosted_acceleration, &ghosted_geostatic_displacement,
                      &ghosted_mass_diagonal})
      v->reinit(locally_owned_dofs, locally_relevant_dofs, mpi_communicator);

    // Rigid-body modes for ML (translations and rotations about the domain's centre): the
    // near-null space of elasticity, without which smoothed aggregation converges slowly.
    const dealii::Point<dim> centre(0.5 * (parameters.domain.x_range[0] + parameters.domain.x_range[1]),
                                    0.5 * (parameters.domain.y_range[0] + parameters.domain.y_range[1]),
                                    -0.5 * parameters.domain.total_thickness());
    rigid_body_modes.assign(6 * std::size_t(n_owned), 0.);
    for (unsigned int k = 0; k < n_owned; ++k)
      {
        const unsigned int       c = owned_dof_component[k];
        const dealii::Tensor<1, dim> x = owned_dof_support_point[k] - centre;
        rigid_body_modes[c * std::size_t(n_owned) + k] = 1.;
        // Rotations about z, x, y: (−y, x, 0), (0, −z, y), (z, 0, −x).
        const double rz[3] = {-x[1], x[0], 0.};
        const double rx[3] = {0., -x[2], x[1]};
        const double ry[3] = {x[2], 0., -x[0]};
        rigid_body_modes[3 * std::size_t(n_owned) + k] = rz[c];
        rigid_body_modes[4 * std::size_t(n_owned) + k] = rx[c];
        rigid_body_modes[5 * std::size_t(n_owned) + k] = ry[c];
      }
    lap("vectors + rigid-body modes");
    pcout << pieces.str() << std::endl;
  }



  void
  ElasticSolid::Implementation::assemble_system()
  {
    const dealii::QGauss<dim>     quadrature(fe.degree + 1);
    const dealii::QGauss<dim - 1> face_quadrature(fe.degree + 1);
    // Faces cut by a circular footprint's rim: 8 × 8 sub-faces, so that the indicator
    // function integrates the load area to about 1 % of a face (instead of all or nothing
    // per quadrature point).
    const dealii::QIterated<dim - 1> rim_quadrature(dealii::QGauss<1>(2), 8);

    dealii::FEValues<dim> fe_values(mapping,
                                    fe,
                                    quadrature,
                                    dealii::update_values | dealii::update_gradients |
                                      dealii::update_JxW_values);
    const dealii::UpdateFlags face_flags = dealii::update_values | dealii::update_JxW_values |
                                           dealii::update_quadrature_points |
                                           dealii::update_normal_vectors;
    dealii::FEFaceValues<dim> fe_face_values(mapping, fe, face_quadrature, face_flags);
    dealii::FEFaceValues<dim> fe_rim_values(mapping, fe, rim_quadrature, face_flags);

    const unsigned int n = fe.n_dofs_per_cell();
    dealii::FullMatrix<double> cell_stiffness(n, n), cell_mass(n, n), cell_damping(n, n);
    dealii::Vector<double>     cell_gravity(n);
    std::vector<dealii::Vector<double>> cell_surface(parameters.surface_loads.size(),
                                                     dealii::Vector<double>(n));
    std::vector<dealii::Vector<double>> cell_traction(parameters.boundary_tractions.size(),
                                                      dealii::Vector<double>(n));
    std::vector<dealii::types::global_dof_index> dofs(n);
    std::vector<unsigned int>                   component(n);
    for (unsigned int i = 0; i < n; ++i)
      component[i] = fe.system_to_component_index(i).first;
    std::vector<dealii::Tensor<1, dim>> grad(n);
    std::vector<double>                 value(n);

    // With the affine (Q1) mapping, a cell that is a translation of another cell of the same
    // layer has the same element stiffness, mass and weight. The layered mesh is made of such
    // cells, so each layer keeps its last computed cell and reuses its matrices while the
    // next cell's edge vectors match to round-off.
    using CellEdges = std::array<dealii::Tensor<1, dim>, dealii::GeometryInfo<dim>::vertices_per_cell - 1>;
    struct ElementMatrices
    {
      bool                       valid = false;
      CellEdges                  edges;
      dealii::FullMatrix<double> stiffness, mass;
      dealii::Vector<double>     gravity;
    };
    std::vector<ElementMatrices> last_cell(parameters.domain.layers.size());
    const auto edges_of = [](const auto &cell) {
      CellEdges e;
      for (unsigned int v = 1; v < cell->n_vertices(); ++v)
        e[v - 1] = cell->vertex(v) - cell->vertex(0);
      return e;
    };
    const auto is_translation = [](const ElementMatrices &cached, const CellEdges &e) {
      if (!cached.valid)
        return false;
      const double tolerance = 1e-12 * cached.edges.back().norm(); // the cell diagonal
      for (unsigned int v = 0; v < e.size(); ++v)
        if ((e[v] - cached.edges[v]).norm() > tolerance)
          return false;
      return true;
    };

    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const unsigned int m      = cell->material_id();
          const Material    &mat    = parameters.domain.layers[m].material;
          const double       lambda = lame_lambda[m], mu = lame_mu[m], rho = mat.density;

          const CellEdges edges = edges_of(cell);
          ElementMatrices &cached = last_cell[m];
          if (is_translation(cached, edges))
            {
              cell_stiffness = cached.stiffness;
              cell_mass      = cached.mass;
              cell_gravity   = cached.gravity;
            }
          else
            {
              cell_stiffness = 0.;
              cell_mass      = 0.;
              cell_gravity   = 0.;
              fe_values.reinit(cell);
              for (unsigned int q = 0; q < quadrature.size(); ++q)
                {
                  const double JxW = fe_values.JxW(q);
                  for (unsigned int i = 0; i < n; ++i)
                    {
                      grad[i]  = fe_values.shape_grad(i, q);
                      value[i] = fe_values.shape_value(i, q);
                    }
                  // φ_i = N_i e_a, φ_j = N_j e_b (a, b their components):
                  // a(φ_i, φ_j) = λ ∂_a N_i ∂_b N_j + μ (∂_b N_i ∂_a N_j + δ_ab ∇N_i·∇N_j).
                  for (unsigned int i = 0; i < n; ++i)
                    {
                      const unsigned int a = component[i];
                      for (unsigned int j = 0; j <= i; ++j)
                        {
                          const unsigned int b = component[j];
                          double k = lambda * grad[i][a] * grad[j][b] + mu * grad[i][b] * grad[j][a];
                          if (a == b)
                            {
                              k += mu * (grad[i] * grad[j]);
                              cell_mass(i, j) += rho * value[i] * value[j] * JxW;
                            }
                          cell_stiffness(i, j) += k * JxW;
                        }
                      if (a == 2)
                        cell_gravity(i) -= rho * parameters.gravity * value[i] * JxW;
                    }
                }
              for (unsigned int i = 0; i < n; ++i)
                for (unsigned int j = i + 1; j < n; ++j)
                  {
                    cell_stiffness(i, j) = cell_stiffness(j, i);
                    cell_mass(i, j)      = cell_mass(j, i);
                  }
              if (parameters.lumped_mass)
                for (unsigned int i = 0; i < n; ++i)
                  {
                    double row = 0.;
                    for (unsigned int j = 0; j < n; ++j)
                      row += cell_mass(i, j), cell_mass(i, j) = 0.;
                    cell_mass(i, i) = row;
                  }
              cached.valid     = true;
              cached.edges     = edges;
              cached.stiffness = cell_stiffness;
              cached.mass      = cell_mass;
              cached.gravity   = cell_gravity;
            }

          if (has_damping)
            {
              // Rayleigh damping of this layer, C_e = α M_e + β K_e.
              for (unsigned int i = 0; i < n; ++i)
                for (unsigned int j = 0; j < n; ++j)
                  cell_damping(i, j) =
                    mat.rayleigh_alpha * cell_mass(i, j) + mat.rayleigh_beta * cell_stiffness(i, j);
            }

          for (auto &v : cell_surface)
            v = 0.;
          for (auto &v : cell_traction)
            v = 0.;
          bool has_surface_load = false, has_traction = false;

          for (const unsigned int f : cell->face_indices())
            {
              if (!cell->face(f)->at_boundary())
                continue;
              const unsigned int id = cell->face(f)->boundary_id();

              // Lysmer–Kuhlemeyer: traction −(ρ c_p v_n n + ρ c_s v_t) on absorbing faces.
              if (id < 6 && parameters.face_conditions[id] == FaceCondition::absorbing)
                {
                  fe_face_values.reinit(cell, f);
                  const double c_p = mat.p_wave_speed(), c_s = mat.s_wave_speed();
                  for (unsigned int q = 0; q < face_quadrature.size(); ++q)
                    {
                      const dealii::Tensor<1, dim> &normal = fe_face_values.normal_vector(q);
                      const double                  JxW    = fe_face_values.JxW(q);
                      for (unsigned int i = 0; i < n; ++i)
                        {
                          const double Ni = fe_face_values.shape_value(i, q);
                          if (Ni == 0.)
                            continue;
                          for (unsigned int j = 0; j < n; ++j)
                            {
                              const double Nj = fe_face_values.shape_value(j, q);
                              const double nn = normal[component[i]] * normal[component[j]];
                              const double tt = (component[i] == component[j] ? 1. : 0.) - nn;
                              cell_damping(i, j) += rho * (c_p * nn + c_s * tt) * Ni * Nj * JxW;
                            }
                        }
                    }
                }

              if (id == boundary_id::top)
                for (unsigned int l = 0; l < parameters.surface_loads.size(); ++l)
                  {
                    const SurfaceLoad &load = parameters.surface_loads[l];
                    // Which of the face's vertices lie in the footprint: none (skip), all
                    // (ordinary quadrature) or some (a circle's rim: fine quadrature).
                    unsigned int n_inside = 0;
                    for (const unsigned int v : cell->face(f)->vertex_indices())
                      n_inside += in_footprint(load, cell->face(f)->vertex(v)) ? 1 : 0;
                    const bool rim = (load.shape == SurfaceLoad::Shape::circle) && n_inside > 0 &&
                                     n_inside < cell->face(f)->n_vertices();
                    if (n_inside == 0 && load.shape == SurfaceLoad::Shape::rectangle)
                      continue;
                    if (n_inside == 0)
                      {
                        // A circle smaller than the face may hide inside it.
                        const dealii::Point<dim> c = cell->face(f)->center();
                        if (c.distance(dealii::Point<dim>(load.centre[0], load.centre[1], c[2])) >
                            load.radius + cell->face(f)->diameter())
                          continue;
                      }
                    dealii::FEFaceValues<dim> &values =
                      (rim || n_inside == 0) ? fe_rim_values : fe_face_values;
                    values.reinit(cell, f);
                    for (unsigned int q = 0; q < values.n_quadrature_points; ++q)
                      if (in_footprint(load, values.quadrature_point(q)))
                        for (unsigned int i = 0; i < n; ++i)
                          if (component[i] == 2)
                            {
                              cell_surface[l](i) -= load.pressure * values.shape_value(i, q) * values.JxW(q);
                              has_surface_load = true;
                            }
                  }

              for (unsigned int l = 0; l < parameters.boundary_tractions.size(); ++l)
                if (parameters.boundary_tractions[l].boundary_id == id)
                  {
                    fe_face_values.reinit(cell, f);
                    for (unsigned int q = 0; q < face_quadrature.size(); ++q)
                      for (unsigned int i = 0; i < n; ++i)
                        cell_traction[l](i) += parameters.boundary_tractions[l].traction[component[i]] *
                                               fe_face_values.shape_value(i, q) * fe_face_values.JxW(q);
                    has_traction = true;
                  }
            }

          cell->get_dof_indices(dofs);
          dynamic_constraints.distribute_local_to_global(cell_stiffness, dofs, stiffness);
          if (has_absorbing_faces)
            static_constraints.distribute_local_to_global(cell_stiffness, dofs, static_stiffness);
          dynamic_constraints.distribute_local_to_global(cell_mass, dofs, mass);
          if (has_damping)
            dynamic_constraints.distribute_local_to_global(cell_damping, dofs, damping);
          hanging_node_constraints.distribute_local_to_global(cell_gravity, dofs, gravity_load);
          if (has_surface_load)
            for (unsigned int l = 0; l < cell_surface.size(); ++l)
              hanging_node_constraints.distribute_local_to_global(cell_surface[l], dofs, surface_load_vectors[l]);
          if (has_traction)
            for (unsigned int l = 0; l < cell_traction.size(); ++l)
              hanging_node_constraints.distribute_local_to_global(cell_traction[l], dofs, traction_load_vectors[l]);
        }

    for (Matrix *m : {&stiffness, &mass})
      m->compress(dealii::VectorOperation::add);
    // The mass on each dof's diagonal, 0 where the dof is constrained (the coupling's nodal
    // masses; with lumped mass, the whole mass of the dof).
    for (const auto dof : locally_owned_dofs)
      mass_diagonal[dof] = dynamic_constraints.is_constrained(dof) ? 0. : mass.diag_element(dof);
    mass_diagonal.compress(dealii::VectorOperation::insert);
    ghosted_mass_diagonal = mass_diagonal;
    if (has_absorbing_faces)
      static_stiffness.compress(dealii::VectorOperation::add);
    if (has_damping)
      damping.compress(dealii::VectorOperation::add);
    gravity_load.compress(dealii::VectorOperation::add);
    for (Vector &v : surface_load_vectors)
      v.compress(dealii::VectorOperation::add);
    for (Vector &v : traction_load_vectors)
      v.compress(dealii::VectorOperation::add);
  }



  void
  ElasticSolid::Implementation::setup()
  {
    AssertThrow(triangulation.n_levels() == 0,
                dealii::ExcMessage("ElasticSolid::setup() builds the mesh and may be called once."));
    auto start = std::chrono::steady_clock::now();
    make_mesh();
    times.mesh = seconds_since(start);

    start = std::chrono::steady_clock::now();
    setup_dofs();
    times.dofs = seconds_since(start);

    start = std::chrono::steady_clock::now();
    assemble_system();
    times.assembly = seconds_since(start);

    current_time         = 0.;
    step_count           = 0;
    static_amg_built     = false;
    dynamics_initialized = false;
    cached_points.clear();
    update_ghosts();

    // Physics sanity report: what the mesh and time step resolve.
    std::ostringstream s;
    s << std::setprecision(4);
    s << "ElasticSolid: " << triangulation.n_global_active_cells() << " cells, "
      << dof_handler.n_dofs() << " dofs (FE_Q(" << parameters.degree << ")^3) on "
      << dealii::Utilities::MPI::n_mpi_processes(mpi_communicator) << " rank(s); setup "
      << times.mesh << " s mesh, " << times.dofs << " s dofs, " << times.assembly
      << " s assembly\n";
    const double h = minimum_cell_diameter();
    for (const Layer &layer : parameters.domain.layers)
      s << "  layer '" << layer.name << "': c_p " << layer.material.p_wave_speed() << " m/s, c_s "
        << layer.material.s_wave_speed() << " m/s, Courant number c_p dt / h_min "
        << layer.material.p_wave_speed() * parameters.time_step / h << '\n';
    pcout << s.str() << std::flush;
  }



  void
  ElasticSolid::Implementation::build_amg(dealii::TrilinosWrappers::PreconditionAMG &amg,
                                          const Matrix                              &matrix)
  {
    dealii::TrilinosWrappers::PreconditionAMG::AdditionalData data;
    data.elliptic              = true;
    data.higher_order_elements = (parameters.degree > 1);
    data.smoother_sweeps       = parameters.amg_smoother_sweeps;
    data.aggregation_threshold = parameters.amg_aggregation_threshold;
    const dealii::FEValuesExtractors::Vector displacement_extractor(0);
    dealii::DoFTools::extract_constant_modes(dof_handler,
                                             fe.component_mask(displacement_extractor),
                                             data.constant_modes);

    Teuchos::ParameterList               list;
    std::unique_ptr<Epetra_MultiVector> translations;
    data.set_parameters(list, translations, matrix.trilinos_matrix());
    // Replace the three translations deal.II sets by all six rigid-body modes.
    list.set("PDE equations", static_cast<int>(dim));
    list.set("null space: type", "pre-computed");
    list.set("null space: dimension", parameters.amg_rotational_modes ? 6 : 3);
    list.set("null space: vectors", rigid_body_modes.data());
    amg.initialize(matrix, list);
  }



  unsigned int
  ElasticSolid::Implementation::solve_cg(const Matrix                                     &matrix,
                                         Vector                                           &solution,
                                         const Vector                                     &rhs,
                                         const dealii::TrilinosWrappers::PreconditionBase &preconditioner,
                                         const char                                       *what) const
  {
    dealii::SolverControl control(parameters.max_solver_iterations,
                                  parameters.solver_tolerance * rhs.l2_norm());
    dealii::SolverCG<Vector> cg(control);
    bool                     converged = true;
    std::ostringstream       message;
    try
      {
        cg.solve(matrix, solution, rhs, preconditioner);
      }
    catch (const dealii::SolverControl::NoConvergence &e)
      {
        converged = false;
        message << "ElasticSolid: CG (" << what << ") did not converge in " << e.last_step
                << " iterations (residual " << e.last_residual << ", wanted "
                << control.tolerance() << "). Raise " << parameters.prm_path
                << "Solver/Max iterations or loosen " << parameters.prm_path << "Solver/Tolerance.";
      }
    // CG is collective, so every rank takes the same branch.
    AssertThrow(converged, dealii::ExcMessage(message.str()));
    return control.last_step();
  }



  void
  ElasticSolid::Implementation::assemble_load(const double time,
                                              Vector      &load,
                                              const bool   with_vertex_forces,
                                              const bool   with_gravity) const
  {
    load = 0.;
    if (with_gravity && gravity_factor)
      {
        const double factor = gravity_factor(time);
        if (factor != 0.)
          load.add(factor, gravity_load);
      }
    for (unsigned int l = 0; l < surface_load_vectors.size(); ++l)
      {
        const double factor = parameters.surface_loads[l].history.value(time);
        if (factor != 0.)
          load.add(factor, surface_load_vectors[l]);
      }
    for (unsigned int l = 0; l < traction_load_vectors.size(); ++l)
      {
        const double factor = parameters.boundary_tractions[l].history.value(time);
        if (factor != 0.)
          load.add(factor, traction_load_vectors[l]);
      }
    if (with_vertex_forces)
      load.add(1., vertex_force);
  }



  void
  ElasticSolid::Implementation::update_ghosts()
  {
    ghosted_displacement           = displacement;
    ghosted_velocity               = velocity;
    ghosted_acceleration           = acceleration;
    ghosted_geostatic_displacement = geostatic_displacement;
  }



  SolveInfo
  ElasticSolid::Implementation::solve_geostatic()
  {
    AssertThrow(!gravity_factor,
                dealii::ExcMessage("ElasticSolid::solve_geostatic: gravity acts as a load here "
                                   "(set_gravity_factor()), not as a geostatic state."));
    SolveInfo info;
    work_rhs = gravity_load;
    static_constraints.set_zero(work_rhs);
    geostatic_displacement = 0.;
    geostatic_solved       = true;
    if (work_rhs.l2_norm() > 0.)
      {
        if (!static_amg_built)
          {
            const auto start = std::chrono::steady_clock::now();
            build_amg(static_amg, static_matrix());
            static_amg_built            = true;
            info.preconditioner_built   = true;
            info.preconditioner_seconds = seconds_since(start);
          }
        const auto start   = std::chrono::steady_clock::now();
        info.n_iterations  = solve_cg(static_matrix(), geostatic_displacement, work_rhs, static_amg, "geostatic");
        info.solve_seconds = seconds_since(start);
        static_constraints.distribute(geostatic_displacement);
      }
    update_ghosts();
    pcout << "ElasticSolid: geostatic solve, " << info.n_iterations << " CG iterations" << std::endl;
    return info;
  }



  SolveInfo
  ElasticSolid::Implementation::solve_static(const double time)
  {
    SolveInfo  info;
    auto       start = std::chrono::steady_clock::now();
    assemble_load(time, work_rhs);
    static_constraints.set_zero(work_rhs);
    info.assembly_seconds = seconds_since(start);

    displacement = 0.;
    if (work_rhs.l2_norm() > 0.)
      {
        if (!static_amg_built)
          {
            start = std::chrono::steady_clock::now();
            build_amg(static_amg, static_matrix());
            static_amg_built            = true;
            info.preconditioner_built   = true;
            info.preconditioner_seconds = seconds_since(start);
          }
        start              = std::chrono::steady_clock::now();
        info.n_iterations  = solve_cg(static_matrix(), displacement, work_rhs, static_amg, "static");
        info.solve_seconds = seconds_since(start);
        static_constraints.distribute(displacement);
      }
    velocity          = 0.;
    acceleration      = 0.;
    current_time      = time;
    external_work     = 0.;
    dissipated_energy = 0.;
    // The acceleration belongs to the dynamic boundary conditions: recompute it at the next
    // advance(); the effective matrix and its AMG stay.
    dynamics_initialized = false;
    update_ghosts();
    pcout << "ElasticSolid: static solve at t = " << time << " s, " << info.n_iterations
          << " CG iterations" << std::endl;
    return info;
  }



  void
  ElasticSolid::Implementation::reset_state(const double time)
  {
    displacement         = 0.;
    velocity             = 0.;
    acceleration         = 0.;
    current_time         = time;
    external_work        = 0.;
    dissipated_energy    = 0.;
    dynamics_initialized = false;
    update_ghosts();
  }



  void
  ElasticSolid::Implementation::add_uniform_velocity(const Point3 &v)
  {
    const std::string conflict = uniform_motion_conflict(parameters.face_conditions, v);
    AssertThrow(conflict.empty(), dealii::ExcMessage("ElasticSolid::add_uniform_velocity: " + conflict + "."));
    AssertThrow(!dynamics_initialized,
                dealii::ExcMessage("ElasticSolid::add_uniform_velocity: call it before the first advance()."));
    for (unsigned int k = 0; k < owned_dof_component.size(); ++k)
      velocity[locally_owned_dofs.nth_index_in_set(k)] += v[owned_dof_component[k]];
    velocity.compress(dealii::VectorOperation::insert);
    update_ghosts();
  }



  SolveInfo
  ElasticSolid::Implementation::advance()
  {
    SolveInfo    info;
    const double dt = parameters.time_step, beta = parameters.newmark_beta,
                 gamma = parameters.newmark_gamma;
    // Newmark constants (Bathe, Finite Element Procedures, 1996, Table 9.3).
    const double a0 = 1. / (beta * dt * dt), a1 = gamma / (beta * dt), a2 = 1. / (beta * dt),
                 a3 = 1. / (2. * beta) - 1., a4 = gamma / beta - 1.,
                 a5 = dt * (gamma / (2. * beta) - 1.);

    // The effective matrix depends only on Δt: built, with its AMG, once.
    if (effective.m() == 0)
      {
        auto start = std::chrono::steady_clock::now();
        effective.copy_from(stiffness);
        effective.add(a0, mass);
        if (has_damping)
          effective.add(a1, damping);
        info.assembly_seconds = seconds_since(start);
        start                 = std::chrono::steady_clock::now();
        build_amg(effective_amg, effective);
        info.preconditioner_built   = true;
        info.preconditioner_seconds = seconds_since(start);
      }
    if (!dynamics_initialized)
      {
        // Initial acceleration from the equation of motion: M a = F(t) − K u − C v.
        assemble_load(current_time, previous_load);
        dynamic_constraints.set_zero(previous_load);
        work_rhs = previous_load;
        stiffness.vmult(work_m, displacement);
        work_rhs -= work_m;
        if (has_damping)
          {
            damping.vmult(work_c, velocity);
            work_rhs -= work_c;
          }
        dynamic_constraints.set_zero(work_rhs);
        acceleration = 0.;
        if (work_rhs.l2_norm() > 0.)
          {
            dealii::TrilinosWrappers::PreconditionJacobi jacobi;
            jacobi.initialize(mass);
            solve_cg(mass, acceleration, work_rhs, jacobi, "initial acceleration");
            dynamic_constraints.distribute(acceleration);
          }
        dynamics_initialized  = true;
        vertex_force_in_state = vertex_force;
      }
    else if (vertex_forces_step_constant)
      {
        // A jump of the vertex forces at t_n: the acceleration just after it, and the load at
        // t_n as the energy balance sees it.
        work_rhs = vertex_force;
        work_rhs -= vertex_force_in_state;
        dynamic_constraints.set_zero(work_rhs);
        if (work_rhs.linfty_norm() > 0.)
          {
            previous_load += work_rhs;
            dealii::TrilinosWrappers::PreconditionJacobi jacobi;
            jacobi.initialize(mass);
            work_c = 0.;
            solve_cg(mass, work_c, work_rhs, jacobi, "vertex force jump");
            dynamic_constraints.distribute(work_c);
            acceleration += work_c;
          }
        vertex_force_in_state = vertex_force;
      }

    auto start = std::chrono::steady_clock::now();
    // F_{n+1} + M (a0 u + a2 v + a3 a) + C (a1 u + a4 v + a5 a).
    assemble_load(current_time + dt, current_load);
    dynamic_constraints.set_zero(current_load);
    work_rhs = current_load;
    work_m.equ(a0, displacement);
    work_m.add(a2, velocity, a3, acceleration);
    mass.vmult_add(work_rhs, work_m);
    if (has_damping)
      {
        work_c.equ(a1, displacement);
        work_c.add(a4, velocity, a5, acceleration);
        damping.vmult_add(work_rhs, work_c);
      }
    dynamic_constraints.set_zero(work_rhs);
    info.assembly_seconds += seconds_since(start);

    // Start CG from the predictor u + Δt v + Δt²/2 a.
    old_displacement = displacement;
    old_velocity     = velocity;
    displacement.add(dt, velocity, 0.5 * dt * dt, acceleration);
    dynamic_constraints.set_zero(displacement);
    start              = std::chrono::steady_clock::now();
    info.n_iterations  = solve_cg(effective, displacement, work_rhs, effective_amg, "Newmark step");
    info.solve_seconds = seconds_since(start);
    dynamic_constraints.distribute(displacement);

    // a_{n+1} = a0 (u_{n+1} − u_n) − a2 v_n − a3 a_n;  v_{n+1} = v_n + Δt((1−γ) a_n + γ a_{n+1}).
    work_c.equ(a0, displacement);
    work_c.add(-a0, old_displacement, -a2, velocity);
    work_c.add(-a3, acceleration);
    velocity.add(dt * (1. - gamma), acceleration, dt * gamma, work_c);
    acceleration = work_c;

    // Energy balance over the step. Averaging the equations of motion at t_n and t_{n+1} and
    // multiplying by Δu = Δt v̄ (which average acceleration satisfies) gives exactly
    // ΔE = F̄·Δu − Δt v̄ᵀ C v̄, E = ½vᵀMv + ½uᵀKu: external work minus dissipation.
    work_m.equ(1., displacement);
    work_m.add(-1., old_displacement);
    external_work += 0.5 * (previous_load * work_m + current_load * work_m);
    if (has_damping)
      {
        work_c.equ(0.5, old_velocity);
        work_c.add(0.5, velocity);
        dissipated_energy += 2. * dt * quadratic_form(damping, work_c);
      }
    previous_load.swap(current_load);

    current_time += dt;
    ++step_count;
    update_ghosts();
    pcout << "ElasticSolid: Newmark step " << step_count << " to t = " << current_time << " s, "
          << info.n_iterations << " CG iterations"
          << (info.preconditioner_built ? " (effective matrix and AMG built)" : "") << std::endl;
    return info;
  }



  double
  ElasticSolid::Implementation::quadratic_form(const Matrix &A, const Vector &x) const
  {
    // On the unconstrained dofs: the condensed matrix acts on them only (CᵀAC).
    Vector y = x;
    dynamic_constraints.set_zero(y);
    Vector Ay(locally_owned_dofs, mpi_communicator);
    A.vmult(Ay, y);
    return 0.5 * (y * Ay);
  }



  double
  ElasticSolid::Implementation::kinetic_energy() const
  {
    return quadratic_form(mass, velocity);
  }



  double
  ElasticSolid::Implementation::strain_energy() const
  {
    return quadratic_form(stiffness, displacement);
  }



  Point3
  ElasticSolid::Implementation::component_sums(const Vector &v) const
  {
    std::array<double, 3> sums = {{0., 0., 0.}};
    const double         *values = v.trilinos_vector()[0];
    for (unsigned int k = 0; k < owned_dof_component.size(); ++k)
      sums[owned_dof_component[k]] += values[k];
    dealii::Utilities::MPI::sum(dealii::ArrayView<const double>(sums.data(), 3),
                                mpi_communicator,
                                dealii::ArrayView<double>(sums.data(), 3));
    return sums;
  }



  Point3
  ElasticSolid::Implementation::total_surface_load(const double time) const
  {
    Vector load(locally_owned_dofs, mpi_communicator);
    assemble_load(time, load, /*with_vertex_forces=*/false, /*with_gravity=*/false);
    return component_sums(load);
  }



  Point3
  ElasticSolid::Implementation::support_reaction(const std::vector<unsigned int> &boundary_ids) const
  {
    // The dofs the supports hold: all components on a fixed face, the normal one on a roller.
    dealii::IndexSet held(dof_handler.n_dofs());
    for (const unsigned int id : boundary_ids)
      {
        const FaceCondition condition = id < 6 ? parameters.face_conditions[id] : FaceCondition::free;
        AssertThrow(condition == FaceCondition::fixed || condition == FaceCondition::roller,
                    dealii::ExcMessage("ElasticSolid::support_reaction: boundary id " + std::to_string(id) +
                                       " is no fixed or roller face of the block (ids 0-5: X min, X max, "
                                       "Y min, Y max, Bottom, Top; Boundary conditions)."));
        const dealii::ComponentMask mask =
          condition == FaceCondition::fixed ? dealii::ComponentMask(dim, true) :
                                              fe.component_mask(dealii::FEValuesExtractors::Scalar(id / 2));
        held.add_indices(dealii::DoFTools::extract_boundary_dofs(
          dof_handler, mask, {static_cast<dealii::types::boundary_id>(id)}));
      }
    held = held & locally_owned_dofs;

    // The nodal residual r = K u + C v + M a − F of the total state, hanging-node condensed
    // (a hanging dof's share goes to its masters, which may be held).
    const double gravity = parameters.gravity *
                           (gravity_factor ? gravity_factor(current_time) : (geostatic_solved ? 1. : 0.));
    const dealii::QGauss<dim>                 quadrature(fe.degree + 1);
    dealii::FEValues<dim>                     fe_values(mapping, fe, quadrature,
                                    dealii::update_values | dealii::update_gradients |
                                      dealii::update_JxW_values);
    const dealii::FEValuesExtractors::Vector u(0);
    const unsigned int                        n = fe.n_dofs_per_cell(), n_q = quadrature.size();
    std::vector<dealii::SymmetricTensor<2, dim>> strain(n_q), geostatic_strain(n_q), strain_rate(n_q);
    std::vector<dealii::Tensor<1, dim>>          a(n_q), v(n_q);
    dealii::Vector<double>                       cell_residual(n), cell_a(n), cell_v(n);
    std::vector<dealii::types::global_dof_index> dofs(n);
    Vector                                       residual(locally_owned_dofs, mpi_communicator);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const Material &mat = parameters.domain.layers[cell->material_id()].material;
          fe_values.reinit(cell);
          cell->get_dof_indices(dofs);
          fe_values[u].get_function_symmetric_gradients(ghosted_displacement, strain);
          fe_values[u].get_function_symmetric_gradients(ghosted_geostatic_displacement, geostatic_strain);
          fe_values[u].get_function_symmetric_gradients(ghosted_velocity, strain_rate);
          if (parameters.lumped_mass)
            {
              cell->get_dof_values(ghosted_acceleration, cell_a);
              cell->get_dof_values(ghosted_velocity, cell_v);
            }
          else
            {
              fe_values[u].get_function_values(ghosted_acceleration, a);
              fe_values[u].get_function_values(ghosted_velocity, v);
            }
          cell_residual = 0.;
          for (unsigned int q = 0; q < n_q; ++q)
            {
              const dealii::SymmetricTensor<2, dim> sigma =
                stress(cell->material_id(), strain[q] + geostatic_strain[q] + mat.rayleigh_beta * strain_rate[q]);
              // Consistent mass: ρ (a + α v) at the point; lumped: the dof's own mass ρ ∫ N_i
              // times its own a + α v.
              const dealii::Tensor<1, dim> inertia = mat.density * (a[q] + mat.rayleigh_alpha * v[q]);
              const double                 JxW     = fe_values.JxW(q);
              for (unsigned int i = 0; i < n; ++i)
                {
                  const unsigned int c   = fe.system_to_component_index(i).first;
                  const double       N_i = fe_values.shape_value(i, q);
                  const double       m_a = parameters.lumped_mass ?
                                             mat.density * (cell_a(i) + mat.rayleigh_alpha * cell_v(i)) :
                                             inertia[c];
                  cell_residual(i) += (sigma * fe_values[u].symmetric_gradient(i, q) +
                                       N_i * (m_a + (c == 2 ? mat.density * gravity : 0.))) *
                                      JxW;
                }
            }
          hanging_node_constraints.distribute_local_to_global(cell_residual, dofs, residual);
        }
    residual.compress(dealii::VectorOperation::add);
    residual -= vertex_force;

    std::array<double, dim> reaction = {{0., 0., 0.}};
    for (const auto dof : held)
      reaction[owned_dof_component[locally_owned_dofs.index_within_set(dof)]] += residual[dof];
    dealii::Utilities::MPI::sum(dealii::ArrayView<const double>(reaction.data(), dim),
                                mpi_communicator,
                                dealii::ArrayView<double>(reaction.data(), dim));
    return reaction;
  }



  // --- ElasticSolid: forwarding ------------------------------------------------------

  ElasticSolid::ElasticSolid(const ElasticSolidParameters &parameters, const MPI_Comm mpi_communicator)
    : implementation(std::make_unique<Implementation>(parameters, mpi_communicator))
  {}

  ElasticSolid::~ElasticSolid() = default;

  void
  ElasticSolid::setup()
  {
    implementation->setup();
  }

  SolveInfo
  ElasticSolid::solve_geostatic()
  {
    return implementation->solve_geostatic();
  }

  SolveInfo
  ElasticSolid::solve_static(const double time)
  {
    return implementation->solve_static(time);
  }

  void
  ElasticSolid::reset_state(const double time)
  {
    implementation->reset_state(time);
  }

  void
  ElasticSolid::add_uniform_velocity(const Point3 &v)
  {
    implementation->add_uniform_velocity(v);
  }

  void
  ElasticSolid::set_gravity_factor(std::function<double(double)> factor)
  {
    AssertThrow(!implementation->geostatic_solved,
                dealii::ExcMessage("ElasticSolid::set_gravity_factor: the geostatic state already "
                                   "holds gravity (solve_geostatic())."));
    implementation->gravity_factor = std::move(factor);
  }

  double
  ElasticSolid::weight() const
  {
    return -implementation->component_sums(implementation->gravity_load)[2];
  }

  Point3
  ElasticSolid::support_reaction(const unsigned int boundary_id) const
  {
    return implementation->support_reaction(std::vector<unsigned int>{boundary_id});
  }

  Point3
  ElasticSolid::support_reaction(const std::vector<unsigned int> &boundary_ids) const
  {
    return implementation->support_reaction(boundary_ids);
  }

  SolveInfo
  ElasticSolid::advance()
  {
    return implementation->advance();
  }

  double
  ElasticSolid::time() const
  {
    return implementation->current_time;
  }

  unsigned int
  ElasticSolid::n_steps() const
  {
    return implementation->step_count;
  }

  std::vector<InterfaceVertex>
  ElasticSolid::boundary_vertices(const unsigned int boundary_id) const
  {
    return implementation->boundary_vertices(boundary_id);
  }

  std::vector<InterfaceFace>
  ElasticSolid::boundary_faces(const unsigned int boundary_id) const
  {
    return implementation->boundary_faces(boundary_id);
  }

  void
  ElasticSolid::set_vertex_forces(const std::vector<std::uint64_t> &ids,
                                  const std::vector<Point3>        &forces)
  {
    implementation->set_vertex_forces(ids, forces);
  }

  void
  ElasticSolid::set_vertex_forces_step_constant(const bool step_constant)
  {
    implementation->vertex_forces_step_constant = step_constant;
  }

  void
  ElasticSolid::clear_vertex_forces()
  {
    implementation->set_vertex_forces({}, {});
  }

  Point3
  ElasticSolid::total_vertex_force() const
  {
    return implementation->total_vertex_force();
  }

  Point3
  ElasticSolid::total_surface_load(const double time) const
  {
    return implementation->total_surface_load(time);
  }

  std::vector<PointValues>
  ElasticSolid::point_values(const std::vector<Point3> &points) const
  {
    return implementation->point_values(points);
  }

  double
  ElasticSolid::kinetic_energy() const
  {
    return implementation->kinetic_energy();
  }

  double
  ElasticSolid::strain_energy() const
  {
    return implementation->strain_energy();
  }

  double
  ElasticSolid::external_work() const
  {
    return implementation->external_work;
  }

  double
  ElasticSolid::dissipated_energy() const
  {
    return implementation->dissipated_energy;
  }

  void
  ElasticSolid::write_output(const std::string &directory, const unsigned int index) const
  {
    implementation->write_output(directory, index);
  }

  std::uint64_t
  ElasticSolid::n_dofs() const
  {
    return implementation->dof_handler.n_dofs();
  }

  std::uint64_t
  ElasticSolid::n_active_cells() const
  {
    return implementation->triangulation.n_global_active_cells();
  }

  double
  ElasticSolid::minimum_cell_diameter() const
  {
    return implementation->minimum_cell_diameter();
  }

  SetupTimes
  ElasticSolid::setup_times() const
  {
    return implementation->times;
  }

  std::pair<std::uint64_t, double>
  ElasticSolid::boundary_face_count_and_area(const unsigned int boundary_id) const
  {
    return implementation->boundary_face_count_and_area(boundary_id);
  }

  const ElasticSolidParameters &
  ElasticSolid::parameters() const
  {
    return implementation->parameters;
  }
} // namespace interlock::fem
