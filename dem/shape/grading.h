#ifndef interlock_dem_shape_grading_h
#define interlock_dem_shape_grading_h

#include <cstdint>
#include <string>
#include <vector>

namespace interlock::dem
{
  /**
   * Characteristic sizes of a grading: D_p is the size that p % of the mass passes (m);
   * C_u = D60 / D10 (uniformity), C_c = D30² / (D10 D60) (curvature).
   */
  struct CharacteristicSizes
  {
    double d10 = 0., d30 = 0., d50 = 0., d60 = 0.; ///< m
    double uniformity = 0.;                      ///< C_u
    double curvature  = 0.;                      ///< C_c
  };

  /**
   * A particle size distribution by mass: a sieve table of sizes (m, increasing) and the
   * percentage of the mass passing each (non-decreasing, 100 at the largest sieve).
   *
   * Between sieves the curve is linear in log(size) (the semi-log interpolation of ASTM D6913
   * and AS 1141.11 for D-values); mass is therefore spread uniformly in log(size) within each
   * sieve interval when grains are generated.
   *
   * Size convention: the size of an irregular grain is its equivalent-sphere diameter
   * d = (6 V / π)^(1/3), so that its mass is ρ π d³ / 6 whatever its shape; the clump shapes
   * (clump_shape.h) are scaled by the same measure. For the shipped templates the intermediate
   * principal extent I, which is what decides passing a square-mesh sieve, is 0.93–1.22 d
   * (docs/shapes.md), so identifying the sieve size with d shifts the curve by less than one
   * sieve interval's width.
   */
  class GradingCurve
  {
  public:
    GradingCurve() = default;

    /**
     * A curve from sizes (m) and percent passing. @p name is used in messages (a file path or a
     * label); @p lines, if given, are the file lines of the rows. Throws naming the row (and
     * line) unless there are ≥ 2 rows, sizes are finite, > 0 and strictly increasing, passing
     * values are in [0, 100] and non-decreasing, and the last is 100.
     */
    GradingCurve(std::vector<double> sizes, std::vector<double> percent_passing, std::string name = "grading",
                 std::vector<unsigned int> lines = {});

    /**
     * Read a CSV sieve table: `#` comment lines and blank lines anywhere, a header
     * `size_mm,passing_percent` or `size_m,passing_percent` (the unit of the sizes), then one
     * row per sieve. Throws naming the file and line for a missing file, a wrong header, a
     * non-number, and everything the constructor rejects.
     */
    static GradingCurve read_csv(const std::string &path);

    const std::vector<double> &sizes() const { return sizes_; }           ///< m
    const std::vector<double> &percent_passing() const { return passing_; } ///< %
    const std::string         &name() const { return name_; }
    unsigned int               n_sieves() const { return static_cast<unsigned int>(sizes_.size()); }
    double min_size() const { return sizes_.front(); } ///< m, the smallest sieve
    double max_size() const { return sizes_.back(); }  ///< m, the largest sieve (100 % passing)

    /**
     * Percent of the mass passing @p size (m): interpolated linearly in log(size), 100 above the
     * largest sieve, 0 below the smallest if that passes 0 %. Throws below a smallest sieve that
     * passes more than 0 % (the curve says nothing about sizes finer than it).
     */
    double passing(double size) const;

    /**
     * D_p (m) for @p percent in [P(min_size), 100]: the smallest size with passing(size) ≥ p,
     * interpolated linearly in log(size). Throws naming the curve for a p outside that range
     * (e.g. D10 of a curve that passes 15 % at its smallest sieve: add a finer sieve).
     */
    double size_at_passing(double percent) const;

    /** D10, D30, D50, D60, C_u, C_c of the curve (throws as size_at_passing()). */
    CharacteristicSizes characteristic_sizes() const;

    /** One line: "D10 0.309 mm, D30 1.42 mm, D50 3.30 mm, D60 5.03 mm, Cu 16.3, Cc 1.30". */
    std::string summary() const;

  private:
    std::vector<double> sizes_;
    std::vector<double> passing_;
    std::string         name_ = "grading";
  };

  /** Write @p curve as a CSV sieve table (size_mm,passing_percent) with a comment line. */
  void write_grading_csv(const GradingCurve &curve, const std::string &path, const std::string &comment = "");

  /** What to do with the mass finer than the scalping cut-off. */
  enum class ScalpingHandling
  {
    /** Remove it; the rest of the curve is rescaled to 100 % (the specimen has less mass in
        fines and the same proportions above the cut-off). */
    drop,
    /** Add it to the smallest retained class [cut-off, next sieve], which keeps the mass and
        the curve above that sieve unchanged (the fines become grains of the smallest size). */
    replace_by_smallest_retained_class
  };

  /** A lower size cut-off (scalping) and its handling. */
  struct ScalpingParameters
  {
    double           cutoff   = 0.; ///< m; 0 or below the smallest sieve: the smallest sieve
    ScalpingHandling handling = ScalpingHandling::drop;
  };

  /** What scalp() did. */
  struct ScalpingReport
  {
    double           cutoff                = 0.; ///< m, the cut-off applied
    double           removed_mass_fraction = 0.; ///< fraction (0..1) of the input's mass finer than the cut-off
    ScalpingHandling handling              = ScalpingHandling::drop;
    double           class_lower = 0., class_upper = 0.; ///< m, the smallest retained class
    double           class_fraction_before = 0.;        ///< its mass fraction in the input
    double           class_fraction_after  = 0.;        ///< and in the scalped curve
    /** One line for the run log. */
    std::string description() const;
  };

  /** The curve grains are generated from, and the scalping report. */
  struct ScalpedGrading
  {
    GradingCurve   curve;
    ScalpingReport report;
  };

  /**
   * Apply a lower cut-off to @p curve. The cut-off is raised to the smallest sieve if below it
   * (nothing finer can be generated: a curve passing more than 0 % there has that much mass in
   * its pan, which is then what is removed). The result starts at the cut-off with 0 %
   * passing. Throws if the cut-off is not below the largest sieve.
   */
  ScalpedGrading scalp(const GradingCurve &curve, const ScalpingParameters &parameters);

  /**
   * Expected number of grains (not rounded) of solid volume @p solid_volume (m³) with the
   * mass distribution @p curve (which must pass 0 % at its smallest sieve): Σ over sieve
   * intervals [a, b] with mass fraction ΔP of V ΔP (a⁻³ − b⁻³) / (3 ln(b/a) π/6), the count of
   * grains of volume π d³ / 6 when mass is uniform in log d.
   */
  double expected_grain_count(const GradingCurve &curve, double solid_volume);

  /** The size of the job before any grain is generated. */
  struct SpecimenEstimate
  {
    double solid_volume   = 0.; ///< m³, box volume × (1 − porosity)
    double n_grains       = 0.; ///< expected
    double n_spheres      = 0.; ///< n_grains × spheres per grain
    double smallest_grain = 0.; ///< m, equivalent diameter
    double largest_grain  = 0.; ///< m
    double smallest_grain_mass   = 0.; ///< kg (0 without a density)
    /// s: √(m_min / k_n) of the lightest grain as a sphere (0 without density and stiffness);
    /// the specimen scenario replaces it by the clumps' own step for linear springs
    double critical_time_step    = 0.;
    std::string critical_origin = "sqrt(m/k_n) of the lightest grain as a sphere"; ///< what sets it
    double ns_per_sphere_step    = 0.; ///< the throughput the wall time assumes (0: none)
    double sphere_steps_per_second = 0.; ///< of simulated time: n_spheres / critical step
    double wall_seconds_per_simulated_second = 0.; ///< with the given ns per sphere-step (else 0)
    /** Set the critical step (s) and what sets it; the sphere-steps and wall time follow. */
    void set_critical_step(double dt, const std::string &origin);
    /** A few lines for the run log, with the counts and the cost. */
    std::string summary() const;
  };

  /**
   * Estimate the grains and the cost of a specimen of @p box_volume (m³) at @p porosity
   * (0..1) with the grading @p curve (as generated, e.g. after scalp()), @p spheres_per_grain
   * spheres per clump. With @p density (kg/m³) and @p normal_stiffness (N/m) the critical
   * time step of the lightest grain √(m/k_n) (the linear-spring estimate, before any safety
   * factor) and the sphere-steps per simulated second; with @p ns_per_sphere_step (measured,
   * e.g. the README's benchmark) the wall time per simulated second.
   */
  SpecimenEstimate estimate_specimen(const GradingCurve &curve, double box_volume, double porosity,
                                     unsigned int spheres_per_grain, double density = 0.,
                                     double normal_stiffness = 0., double ns_per_sphere_step = 0.);

  /**
   * Grain sizes (equivalent-sphere diameters, m) of total solid volume ≈ @p solid_volume (m³)
   * whose mass distribution follows @p curve, which must pass 0 % at its smallest sieve
   * (scalp() first otherwise).
   *
   * Sampled by mass and converted to counts: grains are generated from coarse to fine, the
   * k-th taking the interval [W, W + v] of the cumulative retained solid volume W (v its own
   * volume π d³/6), with its size the inverse of the mass curve at a uniformly random point of
   * that interval (stratified sampling by mass; fixed @p seed). So the specimen's passing at
   * every size is within one grain's mass fraction of the curve whatever the number of
   * grains, and the counts per class follow from d³. Generation stops when the remaining
   * volume is below half a grain of the smallest size. Returned coarse first.
   *
   * Throws before generating if the expected count exceeds @p max_grains, printing the count
   * and suggesting a scalping cut-off.
   */
  std::vector<double> sample_grain_sizes(const GradingCurve &curve, double solid_volume, std::uint64_t seed = 1,
                                         double max_grains = 5e6);

  /**
   * Sieve a set of grains: the mass percentage (grains of equal density, mass ∝ d³) passing
   * each of @p sieve_sizes (m, increasing; a grain passes a sieve not smaller than it). The
   * largest sieve must pass every grain. Use characteristic_sizes() on the result for the
   * specimen's D-values, interpolated between the same sieves as the input.
   */
  GradingCurve sieve_grains(const std::vector<double> &sizes, const std::vector<double> &sieve_sizes,
                            const std::string &name = "sieved specimen");
} // namespace interlock::dem

#endif
