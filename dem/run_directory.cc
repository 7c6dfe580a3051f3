#include <dem/run_directory.h>

#include <deal.II/base/exceptions.h>

#include <filesystem>
#include <fstream>

namespace interlock::dem
{
  namespace fs = std::filesystem;

  void start_run_directory(const std::string &directory, const std::vector<std::string> &results,
                           const std::string &used_parameters)
  {
    fs::create_directories(directory);
    fs::remove(fs::path(directory) / "FAILED.txt");
    fs::remove(fs::path(directory) / "summary.txt");
    for (const std::string &f : results)
      fs::remove(fs::path(directory) / f);
    std::ofstream out(fs::path(directory) / "used_parameters.prm");
    AssertThrow(out, dealii::ExcMessage("Cannot write into '" + directory +
                                        "': check Simulation/Output directory (it must be writable)."));
    out << used_parameters;
  }

  void mark_run_failed(const std::string &directory, const std::vector<std::string> &results,
                       const std::string &scenario, const std::string &reason)
  {
    fs::remove(fs::path(directory) / "summary.txt");
    for (const std::string &f : results)
      fs::remove(fs::path(directory) / f);
    std::ofstream failed(fs::path(directory) / "FAILED.txt");
    failed << "The " << scenario << " failed; nothing here is a result.\n" << reason << '\n';
  }
} // namespace interlock::dem
