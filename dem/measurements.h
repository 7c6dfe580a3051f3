#ifndef interlock_dem_measurements_h
#define interlock_dem_measurements_h

#include <dem/simulation.h>

#include <array>
#include <vector>

namespace interlock::dem
{
  /** An axis-aligned box region (m). */
  struct Box
  {
    Vec3 lo, hi;
    bool   contains(const Vec3 &p) const
    {
      return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z;
    }
    double volume() const { return (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z); }
  };

  using Tensor3 = std::array<std::array<double, 3>, 3>;

  /**
   * Average stress in @p region from contact forces, compression positive (Pa):
   *   σ_ij = −(1/V) Σ_p∈V Σ_c f_i^c (x_c − x_p)_j,
   * over bodies p (free spheres and clumps, x_p the centre of mass) with centre in the region
   * and all their contacts c (with spheres and walls) and intact bonds, f^c the force on p. For
   * a pair with both bodies inside this is −(1/V) f ⊗ l with the branch vector l. Quasi-static:
   * the inertial (kinetic) part is not included, nor are the couples of bonds.
   */
  Tensor3 contact_stress(const Simulation &simulation, const Box &region);

  /** Fabric tensor F_ij = (1/N_c) Σ n_i n_j over sphere–sphere contacts with the contact point
   * in @p region (trace 1; isotropic: 1/3 each). Zero tensor when there is no contact. */
  Tensor3 fabric_tensor(const Simulation &simulation, const Box &region);

  /** Coordination number 2 N_c / N_p: sphere–sphere contacts per sphere with centre in region. */
  double coordination_number(const Simulation &simulation, const Box &region);

  /** Mean normal contact force (N) and contact count in horizontal slices. */
  struct ForceProfile
  {
    std::vector<double>       z_centre;    ///< m
    std::vector<double>       mean_normal_force; ///< N; 0 in empty slices
    std::vector<double>       max_normal_force;  ///< N
    std::vector<unsigned int> n_contacts;
  };
  /** Sphere–sphere contacts binned by the height of the contact point in [z_lo, z_hi). */
  ForceProfile force_profile(const Simulation &simulation, double z_lo, double z_hi,
                             unsigned int n_slices);
} // namespace interlock::dem

#endif
