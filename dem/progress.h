#ifndef interlock_dem_progress_h
#define interlock_dem_progress_h

#include <chrono>
#include <cstdint>
#include <functional>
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

  /**
   * Progress of a phase that runs until a state is reached rather than for a number of steps
   * (a deposit settling until at rest, a platen travelling to a porosity): a plain line every
   * @p interval seconds of wall time, "<label>: <phase>: ...", with the simulated time, the steps per second, the kinetic
   * energy against the rest threshold and, where it can be estimated, the wall time left.
   *
   * The wall clock is passed in, so that the estimate can be tested; due() tells the caller
   * when to compute the figures of a line (a kinetic energy is a pass over every grain).
   */
  class PhaseProgress
  {
  public:
    PhaseProgress(std::function<void(const std::string &)> out, const std::string &label,
                  double interval_seconds = 30.);
    /** Whether a line is due at @p wall_seconds (seconds on any one clock). */
    bool due(double wall_seconds) const;
    /**
     * Print the line of @p phase at simulated time @p time (s) after @p steps steps, with kinetic
     * energy @p e_kin (J) against the rest threshold @p e_rest. @p remaining: the simulated time
     * the phase still needs as far as its target tells (a platen's travel left over its speed, a
     * minimum time left), infinity where it cannot tell. A phase that ends @p at_rest (when e_kin
     * falls below e_rest) needs the larger of that and the time the energy's exponential decay
     * since the phase's last line takes to reach e_rest; while the energy does not fall, no ETA.
     */
    void report(double wall_seconds, const std::string &phase, double time, std::uint64_t steps, double e_kin,
                double e_rest, double remaining, bool at_rest);

  private:
    std::function<void(const std::string &)> out_;
    std::string                              label_;
    double                                   interval_;
    double                                   last_wall_ = 0.;
    // At the last line, for the rates over the interval since (a new phase starts afresh).
    std::string   last_phase_;
    double        last_time_  = 0.;
    double        last_e_kin_ = 0.;
    std::uint64_t last_steps_ = 0;
  };
} // namespace interlock::dem

#endif
