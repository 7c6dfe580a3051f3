#include <coupling/coupling_info.h>

#include <deal.II/base/config.h>

#include <Eigen/Core>
#include <mpi.h>

#include <sstream>
#include <string>

namespace interlock::coupling
{
  namespace
  {
    // "yes" / "no" per deal.II configuration macro; the version numbers follow where the
    // macro has them.
    std::string
    deal_ii_features()
    {
      std::ostringstream out;
#ifdef DEAL_II_WITH_MPI
      out << "  MPI       yes (MPI standard " << DEAL_II_MPI_VERSION_MAJOR << '.'
          << DEAL_II_MPI_VERSION_MINOR << ")\n";
#else
      out << "  MPI       no\n";
#endif
#ifdef DEAL_II_WITH_P4EST
      out << "  p4est     yes (" << DEAL_II_P4EST_VERSION_MAJOR << '.'
          << DEAL_II_P4EST_VERSION_MINOR << '.' << DEAL_II_P4EST_VERSION_SUBMINOR << ")\n";
#else
      out << "  p4est     no\n";
#endif
#ifdef DEAL_II_WITH_TRILINOS
      out << "  Trilinos  yes (" << DEAL_II_TRILINOS_VERSION_MAJOR << '.'
          << DEAL_II_TRILINOS_VERSION_MINOR << '.' << DEAL_II_TRILINOS_VERSION_SUBMINOR
          << ")\n";
#else
      out << "  Trilinos  no\n";
#endif
#ifdef DEAL_II_WITH_PETSC
      out << "  PETSc     yes\n";
#else
      out << "  PETSc     no\n";
#endif
#ifdef DEAL_II_WITH_HDF5
      out << "  HDF5      yes\n";
#else
      out << "  HDF5      no\n";
#endif
      return out.str();
    }

    // The MPI library's own one-line name, e.g. "Open MPI v4.1.4" (the text up to the first
    // comma; Open MPI appends package and build details).
    std::string
    mpi_library()
    {
      char buffer[MPI_MAX_LIBRARY_VERSION_STRING];
      int  length = 0;
      if (MPI_Get_library_version(buffer, &length) != MPI_SUCCESS)
        return "unknown";
      std::string version(buffer, static_cast<std::size_t>(length));
      version = version.substr(0, version.find_first_of(",\n"));
      return version;
    }
  } // namespace



  std::string
  describe_build()
  {
    std::ostringstream out;
    out << "deal.II " << DEAL_II_PACKAGE_VERSION << " with:\n"
        << deal_ii_features() << "MPI library " << mpi_library() << '\n'
        << "Eigen " << EIGEN_WORLD_VERSION << '.' << EIGEN_MAJOR_VERSION << '.'
        << EIGEN_MINOR_VERSION << '\n';
    return out.str();
  }
} // namespace interlock::coupling
