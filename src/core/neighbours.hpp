#pragma once
// Neighbour list in compressed-row form: the partners of particle i are the entries
// begin(i) .. end(i)-1, each a particle index j and the periodic image of j that is used, so that
// r_ij = x_i - (x_j + shift) with shift = (a, b, c) L. A particle may appear several times with
// different images (all images within the cutoff), and i may be its own partner at a nonzero
// image (docs/model.md section 5). Effects gather over these lists; builders sort the particles in
// space so that the partners of i lie close together in memory.
//
// Memory (issue 8): one 32-bit word per entry, the index j in the low bits and above it the three
// image numbers in `image_bits()` bits each (stored with a bias). Two bits per axis (images -1..2)
// suffice whenever the cutoff plus skin is below the box edge and leave 26 bits (67 million
// particles); farther images take more bits (3: -3..4 and 8 million particles, ..., 8: -127..128
// and 256 particles), chosen at clear() or widened when a builder adds a farther image. Kernels
// read the shift of a field value from a table of doubles that holds exactly (field - bias) L,
// the value the builders used to store per entry.
#include <array>
#include <cstdint>
#include <iosfwd>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace sonodem {

// What a vector row kernel reads of a list: entry q is word[q]; j = word[q] & index_mask; the
// shift along axis d [m] is shift_of[(word[q] >> (image_shift + d * image_bits)) & field_mask];
// with image_bits <= 3 the table has at most 8 values (one vector register).
struct PackedEntries {
  const std::uint32_t* word;
  std::uint32_t index_mask;
  std::uint32_t field_mask;
  int image_shift;
  int image_bits;
  const double* shift_of;  // 2^image_bits values, at least 8
};

class NeighbourList {
 public:
  // Every j != i, no shift: open boundaries, no cutoff (pair cases and small systems).
  void build_all_pairs(std::size_t n);
  // Every image of every particle within `cutoff` of i, by direct enumeration: O(N^2 images);
  // the reference that faster builders are tested against.
  void build_brute_force(const Particles& p, const Box& box, double cutoff);

  std::size_t particles() const { return start_.size() - 1; }
  std::uint64_t entries() const { return start_.back(); }
  // Bytes held by the list (its capacity).
  std::size_t bytes() const { return (start_.capacity() + word_.capacity()) * sizeof(std::uint32_t); }
  // Vector kernels may read up to kPadding entries past the end of a row (and mask them off):
  // finish() appends that many harmless entries after the last row.
  static constexpr std::uint32_t kPadding = 8;
  // The end of a row kb .. ke-1 rounded up to whole vectors of kPadding entries (within the padding).
  static constexpr std::int64_t padded_end(std::int64_t kb, std::int64_t ke) {
    return kb + (ke - kb + kPadding - 1) / kPadding * kPadding;
  }
  static constexpr int kMaxImageBits = 8;
  std::uint32_t begin(std::size_t i) const { return start_[i]; }
  std::uint32_t end(std::size_t i) const { return start_[i + 1]; }
  std::uint32_t partner(std::uint32_t k) const { return word_[k] & index_mask(); }
  std::array<int, 3> image(std::uint32_t k) const {
    const std::uint32_t w = word_[k] >> index_bits();
    return {field(w, 0) - bias(), field(w, 1) - bias(), field(w, 2) - bias()};
  }
  Vec3 shift(std::uint32_t k) const {
    const std::uint32_t w = word_[k] >> index_bits();
    return {shift_of_[field(w, 0)], shift_of_[field(w, 1)], shift_of_[field(w, 2)]};
  }
  int image_bits() const { return bits_; }
  double edge() const { return edge_; }
  PackedEntries packed() const {
    return {word_.data(), index_mask(), (1u << bits_) - 1u, index_bits(), bits_, shift_of_.data()};
  }

  template <class Fn>  // fn(std::uint32_t j, const Vec3& shift)
  void for_each_partner(std::size_t i, Fn&& fn) const {
    for (std::uint32_t k = start_[i]; k < start_[i + 1]; ++k) fn(partner(k), shift(k));
  }

  // Filling for builders: rows in order of i; images are whole box edges of length `edge`. The
  // image bits are chosen for images up to +-max_image and indices below `particles` (throws
  // std::length_error when they do not fit one word), so that add() only widens for builders
  // that did not know their range.
  void clear(double edge = 0.0, int max_image = 1, std::size_t particles = 0);
  void reserve(std::size_t entries) { word_.reserve(entries + kPadding); }
  void add(std::uint32_t j, int a, int b, int c) {
    if (j > index_mask() || !fits(a) || !fits(b) || !fits(c)) widen(j, a, b, c);
    word_.push_back(encode(j, a, b, c));
  }
  void close_row() { start_.push_back(static_cast<std::uint32_t>(word_.size())); }
  // Ends a build: pads past the last row (see kPadding).
  void finish();
  // This list becomes `from` with only the rows where keep[i] != 0 (the others empty, as under
  // MPI): the rows a step evaluates when few particles renew their effects (effect_spans.hpp).
  void copy_rows(const NeighbourList& from, const std::vector<char>& keep);
  // This list becomes the entries of `from` whose pair lies within reach_m at p's positions,
  // |x_i - (x_j + shift)| < reach_m, in the rows and order of `from`, of the rows with
  // keep[i] != 0 only (null: every row; the others empty): the near pairs that the averaged
  // integrator's corrector passes evaluate again (docs/averaged.md 2).
  void copy_within(const NeighbourList& from, const Particles& p, double reach_m, const std::vector<char>* keep = nullptr);
  // Appends the rows of another list (built for the next particles, same edge) to this one.
  void append_rows(const NeighbourList& other);
  // After merges: drops removed particles (new_index == UINT32_MAX) and renumbers the rest,
  // keeping the order of the remaining entries. With `renewed` (by new index) it also empties the
  // rows of the renewed particles and drops every entry that reads one, as drop() does.
  void remap(const std::vector<std::uint32_t>& new_index, const std::vector<char>& renewed = {});
  // Renewed rows (VerletCellStrategy, verlet_repair.cpp), in place (a second copy of the list
  // would double the memory of the largest array): drop() empties the rows of the particles with
  // renewed[i] != 0 and drops every entry that reads one; append() appends `added` (sorted by
  // row; the order within a row is kept) to the rows.
  struct Addition {
    std::uint32_t row, j;
    std::int32_t a, b, c;  // the image of j, in box edges
  };
  void drop(const std::vector<char>& renewed);
  // Widens the image bits, if needed, so that (j, a, b, c) fits: processes that hold different
  // rows call it for the same entries, so that their lists stay packed alike.
  void fit(std::uint32_t j, int a, int b, int c) {
    if (j > index_mask() || !fits(a) || !fits(b) || !fits(c)) widen(j, a, b, c);
  }
  void append(const std::vector<Addition>& added);
  // Every particle an evaluation over this list reads, in increasing order: the particles with a
  // non-empty row and their partners (see EffectContext::sources).
  void sources(std::vector<std::uint32_t>& out) const;

  void save(std::ostream& out) const;
  void load(std::istream& in);  // load_head, then every row's entries
  // load() in two steps, so that a process can read only its own rows (resuming under MPI):
  // load_head reads what precedes the entries and returns how many 4-byte words follow it;
  // load_entries reads them from the stream's position: every row (keep empty) or only the rows
  // with keep[i] != 0, the others left empty (another process computes them), seeking over the rest.
  std::uint64_t load_head(std::istream& in);
  void load_entries(std::istream& in, std::uint64_t words, const std::vector<char>& keep);
  // save() of a finished list in three parts, for writers that place the entries of each rank's
  // rows themselves (src/parallel/rank_checkpoint.cpp): save_head with the row starts of the whole
  // list, then the entries of its rows in row order (4 bytes each), then save_padding.
  void save_head(std::ostream& out, const std::vector<std::uint32_t>& start) const;
  void save_padding(std::ostream& out) const;
  const std::uint32_t* words() const { return word_.data(); }
  const std::vector<std::uint32_t>& row_starts() const { return start_; }
  friend bool operator==(const NeighbourList&, const NeighbourList&) = default;

 private:
  int index_bits() const { return 32 - 3 * bits_; }
  std::uint32_t index_mask() const { return (1u << index_bits()) - 1u; }
  int bias() const { return (1 << (bits_ - 1)) - 1; }
  int field(std::uint32_t w, int axis) const { return static_cast<int>((w >> (axis * bits_)) & ((1u << bits_) - 1u)); }
  bool fits(int a) const { return a >= -bias() && a <= bias() + 1; }
  std::uint32_t encode(std::uint32_t j, int a, int b, int c) const {
    const auto f = [&](int v, int axis) { return static_cast<std::uint32_t>(v + bias()) << (index_bits() + axis * bits_); };
    return j | f(a, 0) | f(b, 1) | f(c, 2);
  }
  // Re-encodes the entries with more image bits so that (j, a, b, c) fits, or throws.
  void widen(std::uint32_t j, int a, int b, int c);
  static int bits_for(int far, std::uint64_t index);  // 0: none fits
  void set_bits(int bits);

  std::vector<std::uint32_t> start_{0};
  std::vector<std::uint32_t> word_;
  int bits_ = 2;
  double edge_ = 0.0;                        // [m]
  std::array<double, 1 << kMaxImageBits> shift_of_{};  // (field - bias) edge [m]
};

}  // namespace sonodem
