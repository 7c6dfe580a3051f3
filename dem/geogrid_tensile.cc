#include <dem/bond_statistics.h>
#include <dem/geogrid_model.h>
#include <dem/geogrid_tensile.h>
#include <dem/granular_box.h>
#include <dem/output.h>
#include <dem/progress.h>
#include <dem/run_directory.h>
#include <dem/simulation.h>
#include <dem/format.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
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
    constexpr double infinity = std::numeric_limits<double>::infinity();
    double           strength_or_infinite(const double x) { return x > 0. ? x : infinity; }
    double           strength_for_prm(const double x) { return std::isfinite(x) ? x : 0.; }
  } // namespace

  // ---------------------------------------------------------------------------------------
  // Parameters

  void GeogridInputParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Geogrid");
    prm.declare_entry("Preset", "BG2", Patterns::Selection("BG1|BG2|TG1|custom"),
                      "The geogrid: BG1 (Tensar SS20-like biaxial), BG2 (BX1100-like biaxial), TG1 "
                      "(TX160-like triaxial) with the dimensions of docs/geogrids.md, or 'custom' "
                      "to take the entries below. With a preset only Rib sphere diameter and Rib "
                      "sphere spacing apply (when > 0).");
    prm.declare_entry("Type", "biaxial", Patterns::Selection("biaxial|triaxial"),
                      "custom: square/rectangular apertures (biaxial) or triangular (triaxial).");
    prm.declare_entry("Aperture MD", "25", Patterns::Double(0.), "custom, biaxial: clear opening along MD (mm).");
    prm.declare_entry("Aperture XMD", "33", Patterns::Double(0.), "custom, biaxial: clear opening across MD (mm).");
    prm.declare_entry("Pitch", "40", Patterns::Double(0.), "custom, triaxial: node-to-node distance (mm).");
    prm.declare_entry("Rib width", "1.52", Patterns::Double(0.), "custom: in-plane rib width (mm).");
    prm.declare_entry("Rib thickness", "0.76", Patterns::Double(0.), "custom: rib depth (mm).");
    prm.declare_entry("Junction size", "2.83", Patterns::Double(0.), "custom: in-plane junction size (mm).");
    prm.declare_entry("Junction thickness", "2.83", Patterns::Double(0.),
                      "custom: junction thickness (mm) = the junction sphere diameter.");
    prm.declare_entry("Rib sphere diameter", "0", Patterns::Double(0.),
                      "Rib sphere diameter (mm); 0: sqrt(4 w t / pi), the rib's section area.");
    prm.declare_entry("Rib sphere spacing", "0", Patterns::Double(0.),
                      "Target centre spacing of rib spheres (mm); 0: touching spheres.");
    prm.declare_entry("Density", "800", Patterns::Double(0.),
                      "Density of the geogrid spheres (kg/m^3; the seed's Table 1: 800).");
    prm.leave_subsection();
  }

  void GeogridInputParameters::parse(ParameterHandler &prm)
  {
    prm.enter_subsection("Geogrid");
    preset                     = prm.get("Preset");
    custom.name                = "custom";
    custom.type                = prm.get("Type") == "triaxial" ? GeogridGeometry::Type::triaxial : GeogridGeometry::Type::biaxial;
    custom.aperture_md         = 1e-3 * prm.get_double("Aperture MD");
    custom.aperture_xmd        = 1e-3 * prm.get_double("Aperture XMD");
    custom.pitch               = 1e-3 * prm.get_double("Pitch");
    custom.rib_width           = 1e-3 * prm.get_double("Rib width");
    custom.rib_thickness       = 1e-3 * prm.get_double("Rib thickness");
    custom.junction_size       = 1e-3 * prm.get_double("Junction size");
    custom.junction_thickness  = 1e-3 * prm.get_double("Junction thickness");
    custom.rib_sphere_diameter = 1e-3 * prm.get_double("Rib sphere diameter");
    custom.rib_sphere_spacing  = 1e-3 * prm.get_double("Rib sphere spacing");
    density                    = prm.get_double("Density");
    prm.leave_subsection();
    AssertThrow(density > 0., ExcMessage("Geogrid/Density must be > 0 kg/m^3."));
    geometry().validate();
  }

  GeogridGeometry GeogridInputParameters::geometry() const
  {
    if (preset == "custom")
      return custom;
    GeogridGeometry g = geogrid_preset(preset);
    if (custom.rib_sphere_diameter > 0.)
      g.rib_sphere_diameter = custom.rib_sphere_diameter;
    if (custom.rib_sphere_spacing > 0.)
      g.rib_sphere_spacing = custom.rib_sphere_spacing;
    return g;
  }

  void BondInputParameters::declare(ParameterHandler &prm)
  {
    const ParallelBond seed = seed_table1_bond();
    prm.enter_subsection("Bond");
    prm.declare_entry("Preset", "seed table 1", Patterns::Selection("seed table 1|custom"),
                      "Bond law of the geogrid spheres: the seed's Table 1 (parallel bond with our "
                      "reading of its units, plus its contact bond; see docs/geogrids.md) or "
                      "'custom' to take the entries below (e.g. a calibrated_bond.prm).");
    prm.declare_entry("Radius multiplier", dealii::Utilities::to_string(seed.radius_multiplier), Patterns::Double(0.),
                      "Parallel bond radius = this x the smaller sphere radius.");
    prm.declare_entry("Normal stiffness", dealii::Utilities::to_string(seed.normal_stiffness), Patterns::Double(0.),
                      "Parallel bond normal stiffness per area k_n (Pa/m).");
    prm.declare_entry("Shear stiffness", dealii::Utilities::to_string(seed.shear_stiffness), Patterns::Double(0.),
                      "Parallel bond shear stiffness per area k_s (Pa/m).");
    prm.declare_entry("Tensile strength", dealii::Utilities::to_string(seed.tensile_strength), Patterns::Double(0.),
                      "Parallel bond tensile strength (Pa); 0: unbreakable.");
    prm.declare_entry("Shear strength", dealii::Utilities::to_string(seed.shear_strength), Patterns::Double(0.),
                      "Parallel bond shear strength (Pa); 0: unbreakable.");
    prm.declare_entry("Moment contribution", "1", Patterns::Double(0., 1.),
                      "Share beta of the bond moments in the bond stresses.");
    prm.declare_entry("Contact bond normal stiffness", dealii::Utilities::to_string(seed.contact_normal_stiffness),
                      Patterns::Double(0.), "Contact bond normal spring (N/m); 0 with 0 shear: no contact bond.");
    prm.declare_entry("Contact bond shear stiffness", dealii::Utilities::to_string(seed.contact_shear_stiffness),
                      Patterns::Double(0.), "Contact bond shear spring (N/m).");
    prm.declare_entry("Contact bond normal strength", dealii::Utilities::to_string(seed.contact_normal_strength),
                      Patterns::Double(0.), "Contact bond tensile strength (N); 0: unbreakable.");
    prm.declare_entry("Contact bond shear strength", dealii::Utilities::to_string(seed.contact_shear_strength),
                      Patterns::Double(0.), "Contact bond shear strength (N); 0: unbreakable.");
    prm.declare_entry("Softening strain", "0", Patterns::Double(0.),
                      "epsilon_r: the normal forces of both parts soften in tension as "
                      "k delta / (1 + delta / (epsilon_r d0)), d0 the bond's rest length (the secant "
                      "stiffness halves at a bond strain epsilon_r); 0: linear (Potyondy & Cundall). "
                      "The tensile calibration fits it when its targets bend over.");
    prm.leave_subsection();
  }

  void BondInputParameters::parse(ParameterHandler &prm)
  {
    prm.enter_subsection("Bond");
    preset                          = prm.get("Preset");
    custom.radius_multiplier        = prm.get_double("Radius multiplier");
    custom.normal_stiffness         = prm.get_double("Normal stiffness");
    custom.shear_stiffness          = prm.get_double("Shear stiffness");
    custom.tensile_strength         = strength_or_infinite(prm.get_double("Tensile strength"));
    custom.shear_strength           = strength_or_infinite(prm.get_double("Shear strength"));
    custom.moment_contribution      = prm.get_double("Moment contribution");
    custom.contact_normal_stiffness = prm.get_double("Contact bond normal stiffness");
    custom.contact_shear_stiffness  = prm.get_double("Contact bond shear stiffness");
    custom.contact_normal_strength  = strength_or_infinite(prm.get_double("Contact bond normal strength"));
    custom.contact_shear_strength   = strength_or_infinite(prm.get_double("Contact bond shear strength"));
    custom.softening_strain         = strength_or_infinite(prm.get_double("Softening strain")); // 0: linear
    prm.leave_subsection();
    AssertThrow(custom.radius_multiplier > 0., ExcMessage("Bond/Radius multiplier must be > 0."));
    AssertThrow(law().has_parallel_bond() || law().has_contact_bond(),
                ExcMessage("Bond: every stiffness is 0; set Bond/Normal stiffness (parallel bond) or "
                           "Bond/Contact bond normal stiffness > 0."));
  }

  ParallelBond BondInputParameters::law() const { return preset == "custom" ? custom : seed_table1_bond(); }

  void TensileTestParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Tensile test");
    prm.declare_entry("Direction", "MD", Patterns::Selection("MD|XMD"), "Direction of the product pulled.");
    prm.declare_entry("Width", "200", Patterns::Double(0.), "Strip width (mm; ISO 10319: 200).");
    prm.declare_entry("Gauge length", "100", Patterns::Double(0.),
                      "Nominal clamp distance (mm; ISO 10319: 100); the real one is between the "
                      "clamped junction columns and is reported.");
    prm.declare_entry("Pull speed", "0.25", Patterns::Double(0.),
                      "Speed of the pulled clamp (m/s). DEM time: fast against the lab's 20 %/min, "
                      "slow against the rib wave speed; the kinetic-energy ratio checks it.");
    prm.declare_entry("Maximum strain", "0.15", Patterns::Double(0., 1.), "Stop at this strain.");
    prm.declare_entry("Local damping", "0.7", Patterns::Double(0., 0.99), "PFC local damping of the strip.");
    prm.declare_entry("Time step", "0", Patterns::Double(0.),
                      "Time step (s); 0: Simulation/Time step safety x the critical step of the bonds.");
    prm.declare_entry("Record interval", "0.0005", Patterns::Double(0.), "Strain between rows of tensile.csv.");
    prm.declare_entry("Snapshots", "4", Patterns::Integer(0, 1000), "VTU snapshots over the test (0: none).");
    prm.declare_entry("Calibrate", "false", Patterns::Bool(),
                      "Fit the bond stiffness and strength to the targets below and write "
                      "calibrated_bond.prm.");
    prm.declare_entry("Target curve", "0.02:4.1, 0.05:8.5", Patterns::List(Patterns::Anything(), 0, 100, ","),
                      "Calibration targets strain:force per metre (kN/m), e.g. BX1100 MD "
                      "0.02:4.1, 0.05:8.5 (data sheet, shared/reference/literature.md).");
    prm.declare_entry("Target ultimate", "12.4", Patterns::Double(0.),
                      "Calibration target ultimate strength (kN/m); 0: strength not calibrated.");
    prm.declare_entry("Calibration runs", "4", Patterns::Integer(1, 50), "Most tensile tests a calibration runs.");
    prm.declare_entry("Parallel bond strength", "equal breaking separation",
                      Patterns::Selection("equal breaking separation|as given"),
                      "Calibration only. 'equal breaking separation': before fitting, set the parallel "
                      "bond's tensile and shear strengths so that it breaks at the separation at which "
                      "its contact bond does (sigma_c = k_n,parallel x F_c / k_n,contact), one rib "
                      "failing as one material; the fit then scales all strengths together. 'as given': "
                      "keep the ratio of subsection Bond (the seed's Table 1 breaks the parallel bond "
                      "at a fifth of the contact bond's separation).");
    prm.declare_entry("Calibrate softening", "true", Patterns::Bool(),
                      "Calibration only. true: when the targets bend over (their secant stiffness "
                      "falls with strain), fit the hyperbola T = K e / (1 + e / e_r) through them and "
                      "fit Bond/Softening strain with the stiffness so that the strip follows it; "
                      "false, or targets on a straight line: linear bonds through the least-squares "
                      "line of the targets.");
    prm.leave_subsection();
  }

  void TensileTestParameters::parse(ParameterHandler &prm)
  {
    prm.enter_subsection("Tensile test");
    direction        = prm.get("Direction");
    width            = 1e-3 * prm.get_double("Width");
    gauge_length     = 1e-3 * prm.get_double("Gauge length");
    pull_speed       = prm.get_double("Pull speed");
    max_strain       = prm.get_double("Maximum strain");
    local_damping    = prm.get_double("Local damping");
    time_step        = prm.get_double("Time step");
    record_strain    = prm.get_double("Record interval");
    snapshots        = static_cast<unsigned int>(prm.get_integer("Snapshots"));
    calibrate        = prm.get_bool("Calibrate");
    target_ultimate  = 1e3 * prm.get_double("Target ultimate");
    calibration_runs = static_cast<unsigned int>(prm.get_integer("Calibration runs"));
    equal_breaking_separation = prm.get("Parallel bond strength") == "equal breaking separation";
    calibrate_softening       = prm.get_bool("Calibrate softening");
    const std::string curve = prm.get("Target curve");
    prm.leave_subsection();

    AssertThrow(width > 0. && gauge_length > 0., ExcMessage("Tensile test/Width and Gauge length must be > 0 mm."));
    AssertThrow(pull_speed > 0., ExcMessage("Tensile test/Pull speed must be > 0 m/s."));
    AssertThrow(max_strain > 0., ExcMessage("Tensile test/Maximum strain must be > 0."));
    AssertThrow(record_strain > 0. && record_strain < max_strain,
                ExcMessage("Tensile test/Record interval must be > 0 and below the Maximum strain."));
    target_curve.clear();
    for (const std::string &item : dealii::Utilities::split_string_list(curve, ','))
    {
      const auto parts = dealii::Utilities::split_string_list(item, ':');
      double     e = 0., t = 0.;
      bool       ok = parts.size() == 2;
      try
      {
        if (ok)
        {
          e = std::stod(parts[0]);
          t = 1e3 * std::stod(parts[1]);
        }
      }
      catch (const std::exception &)
      {
        ok = false;
      }
      AssertThrow(ok && e > 0. && t > 0.,
                  ExcMessage("Tensile test/Target curve: '" + item +
                             "' is not strain:force, e.g. 0.02:4.1 (strain 2 %, 4.1 kN/m), both > 0."));
      target_curve.emplace_back(e, t);
    }
    AssertThrow(!calibrate || !target_curve.empty(),
                ExcMessage("Tensile test/Calibrate = true needs Tensile test/Target curve (strain:kN/m pairs)."));
  }

  void GeogridTensileParameters::parse(ParameterHandler &prm)
  {
    simulation.parse(prm);
    contact.parse(prm);
    geogrid.parse(prm);
    bond.parse(prm);
    test.parse(prm);
  }

  // ---------------------------------------------------------------------------------------
  // The test

  double TensileCurve::force_at(const double e) const
  {
    for (std::size_t k = 1; k < strain.size(); ++k)
      if (strain[k] >= e)
      {
        const double w = (e - strain[k - 1]) / (strain[k] - strain[k - 1]);
        return (1. - w) * force_per_metre[k - 1] + w * force_per_metre[k];
      }
    return -1.;
  }

  double TensileCurve::initial_stiffness(const double strain_limit) const
  {
    double num = 0., den = 0.;
    for (std::size_t k = 0; k < strain.size() && strain[k] <= strain_limit * (1. + 1e-9) && n_broken[k] == 0.; ++k)
    {
      num += strain[k] * force_per_metre[k];
      den += strain[k] * strain[k];
    }
    return den > 0. ? num / den : 0.;
  }

  TensileCurve run_tensile_test(const GeogridGeometry &geometry, const double density, const ParallelBond &law,
                                const ContactModel &contacts, const TensileTestParameters &test,
                                const double time_step_safety, const std::string &snapshot_directory,
                                std::ostream *log)
  {
    const double       angle = test.direction == "MD" ? 0. : 0.5 * M_PI;
    const GeogridSheet sheet = build_geogrid_sheet(geometry, 0., test.gauge_length, -0.5 * test.width,
                                                   0.5 * test.width, 0., 0., angle);

    // Clamps: the junction columns at the two ends, and the ribs between clamped junctions.
    const std::size_t   nj = sheet.n_junctions();
    std::vector<double> xs, ys;
    for (std::size_t i = 0; i < nj; ++i)
    {
      xs.push_back(sheet.centre[i].x);
      ys.push_back(sheet.centre[i].y);
    }
    auto min_gap = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      double gap = std::numeric_limits<double>::max();
      for (std::size_t k = 1; k < v.size(); ++k)
        if (v[k] - v[k - 1] > 1e-9)
          gap = std::min(gap, v[k] - v[k - 1]);
      return gap;
    };
    const double x_min = *std::min_element(xs.begin(), xs.end()), x_max = *std::max_element(xs.begin(), xs.end());
    const double gap_x = min_gap(xs), gap_y = min_gap(ys);
    AssertThrow(x_max - x_min > 0.5 * test.gauge_length && gap_y < std::numeric_limits<double>::max(),
                ExcMessage("Tensile test: a strip " + fmt(1e3 * test.width, "%.4g") + " x " + fmt(1e3 * test.gauge_length, "%.4g") +
                           " mm holds too few junctions of " + geometry.name +
                           ": raise Tensile test/Width and Gauge length to several apertures."));
    std::vector<int> side(sheet.n_spheres(), 0); // −1 held, +1 pulled
    for (std::size_t i = 0; i < nj; ++i)
      side[i] = sheet.centre[i].x < x_min + 0.3 * gap_x ? -1 : (sheet.centre[i].x > x_max - 0.3 * gap_x ? 1 : 0);
    for (const GeogridSheet::Bond &b : sheet.bonds)
    {
      const GeogridSheet::Rib &rib = sheet.ribs[b.rib];
      if (side[rib.node_a] != 0 && side[rib.node_a] == side[rib.node_b])
        side[b.a] = side[b.b] = side[rib.node_a];
    }
    TensileCurve curve;
    curve.gauge_length = x_max - x_min;
    curve.width        = *std::max_element(ys.begin(), ys.end()) - *std::min_element(ys.begin(), ys.end()) + gap_y;
    curve.n_spheres    = sheet.n_spheres();
    curve.n_bonds      = sheet.n_bonds();
    for (std::size_t i = 0; i < nj; ++i)
      curve.n_longitudinal_ribs += side[i] == 1;

    auto build = [&](const double dt) {
      SimulationSettings settings;
      settings.time_step        = dt;
      settings.time_step_safety = time_step_safety;
      settings.gravity          = {};
      settings.local_damping    = test.local_damping;
      auto sim = std::make_unique<Simulation>(contacts, settings);
      const PlacedGeogrid placed = add_geogrid(*sim, sheet, density, sim->add_bond_law(law), 0, 0);
      for (std::size_t i = 0; i < sheet.n_spheres(); ++i)
        if (side[i] != 0)
          sim->spheres().fix(placed.first_sphere + i, {side[i] > 0 ? test.pull_speed : 0., 0., 0.});
      sim->setup();
      return sim;
    };
    double dt = test.time_step;
    if (dt <= 0.)
      dt = time_step_safety * build(1e-30)->critical_time_step();
    auto sim       = build(dt);
    curve.time_step = dt;

    const std::uint64_t steps_per_row = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::llround(test.record_strain * curve.gauge_length / (test.pull_speed * dt))));
    const std::uint64_t n_rows = static_cast<std::uint64_t>(std::ceil(test.max_strain / test.record_strain)) + 2;
    const unsigned int  rows_per_snapshot =
      test.snapshots > 0 ? std::max<unsigned int>(1, static_cast<unsigned int>(n_rows / test.snapshots)) : 0;
    std::unique_ptr<VtuSeriesWriter> vtu;
    if (!snapshot_directory.empty() && test.snapshots > 0)
      vtu = std::make_unique<VtuSeriesWriter>(snapshot_directory);
    std::vector<std::uint8_t> pulled(sheet.n_spheres(), 0);
    for (std::size_t i = 0; i < sheet.n_spheres(); ++i)
      pulled[i] = side[i] > 0;

    std::ostringstream sink;
    ProgressReporter   progress(log ? *log : sink, n_rows * steps_per_row, log != nullptr,
                              "tensile " + geometry.name + " " + test.direction);
    auto record = [&](const double strain, const double t) {
      curve.strain.push_back(strain);
      curve.force_per_metre.push_back(t);
      curve.n_broken.push_back(static_cast<double>(sim->n_broken_bonds()));
      const BondGroupStatistics g = bond_group_statistics(*sim).front();
      curve.mean_bond_force.push_back(g.mean_force);
      curve.max_bond_force.push_back(g.max_force);
      curve.mean_rib_strain.push_back(g.mean_rib_strain);
      curve.max_rib_strain.push_back(g.max_rib_strain);
    };
    record(0., 0.);
    if (vtu)
      vtu->write(*sim);
    // The pull starts smoothly: its speed ramps up over the first rows (a sudden start sends a
    // stress wave down the strip that the first rows would record).
    const std::uint64_t ramp_rows = std::min<std::uint64_t>(4, n_rows / 10 + 1);
    double              pulled_by = 0.; // m
    for (std::uint64_t row = 1; row <= n_rows; ++row)
    {
      const double speed = test.pull_speed * std::min(1., (row - 0.5) / ramp_rows);
      for (std::size_t i = 0; i < sim->spheres().size(); ++i)
        if (pulled[sim->spheres().global_id[i]])
          sim->spheres().velocity[i].x = speed;
      sim->run_steps(steps_per_row);
      pulled_by += speed * steps_per_row * dt;
      progress.update(row * steps_per_row);
      double force = 0.;
      for (std::size_t i = 0; i < sim->spheres().size(); ++i)
        if (pulled[sim->spheres().global_id[i]])
          force -= sim->spheres().force[i].x;
      const double strain = pulled_by / curve.gauge_length;
      const double t      = force / curve.width;
      record(strain, t);
      if (strain > 1e-3 && sim->n_broken_bonds() == 0)
      {
        const EnergyBalance e = sim->energies();
        if (e.bond_elastic > 0.)
          curve.max_kinetic_ratio = std::max(curve.max_kinetic_ratio, e.kinetic() / e.bond_elastic);
      }
      if (t > curve.ultimate)
      {
        curve.ultimate           = t;
        curve.strain_at_ultimate = strain;
      }
      const bool last = strain >= test.max_strain * (1. - 1e-9) || row == n_rows ||
                        (sim->n_broken_bonds() > 0 && t < 0.1 * curve.ultimate);
      if (vtu && (row % rows_per_snapshot == 0 || last))
        vtu->write(*sim);
      if (last)
      {
        curve.ruptured = t < 0.1 * curve.ultimate;
        break;
      }
    }
    progress.finish();
    curve.wall_seconds = progress.elapsed_seconds();

    // How close the strip came to breaking: per bond, its parts must all break, so the part
    // nearest its strength matters least; over the bonds, the nearest one.
    const BondSet                &bonds   = sim->bonds();
    const std::vector<BondReport> reports = bond_reports(*sim);
    for (std::size_t k = 0; k < bonds.size(); ++k)
    {
      if (!bonds.intact[k])
        continue;
      const ParallelBond &b = sim->bond_laws()[bonds.law[k]];
      double              r = std::numeric_limits<double>::max();
      if (bonds.intact[k] & parallel_intact)
        r = std::max(reports[k].tensile_ratio, reports[k].shear_ratio);
      if (bonds.intact[k] & contact_intact)
      {
        const double stretch = reports[k].strain * bonds.rest_length[k];
        const double fn      = b.contact_normal_stiffness * stretch *
                          softening_factor(stretch, softening_inverse_length(b, bonds.rest_length[k]));
        r = std::min(r, std::max(fn / b.contact_normal_strength,
                                 norm(bonds.state[k].contact_shear_force) / b.contact_shear_strength));
      }
      curve.max_stress_ratio = std::max(curve.max_stress_ratio, r);
    }
    return curve;
  }

  // ---------------------------------------------------------------------------------------
  // The scenario

  namespace
  {
    void write_curve(const std::string &path, const TensileCurve &c, const std::string &header)
    {
      std::ofstream out(path);
      AssertThrow(out, ExcMessage("Cannot write '" + path + "': check Simulation/Output directory."));
      out << header
          << "strain,force_kN_per_m,broken_bonds,mean_bond_force_N,max_bond_force_N,mean_rib_strain,max_rib_strain\n";
      for (std::size_t k = 0; k < c.strain.size(); ++k)
        out << fmt(c.strain[k], "%.6g") << ',' << fmt(1e-3 * c.force_per_metre[k], "%.6g") << ',' << c.n_broken[k]
            << ',' << fmt(c.mean_bond_force[k], "%.6g") << ',' << fmt(c.max_bond_force[k], "%.6g") << ','
            << fmt(c.mean_rib_strain[k], "%.6g") << ',' << fmt(c.max_rib_strain[k], "%.6g") << '\n';
    }

    std::string describe(const TensileCurve &c)
    {
      std::ostringstream s;
      s << "strip: " << c.n_spheres << " spheres, " << c.n_bonds << " bonds, " << c.n_longitudinal_ribs
        << " longitudinal ribs over a width of " << fmt(1e3 * c.width, "%.4g") << " mm, clamp distance "
        << fmt(1e3 * c.gauge_length, "%.4g") << " mm, time step " << fmt(c.time_step, "%.4g") << " s\n";
      for (const double e : {0.005, 0.02, 0.05})
      {
        const double t = c.force_at(e);
        if (t >= 0.)
          s << "  at " << fmt(100. * e, "%.4g") << " %: " << fmt(1e-3 * t, "%.4g") << " kN/m (secant stiffness " << fmt(1e-3 * t / e, "%.4g")
            << " kN/m)\n";
        else
          s << "  at " << fmt(100. * e, "%.4g") << " %: not reached\n";
      }
      s << "  ultimate " << fmt(1e-3 * c.ultimate, "%.4g") << " kN/m at " << fmt(100. * c.strain_at_ultimate, "%.4g") << " % strain"
        << (c.ruptured ? " (ruptured)" : " (not ruptured by the maximum strain)") << "\n"
        << "  quasi-static check: largest kinetic / bond energy before breakage " << fmt(c.max_kinetic_ratio, "%.2g")
        << (c.max_kinetic_ratio > 0.01 ? "  WARNING: above 0.01, lower Tensile test/Pull speed" : "") << "\n";
      return s.str();
    }

    /** T = K e / (1 + e/ε_r): initial stiffness K (N/m) and softening strain ε_r (infinite: a line). */
    struct Hyperbola
    {
      double initial_stiffness = 0.;
      double softening_strain  = infinity;
    };

    /**
     * The hyperbola through @p points (strain, N/m) by least squares on e/T = 1/K + e/(K ε_r),
     * a straight line in e. ε_r is infinite when the points do not bend over (ε_r above 1e6 × the
     * largest strain counts as straight); K is 0 when no hyperbola fits (intercept ≤ 0).
     */
    Hyperbola fit_hyperbola(const std::vector<std::pair<double, double>> &points)
    {
      double n = 0., se = 0., sy = 0., see = 0., sey = 0., e_max = 0.;
      for (const auto &[e, t] : points)
      {
        const double y = e / t;
        n += 1.;
        se += e;
        sy += y;
        see += e * e;
        sey += e * y;
        e_max = std::max(e_max, e);
      }
      const double det   = n * see - se * se;
      const double slope = det > 1e-12 * n * see ? (n * sey - se * sy) / det : 0.;
      const double icept = (sy - slope * se) / n;
      Hyperbola    h;
      if (icept > 0.)
      {
        h.initial_stiffness = 1. / icept;
        if (slope * e_max > 1e-6 * icept)
          h.softening_strain = icept / slope;
      }
      return h;
    }

    /** Scale stiffnesses by @p k and strengths by @p s. */
    ParallelBond scaled(ParallelBond b, const double k, const double s)
    {
      b.normal_stiffness *= k;
      b.shear_stiffness *= k;
      b.contact_normal_stiffness *= k;
      b.contact_shear_stiffness *= k;
      b.tensile_strength *= s;
      b.shear_strength *= s;
      b.contact_normal_strength *= s;
      b.contact_shear_strength *= s;
      return b;
    }

    void write_bond_prm(const std::string &path, const ParallelBond &b, const std::string &comment)
    {
      std::ofstream out(path);
      AssertThrow(out, ExcMessage("Cannot write '" + path + "'."));
      out << comment << "subsection Bond\n"
          << "  set Preset = custom\n"
          << "  set Radius multiplier = " << fmt(b.radius_multiplier, "%.6g") << "\n"
          << "  set Normal stiffness = " << fmt(b.normal_stiffness, "%.6g") << "\n"
          << "  set Shear stiffness = " << fmt(b.shear_stiffness, "%.6g") << "\n"
          << "  set Tensile strength = " << fmt(strength_for_prm(b.tensile_strength), "%.6g") << "\n"
          << "  set Shear strength = " << fmt(strength_for_prm(b.shear_strength), "%.6g") << "\n"
          << "  set Moment contribution = " << fmt(b.moment_contribution, "%.6g") << "\n"
          << "  set Contact bond normal stiffness = " << fmt(b.contact_normal_stiffness, "%.6g") << "\n"
          << "  set Contact bond shear stiffness = " << fmt(b.contact_shear_stiffness, "%.6g") << "\n"
          << "  set Contact bond normal strength = " << fmt(strength_for_prm(b.contact_normal_strength), "%.6g") << "\n"
          << "  set Contact bond shear strength = " << fmt(strength_for_prm(b.contact_shear_strength), "%.6g") << "\n"
          << "  set Softening strain = " << fmt(strength_for_prm(b.softening_strain), "%.6g") << "\n"
          << "end\n";
    }
  } // namespace

  void run_geogrid_tensile_scenario(const GeogridTensileParameters &prm, const std::string &used_parameters,
                                    std::ostream &log)
  {
    const std::string &dir = prm.simulation.output_directory;
    const std::vector<std::string> results = {"tensile.csv", "calibrated_bond.prm", "calibration.csv"};
    start_run_directory(dir, results, used_parameters);
    try
    {
      const int             n_threads = set_threads(prm.simulation.threads);
      const GeogridGeometry g         = prm.geogrid.geometry();
      const ContactModel    contacts  = make_contact_model(prm.contact);
      const TensileTestParameters &test = prm.test;
      std::ostream         *progress = prm.simulation.progress ? &log : nullptr;
      log << "geogrid tensile: " << g.name << " pulled along " << test.direction << ", " << n_threads
          << " thread(s)\n";

      ParallelBond law = prm.bond.law();
      TensileCurve curve;
      std::ostringstream calibration;
      if (!test.calibrate)
        curve = run_tensile_test(g, prm.geogrid.density, law, contacts, test, prm.simulation.time_step_safety, dir,
                                 progress);
      else
      {
        // Targets that bend over: the hyperbola through them, followed by softening bonds.
        // Otherwise (or without Calibrate softening) the least-squares line through the origin:
        // linear bonds, the best they can do for a curved data sheet.
        double num = 0., den = 0., e_max = 0.;
        std::set<double> strains;
        for (const auto &[e, t] : test.target_curve)
        {
          num += e * t;
          den += e * e;
          e_max = std::max(e_max, e);
          strains.insert(e);
        }
        const Hyperbola target = fit_hyperbola(test.target_curve);
        const bool      soften = test.calibrate_softening && strains.size() >= 2 && target.initial_stiffness > 0. &&
                            std::isfinite(target.softening_strain);
        const double j_target = soften ? target.initial_stiffness : num / den;
        if (test.target_ultimate > 0.)
        {
          // The strain at which the target law reaches the ultimate (the hyperbola's asymptote
          // is K e_r).
          const double asymptote = soften ? j_target * target.softening_strain : infinity;
          AssertThrow(test.target_ultimate < 0.95 * asymptote,
                      ExcMessage("Tensile test: the target ultimate " + fmt(1e-3 * test.target_ultimate, "%.4g") +
                                 " kN/m lies above the " + fmt(1e-3 * asymptote, "%.4g") +
                                 " kN/m that the hyperbola through Tensile test/Target curve tends to; give "
                                 "targets that bend over less, or set Calibrate softening = false."));
          const double e_ult =
            soften ? test.target_ultimate / (j_target - test.target_ultimate / target.softening_strain) :
                     test.target_ultimate / j_target;
          AssertThrow(e_ult < 0.8 * test.max_strain,
                      ExcMessage("Tensile test: the target ultimate " + fmt(1e-3 * test.target_ultimate, "%.4g") +
                                 " kN/m is reached at about " + fmt(100. * e_ult, "%.4g") +
                                 " % strain by the fitted law; raise Tensile test/Maximum strain above " +
                                 fmt(1.3 * e_ult, "%.4g") + "."));
        }
        if (soften)
        {
          calibration << "calibration: target T = K e / (1 + e / e_r) through the target points, K "
                      << fmt(1e-3 * j_target, "%.4g") << " kN/m, e_r " << fmt(target.softening_strain, "%.4g");
          if (!std::isfinite(law.softening_strain))
            law.softening_strain = target.softening_strain; // first guess: a bond strains as the strip
        }
        else
          calibration << "calibration: target stiffness " << fmt(1e-3 * j_target, "%.4g")
                      << " kN/m (least squares through the target points)";
        calibration << ", target ultimate "
                    << (test.target_ultimate > 0. ? fmt(1e-3 * test.target_ultimate, "%.4g") + " kN/m" : "none") << "\n";
        if (test.equal_breaking_separation && law.has_parallel_bond() && law.has_contact_bond())
        {
          const ParallelBond given = law;
          law                      = with_equal_breaking_separation(law);
          calibration << "  parallel bond strength set for equal breaking separation with the contact bond: tensile "
                      << fmt(1e-6 * given.tensile_strength, "%.4g") << " -> " << fmt(1e-6 * law.tensile_strength, "%.4g")
                      << " MPa, shear " << fmt(1e-6 * given.shear_strength, "%.4g") << " -> "
                      << fmt(1e-6 * law.shear_strength, "%.4g") << " MPa\n";
        }
        bool converged = false;
        for (unsigned int run = 1; run <= test.calibration_runs && !converged; ++run)
        {
          const bool last_run = run == test.calibration_runs;
          // Each run rewrites the snapshots: the last one's stay.
          curve = run_tensile_test(g, prm.geogrid.density, law, contacts, test, prm.simulation.time_step_safety, dir,
                                   progress);
          double j = curve.initial_stiffness(e_max), soft_scale = 1.;
          if (soften)
          {
            std::vector<std::pair<double, double>> simulated;
            for (const double e : strains)
              simulated.emplace_back(e, curve.force_at(e));
            AssertThrow(std::all_of(simulated.begin(), simulated.end(), [](const auto &p) { return p.second > 0.; }),
                        ExcMessage("Tensile test: the strip carries no force at a target strain (it broke before, "
                                   "or the test stopped); raise the bond strengths or Tensile test/Maximum strain."));
            const Hyperbola h = fit_hyperbola(simulated);
            j                 = h.initial_stiffness;
            // A strip that does not bend over needs more softening: halve e_r.
            soft_scale = std::isfinite(h.softening_strain) ? target.softening_strain / h.softening_strain : 0.5;
          }
          AssertThrow(j > 0., ExcMessage("Tensile test: the strip broke before the first target strain; "
                                         "lower Tensile test/Record interval or raise the bond strengths."));
          const double k_scale = j_target / j;
          double       s_scale = 1.;
          if (test.target_ultimate > 0.)
          {
            // Without rupture, scale to where the most stressed bond would have broken.
            AssertThrow(curve.ruptured || curve.max_stress_ratio > 0.,
                        ExcMessage("Tensile test: the strip's bonds are unbreakable (strengths 0 = infinite in "
                                   "subsection Bond); give finite strengths to calibrate the ultimate, or set "
                                   "Tensile test/Target ultimate = 0."));
            s_scale = curve.ruptured ? test.target_ultimate / curve.ultimate :
                                       curve.max_stress_ratio * test.target_ultimate /
                                         std::max(curve.force_per_metre.back(), 1e-30);
          }
          calibration << "  run " << run << ": initial stiffness " << fmt(1e-3 * j, "%.4g") << " kN/m, ultimate "
                      << fmt(1e-3 * curve.ultimate, "%.4g") << " kN/m" << (curve.ruptured ? "" : " (no rupture)")
                      << " -> stiffness x " << fmt(k_scale, "%.4g") << ", strength x " << fmt(s_scale, "%.4g");
          if (soften)
            calibration << ", softening strain " << fmt(law.softening_strain, "%.4g") << " x "
                        << fmt(soft_scale, "%.4g");
          calibration << "\n";
          log << calibration.str().substr(calibration.str().rfind("  run"));
          converged = std::abs(k_scale - 1.) < 0.01 && std::abs(s_scale - 1.) < 0.01 &&
                      std::abs(soft_scale - 1.) < 0.01 && (test.target_ultimate == 0. || curve.ruptured);
          if (converged)
            break;
          if (last_run)
            break;
          law = scaled(law, k_scale, s_scale);
          law.softening_strain *= soft_scale;
        }
        calibration << (converged ? std::string("  converged: stiffness") + (soften ? ", softening" : "") +
                                      " and ultimate within 1 %\n" :
                                    "  NOT converged within Tensile test/Calibration runs; the last law is written\n");
        // The strip against every target (a linear bond cannot follow a data sheet that bends over).
        std::ofstream cal(fs::path(dir) / "calibration.csv");
        cal << "# target against the calibrated strip; force in kN/m\nstrain,target_kN_per_m,simulated_kN_per_m,"
               "relative_error\n";
        for (const auto &[e, t] : test.target_curve)
        {
          const double sim_t = curve.force_at(e);
          cal << fmt(e, "%.6g") << ',' << fmt(1e-3 * t, "%.6g") << ',' << fmt(1e-3 * sim_t, "%.6g") << ','
              << fmt(sim_t / t - 1., "%.4f") << '\n';
          calibration << "  at " << fmt(100. * e, "%.4g") << " %: target " << fmt(1e-3 * t, "%.4g") << " kN/m, calibrated strip "
                      << fmt(1e-3 * sim_t, "%.4g") << " kN/m (" << fmt(100. * (sim_t / t - 1.), "%+.1f") << " %)\n";
        }
        if (test.target_ultimate > 0.)
        {
          cal << "ultimate," << fmt(1e-3 * test.target_ultimate, "%.6g") << ',' << fmt(1e-3 * curve.ultimate, "%.6g")
              << ',' << fmt(curve.ultimate / test.target_ultimate - 1., "%.4f") << '\n';
          calibration << "  ultimate: target " << fmt(1e-3 * test.target_ultimate, "%.4g") << " kN/m, calibrated strip "
                      << fmt(1e-3 * curve.ultimate, "%.4g") << " kN/m at " << fmt(100. * curve.strain_at_ultimate, "%.4g")
                      << " % strain\n";
        }
        write_bond_prm((fs::path(dir) / "calibrated_bond.prm").string(), law,
                       "# Bond law fitted by the Interlock geogrid tensile calibration (" + g.name + ", " +
                         test.direction + ").\n# " +
                         (converged ? "Converged" : "NOT converged") + "; see summary.txt. Paste into an input file.\n");
      }

      write_curve((fs::path(dir) / "tensile.csv").string(), curve,
                  "# Interlock geogrid tensile test: " + g.name + " along " + test.direction +
                    "; force per metre = pull / rib width (" + fmt(1e3 * curve.width, "%.4g") + " mm)\n");
      std::ofstream summary(fs::path(dir) / "summary.txt");
      summary << "# Interlock geogrid tensile test: complete\n"
              << "geogrid " << g.name << ", pulled along " << test.direction << " at " << fmt(test.pull_speed, "%.4g")
              << " m/s\n"
              << describe(curve) << calibration.str() << "wall time " << fmt(curve.wall_seconds, "%.4g") << " s (last test)\n";
      log << describe(curve) << calibration.str() << "geogrid tensile: written to " << dir
          << " (summary.txt, tensile.csv" << (test.calibrate ? ", calibrated_bond.prm, calibration.csv" : "")
          << ", particles.pvd, bonds.pvd)\n";
    }
    catch (const std::exception &e)
    {
      mark_run_failed(dir, results, "geogrid tensile scenario", e.what());
      throw;
    }
  }
} // namespace interlock::dem
