// Gradings: sieve tables, D-values, scalping, specimen estimates and mass-matched sampling.

#include "shape_test_helpers.h"

#include <dem/shape/grading.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

using namespace interlock::dem;
using namespace interlock::dem::testing;

namespace
{
  GradingCurve seed_curve() { return GradingCurve::read_csv(source_path("data/gradings/seed_capping.csv")); }

  /** Largest |sieved − curve| passing (percentage points) over the curve's sieves. */
  double worst_passing_error(const GradingCurve &curve, const std::vector<double> &sizes)
  {
    const GradingCurve sieved = sieve_grains(sizes, curve.sizes());
    double             worst  = 0.;
    for (unsigned int k = 0; k < curve.n_sieves(); ++k)
      worst = std::max(worst, std::abs(sieved.percent_passing()[k] - curve.percent_passing()[k]));
    return worst;
  }

  double total_volume(const std::vector<double> &sizes)
  {
    double v = 0.;
    for (const double d : sizes)
      v += M_PI / 6. * d * d * d;
    return v;
  }
} // namespace

// A curve linear in log d from 1 mm (0 %) to 10 mm (100 %): D_p = 10^(p/100) mm exactly, so
// Cu = 10^0.5 and Cc = 10^−0.1 (to 1e-12: exp/log round-off).
TEST(Grading, DValuesOfLogLinearCurve)
{
  const GradingCurve        g({1e-3, 10e-3}, {0., 100.}, "log-linear");
  const CharacteristicSizes c = g.characteristic_sizes();
  EXPECT_LT(rel(c.d10, 1e-3 * std::pow(10., 0.1)), 1e-12);
  EXPECT_LT(rel(c.d30, 1e-3 * std::pow(10., 0.3)), 1e-12);
  EXPECT_LT(rel(c.d50, 1e-3 * std::pow(10., 0.5)), 1e-12);
  EXPECT_LT(rel(c.d60, 1e-3 * std::pow(10., 0.6)), 1e-12);
  EXPECT_LT(rel(c.uniformity, std::sqrt(10.)), 1e-12);
  EXPECT_LT(rel(c.curvature, std::pow(10., -0.1)), 1e-12);
  EXPECT_NEAR(g.passing(1e-3 * std::sqrt(10.)), 50., 1e-12);
  EXPECT_EQ(g.passing(0.5e-3), 0.);
  EXPECT_EQ(g.passing(20e-3), 100.);
}

// A table with a plateau: D_p is the smallest size reaching p, and the same table read from a
// CSV in mm gives the same values in m.
TEST(Grading, PlateauAndCsvUnits)
{
  const GradingCurve g({1e-3, 2e-3, 4e-3, 8e-3}, {0., 40., 40., 100.});
  EXPECT_LT(rel(g.size_at_passing(40.), 2e-3), 1e-15);
  EXPECT_LT(rel(g.size_at_passing(70.), 4e-3 * std::sqrt(2.)), 1e-12);
  const std::string path = temp_path("g.csv");
  write_file(path, "# test\nsize_mm,passing_percent\n1,0\n\n2,40\n4,40\n8,100\n");
  const GradingCurve r = GradingCurve::read_csv(path);
  for (unsigned int k = 0; k < 4; ++k)
    EXPECT_LT(rel(r.sizes()[k], g.sizes()[k]), 1e-15);
  write_file(path, "size_m,passing_percent\n0.001,0\n0.008,100\n");
  EXPECT_EQ(GradingCurve::read_csv(path).max_size(), 0.008);
}

// The shipped seed-study grading (data/gradings/seed_capping.csv, interpretation in
// docs/shapes.md) has the published Cu 16.3 and Cc 1.3 and the D50 3.3 mm of the companion
// paper, to the rounding of its 0.1 %-step table (Cu ± 0.05, Cc ± 0.01, D50 ± 0.5 %).
TEST(Grading, SeedCurveHasPublishedCoefficients)
{
  const GradingCurve        g = seed_curve();
  const CharacteristicSizes c = g.characteristic_sizes();
  EXPECT_NEAR(c.uniformity, 16.3, 0.05);
  EXPECT_NEAR(c.curvature, 1.30, 0.01);
  EXPECT_LT(rel(c.d50, 3.3e-3), 5e-3);
  EXPECT_EQ(g.max_size(), 0.019);
  EXPECT_EQ(g.min_size(), 0.075e-3);
  std::printf("seed capping: %s\n", g.summary().c_str());
}

TEST(GradingErrors, TableValidationNamesFileAndLine)
{
  const std::string path = temp_path("bad.csv");
  auto              msg  = [&](const std::string &text) {
    write_file(path, text);
    return error_of([&] { GradingCurve::read_csv(path); });
  };
  EXPECT_TRUE(contains(msg("size_mm,passing_percent\n1,0\n0.5,50\n2,100\n"),
                       "Grading '" + path + "', line 3: sieve size 0.5 mm is not larger than the previous 1 mm"));
  EXPECT_TRUE(contains(msg("size_mm,passing_percent\n1,0\n2,60\n3,50\n4,100\n"),
                       "line 4: passing 50 % is less than the 60 %"));
  EXPECT_TRUE(contains(msg("size_mm,passing_percent\n1,0\n2,120\n"), "line 3: passing 120 % is outside 0..100"));
  EXPECT_TRUE(contains(msg("size_mm,passing_percent\n1,0\n2,95\n"),
                       "line 3: the largest sieve passes 95 %; it must pass 100 %"));
  EXPECT_TRUE(contains(msg("size_mm,passing_percent\n2,100\n"), "has 1 sieves; at least 2 are needed"));
  EXPECT_TRUE(contains(msg("size_mm,passing_percent\n1,0\n2,x\n"),
                       "Grading file '" + path + "', line 3: 'x' is not a finite number"));
  EXPECT_TRUE(contains(msg("size,percent\n1,0\n2,100\n"), "line 1: expected the header 'size_mm,passing_percent'"));
  EXPECT_TRUE(contains(msg("size_mm,passing_percent\n0,0\n2,100\n"), "line 2: sieve size 0 m is not > 0"));
  EXPECT_TRUE(contains(msg("# nothing\n"), "has no header"));
  EXPECT_TRUE(contains(error_of([&] { GradingCurve::read_csv(path + ".none"); }), "Cannot open the grading file"));
  // From vectors: rows instead of lines.
  EXPECT_TRUE(contains(error_of([] { GradingCurve({2e-3, 1e-3}, {0., 100.}, "vec"); }),
                       "Grading 'vec', row 2: sieve size 1 mm is not larger"));
  // D10 finer than the smallest sieve.
  EXPECT_TRUE(contains(error_of([] { GradingCurve({1e-3, 2e-3}, {15., 100.}, "coarse").size_at_passing(10.); }),
                       "the size passing 10 % is not on the curve, which starts at 15 % (1 mm): add a finer sieve"));
}

// Scalping at 2 mm, between the 1.18 and 2.36 mm sieves: the removed mass is the passing
// interpolated there, 25.4 + 17.2 ln(2/1.18)/ln 2 = 38.49 %. Dropping rescales the rest;
// replacing keeps every sieve from 2.36 mm up unchanged and puts the fines in 2–2.36 mm.
TEST(Grading, ScalpingMassFraction)
{
  const GradingCurve g        = seed_curve();
  const double       expected = 25.4 + 17.2 * std::log(2. / 1.18) / std::log(2.);
  ScalpingParameters prm;
  prm.cutoff               = 2e-3;
  const ScalpedGrading d   = scalp(g, prm);
  EXPECT_NEAR(100. * d.report.removed_mass_fraction, expected, 1e-12);
  EXPECT_EQ(d.curve.min_size(), 2e-3);
  EXPECT_EQ(d.curve.percent_passing()[0], 0.);
  EXPECT_NEAR(d.curve.passing(4.75e-3), 100. * (58.0 - expected) / (100. - expected), 1e-12);
  EXPECT_NEAR(d.report.class_fraction_after, (42.6 - expected) / (100. - expected), 1e-12);

  prm.handling           = ScalpingHandling::replace_by_smallest_retained_class;
  const ScalpedGrading r = scalp(g, prm);
  EXPECT_NEAR(100. * r.report.removed_mass_fraction, expected, 1e-12);
  for (unsigned int k = 1; k < r.curve.n_sieves(); ++k)
    EXPECT_EQ(r.curve.percent_passing()[k], g.passing(r.curve.sizes()[k]));
  EXPECT_NEAR(r.report.class_fraction_before, (42.6 - expected) / 100., 1e-12);
  EXPECT_NEAR(r.report.class_fraction_after, 0.426, 1e-12);
  std::printf("%s\n%s\n", d.report.description().c_str(), r.report.description().c_str());

  // A pan: a curve passing 5 % at its smallest sieve loses those 5 % even without a cut-off.
  const ScalpedGrading p = scalp(GradingCurve({1e-3, 2e-3, 4e-3}, {5., 50., 100.}), {});
  EXPECT_NEAR(p.report.removed_mass_fraction, 0.05, 1e-15);
  EXPECT_NEAR(p.curve.percent_passing()[1], 100. * 45. / 95., 1e-12);
  EXPECT_TRUE(contains(error_of([&] { prm.cutoff = 0.019; scalp(g, prm); }), "is not below the largest sieve 19 mm"));
}

// The requirement: a generated specimen of ≥ 2000 grains matches the input curve
// within 2 % passing at every sieve. Stratified sampling by mass bounds the error by one
// grain's mass fraction near each sieve; checked for the seed grading scalped at 2.36 mm
// (dropped and replaced) and at 4.75 mm, five seeds each, and the count against the estimate
// (within 1 %: only the last grains' rounding and the stratification jitter differ).
TEST(Grading, GeneratedSpecimenMatchesCurveWithin2Percent)
{
  const GradingCurve g = seed_curve();
  for (const double cutoff : {2.36e-3, 4.75e-3})
    for (const ScalpingHandling h : {ScalpingHandling::drop, ScalpingHandling::replace_by_smallest_retained_class})
    {
      const GradingCurve c = scalp(g, {cutoff, h}).curve;
      const double       V = 2500. / expected_grain_count(c, 1.); // solids for 2500 grains
      for (const std::uint64_t seed : {1u, 2u, 3u, 4u, 5u})
      {
        const std::vector<double> sizes = sample_grain_sizes(c, V, seed);
        EXPECT_GE(sizes.size(), 2000u);
        EXPECT_LT(rel(double(sizes.size()), expected_grain_count(c, V)), 0.01);
        EXPECT_LT(rel(total_volume(sizes), V), 1e-3);
        const double worst = worst_passing_error(c, sizes);
        EXPECT_LT(worst, 2.) << "cut-off " << cutoff << " seed " << seed;
        if (seed == 1)
        {
          const CharacteristicSizes in = c.characteristic_sizes(),
                                    out = sieve_grains(sizes, c.sizes()).characteristic_sizes();
          std::printf("cut-off %.2f mm %-8s: %zu grains, worst passing error %.3f %%, Cu %.3f vs %.3f, Cc %.3f vs %.3f, "
                      "D50 %.3f vs %.3f mm\n",
                      1e3 * cutoff, h == ScalpingHandling::drop ? "drop" : "replace", sizes.size(), worst, out.uniformity,
                      in.uniformity, out.curvature, in.curvature, 1e3 * out.d50, 1e3 * in.d50);
          EXPECT_LT(rel(out.d50, in.d50), 0.02);
          EXPECT_NEAR(out.uniformity, in.uniformity, 0.02 * in.uniformity);
          EXPECT_NEAR(out.curvature, in.curvature, 0.02 * in.curvature);
        }
      }
    }
}

// Deterministic per seed, different across seeds; coarse first.
TEST(Grading, SamplingIsDeterministic)
{
  const GradingCurve        c = scalp(seed_curve(), {4.75e-3, ScalpingHandling::drop}).curve;
  const std::vector<double> a = sample_grain_sizes(c, 1e-3, 11), b = sample_grain_sizes(c, 1e-3, 11),
                            d = sample_grain_sizes(c, 1e-3, 12);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, d);
  EXPECT_TRUE(std::is_sorted(a.rbegin(), a.rend()));
  EXPECT_LE(a.front(), 0.019);
  EXPECT_GE(a.back(), 4.75e-3);
}

// The seed box (300 × 300 × 200 mm, porosity 0.35): the estimate says what a cut-off costs
// before anything is generated, and sampling the unscalped curve is refused with the count.
// Figures: basalt 2900 kg/m³ solids, the seed's k_n 4.82e8 N/m, 20 spheres per grain.
TEST(Grading, SpecimenEstimateAndRefusal)
{
  const GradingCurve g   = seed_curve();
  const double       box = 0.3 * 0.3 * 0.2;
  for (const double cutoff : {0., 1.18e-3, 2.36e-3, 4.75e-3})
  {
    const GradingCurve     c = scalp(g, {cutoff, ScalpingHandling::drop}).curve;
    const SpecimenEstimate e = estimate_specimen(c, box, 0.35, 20, 2900., 4.82e8, 23.8);
    EXPECT_NEAR(e.solid_volume, 0.65 * box, 1e-15);
    EXPECT_EQ(e.n_spheres, 20. * e.n_grains);
    EXPECT_LT(rel(e.critical_time_step, std::sqrt(2900. * M_PI / 6. * std::pow(c.min_size(), 3) / 4.82e8)), 1e-12);
    std::printf("cut-off %5.3f mm: %s\n", 1e3 * c.min_size(), e.summary().c_str());
  }
  const std::string msg = error_of([&] { sample_grain_sizes(g, 0.65 * box); });
  EXPECT_TRUE(contains(msg, "grains expected for 0.0117 m3 of solids down to 0.075 mm")) << msg;
  EXPECT_TRUE(contains(msg, "Scalp the grading")) << msg;
  EXPECT_TRUE(contains(error_of([&] { expected_grain_count(GradingCurve({1e-3, 2e-3}, {5., 100.}, "pan"), 1.); }),
                       "Grading 'pan' passes"));
}
