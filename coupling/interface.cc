#include <coupling/interface.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace interlock::coupling
{
  namespace
  {
    dem::Vec3 to_vec(const fem::Point3 &p) { return {p[0], p[1], p[2]}; }
    fem::Point3 to_point(const dem::Vec3 &v) { return {{v.x, v.y, v.z}}; }

    // Broadcast @p n doubles from rank 0.
    void broadcast(double *data, const int n, const MPI_Comm comm)
    {
      MPI_Bcast(data, n, MPI_DOUBLE, 0, comm);
    }
  } // namespace

  Interface::Interface(fem::ElasticSolid &solid, const unsigned int boundary_id, const MPI_Comm mpi_communicator)
    : solid_(solid)
    , boundary_id_(boundary_id)
    , mpi_communicator_(mpi_communicator)
    , is_root_(dealii::Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
  {
    const std::vector<fem::InterfaceVertex> vertices = solid_.boundary_vertices(boundary_id_);
    const std::vector<fem::InterfaceFace>   faces    = solid_.boundary_faces(boundary_id_);
    std::array<double, 8> counts_and_box{};
    if (is_root_)
    {
      // Local numbering by undeformed position (z, y, x): the same on any number of ranks.
      std::vector<std::size_t> order(vertices.size());
      for (std::size_t i = 0; i < order.size(); ++i)
        order[i] = i;
      std::sort(order.begin(), order.end(), [&](const std::size_t a, const std::size_t b) {
        const fem::Point3 &p = vertices[a].position, &q = vertices[b].position;
        return std::array<double, 3>{{p[2], p[1], p[0]}} < std::array<double, 3>{{q[2], q[1], q[0]}};
      });
      for (const std::size_t i : order)
      {
        local_of_id_[vertices[i].id] = id_.size();
        id_.push_back(vertices[i].id);
        reference_.push_back(to_vec(vertices[i].position));
        displacement_.push_back(to_vec(vertices[i].displacement));
        velocity_.push_back(to_vec(vertices[i].velocity));
        acceleration_.push_back(to_vec(vertices[i].acceleration));
      }
      previous_displacement_ = displacement_;
      wall_ = displacement_;
      for (const std::size_t i : order)
        mass_.push_back(to_vec(vertices[i].mass));
      start_mismatch_.assign(id_.size(), {});
      delta_.assign(id_.size(), {});
      delta_rate_.assign(id_.size(), {});
      force_now_.assign(id_.size(), {});
      load_.assign(id_.size(), {});
      for (const fem::InterfaceFace &f : faces)
      {
        std::array<std::size_t, 4> local;
        for (unsigned int k = 0; k < 4; ++k)
          local[k] = local_of_id_.at(f.vertex_ids[k]);
        face_.push_back(local);
        triangle_.push_back({{local[0], local[1], local[2]}});
        triangle_.push_back({{local[0], local[2], local[3]}});
      }
      counts_and_box[0] = static_cast<double>(id_.size());
      counts_and_box[1] = static_cast<double>(face_.size());
      dem::Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                   std::numeric_limits<double>::max()};
      dem::Vec3 hi = -1. * lo;
      for (const dem::Vec3 &x : reference_)
      {
        lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
        hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
      }
      counts_and_box = {{counts_and_box[0], counts_and_box[1], lo.x, lo.y, lo.z, hi.x, hi.y, hi.z}};
    }
    broadcast(counts_and_box.data(), 8, mpi_communicator_);
    n_vertices_ = static_cast<std::size_t>(counts_and_box[0]);
    n_faces_    = static_cast<std::size_t>(counts_and_box[1]);
    AssertThrow(n_faces_ > 0,
                dealii::ExcMessage("the FE mesh has no face with boundary id " +
                                   std::to_string(boundary_id_) +
                                   ". The DEM zone's faces carry id 6 when Mesh/DEM zone is set; "
                                   "give a box there, or the id of existing faces."));
    bounding_box_.lower = {{counts_and_box[2], counts_and_box[3], counts_and_box[4]}};
    bounding_box_.upper = {{counts_and_box[5], counts_and_box[6], counts_and_box[7]}};
  }

  void Interface::add_walls(dem::Simulation *simulation)
  {
    if (!is_root_)
      return;
    first_wall_ = simulation->walls().size();
    for (std::size_t t = 0; t < triangle_.size(); ++t)
    {
      const std::array<std::size_t, 3> &v = triangle_[t];
      simulation->walls().push_back(dem::Wall::deformable_triangle(
        reference_[v[0]] + displacement_[v[0]], reference_[v[1]] + displacement_[v[1]],
        reference_[v[2]] + displacement_[v[2]], "fe_face_" + std::to_string(t / 2) + (t % 2 ? "b" : "a")));
    }
  }

  void Interface::read_fe_state()
  {
    const std::vector<fem::InterfaceVertex> vertices = solid_.boundary_vertices(boundary_id_);
    if (!is_root_)
      return;
    previous_displacement_ = displacement_;
    for (const fem::InterfaceVertex &v : vertices)
    {
      const std::size_t i = local_of_id_.at(v.id);
      displacement_[i]    = to_vec(v.displacement);
      velocity_[i]        = to_vec(v.velocity);
      acceleration_[i]    = to_vec(v.acceleration);
    }
  }

  void Interface::give_loads_to_fe()
  {
    std::vector<std::uint64_t> ids;
    std::vector<fem::Point3>   forces;
    std::array<double, 4>      sum{};
    if (is_root_)
    {
      dem::Vec3 total;
      double    scale = 0.;
      for (std::size_t i = 0; i < id_.size(); ++i)
      {
        ids.push_back(id_[i]);
        forces.push_back(to_point(load_[i]));
        total += load_[i];
        scale += norm(load_[i]);
      }
      sum = {{total.x, total.y, total.z, scale}};
    }
    solid_.set_vertex_forces(ids, forces);
    broadcast(sum.data(), 4, mpi_communicator_);
    monitors_.dem_wall_force    = {{sum[0], sum[1], sum[2]}};
    monitors_.force_scale       = sum[3];
    monitors_.fe_interface_load = solid_.total_vertex_force();
  }

  void Interface::initialise(const dem::Simulation *simulation)
  {
    monitors_ = ExchangeMonitors{};
    if (is_root_)
    {
      load_.assign(id_.size(), {});
      for (std::size_t t = 0; t < triangle_.size(); ++t)
      {
        const dem::Wall &w = simulation->walls()[first_wall_ + t];
        for (unsigned int k = 0; k < 3; ++k)
          load_[triangle_[t][k]] += w.vertex_force[k];
      }
    }
    solid_.set_vertex_forces_step_constant(true);
    give_loads_to_fe();
  }

  void Interface::fe_stepped()
  {
    read_fe_state();
    double fe_work = 0.;
    if (is_root_)
      // The step moved the vertices under the constant load F̄.
      for (std::size_t i = 0; i < id_.size(); ++i)
        fe_work += dot(load_[i], displacement_[i] - previous_displacement_[i]);
    broadcast(&fe_work, 1, mpi_communicator_);
    monitors_.fe_work += fe_work;
  }

  void Interface::gather_vertex_forces(const dem::Simulation *simulation)
  {
    force_now_.assign(id_.size(), {});
    for (std::size_t t = 0; t < triangle_.size(); ++t)
    {
      const dem::Wall &w = simulation->walls()[first_wall_ + t];
      for (unsigned int k = 0; k < 3; ++k)
        force_now_[triangle_[t][k]] += w.vertex_force[k];
    }
  }

  void Interface::set_wall_velocities(dem::Simulation *simulation, const std::vector<dem::Vec3> &velocity)
  {
    for (std::size_t t = 0; t < triangle_.size(); ++t)
    {
      dem::Wall &w = simulation->walls()[first_wall_ + t];
      for (unsigned int k = 0; k < 3; ++k)
        w.vertex_velocity[k] = velocity[triangle_[t][k]];
    }
  }

  void Interface::run_dem(dem::Simulation *simulation, const unsigned int n_sub, const double dt_fe)
  {
    if (!is_root_)
      return;
    const double           dt = dt_fe / n_sub;
    std::vector<dem::Vec3> velocity(id_.size());
    auto response = [&](const std::size_t i) { // δ̇ += ½ dt (F − F̄_old) / m, per component
      for (int d = 0; d < 3; ++d)
        if (mass_[i][d] > 0.)
          delta_rate_[i][d] += 0.5 * dt * (force_now_[i][d] - load_[i][d]) / mass_[i][d];
    };
    double dem_work = 0.;
    // The second half of a sub-step, once its forces are known: the response's kick and the
    // work with the forces at its end.
    auto end_sub_step = [&]() {
      gather_vertex_forces(simulation);
      for (std::size_t i = 0; i < id_.size(); ++i)
      {
        response(i);
        dem_work += 0.5 * dt * dot(force_now_[i], velocity[i]);
      }
    };
    gather_vertex_forces(simulation);
    // Before each DEM step s: close step s − 1, then the walls' velocities over step s.
    simulation->run_steps(n_sub, [&](const std::uint64_t s) {
      if (s > 0)
        end_sub_step();
      const double tau = (s + 1) * dt;
      for (std::size_t i = 0; i < id_.size(); ++i)
      {
        response(i);
        delta_[i] += dt * delta_rate_[i];
        const dem::Vec3 next = displacement_[i] + tau * velocity_[i] + (0.5 * tau * tau) * acceleration_[i] +
                               (1. - tau / dt_fe) * start_mismatch_[i] + delta_[i];
        velocity[i] = (1. / dt) * (next - wall_[i]);
        wall_[i]    = next;
        dem_work += 0.5 * dt * dot(force_now_[i], velocity[i]);
      }
      set_wall_velocities(simulation, velocity);
    });
    end_sub_step();
    monitors_.dem_work += dem_work;
  }

  void Interface::begin_interval(dem::Simulation *simulation, const double dt_fe)
  {
    AssertThrow(dt_fe > 0., dealii::ExcMessage("Interface::begin_interval: the FE step must be > 0 s."));
    if (!is_root_)
      return;
    double mismatch = 0.;
    for (std::size_t i = 0; i < id_.size(); ++i)
    {
      start_mismatch_[i] = wall_[i] - displacement_[i];
      mismatch           = std::max(mismatch, norm(start_mismatch_[i]));
      delta_[i]          = {};
      delta_rate_[i]     = {};
    }
    monitors_.max_wall_mismatch = mismatch;
    for (std::size_t t = 0; t < triangle_.size(); ++t)
      simulation->walls()[first_wall_ + t].vertex_impulse = {};
  }

  const ExchangeMonitors &Interface::end_interval(dem::Simulation *simulation, const double dt_fe)
  {
    std::array<double, 2> shared{}; // DEM work, largest mismatch
    if (is_root_)
    {
      load_.assign(id_.size(), {});
      for (std::size_t t = 0; t < triangle_.size(); ++t)
      {
        dem::Wall &w = simulation->walls()[first_wall_ + t];
        for (unsigned int k = 0; k < 3; ++k)
        {
          const std::size_t v = triangle_[t][k];
          load_[v] += (1. / dt_fe) * w.vertex_impulse[k];
          w.vertex_velocity[k] = {};
        }
        // Exactly where run_dem() put them: the sub-steps get there only to round-off.
        const std::array<std::size_t, 3> &v = triangle_[t];
        w.set_vertices(reference_[v[0]] + wall_[v[0]], reference_[v[1]] + wall_[v[1]],
                       reference_[v[2]] + wall_[v[2]]);
      }
      shared = {{monitors_.dem_work, monitors_.max_wall_mismatch}};
    }
    broadcast(shared.data(), 2, mpi_communicator_);
    monitors_.dem_work          = shared[0];
    monitors_.max_wall_mismatch = shared[1];
    give_loads_to_fe();
    return monitors_;
  }

  double Interface::plane_weights(const unsigned int axis, const double value, std::vector<double> &weight) const
  {
    const double tol = 1e-9 * (norm(to_vec(bounding_box_.upper) - to_vec(bounding_box_.lower)) + 1.);
    weight.assign(id_.size(), 0.);
    double total = 0.;
    for (const std::array<std::size_t, 4> &f : face_)
    {
      bool in_plane = true;
      for (const std::size_t v : f)
        in_plane = in_plane && std::abs(reference_[v][axis] - value) < tol;
      if (!in_plane)
        continue;
      const double area =
        0.5 * norm(cross(reference_[f[2]] - reference_[f[0]], reference_[f[3]] - reference_[f[1]]));
      for (const std::size_t v : f)
        weight[v] += 0.25 * area;
      total += area;
    }
    return total;
  }

  fem::Point3 Interface::load_on_plane(const unsigned int axis, const double value) const
  {
    std::array<double, 3> sum{};
    if (is_root_)
    {
      const double tol = 1e-9 * (norm(to_vec(bounding_box_.upper) - to_vec(bounding_box_.lower)) + 1.);
      dem::Vec3    total;
      for (std::size_t i = 0; i < id_.size(); ++i)
        if (std::abs(reference_[i][axis] - value) < tol)
          total += load_[i];
      sum = {{total.x, total.y, total.z}};
    }
    broadcast(sum.data(), 3, mpi_communicator_);
    return sum;
  }

  double Interface::area_on_plane(const unsigned int axis, const double value) const
  {
    double area = 0.;
    if (is_root_)
    {
      std::vector<double> weight;
      area = plane_weights(axis, value, weight);
    }
    broadcast(&area, 1, mpi_communicator_);
    return area;
  }

  fem::Point3 Interface::mean_displacement_on_plane(const unsigned int axis, const double value) const
  {
    std::array<double, 4> sum{}; // Σ w u (3), Σ w
    if (is_root_)
    {
      std::vector<double> weight;
      plane_weights(axis, value, weight);
      dem::Vec3 weighted;
      double    total = 0.;
      for (std::size_t i = 0; i < id_.size(); ++i)
      {
        weighted += weight[i] * displacement_[i];
        total += weight[i];
      }
      sum = {{weighted.x, weighted.y, weighted.z, total}};
    }
    broadcast(sum.data(), 4, mpi_communicator_);
    AssertThrow(sum[3] > 0., dealii::ExcMessage("Interface::mean_displacement_on_plane: no interface face lies in the plane x_" +
                                                std::to_string(axis) + " = " + std::to_string(value) + " m."));
    return {{sum[0] / sum[3], sum[1] / sum[3], sum[2] / sum[3]}};
  }
} // namespace interlock::coupling
