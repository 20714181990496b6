#include "parallel/rank_share.hpp"

#include <algorithm>
#include <cstring>

namespace sonodem {

namespace {
void sort_unique(std::vector<ContactPair>& pairs) {
  std::sort(pairs.begin(), pairs.end(), [](const ContactPair& a, const ContactPair& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  });
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
}
}  // namespace

RankShare::RankShare(Comm& comm, const Domain& domain, VerletCellStrategy& strategy)
    : comm_(comm), domain_(domain), strategy_(strategy) {
  strategy_.set_partition(
      comm_.rank(), [d = domain_](const Vec3& p) { return d.rank_of(p); },
      [&c = comm_](const std::vector<char>& mine) {
        std::vector<std::size_t> counts;
        return c.allgather(mine, counts);
      });
}

void RankShare::share_blocks(std::span<const SharedColumn> columns, const std::vector<int>& owner) {
  if (comm_.size() == 1) return;
  const int me = comm_.rank();
  const std::size_t ranks = static_cast<std::size_t>(comm_.size());
  // The owners' index ranges (particles are sorted by cell, so a brick's particles come in long
  // runs), and every rank's block count: every rank knows every owner, so the sizes need no
  // exchange.
  owner_runs(owner, runs_);
  std::vector<std::size_t> owned(ranks, 0);
  for (const OwnerRun& run : runs_) owned[static_cast<std::size_t>(run.rank)] += run.end - run.begin;
  // Each rank's part: column by column, its blocks in increasing index order.
  std::size_t row = 0;  // bytes per block, all columns
  for (const SharedColumn& c : columns) row += c.bytes;
  std::vector<std::size_t> counts(ranks), start(ranks);
  for (std::size_t r = 0, at = 0; r < ranks; ++r) {
    counts[r] = owned[r] * row;
    start[r] = at;
    at += counts[r];
  }
  const std::size_t mine = counts[static_cast<std::size_t>(me)];
  if (send_.size() < mine) send_.resize(mine);  // grows only: no zeroing from call to call
  char* out = send_.data();
  for (const SharedColumn& c : columns)
    for (const OwnerRun& run : runs_)
      if (run.rank == me) {
        const std::size_t bytes = (run.end - run.begin) * c.bytes;
        std::memcpy(out, static_cast<const char*>(c.data) + run.begin * c.bytes, bytes);
        out += bytes;
      }
  comm_.allgather_known(send_.data(), mine, counts, recv_);
  std::vector<std::size_t> taken(ranks, 0);  // blocks of each rank's part read so far
  for (const OwnerRun& run : runs_) {
    const auto r = static_cast<std::size_t>(run.rank);
    if (run.rank != me) {
      std::size_t column_start = start[r];
      for (const SharedColumn& c : columns) {
        std::memcpy(static_cast<char*>(c.data) + run.begin * c.bytes, recv_.data() + column_start + taken[r] * c.bytes,
                    (run.end - run.begin) * c.bytes);
        column_start += owned[r] * c.bytes;
      }
    }
    taken[r] += run.end - run.begin;
  }
}

void RankShare::share_pairs(std::vector<ContactPair>& pairs) {
  if (comm_.size() == 1) return;
  send_.clear();
  for (const ContactPair& c : pairs) pack(send_, c);
  std::vector<std::size_t> counts;
  const std::vector<char> all = comm_.allgather(send_, counts);
  pairs.resize(all.size() / sizeof(ContactPair));
  std::copy(all.begin(), all.end(), reinterpret_cast<char*>(pairs.data()));
  sort_unique(pairs);
}

std::vector<ContactPair> gather_contacts(Comm& comm, const VerletCellStrategy& strategy) {
  std::vector<char> mine;
  for (const ContactPair& c : strategy.contacts_list()) pack(mine, c);
  std::vector<std::size_t> counts;
  const std::vector<char> all = comm.gather(mine, counts);
  std::vector<ContactPair> out(all.size() / sizeof(ContactPair));
  std::copy(all.begin(), all.end(), reinterpret_cast<char*>(out.data()));
  sort_unique(out);
  return out;
}

void owner_runs(const std::vector<int>& owner, std::vector<OwnerRun>& out) {
  out.clear();
  for (std::size_t i = 0, n = owner.size(); i < n;) {
    std::size_t end = i + 1;
    while (end < n && owner[end] == owner[i]) ++end;
    out.push_back({i, end, owner[i]});
    i = end;
  }
}

}  // namespace sonodem
