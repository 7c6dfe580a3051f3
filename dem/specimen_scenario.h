#ifndef interlock_dem_specimen_scenario_h
#define interlock_dem_specimen_scenario_h

#include <dem/parameters.h>
#include <dem/specimen.h>

#include <deal.II/base/parameter_handler.h>

#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace interlock::dem
{
  /** `subsection Specimen`: grains, grading and preparation of the specimen scenario. */
  struct SpecimenInputParameters
  {
    Box                      box = {{0., 0., 0.}, {0.1, 0.1, 0.1}};
    std::vector<std::string> templates;
    std::string              grading;
    double                   scalping_size = 0.;
    std::string              scalping      = "replace";
    double                   density       = 2100.;
    double                   deposition_friction = 0.1;
    std::optional<double>    compaction_friction;        ///< unset: the deposition friction
    double                   target_porosity     = 0.;
    double                   target_dry_unit_weight = 0.; ///< N/m³ (the .prm takes kN/m³)
    double                   estimated_porosity  = 0.4;
    double                   generation_height   = 0.;
    double                   max_platen_stress   = 50e3;
    double                   platen_speed        = 0.05;
    double                   max_time            = 10.;
    double                   rest_criterion      = 1e-6; ///< at rest when E_kin < this × M g d̄
    double                   max_grains          = 2e5;
    double                   layer_height        = 0.;  ///< m above the box floor: prepare in two layers (0: one)
    double                   layer_overfill      = 0.1;
    unsigned int             seed                = 1;

    static void declare(dealii::ParameterHandler &prm);
    void        parse(dealii::ParameterHandler &prm);
  };

  /** All parameters of the specimen scenario. */
  struct SpecimenScenarioParameters
  {
    SimulationParameters    simulation;
    ContactParameters       contact;
    SpecimenInputParameters specimen;

    static void declare(dealii::ParameterHandler &prm);
    void        parse(dealii::ParameterHandler &prm);
  };

  /**
   * The specimen scenario: grains from the grading (scalped as asked; the count and the cost
   * are printed before anything is generated), shapes from the template files, prepared by
   * prepare_specimen(). Writes into Simulation/Output directory: used_parameters.prm,
   * specimen.h5 (the saved state, for other scenarios to start from), particles.vtu and
   * walls.vtu, grading.csv (the generated specimen sieved at the input's sieves) and
   * summary.txt (the report; written last, so its presence marks a complete run). On failure
   * FAILED.txt says why. Relative file names are taken from @p input_directory. Fixed spheres
   * already in the box (a geogrid) can be given: see SpecimenParameters::obstacle_centre; and
   * the lower layer of an earlier specimen of the same grains (SpecimenReport::lower_layer).
   */
  SpecimenReport run_specimen_scenario(const SpecimenScenarioParameters &parameters,
                                       const std::string &input_directory, const std::string &used_parameters,
                                       std::ostream &log, const std::vector<Vec3> &obstacle_centre = {},
                                       const std::vector<double> &obstacle_radius = {},
                                       std::shared_ptr<const LowerLayer> lower_layer = {});
} // namespace interlock::dem

#endif
