#ifndef interlock_fem_elastic_solid_implementation_h
#define interlock_fem_elastic_solid_implementation_h

// Internal to interlock_fem: the deal.II side of ElasticSolid, shared by elastic_solid.cc
// (setup, assembly, solvers) and elastic_solid_io.cc (output, point values, interface).
// Never include it from a public header: it pulls in deal.II's FE and LAC headers.

#include <fem/elastic_solid.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/data_out_base.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/point.h>
#include <deal.II/base/symmetric_tensor.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q1.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <functional>
#include <memory>
#include <unordered_map>
#include <utility>
#include <vector>

namespace interlock::fem
{
  class ElasticSolid::Implementation
  {
  public:
    static constexpr unsigned int dim = 3;
    using Vector                      = dealii::TrilinosWrappers::MPI::Vector;
    using Matrix                      = dealii::TrilinosWrappers::SparseMatrix;

    Implementation(const ElasticSolidParameters &parameters, const MPI_Comm mpi_communicator);

    // --- elastic_solid.cc -------------------------------------------------------------
    void
    setup();
    SolveInfo
    solve_geostatic();
    SolveInfo
    solve_static(const double time);
    void
    reset_state(const double time);
    void
    add_uniform_velocity(const Point3 &v);
    SolveInfo
    advance();
    double
    kinetic_energy() const;
    double
    strain_energy() const;
    // ½ xᵀ A x on the unconstrained dofs of @p x.
    double
    quadratic_form(const Matrix &A, const Vector &x) const;
    Point3
    total_surface_load(const double time) const;
    Point3
    support_reaction(const std::vector<unsigned int> &boundary_ids) const;

    // --- elastic_solid_io.cc ----------------------------------------------------------
    std::vector<InterfaceVertex>
    boundary_vertices(const unsigned int boundary_id) const;
    std::vector<InterfaceFace>
    boundary_faces(const unsigned int boundary_id) const;
    void
    set_vertex_forces(const std::vector<std::uint64_t> &ids, const std::vector<Point3> &forces);
    Point3
    total_vertex_force() const;
    std::vector<PointValues>
    point_values(const std::vector<Point3> &points) const;
    void
    write_output(const std::string &directory, const unsigned int index) const;
    std::pair<std::uint64_t, double>
    boundary_face_count_and_area(const unsigned int boundary_id) const;
    double
    minimum_cell_diameter() const;

    // Stress σ = λ tr(ε) I + 2 μ ε of material @p material_id, Pa.
    dealii::SymmetricTensor<2, dim>
    stress(const unsigned int material_id, const dealii::SymmetricTensor<2, dim> &strain) const;

    // Σ_c over owned entries of @p v by displacement component c.
    Point3
    component_sums(const Vector &v) const;

    const ElasticSolidParameters parameters;
    const MPI_Comm               mpi_communicator;
    dealii::ConditionalOStream   pcout;

    dealii::parallel::distributed::Triangulation<dim> triangulation;
    const dealii::FESystem<dim>                       fe;
    const dealii::MappingQ1<dim>                      mapping;
    dealii::DoFHandler<dim>                           dof_handler;

    dealii::IndexSet locally_owned_dofs;
    dealii::IndexSet locally_relevant_dofs;
    // Displacement component (0, 1, 2) and support point of each locally owned dof, in the
    // order of locally_owned_dofs (AMG near-null space, component sums).
    std::vector<unsigned char>       owned_dof_component;
    std::vector<dealii::Point<dim>>  owned_dof_support_point;
    // Locally owned vertex x-dofs -> the vertex's (x, y, z) dofs: the coupling's vertex ids.
    std::unordered_map<dealii::types::global_dof_index, std::array<dealii::types::global_dof_index, 3>>
      owned_vertex_dofs;

    // Hanging nodes only: condenses load vectors (forces on hanging dofs go to their
    // masters); Dirichlet entries are zeroed at solve time (homogeneous conditions).
    dealii::AffineConstraints<double> hanging_node_constraints;
    // Hanging nodes + fixed/roller faces; absorbing faces are rollers in static solves and
    // unconstrained (dashpots) in dynamic steps.
    dealii::AffineConstraints<double> static_constraints;
    dealii::AffineConstraints<double> dynamic_constraints;
    bool                              has_absorbing_faces = false;
    bool                              has_damping         = false;

    // All on one sparsity pattern (hanging-node constraints, constrained dofs kept), so that
    // effective = stiffness + a1 damping + a0 mass is an entry-wise sum.
    Matrix stiffness;        // dynamic constraints
    Matrix static_stiffness; // static constraints; used only if has_absorbing_faces
    Matrix mass;             // dynamic constraints
    Matrix damping;          // Rayleigh + dashpots, dynamic constraints; if has_damping
    Matrix effective;        // Newmark effective matrix, built at the first advance()
    // set_vertex_forces_step_constant(): the vertex forces the acceleration and previous_load
    // hold; a difference to vertex_force is applied as a jump at the next step's start.
    bool   vertex_forces_step_constant = false;
    Vector vertex_force_in_state;

    const Matrix &
    static_matrix() const
    {
      return has_absorbing_faces ? static_stiffness : stiffness;
    }

    // Rigid-body modes (3 translations, 3 rotations) on the owned dofs, stored mode after
    // mode as ML's "null space: vectors" wants them.
    std::vector<double> rigid_body_modes;
    void
    build_amg(dealii::TrilinosWrappers::PreconditionAMG &amg, const Matrix &matrix);

    dealii::TrilinosWrappers::PreconditionAMG static_amg;
    bool                                      static_amg_built = false;
    dealii::TrilinosWrappers::PreconditionAMG effective_amg;
    bool                                      dynamics_initialized = false;

    // Load vectors (hanging-node condensed, owned entries): gravity ρ g, and one per surface
    // load and boundary traction at history factor 1.
    Vector              gravity_load;
    std::vector<Vector> surface_load_vectors;
    std::vector<Vector> traction_load_vectors;
    // Vertex forces (coupling loads), hanging-node condensed; owned entries (Epetra_FEVector
    // takes contributions to other ranks' entries until compress()).
    Vector vertex_force;

    // set_gravity_factor(): f(t) of gravity as a load; empty while gravity is geostatic.
    std::function<double(double)> gravity_factor;
    bool                          geostatic_solved = false;

    // F(t) into @p load: the surface loads and tractions at @p time, plus the vertex forces
    // if @p with_vertex_forces and gravity as a load (set_gravity_factor()) if @p with_gravity.
    void
    assemble_load(const double time,
                  Vector      &load,
                  const bool   with_vertex_forces = true,
                  const bool   with_gravity       = true) const;

    // Work vectors of the time loop (allocated once in setup()).
    Vector work_rhs, work_m, work_c;
    // Energy bookkeeping of the Newmark steps: loads at t_n and t_{n+1} (constrained entries
    // zero), the state at t_n, and the accumulated external work and dissipation (J).
    Vector previous_load, current_load, old_displacement, old_velocity;
    double external_work      = 0.;
    double dissipated_energy  = 0.;

    // State from the loads, owned entries; ghosted copies for evaluation and output.
    Vector displacement, velocity, acceleration, geostatic_displacement;
    Vector ghosted_displacement, ghosted_velocity, ghosted_acceleration, ghosted_geostatic_displacement;
    // Diagonal of the mass matrix, 0 on constrained dofs (InterfaceVertex::mass).
    Vector mass_diagonal, ghosted_mass_diagonal;
    void
    update_ghosts();

    double       current_time = 0.;
    unsigned int step_count   = 0;

    std::vector<double> lame_lambda, lame_mu;
    SetupTimes          times;

    // point_values() cache: the points last asked for, the cell and reference point that
    // hold each, and which rank evaluates it.
    mutable std::vector<Point3> cached_points;
    mutable std::vector<std::pair<dealii::DoFHandler<dim>::active_cell_iterator, dealii::Point<dim>>>
                                       cached_cells;
    mutable std::vector<bool>          cached_owned;
    mutable std::vector<std::pair<double, std::string>> pvd_records;
    mutable std::vector<dealii::XDMFEntry>               xdmf_entries;

    // CG with @p preconditioner; throws naming Solver/Max iterations on failure.
    unsigned int
    solve_cg(const Matrix                 &matrix,
             Vector                       &solution,
             const Vector                 &rhs,
             const dealii::TrilinosWrappers::PreconditionBase &preconditioner,
             const char                   *what) const;

  private:
    void
    make_mesh();
    void
    setup_dofs();
    void
    assemble_system();
  };
} // namespace interlock::fem

#endif
