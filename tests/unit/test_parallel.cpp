// The parts of the MPI layer that need no MPI (issue 11): brick grids, ownership, the rows a
// partitioned Verlet list builds, ensemble seeds and summaries.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "cases/ensemble.hpp"
#include "core/verlet_list.hpp"
#include "helpers.hpp"
#include "physics/radiation_pressure.hpp"
#include "physics/streaming_wake.hpp"
#include "io/case_def.hpp"
#include "io/checkpoint.hpp"
#include "parallel/domain.hpp"
#include "parallel/rank_checkpoint.hpp"

using namespace sonodem;

TEST(Domain, BrickDimsAreTheMostCubicFactorisation) {
  EXPECT_EQ(brick_dims(1), (std::array<int, 3>{1, 1, 1}));
  EXPECT_EQ(brick_dims(2), (std::array<int, 3>{2, 1, 1}));
  EXPECT_EQ(brick_dims(4), (std::array<int, 3>{2, 2, 1}));
  EXPECT_EQ(brick_dims(8), (std::array<int, 3>{2, 2, 2}));
  EXPECT_EQ(brick_dims(12), (std::array<int, 3>{3, 2, 2}));
  EXPECT_EQ(brick_dims(7), (std::array<int, 3>{7, 1, 1}));
  EXPECT_THROW(Domain(4, 1.0, {3, 1, 1}), std::invalid_argument);
}

TEST(Domain, EveryPositionHasOneOwnerAndBricksHoldEqualShares) {
  const Domain d(6, 2.0);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 2.0);
  std::vector<int> count(6, 0);
  for (int k = 0; k < 60000; ++k) ++count[d.rank_of({u(rng), u(rng), u(rng)})];
  for (int c : count) EXPECT_NEAR(c, 10000, 500);
  EXPECT_EQ(d.rank_of({0.0, 0.0, 0.0}), 0);
  EXPECT_EQ(d.rank_of({1.999999, 1.999999, 1.999999}), 5);
}

namespace {
// n particles of radius 5 um, uniform in a 1 mm cube, and the Verlet list (r_c = 0.3 mm, skin
// 0.05 mm) that one process builds, or (rank_part) that rank r of a Domain builds.
struct OneProcess {
  static constexpr double edge = 1e-3;
  VerletParams params{0.3 * edge, 0.05 * edge};
  Particles initial, whole;
  VerletCellStrategy strategy{params};
  NeighbourList list;
  OneProcess(unsigned seed, int n) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, edge);
    for (int i = 0; i < n; ++i) initial.push_back({u(rng), u(rng), u(rng)}, {}, 5e-6, 2000, i);
    whole = initial;
    strategy.build(whole, Box::cube(edge), list);
  }
};
struct RankPart {
  Particles part;
  VerletCellStrategy s;
  NeighbourList mine;
  RankPart(const OneProcess& one, const Domain& d, int r) : part(one.initial), s(one.params) {
    s.set_partition(r, [d](const Vec3& x) { return d.rank_of(x); });
    s.build(part, Box::cube(OneProcess::edge), mine);
  }
};
}  // namespace

TEST(PartitionedVerlet, RanksTogetherBuildExactlyTheRowsOfOneProcess) {
  const OneProcess one_process(5, 400);
  const Particles& whole = one_process.whole;
  const VerletCellStrategy& one = one_process.strategy;
  const NeighbourList& all = one_process.list;
  const Domain d(3, OneProcess::edge);
  std::size_t rows_seen = 0, contacts_seen = 0;
  for (int r = 0; r < 3; ++r) {
    const RankPart rp(one_process, d, r);
    const Particles& part = rp.part;
    const VerletCellStrategy& s = rp.s;
    const NeighbourList& mine = rp.mine;
    ASSERT_EQ(part.id, whole.id);  // the same order on every rank
    for (std::size_t i = 0; i < part.size(); ++i) {
      if (s.owners()[i] != r) {
        EXPECT_EQ(mine.begin(i), mine.end(i));
        continue;
      }
      ++rows_seen;
      ASSERT_EQ(mine.end(i) - mine.begin(i), all.end(i) - all.begin(i));
      for (std::uint32_t k = 0; k < mine.end(i) - mine.begin(i); ++k) {
        EXPECT_EQ(mine.partner(mine.begin(i) + k), all.partner(all.begin(i) + k));
        EXPECT_EQ(mine.image(mine.begin(i) + k), all.image(all.begin(i) + k));
      }
    }
    for (const ContactPair& c : s.contacts_list()) EXPECT_EQ(s.owners()[c.i], r);
    contacts_seen += s.contacts_list().size();
  }
  EXPECT_EQ(rows_seen, whole.size());
  EXPECT_EQ(contacts_seen, one.contacts_list().size());
}

// The parallel checkpoint (src/parallel/rank_checkpoint.cpp): the pieces that three ranks write
// of their own rows land exactly where one process's NeighbourList::save puts the entries, and
// the list's head and padding parts are save()'s bytes; the CRC-32 combines over the parts.
TEST(RankCheckpoint, RanksPiecesTileTheEntriesOfOneProcessList) {
  const OneProcess one_process(7, 500);
  const NeighbourList& all = one_process.list;
  std::ostringstream saved(std::ios::binary);
  all.save(saved);
  std::vector<std::uint32_t> start{0};
  for (std::size_t i = 0; i < all.particles(); ++i) start.push_back(all.end(i));
  std::ostringstream head(std::ios::binary), padding(std::ios::binary);
  all.save_head(head, start);
  all.save_padding(padding);
  const std::string file = saved.str(), h = head.str();
  ASSERT_EQ(file.size(), h.size() + 4 * std::size_t{start.back()} + padding.str().size());
  EXPECT_EQ(file.substr(0, h.size()), h);
  EXPECT_EQ(file.substr(file.size() - padding.str().size()), padding.str());

  const Domain d(3, OneProcess::edge);
  std::string assembled(file.size(), '\0');
  std::size_t written = 0, pieces = 0;
  for (int r = 0; r < 3; ++r) {
    const RankPart rp(one_process, d, r);
    for (const FilePiece& piece : entry_pieces(rp.mine, rp.s.owners(), r, start, h.size())) {
      ASSERT_LE(piece.offset + piece.bytes, file.size() - padding.str().size());
      assembled.replace(piece.offset, piece.bytes, piece.data, piece.bytes);
      written += piece.bytes;
      ++pieces;
    }
  }
  EXPECT_GT(pieces, 3u);  // the bricks' particles come in several runs each
  EXPECT_EQ(written, 4 * std::size_t{start.back()});  // no entry twice
  EXPECT_EQ(assembled.substr(h.size(), written), file.substr(h.size(), written));

  const std::size_t cut = file.size() / 3;
  EXPECT_EQ(checkpoint_crc_combine(checkpoint_crc(file.data(), cut), checkpoint_crc(file.data() + cut, file.size() - cut),
                                   file.size() - cut),
            checkpoint_crc(file.data(), file.size()));
}

// Another rank's rows are empty, so the effects compute the source terms of only the particles
// the own rows read (NeighbourList::sources). The own rows get exactly the sums of a full
// evaluation, even when every other particle's inputs are wrong.
// Resuming under MPI (read_checkpoint): a rank reads only its own rows' entries from the saved
// whole list, and gets exactly the list of its own rank's build (the rows of the others empty),
// with the stream left after the entries.
TEST(RankCheckpoint, ARankReadsOnlyItsOwnRowsOfTheSavedList) {
  const OneProcess one_process(11, 500);
  std::ostringstream saved(std::ios::binary);
  one_process.list.save(saved);
  saved.write("tail", 4);
  const std::string file = saved.str();
  const Domain d(3, OneProcess::edge);
  for (int r = 0; r < 3; ++r) {
    const RankPart rp(one_process, d, r);
    std::vector<char> keep(rp.s.owners().size());
    for (std::size_t i = 0; i < keep.size(); ++i) keep[i] = rp.s.owners()[i] == r;
    std::istringstream in(file, std::ios::binary);
    NeighbourList loaded;
    const std::uint64_t words = loaded.load_head(in);
    loaded.load_entries(in, words, keep);
    EXPECT_EQ(loaded, rp.mine) << "rank " << r;
    char tail[4] = {};
    EXPECT_TRUE(in.read(tail, 4) && std::string(tail, 4) == "tail");
  }
}

// Also the rows of EffectContext::rows (effect spans: the list is read in place): a row left out
// adds nothing and costs no evaluation, a row kept gets exactly its full sums.
TEST(PartitionedVerlet, EffectsReadOnlyTheSourcesOfTheOwnRows) {
  const double edge = 1e-3, rc = 0.25 * edge;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, edge), vel(-0.3, 0.3), rad(1e-6, 4e-6);
  Particles p;
  for (int i = 0; i < 600; ++i) p.push_back({u(rng), u(rng), u(rng)}, {vel(rng), vel(rng), vel(rng)}, rad(rng), 2400, i);
  const Domain d(3, edge);
  VerletCellStrategy s(VerletParams{rc, 0.05 * edge});
  s.set_partition(1, [&](const Vec3& x) { return d.rank_of(x); });
  NeighbourList mine;
  const Box box = Box::cube(edge);
  s.build(p, box, mine);
  const std::size_t n = p.size();
  std::vector<std::uint32_t> sources;
  mine.sources(sources);
  std::vector<char> is_source(n, 0);
  for (const std::uint32_t j : sources) is_source[j] = 1;
  for (std::size_t i = 0; i < n; ++i) {
    if (mine.begin(i) == mine.end(i)) continue;
    EXPECT_TRUE(is_source[i]);
    for (std::uint32_t k = mine.begin(i); k < mine.end(i); ++k) EXPECT_TRUE(is_source[mine.partner(k)]);
  }
  ASSERT_GT(sources.size(), n / 3);
  ASSERT_LT(sources.size(), n);  // a proper subset, or the test shows nothing

  PhysicsSet ps = test::bare_physics(1000.0, 0.5, DragLaw::oseen);
  // Fresh instances for each evaluation: effects keep per-particle scratch between calls.
  auto make_effects = [&] {
    std::vector<std::unique_ptr<Effect>> e;
    e.push_back(std::make_unique<Wake>(WakeParams{TangentialConvention::paper, rc}));
    e.push_back(std::make_unique<Wake>(WakeParams{TangentialConvention::oseen, rc}));
    e.push_back(make_radiation_pressure("viscous", ps.gas, ps.field.omega(), rc));
    e.push_back(make_radiation_pressure("inviscid", ps.gas, ps.field.omega(), rc));
    e.push_back(std::make_unique<StreamingWake>(StreamingWakeParams{rc, true, default_streaming_table()}));
    return e;
  };
  const auto effects = make_effects(), fresh = make_effects(), masked = make_effects();
  std::vector<char> some_rows(n, 0);
  for (std::size_t i = 0; i < n; i += 3) some_rows[i] = 1;
  std::vector<double> sx(n), sy(n), sz(n);
  for (std::size_t j = 0; j < n; ++j) { sx[j] = 0.5 - p.vx[j]; sy[j] = -p.vy[j]; sz[j] = -p.vz[j]; }
  Particles wrong = p;
  std::vector<double> wx = sx, wy = sy, wz = sz;
  for (std::size_t j = 0; j < n; ++j)
    if (!is_source[j]) { wrong.radius[j] = 9e-6; wrong.density[j] = 900; wx[j] = 40.0; wy[j] = -20.0; wz[j] = 30.0; }
  for (std::size_t e = 0; e < effects.size(); ++e) {
    const Effect* effect = effects[e].get();
    EffectSums full, restricted;
    full.reset(n);
    restricted.reset(n);
    effect->accumulate(EffectContext{p, mine, box, ps.gas, ps.drag, ps.field, 1e-4, 0.3, sx, sy, sz}, full);
    fresh[e]->accumulate(EffectContext{wrong, mine, box, ps.gas, ps.drag, ps.field, 1e-4, 0.3, wx, wy, wz, &sources},
                         restricted);
    EffectSums some;
    some.reset(n);
    masked[e]->accumulate(
        EffectContext{p, mine, box, ps.gas, ps.drag, ps.field, 1e-4, 0.3, sx, sy, sz, &sources, &some_rows}, some);
    EXPECT_GT(full.pair_evaluations, 0u) << effect->name();
    EXPECT_EQ(restricted.pair_evaluations, full.pair_evaluations) << effect->name();
    EXPECT_GT(some.pair_evaluations, full.pair_evaluations / 6) << effect->name();
    EXPECT_LT(some.pair_evaluations, full.pair_evaluations / 2) << effect->name();
    for (std::size_t i = 0; i < n; ++i) {
      if (mine.begin(i) == mine.end(i)) continue;
      for (auto m : {&EffectSums::wx, &EffectSums::wy, &EffectSums::wz, &EffectSums::fx, &EffectSums::fy, &EffectSums::fz}) {
        ASSERT_EQ((restricted.*m)[i], (full.*m)[i]) << effect->name() << " particle " << i;
        ASSERT_EQ((some.*m)[i], some_rows[i] ? (full.*m)[i] : 0.0) << effect->name() << " particle " << i;
      }
    }
  }
}

TEST(Ensemble, SeedsAndSweeps) {
  EXPECT_EQ(parse_seeds("1-4,10"), (std::vector<std::uint64_t>{1, 2, 3, 4, 10}));
  EXPECT_THROW(parse_seeds("4-1"), ConfigError);
  EXPECT_THROW(parse_seeds("1,1"), ConfigError);
  EXPECT_THROW(parse_seeds("x"), ConfigError);
  const auto [key, values] = parse_sweep("acoustic.spl=140,145");
  EXPECT_EQ(key, "acoustic.spl");
  EXPECT_EQ(values, (std::vector<std::string>{"140", "145"}));
  EXPECT_THROW(parse_sweep("acoustic.spl"), ConfigError);
  const auto m = ensemble_members({1, 2}, key, values);
  ASSERT_EQ(m.size(), 4u);
  EXPECT_EQ(m[3].dir, std::filesystem::path("acoustic.spl_145/seed_0002"));
}

TEST(Ensemble, SummaryHasMeanAndSampleSpread) {
  const auto dir = std::filesystem::temp_directory_path() / "sonodem_ensemble_summary_test";
  std::filesystem::remove_all(dir);
  const auto members = ensemble_members({1, 2, 3}, "", {});
  const double last[] = {0.9, 0.8, 0.7};
  for (int k = 0; k < 3; ++k) {
    std::filesystem::create_directories(dir / members[k].dir);
    std::ofstream(dir / members[k].dir / "timeseries.csv")
        << "t,n,n_over_n0\n0,10,1\n0.5,9," << last[k] << "\n";
  }
  EXPECT_EQ(write_ensemble_summary(dir, members), 2u);
  std::ifstream in(dir / "summary.csv");
  std::string header, first, second;
  std::getline(in, header); std::getline(in, first); std::getline(in, second);
  EXPECT_EQ(first, ",0,3,1,0,1,1");
  EXPECT_EQ(second, ",0.5,3,0.8,0.1,0.7,0.9");
  std::filesystem::remove_all(dir);
}

// Comm::write_file's produced pieces (checkpoint head and tail, serialised as they are written):
// the bytes land at the piece's offset in order, a block of 1 MiB or more goes out uncopied, and
// a failing sink, a throwing serialiser or a wrong length is reported.
TEST(FilePiece, ProducedPieceIsWrittenInChunksAtItsOffset) {
  const std::vector<double> big((3u << 20) / sizeof(double), 0.25);  // 3 MiB
  const auto produce = [&big](std::ostream& out) {
    for (int k = 0; k < 100000; ++k) out.write(reinterpret_cast<const char*>(&k), sizeof k);  // 400 kB, buffered
    out.write(reinterpret_cast<const char*>(big.data()), static_cast<std::streamsize>(big.size() * sizeof(double)));
    out.put('!');
  };
  std::ostringstream expected_stream(std::ios::binary);
  produce(expected_stream);
  const std::string expected = expected_stream.str();

  const std::uint64_t at = 40;
  std::string file(at, 'h');
  bool big_uncopied = false;
  const FileSink sink = [&](std::uint64_t offset, const char* data, std::size_t n) -> std::string {
    if (offset != file.size()) return "write: not in order";
    big_uncopied = big_uncopied || data == reinterpret_cast<const char*>(big.data());
    file.append(data, n);
    return {};
  };
  EXPECT_EQ(write_piece({at, nullptr, expected.size(), produce}, sink), "");
  EXPECT_EQ(file.substr(at), expected);
  EXPECT_TRUE(big_uncopied);

  EXPECT_NE(write_piece({0, nullptr, expected.size() + 1, produce}, [](auto, auto, auto) { return std::string(); })
                .find("bytes produced"),
            std::string::npos);
  int calls = 0;
  EXPECT_EQ(write_piece({0, nullptr, expected.size(), produce},
                        [&calls](auto, auto, auto) { return ++calls, std::string("write: No space left on device"); }),
            "write: No space left on device");
  EXPECT_EQ(calls, 1);  // nothing more is written after the first failure
  EXPECT_EQ(write_piece({0, nullptr, 1, [](std::ostream&) { throw std::runtime_error("disk full"); }},
                        [](auto, auto, auto) { return std::string(); }),
            "serialise: disk full");
}
