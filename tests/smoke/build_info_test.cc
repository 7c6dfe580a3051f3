// Smoke test: interlock_coupling links against interlock_fem and interlock_dem, and
// describe_build() reports the dependencies this build was configured with. Serial.

#include <coupling/coupling_info.h>

#include <gtest/gtest.h>

#include <iostream>
#include <string>

TEST(SmokeBuildInfo, NamesTheDependencies)
{
  const std::string description = interlock::coupling::describe_build();
  for (const char *expected :
       {"deal.II 9.", "MPI       yes", "p4est     yes", "Trilinos  yes", "HDF5      yes",
        "MPI library ", "Eigen 3."})
    EXPECT_NE(description.find(expected), std::string::npos)
      << "'" << expected << "' missing from:\n"
      << description;
  std::cout << "smoke.build_info:\n" << description;
}
