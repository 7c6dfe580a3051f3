#ifndef interlock_coupling_coupled_scenario_h
#define interlock_coupling_coupled_scenario_h

// The coupled DEM–FE scenario: a DEM zone inside (or across) a layered deal.II continuum,
// exchanging boundary forces and displacements every FE step through coupling::Interface.
// A library function: the `interlock` executable (Scenario = coupled) and the tests call it.

#include <dem/geogrid_tensile.h>
#include <fem/elastic_solid.h>

#include <deal.II/base/parameter_handler.h>

#include <mpi.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace interlock::dem
{
  class Simulation;
}

namespace interlock::coupling
{
  /** `subsection Coupled` of a .prm file. */
  struct CoupledParameters
  {
    /**
     * Subsection FE domain: Mesh (with DEM zone), Layers, Boundary conditions, Load, Time,
     * Solver. Time/Mass matrix must be lumped (the default in this subsection).
     */
    fem::ElasticSolidParameters solid;

    /**
     * Subsection DEM zone. The zone is the box Mesh/DEM zone of the FE domain, filled with a
     * simple cubic lattice of equal spheres, touching each other and the zone's faces (each
     * side of the zone must be a whole number of diameters). Under a load along a lattice
     * axis, with the lattice axes on the box, each column of spheres is a chain of springs:
     * the zone's constrained modulus is k_n / (2 r) (verification.md's equivalent continuum).
     */
    /** "simple cubic" (the lattice below) or "file" (sphere_file). */
    std::string packing = "simple cubic";
    /**
     * With packing "file": a CSV of the spheres, x, y, z, radius (m) and optionally vx, vy, vz
     * (m/s), as dem::read_spheres_csv() reads it; a relative path is taken from
     * input_directory. Every sphere must lie in the zone (it may reach into a face by the
     * DEM's allowed initial overlap, 5 % of its radius).
     */
    std::string sphere_file;
    /** Folder for relative file names (`interlock` sets the .prm file's). */
    std::string input_directory;
    double sphere_radius        = 0.01;  ///< m (simple cubic)
    double density              = 2650.; ///< kg/m³
    double normal_stiffness     = 1e6;   ///< k_n, N/m (sphere–sphere and sphere–wall)
    double tangential_stiffness = 5e5;   ///< k_t, N/m
    double friction             = 0.5;   ///< sphere–sphere μ
    double wall_friction        = 0.;    ///< sphere–wall μ (FE faces and the rigid walls)
    double restitution          = 0.5;   ///< of the contact dashpots
    double local_damping        = 0.;    ///< PFC local damping α
    double time_step_safety     = 0.2;   ///< Δt_D <= this × critical step
    /**
     * "none", or "geogrid": a geogrid sheet (subsections DEM zone/Geogrid and Bond, as in the
     * direct shear and tensile scenarios) across the zone in the plane z = geogrid_height,
     * covering the zone's x–y extent less a junction radius. The simple cubic lattice then
     * leaves a gap of the junction thickness there: the layers below and above must each be a
     * whole number of diameters. Grain–geogrid and geogrid–geogrid contacts use the geogrid
     * springs and friction; geogrid–wall contacts the wall's law.
     */
    std::string                 reinforcement = "none";
    double                      geogrid_height = 0.;                  ///< m
    dem::GeogridInputParameters geogrid;                              ///< DEM zone/Geogrid
    dem::BondInputParameters    bond;                                 ///< DEM zone/Bond
    double                      geogrid_normal_stiffness     = 1e6;   ///< N/m
    double                      geogrid_tangential_stiffness = 5e5;   ///< N/m
    double                      geogrid_friction             = 0.5;
    /** Factor S on the geogrid's density (critical step × √S); its weight stays true (g / S). */
    double                      geogrid_mass_scaling = 1.;

    /** Subsection Coupling. */
    unsigned int boundary_id = 6;     ///< FE faces that are DEM walls
    unsigned int sub_steps   = 0;     ///< N = Δt_F / Δt_D; 0: the smallest N within the safety
    double       end_time    = 0.1;   ///< s
    /**
     * Settling before the loads (s): the run starts at t = −settling_time (rounded up to whole
     * FE steps); gravity ramps from 0 to g on both sides over its first half (sin²) and the
     * coupled system comes to rest under its own weight by t = 0, when the loads start. Must
     * be > 0 when FE domain/Load/Gravity is; 0: no settling (and no gravity).
     */
    double       settling_time = 0.;
    /**
     * A uniform velocity of the FE domain and the grains at t = 0 (m/s), the rigid-body check
     * of the coupling: the FE's faces must allow it (FE domain/Boundary conditions), and it may
     * have no component normal to a rigid zone wall. Mass-proportional Rayleigh damping and
     * local damping slow it down; contact dashpots do not.
     */
    fem::Point3 initial_velocity = {{0., 0., 0.}};

    /** Subsection Output. */
    std::string  output_directory = "output/coupled";
    double       vtu_interval     = 0.;  ///< s; 0: first and last state only
    unsigned int monitor_interval = 1;   ///< FE steps between rows of monitors.csv
    /** FE points whose σ_zz (from the loads) goes to monitors.csv and CoupledResult, m. */
    std::vector<fem::Point3> monitor_points;

    static void declare(dealii::ParameterHandler &prm);
    /** Read `subsection Coupled` and check() it. */
    void parse(dealii::ParameterHandler &prm);
    /** What can be checked without the mesh; throws naming the entry. */
    void check() const;
  };

  /** What a coupled run measured; identical on every rank. */
  struct CoupledResult
  {
    unsigned int  fe_steps  = 0;
    unsigned int  sub_steps = 0;
    double        fe_time_step = 0., dem_time_step = 0., dem_critical_time_step = 0.;
    std::uint64_t n_spheres = 0, n_interface_faces = 0, n_fe_dofs = 0;
    /**
     * Largest |Σ DEM wall force − Σ FE interface load| (any component) over the steps, relative
     * to Σ_vertices |F̄| (ExchangeMonitors::force_scale).
     */
    double max_force_balance_error = 0.;
    /** At the end: Σ DEM interface wall force (N, time-averaged over the last step). */
    fem::Point3 dem_wall_force = {{0., 0., 0.}};
    /** Interface work on the FE and of the DEM, and their difference E_int, J. */
    double fe_interface_work = 0., dem_interface_work = 0., interface_energy_error = 0.;
    /**
     * Work of the FE's loads — surface loads, tractions and, with gravity, its weight — J (the
     * FE's external work minus the interface work).
     */
    double load_work = 0.;
    /**
     * Σ |ΔW| of that work over the FE steps, J: the energy the load put in and took out. Under a
     * cyclic load the net work returns to nearly 0 each cycle; this is the scale the interface
     * energy error is measured against.
     */
    double load_work_gross = 0.;
    /** Largest |E_int| over the run relative to the load work at that time. */
    double max_relative_interface_energy_error = 0.;
    /** Mean settlement (−u_z, m) of the zone's floor and roof (if FE faces), and of the top surface centre. */
    double floor_settlement = 0., roof_settlement = 0., surface_settlement = 0.;
    /** At the end: the grains' force on the floor and on the roof, z, N (time-averaged over the last step). */
    double floor_force = 0., roof_force = 0.;
    /** At the end: the elastic energy of the DEM's contacts (J); it depends on relative motion only. */
    double dem_elastic_energy = 0.;
    /**
     * The DEM's own energy balance at the end (dem::Simulation::energy_balance_error(), J): its
     * kinetic, elastic and dissipated energy against the work of its walls. It is the DEM
     * integrator's error; E_int is the exchange's.
     */
    double dem_energy_balance_error = 0.;
    bool   has_roof = false, has_floor = false;
    /**
     * Vertical balance (N, z up). The FE's weight ρ g V and the grains' Σ m g; the force the
     * FE's fixed and roller faces exert on it, and the force the rigid zone walls (faces of
     * the zone the FE does not cover) exert on the grains, at the end of settling (t = 0) and at the
     * end. At rest, support_reaction_z + rigid_wall_force_z = fe_weight + dem_weight + the
     * surface loads' total (down).
     */
    double fe_weight = 0., dem_weight = 0.;
    double settled_support_reaction_z = 0., settled_rigid_wall_force_z = 0.;
    double support_reaction_z = 0., rigid_wall_force_z = 0.;
    /** At the end of settling: the kinetic energy of the grains and of the FE, J. */
    double settled_dem_kinetic = 0., settled_fe_kinetic = 0.;
    /** Times of the rows of monitors.csv, s, and σ_zz at each monitor point there, Pa (tension +). */
    std::vector<double>              monitor_times;
    std::vector<std::vector<double>> monitor_sigma_zz;
    /** Wall times, s: DEM sub-steps, FE steps, the exchange, the whole run. */
    double dem_seconds = 0., fe_seconds = 0., exchange_seconds = 0., total_seconds = 0.;
  };

  /**
   * The DEM of the zone without its walls: the contact laws and settings of @p parameters and
   * its packing — the simple cubic lattice filling Mesh/DEM zone, or the spheres of the sphere
   * file (throws naming it and the first sphere outside the zone) — with radii scaled by
   * @p radius_scale, moving at Initial velocity (plus a file's own velocities). The caller
   * adds the walls and sets the time step.
   */
  std::unique_ptr<dem::Simulation> make_zone_dem(const CoupledParameters &parameters, double radius_scale = 1.);

  /**
   * Run the coupled scenario: FE setup, the DEM zone (lattice, rigid frictionless-or-not walls on
   * the zone faces the FE does not cover, two deformable triangles per FE face), then the
   * staggered loop of Interface to end_time. Writes into output_directory:
   * used_parameters.prm; fe/solution.pvd (pvtu); dem/particles.pvd, dem/walls.pvd; coupled.pvd
   * (both on one time axis); monitors.csv; summary.txt last. Collective; the DEM runs on rank 0.
   * @p after_step, if given, is called on every rank after each FE step (settling included)
   * with the DEM (null off rank 0) and the FE solid, to observe the run; it must not change them.
   */
  using StepObserver = std::function<void(const dem::Simulation *, const fem::ElasticSolid &)>;
  CoupledResult run_coupled_scenario(const CoupledParameters &parameters, MPI_Comm mpi_communicator,
                                     const std::string &used_parameters, std::ostream &out,
                                     const StepObserver &after_step = {});
} // namespace interlock::coupling

#endif
