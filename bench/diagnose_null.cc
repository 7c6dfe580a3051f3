// How often does the model-data loop call a discrepancy real when there is none? Not a speed
// benchmark but a measurement too long for a test: draws of synthetic data made with the
// baseline model itself (examples/diagnose/model.prm; four replicate specimens per condition,
// as tests/dem/diagnose_test.cc makes them, each draw on specimens of its own and its own
// noise), each compared by the loop against its realisations (three in the model). The loop's
// significance is set out of reach, so that it only compares and fits nothing. Prints each
// draw's RMS error (in scatters) and the share of draws above the loop's threshold
// (Diagnose/Significance of the model file).
//
//   diagnose_null_bench WORK_DIR [draws=10] [first specimen seed=201] [fixed|adaptive] [realisations]
//                       [same|new] [replicates=4]
//
// The fourth argument sets Simulation/Adaptive Verlet skin of the model (default fixed, as the
// model file has it), the fifth Diagnose/Specimen realisations (default the model file's).
// The sixth: 'same' (default) compares every draw with the same realisations (seeds 1, 2, ...,
// prepared once in WORK_DIR/specimens), as one user with one model would; 'new' gives each draw
// realisations of its own too (seeds 1 + 10 k, ...), which samples the scatter of the loop's
// own mean and scatter estimate as well. The seventh: replicate specimens per condition (draw k
// takes specimens first + n k, ...).

#include <dem/diagnose.h>

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <vector>

using namespace interlock::dem;
namespace fs = std::filesystem;

int main(int argc, char **argv)
{
  if (argc < 2)
  {
    std::cerr << "usage: diagnose_null_bench WORK_DIR [draws=10] [first specimen seed=201] [fixed|adaptive] "
                 "[realisations] [same|new] [replicates=4]\n";
    return 2;
  }
  const std::string  work  = fs::absolute(argv[1]).string();
  const int          draws = argc > 2 ? std::atoi(argv[2]) : 10;
  const unsigned int first = argc > 3 ? static_cast<unsigned int>(std::atoi(argv[3])) : 201;
  const std::string  skin  = argc > 4 ? argv[4] : "fixed";
  const bool         fresh = argc > 6 && std::string(argv[6]) == "new";
  const int          reps  = argc > 7 ? std::atoi(argv[7]) : 4;
  const std::string  root  = INTERLOCK_SOURCE_DIR;
  if (reps < 1)
  {
    std::cerr << "diagnose_null_bench: the replicates argument is '" << argv[7] << "'; give a whole number >= 1\n";
    return 2;
  }
  if (skin != "fixed" && skin != "adaptive")
  {
    std::cerr << "diagnose_null_bench: the skin argument is '" << skin << "'; give fixed or adaptive\n";
    return 2;
  }
  try
  {
    auto prm = std::make_unique<dealii::ParameterHandler>();
    declare_diagnose_model(*prm);
    prm->parse_input(root + "/examples/diagnose/model.prm", "", false, false);
    prm->enter_subsection("Simulation");
    prm->set("Adaptive Verlet skin", skin == "adaptive");
    prm->leave_subsection();
    prm->enter_subsection("Diagnose");
    const double threshold = prm->get_double("Significance");
    prm->set("Specimen directory", work + "/specimens");
    prm->set("Significance", "1e9"); // compare only
    if (argc > 5)
      prm->set("Specimen realisations", std::string(argv[5]));
    prm->leave_subsection();

    std::vector<double> errors;
    std::ofstream       csv(work + "/null.csv");
    csv << "draw,first_specimen_seed,replicates,noise_seed,loop_first_seed,rms_error_scatters\n";
    for (int k = 0; k < draws; ++k)
    {
      SyntheticDataParameters sp;
      sp.replicates         = static_cast<unsigned int>(reps);
      sp.specimen_seed      = first + sp.replicates * static_cast<unsigned int>(k);
      sp.noise_seed         = 1000 + static_cast<unsigned int>(k);
      sp.specimen_directory = work + "/specimens";
      if (fresh)
      {
        prm->enter_subsection("Specimen");
        prm->set("Seed", std::to_string(1 + 10 * k));
        prm->leave_subsection();
      }
      const std::string dir = work + "/draw_" + std::to_string(k);
      fs::remove_all(dir);
      std::ostringstream    quiet;
      const MeasuredDataSet data =
        write_synthetic_data_set(*prm, sp, root + "/examples/diagnose", dir + "/data", quiet);
      const DiagnoseReport  r    = diagnose(data, *prm, root + "/examples/diagnose", dir + "/report", quiet);
      errors.push_back(r.overall_error);
      csv << k << ',' << sp.specimen_seed << ',' << sp.replicates << ',' << sp.noise_seed << ','
          << (fresh ? 1 + 10 * k : 1) << ','
          << r.overall_error << std::endl;
      std::printf("draw %d (specimens %u-%u): RMS error %.3f scatters\n", k, sp.specimen_seed,
                  sp.specimen_seed + sp.replicates - 1, r.overall_error);
      std::fflush(stdout);
    }
    std::vector<double> sorted = errors;
    std::sort(sorted.begin(), sorted.end());
    const auto above = std::count_if(errors.begin(), errors.end(), [&](const double e) { return e > threshold; });
    std::printf("RESULT draws %d above_%.2f %ld share %.2f median %.3f max %.3f\n", draws, threshold,
                static_cast<long>(above), static_cast<double>(above) / draws, sorted[sorted.size() / 2],
                sorted.back());
  }
  catch (const std::exception &e)
  {
    std::cerr << "diagnose_null_bench: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
