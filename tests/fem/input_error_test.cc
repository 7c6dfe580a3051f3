// Bad input to the FE scenario: each case sets one entry of `subsection Track foundation`
// to a value a run cannot use and expects a message that names the entry (the .prm path),
// as the user will see it. The declared defaults are a valid input; each case overrides
// one entry on top of them.

#include <fem/track_foundation.h>

#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <cctype>
#include <exception>
#include <string>

using namespace interlock::fem;

namespace
{
  // Parse the defaults plus @p override (text inside `subsection Track foundation`); return
  // the error message, or "" if the input was accepted.
  std::string
  error_for(const std::string &override)
  {
    dealii::ParameterHandler prm;
    TrackFoundationParameters::declare(prm);
    prm.parse_input_from_string("subsection Track foundation\n" + override + "\nend\n");
    TrackFoundationParameters parameters;
    try
      {
        parameters.parse(prm);
      }
    catch (const std::exception &e)
      {
        // deal.II wraps long messages over lines: compare with single spaces.
        std::string message;
        for (const char c : std::string(e.what()))
          if (!std::isspace(static_cast<unsigned char>(c)))
            message += c;
          else if (!message.empty() && message.back() != ' ')
            message += ' ';
        return message;
      }
    return "";
  }

  void
  expect_error(const std::string &override, const std::string &entry, const std::string &detail = "")
  {
    const std::string message = error_for(override);
    EXPECT_NE(message.find(entry), std::string::npos) << "input:\n" << override << "\nmessage:\n" << message;
    if (!detail.empty())
      {
        EXPECT_NE(message.find(detail), std::string::npos) << message;
      }
  }
} // namespace

TEST(InputErrors, DefaultsAreValid)
{
  EXPECT_EQ(error_for(""), "");
}

TEST(InputErrors, LayerThicknessMustBePositive)
{
  expect_error("subsection Layers\n set Thicknesses = 0.3, 0, 3\nend",
               "Track foundation/Layers/Thicknesses (layer 2, 'capping') = 0 m",
               "must be > 0");
  expect_error("subsection Layers\n set Thicknesses = -0.3, 0.15, 3\nend",
               "Track foundation/Layers/Thicknesses (layer 1, 'ballast') = -0.3 m");
}

TEST(InputErrors, PoissonsRatioMustLieInOpenInterval)
{
  expect_error("subsection Layers\n set Poisson's ratios = 0.3, 0.35, 0.5\nend",
               "Track foundation/Layers/Poisson's ratios (layer 3, 'subgrade') = 0.5",
               "(-1, 0.5)");
  expect_error("subsection Layers\n set Poisson's ratios = -1, 0.35, 0.4\nend",
               "Track foundation/Layers/Poisson's ratios (layer 1, 'ballast') = -1");
  expect_error("subsection Layers\n set Poisson's ratios = 0.3, 0.7, 0.4\nend",
               "Track foundation/Layers/Poisson's ratios (layer 2, 'capping') = 0.7");
}

TEST(InputErrors, YoungsModulusMustBePositive)
{
  expect_error("subsection Layers\n set Young's moduli = 200e6, 0, 30e6\nend",
               "Track foundation/Layers/Young's moduli (layer 2, 'capping') = 0 Pa");
  expect_error("subsection Layers\n set Young's moduli = 200e6, 80e6, -30e6\nend",
               "Track foundation/Layers/Young's moduli (layer 3, 'subgrade')");
}

TEST(InputErrors, OtherLayerEntries)
{
  expect_error("subsection Layers\n set Densities = 1700, 0, 1900\nend",
               "Track foundation/Layers/Densities (layer 2, 'capping')");
  expect_error("subsection Layers\n set Young's moduli = 200e6, 80e6\nend",
               "Track foundation/Layers/Young's moduli has 2 values but Layers/Names names 3 layers");
  expect_error("subsection Layers\n set Rayleigh beta = -1e-4\nend", "Track foundation/Layers/Rayleigh beta");
}

TEST(InputErrors, DemZoneOutsideTheMesh)
{
  // The default block is [0, 1]² × [−3.45, 0].
  expect_error("subsection Mesh\n set DEM zone = 0.2, 0.2, -0.5, 1.2, 0.8, -0.1\nend",
               "Track foundation/Mesh/DEM zone = 0.2, 0.2, -0.5, 1.2, 0.8, -0.1 lies (partly) outside the mesh");
  expect_error("subsection Mesh\n set DEM zone = 0.2, 0.2, -0.5, 0.8, 0.8, 0.3\nend",
               "Track foundation/Mesh/DEM zone", "outside the mesh");
  expect_error("subsection Mesh\n set DEM zone = 0.2, 0.2, -0.5, 0.1, 0.8, -0.1\nend",
               "Track foundation/Mesh/DEM zone", "is not a box");
  // Inside, open at the top: accepted.
  EXPECT_EQ(error_for("subsection Mesh\n set DEM zone = 0.2, 0.2, -0.5, 0.8, 0.8, 0\nend\n"
                      "subsection Load\n set Rectangle = 0.85, 1, 0, 0.1\nend"),
            "");
}

TEST(InputErrors, LoadFootprintOutsideTheSurface)
{
  // Past x_max, which is made absorbing (not a symmetry plane).
  expect_error("subsection Boundary conditions\n set X max = absorbing\nend\n"
               "subsection Load\n set Rectangle = 0.5, 1.5, 0, 0.1\nend",
               "Track foundation/Load/Rectangle: the load footprint",
               "outside the top surface");
  expect_error("subsection Load\n set Rectangle = 2, 3, 0, 0.1\nend", "Track foundation/Load/Rectangle");
  expect_error("subsection Boundary conditions\n set Y min = fixed\nend\n"
               "subsection Load\n set Footprint shape = circle\n set Circle = 0.5, 0, 0.15\nend",
               "Track foundation/Load/Circle");
  // Across a roller face (a symmetry plane): accepted, the mirror half is implied.
  EXPECT_EQ(error_for("subsection Load\n set Footprint shape = circle\n set Circle = 0, 0, 0.15\nend"), "");
  // Over the opening of a DEM pit.
  expect_error("subsection Mesh\n set DEM zone = 0.2, 0.2, -0.5, 0.8, 0.8, 0\nend\n"
               "subsection Load\n set Rectangle = 0, 0.3, 0, 0.3\nend",
               "Track foundation/Load/Rectangle", "DEM zone");
}

TEST(InputErrors, TimeStepTooLargeForTheLoadPeriod)
{
  // 5 Hz haversine: period 0.2 s, at most 0.2 / 20 = 0.01 s.
  expect_error("subsection Load\n set History = haversine\n set Frequency = 5\nend\n"
               "subsection Time\n set Time step = 0.02\nend",
               "Track foundation/Time/Time step = 0.02 s is too large for the load",
               "allows at most 0.01 s");
  expect_error("subsection Load\n set History = half-sine pulse\n set Pulse duration = 0.01\nend\n"
               "subsection Time\n set Time step = 1e-3\nend",
               "Track foundation/Time/Time step");
  EXPECT_EQ(error_for("subsection Load\n set History = haversine\n set Frequency = 5\nend\n"
                      "subsection Time\n set Time step = 0.01\nend"),
            "");
  expect_error("subsection Load\n set History = sine\n set Frequency = 0\nend", "Track foundation/Load/Frequency");
  expect_error("subsection Load\n set History = haversine pulse\n set Pulse duration = 0.01\nend\n"
               "subsection Time\n set Time step = 1e-3\nend",
               "Track foundation/Time/Time step");
  expect_error("subsection Load\n set History = haversine pulse\n set Pulse duration = 0\nend",
               "Track foundation/Load/Pulse duration");
}

TEST(InputErrors, OtherEntries)
{
  expect_error("subsection Output\n set Monitor points = deep: 0.5, 0.5, -10\nend",
               "Track foundation/Output/Monitor points: 'deep'", "outside the mesh");
  expect_error("subsection Output\n set Monitor points = deep 0.5, 0.5, -1\nend",
               "Track foundation/Output/Monitor points");
  expect_error("subsection Time\n set End time = 0\nend", "Track foundation/Time/End time");
  expect_error("subsection Mesh\n set X extent = 1, 0\nend", "Track foundation/Mesh/X extent");
  expect_error("subsection Time\n set Newmark gamma = 0.4\nend", "Track foundation/Time/Newmark beta");
  expect_error("subsection Mesh\n set Cell size = 0\nend", "Track foundation/Mesh/Cell size");
}
