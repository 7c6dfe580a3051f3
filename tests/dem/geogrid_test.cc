// Geogrid sheets (dem/geogrid.h): lattice counts against hand counts in the 300 × 300 mm box of
// the seed study, apertures, rib lengths, the sphere chain along each rib, bond counts,
// six-fold symmetry of TG1, rotation, centring, clamp flags, and every input error.
//
// Tolerance for positions and lengths: 1e-9 m. The builder does exact lattice arithmetic, so
// the only error is double round-off (~1e-16 m on 0.3 m); 1e-9 m is far below anything
// physical and far above round-off.

#include <dem/geogrid.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

using namespace interlock::dem;

namespace
{
  constexpr double tol = 1e-9; // m, see the top of the file
  constexpr double box = 0.3;  // m, the seed's shear box

  GeogridSheet sheet_in_box(const GeogridGeometry &g, const double clamp = 0., const double angle = 0.)
  {
    return build_geogrid_sheet(g, -0.5 * box, 0.5 * box, -0.5 * box, 0.5 * box, 0., clamp, angle);
  }

  /** Angle of a rib direction in [0°, 180°) (a rib has no sense). */
  double undirected_degrees(const Vec3 &d)
  {
    double a = std::atan2(d.y, d.x) * 180. / M_PI;
    if (a < 0.)
      a += 180.;
    if (a >= 180. - 1e-7)
      a -= 180.;
    return a;
  }

  /** Sorted distinct values (to within tol). */
  std::vector<double> distinct(std::vector<double> v)
  {
    std::sort(v.begin(), v.end());
    std::vector<double> out;
    for (const double x : v)
      if (out.empty() || x - out.back() > tol)
        out.push_back(x);
    return out;
  }

  /** Perpendicular offsets of the rib lines whose direction is at @p degrees, distinct and sorted. */
  std::vector<double> rib_line_offsets(const GeogridSheet &s, const double degrees)
  {
    const double        a = degrees * M_PI / 180.;
    const Vec3          normal{-std::sin(a), std::cos(a), 0.};
    std::vector<double> offsets;
    for (const GeogridSheet::Rib &r : s.ribs)
      if (std::abs(undirected_degrees(r.direction) - degrees) < 1e-6)
        offsets.push_back(dot(s.centre[r.node_a], normal));
    return distinct(offsets);
  }

  /** EXPECT that @p f throws std::exception whose what(), with deal.II's line wrapping undone
   * (runs of white space become one space), contains every one of @p parts. */
  void expect_error(const std::function<void()> &f, const std::vector<std::string> &parts)
  {
    try
    {
      f();
      ADD_FAILURE() << "no exception; expected one mentioning '" << parts.front() << "'";
    }
    catch (const std::exception &e)
    {
      std::string what;
      for (const char c : std::string(e.what()))
        if (!std::isspace(static_cast<unsigned char>(c)))
          what += c;
        else if (!what.empty() && what.back() != ' ')
          what += ' ';
      for (const std::string &p : parts)
        EXPECT_NE(what.find(p), std::string::npos) << "missing '" << p << "' in: " << what;
    }
  }

  struct HandCount
  {
    const char  *preset;
    std::size_t  junctions, ribs;
    unsigned int spheres_per_rib[3]; // per lattice direction
    std::size_t  ribs_per_direction[3];
  };

  // Hand counts for the 300 × 300 mm box (see HandCountsIn300mmBox for the arithmetic).
  const HandCount hand_counts[] = {
    {"BG1", 64, 112, {20, 20, 0}, {56, 56, 0}},
    {"BG2", 108, 195, {20, 26, 0}, {99, 96, 0}},
    {"TG1", 68, 171, {23, 23, 23}, {59, 56, 56}},
  };
} // namespace


// The presets' numbers are the data-sheet values of literature.md (and the stated assumptions).
TEST(GeogridPreset, DataSheetValues)
{
  const GeogridGeometry bg1 = geogrid_preset("BG1");
  EXPECT_EQ(bg1.type, GeogridGeometry::Type::biaxial);
  EXPECT_NEAR(bg1.pitch_md(), 39e-3, tol) << "SS20 pitch 39 mm";
  EXPECT_NEAR(bg1.pitch_xmd(), 39e-3, tol) << "SS20 pitch 39 mm";
  EXPECT_NEAR(bg1.aperture_md, 36.8e-3, tol) << "pitch − rib width";
  EXPECT_NEAR(bg1.rib_width, 2.2e-3, tol);
  EXPECT_NEAR(bg1.rib_thickness, 1.1e-3, tol);
  EXPECT_NEAR(bg1.junction_thickness, 4.1e-3, tol);

  const GeogridGeometry bg2 = geogrid_preset("BG2");
  EXPECT_NEAR(bg2.aperture_md, 25e-3, tol) << "BX1100 aperture MD";
  EXPECT_NEAR(bg2.aperture_xmd, 33e-3, tol) << "BX1100 aperture XMD";
  EXPECT_NEAR(bg2.rib_thickness, 0.76e-3, tol) << "BX1100 minimum rib thickness";

  const GeogridGeometry tg1 = geogrid_preset("TG1");
  EXPECT_EQ(tg1.type, GeogridGeometry::Type::triaxial);
  EXPECT_NEAR(tg1.pitch, 40e-3, tol) << "TX160 pitch";
  EXPECT_NEAR(tg1.rib_width, 1.1e-3, tol) << "TX160 diagonal rib width";
  EXPECT_NEAR(tg1.rib_thickness, 1.8e-3, tol) << "TX160 diagonal rib depth";
  EXPECT_NEAR(tg1.junction_thickness, 3.1e-3, tol) << "TX160 node thickness";

  for (const GeogridGeometry &g : {bg1, bg2, tg1})
  {
    ASSERT_GE(g.provenance.size(), 4u) << g.name;
    bool says_no_dimensions = false;
    for (const std::string &line : g.provenance)
      says_no_dimensions |= line.find("gives no geogrid dimensions") != std::string::npos;
    EXPECT_TRUE(says_no_dimensions) << g.name << ": provenance must say the seed gives no dimensions";
  }
}

// Rib sphere diameter defaults to the area-equivalent √(4 w t / π); spacing to that diameter;
// n = max(1, round(clear / spacing)).
TEST(GeogridPreset, RibSphereRule)
{
  const GeogridGeometry bg1 = geogrid_preset("BG1");
  EXPECT_NEAR(bg1.rib_sphere_diameter_used(), std::sqrt(4. * 2.2e-3 * 1.1e-3 / M_PI), 1e-15);
  EXPECT_NEAR(bg1.rib_sphere_diameter_used(), 1.7553e-3, 1e-7) << "√(4 · 2.2 · 1.1 / π) mm";
  // clear 39 − 4.1 = 34.9 mm; 34.9 / 1.7553 = 19.88 → 20 spheres of 1.745 mm spacing.
  EXPECT_EQ(bg1.n_rib_spheres(39e-3), 20u);
  EXPECT_NEAR(bg1.rib_sphere_spacing_on(39e-3), 34.9e-3 / 20., tol);

  GeogridGeometry g = bg1;
  g.rib_sphere_diameter = 1e-3;
  g.rib_sphere_spacing  = 5e-3;
  EXPECT_NEAR(g.rib_sphere_diameter_used(), 1e-3, 1e-15) << "explicit diameter wins";
  EXPECT_EQ(g.n_rib_spheres(39e-3), 7u) << "34.9 / 5 = 6.98 → 7";
  g.rib_sphere_spacing = 50e-3;
  EXPECT_EQ(g.n_rib_spheres(39e-3), 1u) << "at least one rib sphere";
}

// Node, rib, sphere and bond counts in the seed's 300 × 300 mm box, against the lattice
// counted by hand:
// BG1: pitch 39 × 39 mm → ⌊300/39⌋ + 1 = 8 nodes per side, 64 nodes; 7 × 8 ribs each way;
//      clear 34.9 mm / 1.755 mm → 20 spheres per rib.
// BG2: pitch 26.52 (MD) × 34.52 (XMD) mm → 12 × 9 = 108 nodes; MD ribs 11 × 9 = 99 with
//      23.69 / 1.2128 → 20 spheres; XMD ribs 8 × 12 = 96 with 31.69 / 1.2128 → 26 spheres.
// TG1: rows 34.64 mm apart → ⌊300/34.64⌋ + 1 = 9 rows; the centre on a rib midpoint gives rows
//      of 8 (x = ±20, ±60, ±100, ±140 mm; 5 rows) and 7 (x = 0, ±40, ±80, ±120; 4 rows): 68
//      nodes (a node at the centre would give 5 × 7 + 4 × 8 = 67). 0° ribs 5 × 7 + 4 × 6 = 59;
//      60° and 120° ribs 7 per row pair × 8 = 56 each; clear 36.9 / 1.588 → 23 spheres.
TEST(GeogridSheet, HandCountsIn300mmBox)
{
  for (const HandCount &h : hand_counts)
  {
    const GeogridGeometry g = geogrid_preset(h.preset);
    const GeogridSheet    s = sheet_in_box(g);
    EXPECT_EQ(s.n_junctions(), h.junctions) << h.preset;
    EXPECT_EQ(s.n_ribs(), h.ribs) << h.preset;

    std::size_t expected_rib_spheres = 0, expected_bonds = 0, counted[3] = {0, 0, 0};
    const double family_degrees[3] = {0., g.type == GeogridGeometry::Type::biaxial ? 90. : 60., 120.};
    for (int d = 0; d < 3; ++d)
    {
      expected_rib_spheres += h.ribs_per_direction[d] * h.spheres_per_rib[d];
      expected_bonds += h.ribs_per_direction[d] * (h.spheres_per_rib[d] + 1);
    }
    for (const GeogridSheet::Rib &r : s.ribs)
      for (int d = 0; d < 3; ++d)
        counted[d] += std::abs(undirected_degrees(r.direction) - family_degrees[d]) < 1e-6;
    for (int d = 0; d < 3; ++d)
      EXPECT_EQ(counted[d], h.ribs_per_direction[d]) << h.preset << " ribs at " << family_degrees[d] << "°";
    EXPECT_EQ(s.n_spheres(), h.junctions + expected_rib_spheres) << h.preset;
    EXPECT_EQ(s.n_bonds(), expected_bonds) << h.preset;
    EXPECT_EQ(s.radius.size(), s.n_spheres());
    EXPECT_EQ(s.role.size(), s.n_spheres());
    EXPECT_EQ(s.on_edge.size(), s.n_spheres());
    std::printf("%s in 300 x 300 mm: %zu junctions + %zu rib spheres = %zu spheres, %zu ribs, %zu bonds: %s\n",
                h.preset, s.n_junctions(), s.n_spheres() - s.n_junctions(), s.n_spheres(), s.n_ribs(), s.n_bonds(),
                s.n_junctions() == h.junctions && s.n_bonds() == expected_bonds ? "as counted by hand" : "WRONG");
  }
}

// Junction spheres come first, with the junction thickness as diameter; rib spheres after,
// with the rib sphere diameter; all in the plane z = z0.
TEST(GeogridSheet, SphereLayout)
{
  const GeogridGeometry g = geogrid_preset("BG2");
  const GeogridSheet    s = build_geogrid_sheet(g, 0., 0.2, 0., 0.15, 0.1);
  for (std::size_t i = 0; i < s.n_spheres(); ++i)
  {
    const bool junction = i < s.n_junctions();
    EXPECT_EQ(s.role[i], junction ? GeogridSheet::Role::junction : GeogridSheet::Role::rib) << i;
    EXPECT_NEAR(2. * s.radius[i], junction ? 2.83e-3 : g.rib_sphere_diameter_used(), 1e-15) << i;
    EXPECT_NEAR(s.centre[i].z, 0.1, 1e-15) << i;
  }
}

// Aperture: the clear distance between neighbouring parallel ribs (centre-line spacing minus
// rib width) equals the input; for the triaxial grid the centre lines of a family are the
// triangle height pitch √3/2 apart.
TEST(GeogridSheet, ApertureEqualsInput)
{
  for (const char *name : {"BG1", "BG2"})
  {
    const GeogridGeometry     g        = geogrid_preset(name);
    const GeogridSheet        s        = sheet_in_box(g);
    const std::vector<double> md_lines = rib_line_offsets(s, 0.), xmd_lines = rib_line_offsets(s, 90.);
    ASSERT_GE(md_lines.size(), 2u);
    ASSERT_GE(xmd_lines.size(), 2u);
    // MD ribs (along x) bound the opening across (y); XMD ribs (along y) the one along x.
    for (std::size_t k = 1; k < md_lines.size(); ++k)
      EXPECT_NEAR(md_lines[k] - md_lines[k - 1] - g.rib_width, g.aperture_xmd, tol) << name;
    for (std::size_t k = 1; k < xmd_lines.size(); ++k)
      EXPECT_NEAR(xmd_lines[k] - xmd_lines[k - 1] - g.rib_width, g.aperture_md, tol) << name;
  }
  const GeogridGeometry g = geogrid_preset("TG1");
  const GeogridSheet    s = sheet_in_box(g);
  const double          height = 0.5 * std::sqrt(3.) * 40e-3;
  for (const double family : {0., 60., 120.})
  {
    const std::vector<double> lines = rib_line_offsets(s, family);
    ASSERT_GE(lines.size(), 2u) << family;
    for (std::size_t k = 1; k < lines.size(); ++k)
    {
      EXPECT_NEAR(lines[k] - lines[k - 1], height, tol) << "TG1 ribs at " << family << "°";
      EXPECT_NEAR(lines[k] - lines[k - 1] - g.rib_width, 33.54e-3, 1e-5) << "34.64 − 1.1 mm";
    }
  }
}

// Every rib's centre-to-centre length is the pitch of its direction; directions are unit.
TEST(GeogridSheet, RibLengthEqualsPitch)
{
  for (const char *name : {"BG1", "BG2", "TG1"})
  {
    const GeogridGeometry g = geogrid_preset(name);
    const GeogridSheet    s = sheet_in_box(g);
    for (const GeogridSheet::Rib &r : s.ribs)
    {
      const double a        = undirected_degrees(r.direction);
      const double expected = g.type == GeogridGeometry::Type::triaxial ? g.pitch
                              : std::abs(a - 90.) < 1e-6                 ? g.pitch_xmd()
                                                                         : g.pitch_md();
      EXPECT_NEAR(r.length, expected, tol) << name << " rib at " << a << "°";
      EXPECT_NEAR(norm(s.centre[r.node_b] - s.centre[r.node_a]), r.length, tol) << name;
      EXPECT_NEAR(norm(r.direction), 1., 1e-12) << name;
      EXPECT_EQ(s.role[r.node_a], GeogridSheet::Role::junction);
      EXPECT_EQ(s.role[r.node_b], GeogridSheet::Role::junction);
    }
  }
}

// Along each rib the bonds chain node_a – rib spheres – node_b; the rib spheres lie on the
// segment, neighbouring rib spheres c/n apart and the end ones d_j/2 + c/(2n) from the
// junction centres (c the clear length, n the rib sphere count); bonds = Σ (n + 1).
TEST(GeogridSheet, SphereChainAlongRibs)
{
  for (const char *name : {"BG1", "BG2", "TG1"})
  {
    const GeogridGeometry g = geogrid_preset(name);
    const GeogridSheet    s = sheet_in_box(g, 0., 0.2);
    std::size_t           expected_bonds = 0, b = 0;
    for (std::uint32_t r = 0; r < s.n_ribs(); ++r)
    {
      const GeogridSheet::Rib &rib  = s.ribs[r];
      const unsigned int       n    = g.n_rib_spheres(rib.length);
      const double             part = (rib.length - g.junction_sphere_diameter()) / n;
      expected_bonds += n + 1;
      ASSERT_LE(b + n + 1, s.n_bonds()) << name;
      EXPECT_EQ(s.bonds[b].a, rib.node_a) << name << " rib " << r;
      EXPECT_EQ(s.bonds[b + n].b, rib.node_b) << name << " rib " << r;
      for (unsigned int k = 0; k <= n; ++k)
      {
        const GeogridSheet::Bond &bond = s.bonds[b + k];
        EXPECT_EQ(bond.rib, r) << name;
        if (k > 0)
        {
          EXPECT_EQ(bond.a, s.bonds[b + k - 1].b) << name << ": a chain";
        }
        const double length   = norm(s.centre[bond.b] - s.centre[bond.a]);
        const double expected = (k == 0 || k == n) ? 0.5 * g.junction_sphere_diameter() + 0.5 * part : part;
        EXPECT_NEAR(length, expected, tol) << name << " rib " << r << " bond " << k;
        if (k < n)
        {
          EXPECT_EQ(s.role[bond.b], GeogridSheet::Role::rib) << name;
          const Vec3 from_a = s.centre[bond.b] - s.centre[rib.node_a];
          EXPECT_NEAR(norm(cross(from_a, rib.direction)), 0., tol) << name << ": on the rib's centre line";
        }
      }
      b += n + 1;
    }
    EXPECT_EQ(s.n_bonds(), expected_bonds) << name;
  }
  // BG1 in numbers: 20 spheres 1.745 mm apart (diameter 1.755 mm: 0.6 % overlap), end bonds
  // 4.1/2 + 1.745/2 = 2.9225 mm.
  const GeogridGeometry bg1 = geogrid_preset("BG1");
  EXPECT_NEAR(bg1.rib_sphere_spacing_on(39e-3), 1.745e-3, 1e-9);
  EXPECT_NEAR(0.5 * bg1.junction_sphere_diameter() + 0.5 * bg1.rib_sphere_spacing_on(39e-3), 2.9225e-3, 1e-9);
}

// Six-fold symmetry of TG1: every node whose six lattice neighbours are all in the box has
// exactly six ribs, 60° apart; no node has more. In the 300 mm box those are 3 rows × 6 plus
// 4 rows × 5 = 38 nodes.
TEST(GeogridSheet, TriaxialSixFoldSymmetry)
{
  const GeogridGeometry g = geogrid_preset("TG1");
  for (const double angle : {0., 0.37})
  {
    const GeogridSheet               s = sheet_in_box(g, 0., angle);
    std::vector<std::vector<double>> directions(s.n_junctions());
    for (const GeogridSheet::Rib &r : s.ribs)
    {
      directions[r.node_a].push_back(std::atan2(r.direction.y, r.direction.x));
      directions[r.node_b].push_back(std::atan2(-r.direction.y, -r.direction.x));
    }
    std::size_t six = 0;
    for (std::vector<double> &d : directions)
    {
      ASSERT_LE(d.size(), 6u);
      if (d.size() < 6)
        continue;
      ++six;
      std::sort(d.begin(), d.end());
      for (std::size_t k = 0; k < 6; ++k)
      {
        const double gap = (k < 5 ? d[k + 1] : d[0] + 2. * M_PI) - d[k];
        EXPECT_NEAR(gap, M_PI / 3., 1e-9) << "60° apart (round-off only)";
      }
    }
    if (angle == 0.)
    {
      EXPECT_EQ(six, 38u) << "hand count, see the comment";
    }
    // Any node farther than one pitch from every side has all six neighbours in the box.
    for (std::size_t i = 0; i < s.n_junctions(); ++i)
    {
      const Vec3  &p     = s.centre[i];
      const double inner = 0.5 * box - std::max(std::abs(p.x), std::abs(p.y));
      if (inner > g.pitch + tol)
      {
        EXPECT_EQ(directions[i].size(), 6u) << "interior node " << i << " at angle " << angle;
      }
    }
  }
}

// Rotation keeps the geometry: at any angle, rib lengths, the chain spacing and the rib
// directions (rotated by the angle) are those of the unrotated grid; a quarter turn of the
// square BG1 in the square box gives the same node set.
TEST(GeogridSheet, RotationKeepsDistances)
{
  for (const char *name : {"BG1", "TG1"})
  {
    const GeogridGeometry g     = geogrid_preset(name);
    const double          angle = 0.3; // rad
    const GeogridSheet    s     = sheet_in_box(g, 0., angle);
    const double          step  = g.type == GeogridGeometry::Type::biaxial ? 90. : 60.;
    const double          part  = g.rib_sphere_spacing_on(g.pitch_md());
    for (const GeogridSheet::Rib &r : s.ribs)
    {
      EXPECT_NEAR(r.length, g.pitch_md(), tol) << name;
      const double off = std::fmod(undirected_degrees(r.direction) - angle * 180. / M_PI + 360., step);
      EXPECT_LT(std::min(off, step - off), 1e-7) << name << ": a lattice direction turned by the angle";
    }
    for (const GeogridSheet::Bond &b : s.bonds)
    {
      const double length = norm(s.centre[b.b] - s.centre[b.a]);
      const bool   end    = s.role[b.a] == GeogridSheet::Role::junction || s.role[b.b] == GeogridSheet::Role::junction;
      EXPECT_NEAR(length, end ? 0.5 * g.junction_sphere_diameter() + 0.5 * part : part, tol) << name;
    }
    for (const Vec3 &p : s.centre)
      EXPECT_LE(std::max(std::abs(p.x), std::abs(p.y)), 0.5 * box + tol) << name << ": clipped to the box";
  }

  const GeogridGeometry g       = geogrid_preset("BG1");
  const GeogridSheet    flat    = sheet_in_box(g);
  const GeogridSheet    quarter = sheet_in_box(g, 0., 0.5 * M_PI);
  ASSERT_EQ(quarter.n_junctions(), flat.n_junctions());
  ASSERT_EQ(quarter.n_spheres(), flat.n_spheres());
  for (std::size_t i = 0; i < quarter.n_junctions(); ++i)
  {
    double nearest = 1.;
    for (std::size_t k = 0; k < flat.n_junctions(); ++k)
      nearest = std::min(nearest, norm(quarter.centre[i] - flat.centre[k]));
    EXPECT_LT(nearest, tol) << "quarter-turned node " << i;
  }
}

// Near-isotropy of TG1: what resists a shear along x is, to first order, the ribs' length
// projected across it, P = Σ L |d_y| / Σ L. For an infinite lattice sheared at θ to MD,
// P = (|sin θ| + |cos θ|) / 2 for the square BG1 (max/min √2 = 1.414 over 0–90°) and
// Σ_k |sin(θ + k 60°)| / 3 for TG1 (max/min 2/√3 = 1.155). Sheets cut from the 300 mm box at
// θ = 0°, 5°, …, 90° must give P within 2.5 % of the lattice value at every angle: the
// clipped edges bias the rib families by a few ribs in ~60 (TG1 at 0°: 59 ribs at 0° against
// 56 at ±60°, which moves P by 1.8 %; 0.55 % in a 1 m box).
TEST(GeogridSheet, TriaxialNearIsotropy)
{
  for (const char *name : {"BG1", "TG1"})
  {
    const GeogridGeometry g         = geogrid_preset(name);
    const bool            triaxial  = g.type == GeogridGeometry::Type::triaxial;
    double                lowest    = 1., highest = 0., worst = 0.;
    double                xx_spread = 0.;
    for (int degrees = 0; degrees <= 90; degrees += 5)
    {
      const double       theta = degrees * M_PI / 180.;
      const GeogridSheet s     = sheet_in_box(g, 0., theta);
      double             projected = 0., total = 0., xx = 0.;
      for (const GeogridSheet::Rib &r : s.ribs)
      {
        projected += r.length * std::abs(r.direction.y);
        xx += r.length * r.direction.x * r.direction.x;
        total += r.length;
      }
      const double lattice =
        triaxial ? (std::abs(std::sin(theta)) + std::abs(std::sin(theta + M_PI / 3.)) +
                    std::abs(std::sin(theta + 2. * M_PI / 3.))) / 3.
                 : 0.5 * (std::abs(std::sin(theta)) + std::abs(std::cos(theta)));
      EXPECT_NEAR(projected / total / lattice, 1., 0.025) << name << " at " << degrees << "°";
      worst     = std::max(worst, std::abs(projected / total / lattice - 1.));
      lowest    = std::min(lowest, projected / total);
      highest   = std::max(highest, projected / total);
      xx_spread = std::max(xx_spread, std::abs(xx / total - 0.5));
    }
    // Both lattices have an isotropic second-order rib fabric (Σ d⊗d ∝ I); only the edge
    // clipping spoils it, by a few %.
    EXPECT_LT(xx_spread, 0.03) << name;
    std::printf("%s: projected rib length across the shear varies x%.3f over 0-90 deg (lattice %.3f), "
                "within %.1f %% of the lattice at every angle; rib fabric within %.3f of isotropic: %s\n",
                name, highest / lowest, triaxial ? 2. / std::sqrt(3.) : std::sqrt(2.), 100. * worst, xx_spread,
                worst < 0.025 && xx_spread < 0.03 ? "as the lattice" : "WRONG");
  }
}

// The sheet is centred: the sphere centres are symmetric under the half-turn about the
// rectangle's centre (so their centroid and bounding box are centred), also off the origin,
// for an odd rectangle and at an angle.
TEST(GeogridSheet, CentredInRectangle)
{
  struct Case
  {
    const char *name;
    double      x0, x1, y0, y1, angle;
  };
  for (const Case &c : {Case{"BG1", 0.10, 0.40, -0.20, 0.10, 0.}, Case{"BG2", 0.0, 0.25, 0.0, 0.31, 0.},
                        Case{"TG1", 0.10, 0.40, -0.20, 0.10, 0.}, Case{"TG1", -0.05, 0.21, 0.0, 0.17, 0.2}})
  {
    const GeogridSheet s  = build_geogrid_sheet(geogrid_preset(c.name), c.x0, c.x1, c.y0, c.y1, 0., 0., c.angle);
    const Vec3         mid{0.5 * (c.x0 + c.x1), 0.5 * (c.y0 + c.y1), 0.};
    Vec3               sum;
    Vec3               low{1e9, 1e9, 0.}, high{-1e9, -1e9, 0.};
    for (const Vec3 &p : s.centre)
    {
      sum += p;
      low  = {std::min(low.x, p.x), std::min(low.y, p.y), 0.};
      high = {std::max(high.x, p.x), std::max(high.y, p.y), 0.};
    }
    const Vec3 centroid = (1. / s.n_spheres()) * sum;
    EXPECT_NEAR(centroid.x, mid.x, tol) << c.name;
    EXPECT_NEAR(centroid.y, mid.y, tol) << c.name;
    EXPECT_NEAR(0.5 * (low.x + high.x), mid.x, tol) << c.name;
    EXPECT_NEAR(0.5 * (low.y + high.y), mid.y, tol) << c.name;
    // Half-turn symmetry, sphere by sphere: the image of every centre is a centre.
    std::size_t unmatched = 0;
    for (const Vec3 &p : s.centre)
    {
      const Vec3 image{2. * mid.x - p.x, 2. * mid.y - p.y, p.z};
      double     nearest = 1.;
      for (const Vec3 &q : s.centre)
        nearest = std::min(nearest, norm_square(q - image));
      unmatched += nearest > tol * tol;
    }
    EXPECT_EQ(unmatched, 0u) << c.name << ": half-turn symmetric";
  }
}

// Clamp flags: a sphere is on_edge exactly when its centre is closer than the clamp width to a
// side. BG1 in the 300 mm box, 20 mm clamp: the outer node lines (±136.5 mm, 13.5 mm from the
// wall) are flagged, the next (±97.5 mm) not: 64 − 6 × 6 = 28 junctions; rib spheres: the 4
// outer lines (4 × 7 × 20 = 560) and 3 per rib end beyond 130 mm on the 12 inner lines (72).
TEST(GeogridSheet, ClampFlags)
{
  const GeogridGeometry g = geogrid_preset("BG1");
  const GeogridSheet    s = sheet_in_box(g, 0.02);
  std::size_t           junctions = 0, ribs = 0;
  for (std::size_t i = 0; i < s.n_spheres(); ++i)
  {
    const Vec3  &p       = s.centre[i];
    const double to_edge = 0.5 * box - std::max(std::abs(p.x), std::abs(p.y));
    EXPECT_EQ(s.on_edge[i] == 1, to_edge < 0.02) << "sphere " << i << " " << to_edge;
    if (s.on_edge[i])
      ++(s.role[i] == GeogridSheet::Role::junction ? junctions : ribs);
  }
  EXPECT_EQ(junctions, 28u);
  EXPECT_EQ(ribs, 632u);

  const GeogridSheet free_sheet = sheet_in_box(g, 0.);
  EXPECT_EQ(std::count(free_sheet.on_edge.begin(), free_sheet.on_edge.end(), 1), 0) << "no clamp, no flags";
}

// clamp_outside(): a sheet built a pitch beyond the 300 mm box and cut to it. For every preset:
// each kept rib reaches into the box with its whole bond chain (n + 1 bonds, junction ends),
// no sphere inside the box is lost, on_edge marks exactly the spheres outside, and every side
// is crossed by bonds (the clamp holds the grid on all four sides). BG1 by hand: the 39 mm
// lattice over ±(189 mm + r_j) keeps the aperture-centred 10 × 10 nodes (±19.5 … ±175.5 mm);
// the corners' ribs and the two outer lines' ribs lie wholly outside, so 8 × 8 inner + 4 × 8
// outer junctions = 96 and 2 × 8 × 7 inner + 4 × 8 crossing ribs = 144, each 20 rib spheres.
TEST(GeogridSheet, ClampOutsideTheBox)
{
  for (const char *name : {"BG1", "BG2", "TG1"})
  {
    SCOPED_TRACE(name);
    const GeogridGeometry g      = geogrid_preset(name);
    const double          beyond = 0.5 * box + std::max(g.pitch_md(), g.pitch_xmd()) + 0.5 * g.junction_sphere_diameter();
    const GeogridSheet    full   = build_geogrid_sheet(g, -beyond, beyond, -beyond, beyond, 0.);
    const GeogridSheet    s      = clamp_outside(full, -0.5 * box, 0.5 * box, -0.5 * box, 0.5 * box);
    const auto inside = [](const Vec3 &p) { return std::max(std::abs(p.x), std::abs(p.y)) <= 0.5 * box; };

    std::size_t inside_full = 0, inside_kept = 0;
    for (const Vec3 &p : full.centre)
      inside_full += inside(p);
    for (std::size_t i = 0; i < s.n_spheres(); ++i)
    {
      inside_kept += inside(s.centre[i]);
      EXPECT_EQ(s.on_edge[i] == 1, !inside(s.centre[i])) << "sphere " << i;
    }
    EXPECT_EQ(inside_kept, inside_full) << "no sphere inside the box is lost";
    EXPECT_GT(s.n_spheres(), inside_kept) << "the clamp lies outside";
    EXPECT_TRUE(std::is_sorted(s.role.begin(), s.role.end())) << "junctions first";

    std::vector<std::size_t> bonds_of(s.n_ribs(), 0), inside_of(s.n_ribs(), 0);
    double                   crossing[4] = {0., 0., 0., 0.}; // −x, +x, −y, +y
    for (const GeogridSheet::Bond &b : s.bonds)
    {
      ASSERT_LT(b.rib, s.n_ribs());
      ++bonds_of[b.rib];
      inside_of[b.rib] += inside(s.centre[b.a]) + inside(s.centre[b.b]);
      const Vec3 &p = s.centre[b.a], &q = s.centre[b.b];
      crossing[0] += (p.x < -0.5 * box) != (q.x < -0.5 * box);
      crossing[1] += (p.x > 0.5 * box) != (q.x > 0.5 * box);
      crossing[2] += (p.y < -0.5 * box) != (q.y < -0.5 * box);
      crossing[3] += (p.y > 0.5 * box) != (q.y > 0.5 * box);
    }
    for (std::size_t r = 0; r < s.n_ribs(); ++r)
    {
      const GeogridSheet::Rib &rib = s.ribs[r];
      EXPECT_EQ(s.role[rib.node_a], GeogridSheet::Role::junction);
      EXPECT_EQ(s.role[rib.node_b], GeogridSheet::Role::junction);
      EXPECT_NEAR(norm(s.centre[rib.node_b] - s.centre[rib.node_a]), rib.length, tol);
      EXPECT_EQ(bonds_of[r], g.n_rib_spheres(rib.length) + 1) << "rib " << r << " keeps its whole chain";
      EXPECT_GT(inside_of[r], 0u) << "rib " << r << " reaches into the box";
    }
    for (int side = 0; side < 4; ++side)
      EXPECT_GE(crossing[side], 4.) << "side " << side << " is crossed by the grid";

    if (std::string(name) == "BG1")
    {
      EXPECT_EQ(s.n_junctions(), 96u);
      EXPECT_EQ(s.n_ribs(), 144u);
      EXPECT_EQ(s.n_spheres(), 96u + 144u * 20u);
      EXPECT_EQ(s.n_bonds(), 144u * 21u);
    }
  }
  EXPECT_THROW(clamp_outside(sheet_in_box(geogrid_preset("BG1")), 1., 2., 1., 2.), std::exception)
    << "no rib reaches into a rectangle beside the sheet";
}

// Each input error a user can make throws, naming the .prm entry (or what to fix).
TEST(GeogridErrors, NameTheEntry)
{
  const GeogridGeometry bg1 = geogrid_preset("BG1"), tg1 = geogrid_preset("TG1");
  const auto with = [](GeogridGeometry g, const std::function<void(GeogridGeometry &)> &change) {
    change(g);
    return g;
  };
  const auto validating = [](const GeogridGeometry &g) { return [g] { g.validate(); }; };

  expect_error([] { geogrid_preset("SS20"); }, {"Geogrid/Preset", "'SS20'", "BG1", "BG2", "TG1"});
  expect_error(validating(with(bg1, [](auto &g) { g.rib_width = -1e-3; })),
               {"Geogrid/Rib width must be > 0 mm, got -1 mm", "BG1"});
  expect_error(validating(with(bg1, [](auto &g) { g.rib_thickness = 0.; })), {"Geogrid/Rib thickness"});
  expect_error(validating(with(bg1, [](auto &g) { g.aperture_md = 0.; })), {"Geogrid/Aperture MD", "biaxial"});
  expect_error(validating(with(bg1, [](auto &g) { g.aperture_xmd = NAN; })), {"Geogrid/Aperture XMD"});
  expect_error(validating(with(tg1, [](auto &g) { g.pitch = -0.04; })), {"Geogrid/Pitch", "triaxial"});
  expect_error(validating(with(bg1, [](auto &g) { g.junction_size = 0.; })), {"Geogrid/Junction size"});
  expect_error(validating(with(bg1, [](auto &g) { g.junction_size = 0.05; })),
               {"Geogrid/Junction size", "smaller than the node spacing 39 mm"});
  expect_error(validating(with(bg1, [](auto &g) { g.junction_thickness = 0.; })), {"Geogrid/Junction thickness"});
  expect_error(validating(with(bg1, [](auto &g) { g.junction_thickness = 0.04; })),
               {"Geogrid/Junction thickness", "40 mm", "node spacing 39 mm"});
  expect_error(validating(with(bg1, [](auto &g) { g.rib_sphere_diameter = -1e-3; })),
               {"Geogrid/Rib sphere diameter"});
  expect_error(validating(with(bg1, [](auto &g) { g.rib_sphere_spacing = -1e-3; })),
               {"Geogrid/Rib sphere spacing"});
  expect_error(validating(with(bg1, [](auto &g) { g.rib_sphere_spacing = 1e-6; })),
               {"Geogrid/Rib sphere spacing", "more than 1000", "units"});
  expect_error(validating(with(tg1, [](auto &g) { g.rib_width = 0.035; })),
               {"Geogrid/Rib width", "triangle height", "34.64 mm"});

  expect_error([&] { build_geogrid_sheet(bg1, 0.3, 0., 0., 0.3, 0.); }, {"rectangle", "x1 > x0"});
  expect_error([&] { build_geogrid_sheet(bg1, 0., 0.3, 0., 0.3, 0., -0.01); }, {"clamp width", ">= 0"});
  expect_error([&] { build_geogrid_sheet(bg1, 0., 0.3, 0., 0.3, 0., 0., NAN); }, {"angle"});
  expect_error([&] { build_geogrid_sheet(bg1, 0., 0.03, 0., 0.03, 0.); }, {"no complete rib", "30 x 30 mm"});
  expect_error([&] { build_geogrid_sheet(bg1, 0., 300., 0., 300., 0.); }, {"too large", "units"});
  expect_error([&] { build_geogrid_sheet(with(bg1, [](auto &g) { g.rib_width = 0.; }), 0., 0.3, 0., 0.3, 0.); },
               {"Geogrid/Rib width"});
}
