#ifndef interlock_dem_format_h
#define interlock_dem_format_h

#include <cstdio>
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
} // namespace interlock::dem

#endif
