#include <dem/progress.h>

#include <dem/format.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <unistd.h>

namespace interlock::dem
{
  ProgressReporter::ProgressReporter(std::ostream &out, const std::uint64_t total, const bool enabled,
                                     const std::string &label)
    : out_(out)
    , total_(total)
    , enabled_(enabled)
    , terminal_(&out == &std::cout && isatty(STDOUT_FILENO))
    , label_(label)
    , start_(Clock::now())
    , last_(start_)
  {}

  double ProgressReporter::elapsed_seconds() const
  {
    return std::chrono::duration<double>(Clock::now() - start_).count();
  }

  void ProgressReporter::update(const std::uint64_t done)
  {
    if (!enabled_ || total_ == 0)
      return;
    const auto   now     = Clock::now();
    const double since   = std::chrono::duration<double>(now - last_).count();
    const int    decile  = static_cast<int>(10 * done / total_);
    const bool   due     = terminal_ ? since >= 1. : (decile > last_decile_ || since >= 30.);
    if (!due)
      return;
    last_               = now;
    last_decile_        = decile;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate    = elapsed > 0. ? done / elapsed : 0.;
    const double eta     = rate > 0. ? (total_ - done) / rate : 0.;
    char         line[160];
    std::snprintf(line, sizeof(line), "%s %5.1f %%  step %llu/%llu  %.0f steps/s  elapsed %.0f s  ETA %.0f s",
                  label_.c_str(), 100. * done / total_, static_cast<unsigned long long>(done),
                  static_cast<unsigned long long>(total_), rate, elapsed, eta);
    out_ << (terminal_ ? "\r" : "") << line << (terminal_ ? "" : "\n") << std::flush;
  }

  void ProgressReporter::finish()
  {
    if (!enabled_)
      return;
    char line[120];
    std::snprintf(line, sizeof(line), "%s done: %llu steps in %.1f s", label_.c_str(),
                  static_cast<unsigned long long>(total_), elapsed_seconds());
    out_ << (terminal_ ? "\r" : "") << line << "            \n" << std::flush;
  }

  PhaseProgress::PhaseProgress(std::function<void(const std::string &)> out, const std::string &label,
                               const double interval_seconds)
    : out_(std::move(out))
    , label_(label)
    , interval_(interval_seconds)
  {}

  bool PhaseProgress::due(const double wall_seconds) const
  {
    return out_ && wall_seconds - last_wall_ >= interval_;
  }

  void PhaseProgress::report(const double wall, const std::string &phase, const double time, const std::uint64_t steps,
                             const double e_kin, const double e_rest, double remaining, const bool at_rest)
  {
    if (!out_)
      return;
    // Rates over the interval since the last line of the same phase (and the same simulation).
    const bool   same       = phase == last_phase_ && time > last_time_ && steps > last_steps_;
    const double wall_span  = wall - last_wall_;
    const double steps_rate = same && wall_span > 0. ? (steps - last_steps_) / wall_span : 0.;
    if (at_rest && e_kin > e_rest)
    {
      if (same && e_kin < last_e_kin_)
      {
        // E = E_last exp(−k (t − t_last)): the time to come down to e_rest at that rate.
        const double k = std::log(last_e_kin_ / e_kin) / (time - last_time_);
        remaining      = std::max(remaining, std::log(e_kin / e_rest) / k);
      }
      else
        remaining = std::numeric_limits<double>::infinity();
    }
    std::string line = label_ + ": " + phase + ": t = " + fmt(time, "%.3f") + " s simulated";
    if (steps_rate > 0.)
      line += ", " + fmt(steps_rate, "%.0f") + " steps/s";
    line += ", kinetic energy " + fmt(e_kin, "%.3g") + " J (at rest below " + fmt(e_rest, "%.3g") + " J)";
    if (same && std::isfinite(remaining))
    {
      // Wall seconds per simulated second over the interval.
      const double eta = remaining * wall_span / (time - last_time_);
      line += ", ETA ~" + (eta < 120.    ? fmt(eta, "%.0f") + " s"
                           : eta < 7200. ? fmt(eta / 60., "%.1f") + " min"
                                         : fmt(eta / 3600., "%.1f") + " h");
    }
    out_(line);
    last_wall_  = wall;
    last_phase_ = phase;
    last_time_  = time;
    last_e_kin_ = e_kin;
    last_steps_ = steps;
  }
} // namespace interlock::dem
