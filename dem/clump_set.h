#ifndef interlock_dem_clump_set_h
#define interlock_dem_clump_set_h

#include <dem/quaternion.h>
#include <dem/vec3.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace interlock::dem
{
  /**
   * The rigid clumps of a DEM system as a structure of arrays, indexed by local clump index.
   * Member spheres live in the SphereSet (motion clump_member, clump = this index); the rows
   * member_offset/member list them by local sphere index and are rebuilt whenever the spheres
   * are re-sorted.
   *
   * The rotational state is the angular momentum in the world frame, L, with the orientation q
   * (body → world) and the principal moments I (body frame): ω = R I⁻¹ Rᵀ L. Storing L makes
   * torque-free motion conserve it exactly; see free_rotation().
   */
  struct ClumpSet
  {
    std::vector<std::uint64_t> global_id;  ///< body id (shared id space with free spheres)
    std::vector<std::uint32_t> shape;      ///< index of the shape it was made from
    std::vector<double>        mass;       ///< kg, density × union volume
    std::vector<double>        inv_mass;   ///< 1/kg
    std::vector<Vec3>          principal_inertia;  ///< kg m², body frame
    std::vector<Vec3>          position;           ///< centre of mass (m)
    std::vector<Vec3>          velocity;           ///< m/s
    std::vector<Quaternion>    orientation;        ///< body → world
    std::vector<Vec3>          angular_momentum;   ///< world frame (kg m²/s)
    std::vector<Vec3>          force;              ///< N, total of the last step
    std::vector<Vec3>          torque;             ///< N m about the centre of mass
    std::vector<std::uint32_t> member_offset{0};   ///< rows into member
    std::vector<std::uint32_t> member;             ///< local sphere indices
    /** Whether each clump's members are consecutive spheres, in row order (as add_clump() and
     * the locality sort leave them); find_consecutive() sets it after the rows change. */
    bool members_consecutive = false;

    /** Sets members_consecutive from the member rows. */
    void find_consecutive()
    {
      members_consecutive = true;
      for (std::size_t c = 0; c < size(); ++c)
        for (std::uint32_t m = member_offset[c] + 1; m < member_offset[c + 1]; ++m)
          members_consecutive = members_consecutive && member[m] == member[m - 1] + 1;
    }

    std::size_t size() const { return mass.size(); }

    /** ω in the world frame (rad/s). */
    Vec3 angular_velocity(const std::size_t c) const
    {
      const RotationMatrix r(orientation[c]);
      const Vec3           lb = r.apply_transpose(angular_momentum[c]);
      const Vec3          &I  = principal_inertia[c];
      return r.apply({lb.x / I.x, lb.y / I.y, lb.z / I.z});
    }

    /** ½ Lᵀ ω (J). */
    double rotational_energy(const std::size_t c) const
    {
      return 0.5 * dot(angular_momentum[c], angular_velocity(c));
    }

    /** Reorder: new local index k holds what was at @p order[k] (member rows are not touched). */
    void permute(const std::vector<std::uint32_t> &order)
    {
      auto apply = [&](auto &v) {
        auto copy = v;
        for (std::size_t k = 0; k < order.size(); ++k)
          v[k] = copy[order[k]];
      };
      apply(global_id), apply(shape), apply(mass), apply(inv_mass), apply(principal_inertia);
      apply(position), apply(velocity), apply(orientation), apply(angular_momentum);
      apply(force), apply(torque);
    }

    /** Bytes held by the arrays. */
    std::size_t memory_consumption() const
    {
      return size() * (8 + 4 + 16 + 6 * sizeof(Vec3) + sizeof(Quaternion) + 4) + member.size() * 4;
    }
  };

  namespace internal
  {
    /**
     * sin x and cos x for |x| < 0.05 by Taylor polynomials, to round-off (the first omitted
     * terms, x¹¹/11! and x¹⁰/10!, are below 1e-19), at a fraction of the cost of libm.
     * Multiplications by the reciprocals, folded at compile time: a division by a constant
     * stays a division (about 13 cycles, in the chain) unless it is written this way.
     */
    inline void small_sin_cos(const double x, double &s, double &c)
    {
      const double x2 = x * x;
      s = x * (1. - x2 * (1. / 6.) * (1. - x2 * (1. / 20.) * (1. - x2 * (1. / 42.) * (1. - x2 * (1. / 72.)))));
      c = 1. - x2 * 0.5 * (1. - x2 * (1. / 12.) * (1. - x2 * (1. / 30.) * (1. - x2 * (1. / 56.))));
    }

    /** Below this |x| a turn takes small_sin_cos(); above, libm. */
    constexpr double small_turn = 0.05;

    /**
     * One exact rotation of a free body about its body axis K by φ = 2x, x = τ L_K / (2 I_K):
     * q ← q (cos x, sin x e_K), and the body-frame components of the fixed vector L by −φ. One
     * sine and cosine of x serve both (cos φ = c² − s², sin φ = 2 s c).
     *
     * With @p Libm false the turn always takes the polynomial and ORs into @p large whether
     * |x| was too big for it (or not a number): the branch-free form that vectorises across
     * bodies (free_rotations()), whose caller redoes such bodies with the libm form.
     */
    template <int K, bool Libm>
    inline void body_axis_turn(Quaternion &p, Vec3 &lb, const double x, int &large)
    {
      double s, c;
      if constexpr (Libm)
      {
        if (std::abs(x) < small_turn)
          small_sin_cos(x, s, c);
        else
        {
          s = std::sin(x);
          c = std::cos(x);
        }
      }
      else
      {
        small_sin_cos(x, s, c);
        large |= !(std::abs(x) < small_turn);
      }
      const double     cos_phi = c * c - s * s, sin_phi = 2. * s * c;
      const Quaternion o       = p;
      if constexpr (K == 0)
      {
        const double a = lb.y, b = lb.z;
        lb.y = cos_phi * a + sin_phi * b;
        lb.z = -sin_phi * a + cos_phi * b;
        p    = {c * o.w - s * o.x, c * o.x + s * o.w, c * o.y + s * o.z, c * o.z - s * o.y};
      }
      else if constexpr (K == 1)
      {
        const double a = lb.z, b = lb.x;
        lb.z = cos_phi * a + sin_phi * b;
        lb.x = -sin_phi * a + cos_phi * b;
        p    = {c * o.w - s * o.y, c * o.x - s * o.z, c * o.y + s * o.w, c * o.z + s * o.x};
      }
      else
      {
        const double a = lb.x, b = lb.y;
        lb.x = cos_phi * a + sin_phi * b;
        lb.y = -sin_phi * a + cos_phi * b;
        p    = {c * o.w - s * o.z, c * o.x + s * o.y, c * o.y - s * o.x, c * o.z + s * o.w};
      }
    }

    /** free_rotation() with the turns of body_axis_turn<K, Libm>. */
    template <bool Libm>
    inline Quaternion no_squish(const Quaternion &q, const Vec3 &l, const Vec3 &inertia, const double dt,
                                int &large)
    {
      Vec3       lb = RotationMatrix(q).apply_transpose(l);
      Quaternion p  = q;
      // The turns depend on each other; the three divisions up front stay out of that chain.
      const double h0 = 0.5 / inertia.x, h1 = 0.5 / inertia.y, h2 = 0.5 / inertia.z;
      body_axis_turn<2, Libm>(p, lb, 0.5 * dt * h2 * lb.z, large);
      body_axis_turn<1, Libm>(p, lb, 0.5 * dt * h1 * lb.y, large);
      body_axis_turn<0, Libm>(p, lb, dt * h0 * lb.x, large);
      body_axis_turn<1, Libm>(p, lb, 0.5 * dt * h1 * lb.y, large);
      body_axis_turn<2, Libm>(p, lb, 0.5 * dt * h2 * lb.z, large);
      return p.normalized();
    }
  } // namespace internal

  /**
   * Torque-free rotation of a rigid body over @p dt: the NO_SQUISH splitting of Miller et al.
   * (2002, J. Chem. Phys. 116:8649, doi:10.1063/1.1473654) — exact rotations about the body
   * axes 3, 2, 1, 2, 3 for dt/2, dt/2, dt, dt/2, dt/2. Each sub-rotation is exact, so the
   * scheme is symplectic and time-reversible: the rotational energy error stays bounded,
   * O((ω dt)²), and never drifts. The world-frame angular momentum @p l is not touched, so it
   * is conserved exactly. Returns the new orientation.
   */
  inline Quaternion free_rotation(const Quaternion &q, const Vec3 &l, const Vec3 &inertia, const double dt)
  {
    int unused = 0;
    return internal::no_squish<true>(q, l, inertia, dt, unused);
  }

  /**
   * free_rotation() of clumps [@p begin, @p end) of @p clumps, in place: bitwise the same
   * orientations, computed eight bodies at a time across SIMD lanes (dem/clump_pass.cc). One
   * body's five turns are a dependent chain of about 150 operations; side by side, eight chains
   * cost little more than one.
   */
  void free_rotations(ClumpSet &clumps, std::size_t begin, std::size_t end, double dt);
} // namespace interlock::dem

#endif
