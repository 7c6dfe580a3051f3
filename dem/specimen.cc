#include <dem/specimen.h>
#include <dem/format.h>
#include <dem/progress.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <sstream>

namespace interlock::dem
{
  using dealii::ExcMessage;

  namespace
  {
    ContactModel with_friction(ContactModel model, const double mu)
    {
      for (LinearSpring &l : model.linear_sphere)
        l.friction = mu;
      for (HertzMindlin &h : model.hertz_sphere)
        h.friction = mu;
      return model;
    }

    /** Bounding spheres placed so far, hashed in cells of the largest diameter. */
    class PlacementGrid
    {
    public:
      PlacementGrid(const Vec3 &lo, const Vec3 &hi, const double cell)
        : lo_(lo)
        , h_(cell)
      {
        for (int k = 0; k < 3; ++k)
          n_[k] = std::max(1, static_cast<int>((hi[k] - lo[k]) / cell) + 1);
        cells_.resize(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]);
      }

      bool fits(const Vec3 &x, const double r) const
      {
        int c[3];
        cell_of(x, c);
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx)
            {
              const int a = c[0] + dx, b = c[1] + dy, d = c[2] + dz;
              if (a < 0 || b < 0 || d < 0 || a >= n_[0] || b >= n_[1] || d >= n_[2])
                continue;
              for (const std::size_t k : cells_[index(a, b, d)])
              {
                const double cut = r + radius_[k];
                if (norm_square(centre_[k] - x) < cut * cut)
                  return false;
              }
            }
        return true;
      }

      void add(const Vec3 &x, const double r)
      {
        int c[3];
        cell_of(x, c);
        cells_[index(c[0], c[1], c[2])].push_back(centre_.size());
        centre_.push_back(x);
        radius_.push_back(r);
      }

    private:
      void cell_of(const Vec3 &x, int c[3]) const
      {
        for (int k = 0; k < 3; ++k)
          c[k] = std::clamp(static_cast<int>((x[k] - lo_[k]) / h_), 0, n_[k] - 1);
      }
      std::size_t index(const int a, const int b, const int d) const
      {
        return (static_cast<std::size_t>(d) * n_[1] + b) * n_[0] + a;
      }

      Vec3                                  lo_;
      double                                h_;
      int                                   n_[3];
      std::vector<std::vector<std::size_t>> cells_;
      std::vector<Vec3>                     centre_;
      std::vector<double>                   radius_;
    };

    double kinetic_energy(const Simulation &sim)
    {
      double e = 0.;
      const ClumpSet &c = sim.clumps();
      for (std::size_t k = 0; k < c.size(); ++k)
        e += 0.5 * c.mass[k] * norm_square(c.velocity[k]) + c.rotational_energy(k);
      return e;
    }
  } // namespace

  Quaternion uniform_rotation(const double u1, const double u2, const double u3)
  {
    const double a = std::sqrt(1. - u1), b = std::sqrt(u1);
    return Quaternion{a * std::sin(2. * M_PI * u2), a * std::cos(2. * M_PI * u2), b * std::sin(2. * M_PI * u3),
                      b * std::cos(2. * M_PI * u3)}
      .normalized();
  }

  double solid_volume(const Simulation &simulation)
  {
    double          solid = 0.;
    const ClumpSet &c     = simulation.clumps();
    for (std::size_t k = 0; k < c.size(); ++k)
      solid += simulation.clump_bodies()[c.shape[k]].solid_volume;
    const SphereSet &s = simulation.spheres();
    for (std::size_t i = 0; i < s.size(); ++i)
      if (s.clump[i] == SphereSet::no_clump)
        solid += 4. / 3. * M_PI * std::pow(s.radius[i], 3);
    return solid;
  }

  double platen_porosity(const Simulation &simulation, const Vec3 &box_lo, const Vec3 &box_hi)
  {
    const double z_top  = simulation.walls()[5].vertex(0).z;
    const double volume = (box_hi.x - box_lo.x) * (box_hi.y - box_lo.y) * (z_top - box_lo.z);
    return 1. - solid_volume(simulation) / volume;
  }

  double body_coordination_number(const Simulation &simulation)
  {
    // Grains are the bodies that move: fixed spheres (a geogrid held in place while the
    // specimen is deposited around it) are neither counted nor touched.
    const SphereSet &s     = simulation.spheres();
    const auto       grain = [&s](const std::size_t i) { return s.motion[i] == SphereSet::Motion::free ||
                                                                 s.motion[i] == SphereSet::Motion::clump_member; };
    std::set<std::pair<std::uint64_t, std::uint64_t>> touching;
    for (const ContactRecord &c : simulation.contacts())
      if (!c.is_wall && grain(c.sphere) && grain(c.other))
        touching.insert(std::minmax(s.body[c.sphere], s.body[c.other]));
    std::set<std::uint64_t> bodies;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (grain(i))
        bodies.insert(s.body[i]);
    return bodies.empty() ? 0. : 2. * touching.size() / bodies.size();
  }

  namespace
  {
    /** Whether the sphere (@p x, @p r) reaches into one of (@p centre, @p radius): see clump_reaches_into(). */
    bool sphere_reaches_into(const Vec3 &x, const double r, const std::vector<Vec3> &centre,
                             const std::vector<double> &radius, const double slack)
    {
      for (std::size_t j = 0; j < centre.size(); ++j)
      {
        const double reach = r + radius[j] - slack * std::min(r, radius[j]);
        if (norm_square(x - centre[j]) < reach * reach)
          return true;
      }
      return false;
    }
  } // namespace

  bool clump_reaches_into(const Simulation &simulation, const std::size_t clump, const std::vector<Vec3> &centre,
                          const std::vector<double> &radius, const double slack)
  {
    const ClumpSet  &c = simulation.clumps();
    const SphereSet &s = simulation.spheres();
    for (std::uint32_t m = c.member_offset[clump]; m < c.member_offset[clump + 1]; ++m)
      if (sphere_reaches_into(s.position[c.member[m]], s.radius[c.member[m]], centre, radius, slack))
        return true;
    return false;
  }

  std::string SpecimenReport::summary() const
  {
    std::ostringstream out;
    out << n_grains << " grains (" << n_spheres << " spheres), height " << fmt(1e3 * height, "%.1f")
        << " mm\n"
        << "porosity " << fmt(porosity, "%.4f") << " (as deposited " << fmt(deposited_porosity, "%.4f")
        << "), dry unit weight " << fmt(1e-3 * dry_unit_weight, "%.2f")
        << " kN/m^3, coordination number " << fmt(coordination_number, "%.2f") << "\n"
        << "platen stress " << fmt(1e-3 * platen_stress, "%.2f") << " kPa; simulated " << fmt(deposition_time)
        << " s deposition, " << fmt(compaction_time) << " s compaction, " << fmt(total_time) << " s in all\n";
    if (layered)
      out << "in two layers: the lower one levelled at " << fmt(1e3 * layer_top, "%.1f") << " mm (tamped to "
          << fmt(1e3 * tamped_to, "%.1f") << " mm at " << fmt(1e-3 * tamping_stress, "%.1f") << " kPa), " << n_lower
          << " grains; " << n_struck_off << " struck off above the level and " << n_moved_up
          << " reaching above it or into obstacles after tamping were deposited with the upper layer\n";
    return out.str();
  }

  std::unique_ptr<Simulation> prepare_specimen(const SpecimenParameters &p, const ContactModel &model,
                                               const SimulationSettings &settings, SpecimenReport &report,
                                               const std::function<void(const std::string &)> &progress)
  {
    const Vec3 size = p.box_hi - p.box_lo;
    AssertThrow(size.x > 0. && size.y > 0. && size.z > 0.,
                ExcMessage("Specimen/Box: the upper corner must lie above the lower one in x, y and z."));
    AssertThrow(!p.shapes.empty(), ExcMessage("Specimen: no grain shapes given (Specimen/Templates)."));
    AssertThrow(!p.diameters.empty(), ExcMessage("Specimen: no grains to place (check the grading and the box)."));
    AssertThrow(p.density > 0., ExcMessage("Specimen/Density must be > 0 kg/m^3, got " + fmt(p.density) + "."));
    AssertThrow(p.target_porosity >= 0. && p.target_porosity < 1.,
                ExcMessage("Specimen/Target porosity must lie in [0, 1), got " + fmt(p.target_porosity) + "."));
    AssertThrow(p.deposition_friction >= 0.,
                ExcMessage("Specimen/Deposition friction must be >= 0, got " + fmt(p.deposition_friction) + "."));
    const double gen_height = p.generation_height > 0. ? p.generation_height : 2. * size.z;
    const double g          = norm(settings.gravity);
    AssertThrow(g > 0., ExcMessage("Specimen preparation needs gravity (Simulation/Gravity)."));
    AssertThrow(p.obstacle_centre.size() == p.obstacle_radius.size(),
                ExcMessage("Specimen: obstacle centres and radii differ in number."));
    AssertThrow(!p.compaction_friction || *p.compaction_friction >= 0.,
                ExcMessage("Specimen/Compaction friction must be >= 0, got " + fmt(p.compaction_friction.value_or(0.)) +
                           "."));
    const ContactModel deposition_model = with_friction(model, p.deposition_friction);
    const ContactModel compaction_model = with_friction(model, p.compaction_friction.value_or(p.deposition_friction));

    // (1) Random sequential addition, largest grains first.
    std::mt19937_64                        rng(p.seed);
    std::uniform_real_distribution<double> u(0., 1.);
    std::vector<std::size_t>               order(p.diameters.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return p.diameters[a] > p.diameters[b]; });
    // The largest bounding radius per diameter, and the mean bounding-sphere volume of a grain
    // of diameter d, bound_volume_per_d3 d³ (its shape is drawn uniformly from the templates).
    double max_bound = 0., bound_volume_per_d3 = 0.;
    for (const ClumpBody &s : p.shapes)
    {
      const double bound = s.bounding_radius() / s.equivalent_diameter();
      max_bound = std::max(max_bound, bound);
      bound_volume_per_d3 += 4. / 3. * M_PI * bound * bound * bound / p.shapes.size();
    }
    const double d_max  = p.diameters[order.front()];
    const double margin = 2. * max_bound * d_max;

    // Two layers: see SpecimenParameters::layer_top.
    const bool layered = p.layer_top.has_value() || !p.obstacle_centre.empty();
    double     z_level = p.box_hi.z;
    if (p.layer_top)
      z_level = *p.layer_top;
    else
      for (std::size_t k = 0; k < p.obstacle_centre.size(); ++k)
        z_level = std::min(z_level, p.obstacle_centre[k].z - p.obstacle_radius[k]);
    AssertThrow(!layered || (z_level > p.box_lo.z && z_level < p.box_hi.z),
                ExcMessage("Specimen: the lower layer's top (" + fmt(1e3 * z_level) + " mm) must lie inside the box (" +
                           fmt(1e3 * p.box_lo.z) + " to " + fmt(1e3 * p.box_hi.z) + " mm)."));
    AssertThrow(p.layer_overfill >= 0., ExcMessage("Specimen: the layer overfill must be >= 0, got " +
                                                   fmt(p.layer_overfill) + "."));
    const double lower_share =
      layered ? std::clamp((z_level - p.box_lo.z) / size.z * (1. + p.layer_overfill), 0., 1.) : 1.;
    std::vector<double> lower, upper; // grain diameters (m), largest first
    {
      double all = 0., below = 0.;
      for (const std::size_t k : order)
      {
        const double m = std::pow(p.diameters[k], 3);
        all += m;
        if (below < lower_share * all)
          lower.push_back(p.diameters[k]), below += m;
        else
          upper.push_back(p.diameters[k]);
      }
    }

    double        mass    = 0.;
    std::uint64_t next_id = 0;
    // Add a grain of shape @p body at (@p x, @p q), counting its ids and mass.
    const auto add_grain = [&](Simulation &s, const ClumpBody &body, const Vec3 &x, const Quaternion &q) {
      s.add_clump(s.add_clump_body(body), p.density, x, q, next_id);
      next_id += body.member_offset.size();
      mass += p.density * body.solid_volume;
    };
    // Generate grains of diameters @p grains in [lo, hi] without overlap with what `grid` holds.
    // A region's height is @p share × the Generation height (the share of the grains' volume it
    // holds) plus @p fixed, or the box height where that is more. Random sequential addition of
    // equal spheres cannot fill more than 38 % of a region (its jamming limit, φ ≈ 0.383:
    // Torquato, Uche & Stillinger 2006, Phys. Rev. E 74, 061308), and with a bounded number of
    // attempts it stops earlier: the paper tier's lower layer (70 % of its mass in one size
    // class) at a Generation height of 0.6 m jammed after 21,624 of 48,652 grains, at 36 %; the
    // default tier fills 29 %. A region the grains' bounding spheres would fill beyond jam_fill
    // is refused before any grain is placed; both messages suggest a height for good_fill.
    constexpr double jam_fill = 0.38, good_fill = 0.30;
    const auto generate = [&](Simulation &s, const std::vector<double> &grains, const Vec3 &lo, const Vec3 &hi,
                              PlacementGrid &grid, const double share, const double fixed) {
      const double area   = (hi.x - lo.x) * (hi.y - lo.y);
      const double height = hi.z - lo.z;
      double bound_volume = 0.;
      for (const double d : grains)
        bound_volume += bound_volume_per_d3 * d * d * d;
      const double fill = bound_volume / (area * height);
      // The Generation height whose region holds the grains at @p target fill (clamped or not).
      const auto height_for = [&](const double target) {
        return (bound_volume / (target * area) - fixed) / share;
      };
      if (progress)
        progress("specimen: generating " + std::to_string(grains.size()) + " grains in a region " +
                 fmt(1e3 * height, "%.0f") + " mm high; their bounding spheres fill " + fmt(100. * fill, "%.1f") +
                 " % of it");
      AssertThrow(fill <= jam_fill,
                  ExcMessage("Specimen/Generation height = " + fmt(gen_height) + " m: the " +
                             std::to_string(grains.size()) + " grains' bounding spheres would fill " +
                             fmt(100. * fill, "%.0f") + " % of their generation region (" + fmt(1e3 * height, "%.0f") +
                             " mm high), beyond the " + fmt(100. * jam_fill, "%.0f") +
                             " % at which random placement jams. Set Specimen/Generation height to " +
                             fmt(height_for(good_fill), "%.3g") + " m (a fill of " +
                             fmt(100. * good_fill, "%.0f") + " %)."));
      double placed_volume = 0.;
      for (std::size_t n = 0; n < grains.size(); ++n)
      {
        const double d = grains[n];
        AssertThrow(d > 0. && std::isfinite(d), ExcMessage("Specimen: grain diameters must be > 0 m."));
        const std::size_t shape_index = std::min<std::size_t>(p.shapes.size() - 1, static_cast<std::size_t>(u(rng) * p.shapes.size()));
        const ClumpBody   shape = scaled(p.shapes[shape_index], d / p.shapes[shape_index].equivalent_diameter());
        const double      R     = shape.bounding_radius();
        bool              placed = false;
        for (int attempt = 0; attempt < 2000 && !placed; ++attempt)
        {
          Vec3 x;
          for (int c = 0; c < 3; ++c)
            x[c] = lo[c] + R + u(rng) * (hi[c] - lo[c] - 2. * R);
          const Quaternion q = uniform_rotation(u(rng), u(rng), u(rng));
          if (hi.x - lo.x < 2. * R || hi.y - lo.y < 2. * R || !grid.fits(x, R))
            continue;
          grid.add(x, R);
          add_grain(s, shape, x, q);
          placed_volume += 4. / 3. * M_PI * R * R * R;
          placed = true;
        }
        if (!placed)
        {
          // These grains jam at the fill reached: aim at 80 % of it, and at least 20 % more height.
          const double reached = placed_volume / (area * height);
          const double better  = std::max(1.2 * gen_height, height_for(std::min(good_fill, 0.8 * reached)));
          AssertThrow(false, ExcMessage("Specimen: grain " + std::to_string(n + 1) + " of " +
                                        std::to_string(grains.size()) + " (d = " + fmt(1e3 * d) +
                                        " mm) does not fit into the generation region without overlap: the " +
                                        std::to_string(n) + " placed fill " + fmt(100. * reached, "%.0f") +
                                        " % of it with their bounding spheres. Raise Specimen/Generation height "
                                        "(now " + fmt(gen_height) + " m) to " + fmt(better, "%.3g") +
                                        " m, or place fewer grains."));
        }
      }
    };
    const auto new_simulation = [&](const Vec3 &hi) {
      auto s = std::make_unique<Simulation>(deposition_model, settings);
      for (const Wall &w : box_walls(p.box_lo, hi))
        s->walls().push_back(w);
      return s;
    };
    const auto add_obstacles = [&](Simulation &s, PlacementGrid &grid) {
      for (std::size_t k = 0; k < p.obstacle_centre.size(); ++k)
      {
        const std::size_t i = s.spheres().add(next_id++, p.obstacle_centre[k], p.obstacle_radius[k], p.density);
        s.spheres().fix(i);
        grid.add(p.obstacle_centre[k], p.obstacle_radius[k]);
      }
    };

    double       elapsed = 0.; // s simulated before the current simulation (the lower layer)
    double       e_rest  = 0.;
    const double dt      = settings.time_step;
    const std::uint64_t block = std::max<std::uint64_t>(100, static_cast<std::uint64_t>(0.002 / dt));
    std::unique_ptr<Simulation> sim;
    // After each block of steps: the time limit, and a progress line every 30 s of wall time
    // (PhaseProgress::report() for @p remaining and @p at_rest).
    const auto   start_wall = std::chrono::steady_clock::now();
    PhaseProgress phase_progress(progress, "specimen");
    const auto check_time = [&](const char *phase, const double remaining, const bool at_rest) {
      AssertThrow(elapsed + sim->time() <= p.max_time,
                  ExcMessage("Specimen: " + std::string(phase) + " did not finish within Specimen/Maximum time = " +
                             fmt(p.max_time) + " s of simulated time (kinetic energy " + fmt(kinetic_energy(*sim)) +
                             " J, at rest below " + fmt(e_rest) + " J). Raise it, or raise the local damping."));
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_wall).count();
      if (phase_progress.due(wall))
        phase_progress.report(wall, phase, elapsed + sim->time(), sim->step_number(), kinetic_energy(*sim), e_rest,
                              std::max(0., remaining), at_rest);
    };
    // (2) Deposition until at rest (after the grains have had time to fall from @p height).
    const auto deposit = [&](const double height, const char *phase) {
      const double fall_time = std::sqrt(2. * height / g);
      while (sim->time() < fall_time || kinetic_energy(*sim) > e_rest)
      {
        sim->run_steps(block);
        check_time(phase, fall_time - sim->time(), true);
      }
    };
    // At rest when E_kin < rest_criterion × (mass of the grains in the box) g d̄.
    const double d_mean = std::accumulate(p.diameters.begin(), p.diameters.end(), 0.) / p.diameters.size();

    const double area   = size.x * size.y;
    const auto   stress = [&]() { return std::abs(sim->walls()[5].force.z) / area; };
    const std::uint64_t fine = std::max<std::uint64_t>(10, static_cast<std::uint64_t>(2e-4 / dt));
    const auto diameter = [](const Simulation &s, const std::size_t k) {
      // (setup() may have reordered the clumps: the diameter is the body's own.)
      return s.clump_bodies()[s.clumps().shape[k]].equivalent_diameter();
    };
    const auto highest_point = [](const Simulation &s, const std::size_t k) {
      double z = -1e300;
      for (std::uint32_t m = s.clumps().member_offset[k]; m < s.clumps().member_offset[k + 1]; ++m)
      {
        const std::uint32_t i = s.clumps().member[m];
        z = std::max(z, s.spheres().position[i].z + s.spheres().radius[i]);
      }
      return z;
    };

    if (layered)
    {
      std::shared_ptr<const LowerLayer> layer = p.lower_layer;
      const auto same = [](const Vec3 &a, const Vec3 &b) { return a.x == b.x && a.y == b.y && a.z == b.z; };
      if (layer)
      {
        AssertThrow(layer->diameters == p.diameters && layer->layer_top == z_level && layer->seed == p.seed &&
                      same(layer->box_lo, p.box_lo) && same(layer->box_hi, p.box_hi),
                    ExcMessage("Specimen: the lower layer given was prepared for other grains, another level or "
                               "another box; prepare it again."));
      }
      else
      {
        auto made = std::make_shared<LowerLayer>();
        // The lower layer in a region sized by its share of the generation height.
        const double height_a = std::max(size.z, lower_share * gen_height + margin);
        const Vec3   hi_a{p.box_hi.x, p.box_hi.y, p.box_lo.z + height_a};
        sim = new_simulation(hi_a);
        PlacementGrid grid_a(p.box_lo, hi_a, margin);
        generate(*sim, lower, p.box_lo, hi_a, grid_a, lower_share, margin);
        sim->setup();
        e_rest = p.rest_criterion * mass * g * d_mean;
        deposit(height_a, "deposition of the lower layer");

        // Strike off what lies above the level, then tamp the rest down to it with the top wall
        // (at the compaction friction).
        std::vector<std::size_t> keep;
        for (std::size_t k = 0; k < sim->clumps().size(); ++k)
          if (sim->clumps().position[k].z <= z_level)
            keep.push_back(k);
          else
            upper.push_back(diameter(*sim, k));
        made->n_struck_off = lower.size() - keep.size();
        if (progress)
          progress("specimen: lower layer of " + std::to_string(lower.size()) + " grains deposited at t = " +
                   fmt(sim->time()) + " s; " + std::to_string(made->n_struck_off) + " above the level at " +
                   fmt(1e3 * (z_level - p.box_lo.z), "%.1f") + " mm struck off");
        {
          auto t  = new_simulation(hi_a);
          next_id = 0;
          mass    = 0.;
          for (const std::size_t k : keep)
            add_grain(*t, sim->clump_bodies()[sim->clumps().shape[k]], sim->clumps().position[k],
                      sim->clumps().orientation[k]);
          elapsed += sim->time();
          sim = std::move(t);
        }
        sim->setup();
        sim->set_contact_model(compaction_model);
        e_rest = p.rest_criterion * mass * g * d_mean;
        Wall  &tamper = sim->walls()[5];
        double z_top  = p.box_lo.z;
        for (std::size_t k = 0; k < sim->clumps().size(); ++k)
          z_top = std::max(z_top, highest_point(*sim, k));
        if (z_top > z_level)
        {
          tamper.translate({0., 0., z_top + 1e-3 * d_mean - tamper.vertex(0).z});
          sim->rebuild_now();
          tamper.velocity = {0., 0., -p.platen_speed};
          while (tamper.vertex(0).z > z_level && stress() < p.max_platen_stress)
          {
            sim->run_steps(fine);
            check_time("tamping of the lower layer", (tamper.vertex(0).z - z_level) / p.platen_speed, false);
          }
          tamper.velocity      = {};
          made->tamping_stress = stress();
          made->tamped_to      = tamper.vertex(0).z;
          if (progress && made->tamped_to > z_level)
            progress("specimen: warning: the tamper stopped " + fmt(1e3 * (made->tamped_to - z_level), "%.2f") +
                     " mm above the level at Specimen/Maximum platen stress: the lower layer holds more grains than "
                     "fit below it at this density, and those still above it leave holes in its surface. Lower "
                     "Specimen/Layer overfill (or raise Specimen/Estimated porosity, if it sized the grains).");
          // Lift it off and let the layer rebound and settle.
          tamper.translate({0., 0., hi_a.z - tamper.vertex(0).z});
          const double t1 = sim->time();
          while (sim->time() - t1 < 0.01 || kinetic_energy(*sim) > e_rest)
          {
            sim->run_steps(block);
            check_time("settling of the tamped lower layer", 0.01 - (sim->time() - t1), true);
          }
        }
        else
          made->tamped_to = z_top;

        // Grains still reaching above the level go to the upper layer (within the tamper's
        // overshoot and the layer's elastic rebound: a geogrid on it moves up what it overlaps).
        const double tolerance = 0.1 * d_mean;
        for (std::size_t k = 0; k < sim->clumps().size(); ++k)
          if (highest_point(*sim, k) > z_level + tolerance)
            made->upper.push_back(diameter(*sim, k));
          else
          {
            made->body.push_back(sim->clump_bodies()[sim->clumps().shape[k]]);
            made->position.push_back(sim->clumps().position[k]);
            made->orientation.push_back(sim->clumps().orientation[k]);
          }
        made->upper.insert(made->upper.end(), upper.begin(), upper.end());
        made->rng            = rng;
        made->simulated_time = elapsed + sim->time();
        made->diameters      = p.diameters;
        made->layer_top      = z_level;
        made->seed           = p.seed;
        made->box_lo         = p.box_lo;
        made->box_hi         = p.box_hi;
        layer                = std::move(made);
      }
      rng     = layer->rng;
      upper   = layer->upper;
      elapsed = layer->simulated_time;
      report.layered        = true;
      report.lower_layer    = layer;
      report.layer_top      = z_level;
      report.tamped_to      = layer->tamped_to;
      report.tamping_stress = layer->tamping_stress;
      report.n_struck_off   = layer->n_struck_off;

      // The obstacles on it; grains reaching into one go to the upper layer.
      double z_top = z_level;
      for (std::size_t k = 0; k < p.obstacle_centre.size(); ++k)
        z_top = std::max(z_top, p.obstacle_centre[k].z + p.obstacle_radius[k]);
      next_id = 0;
      mass    = 0.;
      std::vector<std::size_t> kept;
      for (std::size_t k = 0; k < layer->body.size(); ++k)
      {
        const ClumpBody &body  = layer->body[k];
        bool             reach = false;
        double           top   = -1e300;
        for (std::size_t m = 0; m < body.member_offset.size(); ++m)
        {
          const Vec3 x = layer->position[k] + rotate(layer->orientation[k], body.member_offset[m]);
          top   = std::max(top, x.z + body.member_radius[m]);
          reach = reach || sphere_reaches_into(x, body.member_radius[m], p.obstacle_centre, p.obstacle_radius, 0.);
        }
        if (reach)
          upper.push_back(body.equivalent_diameter());
        else
          kept.push_back(k), z_top = std::max(z_top, top);
      }
      report.n_lower    = kept.size();
      report.n_moved_up = lower.size() - report.n_struck_off - kept.size();
      std::stable_sort(upper.begin(), upper.end(), std::greater<>());
      double upper_share = 0., all = 0.;
      for (const double d : upper)
        upper_share += d * d * d;
      for (const double d : p.diameters)
        all += d * d * d;
      upper_share /= all;

      const double height_b = z_top - p.box_lo.z + upper_share * gen_height + margin;
      const Vec3   lo_b{p.box_lo.x, p.box_lo.y, z_top};
      const Vec3   hi_b{p.box_hi.x, p.box_hi.y, p.box_lo.z + std::max(size.z, height_b)};
      auto         b = new_simulation(hi_b);
      PlacementGrid grid_b(lo_b, hi_b, margin);
      add_obstacles(*b, grid_b);
      for (const std::size_t k : kept)
        add_grain(*b, layer->body[k], layer->position[k], layer->orientation[k]);
      generate(*b, upper, lo_b, hi_b, grid_b, upper_share, margin);
      sim = std::move(b);
      if (progress)
        progress("specimen: lower layer " + std::string(p.lower_layer ? "reused: " : "") + "tamped to " +
                 fmt(1e3 * (report.tamped_to - p.box_lo.z), "%.1f") + " mm at " +
                 fmt(1e-3 * report.tamping_stress, "%.1f") + " kPa, " + std::to_string(report.n_lower) +
                 " grains kept, " + std::to_string(report.n_moved_up) + " more reaching above the level" +
                 (p.obstacle_centre.empty() ? "" : " or into the obstacles") + " moved up; " +
                 (p.obstacle_centre.empty() ? "" : "obstacles placed; ") + std::to_string(upper.size()) +
                 " grains generated above");
    }
    else
    {
      const Vec3 gen_hi{p.box_hi.x, p.box_hi.y, p.box_lo.z + gen_height};
      sim = new_simulation(gen_hi);
      PlacementGrid grid(p.box_lo, gen_hi, margin);
      generate(*sim, lower, p.box_lo, gen_hi, grid, 1., 0.); // every grain (lower_share = 1)
    }
    report.n_grains  = sim->clumps().size();
    report.n_spheres = sim->spheres().size();
    if (progress)
      progress("specimen: " + std::to_string(report.n_grains) + " grains (" + std::to_string(report.n_spheres) +
               " spheres) generated, " + fmt(mass) + " kg");
    sim->setup();
    e_rest = p.rest_criterion * mass * g * d_mean;
    deposit(sim->walls()[5].vertex(0).z - p.box_lo.z, "deposition");
    report.deposition_time = elapsed + sim->time();
    if (progress)
      progress("specimen: deposited at t = " + fmt(report.deposition_time) + " s (" + fmt(sim->time(), "%.3f") +
               " s for this deposit), grains at rest");

    // (3) Lower the platen until the target porosity (or first contact).
    Wall        &platen = sim->walls()[5];
    const double contact_stress = 0.01 * mass * g / area; // 1 % of the grains' weight
    // Jump the platen down to just above the highest grain: no need to simulate the descent.
    double z_top = p.box_lo.z;
    for (std::size_t i = 0; i < sim->spheres().size(); ++i)
      z_top = std::max(z_top, sim->spheres().position[i].z + sim->spheres().radius[i]);
    platen.translate({0., 0., z_top + 1e-3 * d_mean - platen.vertex(0).z});
    sim->rebuild_now();
    report.deposited_porosity = platen_porosity(*sim, p.box_lo, p.box_hi);
    // (By more than the 0.005 that the compaction itself may overshoot the target.)
    if (progress && p.target_porosity > 0. && report.deposited_porosity < p.target_porosity - 0.005)
      progress("specimen: warning: the deposit is already denser (porosity " + fmt(report.deposited_porosity, "%.4f") +
               ") than Specimen/Target porosity = " + fmt(p.target_porosity, "%.4f") +
               ", and the platen cannot loosen it: specimens meant to share a porosity will not. Raise "
               "Specimen/Deposition friction for looser deposits (Specimen/Compaction friction keeps the "
               "compaction's), or lower the target.");
    sim->set_contact_model(compaction_model);
    platen.velocity = {0., 0., -p.platen_speed};
    const double t0 = sim->time();
    for (;;)
    {
      sim->run_steps(fine);
      const double n = platen_porosity(*sim, p.box_lo, p.box_hi);
      // The platen's travel left to the target: n = 1 − V_s / (A h) at height h.
      const double h = platen.vertex(0).z - p.box_lo.z;
      check_time("compaction", p.target_porosity > 0. ? h * (n - p.target_porosity) / (1. - p.target_porosity) /
                                                          p.platen_speed
                                                      : std::numeric_limits<double>::infinity(), false);
      if (p.target_porosity > 0. ? n <= p.target_porosity : stress() >= contact_stress)
        break;
      AssertThrow(stress() <= p.max_platen_stress,
                  ExcMessage("Specimen/Target porosity = " + fmt(p.target_porosity) +
                             " is unreachable: the platen stress reached Specimen/Maximum platen stress = " +
                             fmt(1e-3 * p.max_platen_stress) + " kPa at porosity " + fmt(n, "%.4f") +
                             ". Lower Specimen/Compaction friction (or Deposition friction), raise the maximum "
                             "platen stress, or aim for a looser specimen."));
    }
    platen.velocity        = {};
    report.compaction_time = sim->time() - t0;

    // (4) Final friction, settle under the held platen.
    sim->set_contact_model(model);
    const double t1 = sim->time();
    while (sim->time() - t1 < 0.02 || kinetic_energy(*sim) > e_rest)
    {
      sim->run_steps(block);
      check_time("settling after compaction", 0.02 - (sim->time() - t1), true);
    }
    // The grains settle a little once friction is back: let the platen follow them down
    // until it carries them again, so that the porosity from its height is the specimen's.
    platen.velocity = {0., 0., -p.platen_speed};
    while (stress() < contact_stress)
    {
      sim->run_steps(fine);
      check_time("settling after compaction", std::numeric_limits<double>::infinity(), false);
    }
    platen.velocity = {};
    report.total_time          = elapsed + sim->time();
    report.height              = sim->walls()[5].vertex(0).z - p.box_lo.z;
    report.porosity            = platen_porosity(*sim, p.box_lo, p.box_hi);
    report.dry_unit_weight     = (1. - report.porosity) * p.density * g;
    report.coordination_number = body_coordination_number(*sim);
    report.platen_stress       = stress();
    if (progress)
      progress("specimen: ready\n" + report.summary());
    return sim;
  }
} // namespace interlock::dem
