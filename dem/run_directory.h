#ifndef interlock_dem_run_directory_h
#define interlock_dem_run_directory_h

#include <string>
#include <vector>

namespace interlock::dem
{
  /**
   * Prepare a scenario's output @p directory: create it, remove what an earlier run left that
   * could pass for this run's result (FAILED.txt, summary.txt and @p results, names relative to
   * the directory) and write @p used_parameters to used_parameters.prm.
   */
  void start_run_directory(const std::string &directory, const std::vector<std::string> &results,
                           const std::string &used_parameters);

  /**
   * After a failure: remove @p results and summary.txt, so that nothing looks finished, and
   * write FAILED.txt saying that @p scenario failed and why (@p reason).
   */
  void mark_run_failed(const std::string &directory, const std::vector<std::string> &results,
                       const std::string &scenario, const std::string &reason);
} // namespace interlock::dem

#endif
