#ifndef interlock_dem_measured_data_h
#define interlock_dem_measured_data_h

#include <map>
#include <string>
#include <vector>

namespace interlock::dem
{
  /**
   * One direct shear curve: shear strain Δx/L → τ/σ_n and normal strain Δz/H (dilation
   * positive), as fractions. The strain increases strictly; spacing may be irregular.
   */
  struct ShearCurve
  {
    std::vector<double> strain;
    std::vector<double> ratio;
    std::vector<double> normal_strain; ///< empty when the test did not record it
    /** σ on the base of the box over the applied σ_n (what reaches the bottom past the walls); empty: not recorded. */
    std::vector<double> base_ratio;

    bool has_normal_strain() const { return !normal_strain.empty(); }
    bool has_base_ratio() const { return !base_ratio.empty(); }
  };

  /**
   * The features the model–data loop compares (NaN where a curve does not give one):
   * initial stiffness d(τ/σ_n)/dε_s over the first 1 % of strain, peak τ/σ_n and the strain at
   * it, residual τ/σ_n (mean over the last 20 % of the strain range), largest normal strain and
   * largest dilation rate dε_n/dε_s (a least-squares slope over 1 % of strain).
   */
  struct ShearFeatures
  {
    double initial_stiffness = 0., peak_ratio = 0., strain_at_peak = 0., residual_ratio = 0.;
    double max_normal_strain = 0., max_dilation_rate = 0.;

    static const std::vector<std::string> &names(); ///< in the order of values()
    std::vector<double>                    values() const;
    void                                   set(const std::string &name, double value);
  };

  /**
   * The features of @p curve on @p grid (increasing shear strains inside the curve's range):
   * the curve is interpolated linearly onto the grid and smoothed by a moving average over
   * @p smoothing (strain), so measured and simulated curves pass the same filter.
   */
  ShearFeatures shear_features(const ShearCurve &curve, const std::vector<double> &grid, double smoothing);

  /** @p y(@p x) interpolated linearly at @p at (clamped to the ends). */
  std::vector<double> interpolate(const std::vector<double> &x, const std::vector<double> &y,
                                  const std::vector<double> &at);

  /** One measured test: its condition, metadata with provenance, and a curve or given features. */
  struct MeasuredTest
  {
    std::string id;    ///< the file name without .csv
    std::string file;
    std::string test_type = "direct shear";
    std::string geogrid   = "none";
    double      normal_stress = 0.; ///< Pa
    std::map<std::string, std::string> metadata; ///< every `# key = value` line
    ShearCurve  curve;               ///< empty when the test gives features only
    std::map<std::string, double> given_features; ///< `# feature <name> = value` lines

    bool has_curve() const { return !curve.strain.empty(); }
  };

  /** A data set: the test files (.csv) of a folder such as data/measured/SET, in file-name order. */
  struct MeasuredDataSet
  {
    std::string               name;
    std::string               directory;
    std::vector<MeasuredTest> tests;
    std::vector<std::string>  warnings; ///< kept for the report
  };

  /**
   * Read a data set (format: docs/model_data.md and data/measured/README.md). Every test file
   * has `# key = value` metadata — test_type, geogrid, normal_stress_kPa, source and
   * provenance required; specimen, density, shearing rate recommended — and a curve with the
   * units in its column names (shear_strain_percent or shear_strain_fraction; stress_ratio or
   * shear_stress_kPa; optionally normal_strain_percent or normal_strain_fraction), or
   * `# feature name = value` lines instead. Throws naming the file, line and column for a
   * missing column or unit, a non-monotonic strain, a curve of fewer than 5 points, σ_n ≤ 0, a
   * test type or geogrid the model cannot represent, and for an empty set.
   */
  MeasuredDataSet read_measured_data(const std::string &directory);

  /** Write @p test in the format read_measured_data() reads (strains in percent). */
  void write_measured_test(const MeasuredTest &test, const std::string &path);
} // namespace interlock::dem

#endif
