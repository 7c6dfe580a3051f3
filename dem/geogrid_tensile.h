#ifndef interlock_dem_geogrid_tensile_h
#define interlock_dem_geogrid_tensile_h

#include <dem/contact_model.h>
#include <dem/geogrid.h>
#include <dem/parallel_bond.h>
#include <dem/parameters.h>

#include <deal.II/base/parameter_handler.h>

#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace interlock::dem
{
  /**
   * `subsection Geogrid`: the product geometry (lengths in mm in the .prm) and the density of
   * its spheres. Preset BG1, BG2 or TG1 takes the preset's dimensions (geogrid_preset()); the
   * entries Rib sphere diameter and Rib sphere spacing still apply when non-zero. Preset custom
   * takes every entry.
   */
  struct GeogridInputParameters
  {
    std::string     preset  = "BG2";
    GeogridGeometry custom;
    double          density = 800.; ///< kg/m³ (the seed's Table 1)

    GeogridGeometry geometry() const;

    static void declare(dealii::ParameterHandler &prm);
    void        parse(dealii::ParameterHandler &prm);
  };

  /**
   * `subsection Bond`: the bond law of geogrid spheres. Preset "seed table 1" is
   * seed_table1_bond() (see there for the reading of the printed units); "custom" takes the
   * entries. A strength of 0 means unbreakable.
   */
  struct BondInputParameters
  {
    std::string  preset = "seed table 1";
    ParallelBond custom;

    ParallelBond law() const;

    static void declare(dealii::ParameterHandler &prm);
    void        parse(dealii::ParameterHandler &prm);
  };

  /**
   * `subsection Tensile test`: a wide-width tensile test of a geogrid strip (after ISO 10319:
   * 200 mm wide, 100 mm between the clamps). The junctions at each end (and the ribs between
   * them) are clamped: one end held, the other pulled at constant speed along x. Gravity is off
   * (the strip hangs in the clamps of a real test). Local damping keeps it quasi-static; the
   * largest ratio of kinetic to bond energy is reported as the check.
   */
  struct TensileTestParameters
  {
    std::string direction     = "MD";  ///< pulled direction of the product: MD or XMD
    double      width         = 0.2;   ///< m (the .prm takes mm)
    double      gauge_length  = 0.1;   ///< m, nominal clamp distance (the .prm takes mm)
    double      pull_speed    = 0.25;  ///< m/s
    double      max_strain    = 0.15;
    double      local_damping = 0.7;
    double      time_step     = 0.;    ///< s; 0: Simulation/Time step safety × critical step
    double      record_strain = 5e-4;  ///< strain between rows of the curve
    unsigned int snapshots    = 4;     ///< VTU snapshots over the test (0: none)
    bool        calibrate     = false;
    std::vector<std::pair<double, double>> target_curve; ///< (strain, N/m)
    double       target_ultimate  = 0.; ///< N/m; 0: strength not calibrated
    unsigned int calibration_runs = 4;
    /// Calibration: set the parallel bond's strengths so that both parts of a bond break at
    /// the same separation (with_equal_breaking_separation) before fitting; false: as given.
    bool equal_breaking_separation = true;
    /// Calibration: fit Bond/Softening strain too when the targets bend over (their secant
    /// stiffness falls with strain); false: linear bonds through the least-squares line.
    bool calibrate_softening = true;

    static void declare(dealii::ParameterHandler &prm);
    void        parse(dealii::ParameterHandler &prm);
  };

  /** A tensile test's result. Force per metre is the pull over the strip's rib width. */
  struct TensileCurve
  {
    std::vector<double> strain, force_per_metre; ///< –, N/m
    std::vector<double> n_broken;                ///< broken bonds at each row
    std::vector<double> mean_bond_force, max_bond_force; ///< N, intact bonds, at each row
    std::vector<double> mean_rib_strain, max_rib_strain; ///< – (strain along the ribs)
    double width = 0., gauge_length = 0.;        ///< m: width carried by the strip's ribs, clamp distance
    std::size_t n_spheres = 0, n_bonds = 0, n_longitudinal_ribs = 0;
    double ultimate = 0., strain_at_ultimate = 0.; ///< N/m, –
    bool   ruptured = false;                       ///< the force fell below 10 % of its peak
    double max_kinetic_ratio = 0.;                 ///< largest E_kin / E_bond after 0.1 % strain, before breakage
    /** At the end: over the intact bonds, the stress over strength of the part of each that is
     * furthest from breaking (a bond fails when all its parts have). */
    double max_stress_ratio = 0.;
    double time_step = 0.;                         ///< s
    double wall_seconds = 0.;

    /** T(ε) by linear interpolation (N/m); negative if the curve does not reach @p strain. */
    double force_at(double strain) const;
    /** Slope of the least-squares line through the origin of the rows up to @p strain_limit
     * and before the first breakage (N/m). */
    double initial_stiffness(double strain_limit) const;
  };

  /**
   * Run one tensile test of a strip of @p geometry with bond law @p law. Contact between the
   * strip's spheres (after breakage) uses @p contacts. VTU snapshots go to @p snapshot_directory
   * when it is not empty. Progress lines go to @p log when given.
   */
  TensileCurve run_tensile_test(const GeogridGeometry &geometry, double density, const ParallelBond &law,
                                const ContactModel &contacts, const TensileTestParameters &test,
                                double time_step_safety, const std::string &snapshot_directory,
                                std::ostream *log);

  /** All parameters of the geogrid tensile scenario. */
  struct GeogridTensileParameters
  {
    SimulationParameters   simulation;
    ContactParameters      contact;
    GeogridInputParameters geogrid;
    BondInputParameters    bond;
    TensileTestParameters  test;

    void parse(dealii::ParameterHandler &prm);
  };

  /**
   * The geogrid tensile scenario, and with Tensile test/Calibrate the calibration of the bond
   * stiffness and strength to target values: the stiffnesses (parallel and contact bond) are
   * scaled together so that the initial stiffness matches the least-squares line through the
   * target points, the strengths so that the peak force matches the target ultimate; the test
   * is rerun until both agree within 1 % (or Calibration runs are spent). Writes into
   * Simulation/Output directory: used_parameters.prm, tensile.csv (strain, force per metre,
   * broken bonds), particles/bonds/walls .pvd snapshots, with calibration calibrated_bond.prm
   * (a Bond subsection to paste into other inputs) and calibration.csv (targets against the
   * fitted curve), and summary.txt last. On failure, FAILED.txt. Plot with
   * examples/geogrid_tensile/plot_tensile.py.
   */
  void run_geogrid_tensile_scenario(const GeogridTensileParameters &parameters, const std::string &used_parameters,
                                    std::ostream &log);
} // namespace interlock::dem

#endif
