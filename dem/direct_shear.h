#ifndef interlock_dem_direct_shear_h
#define interlock_dem_direct_shear_h

#include <dem/geogrid_tensile.h>
#include <dem/measurements.h>
#include <dem/parameters.h>
#include <dem/shear_box.h>
#include <dem/specimen_scenario.h>

#include <deal.II/base/parameter_handler.h>

#include <array>
#include <ostream>
#include <string>
#include <vector>

namespace interlock::dem
{
  /**
   * `subsection Direct shear`: the large-scale direct shear test of the seed study (a box of two
   * halves, the upper one moved at constant speed, the platen servo-controlled to a constant
   * normal stress, optionally a geogrid at the plane between the halves, clamped to the lower
   * half). SI units here; the .prm takes mm, mm/s and kPa where it says so.
   */
  struct DirectShearParameters
  {
    ShearBoxGeometry         box;                 ///< `Box size` (mm) and `Clearance` (mm)
    std::string              specimen_file;       ///< saved specimen (specimen.h5); empty: prepare one
    std::vector<std::string> configurations = {"none", "BG1", "BG2", "TG1"};
    std::vector<double>      normal_stresses = {6.7e3}; ///< Pa
    double shear_speed       = 0.01;   ///< m/s
    double max_shear_strain  = 0.10;   ///< Δx / L at the end
    double record_interval   = 0.5e-3; ///< m of shear displacement between rows of series.csv
    double max_consolidation_time = 0.5; ///< s of simulated time for the servo to settle
    double consolidation_creep    = 0.01; ///< end consolidation once the platen creeps slower than this × shear speed (0: off)
    double servo_gain        = 0.5;    ///< α of the PFC servo
    double servo_max_speed   = 0.05;   ///< m/s
    double servo_integral_time = 0.002; ///< s, the servo's integral term (0: proportional, PFC)
    double gap               = 0.;     ///< m between the halves; 0: 1.25 × the largest junction radius
    bool   clamp_geogrid     = true;   ///< the grid reaches beyond the box's sides and is clamped there
    bool   two_layers        = true;   ///< unreinforced specimens too are prepared in two layers (`Specimen preparation`)
    double geogrid_mass_scaling = 1.;  ///< S: geogrid density × S (time step), weight kept (1/S)
    double geogrid_normal_stiffness = 1e6, geogrid_tangential_stiffness = 5e5; ///< N/m, grain–geogrid
    double geogrid_friction  = 0.5;
    std::vector<double> profile_strains  = {0.04, 0.05};
    double profile_slice     = 0.01;   ///< m, slice thickness of the contact-force profile
    std::vector<double> snapshot_strains = {0., 0.05, 0.10};
    double shear_band_thickness = 0.;  ///< m for the inertial number; 0: 10 D50 of the grains
    double max_inertial_number  = 0.1; ///< refuse faster shearing

    /** Declare the `Direct shear` subsection (the others are shared with other scenarios). */
    static void declare(dealii::ParameterHandler &prm);
    void        parse(dealii::ParameterHandler &prm);
  };

  /** All parameters of the direct shear scenario. */
  struct DirectShearScenarioParameters
  {
    SimulationParameters    simulation;
    ContactParameters       contact;
    SpecimenInputParameters specimen; ///< used when Direct shear/Specimen file is empty
    GeogridInputParameters  geogrid;  ///< the `custom` configuration and the geogrid density
    BondInputParameters     bond;
    DirectShearParameters   shear;

    void parse(dealii::ParameterHandler &prm);
  };

  /** One test of a study: a configuration ("none", "BG1", "BG2", "TG1", "custom") at σ_n. */
  struct ShearTestCase
  {
    std::string geogrid = "none";
    double      normal_stress = 6.7e3; ///< Pa, applied by the platen
    std::string label() const;         ///< e.g. "TG1_6.7kPa"
  };

  /** "unreinforced" for "none", else the configuration itself: names of tests and directories. */
  std::string configuration_name(const std::string &configuration);

  /** One row of series.csv. */
  struct ShearRecord
  {
    double shear_displacement = 0.; ///< m
    double shear_strain = 0.;       ///< Δx / L
    double tau_upper = 0., tau_lower = 0.; ///< Pa, −F_x(upper half) / A and F_x(lower half) / A
    double sigma_platen = 0.;       ///< Pa, measured on the platen
    double sigma_plane = 0.;        ///< Pa, platen + weight of the grains above the plane, / A
    double sigma_bottom = 0.;       ///< Pa, measured on the bottom of the box (mean over the interval)
    double normal_strain = 0.;      ///< Δz / H, dilation positive
    double coordination = 0.;       ///< grain–grain contacts per grain
    Tensor3 fabric{};               ///< all sphere contacts in the box
    double contact_stress_zz = 0.;  ///< Pa, from contacts, in the specimen
    double boundary_stress_zz = 0.; ///< Pa, mean of platen and bottom
    double bond_mean_force = 0., bond_max_force = 0., rib_max_strain = 0.;
    std::size_t n_broken_bonds = 0;          ///< every part broken
    std::size_t n_parallel_broken_bonds = 0; ///< parallel bond broken, contact bond holding (no moment carried)
    EnergyBalance energies;
    double energy_error = 0.;       ///< J
    double time = 0.;               ///< s
    double ratio() const { return tau_upper / sigma_platen; }
  };

  /** Contact-force profile at one shear strain. */
  struct ShearProfile
  {
    double       shear_strain = 0.;
    ForceProfile profile;
  };

  /** What one test gave. */
  struct ShearTestResult
  {
    ShearTestCase             test;
    std::vector<ShearRecord>  series;
    std::vector<ShearProfile> profiles;
    std::size_t n_grains = 0, n_removed_grains = 0, n_geogrid_spheres = 0, n_geogrid_bonds = 0;
    double time_step = 0., inertial_number = 0., d50 = 0., upper_weight_stress = 0.;
    double shear_speed = 0., gap = 0.; ///< as run (m/s, m): Gap = 0 resolves from the configured grids
    double wall_seconds = 0.;
    StageTimes stages;                 ///< where the time loop spent it (consolidation and shear)
    double porosity = 0.;              ///< of the specimen under the platen as shearing starts (geogrid spheres count as solid, as in SpecimenReport)
    double peak_ratio = 0., strain_at_peak = 0., residual_ratio = 0.;
    double max_dilation = 0.;          ///< largest normal strain
    double peak_dilation_angle = 0.;   ///< degrees, largest atan(dz/dx) over 1 mm of shear
    double servo_error = 0.;           ///< largest |σ − target| / target after 0.5 % shear strain
    double servo_mean_error = 0.;      ///< mean of the same
    double tau_mismatch = 0.;          ///< |τ_upper − τ_lower| / τ_upper at the peak
    double stress_check = 0.;          ///< |σ_zz contacts − σ_zz boundary| / boundary at the peak
    double energy_error = 0.;          ///< |balance drift| / wall work at the end
  };

  /**
   * Run one direct shear test on the specimen saved in @p specimen_file (prepared in a box of
   * the shear box's footprint): the grains are copied into the shear box (those that would
   * intersect the geogrid are left out), the geogrid of @p test is placed at the shear plane
   * and its edges are clamped to the lower half, the platen servo brings the specimen to
   * σ_n (consolidation), then the upper half is moved at the shear speed to the maximum shear
   * strain. With a non-empty @p directory writes series.csv, profiles.csv, snapshots
   * (particles, walls, bonds, contacts .pvd) and summary.txt (last) there. Callable in-process
   * (the model–data loop runs it as a function of its parameters).
   *
   * Throws naming the entry for a specimen from another box, a geogrid that does not fit, σ_n
   * ≤ 0 or a shear speed with an inertial number above the limit.
   */
  ShearTestResult run_direct_shear_test(const DirectShearScenarioParameters &parameters,
                                        const std::string &specimen_file, const ShearTestCase &test,
                                        const std::string &directory, std::ostream &log);

  /**
   * Features that need a reference: interface efficiency α = tan δ / tan φ (peak ratio over
   * the unreinforced peak ratio at the same σ_n), the mean normal contact force at the
   * interface (the slice at the shear plane, profile nearest 5 %), and the depth of the zone
   * of raised contact forces (the furthest distance from the plane, contiguous, at which the
   * profile exceeds the unreinforced one by 10 %; 0 without a reference).
   */
  struct ShearTestComparison
  {
    double efficiency = 0., interface_force = 0., zone_depth = 0.;
  };
  ShearTestComparison compare_to_unreinforced(const ShearTestResult &test, const ShearTestResult *unreinforced,
                                              double shear_plane_z);

  /**
   * Prepare the specimen of @p configuration ("none" or a geogrid, placed at the shear plane
   * while the grains are deposited) in the shear box's footprint, with subsection Specimen of
   * @p parameters, into @p directory (the specimen scenario's files). Returns the path of
   * its specimen.h5. In two layers (`Specimen preparation`), @p lower_layer, if given, passes
   * the levelled lower layer on: used if set, set to the one prepared if not, so that a
   * study's specimens share it.
   */
  std::string prepare_shear_specimen(const DirectShearScenarioParameters &parameters, const std::string &configuration,
                                     const std::string &directory, const std::string &input_directory,
                                     const std::string &used_parameters, std::ostream &log,
                                     std::shared_ptr<const LowerLayer> *lower_layer = nullptr);

  /**
   * The direct shear scenario: one specimen (Direct shear/Specimen file, or prepared from
   * subsection Specimen in the shear box's footprint and saved as specimen.h5) serves every
   * configuration × normal stress; each test writes into its own directory
   * (`<configuration>_<σ>kPa/`), then summary.csv and summary.md (the table of the issue:
   * peak τ/σ_n, strain at peak, residual, max dilation, peak dilation angle, α, interface force,
   * zone depth, and the checks) are written. Plots: examples/direct_shear/plot_direct_shear.py.
   */
  std::vector<ShearTestResult> run_direct_shear_scenario(const DirectShearScenarioParameters &parameters,
                                                         const std::string &input_directory,
                                                         const std::string &used_parameters, std::ostream &log);

  /**
   * The sheet of @p geometry in the shear box of @p parameters, in the shear plane. With
   * clamp_geogrid (`Geogrid clamp = box sides`): built a pitch beyond the box and cut to the
   * ribs that reach inside (clamp_outside()), the spheres outside the box flagged for clamping.
   * Without: the junction spheres inside the box, nothing flagged. Throws naming `Direct
   * shear/Box size` and geogrid @p name when the box holds no complete rib.
   */
  GeogridSheet geogrid_sheet_in_box(const GeogridGeometry &geometry, const DirectShearParameters &parameters,
                                    const std::string &name);

} // namespace interlock::dem

#endif
