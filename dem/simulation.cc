#include <dem/simulation.h>
#include <dem/format.h>

#include <omp.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <limits>
#include <sstream>
#include <tuple>
#include <utility>

namespace interlock::dem
{
  using dealii::ExcMessage;

  namespace
  {
    /** Seconds on a monotonic clock, for StageTimes. */
    inline double seconds_now()
    {
      return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    }

    /**
     * PFC local damping of a sphere or a clump: each component of @p force and @p torque is
     * reduced by alpha |F_k| against the velocity (spin) component. Returns the energy it
     * removes over the step @p dt (J).
     */
    inline double apply_local_damping(const double alpha, const Vec3 &velocity, const Vec3 &spin, Vec3 &force,
                                      Vec3 &torque, const double dt)
    {
      double removed = 0.;
      for (int k = 0; k < 3; ++k)
      {
        const double df = alpha * std::abs(force[k]) * (velocity[k] > 0. ? 1. : (velocity[k] < 0. ? -1. : 0.));
        const double dm = alpha * std::abs(torque[k]) * (spin[k] > 0. ? 1. : (spin[k] < 0. ? -1. : 0.));
        force[k] -= df;
        torque[k] -= dm;
        removed += (df * velocity[k] + dm * spin[k]) * dt;
      }
      return removed;
    }
  } // namespace

  Simulation::Simulation(const ContactModel &contacts, const SimulationSettings &settings)
    : contacts_(contacts)
    , settings_(settings)
  {
    AssertThrow(settings.weight_factor.size() <= 256,
                ExcMessage("SimulationSettings::weight_factor has more entries than materials (256)."));
    for (std::size_t m = 0; m < settings.weight_factor.size(); ++m)
      AssertThrow(settings.weight_factor[m] >= 0. && std::isfinite(settings.weight_factor[m]),
                  ExcMessage("The weight factor of material " + std::to_string(m) + " must be finite and >= 0, got " +
                             fmt(settings.weight_factor[m]) + "."));
    update_gravity_of_material();
  }

  void Simulation::update_gravity_of_material()
  {
    gravity_of_material_.assign(256, settings_.gravity);
    for (std::size_t m = 0; m < settings_.weight_factor.size(); ++m)
      gravity_of_material_[m] = settings_.weight_factor[m] * settings_.gravity;
  }

  void Simulation::setup()
  {
    AssertThrow(spheres_.size() > 0, ExcMessage("The system has no spheres: nothing to simulate."));
    AssertThrow(settings_.time_step > 0.,
                ExcMessage("Simulation/Time step must be positive, got " +
                           fmt(settings_.time_step) + " s."));
    AssertThrow(settings_.local_damping >= 0. && settings_.local_damping < 1.,
                ExcMessage("Contact/Local damping must lie in [0, 1), got " +
                           fmt(settings_.local_damping) + "."));
    for (std::size_t i = 0; i < spheres_.size(); ++i)
    {
      AssertThrow(spheres_.radius[i] > 0. && std::isfinite(spheres_.radius[i]),
                  ExcMessage("Sphere " + std::to_string(spheres_.global_id[i]) +
                             " has a non-positive radius (" + fmt(spheres_.radius[i]) +
                             " m). Radii must be > 0."));
      AssertThrow(spheres_.motion[i] == SphereSet::Motion::clump_member ||
                    (spheres_.mass[i] > 0. && std::isfinite(spheres_.mass[i])),
                  ExcMessage("Sphere " + std::to_string(spheres_.global_id[i]) +
                             " has a non-positive mass: check Particles/Density (> 0 kg/m^3)."));
      AssertThrow(is_finite(spheres_.position[i]) && is_finite(spheres_.velocity[i]),
                  ExcMessage("Sphere " + std::to_string(spheres_.global_id[i]) +
                             " has a non-finite position or velocity."));
    }

    for (std::size_t c = 0; c < clumps_.size(); ++c)
      AssertThrow(clumps_.mass[c] > 0. && std::isfinite(clumps_.mass[c]) &&
                    is_finite(clumps_.position[c]) && is_finite(clumps_.velocity[c]) &&
                    is_finite(clumps_.angular_momentum[c]),
                  ExcMessage("Clump " + std::to_string(clumps_.global_id[c]) +
                             " has a non-positive mass or a non-finite state: check its density "
                             "(> 0 kg/m^3), position and velocity."));

    if (settings_.skin <= 0.)
    {
      const double r_min = *std::min_element(spheres_.radius.begin(), spheres_.radius.end());
      AssertThrow(settings_.skin_factor > 0. && std::isfinite(settings_.skin_factor),
                  ExcMessage("SimulationSettings::skin_factor (Simulation/Verlet skin factor) is " +
                             std::to_string(settings_.skin_factor) +
                             ": give a positive number of smallest diameters."));
      settings_.skin     = settings_.skin_factor * 2. * r_min; // (0.25 · 2) r = r / 2 exactly
    }
    skin_ = settings_.skin;

    check_time_step();

    rebuild_neighbor_lists();
    check_initial_state();
    if (contacts_.kind == ContactLawKind::linear)
      compute_forces(contacts_.linear_sphere, contacts_.linear_wall, Kick::none);
    else
      compute_forces(contacts_.hertz_sphere, contacts_.hertz_wall, Kick::none);
    is_set_up_      = true;
    initial_energy_ = energies().total();
    stage_times_    = {};
  }

  void Simulation::set_time_step(const double time_step)
  {
    AssertThrow(time_step > 0. && std::isfinite(time_step),
                ExcMessage("Simulation/Time step must be positive, got " + fmt(time_step) + " s."));
    settings_.time_step = time_step;
    check_time_step();
  }

  void Simulation::check_time_step()
  {
    estimate_critical_time_step();
    AssertThrow(settings_.time_step <= settings_.time_step_safety * critical_step_,
                ExcMessage("Simulation/Time step = " + fmt(settings_.time_step) +
                           " s exceeds Simulation/Time step safety (" +
                           fmt(settings_.time_step_safety) + ") x the critical step " +
                           fmt(critical_step_) + " s (" + critical_origin_ +
                           "). Set Time step <= " +
                           fmt(settings_.time_step_safety * critical_step_) + " s."));
  }

  namespace
  {
    /** The stiffest linear spring (k_n, k_t) a body of material @p mat meets: walls or any material. */
    std::pair<double, double> stiffest_linear_partner(const ContactModel &contacts, const unsigned int mat)
    {
      double kn = contacts.linear_wall[mat].normal_stiffness;
      double kt = contacts.linear_wall[mat].tangential_stiffness;
      for (unsigned int b = 0; b < contacts.n_materials; ++b)
      {
        kn = std::max(kn, contacts.linear_sphere[mat * contacts.n_materials + b].normal_stiffness);
        kt = std::max(kt, contacts.linear_sphere[mat * contacts.n_materials + b].tangential_stiffness);
      }
      return {kn, kt};
    }
  } // namespace

  void Simulation::estimate_critical_time_step()
  {
    critical_step_ = std::numeric_limits<double>::max();
    std::ostringstream origin;
    // Bonds: per sphere the sums of its bonds' translational and rotational stiffnesses. A
    // rotation θ of A about an axis across the bond bends it (k̄_n I) and shears it at the arm
    // l_A (k̄_s A l_A²); about the bond axis it twists it (k̄_s J). √(m/Σk) is conservative for
    // chains (the highest mode of a chain of springs k has ω = 2√(k/m), Σk = 2k).
    std::vector<double> bond_k(bonds_.size() > 0 ? spheres_.size() : 0, 0.),
      bond_k_rot(bond_k.size(), 0.);
    for (std::size_t k = 0; k < bonds_.size(); ++k)
    {
      const ParallelBond &law = bond_laws_[bonds_.law[k]];
      const BondSection  &sec = bonds_.section[k];
      const double kn = law.normal_stiffness * sec.area + law.contact_normal_stiffness;
      const double ks = law.shear_stiffness * sec.area + law.contact_shear_stiffness;
      for (const std::uint32_t i : {bonds_.a[k], bonds_.b[k]})
      {
        const double ri  = spheres_.radius[i], rj = spheres_.radius[i == bonds_.a[k] ? bonds_.b[k] : bonds_.a[k]];
        const double arm = bonds_.rest_length[k] * ri / (ri + rj);
        bond_k[i] += std::max(kn, ks);
        bond_k_rot[i] += std::max(law.normal_stiffness * sec.inertia + ks * arm * arm,
                                  law.shear_stiffness * sec.polar);
      }
    }
    for (std::size_t i = 0; i < spheres_.size(); ++i)
    {
      if (spheres_.motion[i] != SphereSet::Motion::free)
        continue;
      if (!bond_k.empty() && bond_k[i] > 0.)
      {
        const double dt_t = std::sqrt(spheres_.mass[i] / bond_k[i]);
        const double dt_r = std::sqrt(1. / (spheres_.inv_inertia[i] * bond_k_rot[i]));
        if (std::min(dt_t, dt_r) < critical_step_)
        {
          critical_step_ = std::min(dt_t, dt_r);
          origin.str("");
          origin << (dt_t <= dt_r ? "sqrt(m/k) of the bonds of sphere " : "sqrt(I/k_rot) of the bonds of sphere ")
                 << spheres_.global_id[i];
        }
      }
      const unsigned int mat = spheres_.material[i];
      const double       m   = spheres_.mass[i];
      const double       r   = spheres_.radius[i];
      if (contacts_.kind == ContactLawKind::linear)
      {
        const auto [kn, kt] = stiffest_linear_partner(contacts_, mat);
        // Translation sqrt(m/k_n); rotation sqrt(I/(k_t r^2)) = sqrt(0.4 m / k_t).
        const double dt_n = kn > 0. ? std::sqrt(m / kn) : std::numeric_limits<double>::max();
        const double dt_r = kt > 0. ? std::sqrt(0.4 * m / kt) : std::numeric_limits<double>::max();
        const double dt   = std::min(dt_n, dt_r);
        if (dt < critical_step_)
        {
          critical_step_ = dt;
          origin.str("");
          origin << (dt_n <= dt_r ? "sqrt(m/k_n)" : "sqrt(I/(k_t r^2))") << " of sphere "
                 << spheres_.global_id[i];
        }
      }
      else
      {
        // Rayleigh step pi r sqrt(rho/G) / (0.1631 nu + 0.8766).
        const ElasticMaterial &e   = contacts_.elastic[mat];
        const double           rho = m / (4. / 3. * M_PI * r * r * r);
        const double           G   = e.young / (2. * (1. + e.poisson));
        const double dt = M_PI * r * std::sqrt(rho / G) / (0.1631 * e.poisson + 0.8766);
        if (dt < critical_step_)
        {
          critical_step_ = dt;
          origin.str("");
          origin << "Rayleigh step of sphere " << spheres_.global_id[i];
        }
      }
    }
    // Clumps: translation sqrt(M/k), k the larger of k_n and k_t; rotation sqrt(1/(k q·I⁻¹q)),
    // since contact forces on members exert torques q = c × f̂ on the body, the larger of the
    // normal (k_n, through the member's centre) and tangential (k_t, on its surface) bounds of
    // ClumpBody::torque_compliance — for one sphere, the sphere's sqrt(I/(k_t r²)) above. (The
    // bound ρ²/I_min, ρ the bounding radius, would take the least inertia, about an elongated
    // grain's long axis, with the lever arm along that axis, which exerts no torque about it.)
    for (std::size_t c = 0; c < clumps_.size(); ++c)
    {
      const std::uint32_t first = clumps_.member[clumps_.member_offset[c]];
      const unsigned int  mat   = spheres_.material[first];
      double              kn = 0., kt = 0.;
      if (contacts_.kind == ContactLawKind::linear)
      {
        std::tie(kn, kt) = stiffest_linear_partner(contacts_, mat);
      }
      double dt = std::numeric_limits<double>::max();
      std::string what;
      const ClumpBody &shape = shapes_[clumps_.shape[c]];
      if (kn > 0. || kt > 0.)
      {
        bool rotational = false;
        dt   = shape.critical_step(clumps_.mass[c], clumps_.principal_inertia[c], kn, kt, &rotational);
        what = rotational ? "sqrt(1/(k q.I^-1.q))" : "sqrt(M/k)";
      }
      else if (contacts_.kind == ContactLawKind::hertz_mindlin)
      {
        // The Rayleigh step of the smallest member, with the clump's bulk density.
        const ElasticMaterial &e   = contacts_.elastic[mat];
        const double           rho = clumps_.mass[c] / shape.volume;
        const double           G   = e.young / (2. * (1. + e.poisson));
        const double r_min = *std::min_element(shape.member_radius.begin(), shape.member_radius.end());
        dt   = M_PI * r_min * std::sqrt(rho / G) / (0.1631 * e.poisson + 0.8766);
        what = "Rayleigh step of the smallest member";
      }
      if (dt < critical_step_)
      {
        critical_step_ = dt;
        origin.str("");
        origin << what << " of clump " << clumps_.global_id[c];
      }
    }
    critical_origin_ = origin.str();
  }

  void Simulation::set_contact_model(const ContactModel &model)
  {
    AssertThrow(model.kind == contacts_.kind && model.n_materials == contacts_.n_materials,
                ExcMessage("A contact model can be replaced only by one of the same law (" + contacts_.name() +
                           ") and number of materials."));
    contacts_ = model;
    if (is_set_up_)
      check_time_step();
  }

  std::uint32_t Simulation::add_clump_body(const ClumpBody &shape)
  {
    AssertThrow(!shape.member_offset.empty() && shape.member_offset.size() == shape.member_radius.size() &&
                  shape.volume > 0. && shape.solid_volume > 0. && shape.principal_moments.x > 0.,
                ExcMessage("Clump shape '" + shape.name +
                           "' has no members or no volume: build it with make_clump_body()."));
    shapes_.push_back(shape);
    shape_bounding_radius_.push_back(shape.bounding_radius());
    return static_cast<std::uint32_t>(shapes_.size() - 1);
  }

  std::uint8_t Simulation::add_bond_law(const ParallelBond &law)
  {
    AssertThrow(bond_laws_.size() < 255, ExcMessage("At most 255 bond laws can be registered."));
    bond_laws_.push_back({});
    set_bond_law(static_cast<std::uint8_t>(bond_laws_.size() - 1), law);
    return static_cast<std::uint8_t>(bond_laws_.size() - 1);
  }

  void Simulation::set_bond_law(const std::uint8_t index, const ParallelBond &law)
  {
    AssertThrow(index < bond_laws_.size(), ExcMessage("Bond law " + std::to_string(index) + " is not registered."));
    auto non_negative = [](const double x, const std::string &entry) {
      AssertThrow(x >= 0. && std::isfinite(x),
                  ExcMessage("Bond/" + entry + " must be >= 0 and finite, got " + fmt(x) + "."));
    };
    auto positive = [](const double x, const std::string &entry) {
      AssertThrow(x > 0. && !std::isnan(x),
                  ExcMessage("Bond/" + entry + " must be > 0 (infinite: unbreakable), got " + fmt(x) + "."));
    };
    AssertThrow(law.radius_multiplier > 0. && std::isfinite(law.radius_multiplier),
                ExcMessage("Bond/Radius multiplier must be > 0, got " + fmt(law.radius_multiplier) + "."));
    non_negative(law.normal_stiffness, "Normal stiffness");
    non_negative(law.shear_stiffness, "Shear stiffness");
    non_negative(law.contact_normal_stiffness, "Contact bond normal stiffness");
    non_negative(law.contact_shear_stiffness, "Contact bond shear stiffness");
    positive(law.tensile_strength, "Tensile strength");
    positive(law.shear_strength, "Shear strength");
    positive(law.contact_normal_strength, "Contact bond normal strength");
    positive(law.contact_shear_strength, "Contact bond shear strength");
    AssertThrow(law.softening_strain > 0. && !std::isnan(law.softening_strain),
                ExcMessage("Bond/Softening strain must be > 0 (infinite: linear), got " + fmt(law.softening_strain) +
                           "."));
    AssertThrow(law.moment_contribution >= 0. && law.moment_contribution <= 1.,
                ExcMessage("Bond/Moment contribution must lie in [0, 1], got " + fmt(law.moment_contribution) + "."));
    AssertThrow(law.has_parallel_bond() || law.has_contact_bond(),
                ExcMessage("A bond needs a stiffness: set Bond/Normal stiffness (parallel bond) or "
                           "Bond/Contact bond normal stiffness (contact bond) > 0."));
    bond_laws_[index] = law;
    for (std::size_t k = 0; k < bonds_.size(); ++k)
      if (bonds_.law[k] == index)
      {
        bonds_.section[k] = BondSection::of(law.radius_multiplier, spheres_.radius[bonds_.a[k]], spheres_.radius[bonds_.b[k]]);
        bonds_.coefficients.set(k, intact_coefficients(BondCoefficients::of(law, bonds_.section[k],
                                                                             spheres_.radius[bonds_.a[k]],
                                                                             spheres_.radius[bonds_.b[k]],
                                                                             bonds_.rest_length[k]),
                                                        bonds_.intact[k]));
      }
    if (is_set_up_)
      check_time_step();
  }

  std::size_t Simulation::add_bond(const std::size_t i, const std::size_t j, const std::uint8_t law,
                                   const std::uint32_t group, const std::uint32_t rib)
  {
    AssertThrow(!is_set_up_, ExcMessage("Bonds must be added before Simulation::setup()."));
    AssertThrow(i < spheres_.size() && j < spheres_.size() && i != j,
                ExcMessage("A bond needs two different existing spheres, got local indices " +
                           std::to_string(i) + " and " + std::to_string(j) + " of " +
                           std::to_string(spheres_.size()) + "."));
    AssertThrow(law < bond_laws_.size(),
                ExcMessage("Bond law " + std::to_string(law) + " is not registered (add_bond_law())."));
    AssertThrow(spheres_.motion[i] != SphereSet::Motion::clump_member &&
                  spheres_.motion[j] != SphereSet::Motion::clump_member,
                ExcMessage("Spheres " + std::to_string(spheres_.global_id[i]) + " and " +
                           std::to_string(spheres_.global_id[j]) +
                           ": clump members cannot be bonded (a clump is already rigid)."));
    const double d = norm(spheres_.position[j] - spheres_.position[i]);
    AssertThrow(d > 0., ExcMessage("Bonded spheres " + std::to_string(spheres_.global_id[i]) + " and " +
                                   std::to_string(spheres_.global_id[j]) + " are at the same position."));
    const std::uint8_t intact = (bond_laws_[law].has_parallel_bond() ? parallel_intact : 0) |
                                (bond_laws_[law].has_contact_bond() ? contact_intact : 0);
    bonds_.a.push_back(static_cast<std::uint32_t>(i));
    bonds_.b.push_back(static_cast<std::uint32_t>(j));
    bonds_.law.push_back(law);
    bonds_.group.push_back(group);
    bonds_.rib.push_back(rib);
    bonds_.section.push_back(
      BondSection::of(bond_laws_[law].radius_multiplier, spheres_.radius[i], spheres_.radius[j]));
    bonds_.coefficients.push_back(intact_coefficients(
      BondCoefficients::of(bond_laws_[law], bonds_.section.back(), spheres_.radius[i], spheres_.radius[j], d), intact));
    bonds_.rest_length.push_back(d);
    BondState state;
    state.normal = (1. / d) * (spheres_.position[j] - spheres_.position[i]);
    bonds_.state.push_back(state);
    bonds_.intact.push_back(intact);
    bonds_.load.push_back({});
    return bonds_.size() - 1;
  }

  void Simulation::index_bonds()
  {
    const std::size_t n = spheres_.size();
    bond_offset_.assign(n + 1, 0);
    bond_entry_.clear();
    if (bonds_.size() == 0)
      return;
    for (std::size_t k = 0; k < bonds_.size(); ++k)
      if (bonds_.intact[k])
      {
        ++bond_offset_[bonds_.a[k] + 1];
        ++bond_offset_[bonds_.b[k] + 1];
      }
    for (std::size_t i = 0; i < n; ++i)
      bond_offset_[i + 1] += bond_offset_[i];
    bond_entry_.resize(bond_offset_.back());
    std::vector<std::uint32_t> fill(bond_offset_.begin(), bond_offset_.end() - 1);
    for (std::size_t k = 0; k < bonds_.size(); ++k)
      if (bonds_.intact[k])
      {
        bond_entry_[fill[bonds_.a[k]]++] = static_cast<std::uint32_t>(2 * k);
        bond_entry_[fill[bonds_.b[k]]++] = static_cast<std::uint32_t>(2 * k + 1);
      }
  }

  void Simulation::index_moving_fixed()
  {
    moving_fixed_.clear();
    for (std::size_t i = 0; i < spheres_.size(); ++i)
      if (spheres_.motion[i] == SphereSet::Motion::fixed && norm_square(spheres_.velocity[i]) > 0.)
        moving_fixed_.push_back(static_cast<std::uint32_t>(i));
  }

  void Simulation::set_servo(const WallServo &servo)
  {
    AssertThrow(servo.wall < walls_.size(),
                ExcMessage("A servo needs an existing wall: wall " + std::to_string(servo.wall) + " of " +
                           std::to_string(walls_.size()) + "."));
    AssertThrow(std::abs(norm(servo.axis) - 1.) < 1e-9,
                ExcMessage("The servo axis of wall '" + walls_[servo.wall].name + "' must be a unit vector."));
    AssertThrow(servo.target_stress >= 0. && std::isfinite(servo.target_stress),
                ExcMessage("The servo target stress of wall '" + walls_[servo.wall].name + "' must be >= 0 Pa."));
    AssertThrow(servo.gain_factor > 0. && servo.gain_factor <= 1. && servo.max_speed > 0.,
                ExcMessage("The servo of wall '" + walls_[servo.wall].name +
                           "' needs a gain factor in (0, 1] (PFC: 0.5) and a maximum speed > 0 m/s."));
    WallServo s = servo;
    if (s.area <= 0.)
      s.area = walls_[s.wall].area();
    AssertThrow(s.integral_time >= 0. && std::isfinite(s.integral_time),
                ExcMessage("The servo integral time of wall '" + walls_[s.wall].name + "' must be >= 0 s."));
    clear_servo(s.wall);
    servos_.push_back(s);
  }

  void Simulation::clear_servo(const std::uint32_t wall)
  {
    servos_.erase(std::remove_if(servos_.begin(), servos_.end(), [&](const WallServo &s) { return s.wall == wall; }),
                  servos_.end());
  }

  double Simulation::servo_stress(const std::uint32_t wall) const
  {
    for (const WallServo &s : servos_)
      if (s.wall == wall)
        return dot(walls_[wall].force, s.axis) / s.area;
    AssertThrow(false, ExcMessage("Wall " + std::to_string(wall) + " has no servo."));
    return 0.;
  }

  void Simulation::apply_servos()
  {
    if (servos_.empty())
      return;
    // Each wall's elastic force (its contacts' springs: the force less the dashpots' part) and
    // how fast it answers the wall's velocity, k Δt per unit speed over a step. The dashpots are
    // left out of both: they answer a change of speed at once, by η per unit speed, and a servo
    // fed the total force would have to divide its gain by Σ(k Δt + η) to stay stable, which
    // with restitution 0.3 is ten times PFC's Σ k Δt; it then lagged a dilating specimen by
    // 10-20 % of σ_n for several milliseconds (docs/direct_shear.md, "Normal stress").
    const double        dt = settings_.time_step;
    std::vector<double> &response = servo_response_;
    std::vector<Vec3>   &elastic  = servo_elastic_;
    response.assign(walls_.size(), 0.); // (no allocation after the first step)
    elastic.assign(walls_.size(), Vec3{});
    for (std::size_t i = 0; i + 1 < wall_offset_.size(); ++i)
      for (std::uint32_t k = wall_offset_[i]; k < wall_offset_[i + 1]; ++k)
        if (norm_square(wall_force_[k]) > 0.)
        {
          const Vec3 spring = wall_force_[k] + wall_memory_[k].dashpot_force; // the memory is on the sphere
          elastic[wall_index_[k]] += spring;
          if (contacts_.kind == ContactLawKind::linear)
            response[wall_index_[k]] += contacts_.linear_wall[spheres_.material[i]].normal_stiffness * dt;
          else
          {
            // Hertz: the tangent stiffness at the spring force, k = (6 F E*² R)^(1/3)
            // (from F = (4/3) E* √R δ^(3/2), k = 2 E* √(R δ)); |F| with its tangential part is
            // at most √(1 + μ²) too high, k by its cube root, which only lowers the gain.
            const HertzMindlin &law = contacts_.hertz_wall[spheres_.material[i]];
            response[wall_index_[k]] +=
              std::cbrt(6. * norm(spring) * law.effective_young * law.effective_young * spheres_.radius[i]) * dt;
          }
        }
    for (WallServo &s : servos_)
    {
      Wall        &w     = walls_[s.wall];
      const double sigma = dot(elastic[s.wall], s.axis) / s.area;
      const double r     = response[s.wall];
      double speed = s.max_speed * (sigma > s.target_stress ? 1. : -1.); // no contact: approach
      if (r > 0.)
      {
        const double error = sigma - s.target_stress;
        const double next  = s.integral_time > 0. ? s.integral + error * dt / s.integral_time : 0.;
        const double want  = s.gain_factor * s.area / r * (error + next);
        speed              = std::clamp(want, -s.max_speed, s.max_speed);
        if (speed == want)
          s.integral = next;
      }
      w.velocity += (speed - dot(w.velocity, s.axis)) * s.axis;
    }
  }

  void Simulation::attach_to_wall(const std::size_t i, const std::uint32_t wall)
  {
    AssertThrow(!is_set_up_, ExcMessage("Spheres must be attached to walls before Simulation::setup()."));
    AssertThrow(i < spheres_.size() && wall < walls_.size(),
                ExcMessage("attach_to_wall(): sphere " + std::to_string(i) + " or wall " + std::to_string(wall) +
                           " does not exist (" + std::to_string(spheres_.size()) + " spheres, " +
                           std::to_string(walls_.size()) + " walls)."));
    AssertThrow(spheres_.motion[i] != SphereSet::Motion::clump_member,
                ExcMessage("A clump member cannot be attached to a wall."));
    spheres_.fix(i, walls_[wall].velocity);
    spheres_.motion[i] = SphereSet::Motion::on_wall;
    attached_.emplace_back(static_cast<std::uint32_t>(i), wall);
  }

  void Simulation::exclude_bonded_pairs(std::vector<std::uint32_t> &offset,
                                        std::vector<std::uint32_t> &partner) const
  {
    if (bond_entry_.empty())
      return;
    std::size_t kept = 0, begin = 0;
    for (std::size_t i = 0; i + 1 < offset.size(); ++i)
    {
      const std::size_t end = offset[i + 1];
      for (std::size_t p = begin; p < end; ++p)
      {
        bool bonded = false;
        for (std::uint32_t e = bond_offset_[i]; e < bond_offset_[i + 1] && !bonded; ++e)
        {
          const std::uint32_t k = bond_entry_[e] >> 1;
          bonded = (bond_entry_[e] & 1u ? bonds_.a[k] : bonds_.b[k]) == partner[p];
        }
        if (!bonded)
          partner[kept++] = partner[p];
      }
      begin         = end;
      offset[i + 1] = static_cast<std::uint32_t>(kept);
    }
    partner.resize(kept);
  }

  std::size_t Simulation::add_clump(const std::uint32_t shape_index, const double density,
                                    const Vec3 &position, const Quaternion &orientation,
                                    const std::uint64_t first_sphere_id, const Vec3 &velocity,
                                    const Vec3 &angular_velocity, const std::uint8_t material)
  {
    AssertThrow(!is_set_up_, ExcMessage("Clumps must be added before Simulation::setup()."));
    AssertThrow(shape_index < shapes_.size(),
                ExcMessage("Clump shape index " + std::to_string(shape_index) + " is not registered (" +
                           std::to_string(shapes_.size()) + " shapes)."));
    AssertThrow(density > 0. && std::isfinite(density),
                ExcMessage("A clump density must be > 0 kg/m^3, got " + fmt(density) + "."));
    const ClumpBody  &shape = shapes_[shape_index];
    const std::size_t  c     = clumps_.size();
    const double       mass  = density * shape.solid_volume;
    const Quaternion   q     = orientation.normalized();
    const Vec3         I     = (density * shape.solid_volume / shape.volume) * shape.principal_moments;
    clumps_.global_id.push_back(first_sphere_id);
    clumps_.shape.push_back(shape_index);
    clumps_.mass.push_back(mass);
    clumps_.inv_mass.push_back(1. / mass);
    clumps_.principal_inertia.push_back(I);
    clumps_.position.push_back(position);
    clumps_.velocity.push_back(velocity);
    clumps_.orientation.push_back(q);
    // L = R I Rᵀ ω.
    const RotationMatrix r(q);
    const Vec3           wb = r.apply_transpose(angular_velocity);
    clumps_.angular_momentum.push_back(r.apply({I.x * wb.x, I.y * wb.y, I.z * wb.z}));
    clumps_.force.push_back({});
    clumps_.torque.push_back({});
    for (std::size_t k = 0; k < shape.member_offset.size(); ++k)
    {
      const std::size_t i = spheres_.add(first_sphere_id + k, position + r.apply(shape.member_offset[k]),
                                         shape.member_radius[k], density, {}, {}, material);
      spheres_.make_member(i, static_cast<std::uint32_t>(c), first_sphere_id, mass, shape.member_offset[k]);
      clumps_.member.push_back(static_cast<std::uint32_t>(i));
    }
    clumps_.member_offset.push_back(static_cast<std::uint32_t>(clumps_.member.size()));
    place_members(c, c + 1, true);
    return c;
  }

  void Simulation::index_clump_members()
  {
    if (clumps_.size() == 0)
      return;
    // Clumps in the order of their members (which the locality sort keeps together), so that
    // the clump loops walk the sphere arrays front to back instead of jumping about.
    const std::size_t          n_clumps = clumps_.size();
    std::vector<std::uint32_t> first(n_clumps, 0xffffffffu);
    for (std::size_t i = 0; i < spheres_.size(); ++i)
      if (spheres_.clump[i] != SphereSet::no_clump)
        first[spheres_.clump[i]] = std::min(first[spheres_.clump[i]], static_cast<std::uint32_t>(i));
    std::vector<std::uint32_t> order(n_clumps), new_of_old(n_clumps);
    for (std::size_t c = 0; c < n_clumps; ++c)
      order[c] = static_cast<std::uint32_t>(c);
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return first[a] < first[b]; });
    for (std::size_t k = 0; k < n_clumps; ++k)
      new_of_old[order[k]] = static_cast<std::uint32_t>(k);
    clumps_.permute(order);
    for (std::size_t i = 0; i < spheres_.size(); ++i)
      if (spheres_.clump[i] != SphereSet::no_clump)
        spheres_.clump[i] = new_of_old[spheres_.clump[i]];

    std::vector<std::uint32_t> &offset = clumps_.member_offset;
    offset.assign(clumps_.size() + 1, 0);
    for (std::size_t i = 0; i < spheres_.size(); ++i)
      if (spheres_.clump[i] != SphereSet::no_clump)
        ++offset[spheres_.clump[i] + 1];
    for (std::size_t c = 0; c < clumps_.size(); ++c)
      offset[c + 1] += offset[c];
    clumps_.member.resize(offset.back());
    std::vector<std::uint32_t> fill(offset.begin(), offset.end() - 1);
    for (std::size_t i = 0; i < spheres_.size(); ++i)
      if (spheres_.clump[i] != SphereSet::no_clump)
        clumps_.member[fill[spheres_.clump[i]]++] = static_cast<std::uint32_t>(i);
  }

  void Simulation::integrate_clumps(const Kick kick)
  {
    const double dt    = settings_.time_step;
    const double alpha = settings_.local_damping;
    const Vec3   g     = settings_.gravity;
    const long   n     = static_cast<long>(clumps_.size());
    double       local = 0., max_move = 0.;
    long         bad   = -1;
    // The threads take equal contiguous ranges. (Taking eight clumps at a time through all three
    // stages, so that their member rows stay in the L1 cache, was measured 3 % slower.)
#pragma omp parallel reduction(+ : local) reduction(max : bad, max_move) if (n > settings_.min_spheres_for_threads / 8)
    {
      const long n_threads = omp_get_num_threads(), thread = omp_get_thread_num();
      const long first = n * thread / n_threads, last = n * (thread + 1) / n_threads;
      for (long c = first; c < last; ++c)
      {
        // Member forces and torques reduced to the body, in member order (deterministic).
        const Vec3 X = clumps_.position[c];
        Vec3       f = clumps_.mass[c] * g, t;
        for (std::uint32_t m = clumps_.member_offset[c]; m < clumps_.member_offset[c + 1]; ++m)
        {
          const std::uint32_t i = clumps_.member[m];
          f += spheres_.force[i];
          t += spheres_.torque[i] + cross(spheres_.position[i] - X, spheres_.force[i]);
        }
        if (alpha > 0.)
          local += apply_local_damping(alpha, clumps_.velocity[c], clumps_.angular_velocity(c), f, t, dt);
        clumps_.force[c]  = f;
        clumps_.torque[c] = t;
        if (kick == Kick::none)
          continue;
        const double h = kick == Kick::and_next_drift ? dt : 0.5 * dt;
        clumps_.velocity[c] += (h * clumps_.inv_mass[c]) * f;
        clumps_.angular_momentum[c] += h * t;
        if (kick == Kick::and_next_drift)
          clumps_.position[c] += dt * clumps_.velocity[c];
        if (!(norm_square(clumps_.velocity[c]) + norm_square(clumps_.angular_momentum[c]) <
              std::numeric_limits<double>::max()))
          bad = std::max(bad, c);
      }
      if (kick != Kick::none && bad < 0)
      {
        // The rotations side by side in SIMD lanes (each is a chain of dependent turns).
        if (kick == Kick::and_next_drift)
          free_rotations(clumps_, first, last, dt);
        max_move = place_members(first, last, kick == Kick::and_next_drift);
      }
    }
    displacement_bound_ += max_move;
    dissipated_local_ += local;
    if (bad >= 0)
    {
      std::ostringstream msg;
      msg << "Non-finite force or motion at step " << step_ << " (t = " << time_ << " s) on clump "
          << clumps_.global_id[bad] << ". Likely cause: the time step is too large for the contact "
          << "stiffness (critical step " << fmt(critical_step_) << " s), or clumps were "
          << "generated overlapping.";
      AssertThrow(false, ExcMessage(msg.str()));
    }
  }

  void Simulation::check_initial_state()
  {
    double      worst = 0.;
    std::string where;
    for (std::size_t i = 0; i < spheres_.size(); ++i)
      for (std::uint32_t p = pair_offset_[i]; p < pair_offset_[i + 1]; ++p)
      {
        const std::uint32_t j       = pair_partner_[p];
        const double        overlap = spheres_.radius[i] + spheres_.radius[j] -
                               norm(spheres_.position[j] - spheres_.position[i]);
        const double ratio = overlap / std::min(spheres_.radius[i], spheres_.radius[j]);
        if (ratio > worst)
        {
          worst = ratio;
          where = "spheres " + std::to_string(spheres_.global_id[i]) + " and " +
                  std::to_string(spheres_.global_id[j]);
        }
      }
    AssertThrow(worst <= settings_.max_initial_overlap,
                ExcMessage("Spheres overlap heavily at the start: " + where + " overlap by " +
                           fmt(100. * worst) + " % of the smaller radius (limit " +
                           fmt(100. * settings_.max_initial_overlap) +
                           " %). Check the particle input (units must be metres) or spread the "
                           "spheres out."));
  }

  void Simulation::adapt_skin()
  {
    if (!settings_.adaptive_skin)
    {
      skin_ = settings_.skin;
      return;
    }
    if (step_ <= step_at_rebuild_) // no steps since the last lists: nothing measured
      return;
    // Over the interval, no sphere moved more than displacement_bound_ and no wall more than
    // wall_travel_since_rebuild_; at that pace the lists last target_rebuild_interval steps when
    // half the skin covers both. (The rebuild test itself is unchanged, so a sudden speed-up
    // only brings the next rebuild sooner.)
    const double per_step =
      (displacement_bound_ + wall_travel_since_rebuild_) / static_cast<double>(step_ - step_at_rebuild_);
    skin_ = std::clamp(2. * target_rebuild_interval * per_step, 0.1 * settings_.skin, settings_.skin);
  }

  void Simulation::rebuild_neighbor_lists()
  {
    const std::size_t n = spheres_.size();
    adapt_skin();

    // Contact history to carry over: (owner gid-free key by local index) -> xi, for pairs and
    // wall contacts that were in contact. Local indices change if the spheres are re-sorted.
    std::vector<std::uint32_t> new_of_old(n);
    for (std::size_t i = 0; i < n; ++i)
      new_of_old[i] = static_cast<std::uint32_t>(i);

    search_.bin(spheres_.position, spheres_.radius, skin_);
    if (settings_.sort_for_locality)
    {
      const std::vector<std::uint32_t> order =
        search_.locality_order(clumps_.size() > 0 ? &spheres_.clump : nullptr);
      spheres_.permute(order);
      for (std::size_t k = 0; k < n; ++k)
        new_of_old[order[k]] = static_cast<std::uint32_t>(k);
      index_clump_members();
      bonds_.renumber_spheres(new_of_old);
      for (auto &[i, w] : attached_)
        i = new_of_old[i];
      search_.bin(spheres_.position, spheres_.radius, skin_);
    }
    clumps_.find_consecutive();

    // Old active contacts, in rows by (new) owner index: partner, history and last force (so
    // that contacts() stays exact between a rebuild and the next force pass).
    struct Carried
    {
      std::uint32_t partner;
      Vec3          xi;
      PairForce     force;
      ContactMemory memory;
    };
    std::vector<std::uint32_t> old_offset(n + 1, 0);
    std::vector<Carried>       old;
    {
      std::vector<std::uint32_t> owner;
      std::vector<Carried>       items;
      for (std::size_t p = 0; p < pair_partner_.size(); ++p)
        if (pair_active_[p])
        {
          owner.push_back(new_of_old[pair_owner_[p]]);
          items.push_back({new_of_old[pair_partner_[p]], pair_xi_[p], pair_force_[p], pair_memory_[p]});
        }
      for (const std::uint32_t i : owner)
        ++old_offset[i + 1];
      for (std::size_t i = 0; i < n; ++i)
        old_offset[i + 1] += old_offset[i];
      old.resize(items.size());
      std::vector<std::uint32_t> fill(old_offset.begin(), old_offset.end() - 1);
      for (std::size_t k = 0; k < items.size(); ++k)
        old[fill[owner[k]]++] = items[k];
    }
    auto find_old = [&](const std::uint32_t i, const std::uint32_t j) -> const Carried * {
      for (std::uint32_t k = old_offset[i]; k < old_offset[i + 1]; ++k)
        if (old[k].partner == j)
          return &old[k];
      return nullptr;
    };

    NeighborSearch::PairRows rows;
    search_.find_pairs(spheres_.position, spheres_.radius, rows,
                       clumps_.size() > 0 ? &spheres_.clump : nullptr);
    index_bonds();
    exclude_bonded_pairs(rows.offset, rows.partner);
    pair_offset_.swap(rows.offset);
    pair_partner_.swap(rows.partner);
    const std::size_t n_pairs = pair_partner_.size();
    pair_owner_.resize(n_pairs);
    pair_xi_.assign(n_pairs, Vec3{});
    pair_force_.assign(n_pairs, PairForce{});
    pair_memory_.assign(n_pairs, ContactMemory{});
    pair_active_.assign(n_pairs, 0);
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t p = pair_offset_[i]; p < pair_offset_[i + 1]; ++p)
      {
        pair_owner_[p]        = static_cast<std::uint32_t>(i);
        const std::uint32_t j = pair_partner_[p];
        // The old pair may be stored from either side; reversed, xi and the force on the
        // owner change sign (n × F does not: both factors flip).
        if (const Carried *c = find_old(static_cast<std::uint32_t>(i), j))
        {
          pair_xi_[p]     = c->xi;
          pair_force_[p]  = c->force;
          pair_memory_[p] = c->memory;
          pair_active_[p] = 1;
        }
        else if (const Carried *c2 = find_old(j, static_cast<std::uint32_t>(i)))
        {
          pair_xi_[p]     = -c2->xi;
          pair_force_[p]  = {-c2->force.force, c2->force.n_cross_f};
          pair_memory_[p] = {-c2->memory.dashpot_force, -c2->memory.rolling_moment};
          pair_active_[p] = 1;
        }
      }

    // Transposed rows: for each sphere, the pairs in which it is the partner.
    partner_offset_.assign(n + 1, 0);
    for (const std::uint32_t j : pair_partner_)
      ++partner_offset_[j + 1];
    for (std::size_t i = 0; i < n; ++i)
      partner_offset_[i + 1] += partner_offset_[i];
    partner_pair_.resize(n_pairs);
    {
      std::vector<std::uint32_t> fill(partner_offset_.begin(), partner_offset_.end() - 1);
      for (std::size_t p = 0; p < n_pairs; ++p)
        partner_pair_[fill[pair_partner_[p]]++] = static_cast<std::uint32_t>(p);
    }

    // Sphere–wall candidates (walls are few: a direct test of each), with the history, force
    // and contact point of active wall contacts carried over.
    struct CarriedWall
    {
      std::uint32_t wall;
      Vec3          xi, force, point;
      ContactMemory memory;
    };
    std::vector<std::uint32_t> old_wall_offset(n + 1, 0);
    std::vector<CarriedWall>   old_wall;
    {
      std::vector<std::uint32_t> sphere;
      std::vector<CarriedWall>   items;
      for (std::size_t i_old = 0; i_old + 1 < wall_offset_.size(); ++i_old)
        for (std::uint32_t k = wall_offset_[i_old]; k < wall_offset_[i_old + 1]; ++k)
          if (norm_square(wall_force_[k]) > 0. || norm_square(wall_xi_[k]) > 0.)
          {
            sphere.push_back(new_of_old[i_old]);
            items.push_back({wall_index_[k], wall_xi_[k], wall_force_[k], wall_point_[k], wall_memory_[k]});
          }
      for (const std::uint32_t i : sphere)
        ++old_wall_offset[i + 1];
      for (std::size_t i = 0; i < n; ++i)
        old_wall_offset[i + 1] += old_wall_offset[i];
      old_wall.resize(items.size());
      std::vector<std::uint32_t> fill(old_wall_offset.begin(), old_wall_offset.end() - 1);
      for (std::size_t k = 0; k < items.size(); ++k)
        old_wall[fill[sphere[k]]++] = items[k];
    }
    wall_offset_.assign(n + 1, 0);
    wall_index_.clear();
    wall_xi_.clear();
    wall_force_.clear();
    wall_point_.clear();
    wall_memory_.clear();
    for (std::size_t i = 0; i < n; ++i)
    {
      const Vec3   x   = spheres_.position[i];
      const double cut = spheres_.radius[i] + skin_;
      for (std::uint32_t w = 0; w < walls_.size(); ++w)
        if (norm_square(walls_[w].closest_point(x) - x) < cut * cut)
        {
          CarriedWall carried{w, {}, {}, {}, {}};
          for (std::uint32_t k = old_wall_offset[i]; k < old_wall_offset[i + 1]; ++k)
            if (old_wall[k].wall == w)
              carried = old_wall[k];
          wall_index_.push_back(w);
          wall_xi_.push_back(carried.xi);
          wall_force_.push_back(carried.force);
          wall_point_.push_back(carried.point);
          wall_memory_.push_back(carried.memory);
        }
      wall_offset_[i + 1] = static_cast<std::uint32_t>(wall_index_.size());
    }

    index_moving_fixed();

    spheres_.position_at_rebuild = spheres_.position;
    wall_travel_since_rebuild_   = 0.;
    wall_displacement_at_rebuild_.resize(walls_.size());
    wall_vertex_displacement_at_rebuild_.resize(walls_.size());
    for (std::size_t k = 0; k < walls_.size(); ++k)
    {
      wall_displacement_at_rebuild_[k]        = walls_[k].displacement;
      wall_vertex_displacement_at_rebuild_[k] = walls_[k].vertex_displacement;
    }
    bonds_broke_                 = false;
    displacement_bound_          = 0.;
    step_at_rebuild_             = step_;
    ++n_rebuilds_;
  }

  unsigned int Simulation::choose_face_contacts(const std::size_t i, std::uint32_t (&chosen)[8],
                                                Vec3 (&chosen_point)[8]) const
  {
    constexpr unsigned int capacity = 16;
    constexpr double       cos_merge = 0.8660254037844386; // cos 30°
    const Vec3             x = spheres_.position[i];
    const double           r = spheres_.radius[i];
    std::uint32_t          candidate[capacity];
    double                 distance_sq[capacity];
    Vec3                   normal[capacity], point[capacity];
    unsigned int           n = 0;
    for (std::uint32_t k = wall_offset_[i]; k < wall_offset_[i + 1] && n < capacity; ++k)
    {
      const Wall &wall = walls_[wall_index_[k]];
      if (!wall.deformable())
        continue;
      const Vec3   c    = wall.closest_point(x);
      const Vec3   dx   = c - x;
      const double d_sq = norm_square(dx);
      if (d_sq >= r * r || d_sq == 0.)
        continue;
      // Insertion by distance. Distances equal to 1e-9 keep the wall order: a sphere over a
      // shared edge has the same closest point on both triangles up to round-off, and which
      // one it picks must not follow round-off (1 and 2 FE ranks differ there).
      unsigned int j = n++;
      for (; j > 0 && distance_sq[j - 1] > d_sq * (1. + 1e-9); --j)
      {
        candidate[j]   = candidate[j - 1];
        distance_sq[j] = distance_sq[j - 1];
        normal[j]      = normal[j - 1];
        point[j]       = point[j - 1];
      }
      candidate[j]   = k;
      distance_sq[j] = d_sq;
      normal[j]      = (1. / std::sqrt(d_sq)) * dx;
      point[j]       = c;
    }
    unsigned int n_chosen = 0;
    Vec3         chosen_normal[8];
    for (unsigned int q = 0; q < n && n_chosen < 8; ++q)
    {
      bool distinct = true;
      for (unsigned int a = 0; distinct && a < n_chosen; ++a)
        distinct = dot(normal[q], chosen_normal[a]) < cos_merge;
      if (distinct)
      {
        chosen[n_chosen]          = candidate[q];
        chosen_point[n_chosen]    = point[q];
        chosen_normal[n_chosen++] = normal[q];
      }
    }
    return n_chosen;
  }

  void Simulation::add_wall_totals(const std::uint32_t first, const std::uint32_t last)
  {
    for (std::uint32_t k = first; k < last; ++k)
    {
      Wall &w = walls_[wall_index_[k]];
      w.force += wall_force_[k];
      w.moment += cross(wall_point_[k] - wall_centroid_[wall_index_[k]], wall_force_[k]);
      if (w.deformable() && norm_square(wall_force_[k]) > 0.)
      {
        const std::array<double, 3> weight = w.barycentric_weights(wall_point_[k]);
        for (unsigned int j = 0; j < 3; ++j)
          w.vertex_force[j] += weight[j] * wall_force_[k];
      }
    }
  }

  template <typename Law>
  Simulation::SphereLoad Simulation::add_wall_contacts(const std::size_t i, const std::vector<Law> &wall_laws,
                                                       const bool has_deformable_walls, SphereLoad load)
  {
    Vec3   &f = load.force, &t = load.torque;
    double &friction = load.friction, &viscous = load.viscous;
    const double        dt    = settings_.time_step;
    const Vec3         *x     = spheres_.position.data();
    const Vec3         *v     = spheres_.velocity.data();
    const Vec3         *omega = spheres_.angular_velocity.data();
    const double       *r     = spheres_.radius.data();
    const double       *inv_m = spheres_.inv_mass.data();
    const std::uint8_t *mat   = spheres_.material.data();
    std::uint32_t       face_contact[8];
    Vec3                face_contact_point[8];
    // Contacts with deformable triangles (the coupling's images of FE faces), chosen first:
    // each touching triangle's closest point (in its face, on an edge or at a vertex),
    // nearest first, and one is dropped when its normal lies within 30° of a nearer one's.
    // Over an edge or corner of a flat or slightly folded surface a sphere then touches once,
    // and continuously as it moves across (a face, the shared edge on a convex fold, the
    // nearer face on a concave one); in a corner of the cavity (90°) it touches each face.
    unsigned int n_face_contacts = 0;
    if (has_deformable_walls)
      n_face_contacts = choose_face_contacts(i, face_contact, face_contact_point);
    for (std::uint32_t k = wall_offset_[i]; k < wall_offset_[i + 1]; ++k)
    {
      const Wall &wall     = walls_[wall_index_[k]];
      bool        touching = true;
      Vec3        c;
      if (!wall.deformable())
        c = wall.closest_point(x[i]);
      else
      {
        unsigned int q = 0;
        while (q < n_face_contacts && face_contact[q] != k)
          ++q;
        touching = q < n_face_contacts;
        if (touching)
          c = face_contact_point[q]; // its closest point, from choose_face_contacts()
        else if (norm_square(wall_force_[k]) > 0.)
          c = wall.closest_point(x[i]); // for the contact that just opened
        else
        {
          wall_xi_[k] = {};
          continue;
        }
      }
      const Vec3   dx   = c - x[i];
      const double d_sq = norm_square(dx);
      if (!touching || d_sq >= r[i] * r[i] || d_sq == 0.)
      {
        if (norm_square(wall_force_[k]) > 0.) // the contact just opened
        {
          const Vec3 normal = d_sq > 0. ? (1. / std::sqrt(d_sq)) * dx : wall.unit_normal();
          ContactDissipation diss;
          close_contact(wall_memory_[k], wall.velocity_at(c) - v[i] - r[i] * cross(omega[i], normal), dt, diss);
          viscous += diss.viscous;
        }
        wall_force_[k] = {};
        wall_xi_[k]    = {};
        continue;
      }
      const double d      = std::sqrt(d_sq);
      const Vec3   normal = (1. / d) * dx;
      const Vec3   point  = x[i] + (r[i] - 0.5 * (r[i] - d)) * normal;
      // A deformable wall moves at the contact point as its vertices say (the same point
      // splits the force onto them below, so its work is Σ_vertices F_k·v_k exactly).
      const Vec3   v_c    = wall.velocity_at(point) - v[i] - r[i] * cross(omega[i], normal);
      ContactDissipation diss;
      const Vec3 fc = contact_force(wall_laws[mat[i]], normal, r[i] - d, r[i], inv_m[i], v_c, dt,
                                    wall_xi_[k], wall_memory_[k], diss);
      f += fc;
      t += r[i] * cross(normal, fc);
      wall_force_[k] = -fc;
      wall_point_[k] = point;
      friction += diss.friction;
      viscous += diss.viscous;
    }
    return load;
  }

  template <typename Law>
  void Simulation::compute_forces(const std::vector<Law> &sphere_laws,
                                  const std::vector<Law> &wall_laws, const Kick kick)
  {
    const double       dt        = settings_.time_step;
    const unsigned int n_mat     = contacts_.n_materials;
    const long         n_spheres = static_cast<long>(spheres_.size());

    Vec3               *x     = spheres_.position.data();
    Vec3               *v     = spheres_.velocity.data();
    Vec3               *omega = spheres_.angular_velocity.data();
    const double       *r     = spheres_.radius.data();
    const double       *inv_m = spheres_.inv_mass.data();
    const double       *inv_i = spheres_.inv_inertia.data();
    const std::uint8_t *mat   = spheres_.material.data();
    Vec3               *force  = spheres_.force.data();
    Vec3               *torque = spheres_.torque.data();
    // Local restrict pointers: through `this` the compiler must assume the stores below may
    // alias the vectors' data pointers and reloads them in every iteration.
    PairForce *__restrict pair_force           = pair_force_.data();
    Vec3 *__restrict pair_xi                   = pair_xi_.data();
    ContactMemory *__restrict pair_memory      = pair_memory_.data();
    std::uint8_t *__restrict pair_active       = pair_active_.data();
    const std::uint32_t *__restrict pair_offset  = pair_offset_.data();
    const std::uint32_t *__restrict pair_partner = pair_partner_.data();
    const std::uint32_t *__restrict partner_offset = partner_offset_.data();
    const std::uint32_t *__restrict partner_pair   = partner_pair_.data();

    if (in_contact_.size() != spheres_.size())
      in_contact_.assign(spheres_.size(), 0);
    std::uint8_t *in_contact = in_contact_.data();

    double friction = 0., viscous = 0., local = 0.;
    double clock = seconds_now();
    // The stage ending now: its time is added to @p stage, and the clock restarts.
    auto lap = [&clock](double &stage) {
      const double now = seconds_now();
      stage += now - clock;
      clock = now;
    };

    // Pass 1, per owner sphere: the forces of its pairs (rows are contiguous), stored per pair.
    // No write conflicts, and no per-sphere sums: pass 2 reads each pair from both sides.
#pragma omp parallel for schedule(static) reduction(+ : friction, viscous) if (n_spheres > settings_.min_spheres_for_threads)
    for (long i = 0; i < n_spheres; ++i)
    {
      const Vec3   xi_pos = x[i];
      const double ri     = r[i];
      for (std::uint32_t p = pair_offset[i]; p < pair_offset[i + 1]; ++p)
      {
        const std::uint32_t j    = pair_partner[p];
        const Vec3          dx   = x[j] - xi_pos;
        const double        d_sq = norm_square(dx);
        const double        cut  = ri + r[j];
        if (d_sq >= cut * cut)
        {
          if (pair_active[p]) // the contact just opened: book the last dashpot share, forget
          {
            const Vec3 normal = (1. / std::sqrt(d_sq)) * dx;
            const Vec3 v_c    = v[j] - v[i] - cross(ri * omega[i] + r[j] * omega[j], normal);
            ContactDissipation diss;
            close_contact(pair_memory[p], v_c, dt, diss);
            viscous += diss.viscous;
            pair_active[p] = 0;
            pair_xi[p]     = {};
          }
          continue;
        }
        const double d         = std::sqrt(d_sq);
        const Vec3   normal    = (1. / d) * dx;
        const Vec3   v_c       = v[j] - v[i] - cross(ri * omega[i] + r[j] * omega[j], normal);
        ContactDissipation diss;
        const Law &law = sphere_laws[mat[i] * n_mat + mat[j]];
        const Vec3 f   = contact_force(law, normal, cut - d, ri * r[j] / cut, inv_m[i] + inv_m[j], v_c, dt,
                                       pair_xi[p], pair_memory[p], diss);
        if (law.rolling_friction > 0.) // the moment stays in the pair's memory for pass 2
          rolling_moment(law, normal, cut - d, ri * r[j] / cut, omega[i] - omega[j], dt, pair_memory[p], diss);
        pair_force[p]  = {f, cross(normal, f)};
        pair_active[p] = 1;
        // j may belong to another thread's range: relaxed atomic stores (plain moves on x86).
        __atomic_store_n(&in_contact[i], std::uint8_t{1}, __ATOMIC_RELAXED);
        __atomic_store_n(&in_contact[j], std::uint8_t{1}, __ATOMIC_RELAXED);
        friction += diss.friction;
        viscous += diss.viscous;
      }
    }

    lap(stage_times_.pairs);
    if (bonds_.size() > 0)
    {
      bond_breaks_.resize(bonds_.size());
      compute_bond_loads(kick != Kick::none);
      lap(stage_times_.bonds);
    }
    const double        *bond_load_col    = bonds_.load.data();
    const std::size_t    bond_load_stride = bonds_.load.stride();
    const std::uint32_t *bond_offset  = bond_offset_.data();
    const std::uint32_t *bond_entry   = bond_entry_.data();
    const bool           has_bonds    = !bond_entry_.empty();

    // Pass 2, per sphere: its pairs as owner, then as partner (a fixed order), bonds, wall contacts,
    // gravity, local damping, then the kicks (and drift) of velocity Verlet. Reading the owner
    // rows again costs less than storing and reloading per-sphere sums (48 bytes each way).
    const Vec3  *gravity_of   = gravity_of_material_.data();
    const double alpha        = settings_.local_damping;
    const bool   has_rolling  = std::any_of(sphere_laws.begin(), sphere_laws.end(),
                                            [](const Law &law) { return law.rolling_friction > 0.; });
    const bool   has_deformable_walls =
      std::any_of(walls_.begin(), walls_.end(), [](const Wall &w) { return w.deformable(); });
    long         bad          = -1;
    double       max_speed_sq = 0.;

    // The walls' totals are summed at the end of this pass (see there).
    std::vector<Vec3> &centroid = wall_centroid_;
    centroid.resize(walls_.size());
    for (std::size_t w = 0; w < walls_.size(); ++w)
    {
      walls_[w].force        = {};
      walls_[w].moment       = {};
      walls_[w].vertex_force = {};
      centroid[w]            = walls_[w].centroid();
    }

#pragma omp parallel reduction(+ : friction, viscous, local) reduction(max : bad, max_speed_sq) \
  if (n_spheres > settings_.min_spheres_for_threads)
    {
      // Equal contiguous ranges, as schedule(static) would give, but known to the wall sums below.
      const long n_threads = omp_get_num_threads(), thread = omp_get_thread_num();
      const long begin = n_spheres * thread / n_threads, end = n_spheres * (thread + 1) / n_threads;
      for (long i = begin; i < end; ++i)
      {
        const SphereSet::Motion motion = spheres_.motion[i];
        Vec3 f = motion == SphereSet::Motion::free ? spheres_.mass[i] * gravity_of[mat[i]] : Vec3{};
        Vec3       nf;
        const bool touches = in_contact[i] != 0; // most candidates in a Verlet list do not
        if (touches)
        {
          for (std::uint32_t p = pair_offset[i]; p < pair_offset[i + 1]; ++p)
            if (pair_active[p])
            {
              f += pair_force[p].force;
              nf += pair_force[p].n_cross_f;
            }
          for (std::uint32_t k = partner_offset[i]; k < partner_offset[i + 1]; ++k)
          {
            // The 1-byte flag stays in cache; reading the 48-byte force of an open pair would not.
            const std::uint32_t p = partner_pair[k];
            if (!pair_active[p])
              continue;
            f -= pair_force[p].force;
            nf += pair_force[p].n_cross_f;
          }
          in_contact[i] = 0;
        }
        Vec3 t = r[i] * nf;
        if (has_rolling && touches) // rolling moments: +M on the owner, −M on the partner
        {
          for (std::uint32_t p = pair_offset[i]; p < pair_offset[i + 1]; ++p)
            if (pair_active[p])
              t += pair_memory[p].rolling_moment;
          for (std::uint32_t k = partner_offset[i]; k < partner_offset[i + 1]; ++k)
            if (pair_active[partner_pair[k]])
              t -= pair_memory[partner_pair[k]].rolling_moment;
        }
        if (has_bonds)
          for (std::uint32_t e = bond_offset[i]; e < bond_offset[i + 1]; ++e)
          {
            const BondLoad load = Columns<BondLoad>::load(bond_load_col, bond_load_stride, bond_entry[e] >> 1);
            if (bond_entry[e] & 1u)
            {
              f -= load.force_on_a;
              t += load.torque_on_b;
            }
            else
            {
              f += load.force_on_a;
              t += load.torque_on_a;
            }
          }

        if (wall_offset_[i] < wall_offset_[i + 1])
        {
          // By value and back: passed by reference, f and t would live in memory for the whole loop.
          const SphereLoad load =
            add_wall_contacts(static_cast<std::size_t>(i), wall_laws, has_deformable_walls, {f, t, friction, viscous});
          f        = load.force;
          t        = load.torque;
          friction = load.friction;
          viscous  = load.viscous;
        }

        // The sphere's own motion, from here on in registers: after the stores of force[i] and
        // torque[i] the compiler would reload v[i] (the arrays may alias), and a reload of the
        // kicked velocity stored component-wise misses store forwarding (~40 % of this pass).
        Vec3 vi = v[i], wi = omega[i];
        if (alpha > 0. && motion == SphereSet::Motion::free) // clumps: on the body, in integrate_clumps()
          local += apply_local_damping(alpha, vi, wi, f, t, dt);

        if (kick != Kick::and_next_drift || motion != SphereSet::Motion::free)
        {
          // Fused steps need not store the total: only the state between calls of run_steps()
          // is observed (saves 48 bytes a sphere a step); clumps reduce their members' totals,
          // and a fixed sphere's total is its reaction (and its work on the system).
          force[i]  = f;
          torque[i] = t;
        }
        if (kick != Kick::none && motion == SphereSet::Motion::free)
        {
          // Second half kick of this step; fused with the first half kick and the drift of the
          // next step when another step follows (same arithmetic, one pass less).
          const double h = kick == Kick::and_next_drift ? dt : 0.5 * dt;
          vi += (h * inv_m[i]) * f;
          wi += (h * inv_i[i]) * t;
          v[i]     = vi;
          omega[i] = wi;
        }
        if (kick == Kick::and_next_drift && (motion == SphereSet::Motion::free || motion == SphereSet::Motion::fixed))
          x[i] += dt * vi; // a fixed sphere moves at its prescribed velocity; on a wall, with it
        // The speed bounds the displacement for the Verlet-skin test, and doubles as the check
        // for a non-finite state: a NaN or infinity in a force or torque reaches v or ω at once.
        const double speed_sq = norm_square(vi);
        if (!(speed_sq + norm_square(wi) < std::numeric_limits<double>::max()))
          bad = std::max(bad, i);
        max_speed_sq = std::max(max_speed_sq, speed_sq); // a NaN leaves it as it is
      }

      // Wall totals: each thread adds its spheres' wall contacts, one thread after the other, so
      // the sum runs in entry order exactly as a serial loop (bitwise the same on any number of
      // threads), and each thread reads the entries it has just written. A serial loop after the
      // pass read the other thread's entries out of its cache: 12 % of the dense box's 2-thread
      // run time, all of it spent by one thread.
#pragma omp for ordered schedule(static, 1)
      for (long q = 0; q < n_threads; ++q)
      {
#pragma omp ordered
        add_wall_totals(wall_offset_[begin], wall_offset_[end]);
      }
    }
    lap(stage_times_.spheres);
    if (kick == Kick::and_next_drift)
      displacement_bound_ += std::sqrt(max_speed_sq) * dt;

    if (bad >= 0)
    {
      std::ostringstream msg;
      msg << "Non-finite force or motion at step " << step_ << " (t = " << time_ << " s) on sphere "
          << spheres_.global_id[bad] << " at (" << x[bad].x << ", " << x[bad].y << ", "
          << x[bad].z << ") m. Likely cause: the time step is too large for the contact "
          << "stiffness (critical step " << fmt(critical_step_) << " s), or spheres were "
          << "generated overlapping or at coincident positions.";
      AssertThrow(false, ExcMessage(msg.str()));
    }

    if (clumps_.size() > 0)
    {
      integrate_clumps(kick);
      lap(stage_times_.clumps);
    }

    for (const auto &[i, w] : attached_) // what the clamps hold
    {
      walls_[w].force += force[i];
      walls_[w].moment += cross(x[i] - centroid[w], force[i]);
    }

    dissipated_friction_ += friction;
    dissipated_viscous_ += viscous;
    dissipated_local_ += local;
  }

  template <typename Law>
  void Simulation::advance(const std::vector<Law> &sphere_laws, const std::vector<Law> &wall_laws,
                           const std::uint64_t n_steps, const std::function<void(std::uint64_t)> *before_step)
  {
    if (n_steps == 0)
      return;
    const double dt        = settings_.time_step;
    const long   n_spheres = static_cast<long>(spheres_.size());

    // First half kick and drift of the first step; later ones are fused into the force pass.
#pragma omp parallel for schedule(static) if (n_spheres > settings_.min_spheres_for_threads)
    for (long i = 0; i < n_spheres; ++i)
    {
      if (spheres_.motion[i] == SphereSet::Motion::free)
      {
        spheres_.velocity[i] += (0.5 * dt * spheres_.inv_mass[i]) * spheres_.force[i];
        spheres_.angular_velocity[i] += (0.5 * dt * spheres_.inv_inertia[i]) * spheres_.torque[i];
      }
      if (spheres_.motion[i] == SphereSet::Motion::free || spheres_.motion[i] == SphereSet::Motion::fixed)
        spheres_.position[i] += dt * spheres_.velocity[i];
    }
    double max_speed_sq = 0.;
    for (long i = 0; i < n_spheres; ++i)
      max_speed_sq = std::max(max_speed_sq, norm_square(spheres_.velocity[i]));
    displacement_bound_ += std::sqrt(max_speed_sq) * dt;
    for (std::size_t c = 0; c < clumps_.size(); ++c)
    {
      clumps_.velocity[c] += (0.5 * dt * clumps_.inv_mass[c]) * clumps_.force[c];
      clumps_.angular_momentum[c] += (0.5 * dt) * clumps_.torque[c];
      clumps_.position[c] += dt * clumps_.velocity[c];
    }
    free_rotations(clumps_, 0, clumps_.size(), dt);
    displacement_bound_ += place_members(0, clumps_.size(), true);

    const bool has_deformable_walls =
      std::any_of(walls_.begin(), walls_.end(), [](const Wall &w) { return w.deformable(); });
    for (std::uint64_t s = 0; s < n_steps; ++s)
    {
      if (before_step)
        (*before_step)(s);
      // Walls: servo velocities from the last forces, the work done on the spheres over this
      // step, then the move.
      apply_servos();
      // The walls' travel since the rebuild from their displacements, so that a wall moved by
      // hand between runs (Wall::translate()) is accounted for too.
      wall_displacement_at_rebuild_.resize(walls_.size(), Vec3{});
      wall_vertex_displacement_at_rebuild_.resize(walls_.size(), std::array<Vec3, 3>{});
      double travel = 0.;
      for (std::size_t k = 0; k < walls_.size(); ++k)
      {
        Wall &w = walls_[k];
        if (w.deformable())
        {
          // Σ_contacts F·v(point) = Σ_vertices F_k·v_k (the velocity is linear over the
          // triangle). Impulse and work by the trapezoidal rule, as velocity Verlet kicks:
          // half with the forces at the start of the step here, half with those at its end
          // after compute_forces().
          for (unsigned int v = 0; v < 3; ++v)
          {
            work_by_walls_ -= 0.5 * dot(w.vertex_force[v], w.vertex_velocity[v]) * dt;
            w.vertex_impulse[v] += (0.5 * dt) * w.vertex_force[v];
          }
          w.move_vertices(dt);
          // No point of the triangle moves farther than its farthest vertex.
          for (unsigned int v = 0; v < 3; ++v)
            travel = std::max(travel, norm(w.vertex_displacement[v] - wall_vertex_displacement_at_rebuild_[k][v]));
          continue;
        }
        work_by_walls_ -= dot(w.force, w.velocity) * dt;
        w.translate(dt * w.velocity);
        travel = std::max(travel, norm(w.displacement - wall_displacement_at_rebuild_[k]));
      }
      wall_travel_since_rebuild_ = travel;
      for (const auto &[i, w] : attached_) // clamped spheres move with their walls
      {
        spheres_.velocity[i] = walls_[w].velocity;
        spheres_.position[i] += dt * spheres_.velocity[i];
      }
      for (const std::uint32_t i : moving_fixed_)
        work_by_walls_ -= dot(spheres_.force[i], spheres_.velocity[i]) * dt;

      // Rebuild when a sphere may have used up half the skin: the running bound Σ max|v| Δt
      // costs nothing; only when it says so are the real displacements measured.
      const double half_skin = 0.5 * skin_ - wall_travel_since_rebuild_;
      if (bonds_broke_ || displacement_bound_ > half_skin)
      {
        const double start = seconds_now();
        if (bonds_broke_) // broken pairs become contact candidates
          rebuild_neighbor_lists();
        else
        {
          displacement_bound_ = max_displacement();
          if (displacement_bound_ > half_skin)
            rebuild_neighbor_lists();
        }
        stage_times_.rebuilds += seconds_now() - start;
      }

      compute_forces(sphere_laws, wall_laws, s + 1 < n_steps ? Kick::and_next_drift : Kick::second_half);
      if (has_deformable_walls)
        for (Wall &w : walls_)
          if (w.deformable())
            for (unsigned int v = 0; v < 3; ++v)
            {
              work_by_walls_ -= 0.5 * dot(w.vertex_force[v], w.vertex_velocity[v]) * dt;
              w.vertex_impulse[v] += (0.5 * dt) * w.vertex_force[v];
            }
      ++step_;
      time_ += dt;
    }
  }

  double Simulation::max_displacement() const
  {
    const long n       = static_cast<long>(spheres_.size());
    double     max_sq  = 0.;
#pragma omp parallel for schedule(static) reduction(max : max_sq) if (n > settings_.min_spheres_for_threads)
    for (long i = 0; i < n; ++i)
      max_sq = std::max(max_sq, norm_square(spheres_.position[i] - spheres_.position_at_rebuild[i]));
    return std::sqrt(max_sq);
  }

  void Simulation::run_steps(const std::uint64_t n_steps)
  {
    run_steps(n_steps, {});
  }

  void Simulation::run_steps(const std::uint64_t n_steps, const std::function<void(std::uint64_t)> &before_step)
  {
    AssertThrow(is_set_up_, ExcMessage("Simulation::setup() must be called before run_steps()."));
    const std::function<void(std::uint64_t)> *callback = before_step ? &before_step : nullptr;
    const double start = seconds_now();
    if (contacts_.kind == ContactLawKind::linear)
      advance(contacts_.linear_sphere, contacts_.linear_wall, n_steps, callback);
    else
      advance(contacts_.hertz_sphere, contacts_.hertz_wall, n_steps, callback);
    stage_times_.total += seconds_now() - start;
  }

  template <typename Law>
  double Simulation::elastic_energy(const std::vector<Law> &sphere_laws,
                                    const std::vector<Law> &wall_laws) const
  {
    // Normal spring energy plus 0.5 k_t |xi|^2 with the current k_t, over the active contacts.
    double             e     = 0.;
    const unsigned int n_mat = contacts_.n_materials;
    const auto        &r     = spheres_.radius;
    for (const ContactRecord &c : contacts())
    {
      const std::uint32_t i     = c.sphere;
      const double        r_eff = c.is_wall ? r[i] : r[i] * r[c.other] / (r[i] + r[c.other]);
      const Law          &law   = c.is_wall ?
                                    wall_laws[spheres_.material[i]] :
                                    sphere_laws[spheres_.material[i] * n_mat + spheres_.material[c.other]];
      e += law.normal_energy(c.overlap, r_eff) +
           0.5 * law.normal(c.overlap, r_eff).tangential_stiffness * norm_square(c.tangential_displacement) +
           rolling_energy(law, c.rolling_moment, c.overlap, r_eff);
    }
    return e;
  }

  double Simulation::gravitational_energy() const
  {
    double e = 0.;
    for (std::size_t i = 0; i < spheres_.size(); ++i)
      if (spheres_.motion[i] == SphereSet::Motion::free)
        e -= spheres_.mass[i] * dot(gravity_of_material_[spheres_.material[i]], spheres_.position[i]);
    for (std::size_t c = 0; c < clumps_.size(); ++c)
      e -= clumps_.mass[c] * dot(settings_.gravity, clumps_.position[c]);
    return e;
  }

  void Simulation::set_gravity(const Vec3 &gravity)
  {
    const double before = gravitational_energy();
    settings_.gravity   = gravity;
    update_gravity_of_material();
    initial_energy_ += gravitational_energy() - before;
  }

  EnergyBalance Simulation::energies() const
  {
    EnergyBalance b;
    // Free spheres only: members move with their clump, and fixed spheres' motion is
    // prescribed (their work on the rest is booked with the walls').
    for (std::size_t i = 0; i < spheres_.size(); ++i)
      if (spheres_.motion[i] == SphereSet::Motion::free)
      {
        const double m = spheres_.mass[i];
        b.kinetic_translational += 0.5 * m * norm_square(spheres_.velocity[i]);
        b.kinetic_rotational += 0.5 / spheres_.inv_inertia[i] * norm_square(spheres_.angular_velocity[i]);
      }
    b.gravitational = gravitational_energy();
    for (std::size_t k = 0; k < bonds_.size(); ++k)
      if (bonds_.intact[k])
        b.bond_elastic += bond_energy(bond_laws_[bonds_.law[k]], bonds_.section[k], bonds_.state[k],
                                      norm(spheres_.position[bonds_.b[k]] - spheres_.position[bonds_.a[k]]) -
                                        bonds_.rest_length[k],
                                      bonds_.rest_length[k], bonds_.intact[k]);
    b.released_by_breakage = released_by_breakage_;
    for (std::size_t c = 0; c < clumps_.size(); ++c)
    {
      b.kinetic_translational += 0.5 * clumps_.mass[c] * norm_square(clumps_.velocity[c]);
      b.kinetic_rotational += clumps_.rotational_energy(c);
    }
    b.elastic = contacts_.kind == ContactLawKind::linear ?
                  elastic_energy(contacts_.linear_sphere, contacts_.linear_wall) :
                  elastic_energy(contacts_.hertz_sphere, contacts_.hertz_wall);
    b.dissipated_friction      = dissipated_friction_;
    b.dissipated_viscous       = dissipated_viscous_;
    b.dissipated_local_damping = dissipated_local_;
    b.work_by_walls            = work_by_walls_;
    return b;
  }

  std::vector<ContactRecord> Simulation::contacts() const
  {
    std::vector<ContactRecord> out;
    const auto &x = spheres_.position;
    const auto &r = spheres_.radius;
    for (std::size_t p = 0; p < pair_partner_.size(); ++p)
    {
      const std::uint32_t i = pair_owner_[p], j = pair_partner_[p];
      const Vec3          dx = x[j] - x[i];
      const double        d  = norm(dx);
      const double        overlap = r[i] + r[j] - d;
      if (overlap <= 0. || d == 0.)
        continue;
      if (!pair_active_[p])
        continue;
      const Vec3 n = (1. / d) * dx;
      out.push_back({i, j, false, n, x[i] + (r[i] - 0.5 * overlap) * n, pair_force_[p].force, overlap,
                     pair_xi_[p], pair_memory_[p].rolling_moment});
    }
    for (std::size_t i = 0; i + 1 < wall_offset_.size(); ++i)
      for (std::uint32_t k = wall_offset_[i]; k < wall_offset_[i + 1]; ++k)
      {
        const Wall &wall = walls_[wall_index_[k]];
        // A deformable triangle the time loop did not choose (choose_face_contacts) holds no force.
        if (wall.deformable() && norm_square(wall_force_[k]) == 0.)
          continue;
        const Vec3 c = wall.closest_point(x[i]);
        const double d  = norm(c - x[i]);
        const double overlap = r[i] - d;
        if (overlap <= 0. || d == 0.)
          continue;
        out.push_back({static_cast<std::uint32_t>(i), wall_index_[k], true, (1. / d) * (c - x[i]),
                       wall_point_[k], -wall_force_[k], overlap, wall_xi_[k], {}});
      }
    return out;
  }

  std::size_t Simulation::memory_consumption() const
  {
    // Per pair: partner, partner entry and its pair index, spring, force, memory, active flag.
    const std::size_t pairs = pair_partner_.capacity() * (3 * sizeof(std::uint32_t) + sizeof(Vec3) + sizeof(PairForce) +
                                                          sizeof(ContactMemory) + sizeof(std::uint8_t));
    const std::size_t rows  = (pair_offset_.capacity() + partner_offset_.capacity() + wall_offset_.capacity()) *
                               sizeof(std::uint32_t) +
                             in_contact_.capacity();
    const std::size_t walls =
      wall_index_.capacity() * (sizeof(std::uint32_t) + 3 * sizeof(Vec3) + sizeof(ContactMemory));
    return spheres_.memory_consumption() + clumps_.memory_consumption() + bonds_.memory_consumption() +
           pairs + rows + walls;
  }
} // namespace interlock::dem
