#ifndef interlock_tests_fem_test_helpers_h
#define interlock_tests_fem_test_helpers_h

// Shared inputs and small utilities of the FEM verification tests.

#include <fem/elastic_solid.h>

#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <string>
#include <vector>

namespace interlock::fem::test
{
  inline int
  rank()
  {
    int r = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
  }

  inline int
  n_ranks()
  {
    int n = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &n);
    return n;
  }

  /** printf on rank 0 only: one verdict line per measured figure. */
  template <typename... Args>
  void
  report(const char *format, Args... args)
  {
    if (rank() == 0)
      {
        std::printf(format, args...);
        std::fflush(stdout);
      }
  }

  inline const char *
  verdict(const bool pass)
  {
    return pass ? "PASS" : "FAIL";
  }

  /** @p text with every run of white space as one space (deal.II wraps long messages). */
  inline std::string
  one_line(const std::string &text)
  {
    std::string line;
    for (const char c : text)
      if (c != ' ' && c != '\n' && c != '\t')
        line += c;
      else if (!line.empty() && line.back() != ' ')
        line += ' ';
    return line;
  }

  inline Material
  material(const double E, const double nu, const double rho)
  {
    Material m;
    m.youngs_modulus = E;
    m.poissons_ratio = nu;
    m.density        = rho;
    return m;
  }

  inline Layer
  layer(const std::string &name, const double thickness, const Material &m, const unsigned int n_cells = 0)
  {
    Layer l;
    l.name      = name;
    l.thickness = thickness;
    l.material  = m;
    l.n_cells   = n_cells;
    return l;
  }

  /**
   * verification.md, "Laterally confined layered column": ballast 0.30 m (200 MPa, 0.30),
   * capping 0.15 m (80 MPa, 0.35), subgrade 3.0 m (30 MPa, 0.40) on a 1 m × 1 m column with
   * rollers on the sides and a fixed bottom; q over the whole top; no gravity.
   */
  inline ElasticSolidParameters
  layered_column(const double q = 100.e3)
  {
    ElasticSolidParameters p;
    p.domain.x_range   = {{0., 1.}};
    p.domain.y_range   = {{0., 1.}};
    p.domain.cell_size = 0.25;
    p.domain.layers    = {layer("ballast", 0.30, material(200.e6, 0.30, 1700.)),
                       layer("capping", 0.15, material(80.e6, 0.35, 2000.)),
                       layer("subgrade", 3.00, material(30.e6, 0.40, 1900.))};
    p.gravity          = 0.;
    SurfaceLoad load;
    load.rectangle = {{0., 1., 0., 1.}};
    load.pressure  = q;
    p.surface_loads.push_back(load);
    p.solver_tolerance = 1e-12;
    return p;
  }

  /** A 1-D column (one cell across, rollers on the sides) for wave tests: E 100 MPa, ν 0.25,
   *  ρ 2000 (M 120 MPa, c_p 244.9 m/s), loaded over its whole top by a half-sine pulse. */
  inline ElasticSolidParameters
  wave_column(const double height, const double cell, const double pulse_duration)
  {
    ElasticSolidParameters p;
    p.domain.x_range   = {{0., cell}};
    p.domain.y_range   = {{0., cell}};
    p.domain.cell_size = cell;
    p.domain.layers    = {layer("soil", height, material(100.e6, 0.25, 2000.))};
    p.gravity          = 0.;
    SurfaceLoad load;
    load.rectangle        = {{0., cell, 0., cell}};
    load.pressure         = 100.e3;
    load.history.kind     = LoadHistory::Kind::half_sine_pulse;
    load.history.duration = pulse_duration;
    p.surface_loads.push_back(load);
    p.time_step        = pulse_duration / 50.;
    p.solver_tolerance = 1e-12;
    return p;
  }

  /** Time of the largest value of @p series (sampled every @p dt from t = 0), refined by a
   *  parabola through the largest sample and its neighbours. */
  template <typename Series>
  double
  peak_time(const Series &series, const double dt)
  {
    std::size_t k = 0;
    for (std::size_t i = 1; i < series.size(); ++i)
      if (series[i] > series[k])
        k = i;
    if (k == 0 || k + 1 >= series.size())
      return k * dt;
    const double a = series[k - 1], b = series[k], c = series[k + 1];
    const double shift = 0.5 * (a - c) / (a - 2. * b + c);
    return (k + shift) * dt;
  }

  /** Faces of a box model: the base (z_min) fixed, the other five free. */
  inline std::array<FaceCondition, 6>
  base_fixed_faces()
  {
    return {{FaceCondition::free,
             FaceCondition::free,
             FaceCondition::free,
             FaceCondition::free,
             FaceCondition::fixed,
             FaceCondition::free}};
  }

  /** The points (x, y, z) of every combination of the given coordinates. */
  inline std::vector<Point3>
  grid_points(const std::initializer_list<double> xs,
              const std::initializer_list<double> ys,
              const std::initializer_list<double> zs)
  {
    std::vector<Point3> points;
    for (const double x : xs)
      for (const double y : ys)
        for (const double z : zs)
          points.push_back({{x, y, z}});
    return points;
  }
} // namespace interlock::fem::test

#endif
