// The PFC-style wall servo (literature.md): a platen brought onto a settled pack of spheres
// holds the target normal stress, follows a new target, and the stress reaches the base.

#include "test_helpers.h"

#include <dem/particle_io.h>

#include <deal.II/base/exceptions.h>

#include <gtest/gtest.h>

#include <cstdio>

using namespace interlock::dem;
using namespace interlock::dem::testing;

namespace
{
  /**
   * 250 spheres (r 2–3 mm, ρ 2000 kg/m³) settled under gravity in a 40 mm box; then the top
   * wall (index 5) is moved to just above the pack and servoed to @p target.
   */
  std::unique_ptr<Simulation> pack(const double target, double &weight, const double wall_restitution = 0.5)
  {
    const double k     = 1e5;
    // Frictionless walls: the base must then carry the platen's load and the weight.
    auto model =
      ContactModel::linear(linear_spring(k, k / 2, 0.3, 0.5), linear_spring(k, k / 2, 0., wall_restitution));
    SimulationSettings s = settings(4e-6, {0., 0., -9.81});
    s.local_damping      = 0.3;
    s.time_step_safety   = 0.3;
    auto       sim       = std::make_unique<Simulation>(model, s);
    const Box  box{{0., 0., 0.}, {0.04, 0.04, 0.06}};
    const auto seeds = random_spheres(box, 250, 0.002, 0.003, 7);
    weight           = 0.;
    for (std::size_t i = 0; i < seeds.size(); ++i)
    {
      sim->spheres().add(i, seeds[i].position, seeds[i].radius, 2000.);
      weight += sphere_mass(seeds[i].radius, 2000.) * 9.81;
    }
    for (const Wall &w : box_walls(box.lo, box.hi))
      sim->walls().push_back(w);
    // A marker clamped to the platen, 5 mm above it (it touches nothing): it must ride along.
    // (Radius r_min, so that it leaves the default Verlet skin unchanged.)
    sim->spheres().add(seeds.size(), {0.02, 0.02, box.hi.z + 0.005}, 0.002, 2000.);
    sim->attach_to_wall(seeds.size(), 5);
    sim->setup();
    sim->run_steps(150000); // settled under gravity
    double top = 0.;
    for (std::size_t i = 0; i < sim->spheres().size(); ++i)
      if (sim->spheres().motion[i] == SphereSet::Motion::free)
        top = std::max(top, sim->spheres().position[i].z + sim->spheres().radius[i]);
    sim->walls()[5].translate({0., 0., top + 1e-4 - sim->walls()[5].vertex(0).z});
    WallServo servo;
    servo.wall          = 5;
    servo.axis          = {0., 0., 1.};
    servo.target_stress = target;
    servo.max_speed     = 0.05;
    sim->set_servo(servo);
    return sim;
  }

  /** Mean platen stress, its range and the mean base stress over @p n samples 100 steps apart. */
  void sample(Simulation &sim, const int n, double &mean, double &lo, double &hi, double &base)
  {
    mean = base = 0.;
    lo          = 1e300;
    hi          = 0.;
    for (int k = 0; k < n; ++k)
    {
      sim.run_steps(100);
      const double sigma = sim.servo_stress(5);
      mean += sigma / n;
      lo = std::min(lo, sigma);
      hi = std::max(hi, sigma);
      base += -sim.walls()[4].force.z / sim.walls()[4].area() / n;
    }
  }
} // namespace

// 10 kPa on a settled pack: over 20,000 steps after 60,000 of loading the mean platen stress is
// within 1 % of the target, its scatter within 2 %, and the base carries the target plus the
// grains' weight per area within 2 % (frictionless walls take no share; with μ 0.3 on the
// walls this pack's base gets 9 % less, the Janssen effect). The walls' dashpots (restitution
// 0.5) answer the platen's speed at once; the servo leaves them out of its signal and gain and
// stays stable.
TEST(Servo, HoldsTheTargetNormalStress)
{
  const double target = 1e4;
  double       weight;
  auto         sim = pack(target, weight);
  auto marker_height = [&]() {
    for (std::size_t i = 0; i < sim->spheres().size(); ++i)
      if (sim->spheres().motion[i] == SphereSet::Motion::on_wall)
        return sim->spheres().position[i].z - sim->walls()[5].vertex(0).z;
    return -1.;
  };
  const double marker_before = marker_height();
  sim->run_steps(60000);
  double mean, lo, hi, base;
  sample(*sim, 200, mean, lo, hi, base);
  std::printf("servo: platen moved %.4g mm; marker clamped to it moved with it to %.2g m\n",
              1e3 * sim->walls()[5].displacement.z, std::abs(marker_height() - marker_before));
  EXPECT_LT(std::abs(marker_height() - marker_before), 1e-12); // a clamp follows a servoed wall
  const double base_expected = target + weight / sim->walls()[4].area();
  std::printf("servo: platen %.5g Pa (target %.5g), range %.5g..%.5g Pa, base %.5g Pa (expected %.5g)\n", mean,
              target, lo, hi, base, base_expected);
  EXPECT_LT(rel(mean, target), 0.01);
  EXPECT_LT((hi - lo) / target, 0.02);
  EXPECT_LT(rel(base, base_expected), 0.02);
}

// A changed target is followed: from 10 kPa to 20 kPa (mean within 1 %).
TEST(Servo, FollowsANewTarget)
{
  double weight;
  auto   sim = pack(1e4, weight);
  sim->run_steps(40000);
  WallServo servo;
  servo.wall          = 5;
  servo.target_stress = 2e4;
  servo.max_speed     = 0.05;
  sim->set_servo(servo);
  sim->run_steps(30000);
  double mean, lo, hi, base;
  sample(*sim, 100, mean, lo, hi, base);
  std::printf("servo: new target 2e4 Pa, platen %.5g Pa\n", mean);
  EXPECT_LT(rel(mean, 2e4), 0.01);
}

// A dilating and contracting specimen, as in a direct shear test: the base of the loaded pack
// moves up and down at v = V sin(ω t), V = 20 mm/s, period 20 ms (the quick shear tier's
// dilation rates and their swings), with the walls' restitution 0.3 (the shear box's). The
// platen must follow at the same speed; the PI servo (T_i = 2 ms, the shear box's default)
// then errs by the closed form of its loop, G (ė + e / T_i) = dv/dt:
//   |e| = (V / G) ω T_i / √(1 + (ω T_i)²),   G = α A / (N_c k Δt)
// (N_c platen contacts, counted at the end). Every 1-ms mean of the platen stress (the total
// force, dashpots included) is within 15 % of that amplitude and within 2 % of the target,
// over three periods (measured 1.46 % against the closed form's 1.44 % with 27 contacts), and the
// platen's travel follows the base's. A servo fed the total force, its gain divided by
// Σ(k Δt + η) to stay stable (the servo until 2026-12-24), erred by 12 % here.
TEST(Servo, FollowsADilatingSpecimenDespiteDampedContacts)
{
  const double target = 1e4, V = 0.02, P = 0.02;
  double       weight;
  auto         sim = pack(target, weight, 0.3);
  WallServo    servo;
  servo.wall          = 5;
  servo.axis          = {0., 0., 1.};
  servo.target_stress = target;
  servo.max_speed     = 0.05;
  servo.integral_time = 2e-3;
  sim->set_servo(servo);
  sim->run_steps(60000);

  const double        dt      = sim->settings().time_step;
  const std::uint64_t window  = static_cast<std::uint64_t>(std::llround(1e-3 / dt));
  const std::uint64_t n_steps = static_cast<std::uint64_t>(std::llround(3. * P / dt));
  const double        t0 = sim->time(), base0 = sim->walls()[4].vertex(0).z, platen0 = sim->walls()[5].vertex(0).z;
  double              sum = 0., worst = 0., worst_gap = 0.;
  std::uint64_t       in_window = 0;
  sim->run_steps(n_steps + 1, [&](const std::uint64_t s) {
    if (s > 0) // the forces of the last step
    {
      sum += sim->servo_stress(5);
      if (++in_window == window)
      {
        worst     = std::max(worst, std::abs(sum / window - target) / target);
        sum       = 0.;
        in_window = 0;
      }
      // The platen's travel against the base's (its follow error), in base amplitudes.
      const double base = sim->walls()[4].vertex(0).z - base0, platen = sim->walls()[5].vertex(0).z - platen0;
      worst_gap = std::max(worst_gap, std::abs(platen - base) / (V * P / M_PI));
    }
    const double t = sim->time() - t0;
    sim->walls()[4].velocity = {0., 0., V * std::sin(2. * M_PI * t / P)};
  });
  std::size_t n_c = 0;
  for (const ContactRecord &c : sim->contacts())
    n_c += c.is_wall && c.other == 5;
  const double G = servo.gain_factor * sim->walls()[5].area() / (n_c * 1e5 * dt), w = 2. * M_PI / P;
  const double closed = V / G * w * servo.integral_time / std::sqrt(1. + std::pow(w * servo.integral_time, 2)) / target;
  std::printf("servo: base moving at 20 mm/s amplitude, %g ms period: worst 1-ms mean %.3g %% off the target "
              "(closed form %.3g %% with %zu platen contacts), platen travel off the base's by %.3g of its range\n",
              1e3 * P, 100. * worst, 100. * closed, n_c, worst_gap);
  EXPECT_LT(std::abs(worst - closed), 0.15 * closed);
  EXPECT_LT(worst, 0.02);
  EXPECT_LT(worst_gap, 0.1);
}

TEST(Servo, BadSettingsAreRejected)
{
  double    weight;
  auto      sim = pack(1e4, weight);
  WallServo s;
  s.wall = 17;
  EXPECT_THROW(sim->set_servo(s), dealii::ExceptionBase);
  s.wall = 5;
  s.axis = {0., 0., 2.};
  EXPECT_THROW(sim->set_servo(s), dealii::ExceptionBase);
  s.axis        = {0., 0., 1.};
  s.gain_factor = 0.;
  EXPECT_THROW(sim->set_servo(s), dealii::ExceptionBase);
  EXPECT_THROW(sim->servo_stress(3), dealii::ExceptionBase);
}

// A wall servoed against one sphere that moves towards it at constant speed v (held to that
// velocity: no dashpot mass): to follow it the proportional servo needs the error
// σ − σ_target = v / G with G = α A / (k_n Δt), the lag of the PFC servo (1e-6 of the closed
// form); with the integral term (T_i = 100 Δt) the lag is gone (below 1e-4 of the target).
TEST(Servo, IntegralTermRemovesTheLagBehindAMovingSpecimen)
{
  const double k = 1e5, dt = 1e-6, v = 0.01, r = 0.005, target = 2e4, alpha = 0.5;
  for (const double integral_time : {0., 100. * dt})
  {
    Simulation sim(ContactModel::linear(linear_spring(k, k / 2, 0.), linear_spring(k, k / 2, 0.)), settings(dt));
    sim.walls().push_back(Wall::parallelogram({-0.05, -0.05, r}, {0.05, -0.05, r}, {-0.05, 0.05, r}, "platen"));
    sim.spheres().add(0, {0., 0., 0.}, r, 2000.);
    sim.spheres().fix(0, {0., 0., v});
    sim.setup();
    WallServo servo;
    servo.wall          = 0;
    servo.axis          = {0., 0., 1.};
    servo.target_stress = target;
    servo.area          = 1e-4;
    servo.gain_factor   = alpha;
    servo.max_speed     = 1.;
    servo.integral_time = integral_time;
    sim.set_servo(servo);
    sim.run_steps(20000);
    const double lag = sim.servo_stress(0) - target;
    std::printf("servo: T_i = %g s: sigma - target = %.6g Pa (P-only closed form %.6g Pa)\n", integral_time, lag,
                v * k * dt / (alpha * servo.area));
    EXPECT_NEAR(sim.walls()[0].velocity.z, v, 1e-9 * v);
    if (integral_time == 0.)
      EXPECT_LT(rel(lag, v * k * dt / (alpha * servo.area)), 1e-6);
    else
      EXPECT_LT(std::abs(lag) / target, 1e-4);
  }
}
