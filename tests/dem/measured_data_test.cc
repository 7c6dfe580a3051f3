// Measured data for the model-data loop: the features of a curve against closed forms, and the
// reader's unit conversions, round trip and warnings.

#include <dem/measured_data.h>

#include <deal.II/base/exceptions.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

using namespace interlock::dem;
namespace fs = std::filesystem;

namespace
{
  // τ/σn = 60 ε up to 2 % (peak 1.2), falling linearly to 0.8 at 6 %, constant to 10 %; normal
  // strain 0 to 1 %, slope 0.3 to 5 %, slope 0.1 to 10 %. Sampled every 0.1 %.
  ShearCurve analytic_curve()
  {
    ShearCurve c;
    for (int k = 0; k <= 100; ++k)
    {
      const double e = 0.001 * k;
      c.strain.push_back(e);
      c.ratio.push_back(e <= 0.02 ? 60. * e : e <= 0.06 ? 1.2 - 10. * (e - 0.02) : 0.8);
      c.normal_strain.push_back(e <= 0.01 ? 0. : e <= 0.05 ? 0.3 * (e - 0.01) : 0.012 + 0.1 * (e - 0.05));
    }
    return c;
  }

  std::vector<double> grid(const double lo, const double hi, const double step)
  {
    std::vector<double> g;
    for (double e = lo; e <= hi + 1e-12; e += step)
      g.push_back(e);
    return g;
  }
} // namespace

// Without smoothing every feature of the piecewise-linear curve is exact (1e-9: rounding of the
// least-squares slopes): stiffness 60, peak 1.2 at 2 %, residual 0.8, max normal strain 1.7 %,
// max dilation rate 0.3.
TEST(ShearFeatures, PiecewiseLinearCurveExact)
{
  const ShearFeatures f = shear_features(analytic_curve(), grid(0., 0.1, 0.0025), 0.);
  EXPECT_NEAR(f.initial_stiffness, 60., 1e-9);
  EXPECT_NEAR(f.peak_ratio, 1.2, 1e-9);
  EXPECT_NEAR(f.strain_at_peak, 0.02, 1e-9);
  EXPECT_NEAR(f.residual_ratio, 0.8, 1e-9);
  EXPECT_NEAR(f.max_normal_strain, 0.017, 1e-9);
  EXPECT_NEAR(f.max_dilation_rate, 0.3, 1e-9);
}

// A moving average over 1 % (the 5 grid points within +-0.5 %) moves the asymmetric tent's
// peak towards its gentle side: the features equal the maximum of the 5-point means of the
// closed-form curve (1e-9), and the flat residual is untouched.
TEST(ShearFeatures, SmoothingIsTheFiveGridPointMean)
{
  auto ratio = [](const double e) { return e <= 0.02 ? 60. * e : e <= 0.06 ? 1.2 - 10. * (e - 0.02) : 0.8; };
  const std::vector<double> g = grid(0., 0.1, 0.0025);
  double peak = 0., at = 0.;
  for (const double c : g)
  {
    double sum = 0.;
    int    n   = 0;
    for (const double e : g)
      if (std::abs(e - c) <= 0.005 + 1e-12)
      {
        sum += ratio(e);
        ++n;
      }
    if (sum / n > peak)
    {
      peak = sum / n;
      at   = c;
    }
  }
  const ShearFeatures f = shear_features(analytic_curve(), g, 0.01);
  EXPECT_NEAR(f.peak_ratio, peak, 1e-9);
  EXPECT_NEAR(f.strain_at_peak, at, 1e-9);
  EXPECT_LT(f.peak_ratio, 1.2);
  EXPECT_NEAR(f.residual_ratio, 0.8, 1e-9);
}

// Interpolation of irregular points is linear and clamps at the ends.
TEST(Interpolate, LinearAndClamped)
{
  const std::vector<double> y = interpolate({0., 1., 3.}, {0., 2., 0.}, {-1., 0.5, 2., 4.});
  EXPECT_DOUBLE_EQ(y[0], 0.);
  EXPECT_DOUBLE_EQ(y[1], 1.);
  EXPECT_DOUBLE_EQ(y[2], 1.);
  EXPECT_DOUBLE_EQ(y[3], 0.);
}

// Shear stress in kPa becomes τ/σn, fractions stay fractions; metadata and features are kept;
// writing and reading back gives the same curve (to the 6 digits written); one test warns.
TEST(MeasuredData, UnitsRoundTripAndWarnings)
{
  const fs::path dir = fs::temp_directory_path() / "interlock_measured_data_test";
  fs::remove_all(dir);
  fs::create_directories(dir / "set");
  std::ofstream(dir / "set" / "a.csv") << "# test_type = direct shear\n# geogrid = TG1\n# normal_stress_kPa = 20\n"
                                          "# source = a test\n# provenance = typed in\n# feature peak_ratio = 1.5\n"
                                          "shear_strain_fraction,shear_stress_kPa,normal_strain_fraction\n"
                                          "0.001,4,0\n0.004,10,0.001\n0.01,20,0.002\n0.02,30,0.004\n0.05,24,0.009\n";
  const MeasuredDataSet set = read_measured_data((dir / "set").string());
  ASSERT_EQ(set.tests.size(), 1u);
  const MeasuredTest &t = set.tests[0];
  EXPECT_EQ(t.geogrid, "TG1");
  EXPECT_DOUBLE_EQ(t.normal_stress, 20e3);
  EXPECT_EQ(t.metadata.at("provenance"), "typed in");
  EXPECT_DOUBLE_EQ(t.given_features.at("peak_ratio"), 1.5);
  EXPECT_DOUBLE_EQ(t.curve.ratio[3], 1.5);
  EXPECT_DOUBLE_EQ(t.curve.normal_strain[4], 0.009);
  ASSERT_EQ(set.warnings.size(), 1u);
  EXPECT_NE(set.warnings[0].find("single test"), std::string::npos);

  fs::create_directories(dir / "copy");
  write_measured_test(t, (dir / "copy" / "a.csv").string());
  const MeasuredTest back = read_measured_data((dir / "copy").string()).tests[0];
  for (std::size_t k = 0; k < t.curve.strain.size(); ++k)
  {
    EXPECT_NEAR(back.curve.strain[k], t.curve.strain[k], 1e-9);
    EXPECT_NEAR(back.curve.ratio[k], t.curve.ratio[k], 1e-6);
    EXPECT_NEAR(back.curve.normal_strain[k], t.curve.normal_strain[k], 1e-9);
  }
  EXPECT_DOUBLE_EQ(back.given_features.at("peak_ratio"), 1.5);
  fs::remove_all(dir);
}
