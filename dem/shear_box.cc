#include <dem/shear_box.h>
#include <dem/simulation.h>

#include <deal.II/base/exceptions.h>

#include <cmath>
#include <string>

namespace interlock::dem
{
  void ShearBoxGeometry::validate() const
  {
    auto positive = [](const double x, const std::string &entry) {
      AssertThrow(x > 0. && std::isfinite(x),
                  dealii::ExcMessage("Shear box/" + entry + " must be > 0 m, got " + std::to_string(x) + "."));
    };
    positive(length, "Length");
    positive(width, "Width");
    positive(height, "Height");
    AssertThrow(gap >= 0. && gap < 0.5 * height && std::isfinite(gap),
                dealii::ExcMessage("Shear box/Gap must lie in [0, height / 2), got " + std::to_string(gap) + " m."));
    AssertThrow(ledge >= 0. && std::isfinite(ledge),
                dealii::ExcMessage("Shear box/Ledge must be >= 0 m, got " + std::to_string(ledge) + "."));
    AssertThrow(clearance >= 0. && std::isfinite(clearance),
                dealii::ExcMessage("Shear box/Clearance must be >= 0 m, got " + std::to_string(clearance) + "."));
  }

  ShearBox add_shear_box(Simulation &simulation, const ShearBoxGeometry &g)
  {
    g.validate();
    std::vector<Wall> &walls = simulation.walls();
    ShearBox           box;
    box.geometry        = g;
    const Vec3   lo     = g.origin;
    const Vec3   hi     = lo + Vec3{g.length, g.width, g.height};
    const double z_mid  = g.shear_plane_z();
    const double z_high = hi.z + g.clearance;
    auto add = [&](const Wall &w) {
      walls.push_back(w);
      return static_cast<std::uint32_t>(walls.size() - 1);
    };
    // Sides of one half between heights a and b: −x, +x, −y, +y.
    auto sides = [&](const double a, const double b, const std::string &half) {
      return std::array<std::uint32_t, 4>{{
        add(Wall::parallelogram({lo.x, lo.y, a}, {lo.x, hi.y, a}, {lo.x, lo.y, b}, half + " -x")),
        add(Wall::parallelogram({hi.x, lo.y, a}, {hi.x, hi.y, a}, {hi.x, lo.y, b}, half + " +x")),
        add(Wall::parallelogram({lo.x, lo.y, a}, {hi.x, lo.y, a}, {lo.x, lo.y, b}, half + " -y")),
        add(Wall::parallelogram({lo.x, hi.y, a}, {hi.x, hi.y, a}, {lo.x, hi.y, b}, half + " +y"))}};
    };
    box.bottom = add(Wall::parallelogram({lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {lo.x, hi.y, lo.z}, "bottom"));
    box.lower  = sides(lo.z, z_mid, "lower");
    box.upper  = sides(z_mid + g.gap, z_high, "upper");
    box.lower_ledge = add(Wall::parallelogram({hi.x, lo.y, z_mid}, {hi.x + g.ledge, lo.y, z_mid},
                                              {hi.x, hi.y, z_mid}, "lower ledge"));
    const double z_up = z_mid + g.gap;
    box.upper_ledge   = add(Wall::parallelogram({lo.x - g.ledge, lo.y, z_up}, {lo.x, lo.y, z_up},
                                                {lo.x - g.ledge, hi.y, z_up}, "upper ledge"));
    box.platen = add(Wall::parallelogram({lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {lo.x, hi.y, hi.z}, "platen"));
    return box;
  }

  void ShearBox::set_shear_velocity(Simulation &simulation, const double speed) const
  {
    for (const std::uint32_t w : upper)
      simulation.walls()[w].velocity = {speed, 0., 0.};
    simulation.walls()[upper_ledge].velocity = {speed, 0., 0.};
    Vec3 &v = simulation.walls()[platen].velocity;
    v       = {speed, 0., v.z};
  }

  double ShearBox::upper_half_force_x(const Simulation &simulation) const
  {
    double f = simulation.walls()[upper_ledge].force.x;
    for (const std::uint32_t w : upper)
      f += simulation.walls()[w].force.x;
    return f;
  }

  double ShearBox::lower_half_force_x(const Simulation &simulation) const
  {
    double f = simulation.walls()[bottom].force.x + simulation.walls()[lower_ledge].force.x;
    for (const std::uint32_t w : lower)
      f += simulation.walls()[w].force.x;
    return f;
  }

  double ShearBox::shear_displacement(const Simulation &simulation) const
  {
    return simulation.walls()[upper[0]].displacement.x;
  }
} // namespace interlock::dem
