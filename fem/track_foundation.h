#ifndef interlock_fem_track_foundation_h
#define interlock_fem_track_foundation_h

// The FE-only track-foundation scenario: a layered block (ballast, capping, subgrade) under a
// sleeper footprint with a cyclic load, in the geostatic state, run with Newmark. A library
// function: the `interlock` executable (Scenario = track foundation) and tests call it.

#include <fem/elastic_solid.h>

#include <deal.II/base/parameter_handler.h>

#include <mpi.h>

#include <ostream>
#include <string>
#include <vector>

namespace interlock::fem
{
  /** A point whose settlement and stresses go to monitors.csv. */
  struct MonitorPoint
  {
    /** Column prefix in monitors.csv (spaces become '_'). */
    std::string name;
    Point3      position = {{0., 0., 0.}};
  };

  /** `subsection Track foundation` of a .prm file. */
  struct TrackFoundationParameters
  {
    /** Mesh, Layers, Boundary conditions, Load, Time, Solver. */
    ElasticSolidParameters solid;
    /** Time/End time: simulated time of the dynamic run in s; > 0. */
    double end_time = 0.4;
    /** Output/Directory, created if missing. */
    std::string output_directory = "output";
    /** Output/VTU interval in s; 0 writes only the first and last state. */
    double vtu_interval = 0.05;
    /** Output/Monitor points ("name: x, y, z; name: x, y, z"). */
    std::vector<MonitorPoint> monitor_points;

    /** Declare `subsection Track foundation` with all its entries. */
    static void
    declare(dealii::ParameterHandler &prm);
    /** Read `subsection Track foundation` and check it (throws naming the entry). */
    void
    parse(dealii::ParameterHandler &prm);
    /**
     * Everything that can be checked without building the mesh: ElasticSolidParameters::check(),
     * End time, the number of steps, monitor points inside the block.
     */
    void
    check() const;
  };

  /** What a track-foundation run measured; identical on every rank. */
  struct TrackFoundationResult
  {
    std::uint64_t n_dofs         = 0;
    std::uint64_t n_active_cells = 0;
    unsigned int  n_steps        = 0;
    std::vector<std::string> monitor_names;
    /** Settlement −u_z under the load at its peak, static solve, m (per monitor point). */
    std::vector<double> static_settlement;
    /** Largest settlement over the dynamic run, m. */
    std::vector<double> peak_settlement;
    /** Settlement at the end time, m. */
    std::vector<double> final_settlement;
    /** σ_zz from the load at its peak, static solve, Pa (tension positive). */
    std::vector<double> static_sigma_zz;
    /** Most compressive σ_zz from the load over the dynamic run, Pa. */
    std::vector<double> peak_sigma_zz;
    /** Mean CG iterations per Newmark step. */
    double mean_cg_iterations = 0.;
    /** Wall time of the whole run, s. */
    double wall_seconds = 0.;
  };

  /**
   * Run the scenario: setup, geostatic solve (if gravity > 0), a static solve at the load's
   * peak (the reference settlement), then Newmark from rest to end_time. Writes into
   * output_directory: used_parameters.prm (@p used_parameters) first; solution_NNNN.pvtu and
   * solution.pvd; monitors.csv (one row per step: time_s, load_kPa and per point
   * settlement_mm, v_z_mm_s, sigma_zz_kPa, sigma_zz_total_kPa; written as
   * monitors.csv.incomplete and renamed when the run completes); summary.txt last. Progress
   * and the summary go to @p out on rank 0.
   *
   * Collective over @p mpi_communicator; throws on bad input or a solver failure (the output
   * then lacks summary.txt and monitors.csv).
   */
  TrackFoundationResult
  run_track_foundation(const TrackFoundationParameters &parameters,
                       const MPI_Comm                   mpi_communicator,
                       const std::string               &used_parameters,
                       std::ostream                    &out);
} // namespace interlock::fem

#endif
