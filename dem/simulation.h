#ifndef interlock_dem_simulation_h
#define interlock_dem_simulation_h

#include <dem/bond_set.h>
#include <dem/clump.h>
#include <dem/clump_set.h>
#include <dem/contact_model.h>
#include <dem/neighbor_search.h>
#include <dem/sphere_set.h>
#include <dem/wall.h>

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace interlock::dem
{
  /** Settings of the time loop (SI units). */
  struct SimulationSettings
  {
    double time_step        = 0.;   ///< s; must not exceed time_step_safety × critical step
    double time_step_safety = 0.2;  ///< fraction of the critical step allowed
    Vec3   gravity          = {0., 0., -9.81}; ///< m/s²
    double skin             = 0.;   ///< Verlet skin (m); 0: skin_factor × the smallest diameter
    double skin_factor      = 0.25; ///< the skin in smallest diameters when @p skin is 0
    /**
     * Adapt the skin at each neighbour rebuild to the motion of the interval just ended, from
     * a tenth of @p skin up to @p skin, so that rebuilds come about every
     * Simulation::target_rebuild_interval steps (see Simulation::adapt_skin()). A slow,
     * dense pack then carries far fewer candidate pairs; fast flows keep @p skin. The
     * trajectory does not depend on the skin beyond round-off (the partner order in the rows
     * follows the cell size). Off by default for now: the documented scenario figures were
     * measured with the fixed skin, and at round-off the model-data loop's negative control
     * flips (see README, "The DEM engine").
     */
    bool   adaptive_skin    = false;
    double local_damping    = 0.;   ///< PFC local damping α in [0, 1)
    double max_initial_overlap = 0.05; ///< largest δ/r_min accepted at setup
    bool   sort_for_locality   = true;
    /**
     * Below this many spheres the passes run on one thread: forking and joining threads
     * (microseconds a step, far more on a busy machine) would cost more than the work. The
     * trajectory does not depend on it (see Simulation).
     */
    long min_spheres_for_threads = 2000;
    /**
     * Per sphere material: the weight of a free sphere is this × m g (missing entries: 1).
     * Mass scaling — a material whose density is raised by S for a longer critical step, e.g.
     * a geogrid of light spheres and stiff bonds — keeps its true weight with 1/S. Clumps
     * always weigh m g.
     */
    std::vector<double> weight_factor;
  };

  /**
   * Energy terms of the system (J). The balance
   *   E_kin + E_rot + E_grav + E_elastic + D_friction + D_viscous + D_local − W_walls = const
   * holds up to the time-integration error; balance_error() is its drift since setup().
   */
  struct EnergyBalance
  {
    double kinetic_translational = 0.;
    double kinetic_rotational    = 0.;
    double gravitational         = 0.; ///< −Σ m g·x
    double elastic               = 0.; ///< normal and tangential springs of active contacts
    double dissipated_friction   = 0.;
    double dissipated_viscous    = 0.;
    double dissipated_local_damping = 0.;
    double bond_elastic          = 0.; ///< springs of intact bonds
    double released_by_breakage  = 0.; ///< elastic energy of bonds when they broke
    /** by walls and by spheres held to a prescribed velocity */
    double work_by_walls         = 0.;

    double kinetic() const { return kinetic_translational + kinetic_rotational; }
    double total() const
    {
      return kinetic() + gravitational + elastic + dissipated_friction + dissipated_viscous +
             dissipated_local_damping + bond_elastic + released_by_breakage - work_by_walls;
    }
  };

  /**
   * Wall-clock time spent in run_steps() since setup() (s), by stage of the time loop. Each
   * stage is timed from the serial code around it, so a parallel stage includes its threads'
   * wait for the slowest. `other` is the rest: wall motion and servos, the first half kick,
   * the caller's per-step callback.
   */
  struct StageTimes
  {
    double rebuilds = 0.; ///< neighbour-list rebuilds (binning, locality sort, pairs, history) and the
                          ///< measured-displacement checks that decide on them
    double pairs    = 0.; ///< pass 1: the force of every sphere–sphere candidate pair
    double bonds    = 0.; ///< the bonds' loads
    double spheres  = 0.; ///< pass 2: per sphere, its pair, bond and wall forces, the kicks and drift
    double clumps   = 0.; ///< the rigid bodies: members' forces reduced, kick, rotation, members placed
    double total    = 0.; ///< all of run_steps()

    double other() const { return total - rebuilds - pairs - bonds - spheres - clumps; }
  };

  /**
   * A PFC-style servo holding a wall at a normal stress (literature.md, "PFC-style servo"): each
   * step the wall moves along @p axis (unit, pointing away from the grains) at
   *   v = G (σ_elastic − σ_target),   G = α A / Σ_c k_n Δt,
   * |v| ≤ max_speed, with σ_elastic = F_springs·axis / A, the wall's contact force less its
   * dashpots' part, and the sum over the wall's contacts (PFC's gain). The dashpots (η_c =
   * c √(m k_n), restitution below 1) are left out of the signal and of the gain: they answer a
   * change of the wall's speed at once, so a servo fed the total force must scale its gain by
   * Σ k_n Δt / Σ (k_n Δt + η_c) to stay stable (one tenth at restitution 0.3), and then lags a
   * specimen whose dilation rate changes. Their force averages out over time (η times the rate of
   * change of an overlap); servo_stress() reports the total, the load cell's reading (with the
   * reactions of spheres clamped to the wall, attach_to_wall(), which the signal leaves out). With no
   * contact the wall approaches at max_speed. Servos are settings, not part of a saved state: set
   * them again after load_state().
   *
   * A proportional servo lags a wall that must keep moving (a dilating specimen under the
   * platen): the error that drives the speed v is v / G. With integral_time T_i > 0 the servo
   * adds the integral term, v = G (e + (1/T_i) ∫ e dt), e = σ_elastic − σ_target, which
   * removes that lag; the integral is held while the speed is at its limit (no wind-up).
   * T_i should be well above the proportional loop's time constant (≈ Δt / α).
   */
  struct WallServo
  {
    std::uint32_t wall = 0;
    Vec3          axis = {0., 0., 1.};
    double        target_stress = 0.; ///< Pa, compression positive
    double        area          = 0.; ///< m²; 0: the wall's area
    double        gain_factor   = 0.5; ///< α
    double        max_speed     = 0.1; ///< m/s
    double        integral_time  = 0.; ///< T_i (s); 0: proportional only (the PFC servo)
    double        integral       = 0.; ///< state of the integral term (Pa), kept by the Simulation
  };

  /** One active contact, for measurements (not for the time loop). */
  struct ContactRecord
  {
    std::uint32_t sphere;       ///< local index of body A
    std::uint32_t other;        ///< local index of B, or wall index when is_wall
    bool          is_wall;
    Vec3          normal;       ///< unit, from A to B
    Vec3          point;        ///< contact point (m)
    Vec3          force_on_a;   ///< N
    double        overlap;      ///< m
    Vec3          tangential_displacement; ///< spring history ξ (m), B relative to A
    Vec3          rolling_moment;          ///< rolling-resistance moment on A (N m); 0 at walls
  };

  /**
   * A DEM system of spheres and walls and its explicit time loop (velocity Verlet). See
   * DESIGN.md, "One step". Thread-parallel with OpenMP: pair forces are computed per pair and
   * gathered per sphere in a fixed order, so trajectories are bitwise identical for any number
   * of threads. Energy sums are reductions and agree to round-off.
   */
  class Simulation
  {
  public:
    Simulation(const ContactModel &contacts, const SimulationSettings &settings);

    SphereSet         &spheres() { return spheres_; }
    const SphereSet   &spheres() const { return spheres_; }
    const ClumpSet    &clumps() const { return clumps_; }
    const std::vector<ClumpBody> &clump_bodies() const { return shapes_; }
    std::vector<Wall> &walls() { return walls_; }
    const std::vector<Wall> &walls() const { return walls_; }
    const ContactModel &contact_model() const { return contacts_; }
    const SimulationSettings &settings() const { return settings_; }

    /**
     * Replace the contact parameters by @p model (same law and number of materials), e.g. to
     * restore the friction after a deposition with reduced friction. Contact history is kept.
     */
    void set_contact_model(const ContactModel &model);

    /** Register a clump shape (body frame, see make_clump_body()); returns its index. */
    std::uint32_t add_clump_body(const ClumpBody &shape);

    /**
     * Add a rigid clump of shape @p shape_index and @p density (kg/m³) with its centre of mass
     * at @p position, body frame turned by @p orientation (body → world), moving with
     * @p velocity (m/s) and @p angular_velocity (rad/s, world frame). Its member spheres get the
     * global ids @p first_sphere_id, +1, …, and the clump's body id is @p first_sphere_id.
     * Call before setup(). Returns the local clump index.
     */
    std::size_t add_clump(std::uint32_t shape_index, double density, const Vec3 &position,
                          const Quaternion &orientation, std::uint64_t first_sphere_id,
                          const Vec3 &velocity = {}, const Vec3 &angular_velocity = {},
                          std::uint8_t material = 0);

    /** Register bond parameters; returns their index for add_bond(). Throws naming a bad value. */
    std::uint8_t add_bond_law(const ParallelBond &law);

    /**
     * Replace the parameters of bond law @p index (e.g. calibrated ones for a loaded specimen).
     * Sections and history of existing bonds are kept.
     */
    void set_bond_law(std::uint8_t index, const ParallelBond &law);

    const std::vector<ParallelBond> &bond_laws() const { return bond_laws_; }

    /**
     * Bond the free (or fixed) spheres with local indices @p i and @p j with law @p law, at
     * their present distance as the rest length. @p group and @p rib label the bond for
     * statistics (geogrid and rib number). Call before setup(). Returns the bond index.
     */
    std::size_t add_bond(std::size_t i, std::size_t j, std::uint8_t law, std::uint32_t group = 0,
                         std::uint32_t rib = BondSet::no_rib);

    const BondSet &bonds() const { return bonds_; }

    /**
     * Servo-control a wall (see WallServo); replaces any servo of the same wall. The wall's
     * velocity along the axis is then set every step; its other components are kept.
     * Throws naming a bad value.
     */
    void set_servo(const WallServo &servo);
    /** Remove the servo of @p wall (its velocity stays as it was last set). */
    void clear_servo(std::uint32_t wall);
    /** Normal stress on a servo-controlled wall now (Pa, compression positive). */
    double servo_stress(std::uint32_t wall) const;

    /**
     * Attach sphere @p i (local index, before setup()) to wall @p wall, as a lab clamp holds a
     * geogrid to the box: the sphere moves with the wall step by step (also under a servo), and
     * its reaction is added to the wall's force and moment, so that the wall carries what the
     * clamp holds (and its work is the wall's).
     */
    void attach_to_wall(std::size_t i, std::uint32_t wall);

    /** Bonds of which at least one part broke since setup() or load_state(). */
    std::size_t n_broken_bonds() const { return bonds_.size() - bonds_.n_intact(); }

    /**
     * Check the system (radii, masses, time step, initial overlaps), build the neighbour lists
     * and compute the initial forces. Throws dealii::ExcMessage naming the problem.
     */
    void setup();

    /** Advance @p n_steps time steps. Throws on a non-finite state, naming step and sphere. */
    void run_steps(std::uint64_t n_steps);

    /**
     * Advance @p n_steps time steps, calling @p before_step(s) at the start of each step s
     * (0, 1, …), before the walls move: it may set wall velocities (a coupling driving the
     * walls step by step) and read the walls' forces of the last step. The same steps as
     * n_steps calls of run_steps(1) with the callback's work between them, the kicks fused
     * (round-off differs).
     */
    void run_steps(std::uint64_t n_steps, const std::function<void(std::uint64_t)> &before_step);

    double        time() const { return time_; }
    std::uint64_t step_number() const { return step_; }
    std::uint64_t n_neighbor_rebuilds() const { return n_rebuilds_; }
    /** Where run_steps() has spent its time since setup() (see StageTimes). */
    const StageTimes &stage_times() const { return stage_times_; }
    /** The Verlet skin of the current neighbour lists (m): settings().skin, or less when
     * adaptive. */
    double skin() const { return skin_; }
    /** The rebuild interval the adaptive skin aims at (steps). A rebuild costs about as much as
     * 10–15 steps; shorter intervals spend more on rebuilds than the smaller skin saves on pairs
     * (measured on bench/clump_pack, 2026-12-24). */
    static constexpr double target_rebuild_interval = 50.;
    std::size_t   n_candidate_pairs() const { return pair_partner_.size(); }

    /**
     * Change the time step (s) after setup(), e.g. to a fraction of critical_time_step(); checked
     * against it as in setup(). Throws naming Simulation/Time step when too large.
     */
    void set_time_step(double time_step);

    /**
     * Change gravity (m/s²), before or after setup(), e.g. to ramp it up. The jump of the
     * potential energy, −Σ m Δg·x, is energy the field's change put in: it moves the energy
     * balance's reference with it, so that energy_balance_error() stays the integrator's.
     */
    void set_gravity(const Vec3 &gravity);

    /** Critical time step estimate (s) and a sentence saying where it comes from. */
    double      critical_time_step() const { return critical_step_; }
    std::string critical_time_step_origin() const { return critical_origin_; }

    /** Current energies. Elastic energy is evaluated now, the rest is accumulated. */
    EnergyBalance energies() const;
    /** Drift of the energy balance since setup() (J). */
    double energy_balance_error() const { return energies().total() - initial_energy_; }

    /** All active contacts now (overlap > 0), sphere–sphere and sphere–wall. */
    std::vector<ContactRecord> contacts() const;

    /**
     * Rebuild the neighbour lists now (re-sorting the spheres), carrying the contact history
     * over. The time loop does this by itself when the Verlet skin is used up.
     */
    void rebuild_now() { rebuild_neighbor_lists(); }

    /** See SimulationSettings::min_spheres_for_threads (tests of thread independence set 0). */
    void set_min_spheres_for_threads(const long n) { settings_.min_spheres_for_threads = n; }

    /** Re-sort spheres by cell at each rebuild (default) or keep their order. */
    void set_sort_for_locality(const bool sort) { settings_.sort_for_locality = sort; }
    /** Adapt the Verlet skin from the next rebuild on (SimulationSettings::adaptive_skin). */
    void set_adaptive_skin(const bool adaptive) { settings_.adaptive_skin = adaptive; }

    /**
     * Write the complete state — spheres, clumps and their shapes, walls, contact lists with
     * their history, time and energy counters — to the HDF5 file @p path. Continuing from
     * load_state() of it gives the same trajectory as not stopping, bitwise on the same number
     * of threads. Throws naming the file if it cannot be written.
     */
    void save_state(const std::string &path) const;

    /**
     * Replace the state by the one saved in @p path, instead of setup(). The contact model and
     * settings are this object's (so a saved specimen can continue with other contact
     * parameters); the time step is checked against the critical step as in setup(). Throws
     * naming the file and the missing or malformed dataset.
     */
    void load_state(const std::string &path);

    /** The format version save_state() writes and load_state() reads (bumped on layout changes). */
    static int saved_state_version();

    /** Bytes held by sphere arrays and contact lists. */
    std::size_t memory_consumption() const;

  private:
    template <typename Law>
    void advance(const std::vector<Law> &sphere_laws, const std::vector<Law> &wall_laws,
                 std::uint64_t n_steps, const std::function<void(std::uint64_t)> *before_step = nullptr);
    template <typename Law>
    double elastic_energy(const std::vector<Law> &sphere_laws, const std::vector<Law> &wall_laws) const;
    /** What the force pass does to velocities after the forces: nothing (setup), the second
     * half kick (last step of a run), or that fused with the next step's half kick and drift. */
    enum class Kick
    {
      none,
      second_half,
      and_next_drift
    };
    /**
     * The deformable triangles sphere @p i touches, into @p chosen (indices into its wall
     * candidates) and their closest points into @p chosen_point: each triangle's closest point,
     * nearest first, one dropped when its normal lies within 30° of a nearer one's (a flat or
     * slightly folded surface is touched once, continuously; a corner of the cavity once per
     * face). Returns their number (<= 8).
     */
    unsigned int choose_face_contacts(std::size_t i, std::uint32_t (&chosen)[8], Vec3 (&chosen_point)[8]) const;
    template <typename Law>
    void compute_forces(const std::vector<Law> &sphere_laws, const std::vector<Law> &wall_laws,
                        Kick kick);
    /**
     * The contacts of sphere @p i with its candidate walls (pass 2 of compute_forces()): their
     * forces, moments and dissipation added to @p load, each wall entry's force and contact point
     * stored for the wall totals. Out of line, so that the pass's loop over spheres, most of
     * which touch no wall, keeps its pointers in registers.
     */
    struct SphereLoad
    {
      Vec3   force, torque;
      double friction, viscous; ///< the dissipation sums of the pass
    };
    template <typename Law>
    [[gnu::noinline]] SphereLoad add_wall_contacts(std::size_t i, const std::vector<Law> &wall_laws,
                                                   bool has_deformable_walls, SphereLoad load);
    /** Add the wall contact entries [@p first, @p last) to their walls' totals, in order. */
    void add_wall_totals(std::uint32_t first, std::uint32_t last);

    void rebuild_neighbor_lists();
    /** Rows of the bonds per sphere (bond_offset_, bond_entry_) from the bond set. */
    void index_bonds();
    /** The list of fixed spheres with a non-zero prescribed velocity. */
    void index_moving_fixed();
    /** Drop the pairs of intact bonds from the contact candidate rows. */
    void exclude_bonded_pairs(std::vector<std::uint32_t> &offset, std::vector<std::uint32_t> &partner) const;
    /** The bonds' loads for this step (history advanced unless @p increment is false). */
    void compute_bond_loads(bool increment);
    template <bool Increment>
    void bond_pass();
    /** Member rows of the clumps from the spheres' clump indices (after a re-sort). */
    void index_clump_members();
    /** Clumps after the member forces of this step: reduce them to each body, damp, kick and
     * (when @p kick says so) drift and rotate, then place the members. */
    void integrate_clumps(Kick kick);
    /** Member positions (if @p move), velocities and spin from the poses of clumps
     * [@p begin, @p end) (dem/clump_pass.cc); returns a bound on the members' displacement over
     * the step when they move (m). */
    double place_members(std::size_t begin, std::size_t end, bool move);
    /** place_members() for the @p count members of one body, pose (@p r, @p X), velocity
     * @p V, spin @p w; @p first the first member's sphere index (@p Consecutive) or row. */
    template <bool Consecutive, bool Move>
    void place_body(RotationMatrix r, Vec3 X, Vec3 V, Vec3 w, std::uint32_t first, std::uint32_t count);
    /** Largest sphere displacement since the last rebuild (m). */
    double max_displacement() const;
    /** gravity_of_material_ from settings_.gravity and settings_.weight_factor. */
    void update_gravity_of_material();
    /** −Σ m g·x over free spheres and clumps (J). */
    double gravitational_energy() const;
    void estimate_critical_time_step();
    /** Estimate the critical step and refuse a time step above safety × critical. */
    void check_time_step();
    void check_initial_state();

    ContactModel       contacts_;
    SimulationSettings settings_;
    std::vector<Vec3>  gravity_of_material_; ///< weight_factor × gravity, per material (256)
    SphereSet          spheres_;
    ClumpSet           clumps_;
    std::vector<ClumpBody> shapes_;
    std::vector<double>    shape_bounding_radius_; ///< of shapes_, m
    std::vector<Wall>  walls_;
    NeighborSearch     search_;

    // Sphere–sphere candidate pairs, rows by owner (the "first" sphere).
    std::vector<std::uint32_t> pair_offset_, pair_partner_, pair_owner_;
    /** Force on the owner and n × force, side by side for the partner's gather. */
    struct PairForce
    {
      Vec3 force, n_cross_f;
    };
    std::vector<Vec3>          pair_xi_;
    std::vector<PairForce>     pair_force_;   ///< valid where pair_active_
    std::vector<std::uint8_t>  pair_active_;  ///< 1 while the pair is in contact
    /// per sphere: 1 if one of its pairs touches in this step (set in pass 1 of compute_forces(),
    /// read and cleared in pass 2, which then skips the sphere's pair rows when 0)
    std::vector<std::uint8_t>  in_contact_;
    std::vector<ContactMemory> pair_memory_;
    StageTimes                 stage_times_;
    // The same pairs seen from the partner: pairs in which sphere j is the second.
    std::vector<std::uint32_t> partner_offset_, partner_pair_;
    // Sphere–wall candidates, rows by sphere.
    std::vector<std::uint32_t> wall_offset_, wall_index_;
    std::vector<Vec3>          wall_xi_, wall_force_, wall_point_;
    std::vector<ContactMemory> wall_memory_;
    // Bonds, and per sphere its bonds: entry 2k for bond k seen from A, 2k + 1 from B.
    std::vector<ParallelBond>  bond_laws_;
    BondSet                    bonds_;
    std::vector<std::uint32_t> bond_offset_, bond_entry_;
    bool                       bonds_broke_ = false; ///< rebuild: broken pairs get contacts
    std::vector<int>           bond_breaks_;         ///< BondBreak flags of the last pass
    std::vector<WallServo> servos_;
    std::vector<double>    servo_response_; ///< apply_servos()'s scratch: Σ k Δt per wall
    std::vector<Vec3>      servo_elastic_;  ///< and the spring force per wall
    /** Set the servo-controlled walls' velocities from their forces (before the walls move). */
    void apply_servos();
    /** Spheres attached to walls: (local sphere index, wall index). */
    std::vector<std::pair<std::uint32_t, std::uint32_t>> attached_;
    /** Fixed spheres with a non-zero prescribed velocity, not attached to a wall (their work
     * enters the balance). */
    std::vector<std::uint32_t> moving_fixed_;

    double        time_ = 0.;
    std::uint64_t step_ = 0;
    std::uint64_t n_rebuilds_ = 0;
    double        skin_ = 0.;            ///< of the current lists (m); ≤ settings_.skin
    std::uint64_t step_at_rebuild_ = 0;  ///< step_ at the last rebuild
    /** Before a rebuild: with settings_.adaptive_skin, the skin for the next lists from the
     * interval since the last rebuild. */
    void adapt_skin();
    double        wall_travel_since_rebuild_ = 0.;
    std::vector<Vec3> wall_displacement_at_rebuild_; ///< per wall (m)
    std::vector<std::array<Vec3, 3>> wall_vertex_displacement_at_rebuild_; ///< deformable walls (m)
    double        displacement_bound_ = 0.; ///< ≥ largest sphere displacement since the rebuild (m)
    std::vector<Vec3> wall_centroid_;
    double        critical_step_ = 0.;
    std::string   critical_origin_;
    double        initial_energy_ = 0.;
    bool          is_set_up_ = false;

    double dissipated_friction_ = 0., dissipated_viscous_ = 0., dissipated_local_ = 0.,
           work_by_walls_ = 0., released_by_breakage_ = 0.;
  };
} // namespace interlock::dem

#endif
