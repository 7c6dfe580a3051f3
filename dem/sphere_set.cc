#include <dem/sphere_set.h>

#include <cmath>

namespace interlock::dem
{
  std::size_t SphereSet::add(const std::uint64_t gid, const Vec3 &x, const double r,
                             const double density, const Vec3 &v, const Vec3 &omega,
                             const std::uint8_t mat)
  {
    const double m = density * 4. / 3. * M_PI * r * r * r;
    global_id.push_back(gid);
    body.push_back(gid);
    material.push_back(mat);
    motion.push_back(Motion::free);
    clump.push_back(no_clump);
    body_offset.push_back({});
    radius.push_back(r);
    mass.push_back(m);
    inv_mass.push_back(1. / m);
    inv_inertia.push_back(1. / (0.4 * m * r * r));
    position.push_back(x);
    velocity.push_back(v);
    angular_velocity.push_back(omega);
    force.push_back({});
    torque.push_back({});
    position_at_rebuild.push_back(x);
    return size() - 1;
  }

  void SphereSet::fix(const std::size_t i, const Vec3 &prescribed_velocity)
  {
    motion[i]           = Motion::fixed;
    inv_mass[i]         = 0.;
    inv_inertia[i]      = 0.;
    velocity[i]         = prescribed_velocity;
    angular_velocity[i] = {};
  }

  void SphereSet::make_member(const std::size_t i, const std::uint32_t clump_index,
                              const std::uint64_t body_id, const double clump_mass, const Vec3 &offset)
  {
    motion[i]      = Motion::clump_member;
    clump[i]       = clump_index;
    body[i]        = body_id;
    body_offset[i] = offset;
    mass[i]        = 0.;
    inv_mass[i]    = 1. / clump_mass;
    inv_inertia[i] = 0.;
  }

  namespace
  {
    template <typename T>
    void apply(std::vector<T> &v, const std::vector<std::uint32_t> &order, std::vector<T> &scratch)
    {
      scratch.resize(v.size());
      for (std::size_t k = 0; k < order.size(); ++k)
        scratch[k] = v[order[k]];
      v.swap(scratch);
    }
  } // namespace

  void SphereSet::permute(const std::vector<std::uint32_t> &order)
  {
    std::vector<std::uint64_t> s64;
    std::vector<std::uint8_t>  s8;
    std::vector<double>        sd;
    std::vector<Vec3>          sv;
    std::vector<Motion>        sm;
    std::vector<std::uint32_t> s32;
    apply(global_id, order, s64);
    apply(body, order, s64);
    apply(material, order, s8);
    apply(motion, order, sm);
    apply(clump, order, s32);
    apply(body_offset, order, sv);
    apply(radius, order, sd);
    apply(mass, order, sd);
    apply(inv_mass, order, sd);
    apply(inv_inertia, order, sd);
    apply(position, order, sv);
    apply(velocity, order, sv);
    apply(angular_velocity, order, sv);
    apply(force, order, sv);
    apply(torque, order, sv);
    apply(position_at_rebuild, order, sv);
  }

  void SphereSet::reserve(const std::size_t n)
  {
    global_id.reserve(n), body.reserve(n), material.reserve(n), motion.reserve(n);
    clump.reserve(n), body_offset.reserve(n);
    radius.reserve(n), mass.reserve(n), inv_mass.reserve(n), inv_inertia.reserve(n);
    position.reserve(n), velocity.reserve(n), angular_velocity.reserve(n);
    force.reserve(n), torque.reserve(n), position_at_rebuild.reserve(n);
  }

  std::size_t SphereSet::memory_consumption() const
  {
    return size() * (2 * sizeof(std::uint64_t) + 2 + sizeof(std::uint32_t) + 4 * sizeof(double) +
                     7 * sizeof(Vec3));
  }
} // namespace interlock::dem
