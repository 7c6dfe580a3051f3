// The `interlock` executable: parse the command line and the .prm file, dispatch to a scenario
// (a library function), report. No scenario logic lives here.

#include <coupling/coupled_scenario.h>
#include <coupling/coupling_info.h>
#include <dem/diagnose.h>
#include <dem/direct_shear.h>
#include <dem/format.h>
#include <dem/geogrid_tensile.h>
#include <dem/granular_box.h>
#include <dem/parameters.h>
#include <dem/specimen_scenario.h>
#include <fem/huge_pages.h>
#include <fem/track_foundation.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace
{
  const char *usage = "Usage: interlock FILE.prm           run the scenario in FILE.prm\n"
                      "       interlock --check FILE.prm   validate FILE.prm without running\n"
                      "       interlock [--check] FILE.prm --set SUBSECTION/ENTRY=VALUE ...\n"
                      "                                    the same with entries of FILE.prm overridden,\n"
                      "                                    e.g. --set 'Specimen/Seed=2'\n"
                      "       interlock diagnose DATA_SET MODEL.prm [--output DIR]\n"
                      "                                    the model-data loop: compare the direct shear model\n"
                      "                                    with measured data, name the missing mechanism\n"
                      "       interlock --print-parameters print every entry with default and documentation\n"
                      "       interlock --version          versions of Interlock and its libraries\n";

  void declare_all(dealii::ParameterHandler &prm)
  {
    prm.declare_entry("Scenario", "granular box",
                      dealii::Patterns::Selection("granular box|specimen|geogrid tensile|direct shear|track foundation|coupled"),
                      "What to run. 'granular box': spheres in a box of walls (pour, settle, "
                      "compress), the DEM example. 'specimen': capping grains as clumps from a "
                      "grading, deposited and compacted to a target porosity, saved for later "
                      "tests (subsection Specimen). 'geogrid tensile': a wide-width tensile test of a "
                      "geogrid strip of bonded spheres, optionally calibrating the bond law to "
                      "data-sheet values (subsections Geogrid, Bond, Tensile test). 'direct shear': the "
                      "large-scale direct shear test of the seed study, unreinforced and with "
                      "geogrids, on one specimen (subsections Direct shear, Specimen, Geogrid, Bond). "
                      "'track foundation': the FE-only layered "
                      "track foundation under a sleeper load (subsection Track foundation; runs "
                      "on any number of MPI ranks). 'coupled': a DEM zone inside a layered FE "
                      "continuum, exchanging boundary forces and displacements every FE step "
                      "(subsection Coupled; the FE runs on any number of MPI ranks, the DEM on rank 0).");
    interlock::dem::GranularBoxParameters::declare(prm);
    interlock::dem::SpecimenInputParameters::declare(prm); // shares Simulation and Contact
    interlock::dem::GeogridInputParameters::declare(prm);
    interlock::dem::BondInputParameters::declare(prm);
    interlock::dem::TensileTestParameters::declare(prm);
    interlock::dem::DirectShearParameters::declare(prm);
    interlock::fem::TrackFoundationParameters::declare(prm);
    interlock::coupling::CoupledParameters::declare(prm);
    interlock::dem::DiagnoseParameters::declare(prm);
  }

  /** `interlock diagnose DATA_SET MODEL.prm [--output DIR]`: the model–data loop. */
  int run_diagnose(dealii::ParameterHandler &prm, const std::vector<std::string> &args);


  /** Parse @p file; throws std::runtime_error with a message that names the file and line. */
  void parse(dealii::ParameterHandler &prm, const std::string &file)
  {
    if (!std::filesystem::exists(file))
      throw std::runtime_error("Input file '" + file + "' does not exist.");
    try
    {
      prm.parse_input(file, "", /*skip_undefined=*/false, /*assert_mandatory_entries_are_found=*/false);
    }
    catch (const std::exception &e)
    {
      throw std::runtime_error("Input file '" + file + "': " + interlock::dem::user_message(e) +
                               "\n(`interlock --print-parameters` lists every valid entry.)");
    }
  }
  /**
   * The `--set SUBSECTION/ENTRY=VALUE` overrides, applied after the file in the order given. Each
   * is parsed as the .prm lines it stands for, so an unknown entry or a value off its pattern is
   * refused as it would be in the file; used_parameters.prm records the overridden values.
   */
  void apply_overrides(dealii::ParameterHandler &prm, const std::vector<std::string> &overrides)
  {
    auto trim = [](const std::string &t) {
      const std::size_t b = t.find_first_not_of(" \t"), e = t.find_last_not_of(" \t");
      return b == std::string::npos ? std::string() : t.substr(b, e - b + 1);
    };
    for (const std::string &o : overrides)
    {
      const std::size_t eq = o.find('=');
      std::vector<std::string> path;
      if (eq != std::string::npos)
        for (std::size_t b = 0;;)
        {
          const std::size_t slash = o.find('/', b);
          path.push_back(trim(o.substr(b, std::min(slash, eq) - b)));
          if (slash >= eq)
            break;
          b = slash + 1;
        }
      const bool well_formed = eq != std::string::npos && o.find('\n') == std::string::npos &&
                               std::none_of(path.begin(), path.end(), [](const std::string &p) { return p.empty(); });
      if (!well_formed)
        throw std::runtime_error("--set '" + o + "': give SUBSECTION/ENTRY=VALUE on one line, e.g. --set "
                                 "'Specimen/Seed=2' (top-level entries without a subsection: --set 'Scenario=...').");
      std::string text;
      for (std::size_t k = 0; k + 1 < path.size(); ++k)
        text += "subsection " + path[k] + "\n";
      text += "set " + path.back() + " = " + trim(o.substr(eq + 1)) + "\n";
      for (std::size_t k = 0; k + 1 < path.size(); ++k)
        text += "end\n";
      try
      {
        prm.parse_input_from_string(text, "", /*skip_undefined=*/false);
      }
      catch (const std::exception &e)
      {
        // Without deal.II's "Line <n> of file <input string>:", which points at no file.
        std::string message = interlock::dem::user_message(e);
        if (const std::size_t at = message.find("of file <input string"); at != std::string::npos)
          if (const std::size_t end = message.find(':', at); end != std::string::npos)
            message = dealii::Utilities::trim(message.substr(end + 1));
        throw std::runtime_error("--set '" + o + "': " + message +
                                 "\n(`interlock --print-parameters` lists every valid entry.)");
      }
    }
  }
} // namespace

int main(int argc, char **argv)
{
  interlock::fem::use_huge_pages(argv);
  try
  {
    dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);

    const std::string first = argc > 1 ? argv[1] : "";
    if (argc < 2 || first == "--help" || first == "-h")
    {
      std::cout << usage;
      return argc < 2 ? 2 : 0;
    }
    if (first == "--version")
    {
      std::cout << "interlock 0.1.0\n" << interlock::coupling::describe_build()
                << "  heap      " << interlock::fem::heap_pages() << '\n';
      return 0;
    }

    dealii::ParameterHandler prm;
    declare_all(prm);
    if (first == "--print-parameters")
    {
      prm.print_parameters(std::cout, dealii::ParameterHandler::PRM);
      return 0;
    }

    if (first == "diagnose")
      return run_diagnose(prm, std::vector<std::string>(argv + 2, argv + argc));

    const bool        check_only = (first == "--check");
    const int         file_arg   = check_only ? 2 : 1;
    const std::string file       = argc > file_arg ? argv[file_arg] : "";
    if (file.empty() || file[0] == '-')
    {
      std::cerr << "interlock: unknown option or missing file '" << file << "'.\n" << usage;
      return 2;
    }
    std::vector<std::string> overrides;
    for (int a = file_arg + 1; a < argc; ++a)
      if (std::string(argv[a]) == "--set" && a + 1 < argc)
        overrides.emplace_back(argv[++a]);
      else if (std::string(argv[a]) == "--set")
      {
        std::cerr << "interlock: --set needs SUBSECTION/ENTRY=VALUE after it, e.g. --set 'Specimen/Seed=2'.\n";
        return 2;
      }
      else
      {
        std::cerr << "interlock: unexpected argument '" << argv[a] << "' after the input file (only --set "
                  << "SUBSECTION/ENTRY=VALUE may follow it).\n" << usage;
        return 2;
      }
    parse(prm, file);
    apply_overrides(prm, overrides);
    if (prm.get("Scenario") == "track foundation")
    {
      interlock::fem::TrackFoundationParameters parameters;
      parameters.parse(prm);
      if (check_only)
      {
        if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
          std::cout << "interlock: " << file << " is valid (track foundation).\n";
        return 0;
      }
      std::ostringstream used;
      prm.print_parameters(used, dealii::ParameterHandler::PRM);
      interlock::fem::run_track_foundation(parameters, MPI_COMM_WORLD, used.str(), std::cout);
      return 0;
    }

    if (prm.get("Scenario") == "coupled")
    {
      interlock::coupling::CoupledParameters parameters;
      parameters.parse(prm);
      parameters.input_directory = std::filesystem::path(file).parent_path().string();
      if (check_only)
      {
        if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
          std::cout << "interlock: " << file << " is valid (coupled).\n";
        return 0;
      }
      std::ostringstream used;
      prm.print_parameters(used, dealii::ParameterHandler::PRM);
      interlock::coupling::run_coupled_scenario(parameters, MPI_COMM_WORLD, used.str(), std::cout);
      return 0;
    }

    AssertThrow(dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) == 1,
                dealii::ExcMessage("The DEM scenarios run on one MPI rank (threads: "
                                   "Simulation/Threads); start it without mpirun."));
    if (prm.get("Scenario") == "specimen")
    {
      interlock::dem::SpecimenScenarioParameters parameters;
      parameters.simulation.parse(prm);
      parameters.contact.parse(prm);
      parameters.specimen.parse(prm);
      if (check_only)
      {
        std::cout << "interlock: " << file << " is valid (specimen; the grading and templates are read "
                  << "when it runs).\n";
        return 0;
      }
      std::ostringstream used;
      prm.print_parameters(used, dealii::ParameterHandler::PRM);
      interlock::dem::run_specimen_scenario(parameters, std::filesystem::path(file).parent_path().string(),
                                            used.str(), std::cout);
      return 0;
    }
    if (prm.get("Scenario") == "direct shear")
    {
      interlock::dem::DirectShearScenarioParameters parameters;
      parameters.parse(prm);
      if (check_only)
      {
        std::cout << "interlock: " << file << " is valid (direct shear, " << parameters.shear.configurations.size()
                  << " configuration(s) x " << parameters.shear.normal_stresses.size()
                  << " normal stress(es); the specimen is read or prepared when it runs).\n";
        return 0;
      }
      std::ostringstream used;
      prm.print_parameters(used, dealii::ParameterHandler::PRM);
      interlock::dem::run_direct_shear_scenario(parameters, std::filesystem::path(file).parent_path().string(),
                                                used.str(), std::cout);
      return 0;
    }
    if (prm.get("Scenario") == "geogrid tensile")
    {
      interlock::dem::GeogridTensileParameters parameters;
      parameters.parse(prm);
      if (check_only)
      {
        std::cout << "interlock: " << file << " is valid (geogrid tensile, " << parameters.geogrid.geometry().name
                  << ").\n";
        return 0;
      }
      std::ostringstream used;
      prm.print_parameters(used, dealii::ParameterHandler::PRM);
      interlock::dem::run_geogrid_tensile_scenario(parameters, used.str(), std::cout);
      return 0;
    }
    interlock::dem::GranularBoxParameters parameters;
    parameters.parse(prm);
    const std::string input_dir = std::filesystem::path(file).parent_path().string();

    if (check_only)
    {
      // Build and set up the system too: that runs every check a real run does before it
      // writes anything (time step, overlaps, spheres outside the walls).
      auto sim = interlock::dem::build_granular_box(parameters, input_dir);
      sim->setup();
      std::cout << "interlock: " << file << " is valid (" << sim->spheres().size()
                << " spheres, critical time step " << sim->critical_time_step() << " s).\n";
      return 0;
    }

    std::ostringstream used;
    prm.print_parameters(used, dealii::ParameterHandler::PRM);
    interlock::dem::run_granular_box(parameters, input_dir, used.str(), std::cout);
  }
  catch (const std::exception &e)
  {
    std::cerr << "\ninterlock: error: " << interlock::dem::user_message(e) << std::endl;
    return 1;
  }
  catch (...)
  {
    std::cerr << "\ninterlock: unknown error." << std::endl;
    return 1;
  }
  return 0;
}

namespace
{
  int run_diagnose(dealii::ParameterHandler &prm, const std::vector<std::string> &args)
  {
    namespace fs = std::filesystem;
    std::vector<std::string> positional;
    std::string              output;
    for (std::size_t k = 0; k < args.size(); ++k)
      if (args[k] == "--output" && k + 1 < args.size())
        output = args[++k];
      else if (!args[k].empty() && args[k][0] == '-')
        throw std::runtime_error("interlock diagnose: unknown option '" + args[k] + "'.\n" + usage);
      else
        positional.push_back(args[k]);
    if (positional.size() != 2)
      throw std::runtime_error(std::string("interlock diagnose needs a data set folder and a model file.\n") + usage);
    const std::string data_dir = positional[0], model_file = positional[1];
    AssertThrow(dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) == 1,
                dealii::ExcMessage("interlock diagnose runs on one MPI rank (it runs simulations on threads: "
                                   "Diagnose/Parallel runs); start it without mpirun."));
    parse(prm, model_file);
    AssertThrow(prm.get("Scenario") == "direct shear",
                dealii::ExcMessage("Model file '" + model_file + "': Scenario = " + prm.get("Scenario") +
                                   ", but the loop runs the direct shear model: set Scenario = direct shear "
                                   "(examples/diagnose/model.prm is one)."));
    const interlock::dem::MeasuredDataSet data = interlock::dem::read_measured_data(data_dir);
    if (output.empty())
      output = (fs::path("output") / ("diagnose_" + data.name)).string();
    std::cout << "interlock diagnose: " << data.tests.size() << " test(s) of '" << data.name << "', model "
              << model_file << ", output " << output << '\n';
    const interlock::dem::DiagnoseReport report =
      interlock::dem::diagnose(data, prm, fs::path(model_file).parent_path().string(), output, std::cout);
    const fs::path script = fs::path(INTERLOCK_SOURCE_DIR) / "examples" / "diagnose" / "plot_diagnose.py";
    if (fs::exists("/usr/bin/python3") && fs::exists(script) &&
        std::system(("/usr/bin/python3 -c 'import matplotlib' 2> /dev/null && /usr/bin/python3 '" + script.string() +
                     "' '" + output + "' > /dev/null").c_str()) == 0)
      std::cout << "interlock diagnose: plots overlay.png and candidates.png written\n";
    else
      std::cout << "interlock diagnose: no plots (needs /usr/bin/python3 with matplotlib: " << script.string() << ")\n";
    std::cout << "\n" << (report.named >= 0 ? "named cause: " + report.candidates[report.named].mechanism.name :
                          report.significant ? std::string("a real discrepancy, no candidate explains it") :
                                               std::string("no significant discrepancy"))
              << "  (" << report.report_file << ")\n";
    return 0;
  }
} // namespace
