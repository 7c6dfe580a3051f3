#ifndef interlock_fem_elastic_column_h
#define interlock_fem_elastic_column_h

#include <mpi.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace interlock::fem
{
  /**
   * One horizontal layer of a ConfinedColumn: homogeneous, isotropic, linear elastic.
   */
  struct ColumnLayer
  {
    /** What the layer is ("ballast", "capping"); used in error messages and verbose output. */
    std::string name;

    /** Thickness H_i in m; must be > 0. */
    double thickness = 0.;

    /** Young's modulus E_i in Pa; must be > 0. */
    double youngs_modulus = 0.;

    /** Poisson's ratio ν_i (dimensionless); must lie in (−1, 0.5). */
    double poissons_ratio = 0.;
  };



  /**
   * Input of a ConfinedColumn run. Defaults give a small mesh that is still exact for the
   * laterally confined problem (see ConfinedColumn).
   */
  struct ConfinedColumnParameters
  {
    /** Layers from the loaded top surface downward (ballast, capping, subgrade). At least one. */
    std::vector<ColumnLayer> layers;

    /** Uniform pressure q on the top face in Pa, positive when it pushes down. */
    double surface_pressure = 100.e3;

    /**
     * Side w of the square cross-section w × w in m; must be > 0. The rollers on the sides
     * make the solution independent of w.
     */
    double width = 1.;

    /** Cells across the width, in each of x and y; must be >= 1. */
    unsigned int n_lateral_cells = 1;

    /** Cells through the thickness of each layer; must be >= 1. */
    unsigned int n_cells_per_layer = 2;

    /** Polynomial degree p of the FE_Q displacement element; must be >= 1. */
    unsigned int degree = 1;

    /** CG stops when the residual norm is at most solver_tolerance × ‖right-hand side‖. */
    double solver_tolerance = 1.e-12;

    /** CG gives up, and run() throws, after this many iterations. */
    unsigned int max_solver_iterations = 1000;

    /** If true, rank 0 writes progress and timings to std::cout; the library is silent otherwise. */
    bool verbose = false;
  };



  /**
   * What a ConfinedColumn run measured. Identical on every MPI rank.
   */
  struct ConfinedColumnResult
  {
    /** Average vertical displacement of the top face in m, positive downward. */
    double top_settlement = 0.;

    /** Closed-form settlement Σ q H_i / M_i in m (confined_column_settlement()). */
    double closed_form_settlement = 0.;

    /** Number of degrees of freedom (all ranks together). */
    std::uint64_t n_dofs = 0;

    /** Number of active cells (all ranks together). */
    std::uint64_t n_active_cells = 0;

    /** CG iterations the solve took. */
    unsigned int n_cg_iterations = 0;
  };



  /**
   * Constrained (oedometric, P-wave) modulus M = E(1−ν)/((1+ν)(1−2ν)) = λ + 2μ in Pa, the
   * stiffness of a layer strained vertically with no lateral strain.
   *
   * @param youngs_modulus E in Pa
   * @param poissons_ratio ν, in (−1, 0.5)
   */
  double
  constrained_modulus(const double youngs_modulus, const double poissons_ratio);

  /**
   * Closed-form top settlement of a laterally confined layered column under a uniform
   * surface pressure, s = Σ_i q H_i / M_i in m, positive downward
   * (../shared/reference/verification.md, "Laterally confined layered column").
   * Checks @p parameters as ConfinedColumn does and throws on invalid input.
   */
  double
  confined_column_settlement(const ConfinedColumnParameters &parameters);



  /**
   * Small-strain linear elasticity of a laterally confined layered column in 3D, shaped
   * like deal.II's step-8 and step-40: a parallel::distributed::Triangulation<3> of the
   * box [0, w]² × [0, ΣH_i] (material id i for layer i, counted from the top),
   * FESystem(FE_Q(p), 3), Trilinos matrix and vectors, CG preconditioned with ML AMG.
   *
   * Boundary conditions: rollers (zero normal displacement, no shear traction) on the four
   * lateral faces, fixed bottom, traction (0, 0, −q) on the top face.
   *
   * The exact solution is u = (0, 0, u_z(z)) with u_z linear in z within each layer and
   * kinks at layer interfaces, which are mesh planes; it lies in the FE space for any
   * degree and mesh, so run() reproduces confined_column_settlement() to round-off and
   * the solver tolerance. That makes this class a verification of the FE machinery
   * (mesh, constraints, assembly, parallel solve), and the seed of the far-field model.
   *
   * The deal.II objects live behind a private implementation so that including this header
   * does not pull in deal.II's FE headers (they cost ~20 s per translation unit).
   *
   * MPI: the constructor and run() are collective over the communicator; every rank must
   * pass the same parameters. Works on any number of ranks, including ranks that own no cells.
   * Initialise MPI with dealii::Utilities::MPI::MPI_InitFinalize: it also initialises p4est
   * and keeps p4est's own log quiet (plain MPI_Init leaves p4est printing to stdout).
   */
  class ConfinedColumn
  {
  public:
    /**
     * Check @p parameters (throws dealii::ExceptionBase naming the bad entry) and keep a
     * copy. @p mpi_communicator must stay valid for the lifetime of the object.
     */
    ConfinedColumn(const ConfinedColumnParameters &parameters,
                   const MPI_Comm                  mpi_communicator);

    ~ConfinedColumn();

    ConfinedColumn(const ConfinedColumn &) = delete;
    ConfinedColumn &
    operator=(const ConfinedColumn &) = delete;

    /**
     * Build the mesh, assemble, solve and measure. Throws if CG does not converge within
     * max_solver_iterations. A second call returns the first result without solving again.
     */
    ConfinedColumnResult
    run();

  private:
    class Implementation;
    std::unique_ptr<Implementation> implementation;
  };
} // namespace interlock::fem

#endif
