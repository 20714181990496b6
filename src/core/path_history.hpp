#pragma once
// The averaged integrator's history predictor (docs/averaged.md 2): each particle's deviation
// path over the last period of the previous step, kept across the merges and reorderings between
// two steps. Particles are matched by persistent id and radius, so a merged particle (which keeps
// its cluster's lowest id but not its radius) starts without a history.
#include <cstdint>
#include <istream>
#include <ostream>
#include <vector>

#include "core/particles.hpp"

namespace sonodem {

class PathHistory {
 public:
  // Takes over `paths` (`width` floats per particle of p, in p's order); `paths` is left empty.
  void keep(const Particles& p, std::vector<float>& paths, std::size_t width);
  // Hands the paths back in the order of p: block i is particle i's path where matched[i] is 1,
  // and unspecified where it is 0. False (and nothing handed) when no history of this width is kept.
  bool take(const Particles& p, std::size_t width, std::vector<float>& paths, std::vector<char>& matched);
  bool ready() const { return ready_; }

  void save(std::ostream& out) const;
  void load(std::istream& in);  // throws on a corrupt block

 private:
  bool ready_ = false;
  std::size_t width_ = 0;
  std::vector<std::int64_t> id_;
  std::vector<double> radius_;
  std::vector<float> paths_;
};

}  // namespace sonodem
