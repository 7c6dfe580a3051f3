#ifndef interlock_fem_elastic_solid_h
#define interlock_fem_elastic_solid_h

#include <fem/elastic_solid_parameters.h>

#include <mpi.h>

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace interlock::fem
{
  /** What one linear solve did. Identical on every rank. */
  struct SolveInfo
  {
    /** CG iterations. */
    unsigned int n_iterations = 0;
    /** True if the AMG preconditioner was (re)built for this solve, false if reused. */
    bool preconditioner_built = false;
    /** Wall time of the AMG setup in s (0 if reused). */
    double preconditioner_seconds = 0.;
    /** Wall time of the CG solve in s. */
    double solve_seconds = 0.;
    /** Wall time to assemble the right-hand side (and matrix, if done now) in s. */
    double assembly_seconds = 0.;
  };

  /** Wall times of ElasticSolid::setup() in s (rank 0's clock). */
  struct SetupTimes
  {
    double mesh     = 0.;
    double dofs     = 0.;
    double assembly = 0.;
  };

  /**
   * Solution at a point. Stresses are Cauchy stresses in Pa with tension positive, in the
   * order xx, yy, zz, yz, xz, xy.
   */
  struct PointValues
  {
    /** Displacement from the loads in m (the geostatic displacement is not included). */
    Point3 displacement = {{0., 0., 0.}};
    /** Velocity in m/s. */
    Point3 velocity = {{0., 0., 0.}};
    /** Stress from the loads (the response to surface loads and vertex forces). */
    std::array<double, 6> stress = {{0., 0., 0., 0., 0., 0.}};
    /** Geostatic stress (from solve_geostatic(); zero before) plus stress. */
    std::array<double, 6> total_stress = {{0., 0., 0., 0., 0., 0.}};
    /** Layer (material id) of the cell the point was found in. */
    unsigned int material_id = 0;
  };

  /**
   * A mesh vertex on a boundary, as the coupling sees it. The id is the global index of the
   * vertex's x-displacement degree of freedom: unique across ranks and stable while the mesh
   * and the number of ranks are unchanged (it differs between runs on different rank counts).
   */
  struct InterfaceVertex
  {
    std::uint64_t id = 0;
    /** Position in the undeformed mesh in m. */
    Point3 position = {{0., 0., 0.}};
    /** Displacement from the loads in m. */
    Point3 displacement = {{0., 0., 0.}};
    /** Velocity in m/s. */
    Point3 velocity = {{0., 0., 0.}};
    /** Acceleration in m/s² (of the last Newmark step; zero before the first). */
    Point3 acceleration = {{0., 0., 0.}};
    /**
     * Mass on the diagonal of the mass matrix per component, kg (with Time/Mass matrix =
     * lumped, the vertex's whole mass); 0 for a component the boundary conditions fix.
     */
    Point3 mass = {{0., 0., 0.}};
  };

  /**
   * A quadrilateral boundary face as the coupling sees it: its four vertex ids (as in
   * InterfaceVertex) in cyclic order around the face.
   */
  struct InterfaceFace
  {
    std::array<std::uint64_t, 4> vertex_ids = {{0, 0, 0, 0}};
  };

  /**
   * A 3-D small-strain, linear elastic and elastodynamic continuum on a layered block, shaped
   * like deal.II's step-8, step-18 and step-40: parallel::distributed::Triangulation<3>
   * (make_layered_mesh()), FESystem(FE_Q(p), 3), Trilinos matrices and vectors, CG with ML
   * smoothed-aggregation AMG given the six rigid-body modes as near-null space,
   * AffineConstraints for hanging nodes, fixed and roller faces.
   *
   * State and superposition. The geostatic state (gravity, solve_geostatic()) is kept apart
   * as a displacement u_geo; the state (u, v, a) is the response to the loads (surface loads,
   * boundary tractions, vertex forces) on top of it. The model is linear, so the total field
   * is u_geo + u and the total stress σ(u_geo) + σ(u); displacements reported (settlement)
   * are from the loads only.
   *
   * Dynamics: Newmark with β, γ of the parameters (default average acceleration, 1/4, 1/2),
   * consistent mass, Rayleigh damping per layer C_e = α M_e + β K_e, Lysmer–Kuhlemeyer
   * dashpots on absorbing faces. The effective matrix K + γ/(βΔt) C + 1/(βΔt²) M and its AMG
   * are built once at the first advance() and reused for every step.
   *
   * MPI: every member function is collective over the communicator unless it says otherwise;
   * every rank must pass the same parameters. Initialise MPI with
   * dealii::Utilities::MPI::MPI_InitFinalize. deal.II stays behind the pimpl.
   */
  class ElasticSolid
  {
  public:
    /**
     * Check @p parameters (ElasticSolidParameters::check(), throws naming the entry) and
     * keep a copy. @p mpi_communicator must outlive the object.
     */
    ElasticSolid(const ElasticSolidParameters &parameters, const MPI_Comm mpi_communicator);
    ~ElasticSolid();
    ElasticSolid(const ElasticSolid &) = delete;
    ElasticSolid &
    operator=(const ElasticSolid &) = delete;

    /**
     * Build the mesh, distribute the degrees of freedom, set up the constraints and assemble
     * the stiffness, mass and damping matrices and the load vectors. State zero, time 0.
     * Call it once, before anything else.
     */
    void
    setup();

    /**
     * Static solve under gravity alone (fixed and roller faces as given, absorbing faces as
     * rollers): the geostatic displacement u_geo and stress. Leaves the state (u, v, a)
     * alone. The first static solve builds the AMG; later static solves reuse it.
     */
    SolveInfo
    solve_geostatic();

    /**
     * Gravity as a load instead of a geostatic state: from now on the body force ρ g f(t)
     * (Load/Gravity, in −z) joins the loads of solve_static() and advance(), and their
     * external_work(), with f = @p factor(t). For a domain whose self-weight rests partly on
     * something the FE does not hold, such as a DEM zone: its geostatic state is no static
     * solve of the FE alone, so the coupled scenario lets both sides settle under gravity
     * together. solve_geostatic() then throws. Not collective; every rank must set it.
     */
    void
    set_gravity_factor(std::function<double(double)> factor);

    /**
     * The force that the supports of face @p boundary_id (0–5: x min, x max, y min, y max,
     * bottom, top; fixed or roller) exert on the body now, N: Σ over the components they hold
     * of the nodal residual K u + C v + M a − F, with the total displacement (geostatic
     * included), gravity, and the vertex forces on those components. At rest it balances the
     * loads and the weight the face carries. Throws if the face is free or absorbing. A dof
     * on an edge that two such faces share counts for each that holds its component: for a
     * total over several faces use the other form.
     */
    Point3
    support_reaction(const unsigned int boundary_id) const;

    /** The force of the supports of all faces @p boundary_ids together, each held dof once. */
    Point3
    support_reaction(const std::vector<unsigned int> &boundary_ids) const;

    /**
     * Static solve K u = F(@p time) under the surface loads and tractions at @p time and the
     * current vertex forces; sets u, v = 0, a = 0 and the time to @p time.
     */
    SolveInfo
    solve_static(const double time);

    /** u = v = a = 0, time = @p time (the geostatic state stays). */
    void
    reset_state(const double time = 0.);

    /**
     * Add the uniform velocity @p v (m/s) to the whole domain: a rigid-body translation,
     * before the first advance() (the initial acceleration is computed from it). Fixed faces
     * must then see v = 0 and roller and absorbing faces no normal component; throws naming
     * the face otherwise. Mass-proportional Rayleigh damping (α) and dashpots act on it.
     */
    void
    add_uniform_velocity(const Point3 &v);

    /**
     * One Newmark step from time t to t + Δt with the loads at t + Δt (surface loads and
     * tractions from their histories, vertex forces as currently set). The first call
     * builds the effective matrix and its AMG and computes the initial acceleration from
     * M a = F(t) − K u − C v; later calls reuse them.
     */
    SolveInfo
    advance();

    /** Current time in s. Not collective. */
    double
    time() const;

    /** Newmark steps taken since setup(). Not collective. */
    unsigned int
    n_steps() const;

    /**
     * Every vertex on faces with boundary id @p boundary_id, each once: on rank 0 the whole
     * list, sorted by id; empty on other ranks (a DEM zone lives on one rank; gathering to
     * rank 0 is the documented first step). Values are read from the owner of each vertex.
     */
    std::vector<InterfaceVertex>
    boundary_vertices(const unsigned int boundary_id) const;

    /**
     * Every active face with boundary id @p boundary_id: on rank 0 the whole list, sorted by
     * the face centre (z, then y, then x) so that the order does not depend on the number of
     * ranks; empty on other ranks.
     */
    std::vector<InterfaceFace>
    boundary_faces(const unsigned int boundary_id) const;

    /**
     * Replace the vertex forces (N) by @p forces at the vertices @p ids (ids from
     * boundary_vertices()). Any rank may pass entries (typically rank 0 all of them, the
     * others none; two forces for one id add up); all are gathered, and each force is added
     * once, by the rank that owns the
     * vertex, whatever number of cells or ranks share it. A force on a hanging vertex goes to
     * the vertices it hangs from; on a fixed component it is taken by the support. Throws if
     * an id is not a mesh vertex.
     */
    void
    set_vertex_forces(const std::vector<std::uint64_t> &ids, const std::vector<Point3> &forces);

    /**
     * With @p step_constant true, vertex forces act as constant over each Newmark step: a
     * change made by set_vertex_forces() between steps is a jump at the start of the next
     * step, not a ramp across it (the acceleration at the step's start is corrected by
     * M⁻¹ ΔF, one mass-matrix solve). The coupling sets its time-averaged DEM forces this
     * way, so that the impulse the FE receives over a step is exactly the DEM's, and
     * external_work() counts them as F·Δu. Default false: forces at t^{n+1} as the loads.
     */
    void
    set_vertex_forces_step_constant(const bool step_constant);

    /** Remove all vertex forces. */
    void
    clear_vertex_forces();

    /**
     * Σ of the assembled vertex-force vector per component in N: after the hanging-node
     * condensation (which preserves the sum), before fixed components take their share.
     */
    Point3
    total_vertex_force() const;

    /** The weight ρ g V of the mesh (Load/Gravity), N. */
    double
    weight() const;

    /** Σ over the mesh of the surface-load and traction vectors at @p time, per component, N. */
    Point3
    total_surface_load(const double time) const;

    /**
     * Displacement, velocity and stress at @p points (m). Every rank gets every value.
     * Throws, naming the point, if a point lies outside the mesh (deal.II would otherwise
     * evaluate it as zero).
     */
    std::vector<PointValues>
    point_values(const std::vector<Point3> &points) const;

    /** Kinetic energy ½ vᵀ M v in J. */
    double
    kinetic_energy() const;

    /** Strain energy ½ uᵀ K u in J of the state from the loads (dynamic boundary conditions). */
    double
    strain_energy() const;

    /**
     * Work of the loads (surface loads, tractions, vertex forces) over the Newmark steps since
     * the last solve_static() or reset_state(), J: Σ_n ½(F_n + F_{n+1})·(u_{n+1} − u_n).
     * Not collective.
     */
    double
    external_work() const;

    /**
     * Energy taken by Rayleigh damping and the absorbing dashpots over the same steps, J:
     * Σ_n Δt v̄ᵀ C v̄ with v̄ = ½(v_n + v_{n+1}). For average acceleration (β = 1/4, γ = 1/2)
     * the balance E_n − E_0 = W − D, E = kinetic + strain energy, holds exactly (to the CG
     * tolerance); other β, γ add numerical dissipation that shows up as an imbalance.
     * Not collective.
     */
    double
    dissipated_energy() const;

    /**
     * Write @p directory/solution_NNNN.pvtu (+ one .vtu per rank) with displacement, velocity,
     * stress and strain (tensors, total including geostatic), material id and MPI rank, and
     * rewrite @p directory/solution.pvd listing every file written so far with its time.
     * @p directory must exist.
     */
    void
    write_output(const std::string &directory, const unsigned int index) const;

    /** Degrees of freedom, all ranks. Not collective after setup(). */
    std::uint64_t
    n_dofs() const;

    /** Active cells, all ranks. */
    std::uint64_t
    n_active_cells() const;

    /** Smallest cell diameter in m (over all ranks). */
    double
    minimum_cell_diameter() const;

    SetupTimes
    setup_times() const;

    /** Number of faces with boundary id @p boundary_id and their total area in m². */
    std::pair<std::uint64_t, double>
    boundary_face_count_and_area(const unsigned int boundary_id) const;

    const ElasticSolidParameters &
    parameters() const;

    class Implementation;

  private:
    std::unique_ptr<Implementation> implementation;
  };
} // namespace interlock::fem

#endif
