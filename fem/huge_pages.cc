#include <fem/huge_pages.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include <unistd.h>

namespace interlock::fem
{
  namespace
  {
    bool
    opted_out()
    {
      const char *wanted = std::getenv("INTERLOCK_HUGE_PAGES");
      return wanted != nullptr && std::string(wanted) == "0";
    }
  } // namespace

  void
  use_huge_pages(char **argv)
  {
    if (opted_out())
      return;

    const char       *set      = std::getenv("GLIBC_TUNABLES");
    const std::string tunables = set != nullptr ? set : "";
    if (tunables.find("glibc.malloc.hugetlb") != std::string::npos)
      return; // already set (by the user, or by the first execution)

    std::ifstream thp("/sys/kernel/mm/transparent_hugepage/enabled");
    std::string   mode;
    if (!std::getline(thp, mode) || mode.find("[never]") != std::string::npos)
      return;

    const std::string with_huge_pages = tunables + (tunables.empty() ? "" : ":") + "glibc.malloc.hugetlb=1";
    if (setenv("GLIBC_TUNABLES", with_huge_pages.c_str(), 1) != 0)
      return;
    execv("/proc/self/exe", argv);

    // Not re-executed: leave the environment as it was and go on with 4 KiB pages.
    if (set != nullptr)
      setenv("GLIBC_TUNABLES", tunables.c_str(), 1);
    else
      unsetenv("GLIBC_TUNABLES");
  }


  const char *
  heap_pages()
  {
    const char *set = std::getenv("GLIBC_TUNABLES");
    if (set != nullptr && std::string(set).find("glibc.malloc.hugetlb=1") != std::string::npos)
      return "transparent huge pages (glibc.malloc.hugetlb=1; INTERLOCK_HUGE_PAGES=0 for 4 KiB pages)";
    if (opted_out())
      return "4 KiB pages (INTERLOCK_HUGE_PAGES=0)";
    return "4 KiB pages (transparent huge pages are off in the kernel, or GLIBC_TUNABLES sets glibc.malloc.hugetlb otherwise)";
  }
} // namespace interlock::fem
