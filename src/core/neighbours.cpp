#include "core/neighbours.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/serialize.hpp"

namespace sonodem {

void NeighbourList::set_bits(int bits) {
  bits_ = bits;
  for (int f = 0; f < static_cast<int>(shift_of_.size()); ++f)
    shift_of_[f] = f < (1 << bits_) ? static_cast<double>(f - bias()) * edge_ : 0.0;
}

int NeighbourList::bits_for(int far, std::uint64_t index) {
  for (int bits = 2; bits <= kMaxImageBits; ++bits)
    if (far <= (1 << (bits - 1)) - 1 && index < (std::uint64_t{1} << (32 - 3 * bits))) return bits;
  return 0;
}

namespace {
[[noreturn]] void does_not_fit(int far, std::uint64_t index) {
  throw std::length_error("the neighbour list cannot pack partner " + std::to_string(index) + " at a periodic image " +
                          std::to_string(far) + " box edges away into one 32-bit entry (at most 2^26 particles with "
                          "the wake cutoff plus skin below the box edge, 2^23 within 3 box edges, 2^20 within 7); "
                          "use fewer particles or a larger box (volume.count, wake.cutoff_factor)");
}
}  // namespace

void NeighbourList::clear(double edge, int max_image, std::size_t particles) {
  start_.assign(1, 0);
  word_.clear();
  edge_ = edge;
  const std::uint64_t top = particles > 0 ? particles - 1 : 0;
  const int bits = bits_for(max_image, top);
  if (bits == 0) does_not_fit(max_image, top);
  set_bits(bits);
}

void NeighbourList::widen(std::uint32_t j, int a, int b, int c) {
  // A positive image may reach bias + 1: pass the equivalent symmetric range.
  const auto need = [](int v) { return v > 0 ? v - 1 : -v; };
  const int far = std::max({need(a), need(b), need(c), bias()});
  std::vector<std::array<int, 3>> images(word_.size());
  std::vector<std::uint32_t> index(word_.size());
  std::uint32_t top = j;
  for (std::uint32_t k = 0; k < word_.size(); ++k) {
    images[k] = image(k);
    index[k] = partner(k);
    top = std::max(top, index[k]);
  }
  const int bits = bits_for(far, top);
  if (bits == 0) does_not_fit(std::max({std::abs(a), std::abs(b), std::abs(c)}), j);
  set_bits(bits);
  for (std::uint32_t k = 0; k < word_.size(); ++k) word_[k] = encode(index[k], images[k][0], images[k][1], images[k][2]);
}

void NeighbourList::finish() {
  word_.resize(start_.back());  // drop an earlier padding
  for (std::uint32_t k = 0; k < kPadding; ++k) word_.push_back(encode(0, 0, 0, 0));
}

void NeighbourList::copy_rows(const NeighbourList& from, const std::vector<char>& keep) {
  bits_ = from.bits_;
  edge_ = from.edge_;
  shift_of_ = from.shift_of_;
  // Sized exactly, in a fresh buffer: grown by insertion, the copy's capacity (kept from step to
  // step) reached 2.3 times the whole list's entries (heaptrack, 5 x 10^4 particles), the largest
  // single array of a run with effect spans.
  const std::size_t rows = from.start_.size() - 1;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < rows; ++i)
    if (keep[i]) kept += from.start_[i + 1] - from.start_[i];
  std::vector<std::uint32_t>().swap(word_);
  word_.reserve(kept + kPadding);
  start_.resize(rows + 1);
  start_[0] = 0;
  for (std::size_t i = 0; i < rows; ++i) {
    if (keep[i]) word_.insert(word_.end(), from.word_.begin() + from.start_[i], from.word_.begin() + from.start_[i + 1]);
    start_[i + 1] = static_cast<std::uint32_t>(word_.size());
  }
  finish();
}

void NeighbourList::copy_within(const NeighbourList& from, const Particles& p, double reach_m,
                                const std::vector<char>* keep) {
  bits_ = from.bits_;
  edge_ = from.edge_;
  shift_of_ = from.shift_of_;
  const std::size_t rows = from.start_.size() - 1;
  const double reach2 = reach_m * reach_m;
  word_.clear();
  start_.resize(rows + 1);
  start_[0] = 0;
  for (std::size_t i = 0; i < rows; ++i) {
    const bool kept = !keep || (*keep)[i] != 0;
    for (std::uint32_t k = from.start_[i]; kept && k < from.start_[i + 1]; ++k) {
      const std::uint32_t j = from.partner(k);
      const Vec3 s = from.shift(k);
      const double dx = p.x[i] - (p.x[j] + s.x), dy = p.y[i] - (p.y[j] + s.y), dz = p.z[i] - (p.z[j] + s.z);
      if (dx * dx + dy * dy + dz * dz < reach2) word_.push_back(from.word_[k]);
    }
    start_[i + 1] = static_cast<std::uint32_t>(word_.size());
  }
  finish();
}

void NeighbourList::append_rows(const NeighbourList& other) {
  const auto offset = start_.back();
  const auto used = other.start_.back();  // without its padding
  word_.resize(offset);
  for (std::size_t i = 1; i < other.start_.size(); ++i) start_.push_back(other.start_[i] + offset);
  if (other.bits_ == bits_) {
    word_.insert(word_.end(), other.word_.begin(), other.word_.begin() + used);
    return;
  }
  for (std::uint32_t k = 0; k < used; ++k) {
    const auto im = other.image(k);
    add(other.partner(k), im[0], im[1], im[2]);
  }
}

void NeighbourList::remap(const std::vector<std::uint32_t>& new_index, const std::vector<char>& renewed) {
  constexpr auto gone = std::numeric_limits<std::uint32_t>::max();
  std::size_t out = 0;
  std::vector<std::uint32_t> start{0};
  start.reserve(start_.size());
  for (std::size_t i = 0; i + 1 < start_.size(); ++i) {
    if (new_index[i] == gone) continue;
    const bool keep_row = renewed.empty() || !renewed[new_index[i]];
    for (std::uint32_t k = start_[i]; keep_row && k < start_[i + 1]; ++k) {
      const std::uint32_t j = new_index[partner(k)];
      if (j == gone || (!renewed.empty() && renewed[j])) continue;
      word_[out++] = (word_[k] & ~index_mask()) | j;  // j only shrinks: it fits
    }
    start.push_back(static_cast<std::uint32_t>(out));
  }
  word_.resize(out);
  start_ = std::move(start);
  finish();
}

void NeighbourList::drop(const std::vector<char>& renewed) {
  // Front to back: rows only move left.
  std::uint32_t out = 0;
  for (std::size_t i = 0; i + 1 < start_.size(); ++i) {
    const std::uint32_t kb = start_[i], ke = start_[i + 1];
    start_[i] = out;
    if (renewed[i]) continue;
    for (std::uint32_t k = kb; k < ke; ++k)
      if (!renewed[partner(k)]) word_[out++] = word_[k];
  }
  start_.back() = out;
  finish();
}

void NeighbourList::append(const std::vector<Addition>& added) {
  for (const Addition& e : added) fit(e.j, e.a, e.b, e.c);
  const std::size_t n = particles();
  std::vector<std::uint32_t> start(n + 1, 0);
  for (std::size_t i = 0, q = 0; i < n; ++i) {
    std::uint32_t more = 0;
    for (; q < added.size() && added[q].row == i; ++q) ++more;
    start[i + 1] = start[i] + (start_[i + 1] - start_[i]) + more;
  }
  word_.resize(std::size_t{start[n]} + kPadding);
  // Back to front: rows only move right, never onto a row not yet moved. Rows before the first
  // that grows stay where they are.
  const std::size_t first = added.empty() ? n : added.front().row;
  std::size_t q = added.size();
  for (std::size_t i = n; i-- > first;) {
    std::size_t q0 = q;
    while (q0 > 0 && added[q0 - 1].row == i) --q0;
    const std::uint32_t len = start_[i + 1] - start_[i];
    if (start[i] != start_[i])
      std::copy_backward(word_.begin() + start_[i], word_.begin() + start_[i + 1], word_.begin() + start[i] + len);
    for (std::size_t t = q0; t < q; ++t) word_[start[i] + len + (t - q0)] = encode(added[t].j, added[t].a, added[t].b, added[t].c);
    q = q0;
  }
  start_ = std::move(start);
  finish();
}

void NeighbourList::sources(std::vector<std::uint32_t>& out) const {
  std::vector<char> read(particles(), 0);
  for (std::size_t i = 0; i < particles(); ++i) {
    if (start_[i] == start_[i + 1]) continue;
    read[i] = 1;
    for (std::uint32_t k = start_[i]; k < start_[i + 1]; ++k) read[partner(k)] = 1;
  }
  out.clear();
  for (std::size_t i = 0; i < read.size(); ++i)
    if (read[i]) out.push_back(static_cast<std::uint32_t>(i));
}

void NeighbourList::build_all_pairs(std::size_t n) {
  clear();
  reserve(n * (n > 0 ? n - 1 : 0));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j)
      if (j != i) add(static_cast<std::uint32_t>(j), 0, 0, 0);
    close_row();
  }
  finish();
}

void NeighbourList::build_brute_force(const Particles& p, const Box& box, double cutoff) {
  clear(box.periodic ? box.edge : 0.0);
  const std::size_t n = p.size();
  const int reach = box.periodic ? static_cast<int>(std::ceil(cutoff / box.edge)) + 1 : 0;
  const double rc2 = cutoff * cutoff;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      // Base image: the minimum image of j relative to i; others are whole box shifts of it.
      const Vec3 d = p.position(i) - p.position(j);
      const auto base = [&](double v) { return box.periodic ? static_cast<int>(std::nearbyint(v / box.edge)) : 0; };
      const int ba = base(d.x), bb = base(d.y), bc = base(d.z);
      for (int a = ba - reach; a <= ba + reach; ++a)
        for (int b = bb - reach; b <= bb + reach; ++b)
          for (int c = bc - reach; c <= bc + reach; ++c) {
            const Vec3 shift{a * box.edge, b * box.edge, c * box.edge};
            const Vec3 r = d - shift;
            if (dot(r, r) > rc2 || (j == i && a == 0 && b == 0 && c == 0)) continue;  // never i at zero shift
            add(static_cast<std::uint32_t>(j), a, b, c);
          }
    }
    close_row();
  }
  finish();
}

void NeighbourList::save(std::ostream& out) const {
  write_value(out, edge_);
  write_value(out, static_cast<std::int32_t>(bits_));
  write_vector(out, start_);
  write_vector(out, word_);
}

void NeighbourList::save_head(std::ostream& out, const std::vector<std::uint32_t>& start) const {
  write_value(out, edge_);
  write_value(out, static_cast<std::int32_t>(bits_));
  write_vector(out, start);
  write_value(out, static_cast<std::uint64_t>(start.back()) + kPadding);  // the length of word_
}

void NeighbourList::save_padding(std::ostream& out) const {
  for (std::uint32_t k = 0; k < kPadding; ++k) write_value(out, encode(0, 0, 0, 0));  // as finish()
}

void NeighbourList::load(std::istream& in) { load_entries(in, load_head(in), {}); }

std::uint64_t NeighbourList::load_head(std::istream& in) {
  double edge = 0.0;
  std::int32_t bits = 0;
  read_value(in, edge);
  read_value(in, bits);
  if (bits < 2 || bits > kMaxImageBits || !(edge >= 0.0)) throw std::runtime_error("checkpoint is corrupt");
  edge_ = edge;
  set_bits(bits);
  read_vector(in, start_);
  std::uint64_t words = 0;
  read_value(in, words);
  if (start_.empty() || words < start_.back() || words > (std::uint64_t{1} << 34))
    throw std::runtime_error("checkpoint is corrupt");
  return words;
}

void NeighbourList::load_entries(std::istream& in, std::uint64_t words, const std::vector<char>& keep) {
  const auto read_words = [&in](std::uint32_t* to, std::uint64_t n) {
    if (n && !in.read(reinterpret_cast<char*>(to), static_cast<std::streamsize>(4 * n)))
      throw std::runtime_error("checkpoint is truncated");
  };
  if (keep.empty()) {
    word_.resize(words);
    read_words(word_.data(), words);
    return;
  }
  if (keep.size() != particles()) throw std::runtime_error("checkpoint is corrupt");
  const std::streamoff at = in.tellg();
  std::uint64_t kept = 0;
  for (std::size_t i = 0; i < keep.size(); ++i) kept += keep[i] ? start_[i + 1] - start_[i] : 0;
  std::vector<std::uint32_t>().swap(word_);
  word_.reserve(kept + kPadding);  // exactly: growing would double it (the list is most of a rank's memory)
  std::vector<std::uint32_t> start{0};
  for (std::size_t i = 0; i < keep.size();) {
    std::size_t j = i;
    while (j < keep.size() && (keep[j] != 0) == (keep[i] != 0)) ++j;
    for (std::size_t k = i; k < j; ++k) start.push_back(start.back() + (keep[i] ? start_[k + 1] - start_[k] : 0));
    if (keep[i]) {  // rows i .. j-1, one read
      const std::size_t from = word_.size();
      word_.resize(from + (start_[j] - start_[i]));
      in.seekg(at + std::streamoff{4} * start_[i]);
      read_words(word_.data() + from, start_[j] - start_[i]);
    }
    i = j;
  }
  in.seekg(at + std::streamoff{4} * static_cast<std::streamoff>(words));
  start_ = std::move(start);
  finish();
}

}  // namespace sonodem
