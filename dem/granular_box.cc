#include <dem/granular_box.h>
#include <dem/format.h>
#include <dem/run_directory.h>
#include <dem/measurements.h>
#include <dem/output.h>
#include <dem/particle_io.h>
#include <dem/progress.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#ifdef _OPENMP
#  include <omp.h>
#endif

namespace interlock::dem
{
  using dealii::ExcMessage;
  namespace fs = std::filesystem;

  int set_threads(const unsigned int n)
  {
#ifdef _OPENMP
    if (n > 0)
      omp_set_num_threads(static_cast<int>(n));
    return omp_get_max_threads();
#else
    (void)n;
    return 1;
#endif
  }

  double energy_scale(const EnergyBalance &e)
  {
    return e.kinetic() + e.elastic + e.dissipated_friction + e.dissipated_viscous +
           e.dissipated_local_damping + std::abs(e.work_by_walls);
  }

  namespace
  {
    std::vector<double> numbers(const std::string &text, const std::string &what)
    {
      std::istringstream  in(text);
      std::vector<double> out;
      std::string         word;
      while (in >> word)
      {
        char        *end = nullptr;
        const double v   = std::strtod(word.c_str(), &end);
        AssertThrow(end != word.c_str() && *end == '\0',
                    ExcMessage(what + ": '" + word + "' is not a number."));
        out.push_back(v);
      }
      return out;
    }

    void add_box_walls(const WallParameters &w, std::vector<Wall> &walls)
    {
      const Vec3 lo = w.box.lo, hi = w.box.hi;
      const auto open = dealii::Utilities::split_string_list(w.open_faces, ',');
      auto is_open = [&](const std::string &f) { return std::find(open.begin(), open.end(), f) != open.end(); };
      for (Wall &face : box_walls(lo, hi))
        if (!is_open(face.name))
          walls.push_back(face);

      for (const std::string &item : dealii::Utilities::split_string_list(w.face_velocities, ';'))
      {
        std::istringstream in(item);
        std::string        face;
        in >> face;
        std::string rest;
        std::getline(in, rest);
        const auto v = numbers(rest, "Walls/Face velocities '" + item + "'");
        AssertThrow(v.size() == 3, ExcMessage("Walls/Face velocities: '" + item +
                                              "' must be 'FACE vx vy vz', e.g. '+z 0 0 -0.01'."));
        auto it = std::find_if(walls.begin(), walls.end(), [&](const Wall &x) { return x.name == face; });
        AssertThrow(it != walls.end(), ExcMessage("Walls/Face velocities: '" + face +
                                                  "' is not a closed face of the box (one of -x, "
                                                  "+x, -y, +y, -z, +z, not listed in Open faces)."));
        it->velocity = {v[0], v[1], v[2]};
      }

      unsigned int k = 0;
      for (const std::string &item : dealii::Utilities::split_string_list(w.extra_walls, ';'))
      {
        std::istringstream in(item);
        std::string        shape;
        in >> shape;
        std::string rest;
        std::getline(in, rest);
        std::string velocity_text;
        if (const auto pos = rest.find("velocity"); pos != std::string::npos)
        {
          velocity_text = rest.substr(pos + 8);
          rest          = rest.substr(0, pos);
        }
        const std::string what = "Walls/Extra walls '" + item + "'";
        const auto        p    = numbers(rest, what);
        AssertThrow((shape == "triangle" || shape == "rectangle") && p.size() == 9,
                    ExcMessage(what + ": expected 'triangle' or 'rectangle' followed by nine "
                                      "coordinates (three corners, m)."));
        const Vec3        a{p[0], p[1], p[2]}, b{p[3], p[4], p[5]}, c{p[6], p[7], p[8]};
        const std::string name = "extra" + std::to_string(k++);
        walls.push_back(shape == "triangle" ? Wall::triangle(a, b, c, name) : Wall::parallelogram(a, b, c, name));
        if (!velocity_text.empty())
        {
          const auto v = numbers(velocity_text, what);
          AssertThrow(v.size() == 3, ExcMessage(what + ": 'velocity' needs three numbers (m/s)."));
          walls.back().velocity = {v[0], v[1], v[2]};
        }
      }
    }
  } // namespace

  ContactModel make_contact_model(const ContactParameters &c)
  {
    const auto extend = [&c](FrictionLaw &law) {
      law.rolling_friction = c.rolling_friction;
      law.friction_decay   = c.friction_decay;
      law.reference_force  = c.reference_force;
    };
    if (c.law == "linear")
    {
      auto spring = [](const ContactParameters::Pair &p) {
        LinearSpring s;
        s.normal_stiffness     = p.normal_stiffness;
        s.tangential_stiffness = p.tangential_stiffness;
        s.friction             = p.friction;
        s.damping              = 2. * linear_damping_ratio(p.restitution);
        return s;
      };
      ContactModel m = ContactModel::linear(spring(c.sphere), spring(c.wall));
      extend(m.linear_sphere[0]);
      return m;
    }
    ContactModel m = ContactModel::hertz_mindlin({c.sphere.young, c.sphere.poisson}, {c.wall.young, c.wall.poisson},
                                                 c.sphere.friction, c.wall.friction, c.sphere.restitution,
                                                 c.wall.restitution);
    extend(m.hertz_sphere[0]);
    return m;
  }

  std::unique_ptr<Simulation> build_granular_box(const GranularBoxParameters &prm,
                                                 const std::string &input_directory)
  {
    SimulationSettings settings;
    settings.time_step           = prm.simulation.time_step;
    settings.time_step_safety    = prm.simulation.time_step_safety;
    settings.gravity             = prm.simulation.gravity;
    settings.local_damping       = prm.contact.local_damping;
    settings.max_initial_overlap = prm.particles.max_initial_overlap;

    std::vector<SphereSeed> seeds;
    const ParticleParameters &p = prm.particles;
    if (p.source == "lattice")
      seeds = lattice_spheres(p.region, p.radius, p.lattice_spacing);
    else if (p.source == "random")
      seeds = random_spheres(p.region, p.count, p.radius_min, p.radius_max, p.seed);
    else
    {
      fs::path file(p.csv_file);
      if (file.is_relative() && !input_directory.empty())
        file = fs::path(input_directory) / file;
      try
      {
        seeds = read_spheres_csv(file.string());
      }
      catch (const std::exception &e)
      {
        AssertThrow(false, ExcMessage("Particles/CSV file: " + user_message(e)));
      }
    }

    double r_min = seeds.front().radius;
    for (const SphereSeed &s : seeds)
      r_min = std::min(r_min, s.radius);
    settings.skin          = prm.simulation.skin_factor * 2. * r_min;
    settings.adaptive_skin = prm.simulation.adaptive_skin;

    auto sim = std::make_unique<Simulation>(make_contact_model(prm.contact), settings);
    const Box &box = prm.walls.box;
    sim->spheres().reserve(seeds.size());
    for (std::size_t k = 0; k < seeds.size(); ++k)
    {
      const SphereSeed &s = seeds[k];
      AssertThrow(box.contains(s.position),
                  ExcMessage("Sphere " + std::to_string(k) + " at (" + dealii::Utilities::to_string(s.position.x) +
                             ", " + dealii::Utilities::to_string(s.position.y) + ", " +
                             dealii::Utilities::to_string(s.position.z) +
                             ") m is outside Walls/Box: every sphere must start inside the walls. "
                             "Check Particles/Region or the CSV coordinates (metres)."));
      sim->spheres().add(k, s.position, s.radius, p.density,
                         s.velocity + p.initial_velocity);
    }
    add_box_walls(prm.walls, sim->walls());
    return sim;
  }

  GranularBoxSummary run_granular_box(const GranularBoxParameters &prm, const std::string &input_directory,
                                      const std::string &used_parameters, std::ostream &log)
  {
    const int n_threads = set_threads(prm.simulation.threads);
    auto      sim       = build_granular_box(prm, input_directory);
    sim->setup();

    const double        dt       = prm.simulation.time_step;
    const std::uint64_t n_steps  = static_cast<std::uint64_t>(std::ceil(prm.simulation.end_time / dt - 1e-9));
    const std::uint64_t series_every =
      std::max<std::uint64_t>(1, std::llround(prm.simulation.series_interval / dt));
    const std::uint64_t output_every =
      prm.simulation.output_interval > 0. ?
        std::max<std::uint64_t>(1, std::llround(prm.simulation.output_interval / dt)) : n_steps;

    log << "Granular box: " << sim->spheres().size() << " spheres, " << sim->walls().size()
        << " walls, contact law " << sim->contact_model().name() << ", " << n_threads
        << " thread(s)\n"
        << "  time step " << dt << " s = " << std::setprecision(3)
        << 100. * dt / sim->critical_time_step() << " % of the critical step "
        << sim->critical_time_step() << " s (" << sim->critical_time_step_origin() << ")\n"
        << "  Verlet skin " << sim->settings().skin << " m"
        << (sim->settings().adaptive_skin ? " (adaptive, at most)" : "") << ", " << sim->n_candidate_pairs()
        << " candidate pairs, " << n_steps << " steps to t = " << prm.simulation.end_time << " s\n"
        << std::setprecision(6);

    const std::string dir = prm.simulation.output_directory;
    start_run_directory(dir, {"series.csv.incomplete", "spheres.csv"}, used_parameters);

    std::vector<std::string> columns = {"time_s", "step", "kinetic_J", "rotational_J", "gravitational_J",
                                        "elastic_J", "friction_J", "viscous_J", "local_damping_J",
                                        "wall_work_J", "energy_error_J", "n_contacts", "coordination"};
    for (const Wall &w : sim->walls())
      for (const char *c : {"_fx_N", "_fy_N", "_fz_N"})
        columns.push_back("wall" + w.name + c);
    CsvSeries       series((fs::path(dir) / "series.csv").string(), columns);
    VtuSeriesWriter vtu(dir);
    const Box       everything{{-1e30, -1e30, -1e30}, {1e30, 1e30, 1e30}};

    std::size_t n_contacts = 0;
    double      coordination = 0.;
    auto        write_row = [&]() {
      const EnergyBalance e = sim->energies();
      const auto          contacts = sim->contacts();
      n_contacts = 0;
      for (const auto &c : contacts)
        n_contacts += c.is_wall ? 0 : 1;
      coordination = 2. * n_contacts / sim->spheres().size();
      std::vector<double> row = {sim->time(), static_cast<double>(sim->step_number()),
                                 e.kinetic_translational, e.kinetic_rotational, e.gravitational,
                                 e.elastic, e.dissipated_friction, e.dissipated_viscous,
                                 e.dissipated_local_damping, e.work_by_walls, sim->energy_balance_error(),
                                 static_cast<double>(n_contacts), coordination};
      for (const Wall &w : sim->walls())
        row.insert(row.end(), {w.force.x, w.force.y, w.force.z});
      series.add_row(row);
    };

    ProgressReporter progress(log, n_steps, prm.simulation.progress, "  granular box");
    try
    {
      write_row();
      vtu.write(*sim);
      std::uint64_t done = 0;
      while (done < n_steps)
      {
        const std::uint64_t to_series = series_every - done % series_every;
        const std::uint64_t to_output = output_every - done % output_every;
        const std::uint64_t chunk     = std::min({to_series, to_output, n_steps - done, std::uint64_t(200)});
        sim->run_steps(chunk);
        done += chunk;
        if (done % series_every == 0 || done == n_steps)
          write_row();
        if (done % output_every == 0 || done == n_steps)
          vtu.write(*sim);
        progress.update(done);
      }
      progress.finish();
    }
    catch (...)
    {
      series.close();
      std::error_code ec;
      fs::rename(series.path(), series.path() + ".incomplete", ec);
      for (const std::string &f : vtu.series_files())
        fs::rename(f, f + ".incomplete", ec);
      std::ofstream failed(fs::path(dir) / "FAILED.txt");
      try
      {
        throw;
      }
      catch (const std::exception &e)
      {
        failed << "The run stopped at step " << sim->step_number() << " (t = " << sim->time()
               << " s):\n" << e.what() << '\n';
        throw;
      }
    }

    GranularBoxSummary summary;
    const EnergyBalance e = sim->energies();
    summary.n_spheres     = sim->spheres().size();
    summary.n_steps       = n_steps;
    summary.end_time      = sim->time();
    summary.kinetic_energy = e.kinetic();
    const double scale     = energy_scale(e);
    summary.energy_balance_relative_error = scale > 0. ? std::abs(sim->energy_balance_error()) / scale : 0.;
    for (std::size_t i = 0; i < sim->spheres().size(); ++i)
      summary.packing_top = std::max(summary.packing_top, sim->spheres().position[i].z + sim->spheres().radius[i]);
    summary.n_contacts   = n_contacts;
    summary.coordination = coordination_number(*sim, everything);
    summary.wall_seconds = progress.elapsed_seconds();
    summary.ns_per_particle_step = 1e9 * summary.wall_seconds / (double(n_steps) * summary.n_spheres);
    summary.output_directory = dir;

    // The final packing, for a coupled DEM zone (Packing = file) or another code.
    std::vector<SphereSeed> packing(sim->spheres().size());
    for (std::size_t i = 0; i < packing.size(); ++i)
      packing[i] = {sim->spheres().position[i], sim->spheres().radius[i], sim->spheres().velocity[i]};
    write_spheres_csv((fs::path(dir) / "spheres.csv").string(), packing,
                      "granular box at t = " + fmt(sim->time()) + " s: " + std::to_string(packing.size()) +
                        " spheres (m, m/s)");

    std::ofstream out(fs::path(dir) / "summary.txt");
    std::ostringstream text;
    text << "spheres                 " << summary.n_spheres << "\n"
         << "steps                   " << summary.n_steps << "\n"
         << "end time (s)            " << summary.end_time << "\n"
         << "kinetic energy (J)      " << summary.kinetic_energy << "\n"
         << "energy balance error    " << 100. * summary.energy_balance_relative_error << " % of energy moved\n"
         << "packing top (m)         " << summary.packing_top << "\n"
         << "sphere-sphere contacts  " << summary.n_contacts << "\n"
         << "coordination number     " << summary.coordination << "\n"
         << "neighbour rebuilds      " << sim->n_neighbor_rebuilds() << "\n"
         << "wall time (s)           " << summary.wall_seconds << "\n"
         << "ns per particle-step    " << summary.ns_per_particle_step << "\n"
         << "memory (bytes/sphere)   " << sim->memory_consumption() / summary.n_spheres << "\n";
    out << text.str();
    log << text.str() << "Output in " << dir << "/ (open particles.pvd and walls.pvd in ParaView)\n";
    return summary;
  }
} // namespace interlock::dem
