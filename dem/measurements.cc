#include <dem/measurements.h>

#include <algorithm>

namespace interlock::dem
{
  Tensor3 contact_stress(const Simulation &simulation, const Box &region)
  {
    const SphereSet &s = simulation.spheres();
    // The arm runs from the centre of the body the sphere belongs to (a clump's centre of
    // mass), so that forces inside a rigid body, which the sum never sees, need no arm.
    auto centre = [&](const std::uint32_t i) {
      return s.clump[i] == SphereSet::no_clump ? s.position[i] : simulation.clumps().position[s.clump[i]];
    };
    Tensor3 sigma{};
    auto add = [&](const Vec3 &f, const Vec3 &arm) {
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          sigma[a][b] -= f[a] * arm[b];
    };
    for (const ContactRecord &c : simulation.contacts())
    {
      const Vec3 a = centre(c.sphere);
      if (region.contains(a))
        add(c.force_on_a, c.point - a);
      if (c.is_wall)
        continue;
      const Vec3 b = centre(c.other);
      if (region.contains(b))
        add(-c.force_on_a, c.point - b);
    }
    // Bonds transmit force like contacts, at their bond point (which splits the centre
    // distance R_A : R_B). Their couples (twisting and bending) would add an asymmetric part
    // that this tensor leaves out, as it leaves out contact couples.
    const BondSet &bonds = simulation.bonds();
    for (std::size_t k = 0; k < bonds.size(); ++k)
    {
      if (!bonds.intact[k])
        continue;
      const std::uint32_t i = bonds.a[k], j = bonds.b[k];
      const Vec3          point = s.position[i] + bonds.coefficients[k].arm_a * (s.position[j] - s.position[i]);
      const Vec3          f     = bonds.load[k].force_on_a;
      if (region.contains(s.position[i]))
        add(f, point - s.position[i]);
      if (region.contains(s.position[j]))
        add(-f, point - s.position[j]);
    }
    const double v = region.volume();
    for (auto &row : sigma)
      for (double &x : row)
        x /= v;
    return sigma;
  }

  Tensor3 fabric_tensor(const Simulation &simulation, const Box &region)
  {
    Tensor3      f{};
    unsigned int n = 0;
    for (const ContactRecord &c : simulation.contacts())
      if (!c.is_wall && region.contains(c.point))
      {
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b)
            f[a][b] += c.normal[a] * c.normal[b];
        ++n;
      }
    if (n > 0)
      for (auto &row : f)
        for (double &x : row)
          x /= n;
    return f;
  }

  double coordination_number(const Simulation &simulation, const Box &region)
  {
    const SphereSet &s        = simulation.spheres();
    unsigned int     n_inside = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
      n_inside += region.contains(s.position[i]) ? 1 : 0;
    unsigned int ends = 0; // contact ends on spheres inside
    for (const ContactRecord &c : simulation.contacts())
      if (!c.is_wall)
        ends += (region.contains(s.position[c.sphere]) ? 1 : 0) +
                (region.contains(s.position[c.other]) ? 1 : 0);
    return n_inside > 0 ? static_cast<double>(ends) / n_inside : 0.;
  }

  ForceProfile force_profile(const Simulation &simulation, const double z_lo, const double z_hi,
                             const unsigned int n_slices)
  {
    ForceProfile p;
    p.z_centre.resize(n_slices);
    p.mean_normal_force.assign(n_slices, 0.);
    p.max_normal_force.assign(n_slices, 0.);
    p.n_contacts.assign(n_slices, 0);
    const double dz = (z_hi - z_lo) / n_slices;
    for (unsigned int k = 0; k < n_slices; ++k)
      p.z_centre[k] = z_lo + (k + 0.5) * dz;
    for (const ContactRecord &c : simulation.contacts())
    {
      if (c.is_wall || c.point.z < z_lo || c.point.z >= z_hi)
        continue;
      const auto   k  = std::min(n_slices - 1, static_cast<unsigned int>((c.point.z - z_lo) / dz));
      const double fn = std::abs(dot(c.force_on_a, c.normal));
      p.mean_normal_force[k] += fn;
      p.max_normal_force[k] = std::max(p.max_normal_force[k], fn);
      ++p.n_contacts[k];
    }
    for (unsigned int k = 0; k < n_slices; ++k)
      if (p.n_contacts[k] > 0)
        p.mean_normal_force[k] /= p.n_contacts[k];
    return p;
  }
} // namespace interlock::dem
