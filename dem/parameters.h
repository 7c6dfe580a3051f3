#ifndef interlock_dem_parameters_h
#define interlock_dem_parameters_h

#include <dem/measurements.h>
#include <dem/vec3.h>

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <vector>

namespace interlock::dem
{
  /** `subsection Simulation`: time loop, output and threads. */
  struct SimulationParameters
  {
    std::string  output_directory = "output";
    double       end_time         = 1.;
    double       time_step        = 1e-5;
    double       time_step_safety = 0.2;
    Vec3         gravity          = {0., 0., -9.81};
    double       skin_factor      = 0.25;
    bool         adaptive_skin    = false;
    double       output_interval  = 0.05;
    double       series_interval  = 0.005;
    unsigned int threads          = 0;
    bool         progress         = true;

    static void declare(dealii::ParameterHandler &prm);
    void        parse(dealii::ParameterHandler &prm);
  };

  /** `subsection Contact`: the law and its parameters, sphere–sphere and sphere–wall. */
  struct ContactParameters
  {
    std::string law = "linear";
    struct Pair
    {
      double normal_stiffness     = 0.;
      double tangential_stiffness = 0.;
      double young                = 0.;
      double poisson              = 0.;
      double friction             = 0.;
      double restitution          = 1.;
    } sphere, wall;
    double local_damping    = 0.;
    double rolling_friction = 0.; ///< μ_r of sphere–sphere contacts (FrictionLaw)
    double friction_decay   = 0.; ///< β of sphere–sphere contacts
    double reference_force  = 1.; ///< F_ref (N)

    static void declare(dealii::ParameterHandler &prm);
    void        parse(dealii::ParameterHandler &prm);
  };

  /** `subsection Particles`: where the spheres come from. */
  struct ParticleParameters
  {
    double       density = 2100.;
    std::string  source  = "lattice";
    std::string  csv_file;
    double       radius          = 0.002;
    double       radius_min      = 0.002;
    double       radius_max      = 0.002;
    unsigned int count           = 1000;
    Box          region          = {{0., 0., 0.}, {0.1, 0.1, 0.1}};
    double       lattice_spacing = 0.0042;
    unsigned int seed            = 1;
    Vec3         initial_velocity;
    double       max_initial_overlap = 0.05;

    static void declare(dealii::ParameterHandler &prm);
    void        parse(dealii::ParameterHandler &prm);
  };

  /** `subsection Walls`: a box of six rectangles (some may be open) and extra walls. */
  struct WallParameters
  {
    Box         box = {{0., 0., 0.}, {0.1, 0.1, 0.1}};
    std::string open_faces;
    std::string face_velocities;
    std::string extra_walls;

    static void declare(dealii::ParameterHandler &prm);
    void        parse(dealii::ParameterHandler &prm);
  };

  /** All parameters of the granular-box scenario (pour, settle, compress in a walled box). */
  struct GranularBoxParameters
  {
    SimulationParameters simulation;
    ContactParameters    contact;
    ParticleParameters   particles;
    WallParameters       walls;

    static void declare(dealii::ParameterHandler &prm);
    void        parse(dealii::ParameterHandler &prm);
  };

  /** Parse "x0, y0, z0, x1, y1, z1" into a Box; throws naming @p entry unless x1 > x0 etc. */
  Box parse_box(const std::string &text, const std::string &entry);

  /** Parse "x, y, z" into a Vec3 (the pattern has already checked the form). */
  Vec3 parse_vec3(const std::string &text);
} // namespace interlock::dem

#endif
