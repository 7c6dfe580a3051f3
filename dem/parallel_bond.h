#ifndef interlock_dem_parallel_bond_h
#define interlock_dem_parallel_bond_h

#include <dem/vec3.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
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
   *
   * Optionally the normal forces of both parts soften in tension (an extension of ours, not of
   * Potyondy & Cundall): F_n = k δ / (1 + δ/(ε_r d₀)) for a stretch δ > 0 of a bond of rest
   * length d₀, linear in compression. The hyperbola gives the concave load–strain curve of a
   * polymer geogrid rib with two parameters, the initial stiffness k and the softening strain
   * ε_r (the secant stiffness halves at δ/d₀ = ε_r). It is elastic: unloading retraces it, and
   * the bond's energy is its integral (normal_spring_energy()).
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

    double softening_strain = std::numeric_limits<double>::infinity(); ///< ε_r > 0; infinite: linear

    bool has_parallel_bond() const { return normal_stiffness > 0. || shear_stiffness > 0.; }
    bool has_contact_bond() const { return contact_normal_stiffness > 0. || contact_shear_stiffness > 0.; }
  };

  /**
   * @p b with the parallel bond's strengths set so that its two parts, stretched or sheared
   * alone, break at the same separation δ: the disc's normal stress is k̄_n δ and the contact
   * bond's force k_n δ, so σ̄_c = k̄_n F_n,c / k_n, and likewise τ̄_c = k̄_s F_s,c / k_s. When
   * both parts stand for one rib, this makes the rib fail as one material; the contact bond's
   * strengths stay. A direction in which either part has no spring, or the contact bond no
   * finite strength, keeps its parallel-bond strength.
   */
  inline ParallelBond with_equal_breaking_separation(ParallelBond b)
  {
    const auto matched = [](const double disc_stiffness, const double point_stiffness, const double point_strength,
                            const double disc_strength) {
      return disc_stiffness > 0. && point_stiffness > 0. && std::isfinite(point_strength) ?
               disc_stiffness * point_strength / point_stiffness :
               disc_strength;
    };
    b.tensile_strength =
      matched(b.normal_stiffness, b.contact_normal_stiffness, b.contact_normal_strength, b.tensile_strength);
    b.shear_strength = matched(b.shear_stiffness, b.contact_shear_stiffness, b.contact_shear_strength, b.shear_strength);
    return b;
  }

  /** 1/(ε_r d₀) of a bond of rest length @p rest_length (1/m); 0 for a linear (non-softening) law. */
  inline double softening_inverse_length(const ParallelBond &law, const double rest_length)
  {
    return std::isfinite(law.softening_strain) ? 1. / (law.softening_strain * rest_length) : 0.;
  }

  /** The factor 1/(1 + δ/(ε_r d₀)) on the normal forces at stretch @p stretch (1 in compression). */
  [[gnu::always_inline]] inline double softening_factor(const double stretch, const double inv_softening_length)
  {
    return 1. / (1. + std::max(stretch, 0.) * inv_softening_length);
  }

  /**
   * Elastic energy of a normal spring of initial stiffness @p k (N/m) at stretch @p stretch:
   * ½ k δ², or in tension with softening k L² (x − ln(1 + x)), x = δ/L, L = 1/@p inv_length
   * (the integral of k δ/(1 + δ/L)). The series for small x keeps the difference exact.
   */
  inline double normal_spring_energy(const double k, const double stretch, const double inv_length)
  {
    const double x = stretch * inv_length;
    if (stretch <= 0. || inv_length == 0.)
      return 0.5 * k * stretch * stretch;
    const double l = 1. / inv_length;
    const double g = x < 1e-3 ? x * x * (0.5 - x * (1. / 3. - x * (0.25 - 0.2 * x))) : x - std::log1p(x);
    return k * l * l * g;
  }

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

  /**
   * What the time loop needs of a bond, computed once from its law and section (the loop then
   * reads one record per bond, stored in columns: Columns<BondCoefficients>): stiffnesses, the
   * split of the centre distance, and the stress factors of the strength checks (0 where a
   * strength is infinite: no check).
   */
  struct BondCoefficients
  {
    double kn_area, ks_area, ks_polar, kn_inertia; ///< k̄_n A, k̄_s A (N/m), k̄_s J, k̄_n I (N m/rad)
    double contact_kn, contact_ks;                 ///< contact bond springs (N/m)
    double arm_a;                                  ///< R_A / (R_A + R_B)
    double inv_area, bend_factor, twist_factor;    ///< 1/A, β R̄/I, β R̄/J (SI)
    double tensile_strength, shear_strength;       ///< Pa; infinite: never breaks
    double contact_normal_strength, contact_shear_strength; ///< N; infinite: never breaks
    double inv_softening_length;                   ///< 1/(ε_r d₀) (1/m); 0: linear

    /** Of a bond of law @p law and section @p s between spheres of radii @p ra, @p rb, rest length @p rest_length. */
    static BondCoefficients of(const ParallelBond &law, const BondSection &s, const double ra, const double rb,
                               const double rest_length)
    {
      BondCoefficients c;
      c.kn_area      = law.normal_stiffness * s.area;
      c.ks_area      = law.shear_stiffness * s.area;
      c.ks_polar     = law.shear_stiffness * s.polar;
      c.kn_inertia   = law.normal_stiffness * s.inertia;
      c.contact_kn   = law.contact_normal_stiffness;
      c.contact_ks   = law.contact_shear_stiffness;
      c.arm_a        = ra / (ra + rb);
      c.inv_area     = 1. / s.area;
      c.bend_factor  = law.moment_contribution * s.radius / s.inertia;
      c.twist_factor = law.moment_contribution * s.radius / s.polar;
      c.tensile_strength        = law.tensile_strength;
      c.shear_strength          = law.shear_strength;
      c.contact_normal_strength = law.contact_normal_strength;
      c.contact_shear_strength  = law.contact_shear_strength;
      c.inv_softening_length    = softening_inverse_length(law, rest_length);
      return c;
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
   * and moments are incremental, turned each step with the bond axis (by the smallest rotation
   * taking last step's normal onto this step's, which keeps their length). All vectors act on
   * sphere A (B gets the reactions).
   */
  struct BondState
  {
    Vec3   normal;              ///< unit, A → B, at the last step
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

  /**
   * How the bond records lie in a ColumnStore (bond_set.h): field f of record k at
   * p[f s + k], s the store's stride. Written out field by field, so that the bond pass loads
   * and stores each field with unit stride and vectorises; a copy through a buffer of doubles
   * (memcpy) would not.
   */
  template <typename T>
  struct Columns;

  template <>
  struct Columns<BondCoefficients>
  {
    static constexpr std::size_t width = 15;

    [[gnu::always_inline]] static BondCoefficients load(const double *p, const std::ptrdiff_t s, const std::ptrdiff_t k)
    {
      const double    *q = p + k;
      BondCoefficients c;
      c.kn_area                 = q[0];
      c.ks_area                 = q[s];
      c.ks_polar                = q[2 * s];
      c.kn_inertia              = q[3 * s];
      c.contact_kn              = q[4 * s];
      c.contact_ks              = q[5 * s];
      c.arm_a                   = q[6 * s];
      c.inv_area                = q[7 * s];
      c.bend_factor             = q[8 * s];
      c.twist_factor            = q[9 * s];
      c.tensile_strength        = q[10 * s];
      c.shear_strength          = q[11 * s];
      c.contact_normal_strength = q[12 * s];
      c.contact_shear_strength  = q[13 * s];
      c.inv_softening_length    = q[14 * s];
      return c;
    }

    [[gnu::always_inline]] static void store(double *p, const std::ptrdiff_t s, const std::ptrdiff_t k,
                                             const BondCoefficients &c)
    {
      double *q   = p + k;
      q[0]        = c.kn_area;
      q[s]        = c.ks_area;
      q[2 * s]    = c.ks_polar;
      q[3 * s]    = c.kn_inertia;
      q[4 * s]    = c.contact_kn;
      q[5 * s]    = c.contact_ks;
      q[6 * s]    = c.arm_a;
      q[7 * s]    = c.inv_area;
      q[8 * s]    = c.bend_factor;
      q[9 * s]    = c.twist_factor;
      q[10 * s]   = c.tensile_strength;
      q[11 * s]   = c.shear_strength;
      q[12 * s]   = c.contact_normal_strength;
      q[13 * s]   = c.contact_shear_strength;
      q[14 * s]   = c.inv_softening_length;
    }
  };

  /** Vec3 fields of the column layouts: three consecutive columns from @p q (stride @p s). */
  [[gnu::always_inline]] inline Vec3 load_column_vector(const double *q, const std::ptrdiff_t s)
  {
    return {q[0], q[s], q[2 * s]};
  }

  [[gnu::always_inline]] inline void store_column_vector(double *q, const std::ptrdiff_t s, const Vec3 &v)
  {
    q[0]     = v.x;
    q[s]     = v.y;
    q[2 * s] = v.z;
  }

  template <>
  struct Columns<BondState>
  {
    static constexpr std::size_t width = 13;

    [[gnu::always_inline]] static BondState load(const double *p, const std::ptrdiff_t s, const std::ptrdiff_t k)
    {
      const double *q = p + k;
      BondState     b;
      b.normal              = load_column_vector(q, s);
      b.shear_force         = load_column_vector(q + 3 * s, s);
      b.bending_moment      = load_column_vector(q + 6 * s, s);
      b.twisting_moment     = q[9 * s];
      b.contact_shear_force = load_column_vector(q + 10 * s, s);
      return b;
    }

    [[gnu::always_inline]] static void store(double *p, const std::ptrdiff_t s, const std::ptrdiff_t k, const BondState &b)
    {
      double *q = p + k;
      store_column_vector(q, s, b.normal);
      store_column_vector(q + 3 * s, s, b.shear_force);
      store_column_vector(q + 6 * s, s, b.bending_moment);
      q[9 * s] = b.twisting_moment;
      store_column_vector(q + 10 * s, s, b.contact_shear_force);
    }
  };

  template <>
  struct Columns<BondLoad>
  {
    static constexpr std::size_t width = 9;

    [[gnu::always_inline]] static BondLoad load(const double *p, const std::ptrdiff_t s, const std::ptrdiff_t k)
    {
      const double *q = p + k;
      return {load_column_vector(q, s), load_column_vector(q + 3 * s, s), load_column_vector(q + 6 * s, s)};
    }

    [[gnu::always_inline]] static void store(double *p, const std::ptrdiff_t s, const std::ptrdiff_t k, const BondLoad &b)
    {
      double *q = p + k;
      store_column_vector(q, s, b.force_on_a);
      store_column_vector(q + 3 * s, s, b.torque_on_a);
      store_column_vector(q + 6 * s, s, b.torque_on_b);
    }
  };

  /**
   * The smallest rotation taking the unit @p from onto the unit @p to, applied to @p v ⊥ from:
   * R v = v − ((to·v)/(1 + from·to)) (from + to). Exact, length-preserving, no square root;
   * @p inv_one_plus_c = 1/(1 + from·to) is shared by the vectors of one bond.
   */
  inline void turn_with_axis(Vec3 &v, const Vec3 &from_plus_to, const Vec3 &to, const double inv_one_plus_c)
  {
    v -= (dot(to, v) * inv_one_plus_c) * from_plus_to;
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

  /**
   * Elastic energy of the parallel-bond part (J): ½ F²/k for each of its shear forces and
   * moments, and normal_spring_energy() for its normal force.
   */
  inline double parallel_part_energy(const ParallelBond &law, const BondSection &s, const BondState &state,
                                     const double stretch, const double rest_length)
  {
    double e = 0.;
    if (law.normal_stiffness > 0.)
      e += normal_spring_energy(law.normal_stiffness * s.area, stretch, softening_inverse_length(law, rest_length)) +
           0.5 * norm_square(state.bending_moment) / (law.normal_stiffness * s.inertia);
    if (law.shear_stiffness > 0.)
      e += 0.5 * norm_square(state.shear_force) / (law.shear_stiffness * s.area) +
           0.5 * state.twisting_moment * state.twisting_moment / (law.shear_stiffness * s.polar);
    return e;
  }

  /** Elastic energy of the contact-bond part (J). */
  inline double contact_part_energy(const ParallelBond &law, const BondState &state, const double stretch,
                                    const double rest_length)
  {
    double e = 0.;
    if (law.contact_normal_stiffness > 0.)
      e += normal_spring_energy(law.contact_normal_stiffness, stretch, softening_inverse_length(law, rest_length));
    if (law.contact_shear_stiffness > 0.)
      e += 0.5 * norm_square(state.contact_shear_force) / law.contact_shear_stiffness;
    return e;
  }

  /** Elastic energy held by a bond's intact parts (J), at @p stretch = d − d₀, d₀ = @p rest_length. */
  inline double bond_energy(const ParallelBond &law, const BondSection &s, const BondState &state,
                            const double stretch, const double rest_length, const std::uint8_t intact)
  {
    return ((intact & parallel_intact) ? parallel_part_energy(law, s, state, stretch, rest_length) : 0.) +
           ((intact & contact_intact) ? contact_part_energy(law, state, stretch, rest_length) : 0.);
  }

  /** Bit flags of the parts that reach their strength in bond_step(). */
  enum BondBreak : int
  {
    parallel_breaks = 1,
    contact_breaks  = 2
  };

  /**
   * Advance one bond by a step (history only if @p Increment) and store its load; return
   * which parts reach their strength (BondBreak flags), leaving them for break_bond_parts().
   * Branch-free, so that the loop over bonds vectorises: a broken part has zero coefficients
   * and infinite strengths (see break_bond_parts()) and drops out by arithmetic.
   *
   * @param dx      x_B − x_A (m), now
   * @param v_rel   v_B − v_A (m/s) and @p omega_a, @p omega_b the spins (rad/s) over the step
   *                just taken (the half-step values of velocity Verlet), so that v Δt and ω Δt
   *                are exactly this step's displacement and rotation increments. The bond acts
   *                at the point that splits the centre distance d in the ratio R_A : R_B (the
   *                contact point of touching spheres).
   * @param rest_length  d₀, the centre distance at bonding (m)
   */
  template <bool Increment>
  [[gnu::always_inline]] inline int bond_step(const BondCoefficients &c, const Vec3 &dx, const Vec3 &v_rel, const Vec3 &omega_a,
                       const Vec3 &omega_b, const double rest_length, const double dt, BondState &state,
                       BondLoad &load)
  {
    const double d_sq    = norm_square(dx);
    const double d       = std::sqrt(d_sq); // as norm(): a bond at its rest length has no stretch
    const double inv_d   = 1. / d;
    const Vec3   n       = inv_d * dx;
    const double la      = d * c.arm_a, lb = d - la;
    const double stretch = d - rest_length;

    if constexpr (Increment)
    {
      // Turn the history with the bond axis, then add the relative motion at the bond point
      // over the step: shear displacement, twist and bend.
      const Vec3   axis_sum = state.normal + n;
      const double h        = 1. / (1. + dot(state.normal, n));
      const Vec3   v_c      = v_rel - cross(la * omega_a + lb * omega_b, n);
      const Vec3   du_s     = dt * (v_c - dot(v_c, n) * n);
      const Vec3   dth      = dt * (omega_b - omega_a);
      const double dth_t    = dot(dth, n);
      const Vec3   dth_b    = dth - dth_t * n;
      turn_with_axis(state.shear_force, axis_sum, n, h);
      turn_with_axis(state.bending_moment, axis_sum, n, h);
      turn_with_axis(state.contact_shear_force, axis_sum, n, h);
      state.shear_force += c.ks_area * du_s;
      state.twisting_moment += c.ks_polar * dth_t;
      state.bending_moment += c.kn_inertia * dth_b;
      state.contact_shear_force += c.contact_ks * du_s;
      state.normal = n;
    }

    // σ̄ = F_n/A + β R̄|M_b|/I ≥ σ̄_c and τ̄ = |F_s|/A + β R̄|M_t|/J ≥ τ̄_c, compared squared
    // (no root): each side is a sum of non-negative terms once the other is moved over.
    const double soften       = softening_factor(stretch, c.inv_softening_length); // 1 for a linear law
    const double fn_parallel  = c.kn_area * stretch * soften;
    const double fn_contact   = c.contact_kn * stretch * soften;
    const double tension_left = c.tensile_strength - fn_parallel * c.inv_area;
    const double shear_left   = c.shear_strength - c.twist_factor * std::abs(state.twisting_moment);
    const bool   parallel     = (tension_left <= 0.) | (shear_left <= 0.) |
                          (c.bend_factor * c.bend_factor * norm_square(state.bending_moment) >= tension_left * tension_left) |
                          (c.inv_area * c.inv_area * norm_square(state.shear_force) >= shear_left * shear_left);
    const bool contact = (fn_contact >= c.contact_normal_strength) |
                         (norm_square(state.contact_shear_force) >= c.contact_shear_strength * c.contact_shear_strength);

    const Vec3 shear  = state.shear_force + state.contact_shear_force;
    const Vec3 moment = state.twisting_moment * n + state.bending_moment;
    const Vec3 arm    = cross(n, shear);
    load.force_on_a   = (fn_parallel + fn_contact) * n + shear;
    load.torque_on_a  = la * arm + moment;
    load.torque_on_b  = lb * arm - moment;
    return (parallel ? parallel_breaks : 0) | (contact ? contact_breaks : 0);
  }

  /**
   * Coefficients of a bond whose parts in @p intact (BondIntact flags) hold: a broken part gets
   * zero stiffness and infinite strength, so that bond_step() leaves it out by arithmetic.
   */
  inline BondCoefficients intact_coefficients(BondCoefficients c, const std::uint8_t intact)
  {
    constexpr double never = std::numeric_limits<double>::infinity();
    if (!(intact & parallel_intact))
    {
      c.kn_area = c.ks_area = c.ks_polar = c.kn_inertia = 0.;
      c.tensile_strength = c.shear_strength = never;
    }
    if (!(intact & contact_intact))
    {
      c.contact_kn = c.contact_ks = 0.;
      c.contact_normal_strength = c.contact_shear_strength = never;
    }
    return c;
  }

  /**
   * Break the parts of a bond that bond_step() flagged in @p breaks: book their elastic energy
   * in @p released (J), clear their history and flags, and drop them from @p c. Call
   * bond_step<false>() afterwards for the load without them.
   */
  inline void break_bond_parts(const int breaks, const ParallelBond &law, const BondSection &s,
                               const double stretch, const double rest_length, BondCoefficients &c,
                               BondState &state, std::uint8_t &intact, double &released)
  {
    if ((breaks & parallel_breaks) && (intact & parallel_intact))
    {
      released += parallel_part_energy(law, s, state, stretch, rest_length);
      state.shear_force = state.bending_moment = Vec3{};
      state.twisting_moment = 0.;
      intact &= ~parallel_intact;
    }
    if ((breaks & contact_breaks) && (intact & contact_intact))
    {
      released += contact_part_energy(law, state, stretch, rest_length);
      state.contact_shear_force = Vec3{};
      intact &= ~contact_intact;
    }
    c = intact_coefficients(c, intact);
  }

} // namespace interlock::dem

#endif
