#ifndef interlock_dem_shape_surface_mesh_h
#define interlock_dem_shape_surface_mesh_h

#include <dem/vec3.h>

#include <array>
#include <string>
#include <vector>

namespace interlock::dem
{
  /**
   * Volume, centroid and inertia tensor of a homogeneous solid of unit density. Multiply
   * @p volume and @p inertia by the density (kg/m³) for the mass (kg) and the inertia (kg m²).
   */
  struct SolidProperties
  {
    double volume = 0.; ///< m³
    Vec3   centroid;    ///< m
    /** Inertia tensor about the centroid, I_ij = ∫ (|x|² δ_ij − x_i x_j) dV, in m⁵. */
    std::array<std::array<double, 3>, 3> inertia{};
  };

  /**
   * What SurfaceMesh::check() found. Counts are over edges (an edge is an unordered vertex
   * pair) or triangles; `first_*` is the index of one offending triangle, or -1.
   */
  struct MeshCheck
  {
    unsigned int n_nonfinite_vertices     = 0;
    unsigned int n_degenerate_triangles   = 0; ///< zero area, or a repeated vertex
    unsigned int n_boundary_edges         = 0; ///< used by one triangle: the mesh has holes
    unsigned int n_nonmanifold_edges      = 0; ///< used by more than two triangles
    unsigned int n_inconsistent_edges     = 0; ///< two triangles traverse it in the same direction
    unsigned int n_shells                 = 0; ///< edge-connected components of triangles
    int          first_degenerate         = -1;
    int          first_boundary           = -1;
    int          first_nonmanifold        = -1;
    int          first_inconsistent       = -1;
    double       signed_volume            = 0.; ///< m³; negative: normals point inward

    /** True if the mesh bounds one solid with outward normals. */
    bool is_valid_solid() const
    {
      return n_nonfinite_vertices == 0 && n_degenerate_triangles == 0 && n_boundary_edges == 0 &&
             n_nonmanifold_edges == 0 && n_inconsistent_edges == 0 && n_shells == 1 &&
             signed_volume > 0.;
    }
  };

  /** Options for reading surface meshes. */
  struct MeshReadOptions
  {
    /**
     * Vertices closer than this fraction of the bounding-box diagonal are merged (STL stores
     * every triangle's corners separately; OBJ exporters duplicate vertices at texture seams).
     * 0 merges only bit-identical coordinates. Range [0, 1e-2].
     */
    double weld_tolerance = 1e-6;
    /**
     * A closed mesh whose normals all point inward (negative enclosed volume) is an error by
     * default, because it usually means the exporter wrote the triangles clockwise. With this
     * flag such a mesh is accepted and its triangles are re-ordered to point outward.
     */
    bool flip_inverted = false;
    /** Check that the mesh is one closed, consistently outward-oriented solid (validate()). */
    bool validate = true;
  };

  /**
   * A closed triangulated surface: the boundary of one particle (a laser scan, a generated
   * aggregate). Triangles list vertex indices counter-clockwise seen from outside, so that
   * (b − a) × (c − a) points outward (the STL and OBJ convention). Coordinates in m.
   *
   * A mesh built in memory is not checked until validate() is called; the readers validate by
   * default. Every message names the mesh (the file it was read from) and, for text formats,
   * the line of the offending triangle.
   */
  class SurfaceMesh
  {
  public:
    using Triangle = std::array<unsigned int, 3>;

    SurfaceMesh() = default;

    /**
     * A mesh from vertices (m) and triangles. @p name is used in messages (a file path or a
     * label). @p triangle_lines optionally gives, per triangle, the line of the source file it
     * came from (for messages).
     */
    SurfaceMesh(std::vector<Vec3> vertices, std::vector<Triangle> triangles, std::string name = "mesh",
                std::vector<unsigned int> triangle_lines = {});

    /**
     * A mesh from a triangle soup (three corners per triangle, as STL stores them), merging
     * corners closer than @p weld_tolerance times the bounding-box diagonal. Vertices are
     * numbered in order of first appearance.
     */
    static SurfaceMesh from_triangle_soup(const std::vector<std::array<Vec3, 3>> &corners,
                                          double weld_tolerance, std::string name = "mesh",
                                          std::vector<unsigned int> triangle_lines = {});

    const std::vector<Vec3>     &vertices() const { return vertices_; }
    const std::vector<Triangle> &triangles() const { return triangles_; }
    unsigned int n_vertices() const { return static_cast<unsigned int>(vertices_.size()); }
    unsigned int n_triangles() const { return static_cast<unsigned int>(triangles_.size()); }
    const std::string &name() const { return name_; }
    void               set_name(const std::string &name) { name_ = name; }

    /** Corner @p k (0..2) of triangle @p t (m). */
    const Vec3 &corner(unsigned int t, int k) const { return vertices_[triangles_[t][k]]; }

    /** (b − a) × (c − a) of triangle @p t: outward normal, length twice the area (m²). */
    Vec3 area_normal(unsigned int t) const;

    /** Total surface area (m²). */
    double surface_area() const;

    /** Signed enclosed volume (m³), positive for outward normals (divergence theorem). */
    double signed_volume() const;

    /**
     * Volume, centroid and inertia of the enclosed homogeneous solid, in closed form by the
     * divergence theorem over the triangles: Eberly (2002), "Polyhedral Mass Properties
     * (Revisited)", Geometric Tools, after Mirtich (1996), J. Graphics Tools 1(2):31–50. The
     * integrals are taken about the vertex mean so that a particle far from the origin keeps
     * its digits. Requires a closed, outward-oriented mesh (validate()).
     */
    SolidProperties solid_properties() const;

    /** Diameter of the sphere of the same volume, (6 V / π)^(1/3) (m). */
    double equivalent_diameter() const;

    /** Axis-aligned bounding box of the vertices: {lo, hi} (m). */
    std::array<Vec3, 2> bounding_box() const;

    /** The 1-based line of the source file triangle @p t came from, or 0 if unknown. */
    unsigned int source_line(unsigned int t) const;

    /** Count what is wrong with the mesh as a boundary of one solid; never throws. */
    MeshCheck check() const;

    /**
     * Throw (dealii::ExcMessage) unless the mesh is one closed solid with outward normals:
     * finite coordinates, at least four triangles, no degenerate triangles, every edge shared
     * by exactly two triangles that traverse it in opposite directions, one shell, positive
     * volume. The message names the mesh, the offending triangle (and source line) and a fix.
     */
    void validate() const;

    /** Reverse every triangle (normals that pointed inward point outward, and vice versa). */
    void flip_orientation();

    /** x ← R x + t for every vertex, with R a rotation (rows R[i]) and t in m. */
    void transform(const std::array<std::array<double, 3>, 3> &rotation, const Vec3 &translation);

    /** Scale every coordinate by @p factor (> 0) about the origin. */
    void scale(double factor);

  private:
    std::vector<Vec3>         vertices_;
    std::vector<Triangle>     triangles_;
    std::string               name_ = "mesh";
    std::vector<unsigned int> triangle_lines_;
  };

  /**
   * Read an STL file, ASCII or binary. Binary is recognised by its size, 84 + 50 n bytes for
   * the n triangles announced at byte 80 (binary files may also begin with "solid"); any other
   * file that begins with "solid" is read as ASCII. Facet normals in the file are ignored: the
   * orientation is taken from the vertex order (right-hand rule), as the format specifies.
   * Throws naming the file (and line for ASCII) for an unreadable, empty, truncated or
   * malformed file, a non-number or non-finite coordinate, and, if @p options.validate, for
   * everything validate() rejects.
   */
  SurfaceMesh read_stl(const std::string &path, const MeshReadOptions &options = {});

  /**
   * Read a Wavefront OBJ file: `v x y z` vertices and `f` faces with 1-based or negative
   * (relative) indices in the forms `i`, `i/t`, `i//n`, `i/t/n`. Polygons are fan-triangulated
   * from their first vertex. Other statements (vt, vn, g, o, s, usemtl, mtllib, l, p) are
   * ignored. Throws naming the file and line as read_stl() does.
   */
  SurfaceMesh read_obj(const std::string &path, const MeshReadOptions &options = {});

  /** read_stl() or read_obj() by the file extension (.stl, .obj; any case). */
  SurfaceMesh read_surface_mesh(const std::string &path, const MeshReadOptions &options = {});

  /** Write ASCII STL with 17 significant digits (reads back bit-identical). */
  void write_stl_ascii(const SurfaceMesh &mesh, const std::string &path);

  /** Write binary STL (coordinates rounded to 32-bit floats, as the format stores them). */
  void write_stl_binary(const SurfaceMesh &mesh, const std::string &path);

  /** Write Wavefront OBJ with 17 significant digits. */
  void write_obj(const SurfaceMesh &mesh, const std::string &path);

  /** An axis-aligned box [lo, hi] (m) as 12 outward triangles. */
  SurfaceMesh box_mesh(const Vec3 &lo, const Vec3 &hi);

  /**
   * A sphere of @p radius (m) about @p centre: an icosahedron whose triangles are split in four
   * @p subdivisions times, new vertices pushed onto the sphere (20 · 4^s triangles).
   */
  SurfaceMesh icosphere(double radius, unsigned int subdivisions, const Vec3 &centre = {});

  /**
   * Principal extents of a closed mesh: the lengths L ≥ I ≥ S of the vertex set projected on
   * the principal axes of the solid's inertia tensor (m), with the axes as unit vectors. This is
   * how elongation I/L and flatness S/I are measured here (Zingg's ratios on principal extents).
   */
  struct PrincipalExtents
  {
    double             longest = 0., intermediate = 0., shortest = 0.; ///< L, I, S in m
    std::array<Vec3, 3> axes;           ///< directions of L, I, S (right-handed)
    double elongation() const { return intermediate / longest; } ///< I/L
    double flatness() const { return shortest / intermediate; }  ///< S/I
  };
  PrincipalExtents principal_extents(const SurfaceMesh &mesh);

  /**
   * Wadell's sphericity π^(1/3) (6 V)^(2/3) / A: 1 for a sphere, 0.806 for a cube.
   */
  double sphericity(const SurfaceMesh &mesh);

  /**
   * The mesh moved to its principal frame: centroid at the origin, L along x, I along y, S along
   * z (PrincipalExtents), scaled so that its equivalent-sphere diameter is @p equivalent_diameter
   * (m; 0 keeps the size).
   */
  SurfaceMesh to_principal_frame(const SurfaceMesh &mesh, double equivalent_diameter = 0.);
} // namespace interlock::dem

#endif
