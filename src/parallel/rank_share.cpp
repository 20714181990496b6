#include "parallel/rank_share.hpp"

#include <algorithm>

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
  // The owners' index ranges (particles are sorted by cell, so a brick's particles come in long
  // runs): every rank knows every owner, so every rank builds the same layout and nothing but the
  // blocks themselves is exchanged.
  owner_runs(owner, runs_);
  regions_.resize(static_cast<std::size_t>(comm_.size()));
  for (std::vector<Region>& r : regions_) r.clear();
  for (const SharedColumn& c : columns)
    for (const OwnerRun& run : runs_)
      regions_[static_cast<std::size_t>(run.rank)].push_back(
          {static_cast<char*>(c.data) + run.begin * c.bytes, (run.end - run.begin) * c.bytes});
  comm_.share_regions(regions_);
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
