#include <coupling/coupled_scenario.h>
#include <coupling/interface.h>

#include <dem/contact_model.h>
#include <dem/format.h>
#include <dem/geogrid.h>
#include <dem/geogrid_model.h>
#include <dem/output.h>
#include <dem/particle_io.h>
#include <dem/progress.h>
#include <dem/run_directory.h>
#include <dem/simulation.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>

namespace interlock::coupling
{
  namespace
  {
    const std::string subsection = "Coupled";
    const std::string path       = subsection + "/";

    using Clock = std::chrono::steady_clock;
    double seconds_since(const Clock::time_point start)
    {
      return std::chrono::duration<double>(Clock::now() - start).count();
    }

    std::string box_text(const fem::Box3 &b)
    {
      std::ostringstream s;
      s << "[" << b.lower[0] << ", " << b.upper[0] << "] x [" << b.lower[1] << ", " << b.upper[1] << "] x ["
        << b.lower[2] << ", " << b.upper[2] << "] m";
      return s.str();
    }

    // Spheres per side of the lattice: the side must be a whole number of diameters.
    unsigned int lattice_count(const double side, const double diameter, const char axis)
    {
      const double n = side / diameter;
      AssertThrow(std::abs(n - std::round(n)) < 1e-6 * std::max(1., n) && std::round(n) >= 1.,
                  dealii::ExcMessage(path + "DEM zone/Sphere radius = " + dem::fmt(0.5 * diameter) +
                                     " m: the zone's " + axis + " side of " + dem::fmt(side) +
                                     " m is " + dem::fmt(n) +
                                     " diameters; the simple cubic lattice needs a whole number. Choose a "
                                     "radius that divides every side of Mesh/DEM zone into whole diameters."));
      return static_cast<unsigned int>(std::round(n));
    }

    // The simple cubic lattice around a geogrid: layers below and above the gap of the
    // junction thickness t centred on DEM zone/Geogrid height (each a whole number of
    // diameters), and the gap's bounds (m).
    struct GeogridGap
    {
      unsigned int layers_below = 0, layers_above = 0;
      double       lower = 0., upper = 0.;
    };
    GeogridGap zone_layers_around_geogrid(const CoupledParameters &p)
    {
      const dem::GeogridGeometry g = p.geogrid.geometry();
      g.validate();
      const fem::Box3 &zone = *p.solid.domain.dem_zone;
      const double     t    = g.junction_sphere_diameter(), d = 2. * p.sphere_radius, h = p.geogrid_height;
      const std::string at  = path + "DEM zone/Geogrid height = " + dem::fmt(h) + " m";
      AssertThrow(h - 0.5 * t > zone.lower[2] && h + 0.5 * t < zone.upper[2],
                  dealii::ExcMessage(at + ": the sheet (junctions " + dem::fmt(1e3 * t, "%.3g") +
                                     " mm thick) must lie inside the DEM zone's z range [" + dem::fmt(zone.lower[2]) +
                                     ", " + dem::fmt(zone.upper[2]) + "] m."));
      GeogridGap gap;
      gap.lower = h - 0.5 * t;
      gap.upper = h + 0.5 * t;
      const double below = (gap.lower - zone.lower[2]) / d, above = (zone.upper[2] - gap.upper) / d;
      auto whole = [](const double n) { return std::abs(n - std::round(n)) < 1e-6 * std::max(1., n) && std::round(n) >= 1.; };
      if (!whole(below) || !whole(above))
      {
        // The heights that would fit: the zone's height less the gap must be whole diameters.
        const double n_total = (zone.upper[2] - zone.lower[2] - t) / d;
        std::string  hint;
        if (whole(n_total))
          for (long k = 1; k < std::lround(n_total); ++k)
            hint += (hint.empty() ? "" : ", ") + dem::fmt(zone.lower[2] + k * d + 0.5 * t);
        AssertThrow(false,
                    dealii::ExcMessage(at + ": the lattice below the sheet's gap is " + dem::fmt(below) + " and above it " +
                                       dem::fmt(above) + " sphere diameters (" + dem::fmt(1e3 * d, "%.4g") +
                                       " mm); each must be a whole number >= 1. " +
                                       (hint.empty() ? "Make the zone's height a whole number of diameters plus the "
                                                       "junction thickness " + dem::fmt(1e3 * t, "%.4g") + " mm."
                                                     : "Choose Geogrid height = one of " + hint + " m.")));
      }
      gap.layers_below = static_cast<unsigned int>(std::lround(below));
      gap.layers_above = static_cast<unsigned int>(std::lround(above));
      return gap;
    }

    // A ParaView collection that shows the FE and the DEM on one time axis (parts of one block).
    void write_coupled_pvd(const std::string &file, const std::vector<double> &times,
                           const std::vector<std::string> &fe, const std::vector<std::string> &particles,
                           const std::vector<std::string> &walls)
    {
      std::ofstream out(file);
      out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
      for (std::size_t i = 0; i < times.size(); ++i)
      {
        out << "  <DataSet timestep=\"" << std::setprecision(12) << times[i] << "\" part=\"0\" name=\"FE\" file=\"" << fe[i] << "\"/>\n";
        out << "  <DataSet timestep=\"" << times[i] << "\" part=\"1\" name=\"particles\" file=\"" << particles[i] << "\"/>\n";
        out << "  <DataSet timestep=\"" << times[i] << "\" part=\"2\" name=\"walls\" file=\"" << walls[i] << "\"/>\n";
      }
      out << "</Collection>\n</VTKFile>\n";
      AssertThrow(out, dealii::ExcMessage("Cannot write " + file + "."));
    }

    // "x, y, z" into @p point; false unless it is exactly three numbers.
    bool parse_point(const std::string &text, fem::Point3 &point)
    {
      const std::vector<std::string> xyz = dealii::Utilities::split_string_list(text, ',');
      bool                           ok  = xyz.size() == 3;
      for (unsigned int d = 0; ok && d < 3; ++d)
      {
        std::istringstream in(xyz[d]);
        ok = static_cast<bool>(in >> point[d]) && (in >> std::ws).eof();
      }
      return ok;
    }
  } // namespace

  void CoupledParameters::declare(dealii::ParameterHandler &prm)
  {
    using dealii::Patterns::Double;
    using dealii::Patterns::Integer;
    prm.enter_subsection(subsection);
    {
      prm.enter_subsection("FE domain");
      fem::ElasticSolidParameters::declare(prm);
      // The exchange needs the FE's interface nodes to answer a force as the DEM's image of
      // them does (Interface::run_dem): lumped mass here.
      prm.enter_subsection("Time");
      prm.set("Mass matrix", "lumped");
      prm.leave_subsection();
      prm.leave_subsection();

      prm.enter_subsection("DEM zone");
      prm.declare_entry("Packing", "simple cubic", dealii::Patterns::Selection("simple cubic|file"),
                        "How the zone (FE domain/Mesh/DEM zone) is filled. simple cubic: a lattice of "
                        "equal spheres of Sphere radius touching each other and the zone's faces (each "
                        "side a whole number of diameters); under load along an axis its constrained "
                        "modulus is k_n / (2 r). file: the spheres of Sphere file.");
      prm.declare_entry("Sphere file", "", dealii::Patterns::Anything(),
                        "With Packing = file: a CSV with a header naming x, y, z, radius (m) and "
                        "optionally vx, vy, vz (m/s), one sphere per row (a packing from another code "
                        "or scan). Relative to the .prm file's folder. Every sphere must lie in the "
                        "zone (reaching into a face by at most 5 % of its radius).");
      prm.declare_entry("Sphere radius", "0.01", Double(), "Radius of the lattice's spheres (m).");
      prm.declare_entry("Density", "2650", Double(), "Density of the spheres (kg/m^3).");
      prm.declare_entry("Normal stiffness", "1e6", Double(), "Linear contact k_n (N/m), spheres and walls.");
      prm.declare_entry("Tangential stiffness", "5e5", Double(), "Linear contact k_t (N/m).");
      prm.declare_entry("Friction", "0.5", Double(), "Sphere-sphere friction coefficient.");
      prm.declare_entry("Wall friction", "0", Double(),
                        "Sphere-wall friction coefficient (FE faces and the rigid walls on faces of the "
                        "zone the FE does not cover).");
      prm.declare_entry("Restitution", "0.5", Double(), "Restitution coefficient of the contact dashpots (0, 1].");
      prm.declare_entry("Local damping", "0", Double(), "PFC local damping alpha in [0, 1).");
      prm.declare_entry("Time step safety", "0.2", Double(),
                        "The DEM step Delta t_F / Sub-steps must not exceed this times the critical step.");
      prm.declare_entry("Reinforcement", "none", dealii::Patterns::Selection("none|geogrid"),
                        "none, or geogrid: the sheet of subsection Geogrid (bonds of subsection Bond) "
                        "across the zone in the plane z = Geogrid height. The simple cubic lattice "
                        "leaves a gap of the junction thickness there; the layers below and above "
                        "must each be a whole number of diameters.");
      prm.declare_entry("Geogrid height", "0", Double(), "z of the geogrid's plane (m, model frame).");
      prm.declare_entry("Geogrid normal stiffness", "1e6", Double(),
                        "Normal spring of grain-geogrid and geogrid-geogrid contacts (N/m).");
      prm.declare_entry("Geogrid tangential stiffness", "5e5", Double(), "Their tangential spring (N/m).");
      prm.declare_entry("Geogrid friction", "0.5", Double(), "Their friction coefficient.");
      prm.declare_entry("Geogrid mass scaling", "1", Double(),
                        "Factor S >= 1 on the geogrid's density for a longer critical step (light rib "
                        "spheres on stiff bonds set it); the geogrid keeps its true weight (g / S).");
      dem::GeogridInputParameters::declare(prm);
      dem::BondInputParameters::declare(prm);
      prm.leave_subsection();

      prm.enter_subsection("Coupling");
      prm.declare_entry("Boundary id", "6", Integer(0),
                        "FE faces that become DEM walls (6: the faces of Mesh/DEM zone).");
      prm.declare_entry("Sub-steps", "0", Integer(0),
                        "DEM steps per FE step, N = Delta t_F / Delta t_D; 0 chooses the smallest N "
                        "that keeps Delta t_D within DEM zone/Time step safety x the critical step.");
      prm.declare_entry("End time", "0.1", Double(), "Simulated time (s).");
      prm.declare_entry("Settling time", "0", Double(),
                        "Settling under self-weight before the loads (s): the run starts at t = -this "
                        "(whole FE steps); gravity (FE domain/Load/Gravity) ramps from 0 to g on the FE "
                        "and the grains over its first half and the coupled system comes to rest by "
                        "t = 0, when the surface loads start. Needed (> 0) when Gravity > 0. Damping "
                        "(Local damping, Rayleigh alpha) sets how still it gets; summary.txt reports "
                        "the vertical balance at t = 0.");
      prm.declare_entry("Initial velocity", "0, 0, 0", dealii::Patterns::Anything(),
                        "A uniform velocity vx, vy, vz (m/s) of the FE domain and the grains at t = 0: a "
                        "rigid-body translation, the check that the exchange is frame-invariant. The FE "
                        "faces must allow it (a roller holds its normal component) and it may have no "
                        "component normal to a rigid zone wall. Rayleigh alpha and Local damping slow it.");
      prm.leave_subsection();

      prm.enter_subsection("Output");
      prm.declare_entry("Directory", "output/coupled", dealii::Patterns::Anything(),
                        "Directory for all output (created if missing).");
      prm.declare_entry("VTU interval", "0", Double(0.),
                        "Simulated time between snapshots of both sides (s); 0: first and last only.");
      prm.declare_entry("Monitor interval", "1", Integer(1), "FE steps between rows of monitors.csv.");
      prm.declare_entry("Monitor points", "", dealii::Patterns::Anything(),
                        "FE points whose sigma_zz goes to monitors.csv, as 'x, y, z; x, y, z' (m); each "
                        "must lie in the FE mesh (not in the DEM zone).");
      prm.leave_subsection();
    }
    prm.leave_subsection();
  }

  void CoupledParameters::parse(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection(subsection);
    {
      prm.enter_subsection("FE domain");
      solid.parse(prm, path + "FE domain/");
      prm.leave_subsection();

      prm.enter_subsection("DEM zone");
      packing              = prm.get("Packing");
      sphere_file          = prm.get("Sphere file");
      sphere_radius        = prm.get_double("Sphere radius");
      density              = prm.get_double("Density");
      normal_stiffness     = prm.get_double("Normal stiffness");
      tangential_stiffness = prm.get_double("Tangential stiffness");
      friction             = prm.get_double("Friction");
      wall_friction        = prm.get_double("Wall friction");
      restitution          = prm.get_double("Restitution");
      local_damping        = prm.get_double("Local damping");
      time_step_safety     = prm.get_double("Time step safety");
      reinforcement                = prm.get("Reinforcement");
      geogrid_height               = prm.get_double("Geogrid height");
      geogrid_normal_stiffness     = prm.get_double("Geogrid normal stiffness");
      geogrid_tangential_stiffness = prm.get_double("Geogrid tangential stiffness");
      geogrid_friction             = prm.get_double("Geogrid friction");
      geogrid_mass_scaling         = prm.get_double("Geogrid mass scaling");
      geogrid.parse(prm);
      bond.parse(prm);
      prm.leave_subsection();

      prm.enter_subsection("Coupling");
      boundary_id = prm.get_integer("Boundary id");
      sub_steps   = prm.get_integer("Sub-steps");
      end_time    = prm.get_double("End time");
      settling_time = prm.get_double("Settling time");
      AssertThrow(parse_point(prm.get("Initial velocity"), initial_velocity),
                  dealii::ExcMessage(path + "Coupling/Initial velocity = '" + prm.get("Initial velocity") +
                                     "' is not 'vx, vy, vz' in m/s."));
      prm.leave_subsection();

      prm.enter_subsection("Output");
      output_directory = prm.get("Directory");
      vtu_interval     = prm.get_double("VTU interval");
      monitor_interval = prm.get_integer("Monitor interval");
      monitor_points.clear();
      for (const std::string &item : dealii::Utilities::split_string_list(prm.get("Monitor points"), ';'))
      {
        if (item.empty())
          continue;
        fem::Point3 point{};
        AssertThrow(parse_point(item, point), dealii::ExcMessage(path + "Output/Monitor points: '" + item +
                                                                 "' is not 'x, y, z' in m (points separated by ';')."));
        monitor_points.push_back(point);
      }
      prm.leave_subsection();
    }
    prm.leave_subsection();
    check();
  }

  void CoupledParameters::check() const
  {
    solid.check();
    const std::string dz = path + "DEM zone/";
    auto positive = [](const double x) { return std::isfinite(x) && x > 0.; };
    AssertThrow(solid.domain.dem_zone.has_value(),
                dealii::ExcMessage(path + "FE domain/Mesh/DEM zone is empty: the coupled scenario needs "
                                          "a box for the DEM zone (x0, y0, z0, x1, y1, z1 in m)."));
    AssertThrow(positive(sphere_radius), dealii::ExcMessage(dz + "Sphere radius must be > 0 m."));
    AssertThrow(positive(density), dealii::ExcMessage(dz + "Density must be > 0 kg/m^3."));
    AssertThrow(positive(normal_stiffness), dealii::ExcMessage(dz + "Normal stiffness must be > 0 N/m."));
    AssertThrow(std::isfinite(tangential_stiffness) && tangential_stiffness >= 0.,
                dealii::ExcMessage(dz + "Tangential stiffness must be >= 0 N/m."));
    AssertThrow(std::isfinite(friction) && friction >= 0., dealii::ExcMessage(dz + "Friction must be >= 0."));
    AssertThrow(std::isfinite(wall_friction) && wall_friction >= 0.,
                dealii::ExcMessage(dz + "Wall friction must be >= 0."));
    AssertThrow(restitution > 0. && restitution <= 1.,
                dealii::ExcMessage(dz + "Restitution = " + dem::fmt(restitution) + ": must lie in (0, 1]."));
    AssertThrow(local_damping >= 0. && local_damping < 1.,
                dealii::ExcMessage(dz + "Local damping = " + dem::fmt(local_damping) + ": must lie in [0, 1)."));
    AssertThrow(time_step_safety > 0. && time_step_safety <= 1.,
                dealii::ExcMessage(dz + "Time step safety = " + dem::fmt(time_step_safety) + ": must lie in (0, 1]."));
    AssertThrow(std::isfinite(settling_time) && settling_time >= 0.,
                dealii::ExcMessage(path + "Coupling/Settling time = " + dem::fmt(settling_time) + " s: must be >= 0."));
    AssertThrow(solid.gravity == 0. || settling_time > 0.,
                dealii::ExcMessage(path + "FE domain/Load/Gravity = " + dem::fmt(solid.gravity) +
                                   " m/s^2 needs Coupling/Settling time > 0: the FE parts that rest on the DEM "
                                   "zone have no geostatic state of their own, so both sides settle under gravity "
                                   "together before the loads start (e.g. a few periods of the column's lowest "
                                   "mode). Or set Gravity = 0."));
    AssertThrow(solid.lumped_mass,
                dealii::ExcMessage(path + "FE domain/Time/Mass matrix = consistent: the coupled exchange moves each "
                                          "interface vertex with its FE nodal mass between FE steps, which is the FE's "
                                          "own answer only with a lumped mass matrix (with consistent mass the "
                                          "sub-cycled exchange diverges). Set it to lumped (the default here)."));
    AssertThrow(positive(end_time), dealii::ExcMessage(path + "Coupling/End time must be > 0 s."));
    const std::string conflict = fem::uniform_motion_conflict(solid.face_conditions, initial_velocity);
    AssertThrow(conflict.empty(), dealii::ExcMessage(path + "Coupling/Initial velocity: " + conflict +
                                                     " (FE domain/Boundary conditions). Give it only components "
                                                     "those faces let the domain move in."));
    AssertThrow((end_time + settling_time) / solid.time_step <= 1e7,
                dealii::ExcMessage(path + "Coupling/(End time + Settling time) / FE domain/Time/Time step exceeds "
                                          "1e7 FE steps."));
    AssertThrow(!output_directory.empty(), dealii::ExcMessage(path + "Output/Directory must not be empty."));
    AssertThrow(packing == "simple cubic" || packing == "file",
                dealii::ExcMessage(dz + "Packing = " + packing + ": choose simple cubic or file."));
    if (packing == "file")
    {
      AssertThrow(!sphere_file.empty(),
                  dealii::ExcMessage(dz + "Packing = file needs DEM zone/Sphere file (a CSV of x, y, z, radius)."));
    }
    else
    {
      const fem::Box3 &z = *solid.domain.dem_zone;
      const double     d = 2. * sphere_radius;
      lattice_count(z.upper[0] - z.lower[0], d, 'x');
      lattice_count(z.upper[1] - z.lower[1], d, 'y');
      if (reinforcement == "none")
        lattice_count(z.upper[2] - z.lower[2], d, 'z');
    }
    AssertThrow(reinforcement == "none" || reinforcement == "geogrid",
                dealii::ExcMessage(dz + "Reinforcement = " + reinforcement + ": choose none or geogrid."));
    if (reinforcement == "geogrid")
    {
      AssertThrow(packing == "simple cubic",
                  dealii::ExcMessage(dz + "Reinforcement = geogrid needs Packing = simple cubic: a packing "
                                          "from a file would have to leave room for the sheet, which is not "
                                          "supported yet."));
      AssertThrow(geogrid_mass_scaling >= 1. && std::isfinite(geogrid_mass_scaling),
                  dealii::ExcMessage(dz + "Geogrid mass scaling = " + dem::fmt(geogrid_mass_scaling) + ": must be >= 1."));
      AssertThrow(positive(geogrid_normal_stiffness) && geogrid_tangential_stiffness >= 0. && geogrid_friction >= 0.,
                  dealii::ExcMessage(dz + "Geogrid normal stiffness must be > 0 N/m, Geogrid tangential stiffness "
                                          "and Geogrid friction >= 0."));
      zone_layers_around_geogrid(*this);
    }
  }

  std::unique_ptr<dem::Simulation> make_zone_dem(const CoupledParameters &p, const double radius_scale)
  {
    dem::LinearSpring sphere_law, wall_law;
    sphere_law.normal_stiffness     = p.normal_stiffness;
    sphere_law.tangential_stiffness = p.tangential_stiffness;
    sphere_law.friction             = p.friction;
    sphere_law.damping              = 2. * dem::linear_damping_ratio(p.restitution);
    wall_law                        = sphere_law;
    wall_law.friction               = p.wall_friction;
    dem::SimulationSettings settings;
    settings.gravity          = {0., 0., -p.solid.gravity};
    settings.local_damping    = p.local_damping;
    settings.time_step_safety = p.time_step_safety;
    settings.time_step        = 1e-300; // the caller sets it, once the critical step is known
    dem::ContactModel contacts    = dem::ContactModel::linear(sphere_law, wall_law);
    const bool        has_geogrid = p.reinforcement == "geogrid";
    if (has_geogrid)
    {
      // Material 0 the grains, 1 the geogrid (its true weight under mass scaling).
      dem::LinearSpring geo    = sphere_law;
      geo.normal_stiffness     = p.geogrid_normal_stiffness;
      geo.tangential_stiffness = p.geogrid_tangential_stiffness;
      geo.friction             = p.geogrid_friction;
      contacts                 = dem::ContactModel::linear_with_geogrid(sphere_law, geo, wall_law);
      settings.weight_factor   = {1., 1. / p.geogrid_mass_scaling};
    }
    auto sim = std::make_unique<dem::Simulation>(contacts, settings);

    const fem::Box3   &zone = *p.solid.domain.dem_zone;
    const dem::Vec3    v{p.initial_velocity[0], p.initial_velocity[1], p.initial_velocity[2]};
    if (p.packing == "file")
    {
      std::filesystem::path file(p.sphere_file);
      if (file.is_relative() && !p.input_directory.empty())
        file = std::filesystem::path(p.input_directory) / file;
      std::vector<dem::SphereSeed> seeds;
      try
      {
        seeds = dem::read_spheres_csv(file.string());
      }
      catch (const std::exception &e)
      {
        AssertThrow(false, dealii::ExcMessage(path + "DEM zone/Sphere file: " + dem::user_message(e)));
      }
      for (std::size_t k = 0; k < seeds.size(); ++k)
      {
        const dem::SphereSeed &s = seeds[k];
        const double           r = radius_scale * s.radius;
        // How far the sphere reaches out of the zone, beyond the allowed initial overlap.
        const double allowed = sim->settings().max_initial_overlap * r;
        for (unsigned int a = 0; a < 3; ++a)
          for (const bool upper : {false, true})
          {
            const double out = upper ? s.position[a] + r - zone.upper[a] : zone.lower[a] - (s.position[a] - r);
            AssertThrow(out <= allowed,
                        dealii::ExcMessage(path + "DEM zone/Sphere file '" + file.string() + "': the sphere of data row " + std::to_string(k + 1) +
                                           " at (" + dem::fmt(s.position.x) + ", " +
                                           dem::fmt(s.position.y) + ", " + dem::fmt(s.position.z) + ") m, r = " + dem::fmt(r) +
                                           " m, reaches " + dem::fmt(out) + " m out of the DEM zone " + box_text(zone) +
                                           " through its " + (upper ? "+" : "-") + "xyz"[a] +
                                           " face (5 % of r is allowed). Every sphere must lie in FE domain/Mesh/DEM zone."));
          }
        sim->spheres().add(sim->spheres().size(), s.position, r, p.density, v + s.velocity);
      }
      return sim;
    }
    const double       d    = 2. * p.sphere_radius;
    const unsigned int nx   = lattice_count(zone.upper[0] - zone.lower[0], d, 'x');
    const unsigned int ny   = lattice_count(zone.upper[1] - zone.lower[1], d, 'y');
    // Layer centres: the whole zone, or below and above the geogrid's gap.
    std::vector<double> layer_z;
    if (!has_geogrid)
      for (unsigned int k = 0, nz = lattice_count(zone.upper[2] - zone.lower[2], d, 'z'); k < nz; ++k)
        layer_z.push_back(zone.lower[2] + (k + 0.5) * d);
    else
    {
      const GeogridGap gap = zone_layers_around_geogrid(p);
      for (unsigned int k = 0; k < gap.layers_below; ++k)
        layer_z.push_back(zone.lower[2] + (k + 0.5) * d);
      for (unsigned int k = 0; k < gap.layers_above; ++k)
        layer_z.push_back(gap.upper + (k + 0.5) * d);
    }
    for (const double z : layer_z)
      for (unsigned int j = 0; j < ny; ++j)
        for (unsigned int i = 0; i < nx; ++i)
          sim->spheres().add(sim->spheres().size(), {zone.lower[0] + (i + 0.5) * d, zone.lower[1] + (j + 0.5) * d, z},
                             radius_scale * p.sphere_radius, p.density, v);
    if (has_geogrid)
    {
      // The sheet over the zone's plan less a junction radius (no junction reaches a side),
      // material 1, bond group 1, its global ids after the grains'.
      const dem::GeogridGeometry g     = p.geogrid.geometry();
      const double               inset = 0.5 * g.junction_sphere_diameter();
      const dem::GeogridSheet    sheet = dem::build_geogrid_sheet(g, zone.lower[0] + inset, zone.upper[0] - inset,
                                                                  zone.lower[1] + inset, zone.upper[1] - inset,
                                                                  p.geogrid_height);
      dem::add_geogrid(*sim, sheet, p.geogrid.density * p.geogrid_mass_scaling, sim->add_bond_law(p.bond.law()), 1,
                       sim->spheres().size(), 1);
    }
    return sim;
  }

  CoupledResult run_coupled_scenario(const CoupledParameters &p, const MPI_Comm comm,
                                     const std::string &used_parameters, std::ostream &out,
                                     const StepObserver &after_step)
  {
    p.check();
    const Clock::time_point start = Clock::now();
    const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
    const std::filesystem::path dir(p.output_directory);
    const std::vector<std::string> results = {"monitors.csv", "coupled.pvd"};
    if (root)
      dem::start_run_directory(dir.string(), results, used_parameters);
    MPI_Barrier(comm);
    try
    {
      CoupledResult result;

      // --- FE ---------------------------------------------------------------------------
      fem::ElasticSolid solid(p.solid, comm);
      solid.setup();
      const double       dt_fe          = p.solid.time_step;
      const unsigned int settling_steps = p.settling_time > 0. ? static_cast<unsigned int>(std::ceil(p.settling_time / dt_fe - 1e-9)) : 0u;
      const double       start_time     = -(settling_steps * dt_fe);
      // Gravity's factor: a sin² ramp over the first half of settling, then 1.
      fem::LoadHistory ramp;
      ramp.kind           = fem::LoadHistory::Kind::ramp;
      ramp.duration       = -0.5 * start_time;
      auto gravity_factor = [ramp, start_time](const double t) { return ramp.value(t - start_time); };
      solid.reset_state(start_time);
      if (p.solid.gravity > 0.)
        solid.set_gravity_factor(gravity_factor);
      if (p.initial_velocity != fem::Point3{{0., 0., 0.}})
        solid.add_uniform_velocity(p.initial_velocity);
      result.n_fe_dofs = solid.n_dofs();
      result.fe_weight = solid.weight();

      std::unique_ptr<Interface> interface_owner;
      try
      {
        interface_owner = std::make_unique<Interface>(solid, p.boundary_id, comm);
      }
      catch (const std::exception &e)
      {
        AssertThrow(false, dealii::ExcMessage(path + "Coupling/Boundary id = " + std::to_string(p.boundary_id) +
                                              ": " + dem::user_message(e)));
      }
      Interface &interface = *interface_owner;
      const fem::Box3 &zone = *p.solid.domain.dem_zone;
      const fem::Box3 &box  = interface.bounding_box();
      const double     tol  = 1e-9 * (p.solid.domain.total_thickness() + 1.);
      // The FE faces must lie on the zone's faces: inside its box, and all their area in its
      // six planes.
      bool   inside = true;
      double on_planes = 0.;
      for (unsigned int k = 0; k < 3; ++k)
      {
        inside = inside && box.lower[k] > zone.lower[k] - tol && box.upper[k] < zone.upper[k] + tol;
        on_planes += interface.area_on_plane(k, zone.lower[k]) + interface.area_on_plane(k, zone.upper[k]);
      }
      const double fe_area = solid.boundary_face_count_and_area(p.boundary_id).second;
      AssertThrow(inside && std::abs(on_planes - fe_area) <= 1e-9 * fe_area,
                  dealii::ExcMessage(path + "Coupling/Boundary id = " + std::to_string(p.boundary_id) +
                                     ": its FE faces span " + box_text(box) + ", which is not on the faces of the DEM zone " +
                                     box_text(zone) + " (FE domain/Mesh/DEM zone). Give the id of the zone's faces (6)."));
      result.n_interface_faces = interface.n_faces();

      // Zone faces the FE covers become deformable walls; the others rigid walls. A face
      // partly covered is an error.
      std::vector<std::pair<unsigned int, bool>> rigid_faces; // (axis, upper side)
      for (unsigned int axis = 0; axis < 3; ++axis)
        for (const bool upper : {false, true})
        {
          const double value = upper ? zone.upper[axis] : zone.lower[axis];
          const double full  = (zone.upper[(axis + 1) % 3] - zone.lower[(axis + 1) % 3]) *
                              (zone.upper[(axis + 2) % 3] - zone.lower[(axis + 2) % 3]);
          const double area  = interface.area_on_plane(axis, value);
          AssertThrow(area < 1e-9 * full || std::abs(area - full) < 1e-9 * full,
                      dealii::ExcMessage(path + "FE domain/Mesh/DEM zone: its face " + std::string(upper ? "+" : "-") +
                                         "xyz"[axis] + " is only partly covered by FE faces (" + dem::fmt(area) +
                                         " of " + dem::fmt(full) + " m^2). A zone face must be all FE or all outside the mesh."));
          if (area < 1e-9 * full)
          {
            rigid_faces.push_back({axis, upper});
            AssertThrow(p.initial_velocity[axis] == 0.,
                        dealii::ExcMessage(path + "Coupling/Initial velocity has the " + std::string(1, "xyz"[axis]) + " component " +
                                           dem::fmt(p.initial_velocity[axis]) + " m/s, but the zone's " +
                                           (upper ? "+" : "-") + "xyz"[axis] +
                                           " face is a rigid wall (no FE there), which would not move with it."));
          }
        }
      result.has_roof  = interface.area_on_plane(2, zone.upper[2]) > 0.;
      result.has_floor = interface.area_on_plane(2, zone.lower[2]) > 0.;

      // --- DEM (rank 0) -------------------------------------------------------------------
      std::unique_ptr<dem::Simulation> sim;
      std::array<double, 3>            steps{}; // N, Δt_D, critical
      std::uint64_t                    n_spheres = 0, n_geogrid_spheres = 0;
      std::string                      dem_error;
      if (root)
        try
      {
        sim       = make_zone_dem(p);
        n_spheres = sim->spheres().size();
        if (p.solid.gravity > 0.)
          sim->set_gravity({0., 0., -p.solid.gravity * gravity_factor(start_time)});
        const std::vector<double> &weight_factor = sim->settings().weight_factor;
        for (std::size_t i = 0; i < n_spheres; ++i)
        {
          const std::uint8_t m = sim->spheres().material[i];
          n_geogrid_spheres += m == 1;
          result.dem_weight += sim->spheres().mass[i] * p.solid.gravity * (m < weight_factor.size() ? weight_factor[m] : 1.);
        }

        const dem::Vec3         lo{zone.lower[0], zone.lower[1], zone.lower[2]}, hi{zone.upper[0], zone.upper[1], zone.upper[2]};
        const std::vector<dem::Wall> box_walls = dem::box_walls(lo, hi); // -x, +x, -y, +y, -z, +z
        for (const auto &[axis, upper] : rigid_faces)
          sim->walls().push_back(box_walls[2 * axis + (upper ? 1 : 0)]);
        interface.add_walls(sim.get());
        sim->setup();

        const double critical = sim->critical_time_step();
        double       n        = p.sub_steps;
        if (n == 0)
          n = std::max(1., std::ceil(dt_fe / (p.time_step_safety * critical) - 1e-9));
        const double dt_dem = dt_fe / n;
        AssertThrow(dt_dem <= p.time_step_safety * critical,
                    dealii::ExcMessage(path + "Coupling/Sub-steps = " + std::to_string(p.sub_steps) +
                                       " gives a DEM step Delta t_F / N = " + dem::fmt(dt_dem) +
                                       " s, above DEM zone/Time step safety (" + dem::fmt(p.time_step_safety) +
                                       ") x the critical step " + dem::fmt(critical) + " s (" +
                                       sim->critical_time_step_origin() + "). Use Sub-steps >= " +
                                       dem::fmt(std::ceil(dt_fe / (p.time_step_safety * critical)), "%.0f") +
                                       " or 0 to choose it."));
        sim->set_time_step(dt_dem);
        steps = {{n, dt_dem, critical}};
      }
      catch (const std::exception &e)
      {
        dem_error = dem::user_message(e);
      }
      // Rank 0's checks above may have thrown; every rank throws with it.
      dem_error = dealii::Utilities::MPI::broadcast(comm, dem_error, 0);
      AssertThrow(dem_error.empty(), dealii::ExcMessage(dem_error));
      {
        std::array<double, 5> shared{{steps[0], steps[1], steps[2], static_cast<double>(n_spheres), result.dem_weight}};
        MPI_Bcast(shared.data(), 5, MPI_DOUBLE, 0, comm);
        steps             = {{shared[0], shared[1], shared[2]}};
        n_spheres         = static_cast<std::uint64_t>(shared[3]);
        result.dem_weight = shared[4];
      }
      result.sub_steps              = static_cast<unsigned int>(steps[0]);
      result.dem_time_step          = steps[1];
      result.dem_critical_time_step = steps[2];
      result.fe_time_step           = dt_fe;
      result.n_spheres              = n_spheres;
      result.fe_steps               = settling_steps + static_cast<unsigned int>(std::ceil(p.end_time / dt_fe - 1e-9));

      interface.initialise(sim.get());

      // --- Output ---------------------------------------------------------------------------
      std::filesystem::create_directories(dir / "fe");
      std::filesystem::create_directories(dir / "dem");
      MPI_Barrier(comm);
      std::unique_ptr<dem::VtuSeriesWriter> dem_writer;
      if (root)
      {
        dem_writer = std::make_unique<dem::VtuSeriesWriter>((dir / "dem").string());
        dem_writer->set_time_origin(start_time);
      }
      std::vector<double>      snapshot_times;
      std::vector<std::string> fe_files, particle_files, wall_files;
      auto snapshot = [&](const double time) {
        const unsigned int index = static_cast<unsigned int>(snapshot_times.size());
        solid.write_output((dir / "fe").string(), index);
        if (root)
        {
          dem_writer->write(*sim);
          char name[64];
          std::snprintf(name, sizeof name, "fe/solution_%04u.pvtu", index);
          fe_files.push_back(name);
          std::snprintf(name, sizeof name, "dem/particles_%05u.vtu", index);
          particle_files.push_back(name);
          std::snprintf(name, sizeof name, "dem/walls_%05u.vtu", index);
          wall_files.push_back(name);
          snapshot_times.push_back(time);
          write_coupled_pvd((dir / "coupled.pvd.incomplete").string(), snapshot_times, fe_files, particle_files, wall_files);
        }
        else
          snapshot_times.push_back(time);
      };

      // Vertical balance: the FE's supports that hold z, and the rigid zone walls on the
      // grains (N, up +). Collective.
      std::vector<unsigned int> supports;
      for (unsigned int f = 0; f < 6; ++f)
        if (p.solid.face_conditions[f] == fem::FaceCondition::fixed || p.solid.face_conditions[f] == fem::FaceCondition::roller)
          supports.push_back(f);
      auto support_z = [&]() { return supports.empty() ? 0. : solid.support_reaction(supports)[2]; };
      auto rigid_wall_z = [&]() {
        double z = 0.;
        if (root)
          for (std::size_t w = 0; w < rigid_faces.size(); ++w)
            z -= sim->walls()[w].force.z;
        MPI_Bcast(&z, 1, MPI_DOUBLE, 0, comm);
        return z;
      };

      std::ofstream csv;
      if (root)
      {
        csv.open(dir / "monitors.csv.incomplete");
        csv << "# Coupled DEM-FE run. Forces: z-sums over the interface (N, + up on the FE). Work (J) since the "
               "start; load work: surface loads, tractions and the FE's weight. E_int = fe_interface_work - "
               "dem_interface_work. Settlement -u_z (mm), area means over the zone's floor and roof. Negative "
               "times: settling under gravity (gravity_factor) before the loads.\n";
        csv << "time_s,load_factor,surface_load_z_N,dem_wall_force_z_N,fe_interface_load_z_N,force_balance_rel,"
               "wall_mismatch_m,fe_interface_work_J,dem_interface_work_J,interface_energy_error_J,load_work_J,"
               "floor_force_z_N,roof_force_z_N,floor_settlement_mm,roof_settlement_mm,surface_settlement_mm,dem_kinetic_J,fe_kinetic_J,"
               "gravity_factor,support_reaction_z_N,rigid_wall_force_z_N,dem_s,fe_s,exchange_s";
        for (std::size_t k = 0; k < p.monitor_points.size(); ++k)
          csv << ",sigma_zz_kPa_" << k + 1;
        csv << "\n";
        csv << std::setprecision(10);
      }

      if (root)
        out << "Coupled DEM-FE: " << n_spheres << " spheres in the zone " << box_text(zone) << ", "
            << (p.reinforcement == "geogrid"
                  ? "of them " + std::to_string(n_geogrid_spheres) + " of the geogrid " + p.geogrid.geometry().name +
                      " (" + std::to_string(sim->bonds().size()) + " bonds) at z = " + dem::fmt(p.geogrid_height) + " m, "
                  : std::string())
            << interface.n_faces() << " FE faces as " << 2 * interface.n_faces() << " DEM triangles, "
            << rigid_faces.size() << " rigid zone walls; FE " << result.n_fe_dofs << " dofs on "
            << dealii::Utilities::MPI::n_mpi_processes(comm) << " rank(s).\n"
            << "  FE step " << dem::fmt(dt_fe) << " s = " << result.sub_steps << " DEM steps of "
            << dem::fmt(result.dem_time_step) << " s (critical " << dem::fmt(result.dem_critical_time_step)
            << " s); " << result.fe_steps << " FE steps to " << dem::fmt(p.end_time) << " s"
            << (settling_steps > 0 ? " from " + dem::fmt(start_time) + " s (settling under gravity to 0 s)" : std::string())
            << ".\n";

      double dem_s = 0., fe_s = 0., exchange_s = 0.;
      const fem::Point3 top_centre = {{0.5 * (p.solid.domain.x_range[0] + p.solid.domain.x_range[1]),
                                       0.5 * (p.solid.domain.y_range[0] + p.solid.domain.y_range[1]), 0.}};
      const bool surface_in_mesh = !(top_centre[0] > zone.lower[0] && top_centre[0] < zone.upper[0] &&
                                     top_centre[1] > zone.lower[1] && top_centre[1] < zone.upper[1] &&
                                     zone.upper[2] >= -tol);
      auto monitor_row = [&](const ExchangeMonitors &m) {
        const double time        = solid.time();
        const double floor       = result.has_floor ? -interface.mean_displacement_on_plane(2, zone.lower[2])[2] : 0.;
        const double roof        = result.has_roof ? -interface.mean_displacement_on_plane(2, zone.upper[2])[2] : 0.;
        const double floor_force = result.has_floor ? interface.load_on_plane(2, zone.lower[2])[2] : 0.;
        const double roof_force  = result.has_roof ? interface.load_on_plane(2, zone.upper[2])[2] : 0.;
        const double surface     = surface_in_mesh ? -solid.point_values({top_centre})[0].displacement[2] : 0.;
        const double surface_w   = solid.external_work() - m.fe_work;
        const double fe_kinetic  = solid.kinetic_energy();
        const double total_load  = solid.total_surface_load(time)[2];
        const double support     = support_z();
        const double rigid       = rigid_wall_z();
        double balance = 0.;
        for (unsigned int d = 0; d < 3; ++d)
          balance = std::max(balance, std::abs(m.dem_wall_force[d] - m.fe_interface_load[d]));
        balance /= std::max(m.force_scale, 1e-300);
        result.max_force_balance_error = std::max(result.max_force_balance_error, balance);
        if (std::abs(surface_w) > 0.)
          result.max_relative_interface_energy_error =
            std::max(result.max_relative_interface_energy_error, std::abs(m.energy_error()) / std::abs(surface_w));
        std::vector<double> sigma;
        if (!p.monitor_points.empty())
          for (const fem::PointValues &v : solid.point_values(p.monitor_points))
            sigma.push_back(v.stress[2]);
        result.monitor_times.push_back(time);
        result.monitor_sigma_zz.push_back(sigma);
        result.floor_settlement   = floor;
        result.roof_settlement    = roof;
        result.floor_force        = floor_force;
        result.roof_force         = roof_force;
        result.surface_settlement = surface;
        result.load_work  = surface_w;
        result.support_reaction_z = support;
        result.rigid_wall_force_z = rigid;
        if (root)
        {
          const double dem_kinetic = sim->energies().kinetic_translational + sim->energies().kinetic_rotational;
          const double factor      = p.solid.surface_loads.empty() ? 0. : p.solid.surface_loads[0].history.value(time);
          csv << time << ',' << factor << ',' << total_load << ',' << m.dem_wall_force[2] << ','
              << m.fe_interface_load[2] << ',' << balance << ',' << m.max_wall_mismatch << ',' << m.fe_work << ',' << m.dem_work << ','
              << m.energy_error() << ',' << surface_w << ',' << floor_force << ',' << roof_force << ',' << 1e3 * floor << ',' << 1e3 * roof << ','
              << 1e3 * surface << ',' << dem_kinetic << ',' << fe_kinetic << ','
              << (p.solid.gravity > 0. ? gravity_factor(time) : 0.) << ',' << support << ',' << rigid << ','
              << dem_s << ',' << fe_s << ',' << exchange_s;
          for (const double value : sigma)
            csv << ',' << 1e-3 * value;
          csv << '\n';
        }
      };

      snapshot(start_time);
      monitor_row(interface.monitors());
      const unsigned int vtu_every =
        p.vtu_interval > 0. ? std::max(1u, static_cast<unsigned int>(std::lround(p.vtu_interval / dt_fe))) : 0u;
      dem::ProgressReporter progress(out, result.fe_steps, root, "coupled");
      double                surface_work = 0.; // for the gross work, every step
      for (unsigned int n = 1; n <= result.fe_steps; ++n)
      {
        Clock::time_point t0 = Clock::now();
        if (root && p.solid.gravity > 0.)
          sim->set_gravity({0., 0., -p.solid.gravity * gravity_factor(solid.time() + 0.5 * dt_fe)});
        interface.begin_interval(sim.get(), dt_fe);
        exchange_s += seconds_since(t0);

        t0 = Clock::now();
        interface.run_dem(sim.get(), result.sub_steps, dt_fe);
        dem_s += seconds_since(t0);

        t0 = Clock::now();
        const ExchangeMonitors &m = interface.end_interval(sim.get(), dt_fe);
        exchange_s += seconds_since(t0);

        t0 = Clock::now();
        solid.advance();
        fe_s += seconds_since(t0);

        t0 = Clock::now();
        interface.fe_stepped();
        exchange_s += seconds_since(t0);
        const double surface_work_now = solid.external_work() - interface.monitors().fe_work;
        result.load_work_gross += std::abs(surface_work_now - surface_work);
        surface_work = surface_work_now;
        if (after_step)
          after_step(root ? sim.get() : nullptr, solid);

        if (n % p.monitor_interval == 0 || n == result.fe_steps || n == settling_steps)
          monitor_row(m);
        if (n == settling_steps)
        {
          result.settled_support_reaction_z = result.support_reaction_z;
          result.settled_rigid_wall_force_z = result.rigid_wall_force_z;
          result.settled_fe_kinetic         = solid.kinetic_energy();
          double dem_kinetic                = root ? sim->energies().kinetic() : 0.;
          MPI_Bcast(&dem_kinetic, 1, MPI_DOUBLE, 0, comm);
          result.settled_dem_kinetic = dem_kinetic;
        }
        if ((vtu_every > 0 && n % vtu_every == 0) || n == result.fe_steps)
          snapshot(solid.time());
        progress.update(n);
      }
      progress.finish();

      const ExchangeMonitors &m = interface.monitors();
      {
        std::array<double, 2> energies{};
        if (root)
          energies = {{sim->energies().elastic, sim->energy_balance_error()}};
        MPI_Bcast(energies.data(), 2, MPI_DOUBLE, 0, comm);
        result.dem_elastic_energy       = energies[0];
        result.dem_energy_balance_error = energies[1];
      }
      result.dem_wall_force         = m.dem_wall_force;
      result.fe_interface_work      = m.fe_work;
      result.dem_interface_work     = m.dem_work;
      result.interface_energy_error = m.energy_error();
      result.dem_seconds            = dem_s;
      result.fe_seconds             = fe_s;
      result.exchange_seconds       = exchange_s;
      result.total_seconds          = seconds_since(start);

      const double end_load = -solid.total_surface_load(solid.time())[2]; // collective
      if (root)
      {
        csv.close();
        std::filesystem::rename(dir / "monitors.csv.incomplete", dir / "monitors.csv");
        std::filesystem::rename(dir / "coupled.pvd.incomplete", dir / "coupled.pvd");
        const double energy_share = std::abs(result.interface_energy_error) / std::max(result.load_work_gross, 1e-300);
        std::ostringstream s;
        s << "Coupled DEM-FE run\n"
          << "  spheres                      " << result.n_spheres << "\n"
          << "  FE dofs, interface faces     " << result.n_fe_dofs << ", " << result.n_interface_faces << "\n"
          << "  FE step, DEM step, N         " << dem::fmt(dt_fe) << " s, " << dem::fmt(result.dem_time_step)
          << " s, " << result.sub_steps << "\n"
          << "  FE steps                     " << result.fe_steps << "\n";
        if (result.has_floor)
          s << "  floor settlement             " << dem::fmt(1e3 * result.floor_settlement, "%.6g") << " mm\n";
        if (result.has_roof)
          s << "  roof settlement              " << dem::fmt(1e3 * result.roof_settlement, "%.6g") << " mm\n";
        s << "  surface settlement (centre)  " << dem::fmt(1e3 * result.surface_settlement, "%.6g") << " mm\n"
          << "  DEM interface force z        " << dem::fmt(result.dem_wall_force[2], "%.6g") << " N\n"
          << "  max force balance error      " << dem::fmt(result.max_force_balance_error) << " (relative)\n"
          << "  interface energy error       " << dem::fmt(result.interface_energy_error) << " J of load work "
          << dem::fmt(result.load_work) << " J (max ratio " << dem::fmt(result.max_relative_interface_energy_error)
          << "), of its gross work " << dem::fmt(result.load_work_gross) << " J: "
          << dem::fmt(100. * energy_share, "%.3g") << " %\n"
          << "  DEM energy balance error     " << dem::fmt(result.dem_energy_balance_error) << " J\n";
        if (p.solid.gravity > 0.)
        {
          const double weight = result.fe_weight + result.dem_weight;
          auto balance_line = [&](const char *when, const double support, const double rigid, const double load) {
            const double carried = support + rigid;
            s << "  " << when << dem::fmt(support, "%.10g") << " N by the supports and " << dem::fmt(rigid, "%.3g")
              << " N by the rigid zone walls against " << dem::fmt(weight + load, "%.10g") << " N weight and load: "
              << dem::fmt((carried - weight - load) / (weight + load), "%.3g") << " (relative)\n";
          };
          s << "  weight: FE " << dem::fmt(result.fe_weight, "%.10g") << " N, grains " << dem::fmt(result.dem_weight, "%.10g") << " N\n";
          balance_line("settled (t = 0)              ", result.settled_support_reaction_z, result.settled_rigid_wall_force_z, 0.);
          balance_line("at the end                   ", result.support_reaction_z, result.rigid_wall_force_z,
                       end_load);
          s << "  kinetic energy at t = 0      grains " << dem::fmt(result.settled_dem_kinetic) << " J, FE "
            << dem::fmt(result.settled_fe_kinetic) << " J\n";
        }
        s << "  time: DEM " << dem::fmt(dem_s) << " s, FE " << dem::fmt(fe_s) << " s, exchange " << dem::fmt(exchange_s)
          << " s (" << dem::fmt(100. * exchange_s / std::max(dem_s, 1e-12), "%.2g") << " % of DEM), total "
          << dem::fmt(result.total_seconds) << " s\n";
        if (result.load_work_gross > 0. && energy_share > 0.01)
          s << "  WARNING: the interface energy error is " << dem::fmt(100. * energy_share, "%.3g")
            << " % of the load's gross work (above 1 %): the exchange is inaccurate at this FE step. "
               "Reduce FE domain/Time/Time step (the error falls about as its cube; docs/coupling.md).\n";
        std::ofstream summary(dir / "summary.txt");
        summary << s.str();
        AssertThrow(summary, dealii::ExcMessage("Cannot write " + (dir / "summary.txt").string() + "."));
        out << s.str();
      }
      return result;
    }
    catch (const std::exception &e)
    {
      if (root)
        dem::mark_run_failed(dir.string(), {"monitors.csv", "coupled.pvd", "monitors.csv.incomplete", "coupled.pvd.incomplete"},
                             "coupled", e.what());
      throw;
    }
  }
} // namespace interlock::coupling
