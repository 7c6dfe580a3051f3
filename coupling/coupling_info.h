#ifndef interlock_coupling_coupling_info_h
#define interlock_coupling_coupling_info_h

#include <string>

namespace interlock::coupling
{
  /**
   * A short multi-line description of the libraries this build of Interlock uses: the
   * deal.II version and which of its optional dependencies (MPI, p4est, Trilinos, PETSc,
   * HDF5) it was configured with, the MPI library, and the Eigen version. Versions come
   * from the headers seen at compile time, except the MPI library's own description,
   * which is asked at run time (MPI_Get_library_version may be called before MPI_Init).
   *
   * Meant for run logs and `interlock --version`. The coupling itself (DEM walls on FE
   * faces, the staggered time loop) arrives with its own issue; until then this library
   * holds only this function.
   */
  std::string
  describe_build();
} // namespace interlock::coupling

#endif
