#include "parallel/domain.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "parallel/particle_records.hpp"

namespace granlift::parallel {

namespace {
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr auto kIntruder = static_cast<std::uint8_t>(Kind::Intruder);

void wrap(Particles& p, const Box& box) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.x[i] = box.wrap(p.x[i], 0);
    p.y[i] = box.wrap(p.y[i], 1);
    p.z[i] = box.wrap(p.z[i], 2);
  }
}

// Indices of p in tag order.
std::vector<std::uint32_t> tag_order(const Particles& p) {
  std::vector<std::uint32_t> o(p.size());
  std::iota(o.begin(), o.end(), 0u);
  std::sort(o.begin(), o.end(), [&](auto a, auto b) { return p.tag[a] < p.tag[b]; });
  return o;
}

// Entry seen from the smaller tag.
neighbor::VerletList::HistoryEntry oriented(neighbor::VerletList::HistoryEntry e) {
  if (e.tag_i > e.tag_j) {
    std::swap(e.tag_i, e.tag_j);
    for (double& c : e.xi) c = -c;
  }
  return e;
}
}  // namespace

Domain::Domain(MPI_Comm comm, const std::array<int, 3>& grid) : comm_(comm), dims_(grid) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
  if (grid[0] * grid[1] * grid[2] != size_)
    throw std::invalid_argument("domain: the rank grid's product must equal the number of ranks");
}

std::vector<std::vector<double>> Domain::exchange(const std::vector<std::vector<double>>& out) const {
  std::vector<int> sc(size_), rc(size_), sd(size_), rd(size_);
  for (int r = 0; r < size_; ++r) sc[r] = static_cast<int>(out[r].size());
  MPI_Alltoall(sc.data(), 1, MPI_INT, rc.data(), 1, MPI_INT, comm_);
  std::vector<double> send;
  for (int r = 0; r < size_; ++r) {
    sd[r] = static_cast<int>(send.size());
    send.insert(send.end(), out[r].begin(), out[r].end());
  }
  int total = 0;
  for (int r = 0; r < size_; ++r) {
    rd[r] = total;
    total += rc[r];
  }
  std::vector<double> recv(total);
  MPI_Alltoallv(send.data(), sc.data(), sd.data(), MPI_DOUBLE, recv.data(), rc.data(), rd.data(),
                MPI_DOUBLE, comm_);
  std::vector<std::vector<double>> in(size_);
  for (int r = 0; r < size_; ++r) in[r].assign(recv.begin() + rd[r], recv.begin() + rd[r] + rc[r]);
  return in;
}

std::vector<double> Domain::gather_to_root(const std::vector<double>& mine) const {
  const int n = static_cast<int>(mine.size());
  std::vector<int> counts(size_), displ(size_);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm_);
  int total = 0;
  for (int r = 0; r < size_; ++r) {
    displ[r] = total;
    total += counts[r];
  }
  std::vector<double> all(rank_ == 0 ? total : 0);
  MPI_Gatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displ.data(), MPI_DOUBLE, 0,
              comm_);
  return all;
}

void Domain::distribute(integrate::Simulation& s) {
  Particles& p = s.particles;
  const Box& box = s.box;
  std::vector<std::vector<double>> moving(size_), hist_out(size_);
  Particles mine;
  if (!distributed_) {
    // Every rank holds every particle: the grid, the ghost reach and the
    // tag range come from all of them alike.
    wrap(p, box);
    if (!have_grid_) grid_ = SubdomainGrid::make(dims_, box, p);
    grid_.box = box;
    have_grid_ = true;
    double rbulk = 0, rall = 0;
    std::size_t intruders = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      rall = std::max(rall, p.radius[i]);
      if (p.kind[i] == kIntruder) ++intruders;
      else rbulk = std::max(rbulk, p.radius[i]);
      tag_count_ = std::max(tag_count_, p.tag[i] + 1);
    }
    // The neighbour list's largest pair cut-off (VerletList::build).
    reach_ = (intruders > 1 ? 2.0 * rall : rall + rbulk) + s.neighbors.settings().skin;
    std::vector<std::uint32_t> keep;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (grid_.owner(p.x[i], p.y[i], p.z[i]) == rank_) keep.push_back(static_cast<std::uint32_t>(i));
    mine = subset(p, keep);
  } else {
    // The contacts of owned particles go, by tag, to the new owners of
    // both particles; owned particles that left go to theirs.
    const auto hist = s.neighbors.export_history();
    wrap(p, box);
    for (const auto& e : hist) {
      if (!owned_tag_[e.tag_i] && !owned_tag_[e.tag_j]) continue;
      const std::uint32_t a = index_of_[e.tag_i], b = index_of_[e.tag_j];
      const int ra = grid_.owner(p.x[a], p.y[a], p.z[a]);
      const int rb = grid_.owner(p.x[b], p.y[b], p.z[b]);
      append_history(e, hist_out[ra]);
      if (rb != ra) append_history(e, hist_out[rb]);
    }
    std::vector<std::uint32_t> keep;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!owned_[i]) continue;
      const int r = grid_.owner(p.x[i], p.y[i], p.z[i]);
      if (r == rank_) keep.push_back(static_cast<std::uint32_t>(i));
      else {
        append_record(p, i, moving[r]);
        ++traffic_.migrated;
      }
    }
    mine = subset(p, keep);
    for (const auto& in : exchange(moving))
      for (std::size_t k = 0; k < in.size(); k += kRecord) push_record(&in[k], mine);
  }
  std::vector<neighbor::VerletList::HistoryEntry> incoming;
  for (const auto& in : exchange(hist_out))
    for (std::size_t k = 0; k < in.size(); k += kHistoryRecord) incoming.push_back(history_record(&in[k]));

  // Owned particles in tag order, then the ghosts: to every rank whose
  // subdomain is within reach, the intruders to all.
  mine = subset(mine, tag_order(mine));
  owned_tag_.assign(tag_count_, 0);
  for (auto t : mine.tag) owned_tag_[t] = 1;
  std::vector<std::vector<double>> ghosts_out(size_);
  std::vector<std::vector<std::uint32_t>> send_tags(size_);
  for (std::size_t i = 0; i < mine.size(); ++i)
    for (int r = 0; r < size_; ++r) {
      if (r == rank_) continue;
      if (mine.kind[i] == kIntruder || grid_.near(r, mine.x[i], mine.y[i], mine.z[i], reach_)) {
        append_record(mine, i, ghosts_out[r]);
        send_tags[r].push_back(mine.tag[i]);
      }
    }
  std::vector<std::vector<std::uint32_t>> recv_tags(size_);
  Particles local = std::move(mine);
  const std::size_t owned_count = local.size();
  const auto ghosts_in = exchange(ghosts_out);
  for (int r = 0; r < size_; ++r)
    for (std::size_t k = 0; k < ghosts_in[r].size(); k += kRecord)
      recv_tags[r].push_back(push_record(&ghosts_in[r][k], local));

  // The list: its old history is void (other particles, other indices);
  // the contacts of owned particles come from the incoming entries.
  std::fill(s.neighbors.history.begin(), s.neighbors.history.end(), 0.0);
  std::fill(s.neighbors.tracked_history.begin(), s.neighbors.tracked_history.end(), 0.0);
  p = std::move(local);
  s.neighbors.build(p, box, s.time);
  index_of_.assign(tag_count_, kNone);
  owned_.assign(p.size(), 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    index_of_[p.tag[i]] = static_cast<std::uint32_t>(i);
    owned_[i] = owned_tag_[p.tag[i]];
  }
  std::vector<neighbor::VerletList::HistoryEntry> here;
  for (const auto& e : incoming)
    if (index_of_[e.tag_i] != kNone && index_of_[e.tag_j] != kNone) here.push_back(e);
  if (!here.empty()) s.neighbors.import_history(p, here);

  // The ghost refresh's index lists and message layout.
  send_idx_.assign(size_, {});
  recv_idx_.assign(size_, {});
  fwd_send_counts_.assign(size_, 0);
  fwd_recv_counts_.assign(size_, 0);
  fwd_send_displ_.assign(size_, 0);
  fwd_recv_displ_.assign(size_, 0);
  int ns = 0, nr = 0;
  for (int r = 0; r < size_; ++r) {
    for (auto t : send_tags[r]) send_idx_[r].push_back(index_of_[t]);
    for (auto t : recv_tags[r]) recv_idx_[r].push_back(index_of_[t]);
    fwd_send_counts_[r] = static_cast<int>(kMotion * send_idx_[r].size());
    fwd_recv_counts_[r] = static_cast<int>(kMotion * recv_idx_[r].size());
    fwd_send_displ_[r] = ns;
    fwd_recv_displ_[r] = nr;
    ns += fwd_send_counts_[r];
    nr += fwd_recv_counts_[r];
  }
  fwd_send_.resize(ns);
  fwd_recv_.resize(nr);
  traffic_.owned = owned_count;
  traffic_.ghosts = p.size() - owned_count;
  traffic_.forward_bytes = sizeof(double) * static_cast<std::size_t>(ns);
  ++traffic_.distributes;
  distributed_ = true;
}

void Domain::forward(integrate::Simulation& s) {
  Particles& p = s.particles;
  std::vector<double> buf;
  std::size_t at = 0;
  for (int r = 0; r < size_; ++r)
    for (auto i : send_idx_[r]) {
      buf.clear();
      append_motion(p, i, buf);
      std::copy(buf.begin(), buf.end(), fwd_send_.begin() + at);
      at += kMotion;
    }
  MPI_Alltoallv(fwd_send_.data(), fwd_send_counts_.data(), fwd_send_displ_.data(), MPI_DOUBLE,
                fwd_recv_.data(), fwd_recv_counts_.data(), fwd_recv_displ_.data(), MPI_DOUBLE, comm_);
  at = 0;
  for (int r = 0; r < size_; ++r)
    for (auto i : recv_idx_[r]) {
      set_motion(&fwd_recv_[at], p, i);
      at += kMotion;
    }
}

int Domain::agree(int level) const {
  int out = level;
  MPI_Allreduce(&level, &out, 1, MPI_INT, MPI_MAX, comm_);
  return out;
}

void Domain::sum(double* v, std::size_t n) const {
  std::vector<double> all(n * size_);
  MPI_Allgather(v, static_cast<int>(n), MPI_DOUBLE, all.data(), static_cast<int>(n), MPI_DOUBLE, comm_);
  for (std::size_t k = 0; k < n; ++k) {
    double t = all[k];
    for (int r = 1; r < size_; ++r) t += all[r * n + k];
    v[k] = t;
  }
}

Particles Domain::gather_particles(const Particles& local) const {
  std::vector<double> mine;
  for (std::size_t i = 0; i < local.size(); ++i)
    if (owned_[i]) append_record(local, i, mine);
  const auto all = gather_to_root(mine);
  Particles p;
  for (std::size_t k = 0; k < all.size(); k += kRecord) push_record(&all[k], p);
  return subset(p, tag_order(p));
}

std::vector<neighbor::VerletList::HistoryEntry> Domain::gather_history(
    const integrate::Simulation& s) const {
  // A pair across a face is listed on two ranks: it goes once, from the
  // owner of its smaller tag.
  std::vector<double> mine;
  for (const auto& e : s.neighbors.export_history()) {
    const auto o = oriented(e);
    if (owned_tag_[o.tag_i]) append_history(o, mine);
  }
  const auto all = gather_to_root(mine);
  std::vector<neighbor::VerletList::HistoryEntry> h;
  for (std::size_t k = 0; k < all.size(); k += kHistoryRecord) h.push_back(history_record(&all[k]));
  std::sort(h.begin(), h.end(), [](const auto& a, const auto& b) {
    return a.tag_i != b.tag_i ? a.tag_i < b.tag_i : a.tag_j < b.tag_j;
  });
  return h;
}

std::vector<contact::IntruderContact> Domain::gather_intruder_contacts(
    const std::vector<contact::IntruderContact>& local) const {
  static_assert(sizeof(contact::IntruderContact) % sizeof(double) == 0);
  constexpr std::size_t w = sizeof(contact::IntruderContact) / sizeof(double);
  std::vector<double> mine;
  for (const auto& c : local) {
    if (!owned_tag_[c.intruder_tag]) continue;
    const std::size_t at = mine.size();
    mine.resize(at + w);
    std::memcpy(&mine[at], &c, sizeof c);
  }
  const auto all = gather_to_root(mine);
  std::vector<contact::IntruderContact> out(all.size() / w);
  if (!out.empty()) std::memcpy(out.data(), all.data(), all.size() * sizeof(double));
  return out;
}

void Domain::import_history(integrate::Simulation& s,
                            const std::vector<neighbor::VerletList::HistoryEntry>& h) {
  std::vector<neighbor::VerletList::HistoryEntry> here;
  for (const auto& e : h) {
    if (e.tag_i >= tag_count_ || e.tag_j >= tag_count_) continue;
    if (index_of_[e.tag_i] == kNone || index_of_[e.tag_j] == kNone) continue;
    if (owned_tag_[e.tag_i] || owned_tag_[e.tag_j]) here.push_back(e);
  }
  s.neighbors.import_history(s.particles, here);
}

nlohmann::json Domain::statistics() const {
  return {{"owned", traffic_.owned},
          {"ghosts", traffic_.ghosts},
          {"ghost_refresh_bytes", traffic_.forward_bytes},
          {"cell_searches", traffic_.distributes},
          {"migrated", traffic_.migrated}};
}

nlohmann::json Domain::layout() const {
  return {{"ranks", size_}, {"grid", dims_}, {"cuts", grid_.cuts}};
}

bool Domain::set_layout(const nlohmann::json& l) {
  try {
    if (l.at("grid").get<std::array<int, 3>>() != dims_) return false;
    SubdomainGrid g;
    g.n = dims_;
    g.cuts = l.at("cuts").get<std::array<std::vector<double>, 3>>();
    for (int a = 0; a < 3; ++a)
      if (static_cast<int>(g.cuts[a].size()) != dims_[a] - 1) return false;
    grid_ = g;  // the box is set at the first distribute
    have_grid_ = true;
    return true;
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

}  // namespace granlift::parallel
