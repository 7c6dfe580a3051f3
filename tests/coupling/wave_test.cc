// A 1-D wave through the DEM–FE interface (verification.md, "1-D wave through a DEM–FE
// interface"): an FE bar (E = 100 MPa, ρ = 2000 kg/m³, A = a², a = 10 mm, lumped mass,
// h = 50 mm) on a chain of spheres (m = 2e-3 kg, spacing a, k_n = 1e6 N/m: the same impedance
// Z = √(k m) = A √(E ρ) = 44.72 N·s/m). A smooth compressive pulse (haversine, 4 ms: a
// wavelength of 18 h) runs down the bar into the chain; the stress at mid-bar shows the
// incident pulse and, later, the reflection R = (Z₂ − Z₁)/(Z₁ + Z₂): 0 matched, 0.172 with
// k × 2, 1/3 with k × 4. How R depends on h, Δt_F and the pulse's shape is in docs/coupling.md.

#include <coupling/coupled_scenario.h>
#include <fem/elastic_solid.h>

#include "../fem/fem_test_helpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

using namespace interlock;
using namespace interlock::fem::test;

namespace
{
  // The reflection coefficient by a matched filter. The incident pulse s(t) is the mid-bar
  // stress of the coupled run over [t0, t1]; the reflected wave is the difference d(t) to the
  // reference (the bar continued by FE) after t1. Over delays τ of whole FE steps within 20 %
  // of the travel time @p delay (mid-bar to the interface and back), R(τ) = <d, s_τ> /
  // <s_τ, s_τ> with s_τ(t) = s(t − τ); the τ that best explains d (largest |<d, s_τ>| / |s_τ|)
  // gives R. This measures the pulse that comes back, not the FE's high-frequency ringing.
  // Also returns the incident peak (most compressive stress) through @p peak.
  double matched_reflection(const coupling::CoupledResult &r, const std::vector<double> &reference, const double t0,
                            const double t1, const double delay, double &peak)
  {
    const std::size_t n = std::min(r.monitor_times.size(), reference.size());
    std::vector<double> incident(n, 0.), difference(n, 0.);
    peak = 0.;
    for (std::size_t i = 0; i < n; ++i)
    {
      const double t     = r.monitor_times[i];
      const double sigma = r.monitor_sigma_zz[i][0];
      if (t >= t0 && t <= t1)
      {
        incident[i] = sigma;
        peak        = std::min(peak, sigma);
      }
      if (t > t1)
        difference[i] = sigma - reference[i];
    }
    const double dt = r.monitor_times[1] - r.monitor_times[0];
    double       best = 0., coefficient = 0.;
    for (auto shift = static_cast<std::size_t>(0.8 * delay / dt); shift < std::min(n, static_cast<std::size_t>(1.2 * delay / dt));
         ++shift)
    {
      double ds = 0., ss = 0.;
      for (std::size_t i = shift; i < n; ++i)
      {
        ds += difference[i] * incident[i - shift];
        ss += incident[i - shift] * incident[i - shift];
      }
      if (ss > 0. && std::abs(ds) / std::sqrt(ss) > best)
      {
        best        = std::abs(ds) / std::sqrt(ss);
        coefficient = ds / ss;
      }
    }
    return coefficient;
  }

  double reflection(const double stiffness_factor, const std::string &name)
  {
    const double a = 0.01, bar = 1.5, chain = 2.;
    coupling::CoupledParameters p;
    fem::ElasticSolidParameters &s = p.solid;
    s.domain.x_range   = {{0., a}};
    s.domain.y_range   = {{0., a}};
    const double h = 0.05;
    s.domain.cell_size = h;
    s.domain.layers    = {layer("bar", bar, material(100e6, 0., 2000.), static_cast<unsigned int>(std::lround(bar / h))), layer("chain", chain, material(100e6, 0., 2000.), 1)};
    s.domain.dem_zone  = fem::Box3{{{0., 0., -bar - chain}}, {{a, a, -bar}}};
    s.gravity          = 0.;
    s.lumped_mass      = true;
    fem::SurfaceLoad load;
    load.rectangle        = {{0., a, 0., a}};
    load.pressure         = 10e3;
    load.history.kind     = fem::LoadHistory::Kind::haversine_pulse;
    load.history.duration = 4e-3;
    s.surface_loads       = {load};
    // Δt_F = 2.5e-5 s: R is converged in Δt_F there (matched 1.79 %; 1.76 % at 5e-5 s, 1.80 %
    // at 1.25e-5 s).
    s.time_step           = 2.5e-5;
    // The chain: spheres of r = a/2 and m = 2e-3 kg, no friction, no damping.
    p.sphere_radius        = 0.5 * a;
    p.density              = 2e-3 / (4. / 3. * M_PI * std::pow(0.5 * a, 3));
    p.normal_stiffness     = stiffness_factor * 1e6;
    p.tangential_stiffness = 0.;
    p.friction             = 0.;
    p.restitution          = 1.;
    p.local_damping        = 0.;
    p.end_time             = 0.015;
    p.output_directory     = "coupled_wave_" + name;
    p.monitor_points       = {{{0.5 * a, 0.5 * a, -0.75}}};
    std::ostringstream            log;
    const coupling::CoupledResult r = coupling::run_coupled_scenario(p, MPI_COMM_WORLD, "", log);
    // c = 223.6 m/s: the incident pulse passes mid-bar over 3.4-7.4 ms, the reflection from
    // the interface over 10.1-14.1 ms; the echo from the chain's far end and from the free
    // top arrive after 16 ms.
    // The reference: the chain's length as FE of the bar's material, no DEM zone.
    fem::ElasticSolidParameters continued = s;
    continued.domain.dem_zone.reset();
    continued.domain.layers[1].n_cells = static_cast<unsigned int>(std::lround(chain / h));
    fem::ElasticSolid reference(continued, MPI_COMM_WORLD);
    reference.setup();
    std::vector<double> sigma{0.};
    while (sigma.size() < r.monitor_times.size())
    {
      reference.advance();
      sigma.push_back(reference.point_values(p.monitor_points)[0].stress[2]);
    }
    double       incident = 0.;
    const double R        = matched_reflection(r, sigma, 2e-3, 8.5e-3, bar / std::sqrt(100e6 / 2000.), incident);
    report("coupling.wave: k x %g: incident %.4g kPa, R = %.4f (N = %u)\n", stiffness_factor, 1e-3 * incident, R,
           r.sub_steps);
    EXPECT_LT(incident, -0.95 * load.pressure); // the pulse arrives whole
    return R;
  }
} // namespace

TEST(CoupledWave, MatchedImpedancesReflectLittle)
{
  // Required: < 2 % (verification.md); measured 1.79 %. Most of it is the junction's face: the
  // chain's contact at the face centre splits onto two diagonal vertices of the bar's end face
  // (the face's two triangles), which warps it. On finer meshes that grows (2.03 % at
  // h = 25 mm, 2.75 % at 12.5 mm); spread over the four vertices R is 1.14 / 0.79 / 0.68 %
  // (docs/coupling.md).
  const double r = reflection(1., "k1");
  EXPECT_LT(std::abs(r), 0.02);
  report("coupling.wave: matched: |R| = %.4f (< 0.02) -> %s\n", std::abs(r), verdict(std::abs(r) < 0.02));
}

TEST(CoupledWave, StifferChainsReflectAsTheImpedancesSay)
{
  const double z1 = std::sqrt(1e6 * 2e-3);
  for (const double factor : {2., 4.})
  {
    const double z2 = std::sqrt(factor * 1e6 * 2e-3), expected = (z2 - z1) / (z1 + z2);
    const double r  = reflection(factor, "k" + std::to_string(static_cast<int>(factor)));
    EXPECT_NEAR(r, expected, 0.05 * expected) << "k x " << factor;
    report("coupling.wave: k x %g: R = %.4f vs (Z2 - Z1)/(Z1 + Z2) = %.4f: %.1f %% (< 5 %%) -> %s\n", factor, r, expected,
           100. * std::abs(r - expected) / expected, verdict(std::abs(r - expected) < 0.05 * expected));
  }
}
