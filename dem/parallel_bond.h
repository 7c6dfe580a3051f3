#ifndef interlock_dem_parallel_bond_h
#define interlock_dem_parallel_bond_h

#include <dem/vec3.h>

#include <cmath>
#include <cstdint>
#include <limits>

namespace interlock::dem
{
  /**
   * Parameters of a bond between two spheres: the parallel bond of Potyondy & Cundall (2004,
   * Int. J. Rock Mech. Min. Sci. 41:1329–1364, doi 10.1016/j.ijrmms.2004.09.011), optionally
   * with a contact bond (PFC's point bond) in parallel.
   *
   * The parallel bond is a disc of radius R̄ = λ̄ min(R_A, R_B) (area A = π R̄², I = π R̄⁴/4,
   * J = π R̄⁴/2) of springs with normal and shear stiffness per area k̄_n, k̄_s (Pa/m) between the
   * spheres. It carries a normal force, a shear force, a twisting and a bending moment, with
   * axial stiffness k̄_n A, shear stiffness k̄_s A, twisting stiffness k̄_s J and bending
   * stiffness k̄_n I. Its largest tensile and shear stresses
   *   σ̄ = F̄_n/A + β̄ |M̄_b| R̄/I,   τ̄ = |F̄_s|/A + β̄ |M̄_t| R̄/J   (F̄_n > 0 in tension)
   * break it when they reach the tensile or the shear strength.
   *
   * The contact bond is a point spring pair k_n, k_s (N/m) that transmits force (no moment) and
   * breaks when its tensile normal force or its shear force reaches its strength (N).
   *
   * While either part holds, the pair has no ordinary contact; when both have broken, the two
   * spheres interact through the contact law like any other pair.
   */
  struct ParallelBond
  {
    double radius_multiplier   = 1.;  ///< λ̄ > 0
    double normal_stiffness    = 0.;  ///< k̄_n, Pa/m
    double shear_stiffness     = 0.;  ///< k̄_s, Pa/m
    double tensile_strength    = std::numeric_limits<double>::infinity(); ///< σ̄_c, Pa
    double shear_strength      = std::numeric_limits<double>::infinity(); ///< τ̄_c, Pa
    double moment_contribution = 1.;  ///< β̄ in [0, 1]: share of the moments in the stresses

    double contact_normal_stiffness = 0.; ///< N/m; 0 with 0 shear stiffness: no contact bond
    double contact_shear_stiffness  = 0.; ///< N/m
    double contact_normal_strength  = std::numeric_limits<double>::infinity(); ///< N, tension
    double contact_shear_strength   = std::numeric_limits<double>::infinity(); ///< N

    bool has_parallel_bond() const { return normal_stiffness > 0. || shear_stiffness > 0.; }
    bool has_contact_bond() const { return contact_normal_stiffness > 0. || contact_shear_stiffness > 0.; }
  };

  /** The cross-section of a parallel bond between spheres of radii @p ra, @p rb (m). */
  struct BondSection
  {
    double radius, area, inertia, polar; ///< R̄ (m), A (m²), I (m⁴), J (m⁴)

    static BondSection of(const double radius_multiplier, const double ra, const double rb)
    {
      const double r  = radius_multiplier * std::min(ra, rb);
      const double r2 = r * r;
      return {r, M_PI * r2, 0.25 * M_PI * r2 * r2, 0.5 * M_PI * r2 * r2};
    }
  };

  /** What a bond holds: bit flags of its intact parts. */
  enum BondIntact : std::uint8_t
  {
    parallel_intact = 1,
    contact_intact  = 2
  };

  /**
   * The state a bond carries between steps. The normal forces follow from the stretch
   * d − d₀ directly (the sum of PFC's normal increments, without its drift); the shear forces
   * and moments are incremental, rotated rigidly onto the current bond plane each step.
   * All vectors act on sphere A (B gets the reactions).
   */
  struct BondState
  {
    Vec3   shear_force;         ///< parallel bond, N
    Vec3   bending_moment;      ///< parallel bond, N m
    double twisting_moment = 0.; ///< parallel bond, about the normal n (A → B), N m
    Vec3   contact_shear_force; ///< contact bond, N
  };

  /** Force and moments of one bond this step, on A and on B (for the per-sphere gather). */
  struct BondLoad
  {
    Vec3 force_on_a;  ///< N; B receives −force_on_a
    Vec3 torque_on_a; ///< N m, about A's centre
    Vec3 torque_on_b; ///< N m, about B's centre
  };

  /** Stresses of a parallel bond against its strengths, and its forces (for output). */
  struct BondStress
  {
    double normal_force;  ///< N, tension positive (both parts)
    double shear_force;   ///< N, magnitude (both parts)
    double tensile_stress, shear_stress; ///< σ̄, τ̄ of the parallel bond (Pa)
  };

  /** Rotate @p v rigidly onto the plane normal to the unit @p n, keeping its length. */
  inline void rotate_onto_plane(Vec3 &v, const Vec3 &n)
  {
    const double old_sq = norm_square(v);
    if (old_sq == 0.)
      return;
    v -= dot(v, n) * n;
    const double new_sq = norm_square(v);
    if (new_sq > 0.)
      v *= std::sqrt(old_sq / new_sq);
  }

  /**
   * σ̄ and τ̄ of a parallel bond with section @p s, state @p state and normal force @p fn (N,
   * tension positive), with moment share @p beta.
   */
  inline void parallel_bond_stresses(const BondSection &s, const BondState &state, const double fn,
                                     const double beta, double &sigma, double &tau)
  {
    sigma = fn / s.area + beta * norm(state.bending_moment) * s.radius / s.inertia;
    tau   = norm(state.shear_force) / s.area + beta * std::abs(state.twisting_moment) * s.radius / s.polar;
  }

  /** Elastic energy of the parallel-bond part (J): ½ F²/k for each of its forces and moments. */
  inline double parallel_part_energy(const ParallelBond &law, const BondSection &s,
                                     const BondState &state, const double stretch)
  {
    double e = 0.;
    if (law.normal_stiffness > 0.)
      e += 0.5 * law.normal_stiffness * s.area * stretch * stretch +
           0.5 * norm_square(state.bending_moment) / (law.normal_stiffness * s.inertia);
    if (law.shear_stiffness > 0.)
      e += 0.5 * norm_square(state.shear_force) / (law.shear_stiffness * s.area) +
           0.5 * state.twisting_moment * state.twisting_moment / (law.shear_stiffness * s.polar);
    return e;
  }

  /** Elastic energy of the contact-bond part (J). */
  inline double contact_part_energy(const ParallelBond &law, const BondState &state, const double stretch)
  {
    double e = 0.;
    if (law.contact_normal_stiffness > 0.)
      e += 0.5 * law.contact_normal_stiffness * stretch * stretch;
    if (law.contact_shear_stiffness > 0.)
      e += 0.5 * norm_square(state.contact_shear_force) / law.contact_shear_stiffness;
    return e;
  }

  /** Elastic energy held by a bond's intact parts (J). */
  inline double bond_energy(const ParallelBond &law, const BondSection &s, const BondState &state,
                            const double stretch, const std::uint8_t intact)
  {
    return ((intact & parallel_intact) ? parallel_part_energy(law, s, state, stretch) : 0.) +
           ((intact & contact_intact) ? contact_part_energy(law, state, stretch) : 0.);
  }

  /**
   * Advance one bond by a step and return its load.
   *
   * @param dx      x_B − x_A (m), now
   * @param ra, rb  sphere radii (m); the bond acts at the point that splits the centre distance
   *                d in the ratio R_A : R_B (the contact point of touching spheres)
   * @param v_rel   v_B − v_A (m/s) and @p omega_a, @p omega_b the spins (rad/s) over the step
   *                just taken (the half-step values of velocity Verlet), so that v Δt and ω Δt
   *                are exactly this step's displacement and rotation increments
   * @param rest_length  d₀, the centre distance at bonding (m)
   * @param increment    false at setup: evaluate the forces without advancing the history
   * @param intact  BondIntact flags, updated when a part breaks
   * @param released  increased by the elastic energy of parts that broke (J)
   * @return the load of the intact parts after this step (zero once both have broken)
   */
  inline BondLoad bond_load(const ParallelBond &law, const BondSection &s, const Vec3 &dx,
                            const double ra, const double rb, const Vec3 &v_rel, const Vec3 &omega_a,
                            const Vec3 &omega_b, const double rest_length, const double dt,
                            const bool increment, BondState &state, std::uint8_t &intact,
                            double &released)
  {
    const double d  = norm(dx);
    const Vec3   n  = (1. / d) * dx;
    const double la = d * ra / (ra + rb), lb = d - la;
    const double stretch = d - rest_length;

    if (increment)
    {
      // Relative motion at the bond point over the step: shear displacement and rotations.
      const Vec3   v_c   = v_rel - cross(la * omega_a + lb * omega_b, n);
      const Vec3   du_s  = dt * (v_c - dot(v_c, n) * n);
      const Vec3   dth   = dt * (omega_b - omega_a);
      const double dth_t = dot(dth, n);
      const Vec3   dth_b = dth - dth_t * n;
      if (intact & parallel_intact)
      {
        rotate_onto_plane(state.shear_force, n);
        rotate_onto_plane(state.bending_moment, n);
        state.shear_force += (law.shear_stiffness * s.area) * du_s;
        state.twisting_moment += law.shear_stiffness * s.polar * dth_t;
        state.bending_moment += (law.normal_stiffness * s.inertia) * dth_b;
      }
      if (intact & contact_intact)
      {
        rotate_onto_plane(state.contact_shear_force, n);
        state.contact_shear_force += law.contact_shear_stiffness * du_s;
      }
    }

    double fn_parallel = 0., fn_contact = 0.;
    if (intact & parallel_intact)
    {
      fn_parallel = law.normal_stiffness * s.area * stretch;
      double sigma, tau;
      parallel_bond_stresses(s, state, fn_parallel, law.moment_contribution, sigma, tau);
      if (sigma >= law.tensile_strength || tau >= law.shear_strength)
      {
        released += parallel_part_energy(law, s, state, stretch);
        intact &= ~parallel_intact;
        fn_parallel = 0.;
        state.shear_force = state.bending_moment = Vec3{};
        state.twisting_moment = 0.;
      }
    }
    if (intact & contact_intact)
    {
      fn_contact = law.contact_normal_stiffness * stretch;
      if (fn_contact >= law.contact_normal_strength ||
          norm(state.contact_shear_force) >= law.contact_shear_strength)
      {
        released += contact_part_energy(law, state, stretch);
        intact &= ~contact_intact;
        fn_contact                = 0.;
        state.contact_shear_force = Vec3{};
      }
    }

    const Vec3 shear  = state.shear_force + state.contact_shear_force;
    const Vec3 moment = state.twisting_moment * n + state.bending_moment;
    const Vec3 arm    = cross(n, shear);
    return {(fn_parallel + fn_contact) * n + shear, la * arm + moment, lb * arm - moment};
  }

} // namespace interlock::dem

#endif
