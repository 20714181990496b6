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
  strategy_.set_partition(comm_.rank(), [d = domain_](const Vec3& p) { return d.rank_of(p); });
}

void RankShare::share_rates(Rates& r, std::uint64_t& pair_evaluations) {
  std::vector<double>* fields[] = {&r.ux, &r.uy, &r.uz, &r.beta, &r.ax, &r.ay, &r.az};
  share_fields(fields, std::size(fields), pair_evaluations);
}

void RankShare::share_sums(EffectSums& s) {
  std::vector<double>* fields[] = {&s.wx, &s.wy, &s.wz, &s.fx, &s.fy, &s.fz};
  share_fields(fields, std::size(fields), s.pair_evaluations);
}

void RankShare::share_fields(std::vector<double>* const* fields, std::size_t count, std::uint64_t& pair_evaluations) {
  if (comm_.size() == 1) return;
  const std::vector<int>& owner = strategy_.owners();
  const int me = comm_.rank();
  const std::size_t n = fields[0]->size();
  const std::size_t kPerParticle = count * sizeof(double);
  // Every rank knows every owner: the sizes need no exchange. Each part starts with the rank's
  // count of pair evaluations, then its particles' rates in increasing index order.
  std::vector<std::size_t> counts(static_cast<std::size_t>(comm_.size()), sizeof(std::uint64_t));
  for (std::size_t i = 0; i < n; ++i) counts[static_cast<std::size_t>(owner[i])] += kPerParticle;
  send_.clear();
  send_.reserve(counts[static_cast<std::size_t>(me)]);
  pack(send_, pair_evaluations);
  for (std::size_t i = 0; i < n; ++i)
    if (owner[i] == me)
      for (std::size_t f = 0; f < count; ++f) pack(send_, (*fields[f])[i]);
  const std::vector<char> all = comm_.allgather_known(send_, counts);
  std::vector<const char*> cursor(counts.size());
  const char* base = all.data();
  pair_evaluations = 0;
  for (std::size_t k = 0; k < counts.size(); ++k) {
    cursor[k] = base;
    pair_evaluations += unpack<std::uint64_t>(cursor[k]);
    base += counts[k];
  }
  for (std::size_t i = 0; i < n; ++i) {
    const char*& c = cursor[static_cast<std::size_t>(owner[i])];
    for (std::size_t f = 0; f < count; ++f) (*fields[f])[i] = unpack<double>(c);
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

GatheredLists gather_lists(Comm& comm, const NeighbourList& local, const VerletCellStrategy& strategy) {
  GatheredLists out;
  const std::vector<int>& owner = strategy.owners();
  const int me = comm.rank();
  std::vector<char> rows;
  for (std::size_t i = 0; i < local.particles(); ++i) {
    if (owner[i] != me) continue;
    pack(rows, local.end(i) - local.begin(i));
    for (std::uint32_t k = local.begin(i); k < local.end(i); ++k) {
      pack(rows, local.partner(k));
      pack(rows, local.image(k));
    }
  }
  std::vector<char> pairs;
  for (const ContactPair& c : strategy.contacts_list()) pack(pairs, c);
  std::vector<std::size_t> row_counts, pair_counts;
  const std::vector<char> all_rows = comm.gather(rows, row_counts);
  const std::vector<char> all_pairs = comm.gather(pairs, pair_counts);
  if (!comm.root()) return out;
  std::vector<const char*> cursor(row_counts.size());
  const char* base = all_rows.data();
  for (std::size_t k = 0; k < row_counts.size(); ++k) {
    cursor[k] = base;
    base += row_counts[k];
  }
  out.list.clear(local.edge());
  for (std::size_t i = 0; i < local.particles(); ++i) {
    const char*& c = cursor[static_cast<std::size_t>(owner[i])];
    const auto m = unpack<std::uint32_t>(c);
    for (std::uint32_t k = 0; k < m; ++k) {
      const auto j = unpack<std::uint32_t>(c);
      const auto im = unpack<std::array<int, 3>>(c);
      out.list.add(j, im[0], im[1], im[2]);
    }
    out.list.close_row();
  }
  out.list.finish();
  out.contacts.resize(all_pairs.size() / sizeof(ContactPair));
  std::copy(all_pairs.begin(), all_pairs.end(), reinterpret_cast<char*>(out.contacts.data()));
  sort_unique(out.contacts);
  return out;
}

}  // namespace sonodem
