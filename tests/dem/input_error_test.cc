// Sphere sources (CSV, lattice, random placement) and the errors a user can trigger in the
// engine: each must throw with a message that names the cause.

#include "test_helpers.h"

#include <dem/granular_box.h>
#include <dem/particle_io.h>

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace interlock::dem;
using namespace interlock::dem::testing;

namespace
{
  std::string write_file(const std::string &name, const std::string &text)
  {
    const auto path = std::filesystem::temp_directory_path() / ("interlock_test_" + name);
    std::ofstream(path) << text;
    return path.string();
  }

  /** The message of the exception @p f throws ("" if none), with deal.II's line wrapping
   * undone (runs of white space become one space). */
  template <typename F>
  std::string message_of(F &&f)
  {
    try
    {
      f();
    }
    catch (const std::exception &e)
    {
      std::string out;
      for (const char c : std::string(e.what()))
        if (!std::isspace(static_cast<unsigned char>(c)))
          out += c;
        else if (!out.empty() && out.back() != ' ')
          out += ' ';
      return out;
    }
    return "";
  }
} // namespace

TEST(ParticleInput, ReadsCsvWithOptionalVelocities)
{
  const auto path = write_file("ok.csv", "# spheres\nradius,z,y,x,vz\n0.002,0.1,0.2,0.3,-1\n\n0.003,1,2,3,0\n");
  const auto s    = read_spheres_csv(path);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].position.x, 0.3);
  EXPECT_EQ(s[0].position.z, 0.1);
  EXPECT_EQ(s[0].radius, 0.002);
  EXPECT_EQ(s[0].velocity.z, 0.); // vz without vx, vy: velocities need all three columns
  const auto v = read_spheres_csv(write_file("v.csv", "x,y,z,radius,vx,vy,vz\n0,0,0,0.001,1,2,3\n"));
  EXPECT_EQ(v[0].velocity.y, 2.);
}

TEST(ParticleInput, WrittenSpheresReadBackBitwise)
{
  // Values with no short decimal form: 17 digits must bring each double back exactly.
  std::vector<SphereSeed> spheres = random_spheres({{0., 0., 0.}, {0.1, 0.1, 0.1}}, 50, 0.002, 0.005, 7);
  for (std::size_t i = 0; i < spheres.size(); ++i)
    spheres[i].velocity = {std::sqrt(2.) * i, -1. / 3., 1e-300 * i};
  const auto path = std::filesystem::temp_directory_path() / "interlock_test_written.csv";
  write_spheres_csv(path.string(), spheres, "a test packing");
  const std::vector<SphereSeed> back = read_spheres_csv(path.string());
  ASSERT_EQ(back.size(), spheres.size());
  for (std::size_t i = 0; i < spheres.size(); ++i)
  {
    for (int d = 0; d < 3; ++d)
    {
      EXPECT_EQ(back[i].position[d], spheres[i].position[d]);
      EXPECT_EQ(back[i].velocity[d], spheres[i].velocity[d]);
    }
    EXPECT_EQ(back[i].radius, spheres[i].radius);
  }
  EXPECT_NE(message_of([&] { write_spheres_csv("/nonexistent/dir/s.csv", spheres, ""); }).find("Cannot write the sphere file"),
            std::string::npos);
}

TEST(ParticleInput, CsvErrorsNameFileLineAndColumn)
{
  EXPECT_NE(message_of([] { read_spheres_csv("/nonexistent/spheres.csv"); }).find("Cannot open"), std::string::npos);
  const auto no_radius = write_file("nr.csv", "x,y,z\n0,0,0\n");
  EXPECT_NE(message_of([&] { read_spheres_csv(no_radius); }).find("no column 'radius'"), std::string::npos);
  const auto bad = write_file("bad.csv", "x,y,z,radius\n0,0,0,0.001\n0,abc,0,0.001\n");
  const auto msg = message_of([&] { read_spheres_csv(bad); });
  EXPECT_NE(msg.find("line 3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'abc'"), std::string::npos) << msg;
  const auto neg = write_file("neg.csv", "x,y,z,radius\n0,0,0,-0.001\n");
  EXPECT_NE(message_of([&] { read_spheres_csv(neg); }).find("is not > 0"), std::string::npos);
}

TEST(ParticleInput, LatticeAndRandomPlacement)
{
  // The benchmark lattice: 28 x 28 x 47 = 36,848 spheres.
  const auto lattice = lattice_spheres({{0.0022, 0.0022, 0.0022}, {0.1196, 0.1196, 0.1994}}, 0.002, 0.0042);
  EXPECT_EQ(lattice.size(), 36848u);

  const Box  region{{0., 0., 0.}, {0.05, 0.05, 0.05}};
  const auto spheres = random_spheres(region, 500, 0.001, 0.003, 42);
  ASSERT_EQ(spheres.size(), 500u);
  double min_gap = 1.;
  for (std::size_t i = 0; i < spheres.size(); ++i)
  {
    EXPECT_GE(spheres[i].radius, 0.001);
    EXPECT_LE(spheres[i].radius, 0.003);
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_GE(spheres[i].position[k] - spheres[i].radius, 0.);
      EXPECT_LE(spheres[i].position[k] + spheres[i].radius, 0.05);
    }
    for (std::size_t j = i + 1; j < spheres.size(); ++j)
      min_gap = std::min(min_gap, norm(spheres[i].position - spheres[j].position) - spheres[i].radius - spheres[j].radius);
  }
  EXPECT_GE(min_gap, 0.);
  EXPECT_EQ(random_spheres(region, 500, 0.001, 0.003, 42)[17].position.x, spheres[17].position.x); // fixed seed
  EXPECT_NE(message_of([&] { random_spheres(region, 100000, 0.003, 0.003, 1); }).find("do not fit"), std::string::npos);
}

TEST(EngineErrors, TimeStepAboveCriticalIsRefusedWithTheCriticalValue)
{
  const double R = 0.002, density = 2100., k = 4.82e5;
  auto         model = ContactModel::linear(linear_spring(k, k / 2, 0.5), linear_spring(k, k / 2, 0.5));
  SimulationSettings s;
  s.time_step = 1e-4; // ~10x the critical step
  Simulation sim(model, s);
  sim.spheres().add(0, {0., 0., 0.}, R, density);
  const std::string msg = message_of([&] { sim.setup(); });
  std::printf("%s\n", msg.c_str());
  EXPECT_NE(msg.find("Simulation/Time step"), std::string::npos);
  EXPECT_NE(msg.find("critical step"), std::string::npos);
  // The printed critical step is sqrt(I/(k_t r^2)) = sqrt(0.4 m / k_t) here.
  char expected[32];
  std::snprintf(expected, sizeof(expected), "%.3g", std::sqrt(0.4 * sphere_mass(R, density) / (k / 2)));
  EXPECT_NE(msg.find(expected), std::string::npos) << expected;
}

TEST(EngineErrors, HeavyInitialOverlapAndBadSpheresAreRefused)
{
  auto model = ContactModel::linear(linear_spring(1e5, 5e4, 0.5), linear_spring(1e5, 5e4, 0.5));
  {
    Simulation sim(model, settings(1e-6));
    sim.spheres().add(0, {0., 0., 0.}, 0.002, 2000.);
    sim.spheres().add(1, {0.003, 0., 0.}, 0.002, 2000.); // 50 % overlap
    const std::string msg = message_of([&] { sim.setup(); });
    EXPECT_NE(msg.find("overlap heavily"), std::string::npos) << msg;
  }
  {
    Simulation sim(model, settings(1e-6));
    sim.spheres().add(0, {0., 0., 0.}, -0.002, 2000.);
    EXPECT_NE(message_of([&] { sim.setup(); }).find("non-positive radius"), std::string::npos);
  }
  {
    Simulation sim(model, settings(1e-6));
    sim.spheres().add(0, {0., 0., 0.}, 0.002, 0.);
    EXPECT_NE(message_of([&] { sim.setup(); }).find("Particles/Density"), std::string::npos);
  }
}

TEST(EngineErrors, NonFiniteStateStopsWithStepAndSphere)
{
  auto       model = ContactModel::linear(linear_spring(1e5, 5e4, 0.5), linear_spring(1e5, 5e4, 0.5));
  Simulation sim(model, settings(1e-6, {0., 0., -9.81}));
  sim.spheres().add(0, {0., 0., 0.1}, 0.002, 2000.);
  sim.spheres().add(7, {0.01, 0., 0.1}, 0.002, 2000.);
  sim.setup();
  sim.run_steps(10);
  sim.spheres().velocity[1].x = std::nan(""); // sphere with global id 7
  const std::string msg = message_of([&] { sim.run_steps(10); });
  std::printf("%s\n", msg.c_str());
  EXPECT_NE(msg.find("Non-finite"), std::string::npos);
  EXPECT_NE(msg.find("sphere 7"), std::string::npos);
  EXPECT_NE(msg.find("at step 1"), std::string::npos) << msg;
}

TEST(EngineErrors, SphereOutsideTheWallsIsRefused)
{
  GranularBoxParameters p;
  p.particles.source   = "csv";
  p.particles.csv_file = write_file("outside.csv", "x,y,z,radius\n0.05,0.05,0.05,0.002\n0.5,0.05,0.05,0.002\n");
  p.walls.box          = {{0., 0., 0.}, {0.1, 0.1, 0.1}};
  const std::string msg = message_of([&] { build_granular_box(p, ""); });
  EXPECT_NE(msg.find("outside Walls/Box"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Sphere 1"), std::string::npos) << msg;
}
