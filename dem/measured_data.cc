#include <dem/format.h>
#include <dem/measured_data.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>

namespace interlock::dem
{
  namespace fs = std::filesystem;
  using dealii::ExcMessage;

  const std::vector<std::string> &ShearFeatures::names()
  {
    static const std::vector<std::string> n = {"initial_stiffness", "peak_ratio", "strain_at_peak",
                                               "residual_ratio", "max_normal_strain", "max_dilation_rate"};
    return n;
  }

  std::vector<double> ShearFeatures::values() const
  {
    return {initial_stiffness, peak_ratio, strain_at_peak, residual_ratio, max_normal_strain, max_dilation_rate};
  }

  void ShearFeatures::set(const std::string &name, const double value)
  {
    double *field[] = {&initial_stiffness, &peak_ratio, &strain_at_peak, &residual_ratio, &max_normal_strain,
                       &max_dilation_rate};
    const auto &n = names();
    const auto  it = std::find(n.begin(), n.end(), name);
    AssertThrow(it != n.end(), ExcMessage("Unknown feature '" + name + "': the features are initial_stiffness, "
                                          "peak_ratio, strain_at_peak, residual_ratio, max_normal_strain, "
                                          "max_dilation_rate."));
    *field[it - n.begin()] = value;
  }

  std::vector<double> interpolate(const std::vector<double> &x, const std::vector<double> &y,
                                  const std::vector<double> &at)
  {
    std::vector<double> out(at.size());
    for (std::size_t k = 0; k < at.size(); ++k)
    {
      const auto it = std::upper_bound(x.begin(), x.end(), at[k]);
      if (it == x.begin())
        out[k] = y.front();
      else if (it == x.end())
        out[k] = y.back();
      else
      {
        const std::size_t j = it - x.begin();
        const double      w = (at[k] - x[j - 1]) / (x[j] - x[j - 1]);
        out[k]              = (1. - w) * y[j - 1] + w * y[j];
      }
    }
    return out;
  }

  namespace
  {
    const double nan = std::numeric_limits<double>::quiet_NaN();

    std::vector<double> moving_average(const std::vector<double> &x, const std::vector<double> &y, const double width)
    {
      std::vector<double> out(y.size());
      for (std::size_t i = 0; i < y.size(); ++i)
      {
        double sum = 0.;
        int    n   = 0;
        for (std::size_t j = 0; j < y.size(); ++j)
          if (std::abs(x[j] - x[i]) <= 0.5 * width + 1e-12)
          {
            sum += y[j];
            ++n;
          }
        out[i] = sum / n;
      }
      return out;
    }

    /** Least-squares slope of y(x) over the points with lo <= x <= hi (NaN below 3 points). */
    double slope(const std::vector<double> &x, const std::vector<double> &y, const double lo, const double hi)
    {
      double sx = 0., sy = 0., sxx = 0., sxy = 0.;
      int    n = 0;
      for (std::size_t i = 0; i < x.size(); ++i)
        if (x[i] >= lo - 1e-12 && x[i] <= hi + 1e-12)
        {
          sx += x[i];
          sy += y[i];
          sxx += x[i] * x[i];
          sxy += x[i] * y[i];
          ++n;
        }
      const double den = n * sxx - sx * sx;
      return n >= 3 && den > 0. ? (n * sxy - sx * sy) / den : nan;
    }
  } // namespace

  ShearFeatures shear_features(const ShearCurve &curve, const std::vector<double> &grid, const double smoothing)
  {
    ShearFeatures f;
    const std::vector<double> ratio  = interpolate(curve.strain, curve.ratio, grid);
    const std::vector<double> smooth = moving_average(grid, ratio, smoothing);
    const double              lo = grid.front(), hi = grid.back();
    f.initial_stiffness = slope(grid, ratio, lo, lo + 0.01);
    const auto peak     = std::max_element(smooth.begin(), smooth.end());
    f.peak_ratio        = *peak;
    f.strain_at_peak    = grid[peak - smooth.begin()];
    double sum = 0.;
    int    n   = 0;
    for (std::size_t i = 0; i < grid.size(); ++i)
      if (grid[i] >= hi - 0.2 * (hi - lo) - 1e-12)
      {
        sum += smooth[i];
        ++n;
      }
    f.residual_ratio = sum / n;
    if (!curve.has_normal_strain())
    {
      f.max_normal_strain = f.max_dilation_rate = nan;
      return f;
    }
    const std::vector<double> normal = interpolate(curve.strain, curve.normal_strain, grid);
    const std::vector<double> ns     = moving_average(grid, normal, smoothing);
    f.max_normal_strain              = *std::max_element(ns.begin(), ns.end());
    f.max_dilation_rate              = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < grid.size(); ++i)
      if (grid[i] + 0.01 <= hi + 1e-12)
        f.max_dilation_rate = std::max(f.max_dilation_rate, slope(grid, normal, grid[i], grid[i] + 0.01));
    if (!std::isfinite(f.max_dilation_rate))
      f.max_dilation_rate = nan;
    return f;
  }

  namespace
  {
    std::string trim(const std::string &s) { return dealii::Utilities::trim(s); }

    MeasuredTest read_test(const fs::path &path)
    {
      const std::string where = "Measured data file '" + path.string() + "'";
      std::ifstream     in(path);
      AssertThrow(in, ExcMessage(where + " cannot be read."));
      MeasuredTest t;
      t.id   = path.stem().string();
      t.file = path.string();
      std::string              line;
      std::vector<std::string> header;
      std::vector<std::vector<double>> rows;
      int                      line_no = 0, header_line = 0;
      while (std::getline(in, line))
      {
        ++line_no;
        const std::string s = trim(line);
        if (s.empty())
          continue;
        if (s[0] == '#')
        {
          const std::size_t eq = s.find('=');
          if (eq == std::string::npos)
            continue;
          const std::string key = trim(s.substr(1, eq - 1)), value = trim(s.substr(eq + 1));
          if (key.rfind("feature ", 0) == 0)
          {
            const std::string name = trim(key.substr(8));
            double            v    = nan;
            try
            {
              v = std::stod(value);
            }
            catch (...)
            {
            }
            AssertThrow(std::isfinite(v), ExcMessage(where + ", line " + std::to_string(line_no) + ": feature '" + name +
                                                     "' = '" + value + "' is not a number."));
            ShearFeatures probe;
            probe.set(name, v); // throws for an unknown name
            t.given_features[name] = v;
          }
          else
            t.metadata[key] = value;
          continue;
        }
        if (header.empty())
        {
          for (const std::string &c : dealii::Utilities::split_string_list(s, ','))
            header.push_back(trim(c));
          header_line = line_no;
          continue;
        }
        const std::vector<std::string> cells = dealii::Utilities::split_string_list(s, ',');
        AssertThrow(cells.size() == header.size(),
                    ExcMessage(where + ", line " + std::to_string(line_no) + ": " + std::to_string(cells.size()) +
                               " values for " + std::to_string(header.size()) + " columns."));
        std::vector<double> row;
        for (const std::string &c : cells)
        {
          double v = nan;
          try
          {
            v = std::stod(c);
          }
          catch (...)
          {
          }
          AssertThrow(std::isfinite(v), ExcMessage(where + ", line " + std::to_string(line_no) + ": '" + c +
                                                   "' is not a number."));
          row.push_back(v);
        }
        rows.push_back(row);
      }

      // Metadata.
      auto need = [&](const std::string &key) {
        const auto it = t.metadata.find(key);
        AssertThrow(it != t.metadata.end() && !it->second.empty(),
                    ExcMessage(where + " has no '# " + key + " = ...' line: every test states its test_type, "
                               "geogrid, normal_stress_kPa, source and provenance (docs/model_data.md)."));
        return it->second;
      };
      AssertThrow(t.metadata.count("normal_stress") == 0,
                  ExcMessage(where + ": 'normal_stress' states no unit; write it as normal_stress_kPa."));
      t.test_type = need("test_type");
      AssertThrow(t.test_type == "direct shear",
                  ExcMessage(where + ": test_type = '" + t.test_type + "' cannot be represented: the loop runs the "
                             "direct shear scenario only (test_type = direct shear)."));
      t.geogrid = need("geogrid");
      AssertThrow(t.geogrid == "none" || t.geogrid == "BG1" || t.geogrid == "BG2" || t.geogrid == "TG1",
                  ExcMessage(where + ": geogrid = '" + t.geogrid + "' is not one the model has (none, BG1, BG2, TG1)."));
      const std::string sigma = need("normal_stress_kPa");
      double            s     = nan;
      try
      {
        s = std::stod(sigma);
      }
      catch (...)
      {
      }
      AssertThrow(std::isfinite(s) && s > 0.,
                  ExcMessage(where + ": normal_stress_kPa = " + sigma + " cannot be represented: the direct shear "
                             "test needs sigma_n > 0 (the platen servo holds it)."));
      t.normal_stress = 1e3 * s;
      need("source");
      need("provenance");

      if (header.empty() && rows.empty())
      {
        AssertThrow(!t.given_features.empty(),
                    ExcMessage(where + " has neither a curve nor '# feature <name> = value' lines."));
        return t;
      }
      // Columns, with their units.
      auto column = [&](const std::string &base, const std::vector<std::pair<std::string, double>> &units,
                        const bool required, double &scale) -> int {
        for (std::size_t c = 0; c < header.size(); ++c)
          for (const auto &[suffix, factor] : units)
            if (header[c] == base + suffix)
            {
              scale = factor;
              return static_cast<int>(c);
            }
        for (std::size_t c = 0; c < header.size(); ++c)
          AssertThrow(header[c] != base,
                      ExcMessage(where + ", line " + std::to_string(header_line) + ": column '" + base +
                                 "' states no unit: name it " + base + units.front().first +
                                 (units.size() > 1 ? " or " + base + units.back().first : std::string()) + "."));
        AssertThrow(!required, ExcMessage(where + ", line " + std::to_string(header_line) + ": no column '" + base +
                                          units.front().first + "' (columns: " +
                                          std::accumulate(std::next(header.begin()), header.end(), header.front(),
                                                          [](const std::string &a, const std::string &b) { return a + ", " + b; }) + ")."));
        return -1;
      };
      double     strain_scale = 1., ratio_scale = 1., normal_scale = 1.;
      const int  c_strain = column("shear_strain", {{"_percent", 0.01}, {"_fraction", 1.}}, true, strain_scale);
      int        c_ratio  = column("stress_ratio", {{"", 1.}}, false, ratio_scale);
      if (c_ratio < 0)
      {
        double kpa = 1.;
        c_ratio    = column("shear_stress", {{"_kPa", 1.}}, false, kpa);
        AssertThrow(c_ratio >= 0, ExcMessage(where + ", line " + std::to_string(header_line) +
                                             ": no column stress_ratio (tau / sigma_n) or shear_stress_kPa."));
        ratio_scale = 1e3 / t.normal_stress;
      }
      const int c_normal = column("normal_strain", {{"_percent", 0.01}, {"_fraction", 1.}}, false, normal_scale);
      double    base_scale = 1.;
      int       c_base     = column("base_stress_ratio", {{"", 1.}}, false, base_scale);
      if (c_base < 0)
      {
        c_base     = column("base_stress", {{"_kPa", 1.}}, false, base_scale);
        base_scale = 1e3 / t.normal_stress;
      }
      AssertThrow(rows.size() >= 5, ExcMessage(where + " has " + std::to_string(rows.size()) +
                                               " data point(s): a curve needs at least 5."));
      for (std::size_t k = 0; k < rows.size(); ++k)
      {
        const double e = strain_scale * rows[k][c_strain];
        AssertThrow(t.curve.strain.empty() || e > t.curve.strain.back(),
                    ExcMessage(where + ": the shear strain is not increasing at data row " + std::to_string(k + 1) +
                               " (" + fmt(rows[k][c_strain]) + " after " + fmt(t.curve.strain.back() / strain_scale) +
                               "): sort the points, or remove the unloading branch."));
        t.curve.strain.push_back(e);
        t.curve.ratio.push_back(ratio_scale * rows[k][c_ratio]);
        if (c_normal >= 0)
          t.curve.normal_strain.push_back(normal_scale * rows[k][c_normal]);
        if (c_base >= 0)
          t.curve.base_ratio.push_back(base_scale * rows[k][c_base]);
      }
      return t;
    }
  } // namespace

  MeasuredDataSet read_measured_data(const std::string &directory)
  {
    AssertThrow(fs::is_directory(directory),
                ExcMessage("Measured data set '" + directory + "' is not a directory (a data set is a folder of "
                           "test files, e.g. data/measured/<set>/)."));
    MeasuredDataSet set;
    set.directory = directory;
    set.name      = fs::path(directory).filename().string();
    if (set.name.empty())
      set.name = fs::path(directory).parent_path().filename().string();
    std::vector<fs::path> files;
    for (const auto &e : fs::directory_iterator(directory))
      if (e.path().extension() == ".csv")
        files.push_back(e.path());
    std::sort(files.begin(), files.end());
    AssertThrow(!files.empty(), ExcMessage("Measured data set '" + directory + "' holds no test files (*.csv)."));
    for (const fs::path &f : files)
      set.tests.push_back(read_test(f));
    for (std::size_t a = 0; a < set.tests.size(); ++a)
      for (std::size_t b = a + 1; b < set.tests.size(); ++b)
        // Curves of one condition are replicates, compared as their mean (docs/model_data.md);
        // a test of features only cannot join them.
        if (set.tests[a].geogrid == set.tests[b].geogrid && set.tests[a].normal_stress == set.tests[b].normal_stress &&
            !(set.tests[a].has_curve() && set.tests[b].has_curve()))
          set.warnings.push_back("tests " + set.tests[a].id + " and " + set.tests[b].id +
                                 " share a condition, but one gives features only: they are compared separately, "
                                 "the fit weighs them equally");
    if (set.tests.size() == 1)
      set.warnings.push_back("a single test: no condition can be held out, so no held-out gain can be measured");
    return set;
  }

  void write_measured_test(const MeasuredTest &test, const std::string &path)
  {
    std::ofstream out(path);
    AssertThrow(out, ExcMessage("Cannot write '" + path + "'."));
    out << "# Interlock measured test (docs/model_data.md)\n";
    std::map<std::string, std::string> meta = test.metadata;
    meta["test_type"]         = test.test_type;
    meta["geogrid"]           = test.geogrid;
    meta["normal_stress_kPa"] = fmt(1e-3 * test.normal_stress, "%.6g");
    for (const auto &[k, v] : meta)
      out << "# " << k << " = " << v << '\n';
    for (const auto &[k, v] : test.given_features)
      out << "# feature " << k << " = " << fmt(v, "%.8g") << '\n';
    if (!test.has_curve())
      return;
    out << "shear_strain_percent,stress_ratio" << (test.curve.has_normal_strain() ? ",normal_strain_percent" : "")
        << (test.curve.has_base_ratio() ? ",base_stress_ratio" : "") << '\n';
    for (std::size_t k = 0; k < test.curve.strain.size(); ++k)
    {
      out << fmt(100. * test.curve.strain[k], "%.6g") << ',' << fmt(test.curve.ratio[k], "%.6g");
      if (test.curve.has_normal_strain())
        out << ',' << fmt(100. * test.curve.normal_strain[k], "%.6g");
      if (test.curve.has_base_ratio())
        out << ',' << fmt(test.curve.base_ratio[k], "%.6g");
      out << '\n';
    }
  }
} // namespace interlock::dem
