#include <fem/track_foundation.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace interlock::fem
{
  namespace
  {
    const std::string subsection = "Track foundation";
    const std::string path       = subsection + "/";

    std::string
    column_name(std::string name)
    {
      std::replace(name.begin(), name.end(), ' ', '_');
      std::replace(name.begin(), name.end(), ',', '_');
      return name;
    }

    std::vector<MonitorPoint>
    parse_monitor_points(const std::string &text)
    {
      const std::string         entry = path + "Output/Monitor points";
      std::vector<MonitorPoint> points;
      for (const std::string &item : dealii::Utilities::split_string_list(text, ';'))
        {
          if (item.empty())
            continue;
          const auto colon = item.find(':');
          AssertThrow(colon != std::string::npos && colon > 0,
                      dealii::ExcMessage(entry + ": '" + item +
                                         "' is not 'name: x, y, z' (points separated by ';')."));
          MonitorPoint point;
          point.name = dealii::Utilities::trim(item.substr(0, colon));
          const std::vector<std::string> xyz =
            dealii::Utilities::split_string_list(item.substr(colon + 1), ',');
          bool ok = xyz.size() == 3;
          for (unsigned int d = 0; ok && d < 3; ++d)
            {
              std::istringstream s(xyz[d]);
              ok = static_cast<bool>(s >> point.position[d]) && (s >> std::ws).eof();
            }
          AssertThrow(ok,
                      dealii::ExcMessage(entry + ": '" + item +
                                         "' needs three coordinates x, y, z in m after the name."));
          points.push_back(point);
        }
      return points;
    }

    double
    seconds_since(const std::chrono::steady_clock::time_point start)
    {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
  } // namespace



  void
  TrackFoundationParameters::declare(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection(subsection);
    {
      ElasticSolidParameters::declare(prm);
      prm.enter_subsection("Time");
      prm.declare_entry("End time",
                        "0.4",
                        dealii::Patterns::Double(),
                        "Simulated time of the dynamic (Newmark) run from rest (s).");
      prm.leave_subsection();
      prm.enter_subsection("Output");
      prm.declare_entry("Directory",
                        "output",
                        dealii::Patterns::Anything(),
                        "Directory for all output (created if missing).");
      prm.declare_entry("VTU interval",
                        "0.05",
                        dealii::Patterns::Double(0.),
                        "Simulated time between pvtu snapshots (s); 0 writes the first and "
                        "last only.");
      prm.declare_entry("Monitor points",
                        "surface: 0, 0, 0",
                        dealii::Patterns::Anything(),
                        "Points written to monitors.csv every step, as 'name: x, y, z; name: "
                        "x, y, z' (m). Each must lie in the mesh (not in the DEM zone).");
      prm.leave_subsection();
    }
    prm.leave_subsection();
  }



  void
  TrackFoundationParameters::parse(dealii::ParameterHandler &prm)
  {
    prm.enter_subsection(subsection);
    {
      solid.parse(prm, path);
      prm.enter_subsection("Time");
      end_time = prm.get_double("End time");
      prm.leave_subsection();
      prm.enter_subsection("Output");
      output_directory = prm.get("Directory");
      vtu_interval     = prm.get_double("VTU interval");
      monitor_points   = parse_monitor_points(prm.get("Monitor points"));
      prm.leave_subsection();
    }
    prm.leave_subsection();
    check();
  }



  void
  TrackFoundationParameters::check() const
  {
    solid.check();
    AssertThrow(std::isfinite(end_time) && end_time > 0.,
                dealii::ExcMessage(path + "Time/End time = " + std::to_string(end_time) +
                                   " s: must be > 0."));
    AssertThrow(end_time / solid.time_step <= 1e7,
                dealii::ExcMessage(path + "Time/End time / Time/Time step exceeds 1e7 steps."));
    AssertThrow(!output_directory.empty(),
                dealii::ExcMessage(path + "Output/Directory must not be empty."));
    AssertThrow(!monitor_points.empty(),
                dealii::ExcMessage(path + "Output/Monitor points: give at least one point."));
    const LayeredDomainParameters &d   = solid.domain;
    const double                   tol = 1e-9 * d.total_thickness();
    for (const MonitorPoint &p : monitor_points)
      {
        const bool inside = p.position[0] >= d.x_range[0] - tol && p.position[0] <= d.x_range[1] + tol &&
                            p.position[1] >= d.y_range[0] - tol && p.position[1] <= d.y_range[1] + tol &&
                            p.position[2] >= -d.total_thickness() - tol && p.position[2] <= tol;
        std::ostringstream where;
        where << p.position[0] << ", " << p.position[1] << ", " << p.position[2];
        AssertThrow(inside,
                    dealii::ExcMessage(path + "Output/Monitor points: '" + p.name + "' at " +
                                       where.str() + " m lies outside the mesh (x in Mesh/X extent, "
                                       "y in Mesh/Y extent, z from -(sum of Layers/Thicknesses) to 0)."));
      }
  }



  TrackFoundationResult
  run_track_foundation(const TrackFoundationParameters &parameters,
                       const MPI_Comm                   mpi_communicator,
                       const std::string               &used_parameters,
                       std::ostream                    &out)
  {
    const auto start = std::chrono::steady_clock::now();
    parameters.check();
    const bool                 root = dealii::Utilities::MPI::this_mpi_process(mpi_communicator) == 0;
    dealii::ConditionalOStream pout(out, root);
    const std::filesystem::path dir(parameters.output_directory);

    if (root)
      {
        std::filesystem::create_directories(dir);
        // A rerun must not leave the previous run's results looking like this run's.
        for (const char *stale : {"summary.txt", "monitors.csv", "monitors.csv.incomplete", "solution.pvd"})
          std::filesystem::remove(dir / stale);
        std::ofstream prm(dir / "used_parameters.prm");
        prm << used_parameters;
        AssertThrow(prm, dealii::ExcMessage("Cannot write " + (dir / "used_parameters.prm").string() +
                                            ": check Track foundation/Output/Directory."));
      }
    MPI_Barrier(mpi_communicator);

    ElasticSolid solid(parameters.solid, mpi_communicator);
    solid.setup();

    std::vector<Point3> points;
    TrackFoundationResult result;
    for (const MonitorPoint &p : parameters.monitor_points)
      {
        points.push_back(p.position);
        result.monitor_names.push_back(column_name(p.name));
      }
    // Locate the points now: a point in the DEM cavity fails before any solve, with the
    // point's name (ElasticSolid knows only its index). point_values() is collective and
    // throws on every rank alike.
    try
      {
        solid.point_values(points);
      }
    catch (const std::exception &)
      {
        for (std::size_t k = 0; k < points.size(); ++k)
          {
            bool found = true;
            try
              {
                solid.point_values({points[k]});
              }
            catch (const std::exception &)
              {
                found = false;
              }
            std::ostringstream where;
            where << points[k][0] << ", " << points[k][1] << ", " << points[k][2];
            AssertThrow(found,
                        dealii::ExcMessage(path + "Output/Monitor points: '" + parameters.monitor_points[k].name +
                                           "' at " + where.str() +
                                           " m lies outside the mesh or in the DEM zone cavity (Mesh/DEM zone)."));
          }
        throw;
      }

    result.n_dofs         = solid.n_dofs();
    result.n_active_cells = solid.n_active_cells();
    {
      std::ostringstream s;
      s << std::setprecision(4) << "track foundation: " << result.n_active_cells << " cells, "
        << result.n_dofs << " dofs, " << dealii::Utilities::MPI::n_mpi_processes(mpi_communicator)
        << " rank(s); smallest cell " << solid.minimum_cell_diameter() << " m\n";
      for (const Layer &layer : parameters.solid.domain.layers)
        s << "  " << layer.name << ": " << layer.thickness << " m, E " << layer.material.youngs_modulus / 1e6
          << " MPa, nu " << layer.material.poissons_ratio << ", c_p " << layer.material.p_wave_speed()
          << " m/s, c_s " << layer.material.s_wave_speed() << " m/s\n";
      pout << s.str();
    }

    // Geostatic state.
    if (parameters.solid.gravity > 0.)
      {
        const SolveInfo info = solid.solve_geostatic();
        pout << "geostatic solve: " << info.n_iterations << " CG iterations\n";
      }

    // Load factor history: what the footprint carries at t (kPa), all surface loads together.
    const auto footprint_pressure = [&](const double t) {
      double p = 0.;
      for (const SurfaceLoad &load : parameters.solid.surface_loads)
        p += load.pressure * load.history.value(t);
      return p;
    };
    const double peak_time =
      parameters.solid.surface_loads.empty() ? 0. : parameters.solid.surface_loads[0].history.peak_time();

    // Static reference under the peak load.
    {
      const SolveInfo          info   = solid.solve_static(peak_time);
      const std::vector<PointValues> values = solid.point_values(points);
      for (const PointValues &v : values)
        {
          result.static_settlement.push_back(-v.displacement[2]);
          result.static_sigma_zz.push_back(v.stress[2]);
        }
      pout << "static solve at the peak load (" << footprint_pressure(peak_time) / 1e3
           << " kPa): " << info.n_iterations << " CG iterations\n";
    }

    // Dynamic run from rest.
    solid.reset_state(0.);
    const unsigned int n_steps = static_cast<unsigned int>(std::lround(parameters.end_time / parameters.solid.time_step));
    const unsigned int vtu_every =
      parameters.vtu_interval > 0. ?
        std::max(1u, static_cast<unsigned int>(std::lround(parameters.vtu_interval / parameters.solid.time_step))) :
        n_steps;

    std::ofstream csv;
    if (root)
      {
        csv.open(dir / "monitors.csv.incomplete");
        AssertThrow(csv, dealii::ExcMessage("Cannot write monitors.csv in Track foundation/Output/Directory."));
        csv << "time_s,load_kPa";
        for (const std::string &name : result.monitor_names)
          csv << ',' << name << "_settlement_mm," << name << "_v_z_mm_s," << name << "_sigma_zz_kPa,"
              << name << "_sigma_zz_total_kPa";
        csv << '\n' << std::setprecision(8);
      }
    const auto write_row = [&](const std::vector<PointValues> &values) {
      if (!root)
        return;
      csv << solid.time() << ',' << footprint_pressure(solid.time()) / 1e3;
      for (const PointValues &v : values)
        csv << ',' << -v.displacement[2] * 1e3 << ',' << v.velocity[2] * 1e3 << ','
            << v.stress[2] / 1e3 << ',' << v.total_stress[2] / 1e3;
      csv << '\n';
    };

    result.peak_settlement.assign(points.size(), 0.);
    result.peak_sigma_zz.assign(points.size(), 0.);
    unsigned int vtu_index = 0;
    write_row(solid.point_values(points));
    solid.write_output(dir.string(), vtu_index++);

    std::uint64_t total_iterations = 0;
    for (unsigned int step = 1; step <= n_steps; ++step)
      {
        total_iterations += solid.advance().n_iterations;
        const std::vector<PointValues> values = solid.point_values(points);
        for (std::size_t k = 0; k < values.size(); ++k)
          {
            result.peak_settlement[k] = std::max(result.peak_settlement[k], -values[k].displacement[2]);
            result.peak_sigma_zz[k]   = std::min(result.peak_sigma_zz[k], values[k].stress[2]);
          }
        write_row(values);
        if (step % vtu_every == 0 || step == n_steps)
          solid.write_output(dir.string(), vtu_index++);
        if (step % std::max(1u, n_steps / 10) == 0)
          {
            std::ostringstream s;
            s << std::fixed << std::setprecision(4) << "  t = " << solid.time() << " s (step " << step
              << "/" << n_steps << "), load " << std::setprecision(1) << footprint_pressure(solid.time()) / 1e3
              << " kPa, settlement '" << result.monitor_names[0] << "' " << std::setprecision(4)
              << -values[0].displacement[2] * 1e3 << " mm\n";
            pout << s.str();
          }
      }
    const std::vector<PointValues> final_values = solid.point_values(points);
    for (const PointValues &v : final_values)
      result.final_settlement.push_back(-v.displacement[2]);
    result.n_steps            = n_steps;
    result.mean_cg_iterations = n_steps > 0 ? double(total_iterations) / n_steps : 0.;
    result.wall_seconds       = seconds_since(start);

    std::ostringstream summary;
    summary << std::setprecision(4) << "track foundation: " << result.n_dofs << " dofs, " << n_steps
            << " Newmark steps of " << parameters.solid.time_step << " s, " << result.mean_cg_iterations
            << " CG iterations per step, " << result.wall_seconds << " s wall\n"
            << "point                    static_settlement_mm  peak_settlement_mm  final_settlement_mm  "
               "static_sigma_zz_kPa  peak_sigma_zz_kPa\n";
    for (std::size_t k = 0; k < points.size(); ++k)
      summary << std::left << std::setw(25) << result.monitor_names[k] << std::right << std::setw(20)
              << result.static_settlement[k] * 1e3 << std::setw(20) << result.peak_settlement[k] * 1e3
              << std::setw(21) << result.final_settlement[k] * 1e3 << std::setw(21)
              << result.static_sigma_zz[k] / 1e3 << std::setw(19) << result.peak_sigma_zz[k] / 1e3 << '\n';
    if (root)
      {
        csv.close();
        AssertThrow(csv, dealii::ExcMessage("Writing monitors.csv failed."));
        std::filesystem::rename(dir / "monitors.csv.incomplete", dir / "monitors.csv");
        std::ofstream file(dir / "summary.txt");
        file << summary.str();
      }
    pout << summary.str();
    return result;
  }
} // namespace interlock::fem
