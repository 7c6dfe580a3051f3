#ifndef interlock_dem_diagnose_h
#define interlock_dem_diagnose_h

#include <dem/measured_data.h>

#include <deal.II/base/parameter_handler.h>

#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace interlock::dem
{
  /** An entry of the model set to a value: subsection path ("Contact/Walls"), entry, value. */
  struct ModelSetting
  {
    std::string subsection, entry, value;
  };

  /**
   * A candidate extension of the model: one real mechanism with one parameter (a `.prm`
   * entry) whose neutral value — the model's own value of that entry — is the baseline, and the
   * signature the literature says it leaves (../shared/reference/literature.md).
   */
  struct CandidateMechanism
  {
    std::string name;       ///< e.g. "rolling resistance"
    std::string subsection; ///< e.g. "Contact" or "Contact/Walls"
    std::string entry;      ///< e.g. "Rolling friction"
    std::string symbol;     ///< e.g. "mu_r"
    double      lower = 0., upper = 1.; ///< admissible range of the parameter
    double      probe_step = 0.1;       ///< the signature is measured at neutral + this
    bool        geogrid_only = false;   ///< acts only on reinforced tests
    std::string signature;              ///< the expected signature, in words
    /**
     * Settings applied together with the parameter: a law switch (Hertz–Mindlin). Such a
     * candidate has no neutral value; its range and probe are factors on the model's value of
     * the entry (`relative`).
     */
    std::vector<ModelSetting> switches = {};
    bool                      relative = false;
  };

  /** Every candidate Interlock knows, in catalogue order (docs/model_data.md). */
  const std::vector<CandidateMechanism> &candidate_catalogue();

  /** `subsection Diagnose` of the model file: how the loop runs (defaults suit CI-sized models). */
  struct DiagnoseParameters
  {
    unsigned int             realisations = 3;   ///< specimens (seeds Seed, Seed+1, ...) for the scatter
    std::vector<std::string> candidates;         ///< empty: the whole catalogue
    unsigned int             fit_candidates = 2; ///< fit this many of the best-ranked
    std::vector<double>      held_out_stresses;  ///< Pa; empty: the middle σ_n of each configuration
    double                   significance = 2.0;  ///< a discrepancy is real above this many scatters
    bool                     replicate_scatter = true; ///< pool the data replicates' spread into the scatter
    unsigned int             max_evaluations = 6; ///< of the 1-D search, per fitted candidate
    unsigned int             parallel_runs = 0;  ///< simulations at a time; 0: one per core
    double                   strain_step = 0.0025; ///< of the common strain grid
    double                   smoothing   = 0.01;   ///< moving-average width (strain) for features
    std::string              specimen_directory;   ///< where specimens are kept; empty: <output>/specimens

    static void declare(dealii::ParameterHandler &prm);
    void        parse(dealii::ParameterHandler &prm);
  };

  /** One test compared with the model. */
  struct TestComparison
  {
    std::string   test_id;        ///< the ids of the condition's replicate tests, joined by " + "
    unsigned int  replicates = 1; ///< measured curves compared as their mean
    std::string   geogrid;
    double        normal_stress = 0.;
    bool          held_out = false;
    ShearFeatures measured, simulated, scatter; ///< simulated: mean of the realisations
    double        error_before = 0.;  ///< curve (or feature) error of the baseline, in scatters
    double        error_after  = 0.;  ///< the same with the named extension (0 when none)
  };

  /** A candidate's signature and, when fitted, its fit. */
  struct CandidateResult
  {
    CandidateMechanism mechanism;
    double neutral = 0.;            ///< the model's value
    double lower = 0., upper = 0.;  ///< the admissible range (relative ones resolved)
    bool   applicable = true;       ///< false: it acts on none of the tests (why in note)
    double explained = 0.;          ///< share of the discrepancy its signature explains (0..1)
    double linear_estimate = 0.;    ///< the parameter value the signature suggests
    bool   fitted = false;
    double value = 0., uncertainty = 0.; ///< fitted value, ± from the objective's curvature and scatter
    double calibration_before = 0., calibration_after = 0.; ///< RMS error over calibration tests
    double held_out_before = 0., held_out_after = 0.;       ///< RMS error over held-out tests
    double gain = 0.;               ///< held_out_before − held_out_after
    unsigned int evaluations = 0;
    std::vector<std::pair<double, double>> tried; ///< (value, RMS calibration error) of each fit evaluation
    std::string  note;              ///< why rejected, or the evidence
  };

  /** What the loop found. */
  struct DiagnoseReport
  {
    std::vector<TestComparison>  tests;
    std::vector<CandidateResult> candidates; ///< ranked by explained share
    double overall_error = 0.;      ///< RMS over tests of error_before
    double error_scatter = 0.;      ///< scatter of a test's error between realisations
    double peak_trend_measured = 0., peak_trend_simulated = 0., peak_trend_scatter = 0.; ///< d peak / d ln σ_n
    bool   significant = false;     ///< overall_error > significance
    int    named = -1;              ///< index into candidates of the named cause, −1: none
    std::vector<std::string> warnings;
    std::string report_file, extended_model_file;
    unsigned int simulations = 0;   ///< run (cached ones not counted)
  };

  /**
   * Synthetic "measured" data made with Interlock itself, for tests and examples: the model
   * with @p hidden settings applied, sheared on a specimen of seed @p specimen_seed, sampled at
   * irregular strains (steps drawn in [0.5, 1.5] × @p strain_step) with Gaussian noise of the
   * given standard deviations (fixed @p noise_seed).
   */
  struct SyntheticDataParameters
  {
    std::vector<double>       normal_stresses = {10e3, 20e3, 40e3}; ///< Pa
    std::string               geogrid = "none";
    std::vector<ModelSetting> hidden;
    unsigned int              specimen_seed = 101; ///< of the first replicate; the others count up
    unsigned int              replicates    = 1;   ///< tests per condition, each on its own specimen
    unsigned int              noise_seed    = 1;
    double                    noise_ratio   = 0.02;  ///< of τ/σ_n
    double                    noise_normal_strain = 2e-4;
    double                    strain_step   = 0.003;
    std::string               provenance = "synthetic: generated by Interlock (write_synthetic_data_set)";
    std::string               specimen_directory; ///< keep and reuse the specimen here; empty: a temporary one
    bool                      base_stress = true; ///< record the base stress ratio (noise as τ/σ_n)
  };

  /**
   * Declare in @p prm what a model file of the loop holds: `Scenario` and the subsections of the
   * direct shear scenario (Simulation, Contact, Particles, Walls, Specimen, Geogrid, Bond, Direct
   * shear) with `Diagnose`. The executable declares these among all its scenarios; programs that
   * read only a loop's model (tests, benches) declare this.
   */
  void declare_diagnose_model(dealii::ParameterHandler &prm);

  /** Write the data set of @p parameters into @p directory (created) and read it back. */
  MeasuredDataSet write_synthetic_data_set(dealii::ParameterHandler &model, const SyntheticDataParameters &parameters,
                                           const std::string &input_directory, const std::string &directory,
                                           std::ostream &log);

  /**
   * The model–data loop on @p data with the direct shear model in @p model (a parsed parameter
   * handler: the `direct shear` scenario's subsections and `Diagnose`): run the model for
   * every measured condition on prepared specimens (several realisations), compare curves and
   * features, rank the catalogue's candidates by how well their signature matches the
   * discrepancy, fit the best on the calibration tests by a 1-D search, score them on the
   * held-out tests and name the cause with the best held-out gain above the scatter. Writes
   * into @p output_directory: report.md (plots: examples/diagnose/plot_diagnose.py),
   * comparison.csv, candidates.csv, curves.csv, extended_model.prm when a cause is named;
   * report.md is written last. @p model is left as it came.
   */
  DiagnoseReport diagnose(const MeasuredDataSet &data, dealii::ParameterHandler &model,
                          const std::string &input_directory, const std::string &output_directory,
                          std::ostream &log);
} // namespace interlock::dem

#endif
