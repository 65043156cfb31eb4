#include "neighbor/contact_history.hpp"

#include <algorithm>
#include <limits>

namespace granlift::neighbor {

std::vector<std::uint32_t> index_of_tag(const Particles& p) {
  std::uint32_t mx = 0;
  for (auto t : p.tag) mx = std::max(mx, t);
  std::vector<std::uint32_t> idx(p.size() ? mx + 1 : 0, std::numeric_limits<std::uint32_t>::max());
  for (std::size_t i = 0; i < p.size(); ++i) idx[p.tag[i]] = static_cast<std::uint32_t>(i);
  return idx;
}

void HistoryBuckets::fill(std::size_t n, const std::vector<VerletList::HistoryEntry>& h,
                          const std::vector<std::uint32_t>& index_of_tag) {
  start.assign(n + 1, 0);
  for (const auto& e : h) {
    ++start[index_of_tag[e.tag_i] + 1];
    ++start[index_of_tag[e.tag_j] + 1];
  }
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  partner_tag.resize(start[n]);
  xi.resize(3 * start[n]);
  std::vector<std::uint32_t> fillp(start.begin(), start.end() - 1);
  for (const auto& e : h) {
    const std::uint32_t a = fillp[index_of_tag[e.tag_i]]++;
    partner_tag[a] = e.tag_j;
    for (int k = 0; k < 3; ++k) xi[3 * a + k] = e.xi[k];
    const std::uint32_t b = fillp[index_of_tag[e.tag_j]]++;
    partner_tag[b] = e.tag_i;
    for (int k = 0; k < 3; ++k) xi[3 * b + k] = -e.xi[k];
  }
}

HistoryCarry VerletList::carry_history(const Particles& p) {
  const bool by_index = first.size() == p.size() + 1 && tags_ == p.tag;
  HistoryCarry c{by_index, {old_first_, old_partner_, old_history_, {}, {}, {}}, {}, {}, {}};
  if (by_index) {
    old_first_.swap(first);
    old_partner_.swap(partner);
    old_history_.swap(history);
    c.old.tracked_i.swap(tracked_i);
    c.old.tracked_j.swap(tracked_j);
    c.old.tracked_history.swap(tracked_history);
  } else {
    c.saved = export_history();
  }
  return c;
}

std::vector<VerletList::HistoryEntry> VerletList::export_history() const {
  // By the tags the particles had at the build: the lists' indices are
  // those of that build, whatever happened to the particles since.
  std::vector<HistoryEntry> h;
  h.reserve(partner.size() / 2 + tracked_i.size());
  if (first.size() == tags_.size() + 1) {
    for (std::size_t i = 0; i < tags_.size(); ++i)
      for (std::uint32_t k = first[i]; k < first[i + 1]; ++k) {
        const double* s = &history[3 * k];
        if (s[0] != 0.0 || s[1] != 0.0 || s[2] != 0.0)
          h.push_back({tags_[i], tags_[partner[k]], {s[0], s[1], s[2]}});
      }
  }
  for (std::size_t k = 0; k < tracked_i.size(); ++k) {
    const double* s = &tracked_history[3 * k];
    if (s[0] != 0.0 || s[1] != 0.0 || s[2] != 0.0)
      h.push_back({tags_[tracked_i[k]], tags_[tracked_j[k]], {s[0], s[1], s[2]}});
  }
  return h;
}

void VerletList::import_history(const Particles& p, const std::vector<HistoryEntry>& h) {
  HistoryBuckets buckets;
  buckets.fill(p.size(), h, index_of_tag(p));
  for (std::size_t i = 0; i + 1 < first.size(); ++i)
    for (std::uint32_t k = first[i]; k < first[i + 1]; ++k)
      buckets.find(static_cast<std::uint32_t>(i), p.tag[partner[k]], &history[3 * k]);
  for (std::size_t k = 0; k < tracked_i.size(); ++k)
    buckets.find(tracked_i[k], p.tag[tracked_j[k]], &tracked_history[3 * k]);
}

}  // namespace granlift::neighbor
