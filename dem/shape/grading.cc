#include <dem/shape/grading.h>
#include <dem/shape/text_fields.h>
#include <dem/shape/random.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

namespace interlock::dem
{
  using dealii::ExcMessage;

  namespace
  {
    std::string format(const char *f, const double v)
    {
      char buf[64];
      std::snprintf(buf, sizeof buf, f, v);
      return buf;
    }

    std::string mm(const double size) { return format("%.4g mm", 1e3 * size); }

    using text_fields::parse_double;
    using text_fields::trim;

    double sphere_volume(const double d) { return M_PI / 6. * d * d * d; }
  } // namespace

  GradingCurve::GradingCurve(std::vector<double> sizes, std::vector<double> percent_passing, std::string name,
                             std::vector<unsigned int> lines)
    : sizes_(std::move(sizes))
    , passing_(std::move(percent_passing))
    , name_(std::move(name))
  {
    auto row = [&](const std::size_t k) {
      return "Grading '" + name_ + "', " +
             (k < lines.size() ? "line " + std::to_string(lines[k]) : "row " + std::to_string(k + 1)) + ": ";
    };
    AssertThrow(sizes_.size() == passing_.size(),
                ExcMessage("Grading '" + name_ + "': " + std::to_string(sizes_.size()) + " sizes but " +
                           std::to_string(passing_.size()) + " passing values."));
    AssertThrow(sizes_.size() >= 2, ExcMessage("Grading '" + name_ + "' has " + std::to_string(sizes_.size()) +
                                               " sieves; at least 2 are needed (the largest passing 100 %)."));
    for (std::size_t k = 0; k < sizes_.size(); ++k)
    {
      AssertThrow(std::isfinite(sizes_[k]) && sizes_[k] > 0.,
                  ExcMessage(row(k) + "sieve size " + format("%g", sizes_[k]) + " m is not > 0."));
      AssertThrow(std::isfinite(passing_[k]) && passing_[k] >= 0. && passing_[k] <= 100.,
                  ExcMessage(row(k) + "passing " + format("%g", passing_[k]) + " % is outside 0..100."));
      if (k > 0)
      {
        AssertThrow(sizes_[k] > sizes_[k - 1],
                    ExcMessage(row(k) + "sieve size " + mm(sizes_[k]) + " is not larger than the previous " +
                               mm(sizes_[k - 1]) + ": list sieves from the finest to the coarsest."));
        AssertThrow(passing_[k] >= passing_[k - 1],
                    ExcMessage(row(k) + "passing " + format("%g", passing_[k]) + " % is less than the " +
                               format("%g", passing_[k - 1]) +
                               " % of the finer sieve before it: percent passing must not decrease with size."));
      }
    }
    AssertThrow(passing_.back() == 100.,
                ExcMessage(row(sizes_.size() - 1) + "the largest sieve passes " + format("%g", passing_.back()) +
                           " %; it must pass 100 % (add the sieve that everything passes)."));
  }

  GradingCurve GradingCurve::read_csv(const std::string &path)
  {
    std::ifstream in(path);
    AssertThrow(in, ExcMessage("Cannot open the grading file '" + path + "': check the path."));
    std::string               line;
    unsigned int              line_no = 0;
    double                    unit    = 0.;
    std::vector<double>       sizes, passing;
    std::vector<unsigned int> lines;
    while (std::getline(in, line))
    {
      ++line_no;
      const std::string t = trim(line);
      if (t.empty() || t[0] == '#')
        continue;
      const std::string here   = "Grading file '" + path + "', line " + std::to_string(line_no) + ": ";
      const auto        fields = dealii::Utilities::split_string_list(t, ',');
      if (unit == 0.)
      {
        AssertThrow(fields.size() == 2 && (fields[0] == "size_mm" || fields[0] == "size_m") &&
                      fields[1] == "passing_percent",
                    ExcMessage(here + "expected the header 'size_mm,passing_percent' or "
                                      "'size_m,passing_percent', found '" + t + "'."));
        unit = fields[0] == "size_mm" ? 1e-3 : 1.;
        continue;
      }
      AssertThrow(fields.size() == 2, ExcMessage(here + "expected two values (size, percent passing), found " +
                                                 std::to_string(fields.size()) + "."));
      double v[2];
      for (int k = 0; k < 2; ++k)
        AssertThrow(parse_double(fields[k], v[k]), ExcMessage(here + "'" + fields[k] + "' is not a finite number."));
      sizes.push_back(v[0] * unit);
      passing.push_back(v[1]);
      lines.push_back(line_no);
    }
    AssertThrow(unit != 0., ExcMessage("Grading file '" + path +
                                       "' has no header 'size_mm,passing_percent' (is it empty?)."));
    return GradingCurve(std::move(sizes), std::move(passing), path, std::move(lines));
  }

  double GradingCurve::passing(const double size) const
  {
    if (size >= sizes_.back())
      return 100.;
    if (size < sizes_.front())
    {
      AssertThrow(passing_.front() == 0.,
                  ExcMessage("Grading '" + name_ + "': passing at " + mm(size) + " is unknown: the smallest sieve " +
                             mm(sizes_.front()) + " already passes " + format("%g", passing_.front()) + " %."));
      return 0.;
    }
    const std::size_t k = std::upper_bound(sizes_.begin(), sizes_.end(), size) - sizes_.begin(); // sizes_[k-1] ≤ size < sizes_[k]
    const double      t = std::log(size / sizes_[k - 1]) / std::log(sizes_[k] / sizes_[k - 1]);
    return passing_[k - 1] + t * (passing_[k] - passing_[k - 1]);
  }

  double GradingCurve::size_at_passing(const double percent) const
  {
    AssertThrow(percent >= passing_.front() && percent <= 100.,
                ExcMessage("Grading '" + name_ + "': the size passing " + format("%g", percent) +
                           " % is not on the curve, which starts at " + format("%g", passing_.front()) + " % (" +
                           mm(sizes_.front()) + "): add a finer sieve."));
    if (percent <= passing_.front())
      return sizes_.front();
    // First k with passing_[k] ≥ percent; the interval (k − 1, k) has passing_[k − 1] < percent.
    const std::size_t k = std::lower_bound(passing_.begin(), passing_.end(), percent) - passing_.begin();
    const double      t = (percent - passing_[k - 1]) / (passing_[k] - passing_[k - 1]);
    return sizes_[k - 1] * std::exp(t * std::log(sizes_[k] / sizes_[k - 1]));
  }

  CharacteristicSizes GradingCurve::characteristic_sizes() const
  {
    CharacteristicSizes c;
    c.d10        = size_at_passing(10.);
    c.d30        = size_at_passing(30.);
    c.d50        = size_at_passing(50.);
    c.d60        = size_at_passing(60.);
    c.uniformity = c.d60 / c.d10;
    c.curvature  = c.d30 * c.d30 / (c.d10 * c.d60);
    return c;
  }

  std::string GradingCurve::summary() const
  {
    const CharacteristicSizes c = characteristic_sizes();
    char                      line[200];
    std::snprintf(line, sizeof line, "D10 %.3g mm, D30 %.3g mm, D50 %.3g mm, D60 %.3g mm, Cu %.3g, Cc %.3g", 1e3 * c.d10,
                  1e3 * c.d30, 1e3 * c.d50, 1e3 * c.d60, c.uniformity, c.curvature);
    return line;
  }

  void write_grading_csv(const GradingCurve &curve, const std::string &path, const std::string &comment)
  {
    std::FILE *f = std::fopen(path.c_str(), "w");
    AssertThrow(f, ExcMessage("Cannot write the grading file '" + path + "': check the folder exists."));
    if (!comment.empty())
      std::fprintf(f, "# %s\n", comment.c_str());
    std::fprintf(f, "size_mm,passing_percent\n");
    for (unsigned int k = 0; k < curve.n_sieves(); ++k)
      std::fprintf(f, "%.10g,%.10g\n", 1e3 * curve.sizes()[k], curve.percent_passing()[k]);
    const bool ok = std::ferror(f) == 0;
    AssertThrow(std::fclose(f) == 0 && ok, ExcMessage("Writing the grading file '" + path + "' failed."));
  }

  std::string ScalpingReport::description() const
  {
    char line[400];
    if (handling == ScalpingHandling::drop)
      std::snprintf(line, sizeof line,
                    "scalping at %.4g mm: %.2f %% of the mass is finer and is dropped (the rest rescaled to 100 %%; "
                    "class %.4g-%.4g mm: %.2f %% -> %.2f %%)",
                    1e3 * cutoff, 100. * removed_mass_fraction, 1e3 * class_lower, 1e3 * class_upper,
                    100. * class_fraction_before, 100. * class_fraction_after);
    else
      std::snprintf(line, sizeof line,
                    "scalping at %.4g mm: %.2f %% of the mass is finer and is replaced by the smallest retained "
                    "class %.4g-%.4g mm (its mass fraction %.2f %% -> %.2f %%)",
                    1e3 * cutoff, 100. * removed_mass_fraction, 1e3 * class_lower, 1e3 * class_upper,
                    100. * class_fraction_before, 100. * class_fraction_after);
    return line;
  }

  ScalpedGrading scalp(const GradingCurve &curve, const ScalpingParameters &prm)
  {
    const double c = std::max(prm.cutoff, curve.min_size());
    AssertThrow(c < curve.max_size(),
                ExcMessage("Grading '" + curve.name() + "': the scalping cut-off " + mm(c) +
                           " is not below the largest sieve " + mm(curve.max_size()) + ": nothing would remain."));
    // Passing at the cut-off: at the smallest sieve it is that sieve's value (the pan).
    const double pc = c == curve.min_size() ? curve.percent_passing().front() : curve.passing(c);
    AssertThrow(pc < 100., ExcMessage("Grading '" + curve.name() + "': everything passes the cut-off " + mm(c) +
                                      "; lower it."));
    std::vector<double> sizes = {c}, passing = {0.};
    for (unsigned int k = 0; k < curve.n_sieves(); ++k)
      if (curve.sizes()[k] > c)
      {
        sizes.push_back(curve.sizes()[k]);
        const double p = curve.percent_passing()[k];
        passing.push_back(prm.handling == ScalpingHandling::drop ? 100. * (p - pc) / (100. - pc) : p);
      }
    passing.back() = 100.; // exact, whatever the rounding of the rescaling

    ScalpedGrading out{GradingCurve(sizes, passing, curve.name() + " (scalped at " + mm(c) + ")"), {}};
    ScalpingReport &r        = out.report;
    r.cutoff                 = c;
    r.removed_mass_fraction  = pc / 100.;
    r.handling               = prm.handling;
    r.class_lower            = c;
    r.class_upper            = sizes[1];
    r.class_fraction_before  = (curve.passing(sizes[1]) - pc) / 100.;
    r.class_fraction_after   = passing[1] / 100.;
    return out;
  }

  double expected_grain_count(const GradingCurve &curve, const double solid_volume)
  {
    AssertThrow(curve.percent_passing().front() == 0.,
                ExcMessage("Grading '" + curve.name() + "' passes " + format("%g", curve.percent_passing().front()) +
                           " % at its smallest sieve " + mm(curve.min_size()) +
                           ": scalp() it first, the finer mass cannot be counted."));
    double n = 0.;
    for (unsigned int k = 1; k < curve.n_sieves(); ++k)
    {
      const double a = curve.sizes()[k - 1], b = curve.sizes()[k];
      const double dp = (curve.percent_passing()[k] - curve.percent_passing()[k - 1]) / 100.;
      n += solid_volume * dp * (1. / (a * a * a) - 1. / (b * b * b)) / (3. * std::log(b / a) * M_PI / 6.);
    }
    return n;
  }

  void SpecimenEstimate::set_critical_step(const double dt, const std::string &origin)
  {
    critical_time_step                = dt;
    critical_origin                   = origin;
    sphere_steps_per_second           = n_spheres / dt;
    wall_seconds_per_simulated_second = sphere_steps_per_second * ns_per_sphere_step * 1e-9;
  }

  std::string SpecimenEstimate::summary() const
  {
    char text[800];
    int  n = std::snprintf(text, sizeof text,
                          "specimen estimate: solid volume %.4g m3, %.4g grains (%.4g-%.4g mm), %.4g spheres", solid_volume,
                          n_grains, 1e3 * smallest_grain, 1e3 * largest_grain, n_spheres);
    if (critical_time_step > 0. && n > 0 && n < static_cast<int>(sizeof text))
      n += std::snprintf(text + n, sizeof text - n,
                         "; lightest grain %.3g kg, critical step %.3g s (%s), %.3g sphere-steps per simulated "
                         "second at that step",
                         smallest_grain_mass, critical_time_step, critical_origin.c_str(), sphere_steps_per_second);
    if (wall_seconds_per_simulated_second > 0. && n > 0 && n < static_cast<int>(sizeof text))
      std::snprintf(text + n, sizeof text - n, " (%.3g h of wall time per simulated second on one core at %.3g ns per "
                    "sphere-step)", wall_seconds_per_simulated_second / 3600., ns_per_sphere_step);
    return text;
  }

  SpecimenEstimate estimate_specimen(const GradingCurve &curve, const double box_volume, const double porosity,
                                     const unsigned int spheres_per_grain, const double density,
                                     const double normal_stiffness, const double ns_per_sphere_step)
  {
    AssertThrow(box_volume > 0., ExcMessage("estimate_specimen: the box volume must be > 0 (m3)."));
    AssertThrow(porosity >= 0. && porosity < 1., ExcMessage("estimate_specimen: the porosity must be in [0, 1)."));
    AssertThrow(spheres_per_grain >= 1, ExcMessage("estimate_specimen: at least one sphere per grain."));
    SpecimenEstimate e;
    e.solid_volume   = box_volume * (1. - porosity);
    e.n_grains       = expected_grain_count(curve, e.solid_volume);
    e.n_spheres      = e.n_grains * spheres_per_grain;
    e.smallest_grain = curve.min_size();
    e.largest_grain  = curve.max_size();
    if (density > 0.)
      e.smallest_grain_mass = density * sphere_volume(e.smallest_grain);
    if (density > 0. && normal_stiffness > 0.)
    {
      e.ns_per_sphere_step = ns_per_sphere_step;
      e.set_critical_step(std::sqrt(e.smallest_grain_mass / normal_stiffness), e.critical_origin);
    }
    return e;
  }

  std::vector<double> sample_grain_sizes(const GradingCurve &curve, const double solid_volume, const std::uint64_t seed,
                                         const double max_grains)
  {
    AssertThrow(solid_volume > 0. && std::isfinite(solid_volume),
                ExcMessage("sample_grain_sizes: the solid volume must be > 0 (m3)."));
    const double expected = expected_grain_count(curve, solid_volume);
    AssertThrow(expected <= max_grains,
                ExcMessage("Grading '" + curve.name() + "': " + format("%.3g", expected) + " grains expected for " +
                           format("%.3g", solid_volume) + " m3 of solids down to " + mm(curve.min_size()) +
                           ", more than the limit " + format("%.3g", max_grains) +
                           ". Scalp the grading at a larger cut-off (scalp()), or raise the limit knowingly."));

    const double        d_min = curve.min_size();
    const double        v_min = sphere_volume(d_min);
    shape::Random       random(seed);
    std::vector<double> sizes;
    sizes.reserve(static_cast<std::size_t>(1.05 * expected) + 16);
    double placed = 0.; // cumulative retained solid volume, coarse first
    while (solid_volume - placed >= 0.5 * v_min)
    {
      const double xi = random.uniform();
      // Solve d = D(retained fraction (placed + ξ v(d)) / V) in log d by bisection: the
      // right-hand side falls as d grows, so the root is unique.
      auto target = [&](const double d) {
        const double q = std::min(1., (placed + xi * sphere_volume(d)) / solid_volume);
        return curve.size_at_passing(100. * (1. - q));
      };
      // Bracket: D(placed / V) bounds the root from above (ξ v ≥ 0), and the target at that
      // bound bounds it from below. The bracket is tight when the grain is small.
      const double upper = curve.size_at_passing(100. * (1. - std::min(1., placed / solid_volume)));
      double       lo = std::log(std::max(d_min, target(upper))), hi = std::log(upper);
      for (int it = 0; it < 100 && hi - lo > 1e-12; ++it)
      {
        const double mid = 0.5 * (lo + hi);
        if (target(std::exp(mid)) > std::exp(mid))
          lo = mid;
        else
          hi = mid;
      }
      const double d = std::exp(0.5 * (lo + hi));
      sizes.push_back(d);
      placed += sphere_volume(d);
    }
    return sizes;
  }

  GradingCurve sieve_grains(const std::vector<double> &sizes, const std::vector<double> &sieve_sizes,
                            const std::string &name)
  {
    AssertThrow(!sizes.empty(), ExcMessage("sieve_grains '" + name + "': no grains."));
    AssertThrow(!sieve_sizes.empty(), ExcMessage("sieve_grains '" + name + "': no sieves."));
    std::vector<double> sorted = sizes;
    std::sort(sorted.begin(), sorted.end());
    AssertThrow(sorted.back() <= sieve_sizes.back(),
                ExcMessage("sieve_grains '" + name + "': the largest grain " + mm(sorted.back()) +
                           " does not pass the largest sieve " + mm(sieve_sizes.back()) + "."));
    double total = 0.;
    for (const double d : sorted)
      total += d * d * d;
    std::vector<double> passing;
    std::size_t         k    = 0;
    double              mass = 0.;
    for (const double s : sieve_sizes)
    {
      while (k < sorted.size() && sorted[k] <= s)
      {
        mass += sorted[k] * sorted[k] * sorted[k];
        ++k;
      }
      passing.push_back(k == sorted.size() ? 100. : 100. * mass / total);
    }
    return GradingCurve(sieve_sizes, passing, name);
  }
} // namespace interlock::dem
