// The clumps' rotations (eight bodies at a time, in SIMD lanes) and the placing of their
// members. In a file of its own so that it can be compiled with -fno-math-errno
// (dem/CMakeLists.txt): with the errno branch of std::sqrt (in Quaternion::normalized) the loop
// over the lanes does not vectorise. Only the one-body form calls sin and cos, out of line, so
// nothing here can go through libmvec.

#include <dem/simulation.h>

#include <algorithm>

namespace interlock::dem
{
  namespace
  {
    /** free_rotation(), with libm for fast turns: a lane whose turns were too fast for the
     * polynomial, and the bodies after the last full block. */
    [[gnu::noinline]] Quaternion rotate_one(const Quaternion &q, const Vec3 &l, const Vec3 &inertia,
                                            const double dt)
    {
      return free_rotation(q, l, inertia, dt);
    }
  } // namespace

  void free_rotations(ClumpSet &clumps, const std::size_t begin, const std::size_t end, const double dt)
  {
    constexpr std::size_t lanes = 8;
    Quaternion *__restrict q       = clumps.orientation.data();
    const Vec3 *__restrict l       = clumps.angular_momentum.data();
    const Vec3 *__restrict inertia = clumps.principal_inertia.data();
    std::size_t c = begin;
    for (; c + lanes <= end; c += lanes)
    {
      // The same arithmetic as free_rotation() in the same order, so the same bits; a lane
      // that needed libm is recomputed with it.
      Quaternion out[lanes];
      int        large[lanes];
      for (std::size_t k = 0; k < lanes; ++k)
      {
        large[k] = 0;
        out[k]   = internal::no_squish<false>(q[c + k], l[c + k], inertia[c + k], dt, large[k]);
      }
      for (std::size_t k = 0; k < lanes; ++k)
        q[c + k] = large[k] ? rotate_one(q[c + k], l[c + k], inertia[c + k], dt) : out[k];
    }
    for (; c < end; ++c)
      q[c] = rotate_one(q[c], l[c], inertia[c], dt);
  }

  template <bool Consecutive, bool Move>
  void Simulation::place_body(const RotationMatrix r, const Vec3 X, const Vec3 V, const Vec3 w,
                              const std::uint32_t first, const std::uint32_t count)
  {
    // Consecutive: members first, first + 1, ...; else member rows first, first + 1, ...
    // (Indices as size_t: with 32-bit ones GCC cannot follow the accesses and does not vectorise.)
    const std::uint32_t *__restrict row      = clumps_.member.data() + first;
    const Vec3 *__restrict          offset   = spheres_.body_offset.data();
    Vec3 *__restrict                position = spheres_.position.data();
    Vec3 *__restrict                velocity = spheres_.velocity.data();
    Vec3 *__restrict                spin     = spheres_.angular_velocity.data();
    // Component by component: GCC vectorises no whole-struct copies.
    for (std::size_t j = 0; j < count; ++j)
    {
      const std::size_t i = Consecutive ? std::size_t(first) + j : std::size_t(row[j]);
      const Vec3          x = Move ? X + r.apply(offset[i]) : position[i];
      const Vec3          v = V + cross(w, x - X);
      if constexpr (Move)
      {
        position[i].x = x.x;
        position[i].y = x.y;
        position[i].z = x.z;
      }
      velocity[i].x = v.x;
      velocity[i].y = v.y;
      velocity[i].z = v.z;
      spin[i].x     = w.x;
      spin[i].y     = w.y;
      spin[i].z     = w.z;
    }
  }

  double Simulation::place_members(const std::size_t begin, const std::size_t end, const bool move)
  {
    // The members' displacement over the step is bounded without reading their old
    // positions: |ΔX| + Δθ ρ, ρ the bounding radius and Δθ ≤ Σ_k |L_k|/I_k Δt ≤ √3 |L|/I_min Δt
    // the angle of the NO_SQUISH turns (|L| is fixed during the drift).
    const double dt       = settings_.time_step;
    double       max_move = 0.;
    for (std::size_t c = begin; c < end; ++c)
    {
      const RotationMatrix r(clumps_.orientation[c]);
      const Vec3          &I  = clumps_.principal_inertia[c];
      const Vec3           lb = r.apply_transpose(clumps_.angular_momentum[c]);
      const Vec3           w  = r.apply({lb.x / I.x, lb.y / I.y, lb.z / I.z});
      const Vec3           X = clumps_.position[c], V = clumps_.velocity[c];
      // The members at consecutive indices (the usual case, clump_set.h) in a loop that
      // vectorises, else through the member rows. (Staging the poses of eight clumps in arrays
      // first cost more than it saved: the arrays' reloads miss store forwarding.)
      const std::uint32_t o = clumps_.member_offset[c], count = clumps_.member_offset[c + 1] - o;
      if (clumps_.members_consecutive)
        move ? place_body<true, true>(r, X, V, w, clumps_.member[o], count) :
               place_body<true, false>(r, X, V, w, clumps_.member[o], count);
      else
        move ? place_body<false, true>(r, X, V, w, o, count) : place_body<false, false>(r, X, V, w, o, count);
      if (move)
        max_move = std::max(max_move, (norm(V) + std::sqrt(3.) * norm(clumps_.angular_momentum[c]) /
                                                   std::min({I.x, I.y, I.z}) *
                                                   shape_bounding_radius_[clumps_.shape[c]]) *
                                        dt);
    }
    return max_move;
  }
} // namespace interlock::dem
