#ifndef interlock_tests_dem_shape_shape_test_helpers_h
#define interlock_tests_dem_shape_shape_test_helpers_h

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <exception>
#include <fstream>
#include <string>

namespace interlock::dem::testing
{
  /** A file path in the test temporary folder, unique to this test program and @p name. */
  inline std::string temp_path(const std::string &name)
  {
    const auto *info = ::testing::UnitTest::GetInstance()->current_test_info();
    return ::testing::TempDir() + "interlock_shape_" + info->test_suite_name() + "_" + info->name() + "_" + name;
  }

  /** Write @p text to @p path (binary mode, so bytes are exact). */
  inline void write_file(const std::string &path, const std::string &text)
  {
    std::ofstream out(path, std::ios::binary);
    out << text;
  }

  inline std::string read_file(const std::string &path)
  {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }

  /**
   * The message of the exception @p f throws, or "" if it throws none, with every run of
   * whitespace collapsed to one space (deal.II wraps the text of ExcMessage at 80 columns).
   */
  template <typename F>
  std::string error_of(F &&f)
  {
    std::string what;
    try
    {
      f();
    }
    catch (const std::exception &e)
    {
      what = e.what();
    }
    std::string out;
    for (const char c : what)
      if (std::isspace(static_cast<unsigned char>(c)))
      {
        if (!out.empty() && out.back() != ' ')
          out += ' ';
      }
      else
        out += c;
    return out;
  }

  /** True if @p text contains @p part. */
  inline bool contains(const std::string &text, const std::string &part) { return text.find(part) != std::string::npos; }

  /** A path in the source tree (data files shipped with the repository). */
  inline std::string source_path(const std::string &relative) { return std::string(INTERLOCK_SOURCE_DIR) + "/" + relative; }

  inline double rel(const double a, const double b) { return std::abs(a - b) / std::abs(b); }
} // namespace interlock::dem::testing

#endif
