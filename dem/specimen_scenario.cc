#include <dem/granular_box.h>
#include <dem/output.h>
#include <dem/run_directory.h>
#include <dem/shape/grading.h>
#include <dem/specimen_scenario.h>
#include <dem/format.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/utilities.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace interlock::dem
{
  using dealii::ExcMessage;
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;
  namespace fs       = std::filesystem;

  namespace
  {
    std::string resolve(const std::string &file, const std::string &input_directory)
    {
      fs::path p(file);
      if (p.is_relative() && !input_directory.empty() && !fs::exists(p))
        p = fs::path(input_directory) / p;
      return p.string();
    }

    /** An optional number >= 0 of the input: empty is unset; anything else must be one. */
    std::optional<double> optional_nonnegative(const std::string &text, const std::string &entry)
    {
      const std::string t = dealii::Utilities::trim(text);
      if (t.empty())
        return std::nullopt;
      AssertThrow(Patterns::Double(0.).match(t),
                  ExcMessage(entry + " = '" + t + "' is invalid: give a number >= 0, or leave it empty."));
      return dealii::Utilities::string_to_double(t);
    }

    /** The throughput the specimen estimate's wall time assumes: about what the clump pack of
     *  bench/clump_pack.sh measured on one core (45–91 ns per sphere-step; README, "Speed"). */
    constexpr double reference_ns_per_sphere_step = 50.;

    /**
     * The estimate's critical step from the clumps themselves, as Simulation::setup() computes it
     * for linear springs: each template scaled to the grading's smallest size (so a lower bound
     * of setup's value, whose grains are sampled), against the stiffest contact (with a sphere
     * or a wall). The grading alone gives √(m/k_n) of an equal sphere against the grains' k_n;
     * for the paper tier the walls' stiffness (about 2.6×) and the clump's rotation (about 2.3×)
     * make the step 5.9× shorter. For Hertz–Mindlin the estimate stays the grading's (setup()
     * uses the Rayleigh step there). Returns whether the step is now the clumps' own, so that a
     * larger time step can be refused on it.
     */
    bool clump_critical_step(SpecimenEstimate &e, const std::vector<ClumpBody> &shapes, const double density,
                             const ContactParameters &contact)
    {
      const double kn = std::max(contact.sphere.normal_stiffness, contact.wall.normal_stiffness);
      const double kt = std::max(contact.sphere.tangential_stiffness, contact.wall.tangential_stiffness);
      if (contact.law != "linear" || !(density > 0.) || !(kn > 0. || kt > 0.) || !(e.smallest_grain > 0.))
        return false;
      for (const ClumpBody &t : shapes)
      {
        const ClumpBody b    = scaled(t, e.smallest_grain / t.equivalent_diameter());
        const double    mass = density * b.solid_volume;
        bool            rotational = false;
        const double    dt = b.critical_step(mass, (mass / b.volume) * b.principal_moments, kn, kt, &rotational);
        if (e.critical_time_step <= 0. || dt < e.critical_time_step)
          e.set_critical_step(dt, std::string(rotational ? "the rotation" : "the translation") +
                                    " of the smallest grain as a clump of '" + t.name + "'");
      }
      return true;
    }
  } // namespace

  void SpecimenInputParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Specimen");
    prm.declare_entry("Box", "0, 0, 0, 0.1, 0.1, 0.1", Patterns::List(Patterns::Double(), 6, 6, ","),
                      "The container x0, y0, z0, x1, y1, z1 (m); its top face is the compaction platen.");
    prm.declare_entry("Templates", "", Patterns::List(Patterns::FileName(), 0, 1000, ","),
                      "Grain shapes: template files of data/templates/ (x_m,y_m,z_m,radius_m with "
                      "a header, see docs/shapes.md), comma separated; each grain takes one at random. "
                      "Relative to the working directory or the input file.");
    prm.declare_entry("Grading", "", Patterns::FileName(),
                      "Sieve table (CSV: size_m, percent_passing), e.g. data/gradings/seed_capping.csv.");
    prm.declare_entry("Scalping size", "0", Patterns::Double(0.),
                      "Lower cut-off (m): grains finer than this are not generated (0: the smallest sieve).");
    prm.declare_entry("Scalping", "replace", Patterns::Selection("drop|replace"),
                      "What happens to the mass below the cut-off: 'drop' it, or 'replace' it by grains "
                      "of the smallest retained class (keeps the mass).");
    prm.declare_entry("Density", "2100", Patterns::Double(0.), "Grain density rho_s (kg/m^3).");
    prm.declare_entry("Deposition friction", "0.1", Patterns::Double(0.),
                      "Grain-grain friction coefficient while depositing (and compacting, unless "
                      "Compaction friction is given); lower gives a denser deposit. The Contact "
                      "friction is restored afterwards.");
    prm.declare_entry("Compaction friction", "", Patterns::Anything(),
                      "Grain-grain friction coefficient (>= 0) while the tamper and the platen compact; "
                      "empty: the Deposition friction. With a higher Deposition friction every deposit "
                      "is looser than Target porosity, so that the platen can bring each specimen to it "
                      "(it cannot loosen a deposit that is denser).");
    prm.declare_entry("Target porosity", "0", Patterns::Double(0., 0.99),
                      "Porosity to compact to (0: as deposited, the platen only brought into contact).");
    prm.declare_entry("Target dry unit weight", "0", Patterns::Double(0.),
                      "Alternative target (kN/m^3): porosity 1 - gamma_d / (rho_s g). 0: not used.");
    prm.declare_entry("Estimated porosity", "0.4", Patterns::Double(0.05, 0.95),
                      "Porosity assumed to size the grain set before preparation (the solid volume is "
                      "box volume x (1 - this)); the target is used instead when given.");
    prm.declare_entry("Generation height", "0", Patterns::Double(0.),
                      "Height of the region grains are generated in (m); 0: twice the box height.");
    prm.declare_entry("Maximum platen stress", "50000", Patterns::Double(0.),
                      "Compaction gives up (target unreachable) beyond this platen stress (Pa).");
    prm.declare_entry("Platen speed", "0.05", Patterns::Double(0.), "Platen speed while compacting (m/s).");
    prm.declare_entry("Rest criterion", "1e-6", Patterns::Double(1e-12, 1.),
                      "The grains are at rest when their kinetic energy is below this x their weight x "
                      "their mean diameter (M g d); the deposits, the tamped lower layer and the final "
                      "settling wait for it. 1e-6 is an rms speed of ~0.5 mm/s for 13 mm grains.");
    prm.declare_entry("Maximum time", "10", Patterns::Double(0.),
                      "Simulated time allowed for the whole preparation (s).");
    prm.declare_entry("Maximum grains", "200000", Patterns::Double(1.),
                      "Refuse to generate more grains than this (raise the scalping size instead).");
    prm.declare_entry("Seed", "1", Patterns::Integer(0), "Random seed: sizes, positions, orientations.");
    prm.declare_entry("Layer height", "0", Patterns::Double(0.),
                      "Prepare in two layers, as the lab fills a shear box (m above the box floor; 0: one "
                      "deposit): the lower layer's grains (the same grading, its share of the mass and Layer "
                      "overfill more) are deposited, those above this height struck off, the rest tamped "
                      "down to it by the top platen (up to Maximum platen stress); then the upper layer is "
                      "deposited onto it. The direct shear scenario sets it itself.");
    prm.declare_entry("Layer overfill", "0.1", Patterns::Double(0., 1.),
                      "Extra mass of the lower layer (fraction) that striking off and tamping remove, so "
                      "that its top is level with Layer height.");
    prm.leave_subsection();
  }

  void SpecimenInputParameters::parse(ParameterHandler &prm)
  {
    prm.enter_subsection("Specimen");
    box       = parse_box(prm.get("Box"), "Specimen/Box");
    templates = dealii::Utilities::split_string_list(prm.get("Templates"), ',');
    grading   = prm.get("Grading");
    scalping_size          = prm.get_double("Scalping size");
    scalping               = prm.get("Scalping");
    density                = prm.get_double("Density");
    deposition_friction    = prm.get_double("Deposition friction");
    compaction_friction    = optional_nonnegative(prm.get("Compaction friction"), "Specimen/Compaction friction");
    target_porosity        = prm.get_double("Target porosity");
    target_dry_unit_weight = 1e3 * prm.get_double("Target dry unit weight");
    estimated_porosity     = prm.get_double("Estimated porosity");
    generation_height      = prm.get_double("Generation height");
    max_platen_stress      = prm.get_double("Maximum platen stress");
    platen_speed           = prm.get_double("Platen speed");
    max_time               = prm.get_double("Maximum time");
    rest_criterion         = prm.get_double("Rest criterion");
    max_grains             = prm.get_double("Maximum grains");
    seed                   = static_cast<unsigned int>(prm.get_integer("Seed"));
    layer_height           = prm.get_double("Layer height");
    layer_overfill         = prm.get_double("Layer overfill");
    prm.leave_subsection();
    AssertThrow(!templates.empty(), ExcMessage("Specimen/Templates is empty: give at least one template file, "
                                               "e.g. data/templates/basalt_typical_a_s08.csv."));
    AssertThrow(!grading.empty(), ExcMessage("Specimen/Grading is empty: give a sieve table, e.g. "
                                             "data/gradings/seed_capping.csv."));
    AssertThrow(target_porosity == 0. || target_dry_unit_weight == 0.,
                ExcMessage("Give Specimen/Target porosity or Specimen/Target dry unit weight, not both."));
  }

  void SpecimenScenarioParameters::declare(ParameterHandler &prm)
  {
    SimulationParameters::declare(prm);
    ContactParameters::declare(prm);
    SpecimenInputParameters::declare(prm);
  }

  void SpecimenScenarioParameters::parse(ParameterHandler &prm)
  {
    simulation.parse(prm);
    contact.parse(prm);
    specimen.parse(prm);
  }

  SpecimenReport run_specimen_scenario(const SpecimenScenarioParameters &prm, const std::string &input_directory,
                                       const std::string &used_parameters, std::ostream &log,
                                       const std::vector<Vec3> &obstacle_centre,
                                       const std::vector<double> &obstacle_radius,
                                       std::shared_ptr<const LowerLayer> lower_layer)
  {
    const SpecimenInputParameters &in  = prm.specimen;
    const std::string             &dir = prm.simulation.output_directory;
    const std::vector<std::string> results = {"specimen.h5", "particles.vtu", "walls.vtu", "grading.csv"};
    start_run_directory(dir, results, used_parameters);
    try
    {
      const int n_threads = set_threads(prm.simulation.threads);
      const double g      = std::sqrt(prm.simulation.gravity.x * prm.simulation.gravity.x +
                                      prm.simulation.gravity.y * prm.simulation.gravity.y +
                                      prm.simulation.gravity.z * prm.simulation.gravity.z);
      double target = in.target_porosity;
      if (in.target_dry_unit_weight > 0.)
      {
        target = 1. - in.target_dry_unit_weight / (in.density * g);
        AssertThrow(target > 0.2,
                    ExcMessage("Specimen/Target dry unit weight = " + fmt(1e-3 * in.target_dry_unit_weight) +
                               " kN/m^3 with Specimen/Density = " + fmt(in.density) +
                               " kg/m^3 means a porosity of " + fmt(target) +
                               ": rigid grains do not pack that densely. Check the grain density (basalt "
                               "solids are about 2900 kg/m^3) or give Target porosity."));
      }

      // Shapes.
      SpecimenParameters p;
      for (const std::string &t : in.templates)
        p.shapes.push_back(make_clump_body(read_clump_shape(resolve(t, input_directory))));
      double spheres_per_grain = 0.;
      for (const ClumpBody &b : p.shapes)
        spheres_per_grain += static_cast<double>(b.member_offset.size()) / p.shapes.size();

      // Grading, scalping, the job's size before anything is generated.
      const GradingCurve curve  = GradingCurve::read_csv(resolve(in.grading, input_directory));
      ScalpingParameters scalping;
      scalping.cutoff   = in.scalping_size;
      scalping.handling = in.scalping == "drop" ? ScalpingHandling::drop : ScalpingHandling::replace_by_smallest_retained_class;
      const ScalpedGrading scalped = scalp(curve, scalping);
      const Vec3           size    = in.box.hi - in.box.lo;
      const double         n_est   = target > 0. ? target : in.estimated_porosity;
      SpecimenEstimate estimate =
        estimate_specimen(scalped.curve, size.x * size.y * size.z, n_est,
                          static_cast<unsigned int>(std::lround(spheres_per_grain)), in.density,
                          prm.contact.sphere.normal_stiffness, reference_ns_per_sphere_step);
      const bool clumps_set_step = clump_critical_step(estimate, p.shapes, in.density, prm.contact);
      log << "specimen: " << scalped.report.description() << '\n' << estimate.summary() << '\n';
      if (clumps_set_step)
      {
        // Refused here rather than at setup, after every grain has been generated.
        const double limit = prm.simulation.time_step_safety * estimate.critical_time_step;
        AssertThrow(prm.simulation.time_step <= limit,
                    ExcMessage("Simulation/Time step = " + fmt(prm.simulation.time_step) +
                               " s exceeds Simulation/Time step safety (" + fmt(prm.simulation.time_step_safety) +
                               ") x the critical step " + fmt(estimate.critical_time_step) + " s (" +
                               estimate.critical_origin + "). Set Time step <= " + fmt(limit) + " s."));
        log << "specimen: at Simulation/Time step = " << fmt(prm.simulation.time_step) << " s, "
            << fmt(estimate.wall_seconds_per_simulated_second * estimate.critical_time_step /
                     prm.simulation.time_step / 3600., "%.3g")
            << " h of wall time per simulated second on one core (" << fmt(reference_ns_per_sphere_step)
            << " ns per sphere-step)\n";
      }
      AssertThrow(estimate.n_grains <= in.max_grains,
                  ExcMessage("The specimen would have " + fmt(estimate.n_grains) + " grains, more than "
                             "Specimen/Maximum grains = " + fmt(in.max_grains) + ". Raise Specimen/Scalping size "
                             "(now " + fmt(1e3 * scalped.report.cutoff) + " mm) or the maximum."));
      p.diameters = sample_grain_sizes(scalped.curve, estimate.solid_volume, in.seed, in.max_grains);

      p.box_lo              = in.box.lo;
      p.box_hi              = in.box.hi;
      p.generation_height   = in.generation_height;
      p.density             = in.density;
      p.deposition_friction = in.deposition_friction;
      p.compaction_friction = in.compaction_friction;
      p.target_porosity     = target;
      p.max_platen_stress   = in.max_platen_stress;
      p.platen_speed        = in.platen_speed;
      p.max_time            = in.max_time;
      p.rest_criterion      = in.rest_criterion;
      p.seed                = in.seed;
      if (in.layer_height > 0.)
      {
        AssertThrow(in.layer_height < size.z,
                    ExcMessage("Specimen/Layer height = " + fmt(in.layer_height) + " m must be below the box height " +
                               fmt(size.z) + " m (or 0 for one deposit)."));
        p.layer_top = in.box.lo.z + in.layer_height;
      }
      p.layer_overfill      = in.layer_overfill;
      p.obstacle_centre     = obstacle_centre;
      p.obstacle_radius     = obstacle_radius;
      p.lower_layer         = std::move(lower_layer);

      SimulationSettings settings;
      settings.time_step        = prm.simulation.time_step;
      settings.time_step_safety = prm.simulation.time_step_safety;
      settings.gravity          = prm.simulation.gravity;
      settings.local_damping    = prm.contact.local_damping;
      double r_min = 1e300;
      for (const ClumpBody &b : p.shapes)
        for (const double r : b.member_radius)
          r_min = std::min(r_min, r / b.equivalent_diameter());
      settings.skin = prm.simulation.skin_factor * 2. * r_min * *std::min_element(p.diameters.begin(), p.diameters.end());
      settings.adaptive_skin = prm.simulation.adaptive_skin;

      log << "specimen: " << p.diameters.size() << " grains, " << n_threads << " thread(s)\n";
      const auto     start = std::chrono::steady_clock::now();
      SpecimenReport report;
      auto           sim   = prepare_specimen(p, make_contact_model(prm.contact), settings, report,
                                      [&](const std::string &line) {
                                        if (prm.simulation.progress)
                                          log << line << '\n' << std::flush;
                                      });
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

      sim->save_state((fs::path(dir) / "specimen.h5").string());
      write_particles_vtu((fs::path(dir) / "particles.vtu").string(), *sim);
      write_walls_vtu((fs::path(dir) / "walls.vtu").string(), *sim);
      const GradingCurve achieved = sieve_grains(p.diameters, scalped.curve.sizes(), "generated specimen");
      write_grading_csv(achieved, (fs::path(dir) / "grading.csv").string(),
                        "Sieving of the generated grains (mass passing, equivalent-sphere diameter)");
      const CharacteristicSizes want = scalped.curve.characteristic_sizes(), got = achieved.characteristic_sizes();

      std::ofstream summary(fs::path(dir) / "summary.txt");
      summary << "# Interlock specimen: complete\n"
              << report.summary() << "target porosity " << (target > 0. ? fmt(target, "%.4f") : "none (as deposited)")
              << "\n"
              << scalped.report.description() << "\n"
              << "grading (input after scalping -> generated): D10 " << fmt(1e3 * want.d10) << " -> " << fmt(1e3 * got.d10)
              << " mm, D30 " << fmt(1e3 * want.d30) << " -> " << fmt(1e3 * got.d30) << " mm, D50 " << fmt(1e3 * want.d50)
              << " -> " << fmt(1e3 * got.d50) << " mm, D60 " << fmt(1e3 * want.d60) << " -> " << fmt(1e3 * got.d60)
              << " mm, Cu " << fmt(want.uniformity) << " -> " << fmt(got.uniformity) << ", Cc " << fmt(want.curvature)
              << " -> " << fmt(got.curvature) << "\n"
              << "wall time " << fmt(seconds) << " s\n"
              << "saved state: specimen.h5\n";
      log << "specimen: written to " << dir << " (summary.txt, specimen.h5, particles.vtu, walls.vtu, grading.csv)\n";
      return report;
    }
    catch (const std::exception &e)
    {
      mark_run_failed(dir, results, "specimen scenario", e.what());
      throw;
    }
  }
} // namespace interlock::dem
