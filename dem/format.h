#ifndef interlock_dem_format_h
#define interlock_dem_format_h

#include <cstdio>
#include <exception>
#include <string>

namespace interlock::dem
{
  /** A number as a user reads it in a message or summary: printf @p format, by default three
   * significant digits. */
  inline std::string fmt(const double x, const char *format = "%.3g")
  {
    char buffer[48];
    std::snprintf(buffer, sizeof(buffer), format, x);
    return buffer;
  }

  /**
   * The part of an exception a user needs: for a deal.II exception the "Additional
   * information" text (without the stack trace), else what(), trimmed.
   */
  inline std::string user_message(const std::exception &e)
  {
    std::string       text   = e.what();
    const std::string marker = "Additional information:";
    if (const auto pos = text.find(marker); pos != std::string::npos)
    {
      text = text.substr(pos + marker.size());
      if (const auto stack = text.find("Stacktrace:"); stack != std::string::npos)
        text = text.substr(0, stack);
    }
    const auto first = text.find_first_not_of(" \n\t");
    const auto last  = text.find_last_not_of(" \n\t-");
    return first == std::string::npos ? text : text.substr(first, last - first + 1);
  }
} // namespace interlock::dem

#endif
