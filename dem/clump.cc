#include <dem/clump.h>

#include <dem/format.h>

#include <deal.II/base/exceptions.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <utility>

namespace interlock::dem
{
  using dealii::ExcMessage;

  namespace
  {
    /** Raw moments of a union of spheres on one grid: ∫1, ∫x_i, ∫x_i x_j per unit density. */
    struct Moments
    {
      double volume = 0.;
      double first[3] = {};
      double second[3][3] = {};
    };

    Moments column_moments(const ClumpShape &shape, const Vec3 &lo, const Vec3 &hi,
                           const unsigned int n)
    {
      const double hx = (hi.x - lo.x) / n, hy = (hi.y - lo.y) / n;
      const double area = hx * hy;
      Moments      m;
      std::vector<std::pair<double, double>> chords;
      chords.reserve(shape.n_spheres());
      for (unsigned int a = 0; a < n; ++a)
      {
        const double x = lo.x + (a + 0.5) * hx;
        for (unsigned int b = 0; b < n; ++b)
        {
          const double y = lo.y + (b + 0.5) * hy;
          chords.clear();
          for (std::size_t k = 0; k < shape.n_spheres(); ++k)
          {
            const Vec3  &c  = shape.centres[k];
            const double r2 = shape.radii[k] * shape.radii[k] - (x - c.x) * (x - c.x) - (y - c.y) * (y - c.y);
            if (r2 > 0.)
            {
              const double half = std::sqrt(r2);
              chords.emplace_back(c.z - half, c.z + half);
            }
          }
          if (chords.empty())
            continue;
          std::sort(chords.begin(), chords.end());
          // Merged chords: ∫dz, ∫z dz, ∫z² dz exactly along the column.
          double l0 = 0., l1 = 0., l2 = 0.;
          double z0 = chords[0].first, z1 = chords[0].second;
          auto   close = [&]() {
            l0 += z1 - z0;
            l1 += 0.5 * (z1 * z1 - z0 * z0);
            l2 += (z1 * z1 * z1 - z0 * z0 * z0) / 3.;
          };
          for (std::size_t k = 1; k < chords.size(); ++k)
            if (chords[k].first > z1)
            {
              close();
              z0 = chords[k].first;
              z1 = chords[k].second;
            }
            else
              z1 = std::max(z1, chords[k].second);
          close();
          // Midpoint in x–y, with the cell's own ∫(x − x_c)² = h² A / 12 for x² and y².
          m.volume += area * l0;
          m.first[0] += area * x * l0;
          m.first[1] += area * y * l0;
          m.first[2] += area * l1;
          m.second[0][0] += area * (x * x + hx * hx / 12.) * l0;
          m.second[1][1] += area * (y * y + hy * hy / 12.) * l0;
          m.second[2][2] += area * l2;
          m.second[0][1] += area * x * y * l0;
          m.second[0][2] += area * x * l1;
          m.second[1][2] += area * y * l1;
        }
      }
      m.second[1][0] = m.second[0][1];
      m.second[2][0] = m.second[0][2];
      m.second[2][1] = m.second[1][2];
      return m;
    }

    UnionMassProperties central(const Moments &m)
    {
      UnionMassProperties p;
      p.volume = m.volume;
      for (int i = 0; i < 3; ++i)
        p.centroid[i] = m.first[i] / m.volume;
      // Central second moments S_ij = ∫ r_i r_j − V c_i c_j; inertia = tr(S) δ_ij − S_ij.
      double s[3][3];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          s[i][j] = m.second[i][j] - m.volume * p.centroid[i] * p.centroid[j];
      const double trace = s[0][0] + s[1][1] + s[2][2];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          p.inertia[i][j] = (i == j ? trace : 0.) - s[i][j];
      return p;
    }

    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> principal(const UnionMassProperties &p)
    {
      Eigen::Matrix3d a;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          a(i, j) = p.inertia[i][j];
      return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(a);
    }

  } // namespace

  UnionMassProperties union_mass_properties(const ClumpShape &shape, const double tolerance)
  {
    const std::string what = "Clump shape '" + shape.name + "'";
    AssertThrow(shape.n_spheres() > 0 && shape.radii.size() == shape.n_spheres(),
                ExcMessage(what + " has no member spheres (or centres and radii differ in number)."));
    AssertThrow(tolerance > 0. && tolerance < 0.1,
                ExcMessage("The mass-property tolerance must lie in (0, 0.1), got " + fmt(tolerance) + "."));
    Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (std::size_t k = 0; k < shape.n_spheres(); ++k)
    {
      AssertThrow(shape.radii[k] > 0. && std::isfinite(shape.radii[k]) && is_finite(shape.centres[k]),
                  ExcMessage(what + ": member " + std::to_string(k) +
                             " has a non-positive or non-finite radius or centre."));
      for (int i = 0; i < 3; ++i)
      {
        lo[i] = std::min(lo[i], shape.centres[k][i] - shape.radii[k]);
        hi[i] = std::max(hi[i], shape.centres[k][i] + shape.radii[k]);
      }
    }

    UnionMassProperties previous;
    for (unsigned int n = 32; n <= 2048; n *= 2)
    {
      UnionMassProperties now = central(column_moments(shape, lo, hi, n));
      now.resolution          = n;
      if (previous.resolution > 0)
      {
        const auto   a = principal(previous).eigenvalues(), b = principal(now).eigenvalues();
        double       change = std::abs(now.volume - previous.volume) / now.volume;
        for (int i = 0; i < 3; ++i)
          change = std::max(change, std::abs(b(i) - a(i)) / b(2));
        now.relative_error = change;
        if (change < tolerance)
          return now;
      }
      previous = now;
    }
    AssertThrow(false, ExcMessage(what + ": the mass properties did not converge to " + fmt(tolerance) +
                                  " with 2048 x 2048 columns; ask for a looser tolerance."));
    return previous;
  }

  ClumpBody make_clump_body(const ClumpShape &shape, const double tolerance)
  {
    const UnionMassProperties p      = union_mass_properties(shape, tolerance);
    const auto                solver = principal(p);
    Eigen::Matrix3d           axes   = solver.eigenvectors(); // columns, moments ascending
    if (axes.determinant() < 0.)
      axes.col(2) = -axes.col(2);
    const Vec3 c0{axes(0, 0), axes(1, 0), axes(2, 0)}, c1{axes(0, 1), axes(1, 1), axes(2, 1)},
      c2{axes(0, 2), axes(1, 2), axes(2, 2)};

    ClumpBody out;
    out.name              = shape.name;
    out.volume            = p.volume;
    out.solid_volume      = shape.fidelity.mesh_volume > 0. ? shape.fidelity.mesh_volume : p.volume;
    out.principal_moments = {solver.eigenvalues()(0), solver.eigenvalues()(1), solver.eigenvalues()(2)};
    out.body_to_template  = quaternion_from_columns(c0, c1, c2);
    out.template_centroid = p.centroid;
    out.relative_error    = p.relative_error;
    for (std::size_t k = 0; k < shape.n_spheres(); ++k)
    {
      const Vec3 d = shape.centres[k] - p.centroid;
      out.member_offset.push_back({dot(c0, d), dot(c1, d), dot(c2, d)});
      out.member_radius.push_back(shape.radii[k]);
    }
    return out;
  }

  double ClumpBody::bounding_radius() const
  {
    double r = 0.;
    for (std::size_t k = 0; k < member_offset.size(); ++k)
      r = std::max(r, norm(member_offset[k]) + member_radius[k]);
    return r;
  }

  ClumpBody::TorqueCompliance ClumpBody::torque_compliance(const Vec3 &moments) const
  {
    // Axes by compliance, most compliant (least inertia) first.
    std::array<int, 3> axis = {{0, 1, 2}};
    std::sort(axis.begin(), axis.end(), [&](const int a, const int b) { return moments[a] < moments[b]; });
    // |q|² <= (|p| + s)², q_a² <= (d_a(p) + s)²: s = 0 for a normal force (through p), s = r for
    // a tangential one (anywhere on the surface).
    const auto bound = [&](const Vec3 &p, const double s) {
      double left = (norm(p) + s) * (norm(p) + s);
      double sum  = 0.;
      for (const int a : axis)
      {
        const double d   = std::sqrt(std::max(0., norm_square(p) - p[a] * p[a])) + s;
        const double q_a = std::min(d * d, left);
        sum += q_a / moments[a];
        left -= q_a;
      }
      return sum;
    };
    TorqueCompliance c;
    for (std::size_t k = 0; k < member_offset.size(); ++k)
    {
      c.normal     = std::max(c.normal, bound(member_offset[k], 0.));
      c.tangential = std::max(c.tangential, bound(member_offset[k], member_radius[k]));
    }
    return c;
  }

  double ClumpBody::critical_step(const double mass, const Vec3 &moments, const double kn, const double kt,
                                  bool *rotational) const
  {
    const TorqueCompliance q    = torque_compliance(moments);
    const double           dt_n = std::sqrt(mass / std::max(kn, kt));
    const double           dt_r = std::sqrt(1. / std::max(kn * q.normal, kt * q.tangential));
    if (rotational)
      *rotational = dt_r < dt_n;
    return std::min(dt_n, dt_r);
  }

  double ClumpBody::equivalent_diameter() const { return std::cbrt(6. * solid_volume / M_PI); }

  ClumpBody scaled(const ClumpBody &shape, const double factor)
  {
    AssertThrow(factor > 0. && std::isfinite(factor),
                ExcMessage("Clump '" + shape.name + "': the scale factor must be > 0, got " + fmt(factor) + "."));
    ClumpBody out = shape;
    for (std::size_t k = 0; k < out.member_offset.size(); ++k)
    {
      out.member_offset[k] = factor * out.member_offset[k];
      out.member_radius[k] *= factor;
    }
    out.template_centroid = factor * out.template_centroid;
    out.volume *= factor * factor * factor;
    out.solid_volume *= factor * factor * factor;
    out.principal_moments = std::pow(factor, 5) * out.principal_moments;
    return out;
  }
} // namespace interlock::dem
