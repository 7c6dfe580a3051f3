// Timing driver for bench/dense_box.sh: builds the granular-box system of a .prm, runs the
// settling steps, then times the measured steps and prints ns per particle-step. Not a test.
//
//   dense_box_bench FILE.prm [settle_steps=20000] [timed_steps=10000] [fixed|adaptive]
//
// The last argument overrides the file's Simulation/Adaptive Verlet skin.

#include <dem/granular_box.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <valgrind/callgrind.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>

int main(int argc, char **argv)
{
  try
  {
    dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
    if (argc < 2)
    {
      std::cerr << "usage: dense_box_bench FILE.prm [settle_steps] [timed_steps] [fixed|adaptive]\n";
      return 2;
    }
    const unsigned long settle = argc > 2 ? std::stoul(argv[2]) : 20000;
    const unsigned long timed  = argc > 3 ? std::stoul(argv[3]) : 10000;

    dealii::ParameterHandler prm;
    prm.declare_entry("Scenario", "granular box", dealii::Patterns::Anything());
    interlock::dem::GranularBoxParameters::declare(prm);
    prm.parse_input(argv[1], "", false, false);
    interlock::dem::GranularBoxParameters parameters;
    parameters.parse(prm);
    if (argc > 4)
    {
      const std::string skin = argv[4];
      if (skin != "fixed" && skin != "adaptive")
      {
        std::cerr << "dense_box_bench: the skin argument is '" << skin << "'; give fixed or adaptive\n";
        return 2;
      }
      parameters.simulation.adaptive_skin = skin == "adaptive";
    }

    const int threads = interlock::dem::set_threads(parameters.simulation.threads);
    auto sim = interlock::dem::build_granular_box(parameters, std::filesystem::path(argv[1]).parent_path());
    sim->setup();
    sim->run_steps(settle);
    const interlock::dem::StageTimes before = sim->stage_times();
    const auto start = std::chrono::steady_clock::now();
    // Under `valgrind --tool=callgrind --instr-atstart=no` only the timed steps are counted
    // (instruction counts are repeatable where wall time on this machine is not).
    CALLGRIND_START_INSTRUMENTATION;
    sim->run_steps(timed);
    CALLGRIND_STOP_INSTRUMENTATION;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double n = static_cast<double>(sim->spheres().size());
    // The timed steps' wall time by stage of the time loop, in ns per particle-step: which stage
    // loses the speed-up from 1 to 2 threads.
    const interlock::dem::StageTimes &after = sim->stage_times();
    auto ns = [&](const double end, const double begin) { return 1e9 * (end - begin) / (n * timed); };

    // Memory: resident set after the run (Linux), and what the arrays hold.
    long rss_kb = 0;
    std::ifstream status("/proc/self/status");
    for (std::string line; std::getline(status, line);)
      if (line.rfind("VmRSS:", 0) == 0)
        rss_kb = std::stol(line.substr(6));

    std::cout << "spheres " << sim->spheres().size() << " threads " << threads << " timed_steps " << timed
              << " seconds " << seconds << " ns_per_particle_step " << 1e9 * seconds / (n * timed)
              << " rebuilds " << sim->n_neighbor_rebuilds() << " pairs " << sim->n_candidate_pairs()
              << " contacts " << sim->contacts().size()
              << " bytes_per_sphere_arrays " << sim->memory_consumption() / n
              << " bytes_per_sphere_rss " << 1024. * rss_kb / n
              << " kinetic_J " << sim->energies().kinetic()
              << " ns_pairs " << ns(after.pairs, before.pairs) << " ns_spheres " << ns(after.spheres, before.spheres)
              << " ns_rebuilds " << ns(after.rebuilds, before.rebuilds)
              << " ns_other " << ns(after.other(), before.other()) << '\n';
  }
  catch (const std::exception &e)
  {
    std::cerr << "dense_box_bench: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
