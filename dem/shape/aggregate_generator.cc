#include <dem/shape/aggregate_generator.h>
#include <dem/shape/random.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

namespace interlock::dem
{
  using dealii::ExcMessage;

  namespace
  {
    struct HullFace
    {
      unsigned int v[3];
      Vec3         normal; // unit, outward
      double       offset; // normal · x on the plane
      bool         alive = true;
    };

    HullFace make_face(const std::vector<Vec3> &p, const unsigned int a, const unsigned int b, const unsigned int c)
    {
      HullFace f;
      f.v[0]        = a;
      f.v[1]        = b;
      f.v[2]        = c;
      const Vec3 n  = cross(p[b] - p[a], p[c] - p[a]);
      f.normal      = (1. / norm(n)) * n;
      f.offset      = dot(f.normal, p[a]);
      return f;
    }
  } // namespace

  SurfaceMesh convex_hull(const std::vector<Vec3> &p, const std::string &name)
  {
    AssertThrow(p.size() >= 4, ExcMessage("convex_hull '" + name + "': needs at least 4 points, got " +
                                          std::to_string(p.size()) + "."));
    for (const Vec3 &x : p)
      AssertThrow(is_finite(x), ExcMessage("convex_hull '" + name + "': a point has a non-finite coordinate."));
    Vec3 lo = p[0], hi = p[0];
    for (const Vec3 &x : p)
      for (int k = 0; k < 3; ++k)
      {
        lo[k] = std::min(lo[k], x[k]);
        hi[k] = std::max(hi[k], x[k]);
      }
    const double size = norm(hi - lo);
    const double eps  = 1e-12 * size;

    // Initial tetrahedron from extreme points: the lowest x, the farthest from it, the farthest
    // from their line, the farthest from their plane.
    unsigned int i0 = 0;
    for (unsigned int i = 1; i < p.size(); ++i)
      if (p[i].x < p[i0].x)
        i0 = i;
    unsigned int i1 = i0;
    for (unsigned int i = 0; i < p.size(); ++i)
      if (norm_square(p[i] - p[i0]) > norm_square(p[i1] - p[i0]))
        i1 = i;
    const Vec3   axis = p[i1] - p[i0];
    unsigned int i2   = i0;
    double       best = 0.;
    for (unsigned int i = 0; i < p.size(); ++i)
    {
      const double d = norm(cross(p[i] - p[i0], axis));
      if (d > best)
      {
        best = d;
        i2   = i;
      }
    }
    AssertThrow(best > eps * norm(axis) && norm(axis) > eps,
                ExcMessage("convex_hull '" + name + "': all points are (nearly) on one line."));
    const Vec3   n0 = cross(p[i1] - p[i0], p[i2] - p[i0]);
    unsigned int i3 = i0;
    best            = 0.;
    for (unsigned int i = 0; i < p.size(); ++i)
    {
      const double d = std::abs(dot(p[i] - p[i0], n0)) / norm(n0);
      if (d > best)
      {
        best = d;
        i3   = i;
      }
    }
    AssertThrow(best > 1e-9 * size, ExcMessage("convex_hull '" + name + "': all points are (nearly) in one plane."));
    if (dot(p[i3] - p[i0], n0) > 0.)
      std::swap(i1, i2); // make (i0, i1, i2) face away from i3

    std::vector<HullFace> faces = {make_face(p, i0, i1, i2), make_face(p, i0, i3, i1), make_face(p, i1, i3, i2),
                                   make_face(p, i2, i3, i0)};
    std::vector<char> used(p.size(), 0);
    used[i0] = used[i1] = used[i2] = used[i3] = 1;

    std::map<std::pair<unsigned int, unsigned int>, int> edges;
    for (unsigned int i = 0; i < p.size(); ++i)
    {
      if (used[i])
        continue;
      // Faces that see the point; their boundary (edges not shared by two visible faces) is
      // the horizon, which is joined to the point.
      edges.clear();
      bool any = false;
      for (HullFace &f : faces)
        if (f.alive && dot(f.normal, p[i]) - f.offset > eps)
        {
          any     = true;
          f.alive = false;
          for (int k = 0; k < 3; ++k)
            edges[{f.v[k], f.v[(k + 1) % 3]}] += 1;
        }
      if (!any)
        continue; // inside the current hull
      used[i] = 1;
      for (const auto &[e, count] : edges)
        if (edges.find({e.second, e.first}) == edges.end())
          faces.push_back(make_face(p, e.first, e.second, i));
      faces.erase(std::remove_if(faces.begin(), faces.end(), [](const HullFace &f) { return !f.alive; }), faces.end());
    }

    std::vector<int>  index(p.size(), -1);
    std::vector<Vec3> vertices;
    std::vector<SurfaceMesh::Triangle> triangles;
    for (const HullFace &f : faces)
    {
      SurfaceMesh::Triangle t;
      for (int k = 0; k < 3; ++k)
      {
        if (index[f.v[k]] < 0)
        {
          index[f.v[k]] = static_cast<int>(vertices.size());
          vertices.push_back(p[f.v[k]]);
        }
        t[k] = static_cast<unsigned int>(index[f.v[k]]);
      }
      triangles.push_back(t);
    }
    return SurfaceMesh(std::move(vertices), std::move(triangles), name);
  }

  std::string Aggregate::description() const
  {
    char line[400];
    std::snprintf(line, sizeof line,
                  "convex aggregate: requested I/L %.3f S/I %.3f angularity %.3f, %u points, seed %llu; achieved "
                  "I/L %.3f S/I %.3f (L:I:S = %.3f:%.3f:%.3f of d_eq), sphericity %.3f, %u hull vertices, %u triangles",
                  parameters.elongation, parameters.flatness, parameters.angularity, parameters.n_points,
                  static_cast<unsigned long long>(parameters.seed), achieved.elongation(), achieved.flatness(),
                  achieved.longest / parameters.equivalent_diameter, achieved.intermediate / parameters.equivalent_diameter,
                  achieved.shortest / parameters.equivalent_diameter, sphericity, mesh.n_vertices(),
                  mesh.n_triangles());
    return line;
  }

  Aggregate generate_aggregate(const AggregateParameters &prm)
  {
    const std::string where = "generate_aggregate: ";
    AssertThrow(prm.elongation > 0.2 && prm.elongation <= 1.,
                ExcMessage(where + "elongation I/L must be in (0.2, 1]."));
    AssertThrow(prm.flatness > 0.2 && prm.flatness <= 1., ExcMessage(where + "flatness S/I must be in (0.2, 1]."));
    AssertThrow(prm.angularity >= 0. && prm.angularity <= 0.5, ExcMessage(where + "angularity must be in [0, 0.5]."));
    AssertThrow(prm.n_points >= 8 && prm.n_points <= 10000,
                ExcMessage(where + "n_points " + std::to_string(prm.n_points) + " is outside 8..10000."));
    AssertThrow(prm.equivalent_diameter > 0., ExcMessage(where + "equivalent_diameter must be > 0 (m)."));
    AssertThrow(prm.tolerance > 0., ExcMessage(where + "tolerance must be > 0."));

    // The random part, drawn once: unit directions and radial factors.
    shape::Random     random(prm.seed);
    std::vector<Vec3> direction(prm.n_points);
    std::vector<double> factor(prm.n_points);
    for (unsigned int i = 0; i < prm.n_points; ++i)
    {
      Vec3 u;
      do
        u = {random.normal(), random.normal(), random.normal()};
      while (norm(u) < 1e-6);
      direction[i] = (1. / norm(u)) * u;
      factor[i]    = 1. + prm.angularity * random.uniform(-1., 1.);
    }

    // Hull of the perturbed ellipsoid points, moved to its principal frame; then stretched
    // along its principal axes so that the extents have exactly the requested ratios. A
    // stretch along principal axes keeps them principal (the products of inertia stay zero),
    // maps the hull of the points to the hull of the stretched points and keeps it convex, so
    // one correction is exact up to round-off; a second catches a change of axis order.
    std::vector<Vec3> points(prm.n_points);
    for (unsigned int i = 0; i < prm.n_points; ++i)
      points[i] = factor[i] * Vec3{direction[i].x, prm.elongation * direction[i].y,
                                   prm.elongation * prm.flatness * direction[i].z};
    Aggregate best;
    best.parameters = prm;
    best.mesh       = to_principal_frame(convex_hull(points, "aggregate"), prm.equivalent_diameter);
    for (unsigned int it = 1; it <= 4; ++it)
    {
      best.achieved   = principal_extents(best.mesh);
      best.iterations = it;
      const double error = std::max(std::abs(best.achieved.elongation() - prm.elongation),
                                    std::abs(best.achieved.flatness() - prm.flatness));
      best.converged     = error <= prm.tolerance;
      if (error <= 1e-12)
        break;
      const double sy = prm.elongation * best.achieved.longest / best.achieved.intermediate;
      const double sz = prm.elongation * prm.flatness * best.achieved.longest / best.achieved.shortest;
      best.mesh.transform({{{{1., 0., 0.}}, {{0., sy, 0.}}, {{0., 0., sz}}}}, {});
      best.mesh = to_principal_frame(best.mesh, prm.equivalent_diameter);
    }
    best.achieved   = principal_extents(best.mesh);
    best.converged  = std::abs(best.achieved.elongation() - prm.elongation) <= prm.tolerance &&
                     std::abs(best.achieved.flatness() - prm.flatness) <= prm.tolerance;
    best.sphericity = sphericity(best.mesh);
    best.mesh.validate();
    char name[128];
    std::snprintf(name, sizeof name, "aggregate_e%03.0f_f%03.0f_a%03.0f_n%u_s%llu", 100. * prm.elongation,
                  100. * prm.flatness, 100. * prm.angularity, prm.n_points, static_cast<unsigned long long>(prm.seed));
    best.mesh.set_name(name);
    return best;
  }

  std::vector<TemplateSpecification> capping_template_library()
  {
    // name, I/L, S/I, angularity, points, seed. Crushed basalt capping: most grains have
    // I/L and S/I of 0.6–0.8 (cubical crusher product); a few elongated or flaky ones.
    struct Row
    {
      const char   *name;
      double        e, f, a;
      unsigned int  n;
      std::uint64_t seed;
    };
    const Row rows[] = {{"basalt_equant", 0.85, 0.85, 0.10, 40, 101},
                        {"basalt_typical_a", 0.72, 0.72, 0.15, 40, 102},
                        {"basalt_typical_b", 0.72, 0.72, 0.15, 40, 103},
                        {"basalt_elongated", 0.58, 0.80, 0.15, 40, 104},
                        {"basalt_flat", 0.80, 0.58, 0.15, 40, 105},
                        {"basalt_elongated_flat", 0.60, 0.60, 0.15, 40, 106},
                        {"basalt_angular", 0.72, 0.72, 0.30, 24, 107},
                        {"basalt_rounded", 0.80, 0.80, 0.05, 200, 108}};
    std::vector<TemplateSpecification> out;
    for (const Row &r : rows)
    {
      TemplateSpecification s;
      s.name                 = r.name;
      s.aggregate.elongation = r.e;
      s.aggregate.flatness   = r.f;
      s.aggregate.angularity = r.a;
      s.aggregate.n_points   = r.n;
      s.aggregate.seed       = r.seed;
      s.sphere_counts        = {8, 20};
      out.push_back(s);
    }
    return out;
  }

  ClumpShape make_template(const TemplateSpecification &specification, const unsigned int n_spheres,
                           SurfaceMesh *hull)
  {
    AggregateParameters prm = specification.aggregate;
    prm.equivalent_diameter = 1.;
    const Aggregate a       = generate_aggregate(prm);
    SphereFillParameters fill;
    fill.max_spheres = n_spheres;
    ClumpShape shape = fill_with_spheres(a.mesh, fill);
    char       name[160];
    std::snprintf(name, sizeof name, "%s_s%02u", specification.name.c_str(), n_spheres);
    shape.name = name;
    shape.provenance.insert(shape.provenance.begin(), a.description());
    shape.provenance.insert(shape.provenance.begin(),
                            "Interlock generate_aggregate + fill_with_spheres (dem/shape); frame: centroid at the "
                            "origin, L along x, I along y, S along z; unit equivalent-sphere diameter");
    if (hull != nullptr)
    {
      *hull = a.mesh;
      hull->set_name(specification.name);
    }
    return shape;
  }
} // namespace interlock::dem
