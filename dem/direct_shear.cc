#include <dem/bond_statistics.h>
#include <dem/direct_shear.h>
#include <dem/format.h>
#include <dem/geogrid_model.h>
#include <dem/granular_box.h>
#include <dem/output.h>
#include <dem/progress.h>
#include <dem/run_directory.h>
#include <dem/specimen.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numeric>
#include <set>
#include <sstream>

namespace interlock::dem
{
  using dealii::ExcMessage;
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;
  namespace fs       = std::filesystem;

  namespace
  {
    std::vector<double> parse_doubles(const std::string &text)
    {
      return dealii::Utilities::string_to_double(dealii::Utilities::split_string_list(text, ','));
    }
  } // namespace

  GeogridSheet geogrid_sheet_in_box(const GeogridGeometry &geometry, const DirectShearParameters &sp,
                                    const std::string &name)
  {
    const ShearBoxGeometry &g  = sp.box;
    const double            rj = 0.5 * geometry.junction_sphere_diameter();
    const Vec3              lo = g.origin, hi = g.origin + Vec3{g.length, g.width, g.height};
    try
    {
      // The sheet inside the box (it throws unless the box holds a complete rib).
      GeogridSheet inside = build_geogrid_sheet(geometry, lo.x + rj, hi.x - rj, lo.y + rj, hi.y - rj, g.shear_plane_z());
      if (!sp.clamp_geogrid)
        return inside;
      // Clamped: over the box and a pitch beyond each side, so that every side has a row of
      // junctions outside; cut to the ribs that reach inside, whose outer parts are the clamp.
      const double beyond = std::max(geometry.pitch_md(), geometry.pitch_xmd()) + rj;
      return clamp_outside(build_geogrid_sheet(geometry, lo.x - beyond, hi.x + beyond, lo.y - beyond, hi.y + beyond,
                                               g.shear_plane_z()),
                           lo.x, hi.x, lo.y, hi.y);
    }
    catch (const std::exception &e)
    {
      // The builder's own reason, without deal.II's file/line decoration.
      std::string reason = e.what();
      if (const auto at = reason.find("Additional information:"); at != std::string::npos)
        reason = reason.substr(at + 23, reason.find("Stacktrace") - at - 23);
      std::replace(reason.begin(), reason.end(), '\n', ' ');
      for (std::size_t at; (at = reason.find("  ")) != std::string::npos;)
        reason.erase(at, 1);
      AssertThrow(false, ExcMessage("Geogrid " + name + " does not fit the shear box of " + fmt(1e3 * g.length) +
                                    " x " + fmt(1e3 * g.width) + " mm (Direct shear/Box size):" + reason +
                                    " Use a larger box or a geogrid of smaller pitch."));
    }
    return {};
  }

  void DirectShearParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Direct shear");
    prm.declare_entry("Box size", "300, 300, 200", Patterns::List(Patterns::Double(0.), 3, 3, ","),
                      "Length (x, the shear direction), width and height of the shear box (mm); two "
                      "equal halves. The seed study's box is 300 x 300 x 200 mm.");
    prm.declare_entry("Clearance", "50", Patterns::Double(0.),
                      "How far the upper half's sides reach above the box height (mm), room for dilation.");
    prm.declare_entry("Specimen file", "", Patterns::Anything(),
                      "A saved specimen (specimen.h5 of the specimen scenario) prepared in a box of the "
                      "shear box's footprint. Empty: prepare one from subsection Specimen (its Box is "
                      "replaced by the shear box) and save it as <output>/specimen/specimen.h5.");
    prm.declare_entry("Configurations", "none, BG1, BG2, TG1",
                      Patterns::List(Patterns::Selection("none|BG1|BG2|TG1|custom"), 1, 16, ","),
                      "Tests to run on the specimen: unreinforced (none) or with a geogrid at the "
                      "shear plane (presets of docs/geogrids.md, or custom: subsection Geogrid).");
    prm.declare_entry("Normal stresses", "6.7", Patterns::List(Patterns::Double(), 1, 32, ","),
                      "Normal stresses applied by the platen (kPa), each > 0; every configuration is run "
                      "at each. The seed study: 6.7 to 45 kPa.");
    prm.declare_entry("Shear speed", "10", Patterns::Double(),
                      "Speed of the upper half (mm/s), > 0. The inertial number it gives is printed; "
                      "above Maximum inertial number the run is refused.");
    prm.declare_entry("Maximum shear strain", "0.1", Patterns::Double(0., 1.),
                      "Shear strain (displacement / box length) at which the test ends; the seed: 10 %.");
    prm.declare_entry("Record interval", "0.5", Patterns::Double(0.),
                      "Shear displacement between rows of series.csv (mm); the lab logged every 1 mm. "
                      "Adjusted to divide the displacement to Maximum shear strain into equal intervals.");
    prm.declare_entry("Maximum consolidation time", "0.5", Patterns::Double(0.),
                      "Simulated time allowed for the platen servo to bring the specimen to the normal "
                      "stress before shearing (s).");
    prm.declare_entry("Consolidation creep", "0.01", Patterns::Double(0.),
                      "Consolidation also waits until the platen, still settling under sigma_n, moves "
                      "slower than this fraction of the shear speed (mean over 2 ms): a specimen sheared "
                      "while it still compacts is looser the faster it is sheared. 0: sigma_n alone "
                      "decides (within 2 % for three 2-ms means). consolidation.csv records the approach.");
    prm.declare_entry("Servo gain", "0.5", Patterns::Double(0., 1.),
                      "alpha of the PFC-style platen servo (v = G (sigma - target), G = alpha A / (k N_c dt)).");
    prm.declare_entry("Servo maximum speed", "50", Patterns::Double(0.), "Largest platen speed (mm/s).");
    prm.declare_entry("Servo integral time", "0.002", Patterns::Double(0.),
                      "Integral time T_i of the platen servo (s): v = G (e + int e dt / T_i) holds sigma_n "
                      "while the specimen dilates; 0: proportional only (PFC), which lags by v / G.");
    prm.declare_entry("Gap", "0", Patterns::Double(0.),
                      "Gap between the halves (mm): the upper half's sides start this far above the shear "
                      "plane so that the geogrid passes under them. 0: 1.25 x the largest junction sphere "
                      "radius of the configured geogrids (the same for every test of a study; with "
                      "Configurations = none alone it is 0, so set it to compare with a reinforced study).");
    prm.declare_entry("Geogrid clamp", "box sides", Patterns::Selection("box sides|none"),
                      "How the geogrid is held. box sides: it reaches through the slot between the halves "
                      "and its parts beyond the box's four sides are clamped to the lower half, as the lab "
                      "clamps the grid outside the specimen (the grid does not touch the box walls). none: "
                      "it lies free inside the box and touches the walls.");
    prm.declare_entry("Specimen preparation", "two layers", Patterns::Selection("two layers|one deposit"),
                      "How a specimen is prepared when no Specimen file is given. two layers: as the lab "
                      "fills the box, the lower half's grains are deposited, struck off and tamped level "
                      "with the underside of the thickest configured geogrid (the shear plane less its "
                      "largest junction radius), the geogrid (if any) is laid on them, and the upper half's "
                      "grains are deposited onto and through it: every configuration, the unreinforced "
                      "control included, is prepared the same way. one deposit: unreinforced specimens are "
                      "deposited in one go (reinforced ones still in two layers).");
    prm.declare_entry("Geogrid mass scaling", "1", Patterns::Double(1.),
                      "Factor S on the geogrid's density for a longer critical time step (light rib "
                      "spheres on stiff bonds set it); the geogrid keeps its true weight (gravity x 1/S). "
                      "Its effect on peak tau/sigma_n is checked in tests/app/direct_shear_runs.sh.");
    prm.declare_entry("Geogrid normal stiffness", "1e6", Patterns::Double(0.),
                      "Normal spring of grain-geogrid (and geogrid-geogrid) contacts (N/m).");
    prm.declare_entry("Geogrid tangential stiffness", "5e5", Patterns::Double(0.),
                      "Tangential spring of those contacts (N/m).");
    prm.declare_entry("Geogrid friction", "0.5", Patterns::Double(0.), "Friction coefficient of those contacts.");
    prm.declare_entry("Profile strains", "0.04, 0.05", Patterns::List(Patterns::Double(0., 1.), 0, 32, ","),
                      "Shear strains at which the contact-force profile with depth is written (seed Fig. 6: 4-5 %).");
    prm.declare_entry("Profile slice", "10", Patterns::Double(0.),
                      "Slice thickness of the profile (mm); one slice is centred on the shear plane.");
    prm.declare_entry("Snapshot strains", "0, 0.05, 0.1", Patterns::List(Patterns::Double(0., 1.), 0, 64, ","),
                      "Shear strains at which VTU snapshots (grains, walls, bonds, contact forces) are written.");
    prm.declare_entry("Shear band thickness", "0", Patterns::Double(0.),
                      "Thickness (mm) over which the shear displacement is taken to act for the inertial "
                      "number I = (v / t) D50 sqrt(rho / sigma_n); 0: 10 D50 of the grains.");
    prm.declare_entry("Maximum inertial number", "0.1", Patterns::Double(0.),
                      "Refuse shear speeds giving a larger inertial number (a warning is printed above 1e-3).");
    prm.leave_subsection();
  }


  void DirectShearParameters::parse(ParameterHandler &prm)
  {
    prm.enter_subsection("Direct shear");
    const std::vector<double> size = parse_doubles(prm.get("Box size"));
    box.length    = 1e-3 * size[0];
    box.width     = 1e-3 * size[1];
    box.height    = 1e-3 * size[2];
    box.clearance = 1e-3 * prm.get_double("Clearance");
    specimen_file = prm.get("Specimen file");
    configurations  = dealii::Utilities::split_string_list(prm.get("Configurations"), ',');
    normal_stresses = parse_doubles(prm.get("Normal stresses"));
    for (double &s : normal_stresses)
    {
      AssertThrow(s > 0. && std::isfinite(s),
                  ExcMessage("Direct shear/Normal stresses must all be > 0 kPa, got " + fmt(s) +
                             " kPa. Give the compressive stress the platen applies, e.g. 6.7."));
      s *= 1e3;
    }
    shear_speed = 1e-3 * prm.get_double("Shear speed");
    AssertThrow(shear_speed > 0. && std::isfinite(shear_speed),
                ExcMessage("Direct shear/Shear speed must be > 0 mm/s, got " + fmt(1e3 * shear_speed) + " mm/s."));
    max_shear_strain = prm.get_double("Maximum shear strain");
    AssertThrow(max_shear_strain > 0., ExcMessage("Direct shear/Maximum shear strain must be > 0."));
    record_interval = 1e-3 * prm.get_double("Record interval");
    AssertThrow(record_interval > 0., ExcMessage("Direct shear/Record interval must be > 0 mm."));
    max_consolidation_time = prm.get_double("Maximum consolidation time");
    consolidation_creep    = prm.get_double("Consolidation creep");
    servo_gain             = prm.get_double("Servo gain");
    servo_max_speed        = 1e-3 * prm.get_double("Servo maximum speed");
    servo_integral_time    = prm.get_double("Servo integral time");
    gap                    = 1e-3 * prm.get_double("Gap");
    clamp_geogrid          = prm.get("Geogrid clamp") == "box sides";
    two_layers             = prm.get("Specimen preparation") == "two layers";
    geogrid_mass_scaling   = prm.get_double("Geogrid mass scaling");
    geogrid_normal_stiffness     = prm.get_double("Geogrid normal stiffness");
    geogrid_tangential_stiffness = prm.get_double("Geogrid tangential stiffness");
    geogrid_friction             = prm.get_double("Geogrid friction");
    profile_strains  = parse_doubles(prm.get("Profile strains"));
    profile_slice    = 1e-3 * prm.get_double("Profile slice");
    AssertThrow(profile_slice > 0., ExcMessage("Direct shear/Profile slice must be > 0 mm."));
    snapshot_strains = parse_doubles(prm.get("Snapshot strains"));
    shear_band_thickness = 1e-3 * prm.get_double("Shear band thickness");
    max_inertial_number  = prm.get_double("Maximum inertial number");
    prm.leave_subsection();
    box.ledge = max_shear_strain * box.length + 0.01;
    box.validate();
  }

  void DirectShearScenarioParameters::parse(ParameterHandler &prm)
  {
    simulation.parse(prm);
    contact.parse(prm);
    shear.parse(prm);
    geogrid.parse(prm);
    bond.parse(prm);
    const double gap = shear.gap;
    for (const std::string &config : shear.configurations)
      if (config != "none")
      {
        GeogridInputParameters choice = geogrid;
        choice.preset                 = config;
        if (gap == 0.)
          shear.gap = std::max(shear.gap, 1.25 * 0.5 * choice.geometry().junction_sphere_diameter());
        geogrid_sheet_in_box(choice.geometry(), shear, config); // throws now if it does not fit
      }
    shear.box.gap = shear.gap;
    shear.box.validate();
    // The specimen entries matter only when a specimen is prepared here.
    if (shear.specimen_file.empty())
      specimen.parse(prm);
  }

  std::string configuration_name(const std::string &configuration)
  {
    return configuration == "none" ? std::string("unreinforced") : configuration;
  }

  std::string ShearTestCase::label() const
  {
    return configuration_name(geogrid) + "_" + fmt(1e-3 * normal_stress, "%g") + "kPa";
  }

  namespace
  {
    /** Capping (material 0) and geogrid (material 1) springs; walls as Contact/Walls for both. */
    ContactModel shear_contact_model(const ContactParameters &contact, const DirectShearParameters &sp)
    {
      ContactModel m = make_contact_model(contact);
      if (m.kind == ContactLawKind::hertz_mindlin)
      {
        // Unreinforced tests only (run_direct_shear_test() refuses a geogrid): material 1 is
        // never used, its entries copy the grains'.
        m.n_materials  = 2;
        m.hertz_sphere = {m.hertz_sphere[0], m.hertz_sphere[0], m.hertz_sphere[0], m.hertz_sphere[0]};
        m.hertz_wall   = {m.hertz_wall[0], m.hertz_wall[0]};
        m.elastic      = {m.elastic[0], m.elastic[0]};
        return m;
      }
      const LinearSpring cap = m.linear_sphere[0];
      LinearSpring       geo;
      geo.normal_stiffness     = sp.geogrid_normal_stiffness;
      geo.tangential_stiffness = sp.geogrid_tangential_stiffness;
      geo.friction             = sp.geogrid_friction;
      geo.damping              = cap.damping;
      ContactModel model = ContactModel::linear_with_geogrid(cap, geo, m.linear_wall[0]);
      // A clamped grid passes through the box's sides (the slot between the halves) and lies
      // beyond them on the lower ledge: it must not touch the walls.
      if (sp.clamp_geogrid)
        model.linear_wall[1] = LinearSpring{};
      return model;
    }

    /** Grain–grain contacts per grain (pairs of clumps touching, counted once). */
    double grain_coordination(const Simulation &sim)
    {
      const SphereSet                                   &s = sim.spheres();
      std::set<std::pair<std::uint64_t, std::uint64_t>> touching;
      for (const ContactRecord &c : sim.contacts())
        if (!c.is_wall && s.motion[c.sphere] == SphereSet::Motion::clump_member &&
            s.motion[c.other] == SphereSet::Motion::clump_member)
          touching.insert(std::minmax(s.body[c.sphere], s.body[c.other]));
      return sim.clumps().size() == 0 ? 0. : 2. * touching.size() / sim.clumps().size();
    }

    /** Mass-weighted median equivalent diameter of the grains (m). */
    double grain_d50(const Simulation &sim)
    {
      const ClumpSet          &c = sim.clumps();
      std::vector<std::size_t> order(c.size());
      std::iota(order.begin(), order.end(), 0);
      auto d = [&](const std::size_t k) { return sim.clump_bodies()[c.shape[k]].equivalent_diameter(); };
      std::sort(order.begin(), order.end(), [&](auto a, auto b) { return d(a) < d(b); });
      const double total = std::accumulate(c.mass.begin(), c.mass.end(), 0.);
      double       sum   = 0.;
      for (const std::size_t k : order)
        if ((sum += c.mass[k]) >= 0.5 * total)
          return d(k);
      return 0.;
    }

    struct Extent
    {
      Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
      void add(const Vec3 &p)
      {
        for (int k = 0; k < 3; ++k)
          lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
      }
    };

    /** The specimen in the shear box: grains copied from the saved state, geogrid, walls. */
    struct ShearSystem
    {
      std::unique_ptr<Simulation> sim;
      ShearBox                    box;
      PlacedGeogrid               geogrid;
      bool                        has_geogrid = false;
      std::size_t                 n_removed = 0;
    };

    ShearSystem build_shear_system(const DirectShearScenarioParameters &prm, const Simulation &saved,
                                   const std::string &specimen_file, const ShearTestCase &test, const double dt)
    {
      const DirectShearParameters &sp = prm.shear;
      const ShearBoxGeometry      &g  = sp.box;
      SimulationSettings           settings;
      settings.time_step        = dt;
      settings.time_step_safety = prm.simulation.time_step_safety;
      settings.gravity          = prm.simulation.gravity;
      settings.local_damping    = prm.contact.local_damping;
      settings.weight_factor    = {1., 1. / sp.geogrid_mass_scaling};
      settings.adaptive_skin    = prm.simulation.adaptive_skin;
      settings.skin_factor      = prm.simulation.skin_factor;

      const Vec3 lo = g.origin, hi = g.origin + Vec3{g.length, g.width, g.height};
      ShearSystem out;
      // The geogrid first (grains that would intersect it are left out).
      GeogridSheet sheet;
      if (test.geogrid != "none")
      {
        GeogridInputParameters choice = prm.geogrid;
        choice.preset                 = test.geogrid;
        sheet                         = geogrid_sheet_in_box(choice.geometry(), sp, test.geogrid);
        out.has_geogrid               = true;
      }

      // The saved box must be the shear box's footprint.
      Extent walls;
      for (const Wall &w : saved.walls())
        for (unsigned int k = 0; k < w.n_vertices(); ++k)
          walls.add(w.vertex(k));
      const double tol = 1e-3 * std::max(g.length, g.width);
      AssertThrow(std::abs(walls.lo.x - lo.x) < tol && std::abs(walls.hi.x - hi.x) < tol &&
                    std::abs(walls.lo.y - lo.y) < tol && std::abs(walls.hi.y - hi.y) < tol &&
                    std::abs(walls.lo.z - lo.z) < tol,
                  ExcMessage("Direct shear/Specimen file '" + specimen_file + "' was prepared in a box from (" +
                             fmt(1e3 * walls.lo.x) + ", " + fmt(1e3 * walls.lo.y) + ", " + fmt(1e3 * walls.lo.z) +
                             ") to (" + fmt(1e3 * walls.hi.x) + ", " + fmt(1e3 * walls.hi.y) +
                             ") mm, not in the shear box's footprint 0..." + fmt(1e3 * g.length) + " x 0..." +
                             fmt(1e3 * g.width) + " mm (Direct shear/Box size). Prepare it with Specimen/Box = 0, "
                             "0, 0, " + fmt(g.length) + ", " + fmt(g.width) + ", " + fmt(g.height) +
                             " (m), or leave Direct shear/Specimen file empty to prepare one here."));
      AssertThrow(saved.clumps().size() > 0,
                  ExcMessage("Direct shear/Specimen file '" + specimen_file + "' holds no grains (clumps)."));
      Extent grains;
      for (std::size_t i = 0; i < saved.spheres().size(); ++i)
      {
        const double r = saved.spheres().radius[i];
        grains.add(saved.spheres().position[i] + Vec3{r, r, r});
        grains.add(saved.spheres().position[i] - Vec3{r, r, r});
      }
      AssertThrow(grains.hi.z <= hi.z + g.clearance && grains.hi.z > g.shear_plane_z() + 0.25 * g.height,
                  ExcMessage("Direct shear/Specimen file '" + specimen_file + "': the grains reach " +
                             fmt(1e3 * (grains.hi.z - lo.z)) + " mm high; the shear box (Direct shear/Box size) is " +
                             fmt(1e3 * g.height) + " mm high with " + fmt(1e3 * g.clearance) +
                             " mm clearance. Prepare a specimen of the box's height."));

      out.sim = std::make_unique<Simulation>(shear_contact_model(prm.contact, sp), settings);
      Simulation &sim = *out.sim;

      const ClumpSet                  &c = saved.clumps();
      std::map<std::uint32_t, std::uint32_t> shape_of;
      std::uint64_t                    next_id = 0;
      for (std::size_t k = 0; k < c.size(); ++k)
      {
        // Touching is not intersecting: a grain deposited onto the grid overlaps it by its
        // contact's δ; setup() accepts up to settings.max_initial_overlap of the smaller radius.
        if (clump_reaches_into(saved, k, sheet.centre, sheet.radius, 0.5 * settings.max_initial_overlap))
        {
          ++out.n_removed;
          continue;
        }
        const std::uint32_t shape = c.shape[k];
        if (!shape_of.count(shape))
          shape_of[shape] = sim.add_clump_body(saved.clump_bodies()[shape]);
        const ClumpBody &body = saved.clump_bodies()[shape];
        sim.add_clump(shape_of[shape], c.mass[k] / body.solid_volume, c.position[k], c.orientation[k], next_id);
        next_id += body.member_offset.size();
      }

      ShearBoxGeometry geometry = g;
      out.box                   = add_shear_box(sim, geometry);
      Wall &platen              = sim.walls()[out.box.platen];
      platen.translate({0., 0., grains.hi.z - platen.vertex(0).z});

      if (out.has_geogrid)
      {
        const std::uint8_t law = sim.add_bond_law(prm.bond.law());
        out.geogrid = add_geogrid(sim, sheet, prm.geogrid.density * sp.geogrid_mass_scaling, law, 1, next_id, 1);
        attach_geogrid_edges(sim, out.geogrid, sheet, out.box.lower[0]);
      }
      return out;
    }

    /**
     * Wall readings averaged over an interval, every step's forces counted: a load cell's
     * reading (it integrates the force), not a few steps' samples of it. (Before 2026-12-24 the
     * records took 20 samples. On one trajectory of that day's servo the largest record error
     * was 9.1 % with 20 samples and 9.7 % with every step: the servo, not the sampling, made it.)
     */
    struct WallReadings
    {
      double tau_upper = 0., tau_lower = 0., sigma_platen = 0., sigma_bottom = 0.;
      int    n = 0;
      void   add(const Simulation &sim, const ShearBox &box)
      {
        const double A = box.geometry.length * box.geometry.width;
        tau_upper += -box.upper_half_force_x(sim) / A;
        tau_lower += box.lower_half_force_x(sim) / A;
        sigma_platen += sim.servo_stress(box.platen);
        sigma_bottom += -sim.walls()[box.bottom].force.z / A;
        ++n;
      }
      WallReadings mean() const
      {
        WallReadings m = *this;
        if (n > 0)
          m.tau_upper /= n, m.tau_lower /= n, m.sigma_platen /= n, m.sigma_bottom /= n;
        return m;
      }
    };

    /**
     * Run @p n_steps, reading the walls after every step, and return the mean. The steps run in
     * @p n_pieces calls of run_steps() (each starts with its own half kick), so that the
     * trajectory does not depend on how often the walls are read.
     */
    WallReadings run_read(Simulation &sim, const ShearBox &box, const std::uint64_t n_steps, const int n_pieces)
    {
      WallReadings                              r;
      const std::uint64_t                       piece = std::max<std::uint64_t>(1, n_steps / n_pieces);
      const std::function<void(std::uint64_t)> read  = [&](const std::uint64_t s) {
        if (s > 0) // the forces of the piece's previous step
          r.add(sim, box);
      };
      std::uint64_t done = 0;
      while (done < n_steps)
      {
        const std::uint64_t now = std::min(piece, n_steps - done);
        sim.run_steps(now, read);
        done += now;
        r.add(sim, box);
      }
      return r.mean();
    }

    ShearRecord measure(const Simulation &sim, const ShearBox &box, const double z0, const bool has_geogrid,
                        const WallReadings &readings)
    {
      const ShearBoxGeometry &g = box.geometry;
      const double            A = g.length * g.width;
      ShearRecord             r;
      r.time               = sim.time();
      r.shear_displacement = box.shear_displacement(sim);
      r.shear_strain       = r.shear_displacement / g.length;
      r.tau_upper          = readings.tau_upper;
      r.tau_lower          = readings.tau_lower;
      r.sigma_platen       = readings.sigma_platen;
      const double z_platen = sim.walls()[box.platen].vertex(0).z;
      r.normal_strain      = (z_platen - z0) / g.height;
      // Weight of the grains above the shear plane now, per area of the plane.
      double weight = 0.;
      for (std::size_t k = 0; k < sim.clumps().size(); ++k)
        if (sim.clumps().position[k].z > g.shear_plane_z())
          weight += sim.clumps().mass[k];
      r.sigma_plane  = r.sigma_platen + weight * norm(sim.settings().gravity) / A;
      r.sigma_bottom = readings.sigma_bottom;
      r.coordination = grain_coordination(sim);
      const Box everything{g.origin - Vec3{g.ledge + 1., 1., 1.}, g.origin + Vec3{g.length + g.ledge + 1., g.width + 1., g.height + g.clearance + 1.}};
      r.fabric = fabric_tensor(sim, everything);
      // Volume average over the specimen (A × its height), from all bodies' contacts.
      const Tensor3 stress   = contact_stress(sim, everything);
      r.contact_stress_zz    = stress[2][2] * everything.volume() / (A * (z_platen - g.origin.z));
      WallReadings now;
      now.add(sim, box);
      r.boundary_stress_zz = 0.5 * (now.sigma_platen + now.sigma_bottom); // the same instant as the contacts
      if (has_geogrid)
        for (const BondGroupStatistics &b : bond_group_statistics(sim))
          if (b.group == 1)
          {
            r.bond_mean_force = b.mean_force;
            r.bond_max_force  = b.max_force;
            r.rib_max_strain  = b.max_rib_strain;
            r.n_broken_bonds  = b.n_broken;
            r.n_parallel_broken_bonds = b.n_parallel_broken;
          }
      r.energies     = sim.energies();
      r.energy_error = sim.energy_balance_error();
      return r;
    }

    void write_series(const std::string &path, const ShearTestResult &res, const ShearBoxGeometry &g)
    {
      std::ofstream out(path);
      AssertThrow(out, ExcMessage("Cannot write '" + path + "'."));
      out << "# Interlock direct shear test " << res.test.label() << ": box " << fmt(1e3 * g.length) << " x "
          << fmt(1e3 * g.width) << " x " << fmt(1e3 * g.height) << " mm, shear plane at z = "
          << fmt(1e3 * g.shear_plane_z()) << " mm\n"
          << "# shear_strain = dx / L (L = " << fmt(1e3 * g.length) << " mm); normal_strain = dz / H (H = "
          << fmt(1e3 * g.height) << " mm), dilation positive, dz of the platen since the start of shearing\n"
          << "# tau = -F_x(upper half) / A (A = L x W, constant); tau_lower = F_x(lower half, with the geogrid "
             "clamps) / A, the check\n"
          << "# sigma_n_platen = measured platen stress (the applied stress: tau_over_sigma_n uses it); "
             "sigma_n_plane = platen + weight of the grains above the shear plane / A\n"
          << "# tau, tau_lower and sigma_n_platen are means over every step of each record interval (as a load "
             "cell reads); the other columns are read at the end of the interval\n"
          << "# fabric F_ij = (1/N_c) sum n_i n_j over all sphere contacts (z vertical: the seed's F_11 is F_zz)\n"
          << "# coordination = grain-grain contacts per grain; contact_stress_zz from contacts over the specimen "
             "volume, boundary_stress_zz = mean of platen and bottom\n";
      out << "shear_displacement_mm,shear_strain,tau_kPa,tau_lower_kPa,sigma_n_platen_kPa,sigma_n_plane_kPa,"
             "tau_over_sigma_n,tau_over_sigma_n_plane,normal_strain,coordination,F_xx,F_yy,F_zz,F_xy,F_xz,F_yz,"
             "contact_stress_zz_kPa,boundary_stress_zz_kPa,bond_mean_force_N,bond_max_force_N,rib_max_strain,"
             "broken_bonds,parallel_broken_bonds,E_kinetic_J,E_elastic_J,E_bond_J,D_friction_J,D_viscous_J,"
             "D_local_J,W_walls_J,energy_error_J,time_s\n";
      out.precision(8);
      for (const ShearRecord &r : res.series)
      {
        const EnergyBalance &e = r.energies;
        out << 1e3 * r.shear_displacement << ',' << r.shear_strain << ',' << 1e-3 * r.tau_upper << ','
            << 1e-3 * r.tau_lower << ',' << 1e-3 * r.sigma_platen << ',' << 1e-3 * r.sigma_plane << ','
            << r.tau_upper / r.sigma_platen << ',' << r.tau_upper / r.sigma_plane << ',' << r.normal_strain << ','
            << r.coordination << ',' << r.fabric[0][0] << ',' << r.fabric[1][1] << ',' << r.fabric[2][2] << ','
            << r.fabric[0][1] << ',' << r.fabric[0][2] << ',' << r.fabric[1][2] << ',' << 1e-3 * r.contact_stress_zz
            << ',' << 1e-3 * r.boundary_stress_zz << ',' << r.bond_mean_force << ',' << r.bond_max_force << ','
            << r.rib_max_strain << ',' << r.n_broken_bonds << ',' << r.n_parallel_broken_bonds << ',' << e.kinetic()
            << ',' << e.elastic << ',' << e.bond_elastic << ',' << e.dissipated_friction << ','
            << e.dissipated_viscous << ',' << e.dissipated_local_damping << ',' << e.work_by_walls << ','
            << r.energy_error << ',' << r.time << '\n';
      }
    }

    void write_profiles(const std::string &path, const ShearTestResult &res, const double z_plane)
    {
      std::ofstream out(path);
      AssertThrow(out, ExcMessage("Cannot write '" + path + "'."));
      out << "# Mean and largest normal force of sphere contacts (grain-grain and grain-geogrid) by the height "
             "of the contact point, test "
          << res.test.label() << "\n"
          << "shear_strain,z_mm,height_above_plane_mm,mean_normal_force_N,max_normal_force_N,n_contacts\n";
      for (const ShearProfile &p : res.profiles)
        for (std::size_t k = 0; k < p.profile.z_centre.size(); ++k)
          out << p.shear_strain << ',' << 1e3 * p.profile.z_centre[k] << ',' << 1e3 * (p.profile.z_centre[k] - z_plane)
              << ',' << p.profile.mean_normal_force[k] << ',' << p.profile.max_normal_force[k] << ','
              << p.profile.n_contacts[k] << '\n';
    }

    /** Features of the τ/σ_n and normal strain curves (see ShearTestResult). */
    void evaluate(ShearTestResult &res, const double record_interval, const double max_strain, const double height)
    {
      const auto &s = res.series;
      if (s.empty())
        return;
      std::size_t peak = 0;
      for (std::size_t k = 0; k < s.size(); ++k)
        if (s[k].ratio() > s[peak].ratio())
          peak = k;
      res.peak_ratio     = s[peak].ratio();
      res.strain_at_peak = s[peak].shear_strain;
      double sum = 0.;
      int    n   = 0;
      for (const ShearRecord &r : s)
        if (r.shear_strain >= 0.8 * max_strain)
          sum += r.ratio(), ++n;
      res.residual_ratio = n ? sum / n : s.back().ratio();
      const std::size_t lag = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(1e-3 / record_interval - 1e-9)));
      for (std::size_t k = 0; k < s.size(); ++k)
      {
        res.max_dilation = std::max(res.max_dilation, s[k].normal_strain);
        if (k + lag < s.size())
        {
          const double dz = (s[k + lag].normal_strain - s[k].normal_strain) * height;
          const double dx = s[k + lag].shear_displacement - s[k].shear_displacement;
          if (dx > 0.)
            res.peak_dilation_angle = std::max(res.peak_dilation_angle, std::atan2(dz, dx) * 180. / M_PI);
        }
      }
      double err_sum = 0.;
      int    n_err   = 0;
      for (const ShearRecord &r : s)
        if (r.shear_strain > 0.005)
        {
          const double e = std::abs(r.sigma_platen - res.test.normal_stress) / res.test.normal_stress;
          res.servo_error = std::max(res.servo_error, e);
          err_sum += e, ++n_err;
        }
      res.servo_mean_error = n_err ? err_sum / n_err : 0.;
      // Checks around the peak, averaged over ±1 mm of shear (single records are noisy).
      double up = 0., low = 0., cs = 0., bs = 0.;
      for (std::size_t k = (peak > lag ? peak - lag : 0); k <= std::min(s.size() - 1, peak + lag); ++k)
        up += s[k].tau_upper, low += s[k].tau_lower, cs += s[k].contact_stress_zz, bs += s[k].boundary_stress_zz;
      res.tau_mismatch = std::abs(up - low) / std::abs(up);
      res.stress_check = std::abs(cs - bs) / std::abs(bs);
      const double work = std::abs(s.back().energies.work_by_walls);
      res.energy_error  = work > 0. ? std::abs(s.back().energy_error) / work : 0.;
    }

    /** Largest |σzz(contacts) − σzz(boundary)| / σzz(boundary) around the peak of a sound test. */
    constexpr double stress_check_limit = 0.05;
    /** The largest servo error of a record (after 0.5 % strain) a constant-σ_n test may have. */
    constexpr double servo_error_limit = 0.02;

    std::string summary_text(const ShearTestResult &r)
    {
      std::ostringstream out;
      out << "test " << r.test.label() << ": " << r.n_grains << " grains (" << r.n_removed_grains
          << " left out where the geogrid lies), geogrid " << r.n_geogrid_spheres << " spheres, " << r.n_geogrid_bonds
          << " bonds; time step " << fmt(r.time_step) << " s\n"
          << "  shear speed " << fmt(1e3 * r.shear_speed) << " mm/s, gap between the halves " << fmt(1e3 * r.gap)
          << " mm (the upper half's sides start that far above the shear plane)\n"
          << "  porosity under the platen as shearing starts " << fmt(r.porosity, "%.4f") << "\n"
          << "  D50 of the grains " << fmt(1e3 * r.d50) << " mm, inertial number " << fmt(r.inertial_number)
          << (r.inertial_number > 1e-3 ? " (above 1e-3: not quasi-static)" : " (quasi-static: < 1e-3)") << "\n"
          << "  peak tau/sigma_n " << fmt(r.peak_ratio, "%.4f") << " at shear strain " << fmt(100. * r.strain_at_peak)
          << " %, residual (last 20 %) " << fmt(r.residual_ratio, "%.4f") << "\n"
          << "  max normal strain (dilation) " << fmt(100. * r.max_dilation) << " %, peak dilation angle "
          << fmt(r.peak_dilation_angle) << " deg\n"
          << "  weight of the upper grains adds " << fmt(1e-3 * r.upper_weight_stress) << " kPa on the shear plane ("
          << fmt(100. * r.upper_weight_stress / r.test.normal_stress) << " % of sigma_n)\n"
          << "  checks: servo sigma_n error max " << fmt(100. * r.servo_error) << " % (mean "
          << fmt(100. * r.servo_mean_error) << " %) after 0.5 % strain (" << fmt(100. * servo_error_limit)
          << " % allowed); tau upper vs lower "
          << fmt(100. * r.tau_mismatch) << " %; contact vs boundary stress " << fmt(100. * r.stress_check)
          << " % (5 % allowed); energy balance " << fmt(100. * r.energy_error) << " % of the wall work\n";
      if (r.n_geogrid_bonds > 0 && !r.series.empty())
        out << "  geogrid at the end: " << r.series.back().n_broken_bonds << " of " << r.n_geogrid_bonds
            << " bonds broken, " << r.series.back().n_parallel_broken_bonds
            << " more with the parallel bond broken and the contact bond holding (they carry no moment)\n";
      if (r.servo_error > servo_error_limit)
        out << "  warning: a record's platen stress strayed " << fmt(100. * r.servo_error)
            << " % from sigma_n (" << fmt(100. * servo_error_limit)
            << " % allowed): the test was not sheared at constant normal stress (tau/sigma_n uses "
               "the measured platen stress; read sigma_n_platen_kPa in series.csv). Lower Direct shear/Shear speed, "
               "or check Direct shear/Servo gain and Servo integral time (0 leaves the proportional servo's lag)\n";
      if (r.stress_check > stress_check_limit)
        out << "  warning: around the peak the contacts in the specimen carry " << fmt(100. * r.stress_check)
            << " % more or less vertical stress than the platen and base (5 % allowed): the peak is not the "
               "specimen's response; most likely a grain jammed between a wall of the box and the clamped geogrid "
               "or the other half (open particles.pvd and contacts.pvd, and read series.csv around the peak)\n";
      out << "  wall time " << fmt(r.wall_seconds) << " s";
      if (const StageTimes &t = r.stages; t.total > 0.)
      {
        auto share = [&t](const double stage) { return fmt(100. * stage / t.total, "%.0f") + " %"; };
        out << "; of its time loop (" << fmt(t.total) << " s): sphere pairs " << share(t.pairs)
            << ", per-sphere sums and integration " << share(t.spheres) << ", clumps " << share(t.clumps)
            << ", bonds " << share(t.bonds) << ", neighbour rebuilds " << share(t.rebuilds) << ", other "
            << share(t.other());
      }
      out << "\n";
      return out.str();
    }
  } // namespace

  ShearTestResult run_direct_shear_test(const DirectShearScenarioParameters &prm, const std::string &specimen_file,
                                        const ShearTestCase &test, const std::string &directory, std::ostream &log)
  {
    const auto                   start = std::chrono::steady_clock::now();
    const DirectShearParameters &sp    = prm.shear;
    const ShearBoxGeometry      &g     = sp.box;
    const double                 A     = g.length * g.width;
    AssertThrow(test.normal_stress > 0.,
                ExcMessage("Direct shear/Normal stresses must be > 0 kPa, got " + fmt(1e-3 * test.normal_stress) + "."));
    AssertThrow(fs::exists(specimen_file),
                ExcMessage("Direct shear/Specimen file '" + specimen_file + "' does not exist. Prepare one with "
                           "the specimen scenario, or leave the entry empty."));

    AssertThrow(prm.contact.law == "linear" || test.geogrid == "none",
                ExcMessage("Direct shear " + test.label() + ": Contact/Law = hertz mindlin works for unreinforced "
                           "tests only (the grain-geogrid contacts are linear springs: Direct shear/Geogrid normal "
                           "stiffness). Use Contact/Law = linear with a geogrid."));
    ShearTestResult res;
    res.test = test;

    // The saved specimen, read once.
    SimulationSettings probe;
    probe.time_step = 1e-30;
    probe.gravity   = prm.simulation.gravity;
    Simulation saved(shear_contact_model(prm.contact, sp), probe);
    saved.load_state(specimen_file);

    ShearSystem system = build_shear_system(prm, saved, specimen_file, test, 1e-30);
    Simulation &sim    = *system.sim;
    sim.setup();
    // The specimen was prepared at Simulation/Time step, so the grains allow it; a geogrid's
    // bonds may need a shorter one (BG2's thin ribs): such a test runs at Time step safety × its
    // critical step, and says so.
    const double dt = std::min(prm.simulation.time_step, prm.simulation.time_step_safety * sim.critical_time_step());
    if (dt < prm.simulation.time_step)
      log << "direct shear " << test.label() << ": Simulation/Time step = " << fmt(prm.simulation.time_step)
          << " s exceeds Time step safety x the critical step of this test (" << sim.critical_time_step_origin()
          << "); it runs at " << fmt(dt) << " s\n";
    sim.set_time_step(dt);
    res.time_step        = dt;
    res.n_grains         = sim.clumps().size();
    res.n_removed_grains = system.n_removed;
    res.n_geogrid_spheres = system.geogrid.n_spheres;
    res.n_geogrid_bonds   = system.geogrid.n_bonds;
    res.d50               = grain_d50(sim);

    // Inertial number of the shear, refused above the limit before anything runs.
    const double rho  = sim.clumps().mass[0] / sim.clump_bodies()[sim.clumps().shape[0]].solid_volume;
    const double band = sp.shear_band_thickness > 0. ? sp.shear_band_thickness : 10. * res.d50;
    res.inertial_number = sp.shear_speed / band * res.d50 * std::sqrt(rho / test.normal_stress);
    res.shear_speed     = sp.shear_speed;
    res.gap             = g.gap;
    AssertThrow(res.inertial_number <= sp.max_inertial_number,
                ExcMessage("Direct shear/Shear speed = " + fmt(1e3 * sp.shear_speed) + " mm/s gives an inertial number I = " +
                           fmt(res.inertial_number) + " at sigma_n = " + fmt(1e-3 * test.normal_stress) +
                           " kPa (D50 " + fmt(1e3 * res.d50) + " mm, shear band " + fmt(1e3 * band) +
                           " mm), above Direct shear/Maximum inertial number = " + fmt(sp.max_inertial_number) +
                           ": the test would be dynamic. Lower the shear speed (quasi-static: I < 1e-3)."));
    log << "direct shear " << test.label() << ": " << res.n_grains << " grains (" << sim.spheres().size()
        << " spheres)";
    if (system.has_geogrid)
      log << ", geogrid " << res.n_geogrid_spheres << " spheres / " << res.n_geogrid_bonds << " bonds ("
          << system.n_removed << " grains left out where it lies)";
    log << "; time step " << fmt(dt) << " s (" << sim.critical_time_step_origin() << "), shear speed "
        << fmt(1e3 * sp.shear_speed) << " mm/s, inertial number " << fmt(res.inertial_number)
        << ", gap between the halves " << fmt(1e3 * g.gap) << " mm\n";
    const double h0 = sim.walls()[system.box.platen].vertex(0).z - g.origin.z;
    if (std::abs(h0 - g.height) > 0.05 * g.height)
      log << "direct shear: warning: the specimen is " << fmt(1e3 * h0) << " mm high in a " << fmt(1e3 * g.height)
          << " mm box: the shear plane is not at its mid-height (prepare more grains: Specimen/Estimated porosity)\n";
    if (res.inertial_number > 1e-3)
      log << "direct shear: warning: inertial number " << fmt(res.inertial_number)
          << " > 1e-3: not quasi-static; lower Direct shear/Shear speed for a rate-independent result\n";

    std::vector<std::string> results;
    if (!directory.empty())
    {
      results = {"series.csv", "profiles.csv"};
      start_run_directory(directory, results, "");
      fs::remove(fs::path(directory) / "used_parameters.prm");
    }
    try
    {
      // Consolidation: the platen servo brings the specimen to sigma_n.
      WallServo servo;
      servo.wall          = system.box.platen;
      servo.axis          = {0., 0., 1.};
      servo.target_stress = test.normal_stress;
      servo.area          = A;
      servo.gain_factor   = sp.servo_gain;
      servo.max_speed     = sp.servo_max_speed;
      servo.integral_time = sp.servo_integral_time;

      sim.set_servo(servo);
      const std::uint64_t block   = std::max<std::uint64_t>(50, static_cast<std::uint64_t>(2e-3 / dt));
      const double        creep_limit = sp.consolidation_creep * sp.shear_speed;
      std::ofstream       approach;
      if (!directory.empty())
      {
        approach.open(fs::path(directory) / "consolidation.csv");
        approach << "# consolidation of " << test.label() << ": means over " << fmt(block * dt) << " s blocks; "
                 << "platen_speed = its downward speed over the block; the test shears from the last row\n"
                 << "time_s,sigma_n_platen_kPa,platen_z_mm,platen_speed_mm_s,coordination,E_kinetic_J\n";
      }
      int    settled = 0;
      double e = 0., creep = 0.;
      while (settled < 3 || sim.time() < 0.01)
      {
        const double z_before = sim.walls()[system.box.platen].vertex(0).z;
        const double t_before = sim.time();
        const double sigma    = run_read(sim, system.box, block, 20).sigma_platen;
        const double z_after  = sim.walls()[system.box.platen].vertex(0).z;
        e     = std::abs(sigma - test.normal_stress) / test.normal_stress;
        creep = (z_before - z_after) / (sim.time() - t_before);
        if (approach.is_open())
          approach << sim.time() << ',' << 1e-3 * sigma << ',' << 1e3 * (z_after - g.origin.z) << ',' << 1e3 * creep
                   << ',' << grain_coordination(sim) << ',' << sim.energies().kinetic() << '\n';
        settled = e < 0.02 && (creep_limit == 0. || std::abs(creep) < creep_limit) ? settled + 1 : 0;
        AssertThrow(sim.time() <= sp.max_consolidation_time,
                    ExcMessage("Direct shear " + test.label() + ": the platen servo did not hold sigma_n within 2 % " +
                               (creep_limit > 0. ? "with the platen creeping slower than " + fmt(1e3 * creep_limit) +
                                                     " mm/s (Direct shear/Consolidation creep x Shear speed) "
                                                 : std::string()) +
                               "(means over 2 ms) within Direct shear/Maximum consolidation time = " +
                               fmt(sp.max_consolidation_time) + " s (error now " + fmt(100. * e) + " %, creep " +
                               fmt(1e3 * creep) + " mm/s). Raise it, or Direct shear/Servo maximum speed."));
      }
      approach.close();
      log << "direct shear " << test.label() << ": consolidated at sigma_n " << fmt(1e-3 * sim.servo_stress(system.box.platen))
          << " kPa after " << fmt(sim.time()) << " s (platen creep " << fmt(1e3 * creep) << " mm/s, coordination "
          << fmt(grain_coordination(sim)) << ")\n";

      const double z0 = sim.walls()[system.box.platen].vertex(0).z;
      res.porosity    = 1. - solid_volume(sim) / (g.length * g.width * (z0 - g.origin.z));
      double       upper = 0.;
      for (std::size_t k = 0; k < sim.clumps().size(); ++k)
        if (sim.clumps().position[k].z > g.shear_plane_z())
          upper += sim.clumps().mass[k];
      res.upper_weight_stress = upper * norm(prm.simulation.gravity) / A;

      // Shearing.
      system.box.set_shear_velocity(sim, sp.shear_speed);
      // The steps to the end strain, spread evenly over the records: record k ends at step
      // k n_steps / n_records, so the series ends at the maximum strain whatever dt is.
      const double        x_end     = sp.max_shear_strain * g.length;
      const std::uint64_t n_steps   = std::max<std::uint64_t>(1, std::llround(x_end / (sp.shear_speed * dt)));
      const std::uint64_t n_records = std::clamp<std::uint64_t>(std::llround(x_end / sp.record_interval), 1, n_steps);
      const auto          end_of    = [&](const std::uint64_t k) { return k * n_steps / n_records; };
      ProgressReporter    progress(log, n_steps, prm.simulation.progress, "direct shear " + test.label());
      std::unique_ptr<VtuSeriesWriter> snapshots;
      if (!directory.empty())
      {
        snapshots = std::make_unique<VtuSeriesWriter>(directory);
        snapshots->set_write_contacts(true);
      }
      std::vector<double> profile_at = sp.profile_strains, snapshot_at = sp.snapshot_strains;
      std::sort(profile_at.begin(), profile_at.end());
      std::sort(snapshot_at.begin(), snapshot_at.end());
      std::size_t next_profile = 0, next_snapshot = 0;
      // Slices aligned so that one is centred on the shear plane.
      const double       h  = sp.profile_slice;
      const unsigned int below = static_cast<unsigned int>(std::floor((g.shear_plane_z() - g.origin.z) / h - 0.5));
      const double       z_lo  = g.shear_plane_z() - (below + 0.5) * h;
      const unsigned int n_slices = 2 * below + 1 + static_cast<unsigned int>(std::ceil(g.clearance / h));
      for (std::uint64_t k = 0; k <= n_records; ++k)
      {
        WallReadings readings;
        if (k > 0)
          readings = run_read(sim, system.box, end_of(k) - end_of(k - 1), 20);
        else
          readings.add(sim, system.box);
        progress.update(end_of(k));
        const ShearRecord r = measure(sim, system.box, z0, system.has_geogrid, readings);
        res.series.push_back(r);
        while (next_profile < profile_at.size() && r.shear_strain >= profile_at[next_profile] - 1e-9)
        {
          res.profiles.push_back({r.shear_strain, force_profile(sim, z_lo, z_lo + n_slices * h, n_slices)});
          ++next_profile;
        }
        while (next_snapshot < snapshot_at.size() && r.shear_strain >= snapshot_at[next_snapshot] - 1e-9)
        {
          if (snapshots)
            snapshots->write(sim);
          ++next_snapshot;
        }
      }
      progress.finish();
      evaluate(res, sp.record_interval, sp.max_shear_strain, g.height);
      res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      res.stages       = sim.stage_times();

      if (!directory.empty())
      {
        write_series((fs::path(directory) / "series.csv").string(), res, g);
        write_profiles((fs::path(directory) / "profiles.csv").string(), res, g.shear_plane_z());
        std::ofstream summary(fs::path(directory) / "summary.txt");
        summary << "# Interlock direct shear test: complete\n" << summary_text(res);
      }
      log << summary_text(res);
      return res;
    }
    catch (const std::exception &e)
    {
      if (!directory.empty())
        mark_run_failed(directory, results, "direct shear test " + test.label(), e.what());
      throw;
    }
  }

  ShearTestComparison compare_to_unreinforced(const ShearTestResult &test, const ShearTestResult *unreinforced,
                                              const double shear_plane_z)
  {
    ShearTestComparison out;
    auto nearest_5 = [](const ShearTestResult &r) -> const ShearProfile * {
      const ShearProfile *best = nullptr;
      for (const ShearProfile &p : r.profiles)
        if (!best || std::abs(p.shear_strain - 0.05) < std::abs(best->shear_strain - 0.05))
          best = &p;
      return best;
    };
    const ShearProfile *mine = nearest_5(test);
    std::size_t         plane = 0;
    if (mine)
    {
      for (std::size_t k = 0; k < mine->profile.z_centre.size(); ++k)
        if (std::abs(mine->profile.z_centre[k] - shear_plane_z) < std::abs(mine->profile.z_centre[plane] - shear_plane_z))
          plane = k;
      out.interface_force = mine->profile.mean_normal_force[plane];
    }
    if (!unreinforced || unreinforced == &test)
    {
      out.efficiency = 1.;
      return out;
    }
    out.efficiency = unreinforced->peak_ratio > 0. ? test.peak_ratio / unreinforced->peak_ratio : 0.;
    const ShearProfile *ref = nearest_5(*unreinforced);
    if (!mine || !ref || ref->profile.z_centre.size() != mine->profile.z_centre.size())
      return out;
    auto raised = [&](const std::size_t k) {
      return mine->profile.mean_normal_force[k] > 1.1 * ref->profile.mean_normal_force[k];
    };
    if (!raised(plane))
      return out;
    std::size_t up = plane, down = plane;
    while (up + 1 < mine->profile.z_centre.size() && raised(up + 1))
      ++up;
    while (down > 0 && raised(down - 1))
      --down;
    out.zone_depth = std::max(mine->profile.z_centre[up] - shear_plane_z, shear_plane_z - mine->profile.z_centre[down]);
    return out;
  }

  std::string prepare_shear_specimen(const DirectShearScenarioParameters &prm, const std::string &config,
                                     const std::string &directory, const std::string &input_directory,
                                     const std::string &used_parameters, std::ostream &log,
                                     std::shared_ptr<const LowerLayer> *lower_layer)
  {
    SpecimenScenarioParameters sp;
    sp.simulation                  = prm.simulation;
    sp.simulation.output_directory = directory;
    sp.contact                     = prm.contact;
    sp.specimen                    = prm.specimen;
    const ShearBoxGeometry &g      = prm.shear.box;
    sp.specimen.box                = {g.origin, g.origin + Vec3{g.length, g.width, g.height}};
    GeogridSheet sheet;
    if (config != "none")
    {
      GeogridInputParameters choice = prm.geogrid;
      choice.preset                 = config;
      sheet                         = geogrid_sheet_in_box(choice.geometry(), prm.shear, config);
    }
    // Every specimen of a study gets the same level: the underside of the thickest grid.
    double r_max = 0.;
    for (const std::string &c : prm.shear.configurations)
      if (c != "none")
      {
        GeogridInputParameters choice = prm.geogrid;
        choice.preset                 = c;
        r_max = std::max(r_max, 0.5 * choice.geometry().junction_sphere_diameter());
      }
    if (config != "none" || prm.shear.two_layers)
      sp.specimen.layer_height = 0.5 * g.height - r_max;
    log << "direct shear: preparing the " << configuration_name(config) << " specimen in the shear box's footprint"
        << (sp.specimen.layer_height > 0. ? ", in two layers levelled " + fmt(1e3 * r_max, "%.2f") +
                                              " mm below the shear plane"
                                          : "")
        << (config == "none" ? "" : ", the geogrid laid between them") << '\n';
    const SpecimenReport report = run_specimen_scenario(sp, input_directory, used_parameters, log, sheet.centre,
                                                        sheet.radius, lower_layer ? *lower_layer : nullptr);
    if (lower_layer)
      *lower_layer = report.lower_layer;
    return (fs::path(directory) / "specimen.h5").string();
  }

  std::vector<ShearTestResult> run_direct_shear_scenario(const DirectShearScenarioParameters &prm,
                                                         const std::string &input_directory,
                                                         const std::string &used_parameters, std::ostream &log)
  {
    const std::string              &dir     = prm.simulation.output_directory;
    const std::vector<std::string>  results = {"summary.csv", "summary.md"};
    start_run_directory(dir, results, used_parameters);
    try
    {
      set_threads(prm.simulation.threads);
      std::string specimen = prm.shear.specimen_file;
      if (!specimen.empty())
      {
        fs::path p(specimen);
        if (p.is_relative() && !fs::exists(p) && !input_directory.empty())
          p = fs::path(input_directory) / p;
        specimen = p.string();
        AssertThrow(fs::exists(specimen), ExcMessage("Direct shear/Specimen file '" + prm.shear.specimen_file +
                                                     "' does not exist (looked in the working directory and next to "
                                                     "the input file)."));
      }
      // One specimen per configuration, prepared as the lab fills the box: the lower half's
      // grains, then the geogrid on them, then the upper half's grains onto and through it;
      // each serves every normal stress. Or the given file for all (grains crossing a geogrid
      // are then left out).
      // In two layers, every specimen is built on the same levelled lower layer.
      std::map<std::string, std::string> specimen_of;
      std::shared_ptr<const LowerLayer>  lower_layer;
      for (const std::string &config : prm.shear.configurations)
      {
        if (!specimen.empty())
        {
          specimen_of[config] = specimen;
          continue;
        }
        specimen_of[config] = prepare_shear_specimen(prm, config, (fs::path(dir) / ("specimen_" + configuration_name(config))).string(),
                                                     input_directory, used_parameters, log, &lower_layer);
      }

      std::vector<ShearTestResult> all;
      for (const double sigma : prm.shear.normal_stresses)
        for (const std::string &config : prm.shear.configurations)
        {
          const ShearTestCase test{config, sigma};
          all.push_back(run_direct_shear_test(prm, specimen_of[config], test, (fs::path(dir) / test.label()).string(), log));
        }

      // The table.
      std::ofstream csv(fs::path(dir) / "summary.csv"), md(fs::path(dir) / "summary.md");
      csv << "test,geogrid,sigma_n_kPa,peak_tau_over_sigma_n,strain_at_peak,residual_tau_over_sigma_n,max_dilation,"
             "peak_dilation_angle_deg,efficiency_alpha,interface_force_N,zone_depth_mm,servo_error_max,"
             "tau_upper_lower_mismatch,stress_check,inertial_number,grains,removed_grains,wall_seconds,porosity\n";
      md << "| test | porosity | peak τ/σn | strain at peak | residual τ/σn | max dilation | peak ψ (°) | α | interface force (N) "
            "| zone depth (mm) | servo error | τ up/low | σ check |\n"
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
      for (const ShearTestResult &r : all)
      {
        const ShearTestResult *ref = nullptr;
        for (const ShearTestResult &u : all)
          if (u.test.geogrid == "none" && u.test.normal_stress == r.test.normal_stress)
            ref = &u;
        const ShearTestComparison c = compare_to_unreinforced(r, ref, prm.shear.box.shear_plane_z());
        csv << r.test.label() << ',' << r.test.geogrid << ',' << 1e-3 * r.test.normal_stress << ',' << r.peak_ratio << ','
            << r.strain_at_peak << ',' << r.residual_ratio << ',' << r.max_dilation << ',' << r.peak_dilation_angle << ','
            << (ref ? c.efficiency : 0.) << ',' << c.interface_force << ',' << 1e3 * c.zone_depth << ',' << r.servo_error
            << ',' << r.tau_mismatch << ',' << r.stress_check << ',' << r.inertial_number << ',' << r.n_grains << ','
            << r.n_removed_grains << ',' << r.wall_seconds << ',' << r.porosity << '\n';
        md << "| " << r.test.label() << " | " << fmt(r.porosity, "%.4f") << " | " << fmt(r.peak_ratio, "%.3f") << " | " << fmt(100. * r.strain_at_peak, "%.2f")
           << " % | " << fmt(r.residual_ratio, "%.3f") << " | " << fmt(100. * r.max_dilation, "%.2f") << " % | "
           << fmt(r.peak_dilation_angle, "%.1f") << " | " << (ref ? fmt(c.efficiency, "%.3f") : std::string("–")) << " | "
           << fmt(c.interface_force, "%.2f") << " | " << fmt(1e3 * c.zone_depth, "%.0f") << " | "
           << fmt(100. * r.servo_error, "%.2f") << " %" << (r.servo_error > servo_error_limit ? " ⚠" : "") << " | "
           << fmt(100. * r.tau_mismatch, "%.1f") << " % | "
           << fmt(100. * r.stress_check, "%.1f") << " %" << (r.stress_check > stress_check_limit ? " ⚠" : "") << " |\n";
      }
      md << "\nPorosity: of the specimen under the platen as shearing starts, the geogrid's spheres counted as "
            "solid; σn is the applied platen stress; α = tan δ / tan φ against the unreinforced test at the same σn; "
            "interface force: mean normal force of contacts in the slice at the shear plane at the profile strain "
            "nearest 5 %; zone depth: furthest distance from the plane to which that profile stays 10 % above the "
            "unreinforced one. Checks: largest servo error after 0.5 % strain, |τ_upper − τ_lower| / τ_upper and "
            "|σzz(contacts) − σzz(boundary)| / σzz(boundary) around the peak. ⚠ on the servo error: a record strayed "
            "more than 2 % from σn. ⚠ on the σ check: it exceeds 5 %, so "
            "the peak is not the specimen's response (most likely a grain jammed against a wall or the clamped "
            "geogrid: see the test's summary.txt).\n";
      log << "direct shear: written to " << dir << " (summary.csv, summary.md, one directory per test); plot with "
          << "/usr/bin/python3 examples/direct_shear/plot_direct_shear.py " << dir << '\n';
      return all;
    }
    catch (const std::exception &e)
    {
      mark_run_failed(dir, results, "direct shear scenario", e.what());
      throw;
    }
  }
} // namespace interlock::dem
