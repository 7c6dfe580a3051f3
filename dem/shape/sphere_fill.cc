#include <dem/shape/random.h>
#include <dem/shape/sphere_fill.h>
#include <dem/wall.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>

namespace interlock::dem
{
  using dealii::ExcMessage;

  namespace
  {
    /** A bounding-volume tree over the triangles for nearest-surface queries. */
    class TriangleTree
    {
    public:
      explicit TriangleTree(const SurfaceMesh &mesh)
        : mesh_(mesh)
        , order_(mesh.n_triangles())
      {
        std::iota(order_.begin(), order_.end(), 0u);
        centroid_.resize(mesh.n_triangles());
        for (unsigned int t = 0; t < mesh.n_triangles(); ++t)
          centroid_[t] = (1. / 3.) * (mesh.corner(t, 0) + mesh.corner(t, 1) + mesh.corner(t, 2));
        nodes_.reserve(2 * mesh.n_triangles() / leaf_size + 2);
        build(0, mesh.n_triangles());
      }

      /** Distance from @p p to the surface (m). */
      double distance(const Vec3 &p) const
      {
        double best2 = std::numeric_limits<double>::max();
        int    stack[128];
        int    top   = 0;
        stack[top++] = 0;
        while (top > 0)
        {
          const Node &n = nodes_[stack[--top]];
          if (box_distance2(n, p) >= best2)
            continue;
          if (n.left < 0)
          {
            for (unsigned int k = n.begin; k < n.end; ++k)
            {
              const unsigned int t = order_[k];
              const Vec3 q = closest_point_on_triangle(p, mesh_.corner(t, 0), mesh_.corner(t, 1), mesh_.corner(t, 2));
              best2        = std::min(best2, norm_square(q - p));
            }
            continue;
          }
          // Visit the nearer child first (pushed last).
          const double dl = box_distance2(nodes_[n.left], p), dr = box_distance2(nodes_[n.right], p);
          if (dl < dr)
          {
            stack[top++] = n.right;
            stack[top++] = n.left;
          }
          else
          {
            stack[top++] = n.left;
            stack[top++] = n.right;
          }
        }
        return std::sqrt(best2);
      }

    private:
      static constexpr unsigned int leaf_size = 4;
      struct Node
      {
        Vec3         lo, hi;
        int          left = -1, right = -1;
        unsigned int begin = 0, end = 0;
      };

      static double box_distance2(const Node &n, const Vec3 &p)
      {
        double d2 = 0.;
        for (int k = 0; k < 3; ++k)
        {
          const double e = std::max({n.lo[k] - p[k], 0., p[k] - n.hi[k]});
          d2 += e * e;
        }
        return d2;
      }

      int build(const unsigned int begin, const unsigned int end)
      {
        const int index = static_cast<int>(nodes_.size());
        nodes_.push_back({});
        Node n;
        n.begin = begin;
        n.end   = end;
        n.lo = n.hi = mesh_.corner(order_[begin], 0);
        Vec3 clo = centroid_[order_[begin]], chi = clo;
        for (unsigned int k = begin; k < end; ++k)
        {
          for (int c = 0; c < 3; ++c)
            for (int d = 0; d < 3; ++d)
            {
              n.lo[d] = std::min(n.lo[d], mesh_.corner(order_[k], c)[d]);
              n.hi[d] = std::max(n.hi[d], mesh_.corner(order_[k], c)[d]);
            }
          for (int d = 0; d < 3; ++d)
          {
            clo[d] = std::min(clo[d], centroid_[order_[k]][d]);
            chi[d] = std::max(chi[d], centroid_[order_[k]][d]);
          }
        }
        if (end - begin > leaf_size)
        {
          const Vec3 ext  = chi - clo;
          const int  axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
          const unsigned int mid = begin + (end - begin) / 2;
          std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                           [&](unsigned int a, unsigned int b) {
                             return centroid_[a][axis] < centroid_[b][axis] ||
                                    (centroid_[a][axis] == centroid_[b][axis] && a < b);
                           });
          n.left  = build(begin, mid);
          n.right = build(mid, end);
        }
        nodes_[index] = n;
        return index;
      }

      const SurfaceMesh        &mesh_;
      std::vector<unsigned int> order_;
      std::vector<Vec3>         centroid_;
      std::vector<Node>         nodes_;
    };

    /** A regular grid of cubic voxels; voxel (i, j, k) has its centre at origin + h (i, j, k). */
    struct VoxelGrid
    {
      Vec3         origin;
      double       h = 0.;
      int          n[3] = {0, 0, 0};
      std::size_t  index(const int i, const int j, const int k) const
      {
        return static_cast<std::size_t>(i) + n[0] * (static_cast<std::size_t>(j) + n[1] * static_cast<std::size_t>(k));
      }
      Vec3        centre(const int i, const int j, const int k) const { return origin + h * Vec3{double(i), double(j), double(k)}; }
      std::size_t size() const { return static_cast<std::size_t>(n[0]) * n[1] * n[2]; }
    };

    /**
     * 2-D orientation of p against the directed edge u → v, evaluated with the endpoints in a
     * canonical order so that the reversed edge gives exactly the negated value: this is what
     * makes the column test below count points on shared edges exactly once.
     */
    double edge_function(const double ux, const double uy, const double vx, const double vy, const double px,
                         const double py)
    {
      if (vx < ux || (vx == ux && vy < uy))
        return -((ux - vx) * (py - vy) - (uy - vy) * (px - vx));
      return (vx - ux) * (py - uy) - (vy - uy) * (px - ux);
    }

    /** The half-open ownership rule for points exactly on an edge u → v of a CCW triangle. */
    bool owns_edge(const double ux, const double uy, const double vx, const double vy)
    {
      const double dx = vx - ux, dy = vy - uy;
      return dy > 0. || (dy == 0. && dx < 0.);
    }

    /**
     * Inside flags for every voxel of @p grid: along each z column the winding number of the
     * surface (+1 entering through a downward-facing triangle, −1 leaving through an upward one).
     */
    std::vector<std::uint8_t> voxelise(const SurfaceMesh &mesh, const VoxelGrid &grid)
    {
      std::vector<std::vector<std::pair<double, int>>> crossings(static_cast<std::size_t>(grid.n[0]) * grid.n[1]);
      for (unsigned int t = 0; t < mesh.n_triangles(); ++t)
      {
        const Vec3 &a = mesh.corner(t, 0), &b = mesh.corner(t, 1), &c = mesh.corner(t, 2);
        const double area = edge_function(a.x, a.y, b.x, b.y, c.x, c.y);
        if (area == 0.)
          continue; // vertical triangle: no column crosses its interior
        // Work on the counter-clockwise order in projection.
        const Vec3  *p[3] = {&a, &b, &c};
        if (area < 0.)
          std::swap(p[1], p[2]);
        const int weight = area > 0. ? -1 : +1; // normal up: leaving; normal down: entering
        const double xmin = std::min({a.x, b.x, c.x}), xmax = std::max({a.x, b.x, c.x});
        const double ymin = std::min({a.y, b.y, c.y}), ymax = std::max({a.y, b.y, c.y});
        const int    i0 = std::max(0, static_cast<int>(std::ceil((xmin - grid.origin.x) / grid.h)));
        const int    i1 = std::min(grid.n[0] - 1, static_cast<int>(std::floor((xmax - grid.origin.x) / grid.h)));
        const int    j0 = std::max(0, static_cast<int>(std::ceil((ymin - grid.origin.y) / grid.h)));
        const int    j1 = std::min(grid.n[1] - 1, static_cast<int>(std::floor((ymax - grid.origin.y) / grid.h)));
        for (int j = j0; j <= j1; ++j)
          for (int i = i0; i <= i1; ++i)
          {
            const double px = grid.origin.x + grid.h * i, py = grid.origin.y + grid.h * j;
            double       e[3];
            bool         inside = true;
            for (int k = 0; k < 3 && inside; ++k)
            {
              const Vec3 &u = *p[(k + 1) % 3], &v = *p[(k + 2) % 3]; // edge opposite corner k
              e[k]          = edge_function(u.x, u.y, v.x, v.y, px, py);
              inside        = e[k] > 0. || (e[k] == 0. && owns_edge(u.x, u.y, v.x, v.y));
            }
            if (!inside)
              continue;
            const double sum = e[0] + e[1] + e[2];
            const double z   = sum > 0. ? (e[0] * p[0]->z + e[1] * p[1]->z + e[2] * p[2]->z) / sum : p[0]->z;
            crossings[i + static_cast<std::size_t>(grid.n[0]) * j].push_back({z, weight});
          }
      }
      std::vector<std::uint8_t> inside(grid.size(), 0);
      for (int j = 0; j < grid.n[1]; ++j)
        for (int i = 0; i < grid.n[0]; ++i)
        {
          auto &col = crossings[i + static_cast<std::size_t>(grid.n[0]) * j];
          std::sort(col.begin(), col.end());
          std::size_t next    = 0;
          int         winding = 0;
          for (int k = 0; k < grid.n[2]; ++k)
          {
            const double z = grid.origin.z + grid.h * k;
            while (next < col.size() && col[next].first < z)
              winding += col[next++].second;
            inside[grid.index(i, j, k)] = winding > 0 ? 1 : 0;
          }
        }
      return inside;
    }

    /** Length of the union of the spheres along the line (x, y, ·). */
    double union_length(const std::vector<Vec3> &c, const std::vector<double> &r, const double x, const double y,
                        std::vector<std::pair<double, double>> &intervals)
    {
      intervals.clear();
      for (std::size_t s = 0; s < r.size(); ++s)
      {
        const double rho2 = (x - c[s].x) * (x - c[s].x) + (y - c[s].y) * (y - c[s].y);
        if (rho2 < r[s] * r[s])
        {
          const double half = std::sqrt(r[s] * r[s] - rho2);
          intervals.push_back({c[s].z - half, c[s].z + half});
        }
      }
      if (intervals.empty())
        return 0.;
      std::sort(intervals.begin(), intervals.end());
      double length = 0., lo = intervals[0].first, hi = intervals[0].second;
      for (std::size_t k = 1; k < intervals.size(); ++k)
        if (intervals[k].first > hi)
        {
          length += hi - lo;
          lo = intervals[k].first;
          hi = intervals[k].second;
        }
        else
          hi = std::max(hi, intervals[k].second);
      return length + (hi - lo);
    }

    /** Volume of a sphere union: midpoint rule over (x, y) columns, exact length along z. */
    double union_volume(const std::vector<Vec3> &c, const std::vector<double> &r, const int n_across)
    {
      Vec3 lo = c[0] - Vec3{r[0], r[0], r[0]}, hi = c[0] + Vec3{r[0], r[0], r[0]};
      for (std::size_t s = 0; s < r.size(); ++s)
        for (int d = 0; d < 3; ++d)
        {
          lo[d] = std::min(lo[d], c[s][d] - r[s]);
          hi[d] = std::max(hi[d], c[s][d] + r[s]);
        }
      const double h  = std::max(hi.x - lo.x, hi.y - lo.y) / n_across;
      const int    nx = static_cast<int>(std::ceil((hi.x - lo.x) / h)), ny = static_cast<int>(std::ceil((hi.y - lo.y) / h));
      const double hx = (hi.x - lo.x) / nx, hy = (hi.y - lo.y) / ny;
      std::vector<std::pair<double, double>> intervals;
      double                                 v = 0.;
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
          v += union_length(c, r, lo.x + (i + 0.5) * hx, lo.y + (j + 0.5) * hy, intervals);
      return v * hx * hy;
    }

    /** Solid angle of triangle abc seen from the origin: Van Oosterom & Strackee (1983). */
    double solid_angle(const Vec3 &a, const Vec3 &b, const Vec3 &c)
    {
      const double la = norm(a), lb = norm(b), lc = norm(c);
      const double num = dot(a, cross(b, c));
      const double den = la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb;
      return 2. * std::atan2(num, den);
    }
  } // namespace

  double distance_to_surface(const SurfaceMesh &mesh, const Vec3 &point)
  {
    double best2 = std::numeric_limits<double>::max();
    for (unsigned int t = 0; t < mesh.n_triangles(); ++t)
      best2 = std::min(best2, norm_square(closest_point_on_triangle(point, mesh.corner(t, 0), mesh.corner(t, 1),
                                                                    mesh.corner(t, 2)) - point));
    return std::sqrt(best2);
  }

  bool is_inside(const SurfaceMesh &mesh, const Vec3 &point)
  {
    double w = 0.;
    for (unsigned int t = 0; t < mesh.n_triangles(); ++t)
      w += solid_angle(mesh.corner(t, 0) - point, mesh.corner(t, 1) - point, mesh.corner(t, 2) - point);
    return w / (4. * M_PI) > 0.5;
  }

  ShapeFidelity measure_fidelity(const SurfaceMesh &mesh, const std::vector<Vec3> &centres,
                                 const std::vector<double> &radii, const unsigned int n_samples,
                                 const std::uint64_t seed)
  {
    AssertThrow(!radii.empty() && radii.size() == centres.size(),
                ExcMessage("measure_fidelity: give one radius per centre and at least one sphere."));
    AssertThrow(n_samples >= 1, ExcMessage("measure_fidelity: at least one surface sample is needed."));
    ShapeFidelity f;
    f.mesh_volume              = mesh.signed_volume();
    f.equivalent_diameter      = mesh.equivalent_diameter();
    const double fine          = union_volume(centres, radii, 384);
    const double coarse        = union_volume(centres, radii, 192);
    f.union_volume             = fine;
    f.union_volume_uncertainty = std::abs(fine - coarse);

    // Area-uniform points: pick a triangle by area (binary search in the cumulative areas),
    // then a uniform point in it (square-root parametrisation).
    std::vector<double> cumulative(mesh.n_triangles());
    double              total = 0.;
    for (unsigned int t = 0; t < mesh.n_triangles(); ++t)
      cumulative[t] = total += 0.5 * norm(mesh.area_normal(t));
    shape::Random random(seed);
    double        sum = 0., worst = 0.;
    for (unsigned int s = 0; s < n_samples; ++s)
    {
      const double       u = random.uniform() * total;
      const unsigned int t = static_cast<unsigned int>(
        std::min<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin(),
                              mesh.n_triangles() - 1));
      const double r1 = std::sqrt(random.uniform()), r2 = random.uniform();
      const Vec3   p  = (1. - r1) * mesh.corner(t, 0) + (r1 * (1. - r2)) * mesh.corner(t, 1) +
                     (r1 * r2) * mesh.corner(t, 2);
      double d = std::numeric_limits<double>::max();
      for (std::size_t k = 0; k < radii.size(); ++k)
        d = std::min(d, norm(p - centres[k]) - radii[k]);
      sum += std::abs(d);
      worst = std::max(worst, std::abs(d));
    }
    f.n_surface_samples      = n_samples;
    f.mean_surface_deviation = sum / n_samples;
    f.max_surface_deviation  = worst;
    return f;
  }

  ClumpShape fill_with_spheres(const SurfaceMesh &mesh, const SphereFillParameters &prm)
  {
    const std::string where = "Sphere fill of '" + mesh.name() + "': ";
    AssertThrow(prm.max_spheres >= 1 && prm.max_spheres <= 1000,
                ExcMessage(where + "max_spheres " + std::to_string(prm.max_spheres) + " is outside 1..1000."));
    AssertThrow(prm.volume_tolerance >= 0. && prm.volume_tolerance < 1.,
                ExcMessage(where + "volume_tolerance must be in [0, 1)."));
    AssertThrow(prm.min_radius >= 0. && prm.min_radius < 0.5,
                ExcMessage(where + "min_radius (relative to the equivalent diameter) must be in [0, 0.5)."));
    AssertThrow(prm.resolution >= 10 && prm.resolution <= 200,
                ExcMessage(where + "resolution " + std::to_string(prm.resolution) +
                           " is outside 10..200 voxels per equivalent diameter."));
    AssertThrow(prm.n_surface_samples >= 100, ExcMessage(where + "n_surface_samples must be >= 100."));
    mesh.validate();

    const double d_eq = mesh.equivalent_diameter();
    // Voxel grid over the bounding box with one empty layer around it.
    VoxelGrid  grid;
    grid.h           = d_eq / prm.resolution;
    const auto box   = mesh.bounding_box();
    for (int d = 0; d < 3; ++d)
      grid.n[d] = static_cast<int>(std::ceil((box[1][d] - box[0][d]) / grid.h)) + 2;
    for (int d = 0; d < 3; ++d)
      grid.origin[d] = 0.5 * (box[0][d] + box[1][d]) - 0.5 * grid.h * (grid.n[d] - 1);
    AssertThrow(grid.size() <= 64u * 1024u * 1024u,
                ExcMessage(where + "the voxel grid would have " + std::to_string(grid.size()) +
                           " voxels (a very slender shape at this resolution); lower the resolution."));

    // 0 outside, 1 inside and not covered, 2 inside and covered.
    std::vector<std::uint8_t> state = voxelise(mesh, grid);
    const TriangleTree        tree(mesh);
    std::vector<double>       radius(grid.size(), 0.);
    std::size_t               n_inside = 0;
    for (int k = 0; k < grid.n[2]; ++k)
      for (int j = 0; j < grid.n[1]; ++j)
        for (int i = 0; i < grid.n[0]; ++i)
        {
          const std::size_t v = grid.index(i, j, k);
          if (state[v])
          {
            radius[v] = tree.distance(grid.centre(i, j, k));
            ++n_inside;
          }
        }
    AssertThrow(n_inside > 0, ExcMessage(where + "no voxel centre lies inside the surface; raise the resolution."));

    const double r_floor = std::max(prm.min_radius * d_eq, grid.h);
    // Visit the solid voxels whose centres lie in the sphere (c, r): row by row along x, each
    // row clipped to the chord of the sphere.
    auto for_each_in_sphere = [&](const Vec3 &c, const double r, auto &&visit) {
      const double r2 = r * r;
      const int    k0 = std::max(0, static_cast<int>(std::ceil((c.z - r - grid.origin.z) / grid.h)));
      const int    k1 = std::min(grid.n[2] - 1, static_cast<int>(std::floor((c.z + r - grid.origin.z) / grid.h)));
      for (int k = k0; k <= k1; ++k)
      {
        const double dz  = grid.origin.z + grid.h * k - c.z;
        const double rz2 = r2 - dz * dz;
        if (rz2 < 0.)
          continue;
        const double rz = std::sqrt(rz2);
        const int    j0 = std::max(0, static_cast<int>(std::ceil((c.y - rz - grid.origin.y) / grid.h)));
        const int    j1 = std::min(grid.n[1] - 1, static_cast<int>(std::floor((c.y + rz - grid.origin.y) / grid.h)));
        for (int j = j0; j <= j1; ++j)
        {
          const double dy  = grid.origin.y + grid.h * j - c.y;
          const double ry2 = rz2 - dy * dy;
          if (ry2 < 0.)
            continue;
          const double ry = std::sqrt(ry2);
          int          i0 = std::max(0, static_cast<int>(std::ceil((c.x - ry - grid.origin.x) / grid.h)));
          int          i1 = std::min(grid.n[0] - 1, static_cast<int>(std::floor((c.x + ry - grid.origin.x) / grid.h)));
          // The chord ends by rounding: keep only centres within r exactly.
          while (i0 <= i1 && norm_square(grid.centre(i0, j, k) - c) > r2)
            ++i0;
          while (i1 >= i0 && norm_square(grid.centre(i1, j, k) - c) > r2)
            --i1;
          for (int i = i0; i <= i1; ++i)
            visit(state[grid.index(i, j, k)]);
        }
      }
    };
    auto gain = [&](const Vec3 &c, const double r) {
      std::size_t g = 0;
      for_each_in_sphere(c, r, [&](const std::uint8_t s) { g += (s == 1); });
      return g;
    };
    auto cover = [&](const Vec3 &c, const double r) {
      std::size_t g = 0;
      for_each_in_sphere(c, r, [&](std::uint8_t &s) {
        if (s == 1)
        {
          s = 2;
          ++g;
        }
      });
      return g;
    };

    // Lazy greedy maximum coverage. Key: (gain bound, radius, lower voxel index first).
    struct Candidate
    {
      std::size_t gain;
      double      radius;
      std::size_t voxel;
      bool operator<(const Candidate &o) const
      {
        if (gain != o.gain)
          return gain < o.gain;
        if (radius != o.radius)
          return radius < o.radius;
        return voxel > o.voxel;
      }
    };
    std::vector<Vec3>   voxel_centre(grid.size());
    std::vector<Candidate> initial;
    for (int k = 0; k < grid.n[2]; ++k)
      for (int j = 0; j < grid.n[1]; ++j)
        for (int i = 0; i < grid.n[0]; ++i)
        {
          const std::size_t v = grid.index(i, j, k);
          voxel_centre[v]     = grid.centre(i, j, k);
          if (state[v] && radius[v] >= r_floor)
          {
            // Start from an upper bound on the gain, which is all lazy greedy needs: a ball of
            // radius r + (√3/2) h holds every voxel whose centre is in the ball of radius r.
            const double rb = radius[v] / grid.h + 0.8660254037844387;
            initial.push_back({static_cast<std::size_t>(4. / 3. * M_PI * rb * rb * rb) + 1, radius[v], v});
          }
        }
    AssertThrow(!initial.empty(),
                ExcMessage(where + "no inscribed sphere reaches the minimum radius " + std::to_string(r_floor) +
                           " m; lower min_radius or raise the resolution."));
    std::priority_queue<Candidate> queue(std::less<Candidate>(), std::move(initial));

    ClumpShape shape;
    shape.name                 = mesh.name();
    shape.equivalent_diameter  = d_eq;
    std::size_t n_uncovered    = n_inside;
    std::string stop_reason    = "max_spheres";
    while (shape.n_spheres() < prm.max_spheres)
    {
      if (prm.volume_tolerance > 0. && n_uncovered <= prm.volume_tolerance * n_inside)
      {
        stop_reason = "volume_tolerance";
        break;
      }
      if (queue.empty())
      {
        stop_reason = "covered";
        break;
      }
      Candidate top = queue.top();
      queue.pop();
      top.gain = gain(voxel_centre[top.voxel], top.radius);
      if (!queue.empty() && top < queue.top())
      {
        queue.push(top); // a stale bound: re-queue with the current gain
        continue;
      }
      if (top.gain == 0)
      {
        stop_reason = "covered";
        break;
      }
      // Refine the centre by compass search for the largest inscribed radius, moving at most
      // one voxel per axis (so that neighbouring candidates do not all climb to the same
      // spot) and less than 0.9 of the starting inscribed radius (so that it stays inside).
      const Vec3 start = voxel_centre[top.voxel];
      Vec3       c     = start;
      double     r     = top.radius;
      for (double step = 0.5 * grid.h; step > grid.h / 128.; step *= 0.5)
      {
        bool improved = true;
        while (improved)
        {
          improved = false;
          for (int d = 0; d < 3; ++d)
            for (const double sgn : {-1., 1.})
            {
              Vec3 q = c;
              q[d] += sgn * step;
              if (std::abs(q[d] - start[d]) > grid.h || norm(q - start) > 0.9 * top.radius)
                continue;
              const double rq = tree.distance(q);
              if (rq > r)
              {
                c        = q;
                r        = rq;
                improved = true;
              }
            }
        }
      }
      const std::size_t covered = cover(c, r);
      if (covered == 0)
        continue; // the refined sphere adds nothing new: drop the candidate
      shape.centres.push_back(c);
      shape.radii.push_back(r);
      n_uncovered -= covered;
    }
    if (shape.n_spheres() == prm.max_spheres && prm.volume_tolerance > 0. &&
        n_uncovered <= prm.volume_tolerance * n_inside)
      stop_reason = "volume_tolerance";

    double inflation = 1.;
    if (prm.match_volume)
    {
      // The union volume grows continuously and monotonically with a common radius factor.
      const double target = mesh.signed_volume();
      auto         volume = [&](const double f) {
        std::vector<double> r = shape.radii;
        for (double &x : r)
          x *= f;
        return union_volume(shape.centres, r, 384);
      };
      double lo = 1., hi = 1.;
      while (volume(hi) < target && hi < 4.)
        hi *= 1.1;
      for (int it = 0; it < 40 && hi - lo > 1e-7; ++it)
      {
        const double mid = 0.5 * (lo + hi);
        (volume(mid) < target ? lo : hi) = mid;
      }
      inflation = 0.5 * (lo + hi);
      for (double &x : shape.radii)
        x *= inflation;
    }
    shape.fidelity = measure_fidelity(mesh, shape.centres, shape.radii, prm.n_surface_samples, prm.seed);
    char line[256];
    std::snprintf(line, sizeof line,
                  "fill: greedy maximum coverage of inscribed spheres, resolution %u voxels per d_eq "
                  "(voxel %.4g m), max_spheres %u, volume_tolerance %g, min_radius %g d_eq; stopped by %s "
                  "with %.2f %% of the solid's voxels uncovered",
                  prm.resolution, grid.h, prm.max_spheres, prm.volume_tolerance, prm.min_radius,
                  stop_reason.c_str(), 100. * n_uncovered / n_inside);
    shape.provenance.push_back(line);
    if (prm.match_volume)
    {
      std::snprintf(line, sizeof line, "radii inflated by %.5f to the mesh volume (spheres protrude)", inflation);
      shape.provenance.push_back(line);
    }
    return shape;
  }
} // namespace interlock::dem
