#include <dem/progress.h>

#include <cstdio>
#include <iostream>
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
} // namespace interlock::dem
