#pragma once
// The mean streamwise velocity profile u(z) of the bed, binned in z over the
// measure phase, and the straight line fitted to it away from the intruder
// and the walls: the check that the controller keeps the imposed linear
// profile u = gamma0 z + u0 (slope gamma0, zero at z = -u0/gamma0).
#include <cmath>
#include <cstdint>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/printf.h>

#include "core/particles.hpp"
#include "io/atomic_file.hpp"
#include "io/csv_table.hpp"

namespace granlift::measure {

class VelocityProfile {
 public:
  VelocityProfile(double zmin, double zmax, double bin) : zmin_(zmin), bin_(bin) {
    const auto n = static_cast<std::size_t>(std::ceil((zmax - zmin) / bin));
    sum_.assign(n, 0.0);
    count_.assign(n, 0.0);
  }

  void add(const Particles& p) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != static_cast<std::uint8_t>(Kind::Bed)) continue;
      const double k = std::floor((p.z[i] - zmin_) / bin_);
      if (k < 0 || k >= static_cast<double>(sum_.size())) continue;
      sum_[static_cast<std::size_t>(k)] += p.vx[i];
      count_[static_cast<std::size_t>(k)] += 1.0;
    }
  }

  struct Line {
    double slope = 0, intercept = 0;  // u = slope z + intercept
    double zero = 0;                  // z where u = 0
    std::size_t bins = 0;
  };
  // Least-squares line through the bin means with |z| in [z_in, z_out].
  Line fit(double z_in, double z_out) const {
    double S = 0, Sz = 0, Su = 0, Szz = 0, Szu = 0;
    Line l;
    for (std::size_t k = 0; k < sum_.size(); ++k) {
      if (count_[k] == 0) continue;
      const double z = centre(k), u = sum_[k] / count_[k];
      if (std::abs(z) < z_in || std::abs(z) > z_out) continue;
      S += 1; Sz += z; Su += u; Szz += z * z; Szu += z * u;
      ++l.bins;
    }
    const double det = S * Szz - Sz * Sz;
    if (l.bins < 2 || det == 0) return l;
    l.slope = (S * Szu - Sz * Su) / det;
    l.intercept = (Su - l.slope * Sz) / S;
    l.zero = -l.intercept / l.slope;
    return l;
  }

  // The columns of velocity_profile.csv: the mean streamwise bed velocity
  // per z bin over the measure phase and the samples it averages.
  static constexpr io::CsvColumn kColumns[] = {{"z", "m"}, {"u", "m/s"}, {"samples", "1"}};

  // Writes `path` and its units sidecar atomically; false if it cannot.
  bool write(const std::string& path) const {
    try {
      io::write_units_sidecar(path, kColumns);
    } catch (const std::exception&) {
      return false;
    }
    return io::try_write_file_atomically(path, [&](std::ostream& f) {
      f << io::csv_header(kColumns) << '\n';
      for (std::size_t k = 0; k < sum_.size(); ++k)
        if (count_[k] > 0)
          f << fmt::sprintf("%.9g,%.9g,%.0f\n", centre(k), sum_[k] / count_[k], count_[k]);
    });
  }

  // For checkpoints.
  std::vector<double>& sums() { return sum_; }
  std::vector<double>& counts() { return count_; }

 private:
  double centre(std::size_t k) const { return zmin_ + (static_cast<double>(k) + 0.5) * bin_; }
  double zmin_, bin_;
  std::vector<double> sum_, count_;
};

}  // namespace granlift::measure
