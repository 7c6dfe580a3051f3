// The model–data loop (DESIGN.md, "Model–data loop"; docs/model_data.md): compare, rank
// candidate extensions by signature, fit on calibration tests, score on held-out tests.

#include <dem/diagnose.h>
#include <dem/direct_shear.h>
#include <dem/format.h>
#include <dem/run_directory.h>
#include <dem/simulation.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/utilities.h>

#include <Eigen/Dense>

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <numeric>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <thread>

namespace interlock::dem
{
  namespace fs = std::filesystem;
  using dealii::ExcMessage;

  const std::vector<CandidateMechanism> &candidate_catalogue()
  {
    static const std::vector<CandidateMechanism> c = {
      {"rolling resistance", "Contact", "Rolling friction", "mu_r", 0., 0.6, 0.15, false,
       "peak and residual tau/sigma_n too low and dilation too low in the baseline (grains roll instead of "
       "interlocking); the gap shows at every sigma_n"},
      {"friction decay", "Contact", "Friction decay exponent", "beta", 0., 1., 0.2, false,
       "measured tau/sigma_n falls with sigma_n while the baseline's stays flat; the baseline over-predicts "
       "more at high sigma_n (asperity damage, stress-dependent friction)"},
      {"wall friction", "Contact/Walls", "Friction coefficient", "mu_wall", 0., 0.8, 0.3, false,
       "tau/sigma_n offset at all strains (the box walls carry shear) with dilation suppressed"},
      {"rib bending", "Bond", "Moment contribution", "beta_bond", 0., 1., -0.5, true,
       "reinforced tests only: interface efficiency too high (rigid ribs) or too low (floppy ribs)"},
      {"hertz mindlin", "Contact", "Young modulus", "E", 0.1, 3., 0.5, false,
       "initial slope too steep and peak too early in the baseline; linear springs do not stiffen with "
       "sigma_n (unreinforced tests only)",
       {{"Contact", "Law", "hertz mindlin"}}, true},
    };
    return c;
  }

  void declare_diagnose_model(dealii::ParameterHandler &prm)
  {
    prm.declare_entry("Scenario", "direct shear", dealii::Patterns::Anything());
    GranularBoxParameters::declare(prm);
    SpecimenInputParameters::declare(prm);
    GeogridInputParameters::declare(prm);
    BondInputParameters::declare(prm);
    DirectShearParameters::declare(prm);
    DiagnoseParameters::declare(prm);
  }

  void DiagnoseParameters::declare(dealii::ParameterHandler &prm)
  {
    using namespace dealii::Patterns;
    prm.enter_subsection("Diagnose");
    prm.declare_entry("Specimen realisations", "3", Integer(1, 20),
                      "Specimens (seeds Specimen/Seed, Seed+1, ...) every condition is run on: their spread "
                      "is the simulation's own scatter. At least 2 for a scatter estimate.");
    prm.declare_entry("Candidates", "", List(Anything(), 0, 20, ","),
                      "Candidate extensions to consider (names from docs/model_data.md: rolling resistance, "
                      "friction decay, wall friction, rib bending, hertz mindlin); empty: all.");
    prm.declare_entry("Fitted candidates", "2", Integer(1, 10), "Fit this many of the best-ranked candidates.");
    prm.declare_entry("Held-out normal stresses", "", List(Double(0.), 0, 100, ","),
                      "Normal stresses (kPa) whose tests are held out of the fit and score it; empty: the "
                      "middle sigma_n of each configuration (the highest of two).");
    prm.declare_entry("Significance", "2.0", Double(0.),
                      "A discrepancy is real when the RMS curve error exceeds this many scatters "
                      "(simulation realisations, data replicates and the data's noise together). In the "
                      "test model, 0 of 20 draws of the baseline's own data reached 2.0 (docs/model_data.md).");
    prm.declare_entry("Replicate scatter", "true", Bool(),
                      "Pool the spread between a condition's replicate tests (the data's own specimens) with "
                      "the spread between the realisations, weighted by their degrees of freedom (n - 1 and "
                      "R - 1): the scatter then rests on more specimens than the model's R. false: the "
                      "realisations alone.");
    prm.declare_entry("Maximum evaluations", "6", Integer(3, 50),
                      "Parameter values the 1-D search tries per fitted candidate. The fitted value is the "
                      "vertex of the least-squares parabola through them (when it lies among them), run once "
                      "more.");
    prm.declare_entry("Parallel runs", "0", Integer(0, 256), "Simulations run at a time; 0: one per core.");
    prm.declare_entry("Strain step", "0.0025", Double(1e-5, 0.1),
                      "Spacing of the common shear-strain grid curves are compared on (fraction).");
    prm.declare_entry("Smoothing", "0.01", Double(0., 0.1),
                      "Moving-average width (shear strain, fraction) before features are read off a curve.");
    prm.declare_entry("Specimen directory", "", Anything(),
                      "Where prepared specimens are kept and reused (when their model and seed match); "
                      "empty: <output directory>/specimens.");
    prm.leave_subsection();
  }

  void DiagnoseParameters::parse(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Diagnose");
    realisations    = static_cast<unsigned int>(prm.get_integer("Specimen realisations"));
    candidates      = dealii::Utilities::split_string_list(prm.get("Candidates"), ',');
    fit_candidates  = static_cast<unsigned int>(prm.get_integer("Fitted candidates"));
    held_out_stresses.clear();
    for (const std::string &s : dealii::Utilities::split_string_list(prm.get("Held-out normal stresses"), ','))
      held_out_stresses.push_back(1e3 * std::stod(s));
    significance    = prm.get_double("Significance");
    replicate_scatter = prm.get_bool("Replicate scatter");
    max_evaluations = static_cast<unsigned int>(prm.get_integer("Maximum evaluations"));
    parallel_runs   = static_cast<unsigned int>(prm.get_integer("Parallel runs"));
    strain_step     = prm.get_double("Strain step");
    smoothing       = prm.get_double("Smoothing");
    specimen_directory = prm.get("Specimen directory");
    prm.leave_subsection();
    for (const std::string &name : candidates)
    {
      const auto &cat = candidate_catalogue();
      AssertThrow(std::any_of(cat.begin(), cat.end(), [&](const CandidateMechanism &m) { return m.name == name; }),
                  ExcMessage("Diagnose/Candidates: '" + name + "' is not a candidate; the catalogue has rolling "
                             "resistance, friction decay, wall friction, rib bending, hertz mindlin."));
    }
  }

  namespace
  {
    const double nan = std::numeric_limits<double>::quiet_NaN();

    // ---- Parameter variants -------------------------------------------------------------

    using Setting = ModelSetting;

    /** The model settings of candidate @p m at parameter value @p value. */
    std::vector<Setting> settings_of(const CandidateMechanism &m, const double value)
    {
      std::vector<Setting> s = m.switches;
      s.push_back({m.subsection, m.entry, fmt(value, "%.6g")});
      return s;
    }

    std::string access(dealii::ParameterHandler &prm, const Setting &s, const bool write)
    {
      const std::vector<std::string> path = dealii::Utilities::split_string_list(s.subsection, '/');
      for (const std::string &p : path)
        prm.enter_subsection(p);
      const std::string old = prm.get(s.entry);
      if (write)
        prm.set(s.entry, s.value);
      for (std::size_t k = 0; k < path.size(); ++k)
        prm.leave_subsection();
      return old;
    }

    std::string get_entry(dealii::ParameterHandler &prm, const std::string &sub, const std::string &entry)
    {
      return access(prm, {sub, entry, ""}, false);
    }

    /** The model's direct shear parameters with @p settings applied, and its text (a cache key). */
    DirectShearScenarioParameters variant(dealii::ParameterHandler &prm, const std::vector<Setting> &settings,
                                          std::string &text)
    {
      std::vector<Setting> undo;
      for (const Setting &s : settings)
        undo.push_back({s.subsection, s.entry, access(prm, s, true)});
      DirectShearScenarioParameters p;
      std::ostringstream            out;
      try
      {
        p.parse(prm);
        prm.print_parameters(out, static_cast<dealii::ParameterHandler::OutputStyle>(dealii::ParameterHandler::PRM | dealii::ParameterHandler::Short));
      }
      catch (...)
      {
        for (auto it = undo.rbegin(); it != undo.rend(); ++it)
          access(prm, *it, true);
        throw;
      }
      for (auto it = undo.rbegin(); it != undo.rend(); ++it)
        access(prm, *it, true);
      text = out.str();
      return p;
    }

    // ---- Runs: a pool of threads, each simulation serial, and a process-wide cache --------

    std::mutex                        cache_mutex;
    std::map<std::string, ShearCurve> cache;

    struct Job
    {
      DirectShearScenarioParameters parameters;
      std::string                   specimen; ///< shear: the specimen file; preparation: its directory
      ShearTestCase                 test;
      std::string                   key;
      bool                          prepare = false;
      ShearCurve                    curve;
      std::string                   error;
    };

    ShearCurve curve_of(const ShearTestResult &r)
    {
      ShearCurve c;
      for (const ShearRecord &s : r.series)
        if (c.strain.empty() || s.shear_strain > c.strain.back())
        {
          c.strain.push_back(s.shear_strain);
          c.ratio.push_back(s.ratio());
          c.normal_strain.push_back(s.normal_strain);
          c.base_ratio.push_back(s.sigma_bottom / s.sigma_platen);
        }
      return c;
    }

    class Runner
    {
    public:
      Runner(const unsigned int parallel, const std::string &input_directory, std::ostream &log)
        : parallel_(parallel > 0 ? parallel : std::max(1u, std::thread::hardware_concurrency()))
        , input_directory_(input_directory)
        , log_(log)
      {}

      /** Run @p jobs (cached results are taken from the cache); throws the first failure. */
      void run(std::vector<Job> &jobs, const std::string &stage)
      {
        std::vector<std::size_t> pending;
        std::vector<std::pair<std::size_t, std::size_t>> copies; // (job, the job it repeats)
        {
          std::lock_guard<std::mutex>        lock(cache_mutex);
          std::map<std::string, std::size_t> first; // replicate tests of one condition run once
          for (std::size_t k = 0; k < jobs.size(); ++k)
          {
            const auto it = jobs[k].prepare ? cache.end() : cache.find(jobs[k].key);
            if (it != cache.end())
              jobs[k].curve = it->second;
            else if (!jobs[k].prepare && first.count(jobs[k].key))
              copies.emplace_back(k, first[jobs[k].key]);
            else
            {
              first[jobs[k].key] = k;
              pending.push_back(k);
            }
          }
        }
        const auto copy_repeats = [&]() {
          for (const auto &[k, of] : copies)
            jobs[k].curve = jobs[of].curve;
        };
        if (pending.empty())
          return copy_repeats();
        const auto            start = std::chrono::steady_clock::now();
        std::atomic<std::size_t> next{0};
        std::size_t           done = 0;
        std::mutex            log_mutex;
        auto                  work = [&]() {
          omp_set_num_threads(parallel_ > 1 ? 1 : omp_get_max_threads());
          for (std::size_t n; (n = next++) < pending.size();)
          {
            Job               &job = jobs[pending[n]];
            std::ostringstream quiet;
            try
            {
              if (job.prepare)
                prepare_shear_specimen(job.parameters, job.test.geogrid, job.specimen, input_directory_, "", quiet);
              else
              {
                job.curve = curve_of(run_direct_shear_test(job.parameters, job.specimen, job.test, "", quiet));
                std::lock_guard<std::mutex> lock(cache_mutex);
                cache[job.key] = job.curve;
              }
            }
            catch (const std::exception &e)
            {
              job.error = user_message(e);
            }
            std::lock_guard<std::mutex> lock(log_mutex);
            ++done;
            const double elapsed =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            log_ << "diagnose: " << stage << ": " << done << "/" << pending.size() << " runs, elapsed "
                 << fmt(elapsed, "%.0f") << " s, ETA " << fmt(elapsed / done * (pending.size() - done), "%.0f")
                 << " s" << std::endl;
          }
        };
        std::vector<std::thread> threads;
        for (unsigned int t = 1; t < std::min<std::size_t>(parallel_, pending.size()); ++t)
          threads.emplace_back(work);
        work();
        for (std::thread &t : threads)
          t.join();
        simulations_ += pending.size();
        for (const std::size_t k : pending)
          AssertThrow(jobs[k].error.empty(),
                      ExcMessage("diagnose: " + stage + ", " + (jobs[k].prepare ? "preparing " + jobs[k].specimen :
                                 jobs[k].test.label()) + ": " + jobs[k].error));
        copy_repeats();
      }

      unsigned int simulations() const { return simulations_; }

    private:
      unsigned int  parallel_;
      std::string   input_directory_;
      std::ostream &log_;
      unsigned int  simulations_ = 0;
    };

    /**
     * Prepare, through @p runner, the specimens of @p model with seeds @p seeds for @p config
     * in @p directories (one per seed), unless a directory already holds one of the same key.
     * The specimen depends on the Simulation, Contact and Specimen entries only, but the whole
     * model is the key: safe, and a changed model simply prepares again.
     */
    void prepare_specimens(Runner &runner, dealii::ParameterHandler &model, const std::string &config,
                           const std::vector<unsigned int> &seeds, const std::vector<fs::path> &directories,
                           const std::string &stage)
    {
      std::vector<Job> prep;
      for (std::size_t k = 0; k < seeds.size(); ++k)
      {
        std::string text;
        Job         job;
        job.parameters = variant(model, {{"Specimen", "Seed", std::to_string(seeds[k])}}, text);
        job.parameters.simulation.progress = false;
        job.specimen     = directories[k].string();
        job.test.geogrid = config;
        job.prepare      = true;
        job.key = text + "\nconfiguration = " + config + "\nstate format = " +
                  std::to_string(Simulation::saved_state_version());
        std::ifstream     old_key(directories[k] / "key.txt");
        const std::string stored((std::istreambuf_iterator<char>(old_key)), std::istreambuf_iterator<char>());
        if (stored != job.key || !fs::exists(directories[k] / "specimen.h5"))
          prep.push_back(std::move(job));
      }
      runner.run(prep, stage);
      for (const Job &job : prep)
        std::ofstream(fs::path(job.specimen) / "key.txt") << job.key;
    }

    // ---- Statistics ---------------------------------------------------------------------

    double mean(const std::vector<double> &v)
    {
      return v.empty() ? nan : std::accumulate(v.begin(), v.end(), 0.) / v.size();
    }

    double stdev(const std::vector<double> &v)
    {
      if (v.size() < 2)
        return 0.;
      const double m = mean(v);
      double       s = 0.;
      for (const double x : v)
        s += (x - m) * (x - m);
      return std::sqrt(s / (v.size() - 1));
    }

    double rms(const std::vector<double> &v)
    {
      double s = 0.;
      for (const double x : v)
        s += x * x;
      return v.empty() ? 0. : std::sqrt(s / v.size());
    }

    /** Least-squares slope of y against x (0 with fewer than two distinct x). */
    double trend(const std::vector<double> &x, const std::vector<double> &y)
    {
      const double mx = mean(x), my = mean(y);
      double       sxy = 0., sxx = 0.;
      for (std::size_t k = 0; k < x.size(); ++k)
      {
        sxy += (x[k] - mx) * (y[k] - my);
        sxx += (x[k] - mx) * (x[k] - mx);
      }
      return sxx > 0. ? sxy / sxx : 0.;
    }

    /** A curve on a test's grid. */
    struct GridCurve
    {
      std::vector<double> ratio, normal, base; ///< τ/σn, normal strain, base stress ratio
    };

    GridCurve on_grid(const ShearCurve &c, const std::vector<double> &grid)
    {
      GridCurve g;
      g.ratio = interpolate(c.strain, c.ratio, grid);
      if (c.has_normal_strain())
        g.normal = interpolate(c.strain, c.normal_strain, grid);
      if (c.has_base_ratio())
        g.base = interpolate(c.strain, c.base_ratio, grid);
      return g;
    }

    /** Everything the loop keeps per measured test. */
    struct TestData
    {
      const MeasuredTest *test; ///< the first of replicates
      /** Every measured curve of this condition (same geogrid and σn): replicate tests are
       *  compared as their mean, whose specimen scatter is 1/n of one test's. */
      std::vector<const MeasuredTest *> replicates;
      std::string         id; ///< the replicates' ids, joined by " + "
      std::vector<double> grid;
      std::vector<GridCurve>     replicate_curves;   ///< each replicate on the grid
      std::vector<ShearFeatures> replicate_features; ///< each replicate's features
      GridCurve           measured;
      ShearFeatures       measured_features;
      std::vector<std::string> features; ///< the features this test is compared on
    };
    /** The mean of @p d's replicate curves on its grid, and the mean of their features (as the
     *  simulated features are the mean of the realisations'). A part (normal strain, base
     *  stress) missing from one replicate is compared on none, with a warning. */
    void compare_replicates_as_mean(TestData &d, const double smoothing, std::vector<std::string> &warnings)
    {
      for (const MeasuredTest *r : d.replicates)
      {
        d.replicate_curves.push_back(on_grid(r->curve, d.grid));
        d.replicate_features.push_back(shear_features(r->curve, d.grid, smoothing));
      }
      const double n = static_cast<double>(d.replicates.size());
      // The mean of one part over the replicates; empty when one of them lacks it.
      const auto mean_of = [&](std::vector<double> GridCurve::*part, const std::string &what) {
        std::vector<double> sum(d.grid.size(), 0.);
        bool                some = false, all = true;
        for (const GridCurve &g : d.replicate_curves)
        {
          const std::vector<double> &v = g.*part;
          some |= !v.empty();
          all &= !v.empty();
          for (std::size_t i = 0; i < v.size(); ++i)
            sum[i] += v[i];
        }
        if (some && !all)
          warnings.push_back("replicates " + d.id + ": not every one has the " + what +
                             "; it is compared on none of them");
        if (!all)
          return std::vector<double>();
        for (double &x : sum)
          x /= n;
        return sum;
      };
      d.measured.ratio  = mean_of(&GridCurve::ratio, "shear stress ratio");
      d.measured.normal = mean_of(&GridCurve::normal, "normal strain");
      d.measured.base   = mean_of(&GridCurve::base, "base stress");
      std::vector<double> f(ShearFeatures::names().size(), 0.);
      for (const ShearFeatures &rf : d.replicate_features)
      {
        const std::vector<double> v = rf.values();
        for (std::size_t k = 0; k < f.size(); ++k)
          f[k] += v[k] / n;
      }
      for (std::size_t k = 0; k < f.size(); ++k)
      {
        d.measured_features.set(ShearFeatures::names()[k], f[k]);
        if (std::isfinite(f[k]))
          d.features.push_back(ShearFeatures::names()[k]);
      }
    }
  } // namespace

  namespace
  {
    DiagnoseReport diagnose_in(const MeasuredDataSet &data, dealii::ParameterHandler &model,
                               const DiagnoseParameters &dp, const std::string &input_directory,
                               const std::string &output_directory, std::ostream &log)
  {
    DiagnoseReport report;
    report.warnings = data.warnings;
    Runner runner(dp.parallel_runs, input_directory, log);
    const unsigned int R = dp.realisations;
    if (R < 2)
      report.warnings.push_back("Diagnose/Specimen realisations = 1: the simulation's own scatter is not "
                                "estimated (only the data replicates' spread, if any, and the data's noise count)");

    // The strain range the model must cover, and each test's comparison grid.
    double max_strain = 0.;
    for (const MeasuredTest &t : data.tests)
      if (t.has_curve())
        max_strain = std::max(max_strain, t.curve.strain.back());
    DirectShearScenarioParameters base_check;
    base_check.parse(model);
    if (max_strain == 0.)
      max_strain = base_check.shear.max_shear_strain;
    max_strain = std::min(std::ceil(max_strain / 0.005) * 0.005, 0.3);
    const std::vector<Setting> loop_settings = {{"Direct shear", "Maximum shear strain", fmt(max_strain, "%.6g")}};

    // Conditions: replicate curves (same geogrid and σn) form one, compared as their mean.
    std::vector<TestData> tests;
    for (const MeasuredTest &t : data.tests)
    {
      const auto same = std::find_if(tests.begin(), tests.end(), [&](const TestData &d) {
        return t.has_curve() && d.test->has_curve() && d.test->geogrid == t.geogrid &&
               std::abs(d.test->normal_stress - t.normal_stress) < 1e-6 * t.normal_stress;
      });
      if (same != tests.end())
      {
        same->replicates.push_back(&t);
        same->id += " + " + t.id;
        continue;
      }
      TestData d;
      d.test       = &t;
      d.replicates = {&t};
      d.id         = t.id;
      tests.push_back(d);
    }
    for (TestData &d : tests)
    {
      const MeasuredTest &t = *d.test;
      double lo = 0., hi = max_strain;
      for (const MeasuredTest *r : d.replicates)
        if (r->has_curve())
        {
          lo = std::max(lo, r->curve.strain.front());
          hi = std::min(hi, r->curve.strain.back());
        }
      for (double e = lo; e <= hi + 1e-12; e += dp.strain_step)
        d.grid.push_back(e);
      AssertThrow(d.grid.size() >= 5, ExcMessage("Measured test " + d.id + " covers shear strains " + fmt(100. * lo) +
                                                 "-" + fmt(100. * hi) + " % only" +
                                                 (d.replicates.size() > 1 ? " in common" : "") +
                                                 ": fewer than 5 points of the comparison grid (Diagnose/Strain "
                                                 "step)."));
      if (t.has_curve())
        compare_replicates_as_mean(d, dp.smoothing, report.warnings);
      else
        for (const auto &[n, v] : t.given_features)
        {
          d.measured_features.set(n, v);
          d.features.push_back(n);
        }
    }

    // Specimens: one per configuration and realisation, kept and reused when model and seed match.
    const std::string spec_dir = dp.specimen_directory.empty() ? (fs::path(output_directory) / "specimens").string() :
                                                                 dp.specimen_directory;
    std::set<std::string> configurations;
    for (const MeasuredTest &t : data.tests)
      configurations.insert(t.geogrid);
    const unsigned int     seed0 = static_cast<unsigned int>(std::stoul(get_entry(model, "Specimen", "Seed")));
    std::map<std::pair<std::string, unsigned int>, std::string> specimen_of;
    for (const std::string &config : configurations)
    {
      std::vector<unsigned int> config_seeds;
      std::vector<fs::path>     dirs;
      for (unsigned int k = 0; k < R; ++k)
      {
        config_seeds.push_back(seed0 + k);
        dirs.push_back(fs::path(spec_dir) / (configuration_name(config) + "_seed" + std::to_string(seed0 + k)));
        specimen_of[{config, k}] = (dirs.back() / "specimen.h5").string();
      }
      prepare_specimens(runner, model, config, config_seeds, dirs, "preparing specimens");
    }

    // Run a parameter variant on tests (indices) and realisations; curves[test][realisation].
    auto run_variant = [&](const std::vector<Setting> &settings, const std::vector<std::size_t> &which,
                           const std::vector<unsigned int> &realisations, const std::string &stage) {
      std::vector<Setting> s = loop_settings;
      s.insert(s.end(), settings.begin(), settings.end());
      std::string                         text;
      const DirectShearScenarioParameters p = variant(model, s, text);
      std::vector<Job>                    jobs;
      for (const std::size_t t : which)
        for (const unsigned int k : realisations)
        {
          Job job;
          job.parameters                     = p;
          job.parameters.simulation.progress = false;
          job.specimen = specimen_of.at({tests[t].test->geogrid, k});
          job.test     = {tests[t].test->geogrid, tests[t].test->normal_stress};
          job.key      = text + "\nspecimen = " + job.specimen + "\ntest = " + job.test.label();
          jobs.push_back(std::move(job));
        }
      runner.run(jobs, stage);
      std::map<std::size_t, std::map<unsigned int, ShearCurve>> out;
      std::size_t n = 0;
      for (const std::size_t t : which)
        for (const unsigned int k : realisations)
          out[t][k] = jobs[n++].curve;
      return out;
    };

    std::vector<std::size_t> all(tests.size());
    std::iota(all.begin(), all.end(), 0);
    std::vector<unsigned int> seeds(R);
    std::iota(seeds.begin(), seeds.end(), 0u);
    auto baseline = run_variant({}, all, seeds, "baseline");

    // Scatter: the realisations' spread on each grid (and the data replicates', see
    // Diagnose/Replicate scatter), pooled over grid points and tests with their degrees of
    // freedom; and the data's noise (its roughness about a moving average).
    double var_ratio = 0., var_normal = 0., var_base = 0., noise_ratio = 0., noise_normal = 0., noise_base = 0.;
    double dof_ratio = 0., dof_normal = 0., dof_base = 0.;
    std::size_t n_noise = 0, n_noise_normal = 0, n_noise_base = 0;
    const auto pool = [](const std::vector<double> &v, double &sum, double &dof) {
      if (v.size() > 1)
      {
        sum += (v.size() - 1.) * stdev(v) * stdev(v);
        dof += v.size() - 1.;
      }
    };
    std::vector<GridCurve> baseline_mean(tests.size());
    std::vector<std::vector<ShearFeatures>> seed_features(tests.size());
    for (std::size_t t = 0; t < tests.size(); ++t)
    {
      const auto &g = tests[t].grid;
      std::vector<GridCurve> on(R);
      for (unsigned int k = 0; k < R; ++k)
      {
        on[k] = on_grid(baseline[t][k], g);
        seed_features[t].push_back(shear_features(baseline[t][k], g, dp.smoothing));
      }
      GridCurve &m = baseline_mean[t];
      m.ratio.assign(g.size(), 0.);
      m.normal.assign(g.size(), 0.);
      m.base.assign(g.size(), 0.);
      for (std::size_t i = 0; i < g.size(); ++i)
      {
        std::vector<double> r, n, b;
        for (unsigned int k = 0; k < R; ++k)
        {
          r.push_back(on[k].ratio[i]);
          n.push_back(on[k].normal[i]);
          b.push_back(on[k].base[i]);
        }
        m.ratio[i]  = mean(r);
        m.normal[i] = mean(n);
        m.base[i]   = mean(b);
        pool(r, var_ratio, dof_ratio);
        pool(n, var_normal, dof_normal);
        pool(b, var_base, dof_base);
        // The data's replicates: their spread includes the point noise (after interpolation at
        // most e²), a few per cent of the specimen spread here; counted, it errs on the safe side.
        const TestData &d = tests[t];
        if (dp.replicate_scatter && d.replicate_curves.size() > 1)
        {
          std::vector<double> dr, dn, db;
          for (const GridCurve &c : d.replicate_curves)
            dr.push_back(c.ratio[i]);
          pool(dr, var_ratio, dof_ratio);
          if (!d.measured.normal.empty())
          {
            for (const GridCurve &c : d.replicate_curves)
              dn.push_back(c.normal[i]);
            pool(dn, var_normal, dof_normal);
          }
          if (!d.measured.base.empty())
          {
            for (const GridCurve &c : d.replicate_curves)
              db.push_back(c.base[i]);
            pool(db, var_base, dof_base);
          }
        }
      }
      for (const MeasuredTest *replicate : tests[t].replicates)
      {
        const MeasuredTest &mt = *replicate;
        if (!mt.has_curve())
          continue;
        auto roughness = [&](const std::vector<double> &y, double &sum, std::size_t &count) {
          for (std::size_t i = 1; i + 1 < y.size(); ++i)
          {
            // Second difference of irregular points: y_i minus the chord of its neighbours.
            const double x0 = mt.curve.strain[i - 1], x1 = mt.curve.strain[i], x2 = mt.curve.strain[i + 1];
            const double w  = (x1 - x0) / (x2 - x0);
            const double d  = y[i] - ((1. - w) * y[i - 1] + w * y[i + 1]);
            sum += d * d / (1. + w * w + (1. - w) * (1. - w)); // the chord's own noise too
            ++count;
          }
        };
        roughness(mt.curve.ratio, noise_ratio, n_noise);
        if (mt.curve.has_normal_strain())
          roughness(mt.curve.normal_strain, noise_normal, n_noise_normal);
        if (mt.curve.has_base_ratio())
          roughness(mt.curve.base_ratio, noise_base, n_noise_base);
      }
    }
    const double s_ratio  = dof_ratio > 0. ? std::sqrt(var_ratio / dof_ratio) : 0.;
    const double s_normal = dof_normal > 0. ? std::sqrt(var_normal / dof_normal) : 0.;
    const double e_ratio  = n_noise ? std::sqrt(noise_ratio / n_noise) : 0.;
    const double e_normal = n_noise_normal ? std::sqrt(noise_normal / n_noise_normal) : 0.;
    const double s_base   = dof_base > 0. ? std::sqrt(var_base / dof_base) : 0.;
    const double e_base   = n_noise_base ? std::sqrt(noise_base / n_noise_base) : 0.;
    // The mean of a condition's n data curves against the mean of R realisations: specimen
    // spread s^2 (1/n + 1/R), plus the data's noise e^2 / n (after interpolation at most as
    // large as at the points).
    std::vector<double> scale_ratio(tests.size()), scale_normal(tests.size()), scale_base(tests.size());
    const auto scatter_of = [&](const std::size_t t, const double s, const double e, const double floor) {
      const double n = static_cast<double>(tests[t].replicates.size());
      return std::max(floor, std::sqrt(s * s * (1. / n + 1. / R) + e * e / n));
    };
    for (std::size_t t = 0; t < tests.size(); ++t)
    {
      scale_ratio[t]  = scatter_of(t, s_ratio, e_ratio, 1e-3);
      scale_normal[t] = scatter_of(t, s_normal, e_normal, 1e-5);
      scale_base[t]   = scatter_of(t, s_base, e_base, 1e-3);
    }
    const bool pooled_replicates =
      dp.replicate_scatter &&
      std::any_of(tests.begin(), tests.end(), [](const TestData &d) { return d.replicate_curves.size() > 1; });
    const std::string between = pooled_replicates ? "between realisations and replicates" : "between realisations";
    log << "diagnose: scatter of tau/sigma_n " << fmt(s_ratio) << " " << between << ", noise " << fmt(e_ratio)
        << " in the data; normal strain " << fmt(s_normal) << " and " << fmt(e_normal) << "; base stress ratio "
        << fmt(s_base) << " and " << fmt(e_base) << '\n';

    // Feature scatter: the realisations' spread (and the replicates', as above) pooled over
    // tests, with a floor for the data's noise.
    const std::size_t   n_feat = ShearFeatures::names().size();
    std::vector<std::vector<double>> feature_scale(tests.size(), std::vector<double>(n_feat, 0.)); // [test][feature]
    {
      std::vector<double> pooled(n_feat, 0.);
      for (std::size_t f = 0; f < n_feat; ++f)
      {
        double sum = 0., dof = 0.;
        for (std::size_t t = 0; t < tests.size(); ++t)
        {
          std::vector<double> v, w;
          for (const ShearFeatures &sf : seed_features[t])
            v.push_back(sf.values()[f]);
          pool(v, sum, dof);
          if (dp.replicate_scatter)
            for (const ShearFeatures &rf : tests[t].replicate_features)
              if (std::isfinite(rf.values()[f]))
                w.push_back(rf.values()[f]);
          pool(w, sum, dof);
        }
        pooled[f] = dof > 0. ? sum / dof : 0.;
      }
      const double window = std::max(1., dp.smoothing / dp.strain_step);
      const std::vector<double> noise = {e_ratio * std::sqrt(12. / std::max(3., 0.01 / dp.strain_step)) / 0.01,
                                         e_ratio / std::sqrt(window), dp.smoothing / 2., e_ratio / std::sqrt(window),
                                         e_normal / std::sqrt(window),
                                         e_normal * std::sqrt(12. / std::max(3., 0.01 / dp.strain_step)) / 0.01};
      for (std::size_t t = 0; t < tests.size(); ++t)
        for (std::size_t f = 0; f < n_feat; ++f)
          feature_scale[t][f] = scatter_of(t, std::sqrt(pooled[f]), noise[f], 1e-6);
    }

    // The error of simulated curves against a test, in scatters.
    auto curve_error = [&](const std::size_t t, const GridCurve &sim, const ShearFeatures &sim_features) {
      const TestData &d = tests[t];
      if (d.test->has_curve())
      {
        double sr = 0., sn = 0., sb = 0.;
        for (std::size_t i = 0; i < d.grid.size(); ++i)
        {
          sr += std::pow((sim.ratio[i] - d.measured.ratio[i]) / scale_ratio[t], 2);
          if (!d.measured.normal.empty())
            sn += std::pow((sim.normal[i] - d.measured.normal[i]) / scale_normal[t], 2);
          if (!d.measured.base.empty())
            sb += std::pow((sim.base[i] - d.measured.base[i]) / scale_base[t], 2);
        }
        const double parts = 1. + !d.measured.normal.empty() + !d.measured.base.empty();
        return std::sqrt((sr + sn + sb) / (parts * d.grid.size()));
      }
      double s = 0.;
      for (const std::string &n : d.features)
      {
        const std::size_t f = std::find(ShearFeatures::names().begin(), ShearFeatures::names().end(), n) -
                              ShearFeatures::names().begin();
        s += std::pow((sim_features.values()[f] - d.measured_features.values()[f]) / feature_scale[t][f], 2);
      }
      return std::sqrt(s / d.features.size());
    };
    using Runs = std::map<std::size_t, std::map<unsigned int, ShearCurve>>; // [test][realisation]
    // The error of the mean of a variant's realisations (all, or all but @p skip: the jackknife).
    auto error_of = [&](const std::size_t t, const std::map<unsigned int, ShearCurve> &by_seed, const int skip = -1) {
      const auto &g = tests[t].grid;
      GridCurve   m;
      m.ratio.assign(g.size(), 0.);
      m.normal.assign(g.size(), 0.);
      m.base.assign(g.size(), 0.);
      std::vector<double> f(n_feat, 0.);
      int n = 0;
      for (const auto &[k, c] : by_seed)
        if (static_cast<int>(k) != skip)
        {
          const GridCurve one = on_grid(c, g);
          for (std::size_t i = 0; i < g.size(); ++i)
          {
            m.ratio[i] += one.ratio[i];
            m.normal[i] += one.normal[i];
            m.base[i] += one.base[i];
          }
          const std::vector<double> v = shear_features(c, g, dp.smoothing).values();
          for (std::size_t j = 0; j < n_feat; ++j)
            f[j] += v[j];
          ++n;
        }
      for (std::size_t i = 0; i < g.size(); ++i)
      {
        m.ratio[i] /= n;
        m.normal[i] /= n;
        m.base[i] /= n;
      }
      ShearFeatures mf;
      for (std::size_t j = 0; j < n_feat; ++j)
        mf.set(ShearFeatures::names()[j], f[j] / n);
      return curve_error(t, m, mf);
    };
    // RMS over @p which of error_of(); its jackknife standard deviation over the realisations.
    auto rms_error = [&](const std::vector<std::size_t> &which, const Runs &runs, const int skip = -1) {
      std::vector<double> e;
      for (const std::size_t t : which)
        e.push_back(error_of(t, runs.at(t), skip));
      return rms(e);
    };
    auto jackknife = [&](const std::vector<std::size_t> &which, const Runs &runs) {
      if (R < 2)
        return 0.;
      std::vector<double> v;
      for (unsigned int k = 0; k < R; ++k)
        v.push_back(rms_error(which, runs, static_cast<int>(k)));
      const double m = mean(v);
      double       s = 0.;
      for (const double x : v)
        s += (x - m) * (x - m);
      return std::sqrt((R - 1.) / R * s);
    };

    // Compare: per test, overall, and the trend of the peak with sigma_n.
    std::vector<double> errors;
    for (std::size_t t = 0; t < tests.size(); ++t)
    {
      TestComparison c;
      c.test_id       = tests[t].id;
      c.replicates    = static_cast<unsigned int>(tests[t].replicates.size());
      c.geogrid       = tests[t].test->geogrid;
      c.normal_stress = tests[t].test->normal_stress;
      c.measured      = tests[t].measured_features;
      std::vector<double> mean_values(n_feat, 0.);
      for (const ShearFeatures &sf : seed_features[t])
        for (std::size_t f = 0; f < n_feat; ++f)
          mean_values[f] += sf.values()[f] / R;
      for (std::size_t f = 0; f < n_feat; ++f)
      {
        c.simulated.set(ShearFeatures::names()[f], mean_values[f]);
        c.scatter.set(ShearFeatures::names()[f], feature_scale[t][f]);
      }
      c.error_before = curve_error(t, baseline_mean[t], c.simulated);
      errors.push_back(c.error_before);
      report.tests.push_back(c);
    }
    report.overall_error = rms(errors);
    report.error_scatter = jackknife(all, baseline);
    {
      std::vector<double> ls, pm, n_rep, peak_scale;
      std::vector<std::vector<double>> ps(R);
      for (std::size_t t = 0; t < tests.size(); ++t)
        if (tests[t].test->geogrid == tests.front().test->geogrid)
        {
          ls.push_back(std::log(tests[t].test->normal_stress));
          pm.push_back(tests[t].measured_features.peak_ratio);
          n_rep.push_back(static_cast<double>(tests[t].replicates.size()));
          peak_scale.push_back(feature_scale[t][1] * feature_scale[t][1]);
          for (unsigned int k = 0; k < R; ++k)
            ps[k].push_back(seed_features[t][k].peak_ratio);
        }
      std::vector<double> st;
      for (unsigned int k = 0; k < R; ++k)
        st.push_back(trend(ls, ps[k]));
      report.peak_trend_measured  = trend(ls, pm);
      report.peak_trend_simulated = mean(st);
      double sxx = 0.;
      for (const double x : ls)
        sxx += (x - mean(ls)) * (x - mean(ls));
      report.peak_trend_scatter = std::sqrt(stdev(st) * stdev(st) * (1. / mean(n_rep) + 1. / R) +
                                            (sxx > 0. ? mean(peak_scale) / sxx : 0.));
    }
    report.significant = report.overall_error > dp.significance;
    log << "diagnose: RMS error of the baseline " << fmt(report.overall_error) << " scatters ("
        << (report.significant ? "a real discrepancy" : "within the scatter") << ", threshold " << fmt(dp.significance)
        << ")\n";

    // Held-out tests.
    std::vector<std::size_t> calibration, held_out;
    {
      std::set<double> chosen(dp.held_out_stresses.begin(), dp.held_out_stresses.end());
      if (chosen.empty())
        for (const std::string &config : configurations)
        {
          std::set<double> sigmas;
          for (const TestData &d : tests)
            if (d.test->geogrid == config)
              sigmas.insert(d.test->normal_stress);
          if (sigmas.size() >= 2)
          {
            std::vector<double> v(sigmas.begin(), sigmas.end());
            chosen.insert(v.size() == 2 ? v.back() : v[v.size() / 2]);
          }
        }
      for (std::size_t t = 0; t < tests.size(); ++t)
      {
        const bool out = std::any_of(chosen.begin(), chosen.end(), [&](const double s) {
          return std::abs(s - tests[t].test->normal_stress) < 1e-6 * s;
        });
        (out ? held_out : calibration).push_back(t);
        report.tests[t].held_out = out;
      }
      if (calibration.empty())
      {
        report.warnings.push_back("every test is held out: the fit uses them all, and the gain is not held-out");
        calibration = all;
        held_out.clear();
      }
      if (held_out.empty())
        report.warnings.push_back("no test is held out (one normal stress per configuration): the gain reported "
                                  "is the calibration gain, not a held-out one");
    }

    // Candidates: applicability and signature from one probe run each on the first specimen.
    const bool reinforced = std::any_of(tests.begin(), tests.end(), [](const TestData &d) { return d.test->geogrid != "none"; });
    std::vector<double> discrepancy; // (data − baseline mean) / scatter, every test's grid and features
    auto signature_vector = [&](const std::size_t t, const GridCurve &g, const ShearFeatures &f) {
      std::vector<double> v;
      if (tests[t].test->has_curve())
      {
        for (std::size_t i = 0; i < tests[t].grid.size(); ++i)
          v.push_back(g.ratio[i] / scale_ratio[t]);
        if (!tests[t].measured.normal.empty())
          for (std::size_t i = 0; i < tests[t].grid.size(); ++i)
            v.push_back(g.normal[i] / scale_normal[t]);
        if (!tests[t].measured.base.empty())
          for (std::size_t i = 0; i < tests[t].grid.size(); ++i)
            v.push_back(g.base[i] / scale_base[t]);
      }
      else
        for (const std::string &n : tests[t].features)
        {
          const std::size_t k = std::find(ShearFeatures::names().begin(), ShearFeatures::names().end(), n) -
                                ShearFeatures::names().begin();
          v.push_back(f.values()[k] / feature_scale[t][k]);
        }
      return v;
    };
    auto difference = [](const GridCurve &a, const GridCurve &b) {
      GridCurve d;
      for (std::size_t i = 0; i < a.ratio.size(); ++i)
        d.ratio.push_back(a.ratio[i] - b.ratio[i]);
      for (std::size_t i = 0; i < a.normal.size() && i < b.normal.size(); ++i)
        d.normal.push_back(a.normal[i] - b.normal[i]);
      for (std::size_t i = 0; i < a.base.size() && i < b.base.size(); ++i)
        d.base.push_back(a.base[i] - b.base[i]);
      return d;
    };
    auto feature_difference = [&](const ShearFeatures &a, const ShearFeatures &b) {
      ShearFeatures d;
      for (std::size_t f = 0; f < n_feat; ++f)
        d.set(ShearFeatures::names()[f], a.values()[f] - b.values()[f]);
      return d;
    };
    for (std::size_t t = 0; t < tests.size(); ++t)
    {
      const auto v = signature_vector(t, difference(tests[t].measured, baseline_mean[t]),
                                      feature_difference(tests[t].measured_features, report.tests[t].simulated));
      discrepancy.insert(discrepancy.end(), v.begin(), v.end());
    }
    double dd = 0.;
    for (const double x : discrepancy)
      dd += x * x;

    for (const CandidateMechanism &m : candidate_catalogue())
    {
      if (!dp.candidates.empty() && std::find(dp.candidates.begin(), dp.candidates.end(), m.name) == dp.candidates.end())
        continue;
      CandidateResult c;
      c.mechanism       = m;
      c.neutral         = std::stod(get_entry(model, m.subsection, m.entry));
      c.linear_estimate = c.neutral;
      if (m.geogrid_only && !reinforced)
      {
        c.applicable = false;
        c.note       = "acts on reinforced tests only; the data set has none";
        report.candidates.push_back(c);
        continue;
      }
      if (!m.switches.empty() && std::any_of(tests.begin(), tests.end(), [](const TestData &d) { return d.test->geogrid != "none"; }))
      {
        c.applicable = false;
        c.note       = "the direct shear scenario supports it for unreinforced tests only";
        report.candidates.push_back(c);
        continue;
      }
      c.lower      = m.relative ? m.lower * c.neutral : m.lower;
      c.upper      = m.relative ? m.upper * c.neutral : m.upper;
      double probe = m.relative ? m.probe_step * c.neutral : c.neutral + m.probe_step;
      if (!m.relative && (probe > c.upper || probe < c.lower))
        probe = c.neutral - m.probe_step;
      probe = std::clamp(probe, c.lower, c.upper);
      Runs runs;
      try
      {
        runs = run_variant(settings_of(m, probe), all, seeds, "signature of " + m.name);
      }
      catch (const std::exception &e)
      {
        // A candidate the model cannot run is rejected, not fatal: the others still count.
        c.applicable = false;
        c.note       = "its probe runs failed: " + user_message(e);
        report.warnings.push_back(m.name + ": " + c.note);
        report.candidates.push_back(c);
        continue;
      }
      std::vector<double> sensitivity; // mean of the probe's realisations less the baseline's
      for (std::size_t t = 0; t < tests.size(); ++t)
      {
        const auto &g = tests[t].grid;
        GridCurve   d;
        d.ratio.assign(g.size(), 0.);
        d.normal.assign(g.size(), 0.);
        d.base.assign(g.size(), 0.);
        ShearFeatures fd;
        std::vector<double> fsum(n_feat, 0.);
        for (unsigned int k = 0; k < R; ++k)
        {
          const GridCurve dk = difference(on_grid(runs.at(t).at(k), g), on_grid(baseline[t][k], g));
          for (std::size_t i = 0; i < g.size(); ++i)
          {
            d.ratio[i] += dk.ratio[i] / R;
            d.normal[i] += dk.normal[i] / R;
            d.base[i] += dk.base[i] / R;
          }
          const std::vector<double> v = feature_difference(shear_features(runs.at(t).at(k), g, dp.smoothing),
                                                           seed_features[t][k]).values();
          for (std::size_t j = 0; j < n_feat; ++j)
            fsum[j] += v[j] / R;
        }
        for (std::size_t j = 0; j < n_feat; ++j)
          fd.set(ShearFeatures::names()[j], fsum[j]);
        const auto v = signature_vector(t, d, fd);
        sensitivity.insert(sensitivity.end(), v.begin(), v.end());
      }
      double ds = 0., ss = 0.;
      for (std::size_t i = 0; i < sensitivity.size(); ++i)
      {
        ds += discrepancy[i] * sensitivity[i];
        ss += sensitivity[i] * sensitivity[i];
      }
      if (ss == 0.)
      {
        c.applicable = false;
        c.note       = "its parameter does not change these tests";
        report.candidates.push_back(c);
        continue;
      }
      // Amplitude along the signature, within the admissible range. A law switch is either on
      // or off: its amplitude stays in [0, 1] and the search starts at the probe.
      const double step = probe - c.neutral;
      const double a_1  = m.switches.empty() ? (c.lower - c.neutral) / step : 0.;
      const double a_2  = m.switches.empty() ? (c.upper - c.neutral) / step : 1.;
      const double a    = std::clamp(ds / ss, std::min(a_1, a_2), std::max(a_1, a_2));
      double residual = 0.;
      for (std::size_t i = 0; i < sensitivity.size(); ++i)
        residual += std::pow(discrepancy[i] - a * sensitivity[i], 2);
      c.explained       = dd > 0. ? std::max(0., 1. - residual / dd) : 0.;
      c.linear_estimate = m.switches.empty() ? c.neutral + a * step : probe;
      report.candidates.push_back(c);
    }
    std::stable_sort(report.candidates.begin(), report.candidates.end(),
                     [](const CandidateResult &a, const CandidateResult &b) { return a.explained > b.explained; });

    // How much the held-out error would change with other realisations (jackknife).
    const double gain_scatter = jackknife(held_out.empty() ? calibration : held_out, baseline);
    // A fit's uncertainty: the jackknife counts the model's R specimens; the data's own n (the
    // calibration conditions' mean number of replicates) move the fit as much per specimen,
    // R/n times the variance (the same specimen population).
    double n_data = 0.;
    for (const std::size_t t : calibration)
      n_data += static_cast<double>(tests[t].replicates.size()) / calibration.size();
    const double data_specimens_factor = std::sqrt(1. + R / n_data);

    // Fit the leading candidates: a 1-D search (parabolic steps from the signature's estimate).
    unsigned int n_fitted = 0;
    for (CandidateResult &c : report.candidates)
    {
      if (!report.significant)
      {
        if (c.note.empty())
          c.note = "not fitted: no significant discrepancy";
        continue;
      }
      if (!c.applicable || c.explained <= 0. || n_fitted >= dp.fit_candidates)
      {
        if (c.note.empty())
          c.note = c.explained <= 0. ? "its signature does not match the discrepancy" : "ranked below the fitted ones";
        continue;
      }
      ++n_fitted;
      try
      {
      const CandidateMechanism &m = c.mechanism;
      std::map<double, double>  J; // value -> mean squared calibration error
      std::map<double, Runs>    fit_runs;
      auto evaluate = [&](std::vector<double> values) {
        std::vector<double> pending;
        for (double v : values)
        {
          v = std::clamp(v, c.lower, c.upper);
          if (!J.count(v) && std::find(pending.begin(), pending.end(), v) == pending.end())
            pending.push_back(v);
        }
        for (const double v : pending)
        {
          const auto runs = run_variant(settings_of(m, v), calibration, seeds,
                                        "fitting " + m.name + " (" + m.symbol + " = " + fmt(v) + ")");
          J[v] = std::pow(rms_error(calibration, runs), 2);
          fit_runs[v] = runs;
          ++c.evaluations;
        }
      };
      const double range = c.upper - c.lower;
      // A value already tried within 2e-3 of the range of @p x (the search does not repeat it).
      const auto tried_near = [&](const double x) -> std::optional<double> {
        for (const auto &[v, j] : J)
          if (std::abs(v - x) < 2e-3 * range)
            return v;
        return std::nullopt;
      };
      // The least-squares parabola through every value tried (centred on @p x0): its
      // coefficients (J, slope, curvature). In a noisy, flat objective its vertex estimates
      // the minimum better than the best single value (whose J may win by noise alone).
      const auto parabola = [&](const double x0) {
        Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
        Eigen::Vector3d b = Eigen::Vector3d::Zero();
        for (const auto &[x, y] : J)
        {
          const Eigen::Vector3d phi(1., x - x0, (x - x0) * (x - x0));
          A += phi * phi.transpose();
          b += y * phi;
        }
        return Eigen::Vector3d(A.ldlt().solve(b));
      };
      const auto by_objective = [](const auto &a, const auto &b) { return a.second < b.second; };
      const double p0 = std::clamp(c.linear_estimate, c.lower, c.upper);
      const double h  = std::max(0.3 * std::abs(p0 - c.neutral), 0.08 * range);
      evaluate({p0, p0 - h, p0 + h});
      // Further values lie on a lattice of spacing h/2 through p0: each value is a chaotic
      // simulation, and values closer than that differ more by that noise than by the
      // parameter (two such runs would spend an evaluation on noise).
      const double step      = 0.5 * h;
      const auto   on_lattice = [&](const double x) {
        return std::clamp(p0 + step * std::round((x - p0) / step), c.lower, c.upper);
      };
      const auto   untried    = [&](const double x) {
        return std::none_of(J.begin(), J.end(), [&](const auto &vj) { return std::abs(vj.first - x) < 0.25 * step; });
      };
      while (c.evaluations < dp.max_evaluations)
      {
        const double lo = J.begin()->first, hi = J.rbegin()->first;
        const double x_best = std::min_element(J.begin(), J.end(), by_objective)->first;
        double       next   = nan;
        if (x_best == lo && lo > c.lower)
          next = on_lattice(lo - h); // the minimum is not bracketed: walk downhill
        else if (x_best == hi && hi < c.upper)
          next = on_lattice(hi + h);
        else
        {
          const Eigen::Vector3d q = parabola(x_best);
          const double vertex = q(2) > 0. ? std::clamp(x_best - q(1) / (2. * q(2)), lo, hi) : x_best;
          const double at     = on_lattice(vertex);
          const double other  = on_lattice(vertex < at ? at - step : at + step);
          for (const double x : {at, other, on_lattice(2. * at - other)})
            if (untried(x))
            {
              next = x;
              break;
            }
        }
        if (!std::isfinite(next) || !untried(next))
          break; // converged to the lattice's resolution, or at the range's end
        evaluate({next});
      }
      c.value = std::min_element(J.begin(), J.end(), by_objective)->first;
      if (J.size() >= 4)
      {
        const Eigen::Vector3d q = parabola(c.value);
        if (q(2) > 0.)
        {
          const double vertex = c.value - q(1) / (2. * q(2));
          // Only inside the values tried: outside, the parabola extrapolates.
          if (vertex > J.begin()->first && vertex < J.rbegin()->first)
          {
            if (const auto known = tried_near(vertex))
              c.value = *known;
            else
            {
              evaluate({vertex});
              c.value = vertex;
            }
          }
        }
      }
      c.fitted = true;
      for (const auto &[v, j] : J)
        c.tried.emplace_back(v, std::sqrt(j));
      {
        // The parameter change that raises the objective by its own realisation scatter
        // (jackknife of the calibration error at the fitted value, as J = E²: σ_J = 2 E σ_E).
        const double j_fit   = J.at(c.value);
        const double sigma_j = std::max(2. * std::sqrt(j_fit) * jackknife(calibration, fit_runs[c.value]), 1e-3 * j_fit);
        // The curvature: of the least-squares parabola through every value tried (the three
        // best alone can be nearly collinear in a noisy objective).
        const double curvature = parabola(c.value)(2);
        c.uncertainty = curvature > 0. ? std::sqrt(sigma_j / curvature) * data_specimens_factor : nan;
      }
      c.calibration_before = rms_error(calibration, baseline);
      c.calibration_after  = std::sqrt(J.at(c.value));
      if (!held_out.empty())
      {
        const auto runs   = run_variant(settings_of(m, c.value), held_out, seeds,
                                        "held-out tests of " + m.name);
        c.held_out_before = rms_error(held_out, baseline);
        c.held_out_after  = rms_error(held_out, runs);
      }
      else
      {
        c.held_out_before = c.calibration_before;
        c.held_out_after  = c.calibration_after;
      }
      c.gain = c.held_out_before - c.held_out_after;
      log << "diagnose: " << m.name << ": " << m.symbol << " = " << fmt(c.value) << " +- " << fmt(c.uncertainty)
          << " (" << c.evaluations << " values), error on held-out tests " << fmt(c.held_out_before) << " -> "
          << fmt(c.held_out_after) << " scatters\n";
      }
      catch (const std::exception &e)
      {
        c.fitted = false;
        c.note   = "its fit failed: " + user_message(e);
        report.warnings.push_back(c.mechanism.name + ": " + c.note);
      }
    }

    // Name the cause: the best held-out gain above the realisations' scatter of that error.
    const double gain_threshold = std::max(gain_scatter, 0.05 * report.overall_error);
    for (std::size_t k = 0; k < report.candidates.size(); ++k)
    {
      CandidateResult &c = report.candidates[k];
      if (!c.fitted)
        continue;
      if (c.gain > gain_threshold && (report.named < 0 || c.gain > report.candidates[report.named].gain))
        report.named = static_cast<int>(k);
    }
    for (CandidateResult &c : report.candidates)
      if (c.fitted && &c != (report.named >= 0 ? &report.candidates[report.named] : nullptr))
        c.note = c.gain > gain_threshold ? "a smaller held-out gain than the named cause" :
                                           "held-out gain " + fmt(c.gain) + " not above the scatter " + fmt(gain_threshold);
    if (report.named >= 0)
    {
      CandidateResult &c = report.candidates[report.named];
      c.note = "named: held-out error " + fmt(c.held_out_before) + " -> " + fmt(c.held_out_after) + " scatters, gain " +
               fmt(c.gain) + " > " + fmt(gain_threshold);
    }

    // Extended runs for the report's curves and per-test errors.
    Runs extended;
    if (report.named >= 0)
    {
      const CandidateResult &c = report.candidates[report.named];
      const std::vector<Setting> settings = settings_of(c.mechanism, c.value);
      extended = run_variant(settings, all, seeds, "the extended model");
      for (std::size_t t = 0; t < tests.size(); ++t)
        report.tests[t].error_after = error_of(t, extended.at(t));
      // The extended model: the model as given, the mechanism's entries set.
      std::vector<Setting> undo;
      for (const Setting &s : settings)
        undo.push_back({s.subsection, s.entry, access(model, s, true)});
      report.extended_model_file = (fs::path(output_directory) / "extended_model.prm").string();
      std::ofstream prm_out(report.extended_model_file);
      prm_out << "# Interlock diagnose: the model with " << c.mechanism.name << " (" << c.mechanism.subsection << "/"
              << c.mechanism.entry << " = " << fmt(c.value, "%.6g") << " +- " << fmt(c.uncertainty) << ")\n";
      model.print_parameters(prm_out, static_cast<dealii::ParameterHandler::OutputStyle>(dealii::ParameterHandler::PRM |
                                                                                         dealii::ParameterHandler::Short));
      for (auto it = undo.rbegin(); it != undo.rend(); ++it)
        access(model, *it, true);
    }
    report.simulations = runner.simulations();

    // Files: curves, comparison, candidates, then the report (last).
    {
      std::ofstream out(fs::path(output_directory) / "curves.csv");
      out << "test,kind,shear_strain,stress_ratio,normal_strain,base_stress_ratio\n";
      for (std::size_t t = 0; t < tests.size(); ++t)
      {
        const std::string &id = tests[t].id;
        for (std::size_t r = 0; r < tests[t].replicates.size(); ++r)
        {
          const MeasuredTest &mt   = *tests[t].replicates[r];
          const std::string   kind = r == 0 ? "measured" : "measured_" + std::to_string(r + 1);
          for (std::size_t i = 0; i < mt.curve.strain.size(); ++i)
            out << '"' << id << "\"," << kind << ',' << mt.curve.strain[i] << ',' << mt.curve.ratio[i] << ','
                << (mt.curve.has_normal_strain() ? mt.curve.normal_strain[i] : nan) << ','
                << (mt.curve.has_base_ratio() ? mt.curve.base_ratio[i] : nan) << '\n';
        }
        auto write = [&](const std::string &kind, const ShearCurve &c) {
          for (std::size_t i = 0; i < c.strain.size(); ++i)
            out << '"' << id << "\"," << kind << ',' << c.strain[i] << ',' << c.ratio[i] << ',' << c.normal_strain[i]
                << ',' << c.base_ratio[i] << '\n';
        };
        for (unsigned int k = 0; k < R; ++k)
          write("baseline_" + std::to_string(k + 1), baseline[t][k]);
        if (report.named >= 0)
          for (unsigned int k = 0; k < R; ++k)
            write("extended_" + std::to_string(k + 1), extended.at(t).at(k));
      }
    }
    {
      std::ofstream out(fs::path(output_directory) / "comparison.csv");
      out << "test,replicates,geogrid,sigma_n_kPa,held_out,feature,measured,simulated,scatter,z\n";
      for (const TestComparison &c : report.tests)
        for (std::size_t f = 0; f < n_feat; ++f)
        {
          const double m = c.measured.values()[f], s = c.simulated.values()[f], sc = c.scatter.values()[f];
          out << '"' << c.test_id << "\"," << c.replicates << ',' << c.geogrid << ',' << 1e-3 * c.normal_stress << ','
              << c.held_out << ',' << ShearFeatures::names()[f] << ',' << m << ',' << s << ',' << sc << ','
              << (m - s) / sc << '\n';
        }
    }
    {
      std::ofstream out(fs::path(output_directory) / "candidates.csv");
      out << "rank,candidate,entry,neutral,applicable,explained,linear_estimate,fitted,value,uncertainty,"
             "calibration_before,calibration_after,held_out_before,held_out_after,gain,evaluations,named\n";
      for (std::size_t k = 0; k < report.candidates.size(); ++k)
      {
        const CandidateResult &c = report.candidates[k];
        out << k + 1 << ',' << c.mechanism.name << ",\"" << c.mechanism.subsection << '/' << c.mechanism.entry << "\","
            << c.neutral << ',' << c.applicable << ',' << c.explained << ',' << c.linear_estimate << ',' << c.fitted << ','
            << c.value << ',' << c.uncertainty << ',' << c.calibration_before << ',' << c.calibration_after << ','
            << c.held_out_before << ',' << c.held_out_after << ',' << c.gain << ',' << c.evaluations << ','
            << (static_cast<int>(k) == report.named) << '\n';
      }
    }

    // The report.
    std::ostringstream md;
    md << "# Interlock diagnose: " << data.name << "\n\n";
    md << "Data set `" << data.directory << "`: " << data.tests.size() << " test(s) in " << tests.size()
       << " condition(s) (replicate curves of one geogrid and σn are compared as their mean). Model: the direct "
       << "shear scenario of the given .prm, each condition run on " << R << " specimen realisation(s) (seeds " << seed0 << "–"
       << seed0 + R - 1 << "); " << report.simulations << " simulations run by this call.\n\n";
    md << "## Verdict\n\n";
    if (!report.significant)
      md << "**No significant discrepancy.** The baseline's RMS curve error is " << fmt(report.overall_error)
         << " scatters, below the threshold " << fmt(dp.significance) << " (Diagnose/Significance). No cause is named "
         << "and no extension is proposed.\n\n";
    else if (report.named < 0)
      md << "**A real discrepancy** (RMS error " << fmt(report.overall_error) << " scatters > " << fmt(dp.significance)
         << "), but no candidate of the catalogue improves the held-out tests by more than the scatter ("
         << fmt(gain_threshold) << "): the cause is not among the candidates, or the data cannot tell them apart.\n\n";
    else
    {
      const CandidateResult &c = report.candidates[report.named];
      md << "**A real discrepancy** (RMS error " << fmt(report.overall_error) << " scatters > " << fmt(dp.significance)
         << "). **Named cause: " << c.mechanism.name << "**, " << c.mechanism.symbol << " = " << fmt(c.value, "%.4g")
         << " ± " << fmt(c.uncertainty, "%.2g") << " (`" << c.mechanism.subsection << "/" << c.mechanism.entry
         << "`; neutral " << fmt(c.neutral) << "). Held-out error " << fmt(c.held_out_before) << " → "
         << fmt(c.held_out_after) << " scatters (gain " << fmt(c.gain) << ", threshold " << fmt(gain_threshold)
         << "). The extended model: `extended_model.prm`.\n\n";
    }
    if (!report.warnings.empty())
    {
      md << "Warnings:\n\n";
      for (const std::string &w : report.warnings)
        md << "- " << w << "\n";
      md << '\n';
    }
    md << "## What the simulation gets wrong\n\n";
    md << "Scatter: τ/σn " << fmt(s_ratio) << " " << between << " and " << fmt(e_ratio)
       << " noise in the data; normal strain " << fmt(s_normal) << " and " << fmt(e_normal)
       << ". Errors are RMS curve differences over each condition's common strain range, the mean of its n "
          "replicate curves against the mean of the realisations, in units of their scatter s²(1/n + 1/R) + "
          "noise²/n (features only: RMS of the feature z-scores); about 1 means agreement.\n\n";
    md << "| test | σn (kPa) | held out | error before | error after | peak τ/σn meas. | sim. | residual meas. | sim. | "
          "max ε_n meas. | sim. | stiffness meas. | sim. |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const TestComparison &c : report.tests)
      md << "| " << c.test_id << " | " << fmt(1e-3 * c.normal_stress) << " | " << (c.held_out ? "yes" : "") << " | "
         << fmt(c.error_before) << " | " << (report.named >= 0 ? fmt(c.error_after) : "–") << " | "
         << fmt(c.measured.peak_ratio) << " | " << fmt(c.simulated.peak_ratio) << " | " << fmt(c.measured.residual_ratio)
         << " | " << fmt(c.simulated.residual_ratio) << " | " << fmt(100. * c.measured.max_normal_strain) << " % | "
         << fmt(100. * c.simulated.max_normal_strain) << " % | " << fmt(c.measured.initial_stiffness) << " | "
         << fmt(c.simulated.initial_stiffness) << " |\n";
    md << "\nTrend of the peak τ/σn with ln σn: measured " << fmt(report.peak_trend_measured) << ", simulated "
       << fmt(report.peak_trend_simulated) << " ± " << fmt(report.peak_trend_scatter)
       << ". Every feature with its z-score: `comparison.csv`.\n\n";
    md << "## Candidates\n\n";
    md << "Ranked by the share of the discrepancy their signature (one probe run each) explains. Fitted on the "
          "calibration tests, scored on the held-out ones.\n\n";
    md << "| rank | candidate | entry | neutral | signature explains | estimate | fitted | held-out before → after | gain | verdict |\n"
          "|---|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < report.candidates.size(); ++k)
    {
      const CandidateResult &c = report.candidates[k];
      md << "| " << k + 1 << " | " << c.mechanism.name << " | `" << c.mechanism.subsection << "/" << c.mechanism.entry
         << "` | " << fmt(c.neutral) << " | " << (c.applicable ? fmt(100. * c.explained, "%.0f") + " %" : "–") << " | "
         << (c.applicable ? fmt(c.linear_estimate) : "–") << " | "
         << (c.fitted ? fmt(c.value, "%.4g") + " ± " + fmt(c.uncertainty, "%.2g") : "–") << " | "
         << (c.fitted ? fmt(c.held_out_before) + " → " + fmt(c.held_out_after) : "–") << " | "
         << (c.fitted ? fmt(c.gain) : "–") << " | " << c.note << " |\n";
    }
    md << "\nThe fits, each value tried with its RMS calibration error (scatters):\n\n";
    for (const CandidateResult &c : report.candidates)
      if (c.fitted)
      {
        md << "- " << c.mechanism.name << ":";
        for (const auto &[v, e] : c.tried)
          md << " " << c.mechanism.symbol << " = " << fmt(v, "%.4g") << ": " << fmt(e, "%.3f") << ";";
        md << "\n";
      }
    md << "\nExpected signatures (../shared/reference/literature.md):\n\n";
    for (const CandidateResult &c : report.candidates)
      md << "- **" << c.mechanism.name << "** (" << c.mechanism.symbol << "): " << c.mechanism.signature << "\n";
    md << "\n## Plots\n\n`/usr/bin/python3 examples/diagnose/plot_diagnose.py " << output_directory
       << "` writes `overlay.png` (measured against baseline and extended curves) and `candidates.png`.\n\n"
       << "![overlay](overlay.png)\n\n![candidates](candidates.png)\n";
    report.report_file = (fs::path(output_directory) / "report.md").string();
    std::ofstream(report.report_file) << md.str();
    log << "diagnose: written to " << output_directory << " (report.md, comparison.csv, candidates.csv, curves.csv"
        << (report.named >= 0 ? ", extended_model.prm" : "") << ")\n";
    return report;
  }
  } // namespace

  MeasuredDataSet write_synthetic_data_set(dealii::ParameterHandler &model, const SyntheticDataParameters &sp,
                                           const std::string &input_directory, const std::string &directory,
                                           std::ostream &log)
  {
    fs::create_directories(directory);
    DiagnoseParameters dp;
    dp.parse(model);
    Runner                              runner(dp.parallel_runs, input_directory, log);
    std::string                         variant_text;
    const DirectShearScenarioParameters p = variant(model, sp.hidden, variant_text);
    std::string                         hidden;
    for (const ModelSetting &h : sp.hidden)
      hidden += (hidden.empty() ? "" : "; ") + h.subsection + "/" + h.entry + " = " + h.value;

    // The specimens (prepared with the model as given), one per replicate: kept in the specimen
    // directory when one is given (reused when model and seed match), else made next to the
    // data and removed.
    std::vector<unsigned int> seeds;
    std::vector<fs::path>     specimen_dirs;
    std::vector<Job>          shear;
    for (unsigned int replicate = 0; replicate < sp.replicates; ++replicate)
    {
      const unsigned int seed = sp.specimen_seed + replicate;
      const fs::path     dir  = sp.specimen_directory.empty() ?
                                  fs::path(directory) / ("specimen_" + std::to_string(seed)) :
                                  fs::path(sp.specimen_directory) /
                                    ("data_" + configuration_name(sp.geogrid) + "_seed" + std::to_string(seed));
      seeds.push_back(seed);
      specimen_dirs.push_back(dir);
      for (const double sigma : sp.normal_stresses)
      {
        Job test;
        test.parameters                     = p;
        test.parameters.simulation.progress = false;
        test.specimen = (dir / "specimen.h5").string();
        test.test     = {sp.geogrid, sigma};
        test.key      = "synthetic data\n" + variant_text + "\nspecimen = " + test.specimen + "\ntest = " +
                   test.test.label();
        shear.push_back(std::move(test));
      }
    }
    prepare_specimens(runner, model, sp.geogrid, seeds, specimen_dirs, "synthetic data: preparing specimens");
    runner.run(shear, "synthetic data");

    // The curves, sampled at irregular strains with noise, in the order of replicate and σn.
    std::mt19937                           rng(sp.noise_seed);
    std::normal_distribution<double>       gauss(0., 1.);
    std::uniform_real_distribution<double> u(0.5, 1.5);
    for (std::size_t k = 0; k < shear.size(); ++k)
    {
      const unsigned int  replicate = static_cast<unsigned int>(k / sp.normal_stresses.size());
      const ShearCurve   &c         = shear[k].curve;
      const ShearTestCase test      = shear[k].test;
      MeasuredTest        m;
      m.geogrid       = sp.geogrid;
      m.normal_stress = test.normal_stress;
      m.metadata      = {{"source", "Interlock direct shear model"},
                         {"provenance", sp.provenance},
                         {"specimen", "model specimen, seed " + std::to_string(sp.specimen_seed + replicate)},
                         {"shearing_rate_mm_per_s", fmt(1e3 * p.shear.shear_speed)},
                         {"noise", "tau/sigma_n and base stress ratio " + fmt(sp.noise_ratio) + ", normal strain " +
                                     fmt(sp.noise_normal_strain)},
                         {"hidden_extension", hidden.empty() ? "none (the model as given)" : hidden}};
      std::vector<double> at;
      for (double e = sp.strain_step * u(rng); e < c.strain.back(); e += sp.strain_step * u(rng))
        at.push_back(e);
      const std::vector<double> ratio  = interpolate(c.strain, c.ratio, at);
      const std::vector<double> normal = interpolate(c.strain, c.normal_strain, at);
      const std::vector<double> base   = interpolate(c.strain, c.base_ratio, at);
      for (std::size_t i = 0; i < at.size(); ++i)
      {
        m.curve.strain.push_back(at[i]);
        m.curve.ratio.push_back(ratio[i] + sp.noise_ratio * gauss(rng));
        m.curve.normal_strain.push_back(normal[i] + sp.noise_normal_strain * gauss(rng));
        if (sp.base_stress)
          m.curve.base_ratio.push_back(base[i] + sp.noise_ratio * gauss(rng));
      }
      const std::string name = test.label() + (sp.replicates > 1 ? "_" + std::to_string(replicate + 1) : "");
      write_measured_test(m, (fs::path(directory) / (name + ".csv")).string());
      log << "synthetic data: " << name << " written (" << at.size() << " points)\n";
    }
    if (sp.specimen_directory.empty())
      for (const fs::path &dir : specimen_dirs)
        fs::remove_all(dir);
    return read_measured_data(directory);
  }

  DiagnoseReport diagnose(const MeasuredDataSet &data, dealii::ParameterHandler &model,
                          const std::string &input_directory, const std::string &output_directory,
                          std::ostream &log)
  {
    DiagnoseParameters dp;
    dp.parse(model);
    AssertThrow(!data.tests.empty(), ExcMessage("diagnose: the data set '" + data.directory + "' has no tests."));
    const std::vector<std::string> results = {"report.md", "comparison.csv", "candidates.csv", "curves.csv",
                                              "extended_model.prm"};
    start_run_directory(output_directory, results, "");
    fs::remove(fs::path(output_directory) / "used_parameters.prm");
    try
    {
      return diagnose_in(data, model, dp, input_directory, output_directory, log);
    }
    catch (const std::exception &e)
    {
      mark_run_failed(output_directory, results, "diagnose", user_message(e));
      throw;
    }
  }
} // namespace interlock::dem
