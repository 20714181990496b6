#include "core/effect_spans.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sonodem {

namespace {
// Offsets after the effects and slopes; kLead: the evaluation's time in its step [periods].
constexpr std::size_t kLeft = 0, kAge = 1, kSloped = 2, kLead = 3, kHash = 4;

// The drift the effects drive [m/s]: the period mean of w + F / C, with C = 6 pi eta R the Stokes
// drag coefficient [N s/m] (docs/model.md 4) as the estimate of the particle's response.
void drift_of(const float* e, std::size_t nq, double inv_c, double v[3]) {
  v[0] = v[1] = v[2] = 0.0;
  for (std::size_t q = 0; q < nq; ++q)
    for (int k = 0; k < 3; ++k) v[k] += e[q * 6 + k] + e[q * 6 + 3 + k] * inv_c;
  for (int k = 0; k < 3; ++k) v[k] /= static_cast<double>(nq);
}

std::uint64_t mix(std::uint64_t x) {  // splitmix64's finaliser
  x ^= x >> 30; x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27; x *= 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Two order-independent 24-bit hashes of the ids of i's close partners (0, 0 for none).
void close_hashes(const Particles& p, const ClosePairs& close, std::size_t i, float* out) {
  out[0] = out[1] = 0.0f;
  if (!close.any() || close.slot(i) < 0) return;
  std::uint64_t a = 0, b = 0;
  const NeighbourList& list = close.list();
  for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
    const std::uint64_t h = mix(static_cast<std::uint64_t>(p.id[list.partner(k)]) + 1);
    a += h;
    b ^= h >> 24;
  }
  out[0] = static_cast<float>((a & 0xffffff) | 1);  // nonzero for a member
  out[1] = static_cast<float>(b & 0xffffff);
}
}  // namespace

void EffectSpans::begin_step(const Particles& p, const NeighbourList& rows, const ClosePairs& close, int periods) {
  lead_ = 0.5 * (periods - 1);
  // A span that ends within the first half of this step ends at its start.
  const float due = 0.5f * static_cast<float>(periods);
  const std::size_t n = p.size();
  active_.assign(n, 1);
  close_hash_.resize(2 * n);
  for (std::size_t i = 0; i < n; ++i) close_hashes(p, close, i, &close_hash_[2 * i]);
  if (kept_.take(p, width_, block_, matched_)) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!matched_[i]) std::fill(block(i), block(i) + width_, 0.0f);  // new or merged: nothing kept
      const float* b = &block_[i * width_ + 2 * effects_];
      active_[i] = !matched_[i] || b[kLeft] < due || b[kHash] != close_hash_[2 * i] ||
                   b[kHash + 1] != close_hash_[2 * i + 1];
    }
    if (std::find(matched_.begin(), matched_.end(), 0) != matched_.end()) {
      // A new or merged particle changes the effects on every row that reads it.
      for (std::size_t i = 0; i < n; ++i) {
        if (active_[i]) continue;
        for (std::uint32_t k = rows.begin(i); k < rows.end(i); ++k)
          if (!matched_[rows.partner(k)]) { active_[i] = 1; break; }
      }
    }
  } else {
    block_.assign(n * width_, 0.0f);
    matched_.assign(n, 0);
  }
  rows_ = &rows;
  const auto active = static_cast<std::size_t>(std::count(active_.begin(), active_.end(), 1));
  active_count_ = active;
  all_active_ = active == n;
  copied_ = !all_active_ && static_cast<double>(active) < kCopyBelow * static_cast<double>(n);
  if (copied_)
    active_rows_.copy_rows(rows, active_);
  else
    active_rows_ = NeighbourList();  // not held while the list is read in place
}

void EffectSpans::effects_now(std::size_t i, float* out) const {
  const float* b = &block_[i * width_];
  const float* slope = b + effects_;
  const double t = elapsed(b + 2 * effects_);
  for (std::size_t k = 0; k < effects_; ++k) out[k] = static_cast<float>(b[k] + slope[k] * t);
}

void EffectSpans::effects_now(std::size_t i, std::size_t q, float* out) const {
  const float* b = &block_[i * width_ + q * 6];
  const float* slope = b + effects_;
  const double t = elapsed(&block_[i * width_ + 2 * effects_]);
  for (std::size_t k = 0; k < 6; ++k) out[k] = static_cast<float>(b[k] + slope[k] * t);
}

void EffectSpans::store(const Particles& p, const std::vector<std::uint32_t>& which, double viscosity,
                        const std::function<const float*(std::size_t)>& effects_of) {
  const std::size_t nq = effects_ / 6;
  std::vector<float> predicted(effects_);
  for (const std::uint32_t i : which) {
    if (!active_[i]) continue;
    float* b = block(i);
    float* slope = b + effects_;
    float* extra = b + 2 * effects_;
    const float* e = effects_of(i);
    const double inv_c = 1.0 / (6.0 * std::numbers::pi * viscosity * p.radius[i]);
    // Comparable with its last evaluation: the same particle, the same close pairs, a known age.
    const bool same = matched_[i] && extra[kAge] > 0.0f && extra[kHash] == close_hash_[2 * i] &&
                      extra[kHash + 1] == close_hash_[2 * i + 1];
    double span = 1.0;
    const double age = extra[kAge], since = elapsed(extra);  // periods since the step, and the evaluation
    if (same) {
      effects_now(i, predicted.data());  // what the extrapolation (or the held effects) gave here
      double v[3], w[3];
      drift_of(e, nq, inv_c, v);
      drift_of(predicted.data(), nq, inv_c, w);
      // (sqrt of the sum, not std::hypot, whose care for overflow is slow: drifts are far from it)
      const double dx = v[0] - w[0], dy = v[1] - w[1], dz = v[2] - w[2];
      const double miss = std::sqrt(dx * dx + dy * dy + dz * dz);  // [m/s]
      // A linear extrapolation misses by ~M^2, held effects (no slope yet) by ~M.
      const double power = extra[kSloped] > 0.0f ? 0.5 : 1.0;
      const double grow = 2.0 * std::max(age, 1.0);
      const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);  // |v_eff| [m/s]
      const double allowed = params_.relative_tolerance * speed + params_.absolute_tolerance_m_s;
      span = miss > 0.0 ? since * std::pow(allowed / miss, power) : grow;
      span = std::clamp(std::floor(std::min(span, grow)), 1.0, static_cast<double>(params_.max_periods));
      for (std::size_t k = 0; k < effects_; ++k) slope[k] = static_cast<float>((e[k] - b[k]) / since);
    } else {
      std::fill(slope, slope + effects_, 0.0f);
    }
    std::copy(e, e + effects_, b);
    extra[kLeft] = static_cast<float>(span);
    extra[kAge] = 0.0f;
    extra[kSloped] = same ? 1.0f : 0.0f;
    extra[kLead] = static_cast<float>(lead_);
    extra[kHash] = close_hash_[2 * i];
    extra[kHash + 1] = close_hash_[2 * i + 1];
    matched_[i] = 1;  // it holds effects now
  }
}

void EffectSpans::cap(std::size_t i, double periods) {
  float& left = block_[i * width_ + 2 * effects_ + kLeft];
  left = std::min(left, static_cast<float>(std::floor(std::max(periods, 0.0))));
}

void EffectSpans::count_down(int periods) {
  for (std::size_t i = 0; i < active_.size(); ++i) {
    float* extra = block(i) + 2 * effects_;
    extra[kLeft] -= static_cast<float>(periods);
    extra[kAge] += static_cast<float>(periods);
    motion(i)[kMotionAge] += static_cast<float>(periods);
  }
}

void EffectSpans::coast(std::size_t i, double chord[3], float* path, double& path_max) const {
  const float* m = motion(i);
  for (int k = 0; k < 3; ++k) chord[k] = m[kChord + k] + static_cast<double>(m[kChordSlope + k]) * m[kMotionAge];
  std::copy(m + kMotion, m + kMotion + path_, path);
  path_max = m[kPathMax];
}

void EffectSpans::forget_motion(std::size_t i) { motion(i)[kKnown] = 0.0f; }

void EffectSpans::record_motion(std::size_t i, const double chord[3], const float* path, double path_max,
                                double period) {
  float* m = motion(i);
  const bool slope = m[kKnown] > 0.0f && m[kMotionAge] > 0.0f;
  if (m[kKnown] > 1.0f && m[kMotionAge] > 1.0f) {
    // It coasted since: the extrapolated chord's miss bounds its next span as the effects' does.
    double miss2 = 0.0, size2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double predicted = m[kChord + k] + static_cast<double>(m[kChordSlope + k]) * m[kMotionAge];
      miss2 += (chord[k] - predicted) * (chord[k] - predicted);
      size2 += chord[k] * chord[k];
    }
    const double allowed = params_.relative_tolerance * std::sqrt(size2) + params_.absolute_tolerance_m_s * period;
    if (miss2 > 0.0) cap(i, m[kMotionAge] * std::sqrt(allowed / std::sqrt(miss2)));
  }
  for (int k = 0; k < 3; ++k) {
    m[kChordSlope + k] = slope ? static_cast<float>((chord[k] - m[kChord + k]) / m[kMotionAge]) : 0.0f;
    m[kChord + k] = static_cast<float>(chord[k]);
  }
  m[kPathMax] = static_cast<float>(path_max);
  m[kMotionAge] = 0.0f;
  m[kKnown] = slope ? 2.0f : 1.0f;
  std::copy(path, path + path_, m + kMotion);
}

}  // namespace sonodem
