#include <dem/parameters.h>

#include <deal.II/base/utilities.h>

namespace interlock::dem
{
  using dealii::ParameterHandler;
  using dealii::Patterns::Bool;
  using dealii::Patterns::Double;
  using dealii::Patterns::FileName;
  using dealii::Patterns::Integer;
  using dealii::Patterns::List;
  using dealii::Patterns::Selection;
  using dealii::Patterns::Anything;

  namespace
  {
    const List vec3_pattern(Double(), 3, 3, ",");
    const List box_pattern(Double(), 6, 6, ",");
  } // namespace

  Box parse_box(const std::string &text, const std::string &entry)
  {
    const auto v = dealii::Utilities::string_to_double(dealii::Utilities::split_string_list(text, ','));
    const Box  b{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
    AssertThrow(b.hi.x > b.lo.x && b.hi.y > b.lo.y && b.hi.z > b.lo.z,
                dealii::ExcMessage(entry + " = " + text +
                                   " is not a box: give x0, y0, z0, x1, y1, z1 with x1 > x0, "
                                   "y1 > y0, z1 > z0 (m)."));
    return b;
  }

  Vec3 parse_vec3(const std::string &text)
  {
    const auto v = dealii::Utilities::string_to_double(dealii::Utilities::split_string_list(text, ','));
    return {v[0], v[1], v[2]};
  }

  void SimulationParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Simulation");
    prm.declare_entry("Output directory", "output", Anything(),
                      "Directory for all output (created if missing), relative to the working "
                      "directory.");
    prm.declare_entry("End time", "1", Double(0.), "Simulated time to run (s).");
    prm.declare_entry("Time step", "1e-5", Double(0.),
                      "Time step (s). Must not exceed Time step safety x the critical step, which "
                      "is printed at setup (the direct shear scenario: a test whose geogrid bonds need a "
                      "shorter step runs at Time step safety x their critical step, and prints it).");
    prm.declare_entry("Time step safety", "0.2", Double(0., 1.),
                      "Largest accepted fraction of the critical time step (sqrt(m/k) for linear "
                      "springs, the Rayleigh step for Hertz-Mindlin).");
    prm.declare_entry("Gravity", "0, 0, -9.81", vec3_pattern, "Gravitational acceleration (m/s^2).");
    prm.declare_entry("Verlet skin factor", "0.25", Double(0.01, 2.),
                      "Verlet skin as a fraction of the smallest sphere diameter (with an adaptive skin, "
                      "its largest value).");
    prm.declare_entry("Adaptive Verlet skin", "false", Bool(),
                      "Shrink the skin, down to a tenth, at each neighbour rebuild when the spheres move "
                      "slowly, so that rebuilds come about every 50 steps: a settled or slowly sheared "
                      "pack then checks far fewer candidate pairs (the peer workload runs 28 % faster). "
                      "The results change only at round-off. Read by the granular box, specimen and "
                      "direct shear scenarios (and so by diagnose).");
    prm.declare_entry("Output interval", "0.05", Double(0.),
                      "Simulated time between VTU snapshots (s); 0 writes only the first and last.");
    prm.declare_entry("Series interval", "0.005", Double(0.),
                      "Simulated time between rows of series.csv (s); 0 writes every step.");
    prm.declare_entry("Threads", "0", Integer(0, 1024),
                      "OpenMP threads; 0 uses OMP_NUM_THREADS or all cores.");
    prm.declare_entry("Progress", "true", Bool(), "Print a progress line with steps/s and ETA.");
    prm.leave_subsection();
  }

  void SimulationParameters::parse(ParameterHandler &prm)
  {
    prm.enter_subsection("Simulation");
    output_directory = prm.get("Output directory");
    end_time         = prm.get_double("End time");
    time_step        = prm.get_double("Time step");
    time_step_safety = prm.get_double("Time step safety");
    gravity          = parse_vec3(prm.get("Gravity"));
    skin_factor      = prm.get_double("Verlet skin factor");
    adaptive_skin    = prm.get_bool("Adaptive Verlet skin");
    output_interval  = prm.get_double("Output interval");
    series_interval  = prm.get_double("Series interval");
    threads          = prm.get_integer("Threads");
    progress         = prm.get_bool("Progress");
    prm.leave_subsection();
    AssertThrow(time_step > 0., dealii::ExcMessage("Simulation/Time step must be > 0 s."));
    AssertThrow(!output_directory.empty(),
                dealii::ExcMessage("Simulation/Output directory must not be empty."));
  }

  namespace
  {
    void declare_pair(ParameterHandler &prm, const std::string &what)
    {
      prm.declare_entry("Normal stiffness", "1e6", Double(),
                        "Linear law: normal spring k_n of " + what + " contacts (N/m, > 0).");
      prm.declare_entry("Tangential stiffness", "5e5", Double(),
                        "Linear law: tangential spring k_t of " + what + " contacts (N/m, > 0).");
      prm.declare_entry("Young modulus", "5e7", Double(),
                        "Hertz-Mindlin: Young's modulus (Pa) of the " + what +
                          " material" + (what == "sphere-wall" ? "; 0 makes walls rigid." : " (> 0)."));
      prm.declare_entry("Poisson ratio", "0.25", Double(-1., 0.5), "Hertz-Mindlin: Poisson's ratio.");
      prm.declare_entry("Friction coefficient", "0.5", Double(),
                        "Coulomb friction coefficient mu of " + what + " contacts (>= 0).");
      prm.declare_entry("Restitution coefficient", "1", Double(),
                        "Normal coefficient of restitution of " + what +
                          " contacts in (0, 1]; sets the viscous dashpots, 1 = none.");
    }

    void parse_pair(ParameterHandler &prm, ContactParameters::Pair &p, const std::string &where,
                    const bool linear, const bool walls)
    {
      p.normal_stiffness     = prm.get_double("Normal stiffness");
      p.tangential_stiffness = prm.get_double("Tangential stiffness");
      p.young                = prm.get_double("Young modulus");
      p.poisson              = prm.get_double("Poisson ratio");
      p.friction             = prm.get_double("Friction coefficient");
      p.restitution          = prm.get_double("Restitution coefficient");
      auto fail = [&](const std::string &entry, const double value, const std::string &rule) {
        AssertThrow(false, dealii::ExcMessage(where + "/" + entry + " = " +
                                              dealii::Utilities::to_string(value) + " is invalid: " + rule));
      };
      if (linear && !(p.normal_stiffness > 0.))
        fail("Normal stiffness", p.normal_stiffness, "the normal spring stiffness must be > 0 N/m.");
      if (linear && !(p.tangential_stiffness > 0.))
        fail("Tangential stiffness", p.tangential_stiffness,
             "the tangential spring stiffness must be > 0 N/m.");
      if (!linear && !(walls ? p.young >= 0. : p.young > 0.))
        fail("Young modulus", p.young, walls ? "must be >= 0 Pa (0: rigid walls)." : "must be > 0 Pa.");
      if (!(p.friction >= 0.))
        fail("Friction coefficient", p.friction, "friction must be >= 0.");
      if (!(p.restitution > 0. && p.restitution <= 1.))
        fail("Restitution coefficient", p.restitution, "restitution must lie in (0, 1].");
    }
  } // namespace

  void ContactParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Contact");
    prm.declare_entry("Law", "linear", Selection("linear|hertz mindlin"),
                      "Contact law: 'linear' (PFC linear model: springs k_n, k_t, Coulomb friction) "
                      "or 'hertz mindlin' (Hertz normal, Mindlin no-slip tangential).");
    prm.declare_entry("Local damping", "0", Double(),
                      "PFC local damping coefficient alpha in [0, 1): each force component is "
                      "reduced by alpha |F| against the velocity. 0.7 is usual for quasi-static "
                      "settling; 0 for dynamics.");
    declare_pair(prm, "sphere-sphere");
    prm.declare_entry("Rolling friction", "0", Double(),
                      "Rolling resistance type C (Ai et al. 2011) of sphere-sphere contacts: mu_r "
                      "(>= 0, 0: none). Moment limit mu_r R* F_n, rolling stiffness 2.25 k_n mu_r^2 R*^2.");
    prm.declare_entry("Friction decay exponent", "0", Double(),
                      "Stress-dependent friction of sphere-sphere contacts (asperity damage): beta in "
                      "mu(F_n) = mu (F_n / F_ref)^(-beta) above the reference force (>= 0, 0: constant mu).");
    prm.declare_entry("Friction reference force", "1", Double(),
                      "F_ref (N, > 0) of the friction decay: below it the friction is mu.");
    prm.enter_subsection("Walls");
    declare_pair(prm, "sphere-wall");
    prm.leave_subsection();
    prm.leave_subsection();
  }

  void ContactParameters::parse(ParameterHandler &prm)
  {
    prm.enter_subsection("Contact");
    law           = prm.get("Law");
    local_damping = prm.get_double("Local damping");
    AssertThrow(local_damping >= 0. && local_damping < 1.,
                dealii::ExcMessage("Contact/Local damping = " + prm.get("Local damping") +
                                   " is invalid: alpha must lie in [0, 1)."));
    const bool linear = (law == "linear");
    parse_pair(prm, sphere, "Contact", linear, false);
    rolling_friction = prm.get_double("Rolling friction");
    friction_decay   = prm.get_double("Friction decay exponent");
    reference_force  = prm.get_double("Friction reference force");
    AssertThrow(rolling_friction >= 0., dealii::ExcMessage("Contact/Rolling friction = " + prm.get("Rolling friction") +
                                                           " is invalid: mu_r must be >= 0 (0: no rolling resistance)."));
    AssertThrow(friction_decay >= 0.,
                dealii::ExcMessage("Contact/Friction decay exponent = " + prm.get("Friction decay exponent") +
                                   " is invalid: beta must be >= 0 (0: constant friction)."));
    AssertThrow(reference_force > 0.,
                dealii::ExcMessage("Contact/Friction reference force = " + prm.get("Friction reference force") +
                                   " is invalid: F_ref must be > 0 N."));
    prm.enter_subsection("Walls");
    parse_pair(prm, wall, "Contact/Walls", linear, true);
    prm.leave_subsection();
    prm.leave_subsection();
  }

  void ParticleParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Particles");
    prm.declare_entry("Density", "2100", Double(), "Solid density of the spheres (kg/m^3, > 0).");
    prm.declare_entry("Source", "lattice", Selection("lattice|random|csv"),
                      "Where the spheres come from: 'lattice' (simple cubic in Region), 'random' "
                      "(non-overlapping random placement of Count spheres in Region) or 'csv' "
                      "(CSV file).");
    prm.declare_entry("CSV file", "", Anything(),
                      "Source = csv: file with header 'x,y,z,radius' (m) and optional 'vx,vy,vz' "
                      "(m/s). Relative paths are relative to the .prm file.");
    prm.declare_entry("Radius", "0.002", Double(), "Source = lattice: sphere radius (m, > 0).");
    prm.declare_entry("Radius min", "0.002", Double(),
                      "Source = random: smallest radius (m, > 0); radii uniform in [min, max].");
    prm.declare_entry("Radius max", "0.002", Double(), "Source = random: largest radius (m).");
    prm.declare_entry("Count", "1000", Integer(1), "Source = random: number of spheres.");
    prm.declare_entry("Region", "0, 0, 0, 0.1, 0.1, 0.1", box_pattern,
                      "Source = lattice or random: box x0, y0, z0, x1, y1, z1 (m) that the spheres "
                      "fill (whole spheres inside).");
    prm.declare_entry("Lattice spacing", "0.0042", Double(), "Source = lattice: centre spacing (m).");
    prm.declare_entry("Random seed", "1", Integer(0), "Source = random: seed of the generator.");
    prm.declare_entry("Initial velocity", "0, 0, 0", vec3_pattern, "Initial velocity of every sphere (m/s).");
    prm.declare_entry("Max initial overlap", "0.05", Double(0., 1.),
                      "Largest overlap at the start, as a fraction of the smaller radius; a larger "
                      "one stops the run (it would launch the spheres).");
    prm.leave_subsection();
  }

  void ParticleParameters::parse(ParameterHandler &prm)
  {
    prm.enter_subsection("Particles");
    density             = prm.get_double("Density");
    source              = prm.get("Source");
    csv_file            = prm.get("CSV file");
    radius              = prm.get_double("Radius");
    radius_min          = prm.get_double("Radius min");
    radius_max          = prm.get_double("Radius max");
    count               = prm.get_integer("Count");
    region              = parse_box(prm.get("Region"), "Particles/Region");
    lattice_spacing     = prm.get_double("Lattice spacing");
    seed                = prm.get_integer("Random seed");
    initial_velocity    = parse_vec3(prm.get("Initial velocity"));
    max_initial_overlap = prm.get_double("Max initial overlap");
    prm.leave_subsection();

    AssertThrow(density > 0., dealii::ExcMessage("Particles/Density = " + dealii::Utilities::to_string(density) +
                                                 " is invalid: the density must be > 0 kg/m^3."));
    if (source == "lattice")
    {
      AssertThrow(radius > 0., dealii::ExcMessage("Particles/Radius = " + dealii::Utilities::to_string(radius) +
                                                  " is invalid: radii must be > 0 m."));
      AssertThrow(lattice_spacing >= 2. * radius,
                  dealii::ExcMessage("Particles/Lattice spacing must be at least 2 x Radius, or the "
                                     "lattice spheres overlap."));
    }
    if (source == "random")
    {
      AssertThrow(radius_min > 0. && radius_max >= radius_min,
                  dealii::ExcMessage("Particles/Radius min and Radius max must satisfy 0 < min <= "
                                     "max (m); got " + dealii::Utilities::to_string(radius_min) + " and " +
                                     dealii::Utilities::to_string(radius_max) + "."));
    }
    if (source == "csv")
      AssertThrow(!csv_file.empty(),
                  dealii::ExcMessage("Particles/Source = csv needs Particles/CSV file."));
  }

  void WallParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Walls");
    prm.declare_entry("Box", "0, 0, 0, 0.1, 0.1, 0.1", box_pattern,
                      "Box x0, y0, z0, x1, y1, z1 (m) bounded by six rectangular walls named "
                      "-x, +x, -y, +y, -z, +z.");
    prm.declare_entry("Open faces", "", List(Selection("-x|+x|-y|+y|-z|+z"), 0, 6, ","),
                      "Box faces without a wall, e.g. '+z' for an open top.");
    prm.declare_entry("Face velocities", "", Anything(),
                      "Prescribed velocities of box faces, ';'-separated: 'FACE vx vy vz' (m/s), "
                      "e.g. '+z 0 0 -0.01'.");
    prm.declare_entry("Extra walls", "", Anything(),
                      "More walls, ';'-separated: 'triangle x1 y1 z1 x2 y2 z2 x3 y3 z3' or "
                      "'rectangle ax ay az bx by bz cx cy cz' (corner a and its neighbours b, c), "
                      "each optionally followed by 'velocity vx vy vz' (m, m/s).");
    prm.leave_subsection();
  }

  void WallParameters::parse(ParameterHandler &prm)
  {
    prm.enter_subsection("Walls");
    box             = parse_box(prm.get("Box"), "Walls/Box");
    open_faces      = prm.get("Open faces");
    face_velocities = prm.get("Face velocities");
    extra_walls     = prm.get("Extra walls");
    prm.leave_subsection();
  }

  void GranularBoxParameters::declare(ParameterHandler &prm)
  {
    SimulationParameters::declare(prm);
    ContactParameters::declare(prm);
    ParticleParameters::declare(prm);
    WallParameters::declare(prm);
  }

  void GranularBoxParameters::parse(ParameterHandler &prm)
  {
    simulation.parse(prm);
    contact.parse(prm);
    particles.parse(prm);
    walls.parse(prm);
  }
} // namespace interlock::dem
