#ifndef interlock_fem_huge_pages_h
#define interlock_fem_huge_pages_h

namespace interlock::fem
{
  /**
   * Back glibc's heap with transparent huge pages (glibc's tunable glibc.malloc.hugetlb=1,
   * glibc ≥ 2.35), for programs that build large FE systems. Call it first in main(), before
   * any output and before MPI is initialised.
   *
   * Why: on the virtual machines this project runs on, the first touch of a fresh 4 KiB page
   * costs about 10 µs (1 GiB: 2.7 s the first time, 0.03 s the second), and a 300k-dof static
   * solve touches about a gigabyte per rank; bench/fem_static.sh measures the difference.
   *
   * How: glibc reads GLIBC_TUNABLES once, at start-up, so the process executes itself again
   * (/proc/self/exe, same arguments and environment) with the tunable appended. It returns
   * without doing so when INTERLOCK_HUGE_PAGES=0, when GLIBC_TUNABLES already names the
   * tunable, when the kernel's transparent huge pages are off ("[never]"), or when the
   * re-execution fails (the run then goes on with 4 KiB pages). Under valgrind (which does
   * not follow an exec unless --trace-children=yes) set INTERLOCK_HUGE_PAGES=0.
   */
  void
  use_huge_pages(char **argv);

  /**
   * What this process's heap uses, in words: "transparent huge pages (glibc.malloc.hugetlb=1)"
   * or "4 KiB pages (...)" with the reason.
   */
  const char *
  heap_pages();
} // namespace interlock::fem

#endif
