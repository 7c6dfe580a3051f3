#ifndef interlock_fem_elastic_solid_parameters_h
#define interlock_fem_elastic_solid_parameters_h

// Input of an ElasticSolid: the layered domain, its materials, boundary conditions, loads,
// time integration and solver settings. Plain value types, no deal.II FE headers; the
// ParameterHandler (deal.II base) declares and parses them from a .prm subsection.

#include <deal.II/base/parameter_handler.h>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace interlock::fem
{
  /** A point or vector in 3-D, SI units (m, m/s, N …). */
  using Point3 = std::array<double, 3>;

  /**
   * Boundary ids of the layered mesh (make_layered_mesh()). The domain is
   * [x_min, x_max] × [y_min, y_max] × [−ΣH_i, 0]: z points up, the top surface is z = 0.
   */
  namespace boundary_id
  {
    constexpr unsigned int x_min    = 0;
    constexpr unsigned int x_max    = 1;
    constexpr unsigned int y_min    = 2;
    constexpr unsigned int y_max    = 3;
    constexpr unsigned int bottom   = 4;
    constexpr unsigned int top      = 5;
    /** The faces of the cavity left by LayeredDomainParameters::dem_zone. */
    constexpr unsigned int dem_zone = 6;
  } // namespace boundary_id

  /** An axis-aligned box [lower, upper] in m. */
  struct Box3
  {
    Point3 lower = {{0., 0., 0.}};
    Point3 upper = {{0., 0., 0.}};
  };

  /** Homogeneous, isotropic, linear elastic material with Rayleigh damping. */
  struct Material
  {
    /** Young's modulus E in Pa; > 0. */
    double youngs_modulus = 0.;
    /** Poisson's ratio ν; in (−1, 0.5). */
    double poissons_ratio = 0.;
    /** Mass density ρ in kg/m³; > 0. */
    double density = 0.;
    /** Rayleigh damping C = α M + β K: mass-proportional α in 1/s; >= 0. */
    double rayleigh_alpha = 0.;
    /** Stiffness-proportional β in s; >= 0. */
    double rayleigh_beta = 0.;

    /** Lamé λ = E ν / ((1+ν)(1−2ν)) in Pa. */
    double
    lame_lambda() const;
    /** Shear modulus μ = G = E / (2(1+ν)) in Pa. */
    double
    shear_modulus() const;
    /** Constrained (P-wave) modulus M = λ + 2μ in Pa. */
    double
    constrained_modulus() const;
    /** P-wave speed c_p = √(M/ρ) in m/s. */
    double
    p_wave_speed() const;
    /** S-wave speed c_s = √(G/ρ) in m/s. */
    double
    s_wave_speed() const;
  };

  /** One horizontal layer of the domain, counted from the top surface downward. */
  struct Layer
  {
    /** What the layer is ("ballast", "capping", "subgrade"); used in messages and output. */
    std::string name;
    /** Thickness in m; > 0. */
    double thickness = 0.;
    /** Cells through the thickness of the coarse mesh; 0 chooses ⌈thickness / cell_size⌉. */
    unsigned int n_cells = 0;
    Material     material;
  };

  /** Geometry and coarse mesh of a layered block, with optional refinement and DEM cavity. */
  struct LayeredDomainParameters
  {
    /** Lateral extent [x_min, x_max] in m. */
    std::array<double, 2> x_range = {{0., 1.}};
    /** Lateral extent [y_min, y_max] in m. */
    std::array<double, 2> y_range = {{0., 1.}};
    /** Layers from the top surface (z = 0) downward; material id i is layer i. */
    std::vector<Layer> layers;
    /** Target edge length of the coarse cells in m; > 0. */
    double cell_size = 0.25;
    /** Uniform refinements of the coarse mesh (each halves every edge). */
    unsigned int global_refinements = 0;
    /** Cells intersecting this box are refined refinement_levels more times. */
    std::optional<Box3> refinement_region;
    unsigned int        refinement_levels = 0;
    /**
     * Region reserved for a DEM zone: removed from the mesh, leaving a cavity whose faces
     * carry boundary_id::dem_zone. Its faces are mesh planes. It may reach the top surface
     * (an open pit) or a lateral face, but must lie within the domain.
     */
    std::optional<Box3> dem_zone;
    /**
     * Verification only: move interior vertices randomly by this fraction of their shortest
     * adjacent edge (GridTools::distort_random). Moves layer interfaces too, so use it with
     * a single material. 0 (the default) leaves the mesh regular.
     */
    double vertex_perturbation = 0.;

    /** ΣH_i in m. */
    double
    total_thickness() const;
  };

  /** Condition on one of the six outer faces. */
  enum class FaceCondition
  {
    /** Traction-free (tractions given by BoundaryTraction or SurfaceLoad apply). */
    free,
    /** All displacement components zero. */
    fixed,
    /** Normal displacement zero, no shear traction (a symmetry plane). */
    roller,
    /**
     * Lysmer–Kuhlemeyer viscous dashpots, normal ρ c_p, tangential ρ c_s (Lysmer &
     * Kuhlemeyer 1969, J. Eng. Mech. Div. ASCE 95(EM4):859–877) in dynamic steps. In static
     * solves (ElasticSolid::solve_geostatic(), solve_static()) the face is a roller: its
     * static counterpart, which carries the in-situ stress.
     */
    absorbing
  };

  /**
   * A dimensionless time factor f(t) that scales a load. Every kind is 0 before t = 0: loads
   * start at t = 0 (a coupled run settles under gravity at negative times first).
   */
  struct LoadHistory
  {
    enum class Kind
    {
      /** f = 1. */
      constant,
      /** f = sin²(π f_L t): from 0 to 1 and back once per period 1/f_L (a passing axle). */
      haversine,
      /** f = sin(2π f_L t). */
      sine,
      /** f = sin(π t / T) for 0 <= t <= T, 0 afterwards (one smooth pulse of duration T). */
      half_sine_pulse,
      /**
       * f = sin²(π t / T) for 0 <= t <= T, 0 afterwards: a pulse of duration T whose slope is
       * continuous at both ends too (a half sine has kinks there, whose high frequencies the
       * FE mesh cannot carry).
       */
      haversine_pulse,
      /** f = sin²(π t / (2T)) for 0 <= t <= T, 1 afterwards (a smooth ramp to a constant load). */
      ramp
    };
    Kind kind = Kind::constant;
    /** f_L in Hz for haversine and sine; > 0 there. */
    double frequency = 0.;
    /** Duration T in s for the pulses and ramp; > 0 there. */
    double duration = 0.;

    /** f(t). */
    double
    value(const double time) const;
    /** The time scale that a time step must resolve: 1/f_L or T; 0 for a constant load. */
    double
    period() const;
    /** A time at which f reaches its maximum 1. */
    double
    peak_time() const;
  };

  /** Pressure on a footprint of the top surface (a sleeper, a plate). */
  struct SurfaceLoad
  {
    enum class Shape
    {
      rectangle,
      circle
    };
    Shape shape = Shape::rectangle;
    /** Rectangle x0, x1, y0, y1 in m. Its edges become mesh lines. */
    std::array<double, 4> rectangle = {{0., 0., 0., 0.}};
    /** Circle centre (x, y) in m and radius in m. */
    std::array<double, 2> centre = {{0., 0.}};
    double                radius = 0.;
    /** Peak pressure in Pa, positive when it pushes down: traction (0, 0, −p f(t)). */
    double      pressure = 0.;
    LoadHistory history;
  };

  /** A uniform traction on a whole boundary id. */
  struct BoundaryTraction
  {
    unsigned int boundary_id = 0;
    /** Traction vector t = σ n in Pa. */
    Point3      traction = {{0., 0., 0.}};
    LoadHistory history;
  };

  /**
   * Everything an ElasticSolid needs. declare()/parse() map it to the subsections Mesh,
   * Layers, Boundary conditions, Load, Time and Solver of a .prm file; check() validates it
   * with messages that name those entries.
   */
  struct ElasticSolidParameters
  {
    LayeredDomainParameters domain;
    /** Polynomial degree p of FE_Q(p)^3; 1 or 2 (or higher). */
    unsigned int degree = 1;
    /** Conditions on x_min, x_max, y_min, y_max, bottom, top (index = boundary id). */
    std::array<FaceCondition, 6> face_conditions = {{FaceCondition::roller,
                                                    FaceCondition::roller,
                                                    FaceCondition::roller,
                                                    FaceCondition::roller,
                                                    FaceCondition::fixed,
                                                    FaceCondition::free}};
    /** Gravitational acceleration g in m/s², acting in −z; >= 0. Used by solve_geostatic(). */
    double gravity = 9.81;
    std::vector<SurfaceLoad>      surface_loads;
    std::vector<BoundaryTraction> boundary_tractions;

    /** Newmark time step Δt in s; > 0. */
    double time_step = 1e-3;
    /** Newmark β and γ; the average-acceleration rule 1/4, 1/2 is unconditionally stable. */
    double newmark_beta  = 0.25;
    double newmark_gamma = 0.5;
    /**
     * Row-sum lumped mass matrix instead of the consistent one (Time/Mass matrix = lumped):
     * what the coupling uses, so that an FE interface node answers a change of the grains'
     * force as the DEM's image of it does.
     */
    bool lumped_mass = false;
    /** A cyclic load or pulse must be resolved by at least this many steps per period. */
    unsigned int min_steps_per_load_period = 20;

    /** CG stops at ‖r‖ <= solver_tolerance ‖b‖. */
    double       solver_tolerance      = 1e-10;
    unsigned int max_solver_iterations = 2000;
    /**
     * ML smoothed-aggregation settings: the drop tolerance of the aggregation graph and the
     * Chebyshev smoother sweeps per level (bench/fem_static.sh measures their effect).
     */
    double       amg_aggregation_threshold = 0.02;
    unsigned int amg_smoother_sweeps       = 2;
    /** Give ML the three rotations besides the three translations as near-null space. */
    bool amg_rotational_modes = true;
    /** Rank 0 prints setup and solver reports through a ConditionalOStream. */
    bool verbose = false;
    /**
     * write_output() also writes each snapshot as HDF5 (solution_NNNN.h5, one file for all
     * ranks) with an XDMF time series (solution.xdmf) beside the pvtu/pvd.
     */
    bool write_xdmf = false;

    /**
     * Prefix of the entry names in messages ("Track foundation/"); parse() sets it to the
     * subsection path it was called in.
     */
    std::string prm_path;

    /** Declare Mesh, Layers, Boundary conditions, Load, Time, Solver in the current subsection. */
    static void
    declare(dealii::ParameterHandler &prm);
    /**
     * Read them back (the current subsection must be the one declare() was called in) and
     * check(). @p path is the subsection path, for messages ("Track foundation/").
     */
    void
    parse(dealii::ParameterHandler &prm, const std::string &path);

    /**
     * Throw dealii::ExcMessage naming the entry for anything a run cannot use: layer
     * thickness <= 0, E <= 0, ν outside (−1, 0.5), ρ <= 0, a DEM zone or refinement region
     * outside the domain, a footprint off the top surface (it may cross a roller face: a
     * symmetry plane), a time step above period / min_steps_per_load_period, and so on.
     */
    void
    check() const;
  };

  /** Name of a FaceCondition as in the .prm ("roller"). */
  std::string
  to_string(const FaceCondition condition);

  /**
   * Why the outer faces @p conditions do not allow a rigid translation at the uniform velocity
   * @p v (a fixed face any, a roller or absorbing face a normal component), or "" if they do.
   */
  std::string
  uniform_motion_conflict(const std::array<FaceCondition, 6> &conditions, const Point3 &v);
} // namespace interlock::fem

#endif
