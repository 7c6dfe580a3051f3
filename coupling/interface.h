#ifndef interlock_coupling_interface_h
#define interlock_coupling_interface_h

// The exchange between a DEM zone and the FE continuum (DESIGN.md, "Coupling"): the FE faces
// of the zone become deformable DEM triangles whose vertices are FE vertices; per FE step the
// walls follow the FE displacement and their time-averaged contact forces, split onto the
// vertices by barycentric weights, become FE nodal loads. Everything that crosses between the
// two sides goes through this class, so that a domain-decomposed DEM later changes only it.

#include <dem/simulation.h>
#include <fem/elastic_solid.h>

#include <mpi.h>

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace interlock::coupling
{
  /** Monitors of the exchange after one FE step (identical on every rank). */
  struct ExchangeMonitors
  {
    /** Σ over the interface walls of their time-averaged contact force over the step, N. */
    fem::Point3 dem_wall_force = {{0., 0., 0.}};
    /** Σ of the nodal loads the FE assembled from it (ElasticSolid::total_vertex_force()), N. */
    fem::Point3 fe_interface_load = {{0., 0., 0.}};
    /**
     * Σ over the vertices of |F̄|, N: the scale of round-off in the two sums above (they tend
     * to 0 when opposite faces carry the load, as floor and roof of a column at rest).
     */
    double force_scale = 0.;
    /**
     * Work of the interface loads on the FE since the start, J: Σ_n F̄^{n+1/2}·(u^{n+1} − u^n)
     * over the interface vertices (the loads are constant over each FE step).
     */
    double fe_work = 0.;
    /** Work of the spheres on the interface walls since the start, J: Σ_steps Σ_vertices F·v Δt_D. */
    double dem_work = 0.;
    /** E_int = fe_work − dem_work, J: energy the staggered exchange created (> 0) or lost. */
    double energy_error() const { return fe_work - dem_work; }
    /** Largest distance between a wall vertex and its FE vertex at t^n, m (the prediction error). */
    double max_wall_mismatch = 0.;
  };

  /**
   * The DEM–FE interface on the faces with one boundary id.
   *
   * MPI: the FE is distributed; the DEM zone lives on rank 0 (until the DEM is domain
   * decomposed). The FE gathers the interface vertices to rank 0 (ElasticSolid::
   * boundary_vertices()) and scatters rank 0's nodal loads to the owners of the vertices
   * (set_vertex_forces()). Every member function is collective; the Simulation pointer is
   * used on rank 0 only (other ranks may pass nullptr).
   *
   * Time stepping (staggered, DEM first; docs/coupling.md):
   *  1. begin_interval(): from the FE state at t^n each wall vertex is to follow the FE's
   *     predicted path u^n + τ v^n + ½ τ² a^n (the start mismatch taken up over the interval).
   *  2. run_dem(): the N DEM sub-steps, the walls set step by step; on top of the prediction each vertex
   *     answers the change of the grains' force with its FE nodal mass (m δ̈ = F − F̄^{n−1/2});
   *     the impulse on each vertex is accumulated (trapezoidal, as the velocity Verlet kicks).
   *  3. end_interval(): F̄ = impulse / Δt_F becomes the FE's vertex load, constant over the FE
   *     step (ElasticSolid::set_vertex_forces_step_constant()): the FE receives exactly the
   *     impulse the grains gave.
   *  4. The FE steps (Newmark, lumped mass) from t^n to t^{n+1}; fe_stepped() reads it.
   * Sum of forces: exact. Energy: the grains' work on the walls and the FE's interface work
   * differ by the prediction error, monitored (E_int) and falling as about Δt_F^3.3.
   */
  class Interface
  {
  public:
    /**
     * Read the faces with @p boundary_id from @p solid (after its setup()). Throws naming
     * Coupling/Boundary id if the mesh has no face with that id.
     */
    Interface(fem::ElasticSolid &solid, unsigned int boundary_id, MPI_Comm mpi_communicator);

    /**
     * Rank 0: append two deformable triangles per FE face (split along the diagonal from its
     * first vertex) to @p simulation's walls, at the FE's current positions. Call before
     * Simulation::setup().
     */
    void add_walls(dem::Simulation *simulation);

    /**
     * After Simulation::setup(): the walls' present vertex forces become the FE's vertex loads
     * for the first step (a pre-stressed zone starts in balance), constant over each step.
     */
    void initialise(const dem::Simulation *simulation);

    /**
     * Before the DEM sub-steps of the interval [t^n, t^n + @p dt_fe]: take the walls' mismatch
     * to the FE state read at construction or by fe_stepped() (run_dem() takes it up), reset
     * the vertex responses and the impulses.
     */
    void begin_interval(dem::Simulation *simulation, double dt_fe);

    /**
     * Rank 0: the @p n_sub DEM sub-steps of the interval, in one Simulation::run_steps() call
     * that sets the walls before each step. Each interface vertex follows the FE prediction
     * plus its own response, with the FE's nodal mass m, to the change of the grains' force
     * against the load the FE assumed:
     * m δ̈ = F(t) − F̄^{n−1/2} (velocity Verlet, the DEM's step). That is how the FE node will
     * answer the new load over its step, so the walls and the FE stay together when the
     * grains' force changes within an FE step (with Time/Mass matrix = lumped, to second
     * order). Components the FE fixes follow the prediction only.
     */
    void run_dem(dem::Simulation *simulation, unsigned int n_sub, double dt_fe);

    /**
     * After the DEM sub-steps: put the walls exactly where run_dem() moved them, average the impulses
     * over @p dt_fe and set them on the FE as its vertex loads for the step to come. Returns
     * the monitors.
     */
    const ExchangeMonitors &end_interval(dem::Simulation *simulation, double dt_fe);

    /** After each FE step: read the FE interface state at t^{n+1}, add the FE's interface work. */
    void fe_stepped();

    const ExchangeMonitors &monitors() const { return monitors_; }

    /** Interface vertices and faces (every rank). */
    std::size_t n_vertices() const { return n_vertices_; }
    std::size_t n_faces() const { return n_faces_; }

    /**
     * Axis-aligned bounding box of the interface vertices in the undeformed mesh, m (every
     * rank): what the DEM zone must match.
     */
    const fem::Box3 &bounding_box() const { return bounding_box_; }

    /** Index of the first interface wall in the Simulation; the rest follow (rank 0). */
    std::size_t first_wall() const { return first_wall_; }

    /**
     * Area-weighted mean FE displacement of the interface faces that lie in the plane
     * x_@p axis = @p value of the undeformed mesh (a quarter of each face's area to each of
     * its vertices: the nodal weights of a uniform pressure on bilinear faces), m, every rank.
     * Throws if no interface face lies in that plane.
     */
    fem::Point3 mean_displacement_on_plane(unsigned int axis, double value) const;

    /**
     * Σ of the FE loads F̄ at the interface vertices in the plane x_@p axis = @p value (a
     * vertex on an edge of two planes counts in both), N, every rank.
     */
    fem::Point3 load_on_plane(unsigned int axis, double value) const;

    /** Total area of the interface faces in the plane x_@p axis = @p value, m², every rank. */
    double area_on_plane(unsigned int axis, double value) const;

  private:
    void read_fe_state();
    // Set F̄ on the FE (collective); the force monitors.
    void give_loads_to_fe();
    // Rank 0: per vertex, a quarter of the area of its faces in the plane; the total.
    double plane_weights(unsigned int axis, double value, std::vector<double> &weight) const;

    fem::ElasticSolid &solid_;
    unsigned int       boundary_id_;
    MPI_Comm           mpi_communicator_;
    bool               is_root_;

    std::size_t n_vertices_ = 0, n_faces_ = 0;
    fem::Box3   bounding_box_;

    // Rank 0: vertices sorted by undeformed position (z, y, x), independent of the number
    // of ranks; their FE ids; faces as four local vertex indices in cyclic order.
    std::vector<std::uint64_t>              id_;
    std::unordered_map<std::uint64_t, std::size_t> local_of_id_;
    std::vector<dem::Vec3>                  reference_;
    // FE displacement, velocity and acceleration at t^n; displacement at t^{n-1}.
    std::vector<dem::Vec3>                  displacement_, previous_displacement_, velocity_, acceleration_;
    // Where the walls' vertices are, as a displacement from reference_.
    std::vector<dem::Vec3>                  wall_;
    std::vector<dem::Vec3>                  load_; // F̄ on the FE for its next (or last) step
    // Per vertex: FE nodal mass (0: fixed component), the start mismatch e = w − u, the
    // response δ, δ̇ to the force change, the grains' force now (assembled from the walls).
    std::vector<dem::Vec3>                  mass_, start_mismatch_, delta_, delta_rate_, force_now_;
    void gather_vertex_forces(const dem::Simulation *simulation);
    void set_wall_velocities(dem::Simulation *simulation, const std::vector<dem::Vec3> &velocity);
    std::vector<std::array<std::size_t, 4>> face_;
    // Per wall (two per face) its three local vertex indices.
    std::vector<std::array<std::size_t, 3>> triangle_;
    std::size_t                             first_wall_ = 0;

    ExchangeMonitors monitors_;
  };
} // namespace interlock::coupling

#endif
