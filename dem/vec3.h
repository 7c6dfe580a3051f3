#ifndef interlock_dem_vec3_h
#define interlock_dem_vec3_h

#include <cmath>

namespace interlock::dem
{
  /**
   * A 3-vector of doubles for positions (m), velocities (m/s), forces (N) and the like.
   * A plain aggregate so that arrays of it are contiguous and trivially copyable.
   */
  struct Vec3
  {
    double x = 0., y = 0., z = 0.;

    constexpr double &operator[](const int k) { return k == 0 ? x : (k == 1 ? y : z); }
    constexpr double  operator[](const int k) const { return k == 0 ? x : (k == 1 ? y : z); }

    Vec3 &operator+=(const Vec3 &b) { x += b.x; y += b.y; z += b.z; return *this; }
    Vec3 &operator-=(const Vec3 &b) { x -= b.x; y -= b.y; z -= b.z; return *this; }
    Vec3 &operator*=(const double s) { x *= s; y *= s; z *= s; return *this; }
  };

  inline Vec3   operator+(const Vec3 &a, const Vec3 &b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  inline Vec3   operator-(const Vec3 &a, const Vec3 &b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  inline Vec3   operator-(const Vec3 &a) { return {-a.x, -a.y, -a.z}; }
  inline Vec3   operator*(const double s, const Vec3 &a) { return {s * a.x, s * a.y, s * a.z}; }
  inline Vec3   operator*(const Vec3 &a, const double s) { return {s * a.x, s * a.y, s * a.z}; }
  inline double dot(const Vec3 &a, const Vec3 &b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
  inline Vec3   cross(const Vec3 &a, const Vec3 &b)
  {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
  }
  inline double norm_square(const Vec3 &a) { return dot(a, a); }
  inline double norm(const Vec3 &a) { return std::sqrt(dot(a, a)); }
  inline bool   is_finite(const Vec3 &a)
  {
    return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
  }
} // namespace interlock::dem

#endif
