#include <fem/elastic_solid_parameters.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace interlock::fem
{
  namespace
  {
    using dealii::ExcMessage;
    namespace Patterns = dealii::Patterns;

    constexpr double pi = 3.14159265358979323846;

    std::string
    format(const double value)
    {
      std::ostringstream s;
      s << value;
      return s.str();
    }

    std::vector<double>
    parse_doubles(const std::string &text)
    {
      return dealii::Utilities::string_to_double(dealii::Utilities::split_string_list(text, ','));
    }

    // A list entry with one value per layer; a single value applies to every layer.
    std::vector<double>
    per_layer(const std::string &text,
              const std::size_t  n_layers,
              const std::string &entry,
              const bool         single_value_allowed)
    {
      std::vector<double> values = parse_doubles(text);
      if (single_value_allowed && values.size() == 1)
        values.assign(n_layers, values[0]);
      AssertThrow(values.size() == n_layers,
                  ExcMessage(entry + " has " + std::to_string(values.size()) +
                             " values but Layers/Names names " + std::to_string(n_layers) +
                             " layers: give one value per layer" +
                             (single_value_allowed ? " (or one value for all)." : ".")));
      return values;
    }

    LoadHistory::Kind
    history_kind(const std::string &name)
    {
      if (name == "haversine")
        return LoadHistory::Kind::haversine;
      if (name == "sine")
        return LoadHistory::Kind::sine;
      if (name == "half-sine pulse")
        return LoadHistory::Kind::half_sine_pulse;
      if (name == "haversine pulse")
        return LoadHistory::Kind::haversine_pulse;
      if (name == "ramp")
        return LoadHistory::Kind::ramp;
      return LoadHistory::Kind::constant;
    }

    FaceCondition
    face_condition(const std::string &name)
    {
      if (name == "fixed")
        return FaceCondition::fixed;
      if (name == "roller")
        return FaceCondition::roller;
      if (name == "absorbing")
        return FaceCondition::absorbing;
      return FaceCondition::free;
    }

    const char *const face_entries[6] = {"X min", "X max", "Y min", "Y max", "Bottom", "Top"};

    std::optional<Box3>
    parse_optional_box(const std::string &text, const std::string &entry)
    {
      if (text.find_first_not_of(" \t") == std::string::npos)
        return std::nullopt;
      const std::vector<double> v = parse_doubles(text);
      AssertThrow(v.size() == 6,
                  ExcMessage(entry + " = '" + text +
                             "': give x0, y0, z0, x1, y1, z1 in m, or leave it empty."));
      return Box3{{{v[0], v[1], v[2]}}, {{v[3], v[4], v[5]}}};
    }
  } // namespace



  double
  Material::lame_lambda() const
  {
    return youngs_modulus * poissons_ratio / ((1. + poissons_ratio) * (1. - 2. * poissons_ratio));
  }

  double
  Material::shear_modulus() const
  {
    return youngs_modulus / (2. * (1. + poissons_ratio));
  }

  double
  Material::constrained_modulus() const
  {
    return lame_lambda() + 2. * shear_modulus();
  }

  double
  Material::p_wave_speed() const
  {
    return std::sqrt(constrained_modulus() / density);
  }

  double
  Material::s_wave_speed() const
  {
    return std::sqrt(shear_modulus() / density);
  }



  double
  LayeredDomainParameters::total_thickness() const
  {
    double h = 0.;
    for (const Layer &layer : layers)
      h += layer.thickness;
    return h;
  }



  double
  LoadHistory::value(const double time) const
  {
    if (time < 0.)
      return 0.;
    switch (kind)
      {
        case Kind::constant:
          return 1.;
        case Kind::haversine:
          {
            const double s = std::sin(pi * frequency * time);
            return s * s;
          }
        case Kind::sine:
          return std::sin(2. * pi * frequency * time);
        case Kind::half_sine_pulse:
          return (time >= 0. && time <= duration) ? std::sin(pi * time / duration) : 0.;
        case Kind::haversine_pulse:
          {
            if (time < 0. || time > duration)
              return 0.;
            const double s = std::sin(pi * time / duration);
            return s * s;
          }
        case Kind::ramp:
          {
            if (time >= duration)
              return 1.;
            const double s = std::sin(0.5 * pi * std::max(time, 0.) / duration);
            return s * s;
          }
      }
    return 0.;
  }

  double
  LoadHistory::period() const
  {
    switch (kind)
      {
        case Kind::constant:
          return 0.;
        case Kind::haversine:
        case Kind::sine:
          return 1. / frequency;
        case Kind::half_sine_pulse:
        case Kind::haversine_pulse:
        case Kind::ramp:
          return duration;
      }
    return 0.;
  }

  double
  LoadHistory::peak_time() const
  {
    switch (kind)
      {
        case Kind::constant:
          return 0.;
        case Kind::haversine:
          return 0.5 / frequency;
        case Kind::sine:
          return 0.25 / frequency;
        case Kind::half_sine_pulse:
        case Kind::haversine_pulse:
          return 0.5 * duration;
        case Kind::ramp:
          return duration;
      }
    return 0.;
  }



  std::string
  uniform_motion_conflict(const std::array<FaceCondition, 6> &conditions, const Point3 &v)
  {
    static const char *const face_name[6] = {"x_min", "x_max", "y_min", "y_max", "bottom", "top"};
    for (unsigned int f = 0; f < 6; ++f)
      {
        const bool fixes_all    = conditions[f] == FaceCondition::fixed;
        const bool fixes_normal = conditions[f] == FaceCondition::roller || conditions[f] == FaceCondition::absorbing;
        if ((fixes_all && (v[0] != 0. || v[1] != 0. || v[2] != 0.)) || (fixes_normal && v[f / 2] != 0.))
          return "the " + std::string(face_name[f]) + " face is " + to_string(conditions[f]) + ", which holds " +
                 (fixes_all ? std::string("every component") : std::string("the ") + "xyz"[f / 2] + " component") +
                 " of (" + format(v[0]) + ", " + format(v[1]) + ", " + format(v[2]) + ") m/s";
      }
    return "";
  }



  std::string
  to_string(const FaceCondition condition)
  {
    switch (condition)
      {
        case FaceCondition::free:
          return "free";
        case FaceCondition::fixed:
          return "fixed";
        case FaceCondition::roller:
          return "roller";
        case FaceCondition::absorbing:
          return "absorbing";
      }
    return "?";
  }



  void
  ElasticSolidParameters::declare(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection("Mesh");
    {
      prm.declare_entry("X extent",
                        "0, 1",
                        Patterns::List(Patterns::Double(), 2, 2, ","),
                        "Lateral extent x_min, x_max of the block (m).");
      prm.declare_entry("Y extent",
                        "0, 1",
                        Patterns::List(Patterns::Double(), 2, 2, ","),
                        "Lateral extent y_min, y_max of the block (m). The top surface is "
                        "z = 0; the layers go down to z = -(sum of Layers/Thicknesses).");
      prm.declare_entry("Cell size",
                        "0.25",
                        Patterns::Double(),
                        "Target edge length of the coarse cells (m).");
      prm.declare_entry("Global refinements",
                        "0",
                        Patterns::Integer(0, 8),
                        "Uniform refinements of the coarse mesh (each halves every edge).");
      prm.declare_entry("Refinement region",
                        "",
                        Patterns::Anything(),
                        "Box x0, y0, z0, x1, y1, z1 (m) whose cells are refined Refinement "
                        "levels more times (graded outward by the 2:1 rule); empty for none.");
      prm.declare_entry("Refinement levels", "0", Patterns::Integer(0, 8), "See Refinement region.");
      prm.declare_entry("DEM zone",
                        "",
                        Patterns::Anything(),
                        "Box x0, y0, z0, x1, y1, z1 (m) reserved for a DEM zone: removed from "
                        "the mesh; the cavity's faces get boundary id 6. Its faces become mesh "
                        "planes. Empty for none.");
      prm.declare_entry("Polynomial degree",
                        "1",
                        Patterns::Integer(1, 4),
                        "Degree p of the FE_Q(p)^3 displacement element.");
    }
    prm.leave_subsection();

    prm.enter_subsection("Layers");
    {
      prm.declare_entry("Names",
                        "ballast, capping, subgrade",
                        Patterns::List(Patterns::Anything()),
                        "Layer names from the top surface downward; material id i is layer i.");
      prm.declare_entry("Thicknesses",
                        "0.3, 0.15, 3.0",
                        Patterns::List(Patterns::Double()),
                        "Layer thicknesses (m), one per layer, each > 0.");
      prm.declare_entry("Cells per layer",
                        "",
                        Patterns::List(Patterns::Integer(0)),
                        "Coarse cells through each layer; empty (or 0) derives them from "
                        "Mesh/Cell size.");
      prm.declare_entry("Young's moduli",
                        "200e6, 80e6, 30e6",
                        Patterns::List(Patterns::Double()),
                        "Young's modulus E of each layer (Pa), > 0.");
      prm.declare_entry("Poisson's ratios",
                        "0.3, 0.35, 0.4",
                        Patterns::List(Patterns::Double()),
                        "Poisson's ratio of each layer, in (-1, 0.5).");
      prm.declare_entry("Densities",
                        "1700, 2000, 1900",
                        Patterns::List(Patterns::Double()),
                        "Mass density of each layer (kg/m^3), > 0.");
      prm.declare_entry("Rayleigh alpha",
                        "0",
                        Patterns::List(Patterns::Double()),
                        "Mass-proportional Rayleigh damping alpha (1/s), one per layer or one "
                        "for all.");
      prm.declare_entry("Rayleigh beta",
                        "0",
                        Patterns::List(Patterns::Double()),
                        "Stiffness-proportional Rayleigh damping beta (s), one per layer or one "
                        "for all. Damping ratio at circular frequency w: (alpha/w + beta w)/2.");
    }
    prm.leave_subsection();

    prm.enter_subsection("Boundary conditions");
    {
      const char *defaults[6] = {"roller", "roller", "roller", "roller", "fixed", "free"};
      for (unsigned int f = 0; f < 6; ++f)
        prm.declare_entry(face_entries[f],
                          defaults[f],
                          Patterns::Selection("free|fixed|roller|absorbing"),
                          std::string("Condition on the face ") + face_entries[f] +
                            " (boundary id " + std::to_string(f) +
                            "). roller: zero normal displacement (symmetry plane); absorbing: "
                            "Lysmer-Kuhlemeyer dashpots in dynamic steps, roller in static "
                            "solves.");
    }
    prm.leave_subsection();

    prm.enter_subsection("Load");
    {
      prm.declare_entry("Footprint shape",
                        "rectangle",
                        Patterns::Selection("rectangle|circle|none"),
                        "Shape of the loaded part of the top surface.");
      prm.declare_entry("Rectangle",
                        "0, 0.1, 0, 0.1",
                        Patterns::List(Patterns::Double(), 4, 4, ","),
                        "Rectangular footprint x0, x1, y0, y1 (m); its edges become mesh lines. "
                        "It may cross a roller face (a symmetry plane), not another face.");
      prm.declare_entry("Circle",
                        "0, 0, 0.15",
                        Patterns::List(Patterns::Double(), 3, 3, ","),
                        "Circular footprint centre x, centre y, radius (m).");
      prm.declare_entry("Pressure",
                        "100e3",
                        Patterns::Double(),
                        "Peak pressure of the time-dependent part (Pa), positive downward; "
                        "scaled by History.");
      prm.declare_entry("History",
                        "constant",
                        Patterns::Selection("constant|haversine|sine|half-sine pulse|haversine pulse|ramp"),
                        "Time factor of Pressure: constant 1; haversine sin^2(pi f t); sine "
                        "sin(2 pi f t); half-sine pulse sin(pi t / T) for t <= T; haversine pulse "
                        "sin^2(pi t / T) for t <= T (smooth at both ends); ramp "
                        "sin^2(pi t / (2 T)) for t <= T, then 1 (a smooth quasi-static loading).");
      prm.declare_entry("Frequency", "5", Patterns::Double(), "f of haversine and sine (Hz).");
      prm.declare_entry("Pulse duration", "0.01", Patterns::Double(), "T of the pulse or the ramp (s).");
      prm.declare_entry("Static pressure",
                        "0",
                        Patterns::Double(),
                        "Constant pressure on the same footprint (Pa), added to the history.");
      prm.declare_entry("Gravity",
                        "9.81",
                        Patterns::Double(),
                        "Gravitational acceleration (m/s^2), acting in -z; it sets the "
                        "geostatic initial stress. 0 for none.");
    }
    prm.leave_subsection();

    prm.enter_subsection("Time");
    {
      prm.declare_entry("Time step", "1e-3", Patterns::Double(), "Newmark time step (s).");
      prm.declare_entry("Newmark beta", "0.25", Patterns::Double(), "Newmark beta.");
      prm.declare_entry("Newmark gamma", "0.5", Patterns::Double(), "Newmark gamma.");
      prm.declare_entry("Mass matrix",
                        "consistent",
                        Patterns::Selection("consistent|lumped"),
                        "Consistent mass matrix, or row-sum lumped (diagonal) one.");
      prm.declare_entry("Minimum steps per load period",
                        "20",
                        Patterns::Integer(1),
                        "Refuse a Time step above (load period) / this; at 20 steps per "
                        "period the average-acceleration rule lengthens the period by ~0.8 %.");
    }
    prm.leave_subsection();

    prm.enter_subsection("Solver");
    {
      prm.declare_entry("Tolerance",
                        "1e-10",
                        Patterns::Double(0., 1.),
                        "Relative residual at which CG stops.");
      prm.declare_entry("Max iterations", "2000", Patterns::Integer(1), "CG iteration limit.");
      prm.declare_entry("AMG aggregation threshold",
                        "0.02",
                        Patterns::Double(0., 1.),
                        "ML smoothed aggregation: drop tolerance of the aggregation graph.");
      prm.declare_entry("AMG smoother sweeps",
                        "2",
                        Patterns::Integer(1, 10),
                        "ML: Chebyshev smoother sweeps per level.");
      prm.declare_entry("AMG rotational modes",
                        "true",
                        Patterns::Bool(),
                        "Give ML the three rigid rotations besides the three translations as "
                        "near-null space (fewer CG iterations, a costlier AMG setup).");
      prm.declare_entry("Verbose", "false", Patterns::Bool(), "Solver and setup reports.");
    }
    prm.leave_subsection();
    prm.enter_subsection("Output");
    {
      prm.declare_entry("XDMF",
                        "false",
                        Patterns::Bool(),
                        "Besides solution.pvd and its pvtu/vtu files, write each snapshot as one "
                        "HDF5 file for all ranks (solution_NNNN.h5) and the time series "
                        "solution.xdmf (ParaView: open it with the XDMF reader; also VisIt).");
    }
    prm.leave_subsection();
  }



  void
  ElasticSolidParameters::parse(dealii::ParameterHandler &prm, const std::string &path)
  {
    prm_path = path;

    prm.enter_subsection("Mesh");
    {
      const std::vector<double> x = parse_doubles(prm.get("X extent"));
      const std::vector<double> y = parse_doubles(prm.get("Y extent"));
      domain.x_range              = {{x[0], x[1]}};
      domain.y_range              = {{y[0], y[1]}};
      domain.cell_size            = prm.get_double("Cell size");
      domain.global_refinements   = prm.get_integer("Global refinements");
      domain.refinement_region =
        parse_optional_box(prm.get("Refinement region"), path + "Mesh/Refinement region");
      domain.refinement_levels = prm.get_integer("Refinement levels");
      domain.dem_zone          = parse_optional_box(prm.get("DEM zone"), path + "Mesh/DEM zone");
      degree                   = prm.get_integer("Polynomial degree");
    }
    prm.leave_subsection();

    prm.enter_subsection("Layers");
    {
      const std::vector<std::string> names =
        dealii::Utilities::split_string_list(prm.get("Names"), ',');
      const std::size_t n = names.size();
      AssertThrow(n >= 1, ExcMessage(path + "Layers/Names is empty: name at least one layer."));
      const std::string   p         = path + "Layers/";
      std::vector<double> h         = per_layer(prm.get("Thicknesses"), n, p + "Thicknesses", false);
      std::vector<double> E         = per_layer(prm.get("Young's moduli"), n, p + "Young's moduli", false);
      std::vector<double> nu        = per_layer(prm.get("Poisson's ratios"), n, p + "Poisson's ratios", false);
      std::vector<double> rho       = per_layer(prm.get("Densities"), n, p + "Densities", true);
      std::vector<double> alpha     = per_layer(prm.get("Rayleigh alpha"), n, p + "Rayleigh alpha", true);
      std::vector<double> beta      = per_layer(prm.get("Rayleigh beta"), n, p + "Rayleigh beta", true);
      std::vector<double> cells(n, 0.);
      if (prm.get("Cells per layer").find_first_not_of(" \t") != std::string::npos)
        cells = per_layer(prm.get("Cells per layer"), n, p + "Cells per layer", true);
      domain.layers.clear();
      for (std::size_t i = 0; i < n; ++i)
        {
          Layer layer;
          layer.name                    = names[i];
          layer.thickness               = h[i];
          layer.n_cells                 = static_cast<unsigned int>(cells[i]);
          layer.material.youngs_modulus = E[i];
          layer.material.poissons_ratio = nu[i];
          layer.material.density        = rho[i];
          layer.material.rayleigh_alpha = alpha[i];
          layer.material.rayleigh_beta  = beta[i];
          domain.layers.push_back(layer);
        }
    }
    prm.leave_subsection();

    prm.enter_subsection("Boundary conditions");
    for (unsigned int f = 0; f < 6; ++f)
      face_conditions[f] = face_condition(prm.get(face_entries[f]));
    prm.leave_subsection();

    prm.enter_subsection("Load");
    {
      surface_loads.clear();
      const std::string shape = prm.get("Footprint shape");
      if (shape != "none")
        {
          SurfaceLoad load;
          if (shape == "rectangle")
            {
              load.shape             = SurfaceLoad::Shape::rectangle;
              const std::vector<double> r = parse_doubles(prm.get("Rectangle"));
              load.rectangle         = {{r[0], r[1], r[2], r[3]}};
            }
          else
            {
              load.shape             = SurfaceLoad::Shape::circle;
              const std::vector<double> c = parse_doubles(prm.get("Circle"));
              load.centre            = {{c[0], c[1]}};
              load.radius            = c[2];
            }
          load.pressure          = prm.get_double("Pressure");
          load.history.kind      = history_kind(prm.get("History"));
          load.history.frequency = prm.get_double("Frequency");
          load.history.duration  = prm.get_double("Pulse duration");
          surface_loads.push_back(load);

          const double static_pressure = prm.get_double("Static pressure");
          if (static_pressure != 0.)
            {
              SurfaceLoad constant_part = load;
              constant_part.pressure    = static_pressure;
              constant_part.history     = LoadHistory();
              surface_loads.push_back(constant_part);
            }
        }
      gravity = prm.get_double("Gravity");
    }
    prm.leave_subsection();

    prm.enter_subsection("Time");
    time_step                 = prm.get_double("Time step");
    newmark_beta              = prm.get_double("Newmark beta");
    newmark_gamma             = prm.get_double("Newmark gamma");
    lumped_mass               = prm.get("Mass matrix") == "lumped";
    min_steps_per_load_period = prm.get_integer("Minimum steps per load period");
    prm.leave_subsection();

    prm.enter_subsection("Solver");
    solver_tolerance      = prm.get_double("Tolerance");
    max_solver_iterations = prm.get_integer("Max iterations");
    amg_aggregation_threshold = prm.get_double("AMG aggregation threshold");
    amg_smoother_sweeps       = prm.get_integer("AMG smoother sweeps");
    amg_rotational_modes      = prm.get_bool("AMG rotational modes");
    verbose               = prm.get_bool("Verbose");
    prm.leave_subsection();

    prm.enter_subsection("Output");
    write_xdmf = prm.get_bool("XDMF");
    prm.leave_subsection();

    check();
  }



  void
  ElasticSolidParameters::check() const
  {
    const std::string &p = prm_path;
    const auto         finite_positive = [](const double v) { return std::isfinite(v) && v > 0.; };

    // Geometry.
    const LayeredDomainParameters &d = domain;
    AssertThrow(std::isfinite(d.x_range[0]) && std::isfinite(d.x_range[1]) &&
                  d.x_range[1] > d.x_range[0],
                ExcMessage(p + "Mesh/X extent = " + format(d.x_range[0]) + ", " +
                           format(d.x_range[1]) + ": give x_min, x_max with x_max > x_min (m)."));
    AssertThrow(std::isfinite(d.y_range[0]) && std::isfinite(d.y_range[1]) &&
                  d.y_range[1] > d.y_range[0],
                ExcMessage(p + "Mesh/Y extent = " + format(d.y_range[0]) + ", " +
                           format(d.y_range[1]) + ": give y_min, y_max with y_max > y_min (m)."));
    AssertThrow(finite_positive(d.cell_size),
                ExcMessage(p + "Mesh/Cell size = " + format(d.cell_size) + " m: must be > 0."));
    AssertThrow(degree >= 1,
                ExcMessage(p + "Mesh/Polynomial degree must be >= 1 (FE_Q degree)."));
    AssertThrow(!d.layers.empty(),
                ExcMessage(p + "Layers/Names: give at least one layer (thickness, E, nu, rho)."));
    AssertThrow(d.layers.size() < 256,
                ExcMessage(p + "Layers/Names: at most 255 layers (deal.II material ids)."));

    for (std::size_t i = 0; i < d.layers.size(); ++i)
      {
        const Layer      &layer = d.layers[i];
        const Material   &m     = layer.material;
        const std::string which = " (layer " + std::to_string(i + 1) + ", '" + layer.name + "')";
        AssertThrow(finite_positive(layer.thickness),
                    ExcMessage(p + "Layers/Thicknesses" + which + " = " + format(layer.thickness) +
                               " m: a layer thickness must be > 0."));
        AssertThrow(finite_positive(m.youngs_modulus),
                    ExcMessage(p + "Layers/Young's moduli" + which + " = " +
                               format(m.youngs_modulus) + " Pa: Young's modulus must be > 0."));
        // λ and M are finite and positive only for −1 < ν < 0.5; ν = 0.5 (incompressible)
        // needs a mixed formulation, which this displacement element is not.
        AssertThrow(std::isfinite(m.poissons_ratio) && m.poissons_ratio > -1. &&
                      m.poissons_ratio < 0.5,
                    ExcMessage(p + "Layers/Poisson's ratios" + which + " = " +
                               format(m.poissons_ratio) +
                               ": Poisson's ratio must lie in (-1, 0.5); for nearly "
                               "incompressible soil use e.g. 0.49."));
        AssertThrow(finite_positive(m.density),
                    ExcMessage(p + "Layers/Densities" + which + " = " + format(m.density) +
                               " kg/m^3: must be > 0."));
        AssertThrow(std::isfinite(m.rayleigh_alpha) && m.rayleigh_alpha >= 0.,
                    ExcMessage(p + "Layers/Rayleigh alpha" + which + " = " +
                               format(m.rayleigh_alpha) + " 1/s: must be >= 0."));
        AssertThrow(std::isfinite(m.rayleigh_beta) && m.rayleigh_beta >= 0.,
                    ExcMessage(p + "Layers/Rayleigh beta" + which + " = " +
                               format(m.rayleigh_beta) + " s: must be >= 0."));
      }

    const double depth = d.total_thickness();
    const Box3   whole{{{d.x_range[0], d.y_range[0], -depth}}, {{d.x_range[1], d.y_range[1], 0.}}};
    const double tol = 1e-9 * std::max({whole.upper[0] - whole.lower[0],
                                        whole.upper[1] - whole.lower[1],
                                        depth});
    const auto   box_text = [](const Box3 &b) {
      std::ostringstream s;
      s << b.lower[0] << ", " << b.lower[1] << ", " << b.lower[2] << ", " << b.upper[0] << ", "
        << b.upper[1] << ", " << b.upper[2];
      return s.str();
    };
    const std::string domain_text = "the domain is " + box_text(whole) +
                                    " (Mesh/X extent, Mesh/Y extent; z from -(sum of "
                                    "Layers/Thicknesses) to 0)";

    if (d.dem_zone)
      {
        const Box3 &b = *d.dem_zone;
        for (unsigned int k = 0; k < 3; ++k)
          AssertThrow(b.upper[k] > b.lower[k],
                      ExcMessage(p + "Mesh/DEM zone = " + box_text(b) +
                                 " is not a box: give x0, y0, z0, x1, y1, z1 with x1 > x0, "
                                 "y1 > y0, z1 > z0 (m)."));
        bool inside = true;
        for (unsigned int k = 0; k < 3; ++k)
          inside = inside && b.lower[k] >= whole.lower[k] - tol && b.upper[k] <= whole.upper[k] + tol;
        AssertThrow(inside,
                    ExcMessage(p + "Mesh/DEM zone = " + box_text(b) + " lies (partly) outside " +
                               "the mesh: " + domain_text + ". Move or shrink the zone."));
        bool whole_domain = true;
        for (unsigned int k = 0; k < 3; ++k)
          whole_domain = whole_domain && b.lower[k] <= whole.lower[k] + tol &&
                         b.upper[k] >= whole.upper[k] - tol;
        AssertThrow(!whole_domain,
                    ExcMessage(p + "Mesh/DEM zone = " + box_text(b) +
                               " takes the whole domain: no FE mesh would remain."));
      }

    if (d.refinement_region)
      {
        const Box3 &b = *d.refinement_region;
        bool        overlaps = true;
        for (unsigned int k = 0; k < 3; ++k)
          overlaps = overlaps && b.upper[k] >= b.lower[k] && b.lower[k] <= whole.upper[k] &&
                     b.upper[k] >= whole.lower[k];
        AssertThrow(overlaps,
                    ExcMessage(p + "Mesh/Refinement region = " + box_text(b) +
                               " does not meet the mesh: " + domain_text + "."));
      }

    // Loads.
    for (std::size_t i = 0; i < surface_loads.size(); ++i)
      {
        const SurfaceLoad &load = surface_loads[i];
        const std::string  entry =
          p + (load.shape == SurfaceLoad::Shape::rectangle ? "Load/Rectangle" : "Load/Circle");
        double x0, x1, y0, y1;
        if (load.shape == SurfaceLoad::Shape::rectangle)
          {
            x0 = load.rectangle[0];
            x1 = load.rectangle[1];
            y0 = load.rectangle[2];
            y1 = load.rectangle[3];
            AssertThrow(x1 > x0 && y1 > y0,
                        ExcMessage(entry + " = " + format(x0) + ", " + format(x1) + ", " +
                                   format(y0) + ", " + format(y1) +
                                   ": give x0, x1, y0, y1 with x1 > x0 and y1 > y0 (m)."));
          }
        else
          {
            AssertThrow(finite_positive(load.radius),
                        ExcMessage(entry + ": the radius " + format(load.radius) +
                                   " m must be > 0."));
            x0 = load.centre[0] - load.radius;
            x1 = load.centre[0] + load.radius;
            y0 = load.centre[1] - load.radius;
            y1 = load.centre[1] + load.radius;
          }
        // A footprint may extend past a roller face: that face is a symmetry plane and the
        // part beyond it is the mirror image of the part inside. Past any other face it
        // would be load on nothing.
        const struct
        {
          bool         outside;
          unsigned int face;
        } sides[4] = {{x0 < whole.lower[0] - tol, boundary_id::x_min},
                      {x1 > whole.upper[0] + tol, boundary_id::x_max},
                      {y0 < whole.lower[1] - tol, boundary_id::y_min},
                      {y1 > whole.upper[1] + tol, boundary_id::y_max}};
        const bool meets_surface = x1 > whole.lower[0] && x0 < whole.upper[0] &&
                                   y1 > whole.lower[1] && y0 < whole.upper[1];
        bool       allowed       = meets_surface;
        for (const auto &side : sides)
          if (side.outside && face_conditions[side.face] != FaceCondition::roller)
            allowed = false;
        AssertThrow(allowed,
                    ExcMessage(entry + ": the load footprint x in [" + format(x0) + ", " +
                               format(x1) + "], y in [" + format(y0) + ", " + format(y1) +
                               "] lies (partly) outside the top surface x in [" +
                               format(whole.lower[0]) + ", " + format(whole.upper[0]) +
                               "], y in [" + format(whole.lower[1]) + ", " +
                               format(whole.upper[1]) +
                               "]. It may cross only a face whose Boundary conditions entry "
                               "is roller (a symmetry plane)."));
        if (d.dem_zone && d.dem_zone->upper[2] >= -tol)
          {
            const Box3 &z = *d.dem_zone;
            AssertThrow(!(x0 < z.upper[0] && x1 > z.lower[0] && y0 < z.upper[1] &&
                          y1 > z.lower[1]),
                        ExcMessage(entry + ": the load footprint overlaps the opening of "
                                           "Mesh/DEM zone in the top surface, where there is "
                                           "no FE surface to load."));
          }
        AssertThrow(std::isfinite(load.pressure),
                    ExcMessage(p + "Load/Pressure must be finite (Pa)."));

        const LoadHistory &h = load.history;
        if (h.kind == LoadHistory::Kind::haversine || h.kind == LoadHistory::Kind::sine)
          AssertThrow(finite_positive(h.frequency),
                      ExcMessage(p + "Load/Frequency = " + format(h.frequency) +
                                 " Hz: a cyclic History needs a frequency > 0."));
        if (h.kind == LoadHistory::Kind::half_sine_pulse || h.kind == LoadHistory::Kind::haversine_pulse ||
            h.kind == LoadHistory::Kind::ramp)
          AssertThrow(finite_positive(h.duration),
                      ExcMessage(p + "Load/Pulse duration = " + format(h.duration) +
                                 " s: must be > 0."));
      }

    for (const BoundaryTraction &t : boundary_tractions)
      AssertThrow(t.boundary_id <= boundary_id::dem_zone,
                  ExcMessage(p + "BoundaryTraction::boundary_id = " +
                             std::to_string(t.boundary_id) + ": boundary ids are 0 to 6."));

    AssertThrow(std::isfinite(gravity) && gravity >= 0.,
                ExcMessage(p + "Load/Gravity = " + format(gravity) +
                           " m/s^2: must be >= 0 (it acts in -z)."));

    // Time integration.
    AssertThrow(finite_positive(time_step),
                ExcMessage(p + "Time/Time step = " + format(time_step) + " s: must be > 0."));
    // Unconditional stability of Newmark's family: γ >= 1/2 and β >= (γ + 1/2)²/4.
    AssertThrow(newmark_gamma >= 0.5 &&
                  newmark_beta >= 0.25 * (newmark_gamma + 0.5) * (newmark_gamma + 0.5) - 1e-14,
                ExcMessage(p + "Time/Newmark beta = " + format(newmark_beta) +
                           ", Time/Newmark gamma = " + format(newmark_gamma) +
                           ": need gamma >= 0.5 and beta >= (gamma + 0.5)^2 / 4 for "
                           "unconditional stability (average acceleration: 0.25, 0.5)."));
    AssertThrow(min_steps_per_load_period >= 1,
                ExcMessage(p + "Time/Minimum steps per load period must be >= 1."));
    std::vector<LoadHistory> histories;
    for (const SurfaceLoad &l : surface_loads)
      histories.push_back(l.history);
    for (const BoundaryTraction &t : boundary_tractions)
      histories.push_back(t.history);
    for (const LoadHistory &h : histories)
      if (h.period() > 0.)
        {
          const double largest = h.period() / min_steps_per_load_period;
          AssertThrow(time_step <= largest * (1. + 1e-12),
                      ExcMessage(p + "Time/Time step = " + format(time_step) +
                                 " s is too large for the load: its period is " +
                                 format(h.period()) + " s (Load/Frequency or Load/Pulse "
                                 "duration) and Time/Minimum steps per load period = " +
                                 std::to_string(min_steps_per_load_period) +
                                 " allows at most " + format(largest) + " s."));
        }

    AssertThrow(solver_tolerance > 0. && solver_tolerance < 1.,
                ExcMessage(p + "Solver/Tolerance = " + format(solver_tolerance) +
                           ": the relative CG tolerance must lie in (0, 1)."));
    AssertThrow(max_solver_iterations >= 1,
                ExcMessage(p + "Solver/Max iterations must be >= 1."));
  }
} // namespace interlock::fem
