#include <fem/elastic_column.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/exceptions.h>
#include <deal.II/base/function.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/timer.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/component_mask.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/fe_values_extractors.h>

#include <deal.II/grid/grid_generator.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>

#include <deal.II/numerics/vector_tools_boundary.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace interlock::fem
{
  namespace
  {
    constexpr unsigned int dim = 3;

    // Boundary ids that GridGenerator::subdivided_hyper_rectangle(..., colorize = true)
    // gives the faces of the box: 2d for the face x_d = min, 2d + 1 for x_d = max.
    constexpr dealii::types::boundary_id x_min_id = 0;
    constexpr dealii::types::boundary_id x_max_id = 1;
    constexpr dealii::types::boundary_id y_min_id = 2;
    constexpr dealii::types::boundary_id y_max_id = 3;
    constexpr dealii::types::boundary_id bottom_id = 4;
    constexpr dealii::types::boundary_id top_id = 5;

    std::string
    layer_label(const ConfinedColumnParameters &parameters, const std::size_t i)
    {
      return "ConfinedColumnParameters::layers[" + std::to_string(i) + "] ('" +
             parameters.layers[i].name + "')";
    }

    // Every check names the entry and what would be valid; run() relies on them (no
    // division by zero in the Lamé constants, FE_Q(degree) well defined).
    void
    check_parameters(const ConfinedColumnParameters &parameters)
    {
      using dealii::ExcMessage;

      AssertThrow(!parameters.layers.empty(),
                  ExcMessage("ConfinedColumnParameters::layers is empty: give at least one "
                             "layer (thickness, Young's modulus, Poisson's ratio)."));
      AssertThrow(parameters.layers.size() < dealii::numbers::invalid_material_id,
                  ExcMessage("ConfinedColumnParameters::layers has more layers than "
                             "deal.II material ids can label."));
      for (std::size_t i = 0; i < parameters.layers.size(); ++i)
        {
          const ColumnLayer &layer = parameters.layers[i];
          AssertThrow(std::isfinite(layer.thickness) && layer.thickness > 0.,
                      ExcMessage(layer_label(parameters, i) + ".thickness = " +
                                 std::to_string(layer.thickness) +
                                 " m: a layer thickness must be finite and > 0."));
          AssertThrow(std::isfinite(layer.youngs_modulus) && layer.youngs_modulus > 0.,
                      ExcMessage(layer_label(parameters, i) + ".youngs_modulus = " +
                                 std::to_string(layer.youngs_modulus) +
                                 " Pa: Young's modulus must be finite and > 0."));
          // M = E(1−ν)/((1+ν)(1−2ν)) is finite and positive only for −1 < ν < 0.5;
          // ν = 0.5 is incompressible, which a pure displacement formulation cannot solve.
          AssertThrow(layer.poissons_ratio > -1. && layer.poissons_ratio < 0.5,
                      ExcMessage(layer_label(parameters, i) + ".poissons_ratio = " +
                                 std::to_string(layer.poissons_ratio) +
                                 ": Poisson's ratio must lie in (-1, 0.5); for nearly "
                                 "incompressible soil use a value such as 0.49."));
        }
      AssertThrow(std::isfinite(parameters.surface_pressure),
                  ExcMessage("ConfinedColumnParameters::surface_pressure must be finite (Pa)."));
      AssertThrow(std::isfinite(parameters.width) && parameters.width > 0.,
                  ExcMessage("ConfinedColumnParameters::width = " +
                             std::to_string(parameters.width) + " m: must be finite and > 0."));
      AssertThrow(parameters.n_lateral_cells >= 1,
                  ExcMessage("ConfinedColumnParameters::n_lateral_cells must be >= 1."));
      AssertThrow(parameters.n_cells_per_layer >= 1,
                  ExcMessage("ConfinedColumnParameters::n_cells_per_layer must be >= 1."));
      AssertThrow(parameters.degree >= 1,
                  ExcMessage("ConfinedColumnParameters::degree must be >= 1 (FE_Q degree)."));
      AssertThrow(parameters.solver_tolerance > 0. && parameters.solver_tolerance < 1.,
                  ExcMessage("ConfinedColumnParameters::solver_tolerance = " +
                             std::to_string(parameters.solver_tolerance) +
                             ": the relative CG tolerance must lie in (0, 1)."));
      AssertThrow(parameters.max_solver_iterations >= 1,
                  ExcMessage("ConfinedColumnParameters::max_solver_iterations must be >= 1."));
    }

    const ConfinedColumnParameters &
    checked(const ConfinedColumnParameters &parameters)
    {
      check_parameters(parameters);
      return parameters;
    }
  } // namespace



  double
  constrained_modulus(const double youngs_modulus, const double poissons_ratio)
  {
    return youngs_modulus * (1. - poissons_ratio) /
           ((1. + poissons_ratio) * (1. - 2. * poissons_ratio));
  }



  double
  confined_column_settlement(const ConfinedColumnParameters &parameters)
  {
    check_parameters(parameters);
    // Uniform σ_zz = −q in every layer, ε_xx = ε_yy = 0, so ε_zz = −q/M_i (verification.md).
    double settlement = 0.;
    for (const ColumnLayer &layer : parameters.layers)
      settlement += parameters.surface_pressure * layer.thickness /
                    constrained_modulus(layer.youngs_modulus, layer.poissons_ratio);
    return settlement;
  }



  class ConfinedColumn::Implementation
  {
  public:
    Implementation(const ConfinedColumnParameters &parameters,
                   const MPI_Comm                  mpi_communicator);

    ConfinedColumnResult
    run();

  private:
    void
    make_grid();
    void
    setup_system();
    void
    assemble_system();
    unsigned int
    solve();
    double
    compute_top_settlement() const;

    const ConfinedColumnParameters parameters;
    const MPI_Comm                 mpi_communicator;

    dealii::ConditionalOStream pcout;
    // Not the MPI-aware TimerOutput: its summary is collective and would hang if only some
    // ranks destroyed this object while unwinding from an exception.
    dealii::TimerOutput computing_timer;

    dealii::parallel::distributed::Triangulation<dim> triangulation;
    const dealii::FESystem<dim>                       fe;
    dealii::DoFHandler<dim>                           dof_handler;

    dealii::IndexSet                  locally_owned_dofs;
    dealii::IndexSet                  locally_relevant_dofs;
    dealii::AffineConstraints<double> constraints;

    dealii::TrilinosWrappers::SparseMatrix system_matrix;
    dealii::TrilinosWrappers::MPI::Vector  system_rhs;
    // Ghosted: holds the locally relevant entries, as the top-face integral reads them.
    dealii::TrilinosWrappers::MPI::Vector locally_relevant_solution;

    // Lamé constants λ_i, μ_i in Pa, indexed by material id (= layer index from the top).
    std::vector<double> lame_lambda;
    std::vector<double> lame_mu;

    std::optional<ConfinedColumnResult> result;
  };



  ConfinedColumn::Implementation::Implementation(const ConfinedColumnParameters &parameters_in,
                                                 const MPI_Comm mpi_communicator_in)
    : parameters(checked(parameters_in))
    , mpi_communicator(mpi_communicator_in)
    , pcout(std::cout,
            parameters.verbose &&
              dealii::Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
    , computing_timer(pcout,
                      parameters.verbose ? dealii::TimerOutput::summary :
                                           dealii::TimerOutput::never,
                      dealii::TimerOutput::wall_times)
    , triangulation(mpi_communicator)
    , fe(dealii::FE_Q<dim>(parameters.degree), dim)
    , dof_handler(triangulation)
  {
    for (const ColumnLayer &layer : parameters.layers)
      {
        const double E  = layer.youngs_modulus;
        const double nu = layer.poissons_ratio;
        lame_lambda.push_back(E * nu / ((1. + nu) * (1. - 2. * nu)));
        lame_mu.push_back(E / (2. * (1. + nu)));
      }
  }



  void
  ConfinedColumn::Implementation::make_grid()
  {
    const dealii::TimerOutput::Scope t(computing_timer, "make grid");

    // z points up: the bottom is z = 0 and the loaded top face z = ΣH_i. Layers are given
    // top-down, so the z step sizes run through them in reverse.
    double total_thickness = 0.;
    for (const ColumnLayer &layer : parameters.layers)
      total_thickness += layer.thickness;

    std::vector<std::vector<double>> step_sizes(dim);
    for (unsigned int d = 0; d < 2; ++d)
      step_sizes[d].assign(parameters.n_lateral_cells,
                           parameters.width / parameters.n_lateral_cells);
    for (auto layer = parameters.layers.rbegin(); layer != parameters.layers.rend(); ++layer)
      for (unsigned int c = 0; c < parameters.n_cells_per_layer; ++c)
        step_sizes[2].push_back(layer->thickness / parameters.n_cells_per_layer);

    dealii::GridGenerator::subdivided_hyper_rectangle(
      triangulation,
      step_sizes,
      dealii::Point<dim>(0., 0., 0.),
      dealii::Point<dim>(parameters.width, parameters.width, total_thickness),
      /*colorize=*/true);

    // The coarse mesh is the same on every rank, artificial cells included, so every rank
    // can label all of it. Cell centres lie strictly inside one layer.
    for (const auto &cell : triangulation.active_cell_iterators())
      {
        const double               depth        = total_thickness - cell->center()[2];
        double                     top_of_layer = 0.;
        dealii::types::material_id layer_index  = 0;
        for (; layer_index + 1 < parameters.layers.size(); ++layer_index)
          {
            top_of_layer += parameters.layers[layer_index].thickness;
            if (depth < top_of_layer)
              break;
          }
        cell->set_material_id(layer_index);
      }

    pcout << "ConfinedColumn: " << triangulation.n_global_active_cells() << " cells in "
          << parameters.layers.size() << " layers, " << total_thickness << " m deep, on "
          << dealii::Utilities::MPI::n_mpi_processes(mpi_communicator) << " MPI rank(s)"
          << std::endl;
  }



  void
  ConfinedColumn::Implementation::setup_system()
  {
    const dealii::TimerOutput::Scope t(computing_timer, "setup");

    dof_handler.distribute_dofs(fe);
    locally_owned_dofs    = dof_handler.locally_owned_dofs();
    locally_relevant_dofs = dealii::DoFTools::extract_locally_relevant_dofs(dof_handler);

    locally_relevant_solution.reinit(locally_owned_dofs, locally_relevant_dofs, mpi_communicator);
    system_rhs.reinit(locally_owned_dofs, mpi_communicator);

    constraints.clear();
    constraints.reinit(locally_relevant_dofs);
    dealii::DoFTools::make_hanging_node_constraints(dof_handler, constraints);

    // Bottom first, all components; the rollers then skip the dofs on the bottom edges that
    // are already constrained (to the same zero value).
    const dealii::Functions::ZeroFunction<dim> zero(dim);
    dealii::VectorTools::interpolate_boundary_values(dof_handler, bottom_id, zero, constraints);

    const dealii::FEValuesExtractors::Scalar u_x(0);
    const dealii::FEValuesExtractors::Scalar u_y(1);
    for (const auto id : {x_min_id, x_max_id})
      dealii::VectorTools::interpolate_boundary_values(
        dof_handler, id, zero, constraints, fe.component_mask(u_x));
    for (const auto id : {y_min_id, y_max_id})
      dealii::VectorTools::interpolate_boundary_values(
        dof_handler, id, zero, constraints, fe.component_mask(u_y));
    constraints.close();

    dealii::DynamicSparsityPattern dsp(locally_relevant_dofs);
    dealii::DoFTools::make_sparsity_pattern(dof_handler,
                                            dsp,
                                            constraints,
                                            /*keep_constrained_dofs=*/false);
    dealii::SparsityTools::distribute_sparsity_pattern(dsp,
                                                       locally_owned_dofs,
                                                       mpi_communicator,
                                                       locally_relevant_dofs);
    system_matrix.reinit(locally_owned_dofs, locally_owned_dofs, dsp, mpi_communicator);

    pcout << "ConfinedColumn: " << dof_handler.n_dofs() << " degrees of freedom (FE_Q("
          << parameters.degree << ")^3)" << std::endl;
  }



  void
  ConfinedColumn::Implementation::assemble_system()
  {
    const dealii::TimerOutput::Scope t(computing_timer, "assemble");

    const dealii::QGauss<dim>     quadrature(fe.degree + 1);
    const dealii::QGauss<dim - 1> face_quadrature(fe.degree + 1);

    dealii::FEValues<dim>     fe_values(fe,
                                    quadrature,
                                    dealii::update_gradients | dealii::update_JxW_values);
    dealii::FEFaceValues<dim> fe_face_values(fe,
                                             face_quadrature,
                                             dealii::update_values | dealii::update_JxW_values);

    const unsigned int dofs_per_cell = fe.n_dofs_per_cell();
    const unsigned int n_q_points    = quadrature.size();

    dealii::FullMatrix<double>                   cell_matrix(dofs_per_cell, dofs_per_cell);
    dealii::Vector<double>                       cell_rhs(dofs_per_cell);
    std::vector<dealii::types::global_dof_index> local_dof_indices(dofs_per_cell);

    std::vector<dealii::SymmetricTensor<2, dim>> strain_phi(dofs_per_cell);
    std::vector<double>                          div_phi(dofs_per_cell);

    const dealii::FEValuesExtractors::Vector displacement(0);

    // Traction on the top face, t = σ n = −q e_z (q > 0 pushes down).
    dealii::Tensor<1, dim> top_traction;
    top_traction[2] = -parameters.surface_pressure;

    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell_matrix = 0.;
          cell_rhs    = 0.;
          fe_values.reinit(cell);

          const double lambda = lame_lambda[cell->material_id()];
          const double mu     = lame_mu[cell->material_id()];

          // a(u, v) = ∫ λ (∇·u)(∇·v) + 2μ ε(u):ε(v) dx (Hooke's law, isotropic).
          for (unsigned int q = 0; q < n_q_points; ++q)
            {
              for (unsigned int k = 0; k < dofs_per_cell; ++k)
                {
                  strain_phi[k] = fe_values[displacement].symmetric_gradient(k, q);
                  div_phi[k]    = fe_values[displacement].divergence(k, q);
                }
              const double JxW = fe_values.JxW(q);
              for (unsigned int i = 0; i < dofs_per_cell; ++i)
                for (unsigned int j = 0; j <= i; ++j)
                  cell_matrix(i, j) += (lambda * div_phi[i] * div_phi[j] +
                                        2. * mu * (strain_phi[i] * strain_phi[j])) *
                                       JxW;
            }
          for (unsigned int i = 0; i < dofs_per_cell; ++i)
            for (unsigned int j = i + 1; j < dofs_per_cell; ++j)
              cell_matrix(i, j) = cell_matrix(j, i);

          for (const auto &face : cell->face_iterators())
            if (face->at_boundary() && face->boundary_id() == top_id)
              {
                fe_face_values.reinit(cell, face);
                for (unsigned int q = 0; q < face_quadrature.size(); ++q)
                  for (unsigned int i = 0; i < dofs_per_cell; ++i)
                    cell_rhs(i) += fe_face_values[displacement].value(i, q) * top_traction *
                                   fe_face_values.JxW(q);
              }

          cell->get_dof_indices(local_dof_indices);
          constraints.distribute_local_to_global(
            cell_matrix, cell_rhs, local_dof_indices, system_matrix, system_rhs);
        }

    system_matrix.compress(dealii::VectorOperation::add);
    system_rhs.compress(dealii::VectorOperation::add);
  }



  unsigned int
  ConfinedColumn::Implementation::solve()
  {
    const dealii::TimerOutput::Scope t(computing_timer, "solve");

    dealii::TrilinosWrappers::MPI::Vector distributed_solution(locally_owned_dofs,
                                                               mpi_communicator);

    // Smoothed-aggregation AMG for elasticity needs the near-null space: the three rigid
    // translations (constant modes per component). Rotations are not given; with the
    // lateral rollers and the fixed bottom the column has none to lose.
    dealii::TrilinosWrappers::PreconditionAMG::AdditionalData amg_data;
    const dealii::FEValuesExtractors::Vector displacement(0);
    dealii::DoFTools::extract_constant_modes(dof_handler,
                                             fe.component_mask(displacement),
                                             amg_data.constant_modes);
    amg_data.elliptic              = true;
    amg_data.higher_order_elements = (parameters.degree > 1);
    amg_data.smoother_sweeps       = 2;
    amg_data.aggregation_threshold = 0.02;

    dealii::TrilinosWrappers::PreconditionAMG preconditioner;
    preconditioner.initialize(system_matrix, amg_data);

    dealii::SolverControl solver_control(parameters.max_solver_iterations,
                                         parameters.solver_tolerance * system_rhs.l2_norm());
    dealii::SolverCG<dealii::TrilinosWrappers::MPI::Vector> cg(solver_control);
    // Rethrown with the parameter names a user can change. CG is collective, so every rank
    // takes the same branch.
    bool               converged = true;
    std::ostringstream message;
    try
      {
        cg.solve(system_matrix, distributed_solution, system_rhs, preconditioner);
      }
    catch (const dealii::SolverControl::NoConvergence &e)
      {
        converged = false;
        message << "ConfinedColumn: CG did not converge in " << e.last_step
                << " iterations (residual " << e.last_residual << ", wanted "
                << solver_control.tolerance()
                << "). Raise ConfinedColumnParameters::max_solver_iterations or loosen "
                   "ConfinedColumnParameters::solver_tolerance.";
      }
    AssertThrow(converged, dealii::ExcMessage(message.str()));

    constraints.distribute(distributed_solution);
    locally_relevant_solution = distributed_solution;

    pcout << "ConfinedColumn: CG converged in " << solver_control.last_step()
          << " iterations" << std::endl;
    return solver_control.last_step();
  }



  double
  ConfinedColumn::Implementation::compute_top_settlement() const
  {
    // s = −(1/A) ∫_top u_z dA: the mean over the face, which is also the value everywhere
    // on it for the exact solution.
    const dealii::QGauss<dim - 1> face_quadrature(fe.degree + 1);
    dealii::FEFaceValues<dim>     fe_face_values(fe,
                                             face_quadrature,
                                             dealii::update_values | dealii::update_JxW_values);
    const dealii::FEValuesExtractors::Vector displacement(0);
    std::vector<dealii::Tensor<1, dim>>      u(face_quadrature.size());

    double integral_u_z = 0.;
    double area         = 0.;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary() && face->boundary_id() == top_id)
            {
              fe_face_values.reinit(cell, face);
              fe_face_values[displacement].get_function_values(locally_relevant_solution, u);
              for (unsigned int q = 0; q < face_quadrature.size(); ++q)
                {
                  integral_u_z += u[q][2] * fe_face_values.JxW(q);
                  area += fe_face_values.JxW(q);
                }
            }
    integral_u_z = dealii::Utilities::MPI::sum(integral_u_z, mpi_communicator);
    area         = dealii::Utilities::MPI::sum(area, mpi_communicator);
    Assert(std::abs(area - parameters.width * parameters.width) <=
             1e-12 * parameters.width * parameters.width,
           dealii::ExcInternalError());
    return -integral_u_z / area;
  }



  ConfinedColumnResult
  ConfinedColumn::Implementation::run()
  {
    if (result)
      return *result;

    make_grid();
    setup_system();
    assemble_system();

    ConfinedColumnResult r;
    r.n_cg_iterations        = solve();
    r.top_settlement         = compute_top_settlement();
    r.closed_form_settlement = confined_column_settlement(parameters);
    r.n_dofs                 = dof_handler.n_dofs();
    r.n_active_cells         = triangulation.n_global_active_cells();

    // Formatted apart so that the library leaves std::cout's precision alone.
    std::ostringstream line;
    line << std::setprecision(6) << "ConfinedColumn: top settlement "
         << r.top_settlement * 1e3 << " mm (closed form " << r.closed_form_settlement * 1e3
         << " mm)";
    pcout << line.str() << std::endl;

    result = r;
    return r;
  }



  ConfinedColumn::ConfinedColumn(const ConfinedColumnParameters &parameters,
                                 const MPI_Comm                  mpi_communicator)
    : implementation(std::make_unique<Implementation>(parameters, mpi_communicator))
  {}



  ConfinedColumn::~ConfinedColumn() = default;



  ConfinedColumnResult
  ConfinedColumn::run()
  {
    return implementation->run();
  }
} // namespace interlock::fem
