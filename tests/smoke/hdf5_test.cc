// Smoke test: the HDF5 C library — write a dataset of doubles with an attribute to a
// temporary file, read both back, compare bit for bit. Serial.

#include <gtest/gtest.h>

#include <hdf5.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <unistd.h>

TEST(SmokeHdf5, DatasetAndAttributeRoundTripBitwise)
{
  // Values chosen to catch any conversion on the way: signed zero, a subnormal, the extremes,
  // an irrational. (No NaN: NaN == NaN is false, and memcmp covers bit patterns anyway.)
  const std::vector<double> written = {0.,
                                       -0.,
                                       1.,
                                       -1.,
                                       3.141592653589793,
                                       1. / 3.,
                                       std::numeric_limits<double>::denorm_min(),
                                       std::numeric_limits<double>::min(),
                                       std::numeric_limits<double>::max(),
                                       -std::numeric_limits<double>::max(),
                                       std::numeric_limits<double>::infinity(),
                                       4.895e-3};
  const double written_attribute = 100.e3; // "surface_pressure_Pa"

  // Unique per process so that concurrent ctest runs do not collide.
  const std::filesystem::path file =
    std::filesystem::temp_directory_path() /
    ("interlock_smoke_hdf5_" + std::to_string(::getpid()) + ".h5");

  {
    const hid_t f = H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(f, 0) << "cannot create " << file;
    const hsize_t dims[1] = {written.size()};
    const hid_t   space   = H5Screate_simple(1, dims, nullptr);
    const hid_t   dataset = H5Dcreate2(
      f, "/settlement_m", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(dataset, 0);
    EXPECT_GE(H5Dwrite(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, written.data()),
              0);

    const hid_t scalar    = H5Screate(H5S_SCALAR);
    const hid_t attribute = H5Acreate2(
      dataset, "surface_pressure_Pa", H5T_IEEE_F64LE, scalar, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(attribute, 0);
    EXPECT_GE(H5Awrite(attribute, H5T_NATIVE_DOUBLE, &written_attribute), 0);

    H5Aclose(attribute);
    H5Sclose(scalar);
    H5Dclose(dataset);
    H5Sclose(space);
    ASSERT_GE(H5Fclose(f), 0);
  }

  std::vector<double> read(written.size(), 42.);
  double              read_attribute = 42.;
  {
    const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(f, 0) << "cannot reopen " << file;
    const hid_t dataset = H5Dopen2(f, "/settlement_m", H5P_DEFAULT);
    ASSERT_GE(dataset, 0);

    const hid_t space = H5Dget_space(dataset);
    hsize_t     dims[1] = {0};
    ASSERT_EQ(H5Sget_simple_extent_ndims(space), 1);
    H5Sget_simple_extent_dims(space, dims, nullptr);
    EXPECT_EQ(dims[0], written.size());
    H5Sclose(space);

    EXPECT_GE(H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, read.data()),
              0);
    const hid_t attribute = H5Aopen(dataset, "surface_pressure_Pa", H5P_DEFAULT);
    ASSERT_GE(attribute, 0);
    EXPECT_GE(H5Aread(attribute, H5T_NATIVE_DOUBLE, &read_attribute), 0);
    H5Aclose(attribute);
    H5Dclose(dataset);
    H5Fclose(f);
  }
  std::filesystem::remove(file);

  // Bitwise: IEEE double in memory to IEEE double on disk and back changes at most the byte
  // order, which is exact.
  const bool data_equal =
    std::memcmp(read.data(), written.data(), written.size() * sizeof(double)) == 0;
  const bool attribute_equal =
    std::memcmp(&read_attribute, &written_attribute, sizeof(double)) == 0;
  EXPECT_TRUE(data_equal);
  EXPECT_TRUE(attribute_equal);

  unsigned int major = 0, minor = 0, release = 0;
  H5get_libversion(&major, &minor, &release);
  std::printf("smoke.hdf5: HDF5 %u.%u.%u, %zu doubles + 1 attribute read back bitwise equal: "
              "%s -> %s\n",
              major,
              minor,
              release,
              written.size(),
              data_equal && attribute_equal ? "yes" : "no",
              data_equal && attribute_equal ? "PASS" : "FAIL");
}
