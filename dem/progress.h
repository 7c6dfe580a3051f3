#ifndef interlock_dem_progress_h
#define interlock_dem_progress_h

#include <chrono>
#include <cstdint>
#include <ostream>
#include <string>

namespace interlock::dem
{
  /**
   * A progress line: percentage, steps per second and ETA. On a terminal it rewrites one line
   * about once a second; otherwise (logs, CI) it prints a plain line every ~10 % or 30 s.
   */
  class ProgressReporter
  {
  public:
    ProgressReporter(std::ostream &out, std::uint64_t total_steps, bool enabled, const std::string &label);
    /** Report that @p steps_done of the total are done. Cheap unless a line is due. */
    void update(std::uint64_t steps_done);
    /** Finish the line with the total wall time. */
    void finish();
    double elapsed_seconds() const;

  private:
    using Clock = std::chrono::steady_clock;
    std::ostream     &out_;
    std::uint64_t     total_;
    bool              enabled_;
    bool              terminal_;
    std::string       label_;
    Clock::time_point start_, last_;
    int               last_decile_ = -1;
  };
} // namespace interlock::dem

#endif
