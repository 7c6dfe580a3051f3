#ifndef interlock_dem_bond_set_h
#define interlock_dem_bond_set_h

#include <dem/parallel_bond.h>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace interlock::dem
{
  /**
   * Records of type T (a struct of doubles laid out by Columns<T>) stored as a structure of
   * arrays: field f of record k at data()[f stride() + k]. The bond pass reads and writes them
   * with unit stride, which lets it vectorise (records of 9–14 doubles side by side would need
   * gathers and scatters). Elsewhere a record is read by value, [k], and written with set().
   */
  template <typename T>
  class ColumnStore
  {
  public:
    static constexpr std::size_t width = Columns<T>::width;

    std::size_t size() const { return size_; }
    std::size_t stride() const { return capacity_; }
    double       *data() { return data_.data(); }
    const double *data() const { return data_.data(); }

    T    operator[](const std::size_t k) const { return Columns<T>::load(data_.data(), capacity_, k); }
    void set(const std::size_t k, const T &t) { Columns<T>::store(data_.data(), capacity_, k, t); }

    void push_back(const T &t)
    {
      if (size_ == capacity_)
        reserve(std::max<std::size_t>(64, 2 * capacity_));
      set(size_++, t);
    }

    /** New records are value-initialised (zero). */
    void resize(const std::size_t n)
    {
      reserve(n);
      for (std::size_t k = size_; k < n; ++k)
        set(k, T{});
      size_ = n;
    }

    void reserve(const std::size_t capacity)
    {
      if (capacity <= capacity_)
        return;
      std::vector<double> wider(width * capacity, 0.);
      for (std::size_t f = 0; f < width; ++f)
        std::copy_n(data_.begin() + f * capacity_, size_, wider.begin() + f * capacity);
      data_.swap(wider);
      capacity_ = capacity;
    }

    /** The records as an array of structs (for files), and back. */
    std::vector<T> to_vector() const
    {
      std::vector<T> v(size_);
      for (std::size_t k = 0; k < size_; ++k)
        v[k] = (*this)[k];
      return v;
    }

    void assign(const std::vector<T> &v)
    {
      size_ = 0;
      resize(v.size());
      for (std::size_t k = 0; k < v.size(); ++k)
        set(k, v[k]);
    }

    std::size_t memory_consumption() const { return data_.capacity() * sizeof(double); }

  private:
    std::vector<double> data_;
    std::size_t         size_ = 0, capacity_ = 0;
  };

  /**
   * All bonds of a DEM system as a structure of arrays (see ParallelBond). A bond joins the
   * spheres with local indices a[k] and b[k]; the Simulation renumbers them when it re-sorts
   * the spheres. Broken bonds stay in the set (flag intact[k] == 0) so that output and
   * statistics can show where the network failed.
   *
   * group[k] says which structure a bond belongs to (the geogrid number, for statistics) and
   * rib[k] which rib of it (strain along ribs), or no_rib.
   */
  struct BondSet
  {
    static constexpr std::uint32_t no_rib = 0xffffffffu;

    std::vector<std::uint32_t> a, b;
    std::vector<std::uint8_t>  law;   ///< index into Simulation::bond_laws()
    std::vector<std::uint32_t> group;
    std::vector<std::uint32_t> rib;
    std::vector<BondSection>   section;
    ColumnStore<BondCoefficients> coefficients; ///< from law and section (not saved: recomputed)
    std::vector<double>        rest_length; ///< centre distance at bonding (m)
    ColumnStore<BondState>     state;
    std::vector<std::uint8_t>  intact;      ///< BondIntact flags
    ColumnStore<BondLoad>      load;        ///< of the last force pass

    std::size_t size() const { return a.size(); }

    std::size_t n_intact() const
    {
      std::size_t n = 0;
      for (const std::uint8_t f : intact)
        n += f != 0;
      return n;
    }

    /** Local sphere indices changed: new index of old sphere i is @p new_of_old[i]. */
    void renumber_spheres(const std::vector<std::uint32_t> &new_of_old)
    {
      for (std::size_t k = 0; k < size(); ++k)
      {
        a[k] = new_of_old[a[k]];
        b[k] = new_of_old[b[k]];
      }
    }

    std::size_t memory_consumption() const
    {
      return a.capacity() * (4 * sizeof(std::uint32_t) + 2 * sizeof(std::uint8_t) + sizeof(BondSection) + sizeof(double)) +
             coefficients.memory_consumption() + state.memory_consumption() + load.memory_consumption();
    }
  };
} // namespace interlock::dem

#endif
