#ifndef interlock_dem_quaternion_h
#define interlock_dem_quaternion_h

#include <dem/vec3.h>

#include <cmath>

namespace interlock::dem
{
  /**
   * A unit quaternion q = (w, x, y, z) for the orientation of a rigid body: it rotates vectors
   * from the body frame (principal axes) to the world frame, v_world = q v_body q*.
   */
  struct Quaternion
  {
    double w = 1., x = 0., y = 0., z = 0.;

    /** Rotation by @p angle (rad) about the unit vector @p axis. */
    static Quaternion from_axis_angle(const Vec3 &axis, const double angle)
    {
      const double s = std::sin(0.5 * angle);
      return {std::cos(0.5 * angle), s * axis.x, s * axis.y, s * axis.z};
    }

    /** The same rotation with |q| = 1 restored (round-off drifts the norm slowly). */
    Quaternion normalized() const
    {
      const double s = 1. / std::sqrt(w * w + x * x + y * y + z * z);
      return {s * w, s * x, s * y, s * z};
    }
  };

  /** Hamilton product: first rotate by @p b, then by @p a. */
  inline Quaternion operator*(const Quaternion &a, const Quaternion &b)
  {
    return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
            a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
            a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
  }

  /**
   * The rotation matrix of a unit quaternion, as three rows: world = R body. Cheaper than the
   * quaternion sandwich when one orientation rotates many vectors (the members of a clump).
   */
  struct RotationMatrix
  {
    Vec3 row[3];

    explicit RotationMatrix(const Quaternion &q)
    {
      const double xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
      const double xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
      const double wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
      row[0] = {1. - 2. * (yy + zz), 2. * (xy - wz), 2. * (xz + wy)};
      row[1] = {2. * (xy + wz), 1. - 2. * (xx + zz), 2. * (yz - wx)};
      row[2] = {2. * (xz - wy), 2. * (yz + wx), 1. - 2. * (xx + yy)};
    }

    /** R v: body to world. */
    Vec3 apply(const Vec3 &v) const { return {dot(row[0], v), dot(row[1], v), dot(row[2], v)}; }

    /** Rᵀ v: world to body. */
    Vec3 apply_transpose(const Vec3 &v) const
    {
      return v.x * row[0] + v.y * row[1] + v.z * row[2];
    }
  };

  /** q v q*: rotate @p v from the body to the world frame. */
  inline Vec3 rotate(const Quaternion &q, const Vec3 &v) { return RotationMatrix(q).apply(v); }

  /**
   * A unit quaternion of the proper rotation matrix with columns @p c0, @p c1, @p c2 (an
   * orthonormal, right-handed frame), by Shepperd's method (1978, J. Guid. Control 1:223),
   * which picks the numerically largest component first.
   */
  inline Quaternion quaternion_from_columns(const Vec3 &c0, const Vec3 &c1, const Vec3 &c2)
  {
    const double m00 = c0.x, m11 = c1.y, m22 = c2.z;
    const double trace = m00 + m11 + m22;
    Quaternion   q;
    if (trace >= m00 && trace >= m11 && trace >= m22)
    {
      const double s = 2. * std::sqrt(1. + trace);
      q = {0.25 * s, (c1.z - c2.y) / s, (c2.x - c0.z) / s, (c0.y - c1.x) / s};
    }
    else if (m00 >= m11 && m00 >= m22)
    {
      const double s = 2. * std::sqrt(1. + m00 - m11 - m22);
      q = {(c1.z - c2.y) / s, 0.25 * s, (c1.x + c0.y) / s, (c2.x + c0.z) / s};
    }
    else if (m11 >= m22)
    {
      const double s = 2. * std::sqrt(1. + m11 - m00 - m22);
      q = {(c2.x - c0.z) / s, (c1.x + c0.y) / s, 0.25 * s, (c2.y + c1.z) / s};
    }
    else
    {
      const double s = 2. * std::sqrt(1. + m22 - m00 - m11);
      q = {(c0.y - c1.x) / s, (c2.x + c0.z) / s, (c2.y + c1.z) / s, 0.25 * s};
    }
    return q.normalized();
  }
} // namespace interlock::dem

#endif
