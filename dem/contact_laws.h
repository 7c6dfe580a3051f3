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
  /**
   * What the laws share besides their springs: Coulomb friction, the dashpots and two optional
   * mechanisms whose neutral value (0) leaves the plain law (the model–data loop's candidates).
   *
   * - Stress-dependent friction (asperity damage): μ(F_n) = μ (F_n / F_ref)^(−β) above the
   *   reference force F_ref, μ below it; β = `friction_decay`, F_ref = `reference_force` (N).
   * - Rolling resistance type C (elastic–perfectly plastic spring, Ai, Chen, Rotter & Ooi 2011,
   *   Powder Technol. 206:269–282): a moment on the relative rolling rotation with stiffness
   *   k_r = 2.25 k_n μ_r² R*², capped at μ_r R* F_n; μ_r = `rolling_friction`. Sphere–sphere
   *   contacts only; no rolling dashpot.
   */
  struct FrictionLaw
  {
    double friction         = 0.;
    double damping          = 0.; ///< c, dimensionless (linear: 2ζ)
    double rolling_friction = 0.; ///< μ_r, 0: no rolling resistance
    double friction_decay   = 0.; ///< β, 0: constant friction
    double reference_force  = 1.; ///< F_ref (N) of the friction decay

    /** The friction coefficient at normal force @p normal_force (N). */
    double friction_at(const double normal_force) const
    {
      if (friction_decay == 0. || normal_force <= reference_force)
        return friction;
      return friction * std::pow(normal_force / reference_force, -friction_decay);
    }
  };

  struct LinearSpring : FrictionLaw
  {
    double normal_stiffness     = 0.;
    double tangential_stiffness = 0.;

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
  struct HertzMindlin : FrictionLaw
  {
    double effective_young = 0.;
    double effective_shear = 0.;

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
   * The state a contact carries from step to step besides its spring: the dashpot force of the
   * previous step, for the energy bookkeeping. Velocity Verlet
   * applies each step's force over the half steps on both sides of it, so the energy a force
   * removes over a step is the trapezoid ½(F_prev + F_now)·v_{n+½} Δt (Potyondy & Cundall's
   * PFC energy partition does the same for slip energy). Charging F_now·v Δt instead is off by
   * O(ζ ω Δt) per collision: 1.3 % of the damping loss at 50 steps per contact.
   */
  struct ContactMemory
  {
    Vec3 dashpot_force;  ///< on A, previous step (N); only kept when the law is damped
    Vec3 rolling_moment; ///< on A (N m), the rolling spring; only kept with rolling resistance
  };

  /**
   * Rotate a contact spring @p v (tangential displacement or rolling moment) rigidly onto the
   * plane normal to @p normal, keeping its magnitude (the rotation stores or releases no
   * energy). Returns |v|² before the rotation.
   */
  inline double rotate_onto_plane(Vec3 &v, const Vec3 &normal)
  {
    const double old_sq = norm_square(v);
    if (old_sq > 0.)
    {
      v -= dot(v, normal) * normal;
      const double new_sq = norm_square(v);
      if (new_sq > 0.)
        v *= std::sqrt(old_sq / new_sq);
    }
    return old_sq;
  }

  /**
   * The contact kernel shared by all laws and by sphere–sphere and sphere–wall contacts.
   *
   * @param normal        unit normal from body A to body B
   * @param overlap       δ > 0 (m)
   * @param r_eff        effective radius (m)
   * @param inv_mass_sum 1/m_A + 1/m_B (1/kg; the effective mass is its inverse, needed only by
   *                     damped laws, so it is computed only for them)
   * @param v_contact     velocity of B's contact point relative to A's (m/s)
   * @param tangential_displacement  history ξ (m), updated in place: rotated onto the current
   *                      tangent plane, incremented by v_t Δt and capped at the Coulomb limit
   * @param memory        previous dashpot and tangential forces, updated in place
   * @return force on A (N); B receives the opposite.
   */
  template <typename Law>
  inline Vec3 contact_force(const Law &law, const Vec3 &normal, const double overlap,
                            const double r_eff, const double inv_mass_sum, const Vec3 &v_contact,
                            const double dt, Vec3 &tangential_displacement, ContactMemory &memory,
                            ContactDissipation &dissipation)
  {
    const NormalResponse response = law.normal(overlap, r_eff);

    const double approach_rate = -dot(v_contact, normal);
    const bool   damped        = law.damping > 0.;
    const double m_eff = damped && inv_mass_sum > 0. ? 1. / inv_mass_sum : 0.;
    const double eta_n = damped ? law.damping * std::sqrt(m_eff * response.tangent_stiffness) : 0.;
    const double normal_force  = response.force + eta_n * approach_rate;

    // Tangential relative velocity and the spring history, rotated rigidly onto the new tangent
    // plane (magnitude kept, so the rotation stores or releases no energy).
    const Vec3   v_t = v_contact + approach_rate * normal;
    Vec3        &xi  = tangential_displacement;
    const double xi_old_sq = rotate_onto_plane(xi, normal);
    xi += dt * v_t;

    const double kt    = response.tangential_stiffness;
    const double eta_t = damped ? law.damping * std::sqrt(m_eff * kt) : 0.;
    Vec3         spring_force = kt * xi; // on A: spring, or slider when sliding
    Vec3         tangential_dashpot;     // on A; stays zero for undamped laws (no flops)
    if (damped)
      tangential_dashpot = eta_t * v_t;

    const double limit    = law.friction_at(std::max(normal_force, 0.)) * std::max(normal_force, 0.);
    const Vec3   trial    = spring_force + tangential_dashpot;
    const double trial_sq = norm_square(trial);
    if (trial_sq > limit * limit)
    {
      // Gross sliding: force on the Coulomb cone, dashpot inactive, spring reset to carry it.
      // Friction dissipates the work of the tangential force over the step (trapezoid of the
      // spring force before, k_t ξ_rotated, and the slider force now) less the change of the
      // spring energy — the Coulomb force times the slip, whatever mix of spring and dashpot
      // pushed the contact over the cone. While sticking the same expression is exactly zero.
      const Vec3 spring_before = spring_force - (kt * dt) * v_t;
      spring_force             = (limit / std::sqrt(trial_sq)) * trial;
      xi                       = (kt > 0. ? 1. / kt : 0.) * spring_force;
      tangential_dashpot       = {};
      dissipation.friction += 0.5 * dot(spring_before + spring_force, v_t) * dt -
                              0.5 * kt * (norm_square(xi) - xi_old_sq);
    }
    if (damped)
    {
      const Vec3 dashpot = (-eta_n * approach_rate) * normal + tangential_dashpot; // on A
      dissipation.viscous += 0.5 * dot(memory.dashpot_force + dashpot, v_contact) * dt;
      memory.dashpot_force = dashpot;
    }

    const Vec3 tangential_force = spring_force + tangential_dashpot;
    return tangential_force - normal_force * normal;
  }

  /**
   * The rolling-resistance moment on A of a contact (type C, see FrictionLaw), updated in
   * @p memory: the spring is rotated rigidly onto the current tangent plane, loaded by the
   * relative rolling rotation (ω_A − ω_B)_t Δt and capped at μ_r R* F_n; the work of the capped
   * moment less the change of the spring energy is booked as friction. B receives −M.
   *
   * @param omega_relative ω_A − ω_B (rad/s)
   */
  template <typename Law>
  inline Vec3 rolling_moment(const Law &law, const Vec3 &normal, const double overlap, const double r_eff,
                             const Vec3 &omega_relative, const double dt, ContactMemory &memory,
                             ContactDissipation &dissipation)
  {
    const NormalResponse response = law.normal(overlap, r_eff);
    const double         mu_r     = law.rolling_friction;
    const double         k_r      = 2.25 * response.tangent_stiffness * mu_r * mu_r * r_eff * r_eff;
    const Vec3           w_r      = omega_relative - dot(omega_relative, normal) * normal;
    Vec3                &m        = memory.rolling_moment;
    const double         m_old_sq = rotate_onto_plane(m, normal);
    const Vec3           m_before = m;
    m -= (k_r * dt) * w_r;
    const double limit = mu_r * r_eff * std::max(response.force, 0.);
    const double m_sq  = norm_square(m);
    if (m_sq > limit * limit)
    {
      m = (limit / std::sqrt(m_sq)) * m;
      dissipation.friction += -0.5 * dot(m_before + m, w_r) * dt - 0.5 * (norm_square(m) - m_old_sq) / k_r;
    }
    return m;
  }

  /** Elastic energy of a rolling spring carrying moment @p moment (J). */
  template <typename Law>
  inline double rolling_energy(const Law &law, const Vec3 &moment, const double overlap, const double r_eff)
  {
    if (law.rolling_friction <= 0.)
      return 0.;
    const double k_r = 2.25 * law.normal(overlap, r_eff).tangent_stiffness * law.rolling_friction *
                       law.rolling_friction * r_eff * r_eff;
    return 0.5 * norm_square(moment) / k_r;
  }

  /**
   * A contact that has just opened: the last step's dashpot force still acted over the first
   * half of this step (velocity Verlet), so its share of the dissipation is booked here.
   */
  inline void close_contact(ContactMemory &memory, const Vec3 &v_contact, const double dt,
                            ContactDissipation &dissipation)
  {
    dissipation.viscous += 0.5 * dot(memory.dashpot_force, v_contact) * dt;
    memory = {};
  }
} // namespace interlock::dem

#endif
