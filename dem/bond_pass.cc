// The bond pass of the force computation: every bond's load from the relative motion of its
// spheres, then the breakage of those that reached their strength. In a file of its own so
// that it can be compiled with -fno-math-errno (dem/CMakeLists.txt): with the errno branch of
// std::sqrt the loop over bonds does not vectorise. The loop calls no other math function, so
// the flag cannot route anything through libmvec (whose last bits differ from libm's); the
// breakage after it calls log1p (a softening bond's energy) as a plain scalar libm call.

#include <dem/simulation.h>

#include <omp.h>

namespace interlock::dem
{
  void Simulation::compute_bond_loads(const bool increment)
  {
    if (increment)
      bond_pass<true>();
    else
      bond_pass<false>();
  }

  template <bool Increment>
  void Simulation::bond_pass()
  {
    const double dt      = settings_.time_step;
    const long   n_bonds = static_cast<long>(bonds_.size());
    const Vec3  *x       = spheres_.position.data();
    const Vec3  *v       = spheres_.velocity.data();
    const Vec3  *omega   = spheres_.angular_velocity.data();
    const std::uint32_t *__restrict a    = bonds_.a.data();
    const std::uint32_t *__restrict b    = bonds_.b.data();
    const double *__restrict rest        = bonds_.rest_length.data();
    // The records in columns (bond_set.h), each field read and written with unit stride.
    const double *__restrict c_col = bonds_.coefficients.data();
    double *__restrict state_col   = bonds_.state.data();
    double *__restrict load_col    = bonds_.load.data();
    const std::size_t c_stride = bonds_.coefficients.stride(), state_stride = bonds_.state.stride(),
                      load_stride = bonds_.load.stride();
    int *__restrict breaks               = bond_breaks_.data();
    int any = 0;
    // Every bond, broken or not (a broken part has zero coefficients): no branches, so that
    // the loop vectorises. Breakage is rare and fixed up after. The threads take equal
    // contiguous ranges (as schedule(static) would) and each range is one plain loop:
    // `omp for simd` would privatise the local records into per-lane arrays, which GCC 12
    // then fails to vectorise; ivdep says that the bonds' columns do not overlap.
#pragma omp parallel reduction(| : any) if (n_bonds > settings_.min_spheres_for_threads)
    {
      const long n_threads = omp_get_num_threads(), thread = omp_get_thread_num();
      const long begin = n_bonds * thread / n_threads, end = n_bonds * (thread + 1) / n_threads;
#pragma GCC ivdep
      for (long k = begin; k < end; ++k)
      {
        const std::uint32_t    i = a[k], j = b[k];
        const BondCoefficients c = Columns<BondCoefficients>::load(c_col, c_stride, k);
        BondState              state = Columns<BondState>::load(state_col, state_stride, k);
        BondLoad               load;
        breaks[k] = bond_step<Increment>(c, x[j] - x[i], v[j] - v[i], omega[i], omega[j], rest[k], dt, state, load);
        if constexpr (Increment)
          Columns<BondState>::store(state_col, state_stride, k, state);
        Columns<BondLoad>::store(load_col, load_stride, k, load);
        any |= breaks[k];
      }
    }
    if (!any)
      return;
    double released = 0.;
    bool   unbonded = false; // a bond lost its last part: its pair becomes a contact candidate
    for (std::size_t k = 0; k < bonds_.size(); ++k)
      if (bond_breaks_[k])
      {
        const std::uint32_t i = bonds_.a[k], j = bonds_.b[k];
        const Vec3          dx = x[j] - x[i];
        BondCoefficients    c     = bonds_.coefficients[k];
        BondState           state = bonds_.state[k];
        BondLoad            load;
        const bool was_bonded = bonds_.intact[k] != 0;
        break_bond_parts(bond_breaks_[k], bond_laws_[bonds_.law[k]], bonds_.section[k],
                         norm(dx) - bonds_.rest_length[k], bonds_.rest_length[k], c, state, bonds_.intact[k], released);
        unbonded |= was_bonded && bonds_.intact[k] == 0;
        bond_step<false>(c, dx, v[j] - v[i], omega[i], omega[j], bonds_.rest_length[k], dt, state, load);
        bonds_.coefficients.set(k, c);
        bonds_.state.set(k, state);
        bonds_.load.set(k, load);
      }
    released_by_breakage_ += released;
    // A bond with a part left still excludes its pair from the contacts (index_bonds()), so the
    // neighbour lists need rebuilding only when the last part goes. (Rebuilding at every part
    // that broke gave a TG1 direct shear test a rebuild every 30 steps.)
    bonds_broke_ = bonds_broke_ || unbonded;
  }
} // namespace interlock::dem
