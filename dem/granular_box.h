#ifndef interlock_dem_granular_box_h
#define interlock_dem_granular_box_h

#include <dem/parameters.h>
#include <dem/simulation.h>

#include <memory>
#include <ostream>
#include <string>

namespace interlock::dem
{
  /** What a granular-box run reports. */
  struct GranularBoxSummary
  {
    std::size_t   n_spheres       = 0;
    std::uint64_t n_steps         = 0;
    double        end_time        = 0.; ///< s
    double        kinetic_energy  = 0.; ///< J, at the end
    double        energy_balance_relative_error = 0.; ///< drift / energy moved
    double        packing_top     = 0.; ///< highest sphere top (m)
    std::size_t   n_contacts      = 0;
    double        coordination    = 0.;
    double        wall_seconds    = 0.;
    double        ns_per_particle_step = 0.;
    std::string   output_directory;
  };

  /** The contact model of `subsection Contact` (linear springs or Hertz–Mindlin). */
  ContactModel make_contact_model(const ContactParameters &contact);

  /**
   * Build the system of the granular-box scenario: spheres from the Particles source, the
   * walls of Walls/Box (less Open faces) and Walls/Extra walls, the contact model. Checks that
   * every sphere starts inside the box. Nothing is written.
   * @param input_directory folder of the .prm file, for relative CSV paths
   */
  std::unique_ptr<Simulation> build_granular_box(const GranularBoxParameters &parameters,
                                                 const std::string &input_directory);

  /**
   * Run the granular-box scenario: build, set up (all checks before anything is written), then
   * time-step to Simulation/End time writing series.csv, particles.pvd/walls.pvd snapshots,
   * spheres.csv (the final packing, as read_spheres_csv() reads it) and summary.txt into
   * Simulation/Output directory. A run that fails part-way renames its series
   * files to *.incomplete and writes FAILED.txt with the reason, then rethrows.
   * @param used_parameters text written to used_parameters.prm (the parameters as parsed)
   */
  GranularBoxSummary run_granular_box(const GranularBoxParameters &parameters,
                                      const std::string &input_directory,
                                      const std::string &used_parameters, std::ostream &log);

  /** Energy scale for relative balance errors: everything that moved (J). */
  double energy_scale(const EnergyBalance &e);

  /** Set the number of OpenMP threads (0: leave the default). Returns the number in use. */
  int set_threads(unsigned int n);
} // namespace interlock::dem

#endif
