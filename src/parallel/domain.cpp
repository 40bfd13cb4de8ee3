#include "parallel/domain.hpp"

#include "geometry/walk.hpp"

#include <metis.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <numeric>
#include <set>

namespace vpmhd::parallel {

int Domain::peer_index(int r) const {
  const auto it = std::lower_bound(peers.begin(), peers.end(), r);
  return (it != peers.end() && *it == r) ? static_cast<int>(it - peers.begin()) : -1;
}

void Domain::build_lists(const Cells& cs) {
  std::set<int> ps;
  std::vector<std::set<int>> to(size), from(size);
  dests.assign(cs.n_top, {});
  std::vector<std::set<int>> dest_set(cs.n_top);
  for (const CellPair& pr : cs.pairs) {
    const int oi = owner[pr.ci], oj = owner[pr.cj];
    if (oi == oj) continue;
    if (oi == rank) {
      ps.insert(oj);
      to[oj].insert(pr.ci);
      from[oj].insert(pr.cj);
      dest_set[pr.ci].insert(oj);
    } else if (oj == rank) {
      ps.insert(oi);
      to[oi].insert(pr.cj);
      from[oi].insert(pr.ci);
      dest_set[pr.cj].insert(oi);
    }
  }
  peers.assign(ps.begin(), ps.end());
  send_cells.assign(peers.size(), {});
  recv_cells.assign(peers.size(), {});
  for (std::size_t q = 0; q < peers.size(); ++q) {
    send_cells[q].assign(to[peers[q]].begin(), to[peers[q]].end());
    recv_cells[q].assign(from[peers[q]].begin(), from[peers[q]].end());
  }
  for (int c = 0; c < cs.n_top; ++c) dests[c].assign(dest_set[c].begin(), dest_set[c].end());
}

namespace {
std::uint64_t morton(int i, int j, int k) {
  std::uint64_t m = 0;
  for (int b = 0; b < 21; ++b) {
    m |= static_cast<std::uint64_t>((i >> b) & 1) << (3 * b);
    m |= static_cast<std::uint64_t>((j >> b) & 1) << (3 * b + 1);
    m |= static_cast<std::uint64_t>((k >> b) & 1) << (3 * b + 2);
  }
  return m;
}
}  // namespace

std::vector<int> partition_sfc(const Cells& cs, const std::vector<double>& weight, int nranks) {
  std::vector<int> order(cs.n_top);
  std::iota(order.begin(), order.end(), 0);
  auto key = [&](int c) { return morton(c % cs.n[0], (c / cs.n[0]) % cs.n[1], c / (cs.n[0] * cs.n[1])); };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b); });
  double total = 0;
  for (int c = 0; c < cs.n_top; ++c) total += weight[c];
  std::vector<int> owner(cs.n_top, 0);
  double before = 0;
  for (int c : order) {
    // The rank whose share holds the middle of this cell's weight.
    const double mid = total > 0 ? (before + 0.5 * weight[c]) / total : 0.0;
    owner[c] = std::clamp(static_cast<int>(mid * nranks), 0, nranks - 1);
    before += weight[c];
  }
  return owner;
}

std::vector<int> partition_metis(const Cells& cs, const std::vector<double>& weight, int nranks) {
  if (nranks <= 1) return std::vector<int>(cs.n_top, 0);
  if (cs.n_top < 2 * nranks) return partition_sfc(cs, weight, nranks);
  // The cell graph: an edge per neighbouring pair of distinct cells, duplicates (two images of
  // the same neighbour on a two-cell-wide box) merged.
  std::vector<std::map<int, int>> adj(cs.n_top);
  for (const CellPair& pr : cs.pairs) {
    if (pr.ci == pr.cj) continue;
    adj[pr.ci][pr.cj] += 1;
    adj[pr.cj][pr.ci] += 1;
  }
  double wmax = 0;
  for (double w : weight) wmax = std::max(wmax, w);
  std::vector<idx_t> xadj(cs.n_top + 1, 0), adjncy, adjwgt, vwgt(cs.n_top);
  for (int c = 0; c < cs.n_top; ++c) {
    for (const auto& [d, w] : adj[c]) {
      adjncy.push_back(d);
      adjwgt.push_back(w);
    }
    xadj[c + 1] = static_cast<idx_t>(adjncy.size());
    // Integer weights with three significant digits; never zero (METIS balances counts then).
    vwgt[c] = 1 + static_cast<idx_t>(wmax > 0 ? 1000.0 * weight[c] / wmax : 0.0);
  }
  idx_t nv = cs.n_top, ncon = 1, np = nranks, objval = 0;
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_SEED] = 1;
  options[METIS_OPTION_CONTIG] = 0;
  std::vector<idx_t> part(cs.n_top, 0);
  const int rc = METIS_PartGraphKway(&nv, &ncon, xadj.data(), adjncy.data(), vwgt.data(), nullptr, adjwgt.data(), &np,
                                     nullptr, nullptr, options, &objval, part.data());
  if (rc != METIS_OK) return partition_sfc(cs, weight, nranks);
  std::vector<int> owner(part.begin(), part.end());
  // Every rank must own a cell (an empty rank would have nothing to balance against).
  std::vector<int> held(nranks, 0);
  for (int o : owner) held[o]++;
  for (int r = 0; r < nranks; ++r)
    if (held[r] == 0) return partition_sfc(cs, weight, nranks);
  return owner;
}

namespace {
// Within a step only what neighbours read travels (F_HALO), and not x, which does not change.
bool skipped(const FieldInfo& f, bool all) {
  if (all) return false;
  return !(f.flags & F_HALO) || (f.name.size() == 2 && f.name[0] == 'x');
}
}  // namespace

std::size_t packed_bytes(const Particles& p, bool positions) {
  std::size_t b = 0;
  p.fields([&](const auto& a, const FieldInfo& f) {
    if (skipped(f, positions)) return;
    b += sizeof(a[0]) * static_cast<std::size_t>(f.width);
  });
  return b;
}

void pack_range(const Particles& p, int first, int count, bool positions, std::vector<char>& buf) {
  p.fields([&](const auto& a, const FieldInfo& f) {
    if (skipped(f, positions)) return;
    if (f.width == 0 || count == 0) return;
    const std::size_t bytes = sizeof(a[0]) * static_cast<std::size_t>(f.width) * count;
    const std::size_t at = buf.size();
    buf.resize(at + bytes);
    std::memcpy(buf.data() + at, a.data() + static_cast<std::size_t>(first) * f.width, bytes);
  });
}

void pack_indices(const Particles& p, const std::vector<std::uint32_t>& idx, std::vector<char>& buf) {
  p.fields([&](const auto& a, const FieldInfo& f) {
    if (f.width == 0 || idx.empty()) return;
    const std::size_t each = sizeof(a[0]) * static_cast<std::size_t>(f.width);
    std::size_t at = buf.size();
    buf.resize(at + each * idx.size());
    for (std::uint32_t i : idx) {
      std::memcpy(buf.data() + at, a.data() + static_cast<std::size_t>(i) * f.width, each);
      at += each;
    }
  });
}

void unpack_range(Particles& p, int first, int count, bool positions, const char*& at) {
  p.fields([&](auto& a, const FieldInfo& f) {
    if (skipped(f, positions)) return;
    if (f.width == 0 || count == 0) return;
    const std::size_t bytes = sizeof(a[0]) * static_cast<std::size_t>(f.width) * count;
    std::memcpy(a.data() + static_cast<std::size_t>(first) * f.width, at, bytes);
    at += bytes;
  });
}

void pack_tree_hmax(const Cells& cs, int top, std::vector<char>& buf) {
  visit_tree(cs, top, [&](int c) { put(buf, cs.cells[c].hmax); });
}

void unpack_tree_hmax(Cells& cs, int top, const char*& at) {
  visit_tree(cs, top, [&](int c) { cs.cells[c].hmax = take<double>(at); });
}

}  // namespace vpmhd::parallel
