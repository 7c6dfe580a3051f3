#ifndef interlock_dem_shape_text_fields_h
#define interlock_dem_shape_text_fields_h

#include <cmath>
#include <cstdlib>
#include <string>

// Field helpers of the plain-text readers in dem/shape/ (templates, gradings).
namespace interlock::dem::text_fields
{
  /** @p s without leading and trailing blanks, tabs and carriage returns. */
  inline std::string trim(const std::string &s)
  {
    const std::size_t a = s.find_first_not_of(" \t\r");
    if (a == std::string::npos)
      return "";
    const std::size_t b = s.find_last_not_of(" \t\r");
    return s.substr(a, b - a + 1);
  }

  /** Whether @p token (blanks around allowed) is one finite number, stored in @p value. */
  inline bool parse_double(const std::string &token, double &value)
  {
    const std::string t = trim(token);
    if (t.empty())
      return false;
    char *end = nullptr;
    value     = std::strtod(t.c_str(), &end);
    return end != t.c_str() && *end == '\0' && std::isfinite(value);
  }
} // namespace interlock::dem::text_fields

#endif
