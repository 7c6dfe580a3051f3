// Dynamic verification of ElasticSolid's Newmark integration: energy conservation of the
// average-acceleration rule, P-wave arrival time and amplitude in a 1-D column, and the
// Lysmer–Kuhlemeyer absorbing bottom. Registered on 1 and 2 MPI ranks.

#include "fem_test_helpers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace interlock::fem;
using namespace interlock::fem::test;

namespace
{
  // Free vibration of a cantilevered block released from a static state under vertex
  // forces on its top; returns the largest |E_n − E_0| / E_0 over @p n_steps.
  double
  energy_drift(const double beta, const double gamma, const unsigned int n_steps, unsigned int &n_dofs)
  {
    ElasticSolidParameters p;
    p.domain.x_range   = {{0., 0.5}};
    p.domain.y_range   = {{0., 0.5}};
    // 5 × 5 × 20 cells, 2268 dofs: above ML's 2000-row direct coarse solve, so CG really
    // iterates and stops at its tolerance.
    p.domain.cell_size = 0.1;
    p.domain.layers    = {layer("block", 2., material(100.e6, 0.25, 2000.))};
    p.gravity          = 0.;
    p.face_conditions = base_fixed_faces();
    // First bending/axial periods are ~10–40 ms: 5e-4 s resolves them; higher modes are
    // not resolved, which the average-acceleration rule tolerates without energy error.
    p.time_step        = 5e-4;
    p.newmark_beta     = beta;
    p.newmark_gamma    = gamma;
    p.solver_tolerance = 1e-12;
    ElasticSolid solid(p, MPI_COMM_WORLD);
    solid.setup();
    n_dofs = solid.n_dofs();

    // Oblique forces on the top vertices (axial and bending modes), a static solve, release.
    std::vector<std::uint64_t> ids;
    std::vector<Point3>        forces;
    for (const InterfaceVertex &v : solid.boundary_vertices(boundary_id::top))
      {
        ids.push_back(v.id);
        forces.push_back({{1.e3, 0.5e3, -2.e3}});
      }
    solid.set_vertex_forces(ids, forces);
    solid.solve_static(0.);
    solid.clear_vertex_forces();

    const double e0    = solid.kinetic_energy() + solid.strain_energy();
    double       drift = 0.;
    for (unsigned int n = 0; n < n_steps; ++n)
      {
        solid.advance();
        const double e = solid.kinetic_energy() + solid.strain_energy();
        drift          = std::max(drift, std::abs(e - e0) / e0);
      }
    return drift;
  }
} // namespace

TEST(DynamicVerification, UndampedNewmarkConservesEnergy)
{
  // Average acceleration (β = 1/4, γ = 1/2) conserves ½vᵀMv + ½uᵀKu exactly for a linear
  // undamped system; what remains is the CG stop (1e-12) accumulated over 1000 steps.
  unsigned int n_dofs = 0;
  const double drift  = energy_drift(0.25, 0.5, 1000, n_dofs);
  EXPECT_LT(drift, 1e-6);
  report("fem.dynamic: undamped Newmark (1/4, 1/2), %u dofs, 1000 steps: largest relative energy "
         "change %.1e (tolerance 1e-6) -> %s\n",
         n_dofs,
         drift,
         verdict(drift < 1e-6));

  // The measure can fail: γ = 0.6 (numerical damping) loses energy within 100 steps.
  const double damped = energy_drift(0.3025, 0.6, 100, n_dofs);
  EXPECT_GT(damped, 1e-3);
  report("fem.dynamic: control, Newmark (0.3025, 0.6), 100 steps: energy change %.1e (must be > 1e-3) -> %s\n",
         damped,
         verdict(damped > 1e-3));
}

namespace
{
  struct ColumnRecord
  {
    std::vector<std::vector<double>> v_z; // per monitor point, per step (from t = 0)
    double                           dt;
    double                           final_energy, work, dissipated;
  };

  ColumnRecord
  run_column(ElasticSolidParameters p, const std::vector<double> &depths, const double end_time)
  {
    ElasticSolid solid(p, MPI_COMM_WORLD);
    solid.setup();
    std::vector<Point3> points;
    for (const double d : depths)
      points.push_back({{0.5 * p.domain.x_range[1], 0.5 * p.domain.y_range[1], -d}});
    ColumnRecord record;
    record.dt = p.time_step;
    record.v_z.assign(depths.size(), std::vector<double>(1, 0.));
    const unsigned int n_steps = static_cast<unsigned int>(std::lround(end_time / p.time_step));
    for (unsigned int n = 0; n < n_steps; ++n)
      {
        solid.advance();
        const std::vector<PointValues> values = solid.point_values(points);
        for (std::size_t k = 0; k < depths.size(); ++k)
          record.v_z[k].push_back(-values[k].velocity[2]); // downward positive
      }
    record.final_energy = solid.kinetic_energy() + solid.strain_energy();
    record.work         = solid.external_work();
    record.dissipated   = solid.dissipated_energy();
    return record;
  }
} // namespace

TEST(DynamicVerification, PulseArrivesAtLOverC)
{
  // 1-D P-wave: a half-sine pressure pulse (T = 10 ms, wavelength c T = 2.45 m = 24 cells)
  // on a 20 m column, h = 0.1 m, Δt = T/50. The velocity peak passes depth L = 10 m
  // L / c_p = 40.82 ms after it passes the surface; the surface velocity is p / (ρ c_p)
  // (the impedance of the column).
  const double T = 0.01, L = 10.;
  ElasticSolidParameters p = wave_column(20., 0.1, T);
  const Material        &m = p.domain.layers[0].material;
  const double           c = m.p_wave_speed();
  const ColumnRecord     r = run_column(p, {0., L}, T + L / c + 0.01);

  const double arrival = peak_time(r.v_z[1], r.dt) - peak_time(r.v_z[0], r.dt);
  const double error   = std::abs(arrival / (L / c) - 1.);
  // 1 %: the tolerance. Dispersion of Q1 with consistent mass at 24 cells per
  // wavelength (~+0.3 %) and the period elongation at 50 steps per pulse (~−0.1 %) are below it.
  EXPECT_LT(error, 0.01);
  const double v_peak   = *std::max_element(r.v_z[0].begin(), r.v_z[0].end());
  const double v_exact  = 100.e3 / (m.density * c);
  const double v_error  = std::abs(v_peak / v_exact - 1.);
  // 2 %: sampling the peak at Δt = T/50 (≤ 0.2 %) and the discrete impedance of the column.
  EXPECT_LT(v_error, 0.02);
  report("fem.dynamic: pulse arrival at %.0f m: %.3f ms (L/c_p %.3f ms), error %.2f %% (tolerance 1 %%) -> %s; "
         "surface velocity %.4f m/s (p/(rho c_p) %.4f m/s), error %.2f %% (tolerance 2 %%) -> %s\n",
         L,
         arrival * 1e3,
         L / c * 1e3,
         100. * error,
         verdict(error < 0.01),
         v_peak,
         v_exact,
         100. * v_error,
         verdict(v_error < 0.02));
}

namespace
{
  // Largest |v_z| at mid-depth after the incident pulse has passed, over the incident peak;
  // and the energy left in the column at the end over the work the pulse did.
  double
  bottom_reflection(const FaceCondition bottom, double &energy_left)
  {
    const double           T = 0.01, H = 10.;
    ElasticSolidParameters p = wave_column(H, 0.1, T);
    p.face_conditions[boundary_id::bottom] = bottom;
    const double       c = p.domain.layers[0].material.p_wave_speed();
    // Incident peak at mid-depth at T/2 + H/(2c); a reflection at T/2 + 3H/(2c).
    const ColumnRecord r = run_column(p, {0.5 * H}, T + 2. * H / c);
    const auto        &v = r.v_z[0];
    double             incident = 0., reflected = 0.;
    const double       passed   = T + 0.5 * H / c + 0.5 * T; // incident pulse gone by then
    for (std::size_t n = 0; n < v.size(); ++n)
      {
        double &window = (n * r.dt < passed) ? incident : reflected;
        window         = std::max(window, std::abs(v[n]));
      }
    energy_left = r.final_energy / r.work;
    return reflected / incident;
  }
} // namespace

TEST(DynamicVerification, AbsorbingBottomReflectsLessThanFivePercent)
{
  // Lysmer–Kuhlemeyer dashpots ρ c_p are exact for a plane P-wave at normal incidence in
  // the continuum; the FE column reflects only what its discretisation mismatches.
  double       absorbed_left = 0., fixed_left = 0.;
  const double absorbing = bottom_reflection(FaceCondition::absorbing, absorbed_left);
  EXPECT_LT(absorbing, 0.05);
  // The pulse's energy has left through the dashpots: 5 % in amplitude is 0.25 % in energy.
  EXPECT_LT(absorbed_left, 0.0025);
  // Control: a fixed bottom reflects the pulse whole (velocity inverted) and keeps its energy.
  const double fixed = bottom_reflection(FaceCondition::fixed, fixed_left);
  EXPECT_GT(fixed, 0.9);
  EXPECT_GT(fixed_left, 0.99);
  report("fem.dynamic: absorbing bottom reflects %.2f %% of the incident velocity peak (tolerance 5 %%), "
         "%.3f %% of the pulse's energy left in the column (tolerance 0.25 %%) -> %s; control, fixed bottom: "
         "%.1f %% reflected, %.1f %% of the energy left (must be > 90 %%, > 99 %%) -> %s\n",
         100. * absorbing,
         100. * absorbed_left,
         verdict(absorbing < 0.05 && absorbed_left < 0.0025),
         100. * fixed,
         100. * fixed_left,
         verdict(fixed > 0.9 && fixed_left > 0.99));
}

TEST(DynamicVerification, EnergyBalanceWithRayleighDampingAndDashpots)
{
  // E_n − E_0 = W − D (kinetic + strain energy, work of the loads, energy taken by Rayleigh
  // damping and the dashpots): exact for average acceleration, whatever the mesh, so it
  // checks the damping and dashpot matrices against the time integration. Two layers with
  // different α and β, absorbing far faces and base, a pulse on a footprint plus vertex
  // forces that change every step (as the coupling's will).
  ElasticSolidParameters p;
  p.domain.x_range   = {{0., 2.}};
  p.domain.y_range   = {{0., 1.}};
  p.domain.cell_size = 0.25;
  p.domain.layers    = {layer("capping", 0.5, material(80.e6, 0.35, 2000.)),
                     layer("subgrade", 1.5, material(30.e6, 0.4, 1900.))};
  p.domain.layers[0].material.rayleigh_alpha = 2.;
  p.domain.layers[1].material.rayleigh_beta  = 5e-4;
  p.face_conditions[boundary_id::x_max]      = FaceCondition::absorbing;
  p.face_conditions[boundary_id::y_max]      = FaceCondition::absorbing;
  p.face_conditions[boundary_id::bottom]     = FaceCondition::absorbing;
  p.gravity                                  = 0.;
  SurfaceLoad load;
  load.rectangle        = {{0., 0.5, 0., 0.25}};
  load.pressure         = 200.e3;
  load.history.kind     = LoadHistory::Kind::half_sine_pulse;
  load.history.duration = 0.02;
  p.surface_loads.push_back(load);
  p.time_step        = 5e-4;
  p.solver_tolerance = 1e-12;
  ElasticSolid solid(p, MPI_COMM_WORLD);
  solid.setup();

  const std::vector<InterfaceVertex> top = solid.boundary_vertices(boundary_id::top);
  double                             worst = 0.;
  for (unsigned int n = 0; n < 200; ++n)
    {
      std::vector<std::uint64_t> ids;
      std::vector<Point3>        forces;
      for (const InterfaceVertex &v : top)
        if (v.position[0] > 1.)
          {
            ids.push_back(v.id);
            forces.push_back({{0., 0., -50. * std::sin(0.05 * n) * v.position[0]}});
          }
      solid.set_vertex_forces(ids, forces);
      solid.advance();
      const double e = solid.kinetic_energy() + solid.strain_energy();
      worst          = std::max(worst, std::abs(e - (solid.external_work() - solid.dissipated_energy())));
    }
  const double W = solid.external_work(), D = solid.dissipated_energy();
  worst /= W;
  // 1e-8 of the work: CG stops at 1e-12 relative residual every step.
  EXPECT_LT(worst, 1e-8);
  EXPECT_GT(D, 0.2 * W) << "damping and dashpots must take a real part";
  report("fem.dynamic: energy balance with Rayleigh damping, dashpots, pulse and vertex forces, 200 steps: "
         "work %.4g J, dissipated %.0f %% of it, worst |E - (W - D)| %.1e of W (tolerance 1e-8) -> %s\n",
         W,
         100. * D / W,
         worst,
         verdict(worst < 1e-8));
}
