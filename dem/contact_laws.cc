#include <dem/contact_laws.h>

#include <deal.II/base/exceptions.h>

#include <map>
#include <mutex>

namespace interlock::dem
{
  double linear_damping_ratio(const double restitution)
  {
    AssertThrow(restitution > 0. && restitution <= 1.,
                dealii::ExcMessage("Restitution coefficient must lie in (0, 1], got " +
                                   std::to_string(restitution) + "."));
    if (restitution == 1.)
      return 0.;
    const double l = std::log(restitution);
    return -l / std::sqrt(M_PI * M_PI + l * l);
  }

  namespace
  {
    /**
     * Rebound speed of the dimensionless Hertz–Tsuji contact x'' = −x^{3/2} − c √(3/2) x^{1/4} x'
     * from x = 0, x' = 1 (m* = K = v₀ = 1; e is scale-free for this law). Classical RK4 with a
     * step of 1/20000 of the elastic contact time (3.2180 in these units), and the exit
     * crossing located by linear interpolation: e to ~1e-9.
     */
    double hertz_tsuji_restitution(const double c)
    {
      const double h = 3.2180 / 20000.;
      const double s = c * std::sqrt(1.5);
      auto accel     = [s](const double x, const double v) {
        const double xp = std::max(x, 0.);
        return -xp * std::sqrt(xp) - s * std::sqrt(std::sqrt(xp)) * v;
      };
      double x = 0., v = 1.;
      for (int step = 0; step < 10'000'000; ++step)
      {
        const double k1x = v, k1v = accel(x, v);
        const double k2x = v + 0.5 * h * k1v, k2v = accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
        const double k3x = v + 0.5 * h * k2v, k3v = accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
        const double k4x = v + h * k3v, k4v = accel(x + h * k3x, v + h * k3v);
        const double x_new = x + h / 6. * (k1x + 2. * k2x + 2. * k3x + k4x);
        const double v_new = v + h / 6. * (k1v + 2. * k2v + 2. * k3v + k4v);
        if (step > 0 && x_new <= 0.)
        {
          const double w = x / (x - x_new); // fraction of the step to the crossing
          return -(v + w * (v_new - v));
        }
        x = x_new;
        v = v_new;
      }
      return 0.; // fully damped: never leaves
    }
  } // namespace

  double hertz_damping_coefficient(const double restitution)
  {
    AssertThrow(restitution > 0. && restitution <= 1.,
                dealii::ExcMessage("Restitution coefficient must lie in (0, 1], got " +
                                   std::to_string(restitution) + "."));
    if (restitution == 1.)
      return 0.;

    // Setup code: cache per value, since tests and scenarios ask for the same e repeatedly.
    static std::mutex                 mutex;
    static std::map<double, double>   cache;
    const std::lock_guard<std::mutex> lock(mutex);
    if (const auto it = cache.find(restitution); it != cache.end())
      return it->second;

    // e(c) falls monotonically from 1 at c = 0; bracket, then bisect.
    double lo = 0., hi = 1.;
    while (hertz_tsuji_restitution(hi) > restitution)
      hi *= 2.;
    for (int it = 0; it < 60 && hi - lo > 1e-12 * hi; ++it)
    {
      const double mid = 0.5 * (lo + hi);
      (hertz_tsuji_restitution(mid) > restitution ? lo : hi) = mid;
    }
    const double c = 0.5 * (lo + hi);
    cache[restitution] = c;
    return c;
  }

  double effective_young_modulus(const ElasticMaterial &a, const ElasticMaterial &b)
  {
    double compliance = 0.;
    for (const ElasticMaterial *m : {&a, &b})
      if (m->young > 0.)
        compliance += (1. - m->poisson * m->poisson) / m->young;
    AssertThrow(compliance > 0., dealii::ExcMessage("Two rigid bodies cannot form a Hertz contact."));
    return 1. / compliance;
  }

  double effective_shear_modulus(const ElasticMaterial &a, const ElasticMaterial &b)
  {
    double compliance = 0.;
    for (const ElasticMaterial *m : {&a, &b})
      if (m->young > 0.)
        compliance += 2. * (2. - m->poisson) * (1. + m->poisson) / m->young;
    AssertThrow(compliance > 0., dealii::ExcMessage("Two rigid bodies cannot form a Hertz contact."));
    return 1. / compliance;
  }
} // namespace interlock::dem
