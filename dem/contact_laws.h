#ifndef interlock_dem_contact_laws_h
#define interlock_dem_contact_laws_h

#include <dem/vec3.h>

#include <algorithm>
#include <cmath>

namespace interlock::dem
{
  /**
   * Viscous damping ratio ζ of a linear spring–dashpot that gives the normal coefficient of
   * restitution e: ζ = −ln e / √(π² + ln² e). e = 1 gives ζ = 0. The dashpot coefficient is then
   * η = 2 ζ √(m* k). Exact for the undamped-spring contact that ends when the overlap vanishes.
   */
  double linear_damping_ratio(double restitution);

  /**
   * Dimensionless damping coefficient c of the Hertzian contact with Tsuji-type damping,
   * F = K δ^{3/2} + c √(m* S_n) δ̇ with tangent stiffness S_n = (3/2) K δ^{1/2}, such that the
   * normal coefficient of restitution is e. For this law e does not depend on impact speed
   * (Tsuji, Tanaka & Ishida 1992, Powder Technol. 71:239–250) but the map c(e) has no closed form:
   * it is found once by integrating the dimensionless contact to 1e-10 and bisecting.
   */
  double hertz_damping_coefficient(double restitution);

  /**
   * What a contact law tells the common contact kernel for one overlap: the elastic normal
   * force (N, repulsive positive), the normal tangent stiffness (N/m, for the dashpot and the
   * time step), the tangential stiffness (N/m) and the elastic normal energy (J).
   */
  struct NormalResponse
  {
    double force;
    double tangent_stiffness;
    double tangential_stiffness;
  };

  /**
   * The PFC linear contact model: normal spring k_n, tangential spring k_t, Coulomb friction μ;
   * viscous dashpots with coefficient η = c √(m* k) (c = 2ζ from the restitution coefficient).
   * Units: N/m for stiffnesses. The seed study's Table 1 gives k_n, k_s, μ for capping and walls.
   */
  struct LinearSpring
  {
    double normal_stiffness     = 0.;
    double tangential_stiffness = 0.;
    double friction             = 0.;
    double damping              = 0.; ///< c = 2ζ, dimensionless

    NormalResponse normal(const double overlap, const double /*effective_radius*/) const
    {
      return {normal_stiffness * overlap, normal_stiffness, tangential_stiffness};
    }

    double normal_energy(const double overlap, const double /*effective_radius*/) const
    {
      return 0.5 * normal_stiffness * overlap * overlap;
    }
  };

  /**
   * Hertz normal force with Mindlin no-slip tangential stiffness (Johnson, Contact Mechanics,
   * 1985, §4 and §7): F_n = (4/3) E* √R* δ^{3/2}, k_t = 8 G* √(R* δ), Coulomb friction μ, and
   * Tsuji-type damping with coefficient c (see hertz_damping_coefficient()).
   * E* = 1/((1−ν₁²)/E₁ + (1−ν₂²)/E₂), G* = 1/(2(2−ν₁)(1+ν₁)/E₁ + 2(2−ν₂)(1+ν₂)/E₂) in Pa.
   */
  struct HertzMindlin
  {
    double effective_young = 0.;
    double effective_shear = 0.;
    double friction        = 0.;
    double damping         = 0.; ///< c, dimensionless

    NormalResponse normal(const double overlap, const double effective_radius) const
    {
      const double a = std::sqrt(effective_radius * overlap); // contact radius (m)
      return {(4. / 3.) * effective_young * a * overlap,
              2. * effective_young * a,
              8. * effective_shear * a};
    }

    double normal_energy(const double overlap, const double effective_radius) const
    {
      return (8. / 15.) * effective_young * std::sqrt(effective_radius) * std::pow(overlap, 2.5);
    }
  };

  /** Elastic constants of one material (Pa, –), for the Hertz–Mindlin pair constants. */
  struct ElasticMaterial
  {
    double young   = 0.; ///< 0 marks a rigid body (walls)
    double poisson = 0.;
  };

  /** E* of two materials (a rigid partner, young = 0, contributes nothing). */
  double effective_young_modulus(const ElasticMaterial &a, const ElasticMaterial &b);
  /** G* of two materials (a rigid partner, young = 0, contributes nothing). */
  double effective_shear_modulus(const ElasticMaterial &a, const ElasticMaterial &b);

  /** Energies dissipated in contacts during one step, summed over contacts (J). */
  struct ContactDissipation
  {
    double friction = 0.;
    double viscous  = 0.;
  };

  /**
   * The contact kernel shared by all laws and by sphere–sphere and sphere–wall contacts.
   *
   * @param normal        unit normal from body A to body B
   * @param overlap       δ > 0 (m)
   * @param r_eff, m_eff  effective radius (m) and mass (kg)
   * @param v_contact     velocity of B's contact point relative to A's (m/s)
   * @param tangential_displacement  history ξ (m), updated in place: rotated onto the current
   *                      tangent plane, incremented by v_t Δt and capped at the Coulomb limit
   * @return force on A (N); B receives the opposite.
   */
  template <typename Law>
  inline Vec3 contact_force(const Law &law, const Vec3 &normal, const double overlap,
                            const double r_eff, const double m_eff, const Vec3 &v_contact,
                            const double dt, Vec3 &tangential_displacement,
                            ContactDissipation &dissipation)
  {
    const NormalResponse response = law.normal(overlap, r_eff);

    const double approach_rate = -dot(v_contact, normal);
    const bool   damped        = law.damping > 0.;
    const double eta_n = damped ? law.damping * std::sqrt(m_eff * response.tangent_stiffness) : 0.;
    const double normal_force  = response.force + eta_n * approach_rate;

    // Tangential relative velocity and the spring history, rotated rigidly onto the new tangent
    // plane (magnitude kept, so the rotation stores or releases no energy).
    const Vec3   v_t = v_contact + approach_rate * normal;
    Vec3        &xi  = tangential_displacement;
    const double xi_old_sq = norm_square(xi);
    if (xi_old_sq > 0.)
    {
      xi -= dot(xi, normal) * normal;
      const double xi_new_sq = norm_square(xi);
      if (xi_new_sq > 0.)
        xi *= std::sqrt(xi_old_sq / xi_new_sq);
    }
    xi += dt * v_t;

    const double kt    = response.tangential_stiffness;
    const double eta_t = damped ? law.damping * std::sqrt(m_eff * kt) : 0.;
    Vec3         tangential_force = kt * xi + eta_t * v_t;

    const double limit = law.friction * std::max(normal_force, 0.);
    const double ft_sq = norm_square(tangential_force);
    if (ft_sq > limit * limit)
    {
      // Gross sliding: force on the Coulomb cone, dashpot inactive, spring reset to carry it.
      // Friction dissipates the Coulomb force times the slip, |xi_trial| - |xi_new|. (Charging
      // the spring energy released, k_t(|xi_trial|^2 - |xi_new|^2)/2, instead would add a
      // spurious k_t |v_t dt|^2 / 2 per step: an O(dt) error in the balance, all of it at mu = 0.)
      const double xi_trial = norm(xi);
      tangential_force *= limit / std::sqrt(ft_sq);
      xi = (kt > 0. ? 1. / kt : 0.) * tangential_force;
      dissipation.friction += limit * std::max(0., xi_trial - norm(xi));
    }
    else
      dissipation.viscous += eta_t * norm_square(v_t) * dt;

    dissipation.viscous += eta_n * approach_rate * approach_rate * dt;

    return tangential_force - normal_force * normal;
  }
} // namespace interlock::dem

#endif
