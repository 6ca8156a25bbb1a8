// Construction of the aMCL: every buffer is sized here so that updates allocate nothing.
#include "ilm/core/amcl/amcl.hpp"

#include <cmath>

namespace ilm {

Amcl::Amcl(const FieldMap& map, const AmclConfig& config)
    : config_(config), field_(map.dimensions()), rng_(config.seed) {
  config_.validate();
  for (const Landmark& l : map.landmarks()) landmarks_by_type_[static_cast<int>(l.type)].push_back(l.p_world);
  const auto m = static_cast<std::size_t>(config_.particles);
  particles_.resize(m);
  scratch_.resize(m);
  weights_.resize(m);
  indices_.resize(m);
  // The clustering grid covers the field, its margin and one more cell; farther particles are
  // clamped into the border cells.
  const double cell = config_.cluster_cell_size;
  grid_nx_ = static_cast<int>(std::ceil((field_.field_length + 2.0 * config_.field_margin) / cell)) + 2;
  grid_ny_ = static_cast<int>(std::ceil((field_.field_width + 2.0 * config_.field_margin) / cell)) + 2;
  cell_label_.assign(static_cast<std::size_t>(grid_nx_ * grid_ny_ * config_.cluster_heading_bins), -2);
  particle_cell_.resize(m);
  particle_cluster_.resize(m);
  stack_.reserve(m);
  clusters_.reserve(m);
  initialize_at_start();
}

}  // namespace ilm
