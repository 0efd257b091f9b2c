// links.cpp — link breaking, damage, crack clusters and severance (see links.hpp; methods.md §2.7).
#include "detfrac/fracture/links.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace detfrac::fracture {

namespace {

struct UnionFind {
  std::vector<std::int32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::int32_t find(std::int32_t a) {
    while (parent[static_cast<std::size_t>(a)] != a) {
      auto& p = parent[static_cast<std::size_t>(a)];
      p = parent[static_cast<std::size_t>(p)];  // path halving
      a = p;
    }
    return a;
  }
  void join(std::int32_t a, std::int32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  }
};

double wrap_deg(double d) {
  while (d > 180) d -= 360;
  while (d <= -180) d += 360;
  return d;
}

}  // namespace

LinkBreaker::LinkBreaker(const std::vector<Eigen::Vector3d>& X, const meshfree::Cylindrical& cyl,
                         const std::vector<double>& volume, const meshfree::Support& support,
                         const meshfree::NeighbourList& nbrs, meshfree::ShapeTable& shapes, Basis basis)
    : X_(X), cyl_(cyl), volume_(volume), support_(support), nbrs_(nbrs), shapes_(shapes), basis_(basis) {
  const std::size_t n = nbrs.rows();
  alive_.assign(nbrs.index.size(), 1);
  cracked_.assign(n, 0);
  dirty_.assign(n, 0);
  broken_count_.assign(n, 0);
  initial_links_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    initial_links_[i] = static_cast<std::int32_t>(nbrs.offset[i + 1] - nbrs.offset[i] - 1);
  stamp_.assign(n, 0);
  side_.assign(n, 0.0);
  crack_time_.assign(n, std::numeric_limits<double>::infinity());
  normal_.assign(n, Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < n; ++i) gradient_ref_ = std::max(gradient_ref_, row_gradient(i));
}

double LinkBreaker::row_gradient(std::size_t i) const {
  double s = 0;
  for (auto k = nbrs_.offset[i]; k < nbrs_.offset[i + 1]; ++k)
    s += shapes_.dN[static_cast<std::size_t>(k)].squaredNorm();
  return std::sqrt(s);
}

double LinkBreaker::damage(std::size_t i) const {
  return initial_links_[i] > 0 ? static_cast<double>(broken_count_[i]) / initial_links_[i] : 0.0;
}

void LinkBreaker::break_entry(std::size_t a, std::int64_t k, double time_s) {
  const auto uk = static_cast<std::size_t>(k);
  const auto b = static_cast<std::size_t>(nbrs_.index[uk]);
  alive_[uk] = 0;
  alive_[static_cast<std::size_t>(shapes_.transpose[uk])] = 0;
  ++broken_count_[a];
  ++broken_count_[b];
  const double separated = delayed_separation_ ? std::numeric_limits<double>::infinity() : time_s;
  broken_.push_back(
      {static_cast<std::int32_t>(a), static_cast<std::int32_t>(b), time_s, 0.5 * (X_[a] + X_[b]), separated});
  if (!delayed_separation_) {
    ++separated_;
    const auto last = static_cast<std::int64_t>(broken_.size());
    log_separation(last - 1, last);
  }
  for (auto p : {a, b})
    if (!dirty_[p]) {
      dirty_[p] = 1;
      pending_.push_back(p);
    }
}

int LinkBreaker::crack(std::size_t k, const Eigen::Vector3d& normal_ref, double time_s, double coplanar_m) {
  if (cracked_[k]) return 0;
  cracked_[k] = 1;
  crack_time_[k] = time_s;
  const double len = normal_ref.norm();
  if (!(len > 0)) return 0;
  const Eigen::Vector3d N = normal_ref / len;
  normal_[k] = N;
  // Points within this distance of the plane (lattice points coplanar with X_k, up to round-off) count as
  // on k's side, so a plane through a lattice column cannot leave that column bridging the crack.
  const double eps = std::max(1e-9 * support_.max_axis_m(), coplanar_m);
  if (++stamp_value_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    stamp_value_ = 1;
  }
  const auto& off = nbrs_.offset;
  const auto& idx = nbrs_.index;
  for (auto e = off[k]; e < off[k + 1]; ++e) {
    const auto j = static_cast<std::size_t>(idx[static_cast<std::size_t>(e)]);
    stamp_[j] = stamp_value_;
    side_[j] = (X_[j] - X_[k]).dot(N);
  }
  side_[k] = 0.0;
  int count = 0;
  for (auto e = off[k]; e < off[k + 1]; ++e) {
    const auto a = static_cast<std::size_t>(idx[static_cast<std::size_t>(e)]);
    const bool a_plus = side_[a] > eps;
    for (auto f = off[a]; f < off[a + 1]; ++f) {
      const auto uf = static_cast<std::size_t>(f);
      const auto b = static_cast<std::size_t>(idx[uf]);
      if (b <= a || !alive_[uf] || stamp_[b] != stamp_value_) continue;
      if ((side_[b] > eps) == a_plus) continue;
      if (std::isfinite(disc_radius_m_)) {
        // Where the segment meets the plane: X_a + s (X_b − X_a), s = d_a / (d_a − d_b).
        const double da = side_[a], db = side_[b];
        const double s = std::abs(da - db) > 0 ? da / (da - db) : 0.5;
        const Eigen::Vector3d hit = X_[a] + s * (X_[b] - X_[a]);
        if ((hit - X_[k]).norm() > disc_radius_m_) continue;
      }
      break_entry(a, f, time_s);
      ++count;
    }
  }
  return count;
}

void LinkBreaker::separate(std::int64_t begin, std::int64_t end, double time_s) {
  for (auto k = begin; k < end; ++k) {
    auto& l = broken_[static_cast<std::size_t>(k)];
    if (std::isfinite(l.separated_s)) continue;
    l.separated_s = time_s;
    ++separated_;
  }
  log_separation(begin, end);
}

void LinkBreaker::log_separation(std::int64_t begin, std::int64_t end) {
  if (begin >= end) return;
  if (!separations_.empty() && separations_.back().second == begin)
    separations_.back().second = end;
  else
    separations_.emplace_back(begin, end);
}

int LinkBreaker::cut_loose(std::size_t k, double time_s) {
  cracked_[k] = 1;
  crack_time_[k] = std::min(crack_time_[k], time_s);
  int count = 0;
  for (auto e = nbrs_.offset[k]; e < nbrs_.offset[k + 1]; ++e) {
    const auto ue = static_cast<std::size_t>(e);
    if (static_cast<std::size_t>(nbrs_.index[ue]) == k || !alive_[ue]) continue;
    break_entry(k, e, time_s);
    ++count;
  }
  // A fragment carries no stress: nothing for a tie to hold.
  separate(static_cast<std::int64_t>(broken_.size()) - count, static_cast<std::int64_t>(broken_.size()),
           time_s);
  return count;
}

const std::vector<std::size_t>& LinkBreaker::rebuild() {
  std::sort(pending_.begin(), pending_.end());
  rebuilt_.swap(pending_);
  pending_.clear();
  for (auto i : rebuilt_) {
    const bool was_regular = shapes_.basis_terms[i] != 0;
    const int terms = meshfree::rebuild_row(shapes_, i, nbrs_, alive_, X_, cyl_, volume_, support_, basis_,
                                            scratch_row_, scratch_);
    int final_terms = terms;
    if (terms != 0 && row_gradient(i) > kMaxGradientGrowth * gradient_ref_) {
      // A sliver: cut it loose rather than let it set the time step of the whole body.
      for (auto k = nbrs_.offset[i]; k < nbrs_.offset[i + 1]; ++k) {
        const auto uk = static_cast<std::size_t>(k);
        shapes_.N[uk] = static_cast<std::size_t>(nbrs_.index[uk]) == i ? 1.0 : 0.0;
        shapes_.dN[uk].setZero();
        const auto kt = static_cast<std::size_t>(shapes_.transpose[uk]);
        shapes_.N_t[kt] = shapes_.N[uk];
        shapes_.dN_t[kt].setZero();
      }
      shapes_.basis_terms[i] = 0;
      final_terms = 0;
    }
    if (final_terms == 0 && was_regular) ++free_particles_;
    if (final_terms != 0) gradient_growth_ = std::max(gradient_growth_, row_gradient(i) / gradient_ref_);
    dirty_[i] = 0;
  }
  rebuilt_total_ += static_cast<std::int64_t>(rebuilt_.size());
  return rebuilt_;
}

bool LinkBreaker::severed(const std::vector<std::int32_t>& end_a,
                          const std::vector<std::int32_t>& end_b) const {
  const std::size_t n = nbrs_.rows();
  UnionFind uf(n);
  for (std::size_t i = 0; i < n; ++i)
    for (auto e = nbrs_.offset[i]; e < nbrs_.offset[i + 1]; ++e) {
      const auto j = nbrs_.index[static_cast<std::size_t>(e)];
      if (static_cast<std::size_t>(j) > i && alive_[static_cast<std::size_t>(e)])
        uf.join(static_cast<std::int32_t>(i), j);
    }
  for (const auto& l : broken_)
    if (!std::isfinite(l.separated_s)) uf.join(l.a, l.b);
  std::vector<std::int32_t> roots;
  for (auto a : end_a) roots.push_back(uf.find(a));
  std::sort(roots.begin(), roots.end());
  for (auto b : end_b)
    if (std::binary_search(roots.begin(), roots.end(), uf.find(b))) return false;
  return true;
}

std::int64_t LinkBreaker::ligament_particles(const std::vector<std::int32_t>& end_a,
                                             const std::vector<std::int32_t>& end_b, Links links,
                                             std::vector<std::int32_t>* cut) const {
  // Residual graph: node 2i = particle i's entry, 2i + 1 its exit; the unit arc between them makes the chains
  // particle-disjoint. A joining link i-j gives exit(i) -> entry(j) and exit(j) -> entry(i). The particles of
  // the two sets are not counted: S feeds the exits of end_a, the entries of end_b feed T, without limit.
  // The arcs are stored by tail node (compressed rows: each node's arcs contiguous, with the position of the
  // reverse arc), so that a phase's breadth-first search streams through memory; at 140k particles a phase
  // scans 15 M arcs, and the layout with an index per arc took ~0.2 s a phase.
  const std::size_t n = nbrs_.rows();
  const auto S = static_cast<std::int32_t>(2 * n), T = S + 1;
  constexpr std::int32_t kUnlimited = std::numeric_limits<std::int32_t>::max() / 2;
  std::vector<std::uint8_t> terminal(n, 0);
  for (auto a : end_a) terminal[static_cast<std::size_t>(a)] = 1;
  for (auto b : end_b) terminal[static_cast<std::size_t>(b)] = 1;
  // Every arc u -> v of capacity c, with its reverse v -> u of capacity 0, twice: to count, then to place.
  auto for_each_arc = [&](auto&& arc) {
    for (std::size_t i = 0; i < n; ++i)
      arc(static_cast<std::int32_t>(2 * i), static_cast<std::int32_t>(2 * i + 1),
          terminal[i] ? kUnlimited : 1);
    auto join = [&](std::int32_t i, std::int32_t j) {
      arc(2 * i + 1, 2 * j, 1);
      arc(2 * j + 1, 2 * i, 1);
    };
    for (std::size_t i = 0; i < n; ++i)
      for (auto e = nbrs_.offset[i]; e < nbrs_.offset[i + 1]; ++e) {
        const auto j = nbrs_.index[static_cast<std::size_t>(e)];
        if (static_cast<std::size_t>(j) > i &&
            (links == Links::intact || alive_[static_cast<std::size_t>(e)]))
          join(static_cast<std::int32_t>(i), j);
      }
    if (links == Links::joining)
      for (const auto& l : broken_)
        if (!std::isfinite(l.separated_s)) join(l.a, l.b);
    for (auto a : end_a) arc(S, 2 * a + 1, kUnlimited);
    for (auto b : end_b) arc(2 * b, T, kUnlimited);
  };
  const std::size_t nodes = 2 * n + 2;
  std::vector<std::int64_t> head(nodes + 1, 0);
  for_each_arc([&](std::int32_t u, std::int32_t v, std::int32_t) {
    ++head[static_cast<std::size_t>(u) + 1];
    ++head[static_cast<std::size_t>(v) + 1];
  });
  for (std::size_t u = 0; u < nodes; ++u) head[u + 1] += head[u];
  const auto arcs = static_cast<std::size_t>(head[nodes]);
  std::vector<std::int32_t> to(arcs), cap(arcs);
  std::vector<std::int64_t> rev(arcs);
  {
    std::vector<std::int64_t> fill(head.begin(), head.end() - 1);
    for_each_arc([&](std::int32_t u, std::int32_t v, std::int32_t c) {
      const auto ku = fill[static_cast<std::size_t>(u)]++, kv = fill[static_cast<std::size_t>(v)]++;
      to[static_cast<std::size_t>(ku)] = v, cap[static_cast<std::size_t>(ku)] = c,
      rev[static_cast<std::size_t>(ku)] = kv;
      to[static_cast<std::size_t>(kv)] = u, cap[static_cast<std::size_t>(kv)] = 0,
      rev[static_cast<std::size_t>(kv)] = ku;
    });
  }
  std::vector<std::int32_t> level(nodes), queue, path_node;
  std::vector<std::int64_t> next(nodes), path_arc;
  queue.reserve(nodes);
  std::int64_t flow = 0;
  for (;;) {
    // Levels from S over arcs with capacity left.
    std::fill(level.begin(), level.end(), -1);
    queue.assign(1, S);
    level[static_cast<std::size_t>(S)] = 0;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const auto u = static_cast<std::size_t>(queue[q]);
      const std::int32_t lv = level[u] + 1;
      for (auto e = head[u]; e < head[u + 1]; ++e) {
        const auto k = static_cast<std::size_t>(e);
        const auto v = static_cast<std::size_t>(to[k]);
        if (cap[k] > 0 && level[v] < 0) {
          level[v] = lv;
          queue.push_back(static_cast<std::int32_t>(v));
        }
      }
    }
    if (level[static_cast<std::size_t>(T)] < 0) {
      // Max-flow min-cut: the particles whose entry S still reaches and whose exit it does not.
      if (cut) {
        cut->clear();
        for (std::size_t i = 0; i < n; ++i)
          if (level[2 * i] >= 0 && level[2 * i + 1] < 0) cut->push_back(static_cast<std::int32_t>(i));
      }
      return flow;
    }
    // Blocking flow: depth-first along rising levels, each arc tried once per phase (current-arc pointers);
    // every augmenting path carries one unit (each one passes a unit arc: S and T are not linked directly).
    for (std::size_t u = 0; u < nodes; ++u) next[u] = head[u];
    for (;;) {
      path_arc.clear();
      path_node.clear();
      auto u = S;
      bool found = false;
      while (true) {
        if (u == T) {
          found = true;
          break;
        }
        const auto uu = static_cast<std::size_t>(u);
        bool advanced = false;
        for (; next[uu] < head[uu + 1]; ++next[uu]) {
          const auto k = static_cast<std::size_t>(next[uu]);
          const auto v = static_cast<std::size_t>(to[k]);
          if (cap[k] > 0 && level[v] == level[uu] + 1) {
            path_arc.push_back(next[uu]);
            path_node.push_back(u);
            u = static_cast<std::int32_t>(v);
            advanced = true;
            break;
          }
        }
        if (advanced) continue;
        // Dead end: no way on from u in this phase; retreat.
        level[uu] = -1;
        if (path_arc.empty()) break;
        u = path_node.back();
        path_arc.pop_back();
        path_node.pop_back();
        ++next[static_cast<std::size_t>(u)];
      }
      if (!found) break;
      for (auto k : path_arc) {
        cap[static_cast<std::size_t>(k)] -= 1;
        cap[static_cast<std::size_t>(rev[static_cast<std::size_t>(k)])] += 1;
      }
      ++flow;
    }
  }
}

std::vector<Crack> LinkBreaker::cracks() const {
  UnionFind uf(nbrs_.rows());
  for (const auto& l : broken_)
    if (std::isfinite(l.separated_s)) uf.join(l.a, l.b);
  std::map<std::int32_t, std::vector<std::size_t>> groups;  // ordered: clusters come out by lowest particle
  for (std::size_t k = 0; k < broken_.size(); ++k)
    if (std::isfinite(broken_[k].separated_s)) groups[uf.find(broken_[k].a)].push_back(k);
  std::vector<Crack> out;
  for (const auto& [root, members] : groups) {
    Crack c;
    c.links = static_cast<std::int64_t>(members.size());
    double sx = 0, sy = 0;
    for (auto k : members) {
      const auto& m = broken_[k].midpoint_m;
      const double h = std::hypot(m.x(), m.y());
      sx += m.x() / h;
      sy += m.y() / h;
    }
    const double mean_deg = std::atan2(sy, sx) * 180 / std::numbers::pi;
    bool first = true;
    for (auto k : members) {
      const auto& l = broken_[k];
      const auto& m = l.midpoint_m;
      const double th = wrap_deg(std::atan2(m.y(), m.x()) * 180 / std::numbers::pi - mean_deg);
      if (first) {
        c.z_min_m = c.z_max_m = m.z();
        c.theta_min_deg = c.theta_max_deg = th;
        c.first_time_s = c.last_time_s = l.separated_s;
        c.tip_low_m = c.tip_high_m = m;
        first = false;
        continue;
      }
      if (m.z() < c.z_min_m) c.z_min_m = m.z(), c.tip_low_m = m;
      if (m.z() > c.z_max_m) c.z_max_m = m.z(), c.tip_high_m = m;
      c.theta_min_deg = std::min(c.theta_min_deg, th);
      c.theta_max_deg = std::max(c.theta_max_deg, th);
      c.first_time_s = std::min(c.first_time_s, l.separated_s);
      c.last_time_s = std::max(c.last_time_s, l.separated_s);
    }
    c.theta_extent_deg = c.theta_max_deg - c.theta_min_deg;
    std::vector<std::size_t> by_time(members);
    std::sort(by_time.begin(), by_time.end(),
              [&](std::size_t a, std::size_t b) { return broken_[a].separated_s < broken_[b].separated_s; });
    for (auto k : by_time) {
      const double t = broken_[k].separated_s, z = broken_[k].midpoint_m.z();
      if (c.tip_history.empty()) {
        c.tip_history.push_back({t, z, z});
        continue;
      }
      auto last = c.tip_history.back();
      if (z >= last[1] && z <= last[2]) continue;
      last[0] = t;
      last[1] = std::min(last[1], z);
      last[2] = std::max(last[2], z);
      if (c.tip_history.back()[0] == t)
        c.tip_history.back() = last;
      else
        c.tip_history.push_back(last);
    }
    auto mean_speed = [&](int col) {
      const auto& h = c.tip_history;
      const double total = std::abs(h.back()[col] - h.front()[col]);
      if (total < 1e-3) return 0.0;
      double t10 = -1, t90 = -1;
      for (const auto& row : h) {
        const double adv = std::abs(row[col] - h.front()[col]);
        if (t10 < 0 && adv >= 0.1 * total) t10 = row[0];
        if (t90 < 0 && adv >= 0.9 * total) t90 = row[0];
      }
      return t90 > t10 ? 0.8 * total / (t90 - t10) : 0.0;
    };
    c.tip_speed_mean_low_m_s = mean_speed(1);
    c.tip_speed_mean_high_m_s = mean_speed(2);
    for (std::size_t a = 0; a < c.tip_history.size(); ++a)
      for (std::size_t b = a + 1; b < c.tip_history.size(); ++b) {
        const double dt = c.tip_history[b][0] - c.tip_history[a][0];
        if (dt < Crack::kTipSpeedWindow_s) continue;
        const double dz =
            std::max(c.tip_history[a][1] - c.tip_history[b][1], c.tip_history[b][2] - c.tip_history[a][2]);
        c.tip_speed_max_m_s = std::max(c.tip_speed_max_m_s, dz / dt);
        break;  // the shortest admissible window from a
      }
    c.theta_min_deg = wrap_deg(c.theta_min_deg + mean_deg);
    c.theta_max_deg = wrap_deg(c.theta_max_deg + mean_deg);
    out.push_back(c);
  }
  return out;
}

void LinkBreaker::save_state(StateArchive& a) const {
  if (!pending_.empty()) throw std::logic_error("LinkBreaker::save_state with a rebuild pending");
  const std::size_t n = nbrs_.rows();
  a.put("fracture.alive", alive_);
  a.put("fracture.cracked", cracked_);
  a.put("fracture.broken_count", std::vector<std::int64_t>(broken_count_.begin(), broken_count_.end()));
  std::vector<std::int64_t> ab;
  std::vector<double> link;
  ab.reserve(2 * broken_.size());
  link.reserve(5 * broken_.size());
  for (const auto& l : broken_) {
    ab.insert(ab.end(), {l.a, l.b});
    link.insert(link.end(), {l.time_s, l.midpoint_m.x(), l.midpoint_m.y(), l.midpoint_m.z(), l.separated_s});
  }
  a.put("fracture.broken_ab", std::move(ab), 2);
  a.put("fracture.broken_t_mid_sep", std::move(link), 5);
  a.put("fracture.crack_time", crack_time_);
  a.put_eigen("fracture.normal", normal_);
  a.put("fracture.counts", std::vector<std::int64_t>{separated_, rebuilt_total_, free_particles_});
  a.put_scalar("fracture.gradient_growth", gradient_growth_);
  // Every row that lost a link was rebuilt (break_entry marks both ends); the others are the intact table.
  std::vector<std::int64_t> rows;
  std::vector<double> N;
  std::vector<Eigen::Vector3d> dN;
  std::vector<std::uint8_t> terms;
  for (std::size_t i = 0; i < n; ++i) {
    if (broken_count_[i] == 0) continue;
    rows.push_back(static_cast<std::int64_t>(i));
    terms.push_back(shapes_.basis_terms[i]);
    for (auto k = nbrs_.offset[i]; k < nbrs_.offset[i + 1]; ++k) {
      N.push_back(shapes_.N[static_cast<std::size_t>(k)]);
      dN.push_back(shapes_.dN[static_cast<std::size_t>(k)]);
    }
  }
  a.put("fracture.rows", std::move(rows));
  a.put("fracture.row_basis_terms", std::move(terms));
  a.put("fracture.row_N", std::move(N));
  a.put_eigen("fracture.row_dN", dN);
}

void LinkBreaker::restore_state(const StateArchive& a) {
  const std::size_t n = nbrs_.rows();
  alive_ = a.get<std::uint8_t>("fracture.alive", 1, nbrs_.index.size());
  cracked_ = a.get<std::uint8_t>("fracture.cracked", 1, n);
  const auto& bc = a.get<std::int64_t>("fracture.broken_count", 1, n);
  broken_count_.assign(bc.begin(), bc.end());
  const auto& ab = a.get<std::int64_t>("fracture.broken_ab", 2);
  const auto& link = a.get<double>("fracture.broken_t_mid_sep", 5, ab.size() / 2);
  broken_.clear();
  for (std::size_t m = 0; m < ab.size() / 2; ++m)
    broken_.push_back({static_cast<std::int32_t>(ab[2 * m]), static_cast<std::int32_t>(ab[2 * m + 1]),
                       link[5 * m], Eigen::Vector3d(link[5 * m + 1], link[5 * m + 2], link[5 * m + 3]),
                       link[5 * m + 4]});
  crack_time_ = a.get<double>("fracture.crack_time", 1, n);
  a.get_eigen("fracture.normal", normal_, n);
  const auto& counts = a.get<std::int64_t>("fracture.counts", 1, 3);
  separated_ = counts[0];
  rebuilt_total_ = counts[1];
  free_particles_ = counts[2];
  gradient_growth_ = a.get_scalar("fracture.gradient_growth");
  const auto& rows = a.get<std::int64_t>("fracture.rows");
  const auto& terms = a.get<std::uint8_t>("fracture.row_basis_terms", 1, rows.size());
  const auto& N = a.get<double>("fracture.row_N");
  std::vector<Eigen::Vector3d> dN;
  a.get_eigen("fracture.row_dN", dN, N.size());
  std::size_t e = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const auto i = static_cast<std::size_t>(rows[r]);
    if (i >= n || broken_count_[i] == 0)
      throw std::runtime_error("checkpoint: rebuilt rows do not match the links");
    shapes_.basis_terms[i] = terms[r];
    for (auto k = nbrs_.offset[i]; k < nbrs_.offset[i + 1]; ++k, ++e) {
      if (e >= N.size()) throw std::runtime_error("checkpoint: fewer shape-function entries than rows");
      const auto uk = static_cast<std::size_t>(k);
      shapes_.N[uk] = N[e];
      shapes_.dN[uk] = dN[e];
      const auto kt = static_cast<std::size_t>(shapes_.transpose[uk]);
      shapes_.N_t[kt] = N[e];
      shapes_.dN_t[kt] = dN[e];
    }
  }
  if (e != N.size()) throw std::runtime_error("checkpoint: more shape-function entries than rows");
  std::fill(dirty_.begin(), dirty_.end(), 0);
  pending_.clear();
  rebuilt_.clear();
}

}  // namespace detfrac::fracture
