#include "parallel/ranks.hpp"

#include <algorithm>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <string>

#include "geometry/walk.hpp"
#include "parallel/comm.hpp"

namespace vpmhd::parallel {

Particles empty_like(const Particles& p) {
  Particles q;
  q.n_cons = p.n_cons;
  q.n_prim = p.n_prim;
  q.n_grad = p.n_grad;
  q.n_extra = p.n_extra;
  q.n_aux = p.n_aux;
  q.compensated = p.compensated;
  q.resize(0);
  return q;
}

namespace {

// The own cells' particles followed by the received halo cells' (unpacked from `in`), then
// sorted into cells again: the halo arrives in its owner's order, which the stable sort keeps.
void append_halo(Particles& p, const std::vector<std::vector<char>>& in, const Domain& dom) {
  std::size_t n_halo = 0;
  std::vector<std::vector<std::int64_t>> counts(in.size());
  for (std::size_t q = 0; q < in.size(); ++q) {
    const char* at = in[q].data();
    for (std::size_t k = 0; k < dom.recv_cells[q].size(); ++k) {
      counts[q].push_back(take<std::int64_t>(at));
      n_halo += static_cast<std::size_t>(counts[q].back());
    }
  }
  std::size_t offset = p.n;
  Particles all = empty_like(p);
  all.resize(p.n + n_halo);
  {
    std::vector<char> own;
    pack_range(p, 0, static_cast<int>(p.n), true, own);
    const char* at = own.data();
    unpack_range(all, 0, static_cast<int>(p.n), true, at);
  }
  for (std::size_t q = 0; q < in.size(); ++q) {
    const char* at = in[q].data() + sizeof(std::int64_t) * dom.recv_cells[q].size();
    for (std::int64_t c : counts[q]) {
      unpack_range(all, static_cast<int>(offset), static_cast<int>(c), true, at);
      offset += static_cast<std::size_t>(c);
    }
  }
  p = std::move(all);
}

}  // namespace

void distribute(Particles& p, Cells& cs, Domain& dom, const Box& box, const RebuildSpec& spec) {
  const Comm& w = world();
  dom.rank = w.rank;
  dom.size = w.size;
  const int dim = box.dim;
  // The own particles and the key that orders them as one rank would: the index in the scene,
  // or the old top cell and the place inside it.
  std::vector<std::uint32_t> idx;
  std::vector<std::uint64_t> key;
  if (spec.first) {
    idx.resize(p.n);
    std::iota(idx.begin(), idx.end(), 0u);
    for (std::uint32_t k : idx) key.push_back(spec.offset + k);
  } else {
    for (int c = 0; c < cs.n_top; ++c) {
      if (!dom.local(c)) continue;
      const Cell& C = cs.cells[c];
      for (int k = 0; k < C.count; ++k) {
        idx.push_back(static_cast<std::uint32_t>(C.first + k));
        key.push_back((static_cast<std::uint64_t>(c) << 32) | static_cast<std::uint64_t>(k));
      }
    }
  }
  Cells grid = cell_grid(box, spec.n_global, spec.reach, spec.target);
  std::vector<int> top(idx.size());
  for (std::size_t k = 0; k < idx.size(); ++k) top[k] = top_cell_of(grid, p, idx[k], dim);

  // Owners: kept while the grid is the same, drawn anew (SFC on counts, or METIS on measured
  // costs) when it changes or a repartition is asked for; drawn on rank 0, the same everywhere.
  const bool same_grid = dom.owner.size() == static_cast<std::size_t>(grid.n_top) && !spec.first;
  // Costs measured on the old cells weigh the new ones only when the grid is the same.
  const std::vector<double>* cost = same_grid && spec.cost && spec.cost->size() == dom.owner.size() ? spec.cost : nullptr;
  if (!same_grid || cost) {
    std::vector<std::int64_t> count(grid.n_top, 0);
    for (int t : top) count[t]++;
    allreduce_sum_i64(count.data(), grid.n_top);
    std::vector<double> weight(count.begin(), count.end());
    std::vector<int> owner;
    if (w.root())
      owner = cost ? partition_metis(grid, *cost, w.size) : partition_sfc(grid, weight, w.size);
    broadcast(owner, 0);
    dom.owner = owner;
  }

  // Migration: every particle goes to its new cell's owner (with its key and new cell).
  std::vector<std::uint32_t> keep;
  std::vector<std::vector<std::uint32_t>> leave(w.size);
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const int o = dom.owner[top[k]];
    (o == w.rank ? keep : leave[o]).push_back(static_cast<std::uint32_t>(k));
  }
  if (spec.sent_to) {
    spec.sent_to->assign(idx.size(), w.rank);
    for (int r = 0; r < w.size; ++r)
      for (std::uint32_t k : leave[r]) (*spec.sent_to)[idx[k]] = r;
  }
  std::vector<std::vector<char>> out(w.size);
  for (int r = 0; r < w.size; ++r) {
    if (leave[r].empty()) continue;
    put(out[r], static_cast<std::int64_t>(leave[r].size()));
    std::vector<std::uint32_t> sel;
    for (std::uint32_t k : leave[r]) {
      put(out[r], key[k]);
      put(out[r], static_cast<std::int32_t>(top[k]));
      sel.push_back(idx[k]);
    }
    pack_indices(p, sel, out[r]);
  }
  std::vector<std::vector<char>> in = alltoall_bytes(out);
  std::size_t n_in = 0;
  for (const auto& b : in)
    if (!b.empty()) {
      const char* at = b.data();
      n_in += static_cast<std::size_t>(take<std::int64_t>(at));
    }
  Particles mine = empty_like(p);
  mine.resize(keep.size() + n_in);
  std::vector<std::uint64_t> mkey(mine.n);
  std::vector<int> mtop(mine.n);
  {
    std::vector<std::uint32_t> sel;
    for (std::size_t j = 0; j < keep.size(); ++j) {
      sel.push_back(idx[keep[j]]);
      mkey[j] = key[keep[j]];
      mtop[j] = top[keep[j]];
    }
    std::vector<char> buf;
    pack_indices(p, sel, buf);
    const char* at = buf.data();
    unpack_range(mine, 0, static_cast<int>(keep.size()), true, at);
  }
  std::size_t offset = keep.size();
  for (const auto& b : in) {
    if (b.empty()) continue;
    const char* at = b.data();
    const auto m = static_cast<std::size_t>(take<std::int64_t>(at));
    for (std::size_t j = 0; j < m; ++j) {
      mkey[offset + j] = take<std::uint64_t>(at);
      mtop[offset + j] = take<std::int32_t>(at);
    }
    unpack_range(mine, static_cast<int>(offset), static_cast<int>(m), true, at);
    offset += m;
  }
  // One-rank order: by new cell, then by the key (a stable counting sort of the old order).
  std::vector<std::uint32_t> order(mine.n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return mtop[a] != mtop[b] ? mtop[a] < mtop[b] : mkey[a] < mkey[b];
  });
  mine.permute(order);
  p = std::move(mine);

  // The own cells' trees, then the halo from the owners, then the cells of both.
  cs = build_cells(p, box, spec.reach, spec.target, spec.split, spec.n_global);
  dom.build_lists(cs);
  std::vector<std::vector<char>> hout(dom.peers.size());
  for (std::size_t q = 0; q < dom.peers.size(); ++q) {
    for (int c : dom.send_cells[q]) put(hout[q], static_cast<std::int64_t>(cs.cells[c].count));
    for (int c : dom.send_cells[q]) pack_range(p, cs.cells[c].first, cs.cells[c].count, true, hout[q]);
  }
  append_halo(p, exchange_bytes(dom.peers, hout, 100), dom);
  cs = build_cells(p, box, spec.reach, spec.target, spec.split, spec.n_global);
  for (int c = 0; c < cs.n_top; ++c) cs.cells[c].owner = dom.owner[c];
}

void halo_full(Particles& p, Cells& cs, const Domain& dom) {
  if (!dom.on()) return;
  std::vector<std::vector<char>> out(dom.peers.size());
  for (std::size_t q = 0; q < dom.peers.size(); ++q)
    for (int c : dom.send_cells[q]) {
      pack_range(p, cs.cells[c].first, cs.cells[c].count, true, out[q]);
      visit_tree(cs, c, [&](int s) {
        put(out[q], cs.cells[s].lo);
        put(out[q], cs.cells[s].hi);
        put(out[q], cs.cells[s].hmax);
      });
    }
  const auto in = exchange_bytes(dom.peers, out, 200);
  for (std::size_t q = 0; q < dom.peers.size(); ++q) {
    const char* at = in[q].data();
    for (int c : dom.recv_cells[q]) {
      unpack_range(p, cs.cells[c].first, cs.cells[c].count, true, at);
      visit_tree(cs, c, [&](int s) {
        cs.cells[s].lo = take<std::array<double, 3>>(at);
        cs.cells[s].hi = take<std::array<double, 3>>(at);
        cs.cells[s].hmax = take<double>(at);
      });
    }
    if (at != in[q].data() + in[q].size())
      throw std::logic_error("halo refresh from rank " + std::to_string(dom.peers[q]) + " has the wrong size");
  }
}

void halo_bins(Particles& p, const Cells& cs, const Domain& dom, std::vector<char>* src) {
  if (!dom.on()) return;
  std::vector<std::vector<char>> out(dom.peers.size());
  for (std::size_t q = 0; q < dom.peers.size(); ++q)
    for (int c : dom.send_cells[q])
      for (int i = cs.cells[c].first; i < cs.cells[c].first + cs.cells[c].count; ++i) {
        put(out[q], p.bin[i]);
        put(out[q], p.min_ngb_bin[i]);
        put(out[q], p.ti_begin[i]);
        put(out[q], p.ti_end[i]);
        put(out[q], p.dt_prev[i]);
        put(out[q], p.ti_drift[i]);
        put(out[q], p.flags[i]);
        if (src) put(out[q], (*src)[i]);
      }
  const auto in = exchange_bytes(dom.peers, out, 300);
  for (std::size_t q = 0; q < dom.peers.size(); ++q) {
    const char* at = in[q].data();
    for (int c : dom.recv_cells[q])
      for (int i = cs.cells[c].first; i < cs.cells[c].first + cs.cells[c].count; ++i) {
        p.bin[i] = take<int>(at);
        p.min_ngb_bin[i] = take<int>(at);
        p.ti_begin[i] = take<std::int64_t>(at);
        p.ti_end[i] = take<std::int64_t>(at);
        p.dt_prev[i] = take<double>(at);
        p.ti_drift[i] = take<std::int64_t>(at);
        p.flags[i] = take<std::uint8_t>(at);
        if (src) (*src)[i] = take<char>(at);
      }
    if (at != in[q].data() + in[q].size())
      throw std::logic_error("bin refresh from rank " + std::to_string(dom.peers[q]) + " has the wrong size");
  }
}

GatheredDump gather_dump(const std::vector<tasks::Task>& tasks, const std::vector<std::pair<int, int>>& edges,
                         const std::vector<tasks::TaskRecord>& records, const std::vector<const tasks::Pass*>& passes) {
  std::vector<char> mine;
  put(mine, static_cast<std::int64_t>(tasks.size()));
  put(mine, static_cast<std::int64_t>(edges.size()));
  put(mine, static_cast<std::int64_t>(records.size()));
  for (const tasks::Task& t : tasks) {
    put(mine, static_cast<std::int32_t>(t.type.shape));
    put(mine, static_cast<std::int32_t>(t.type.pass ? t.type.pass->id : -1));
    for (int v : {t.ci, t.cj, t.pair, t.depth, t.count, t.slot}) put(mine, static_cast<std::int32_t>(v));
  }
  for (auto [a, b] : edges) put(mine, std::array<std::int32_t, 2>{a, b});
  for (const tasks::TaskRecord& r : records) put(mine, r);
  std::vector<int> sizes;
  const std::vector<char> all = gather_bytes(mine, 0, &sizes);
  GatheredDump g;
  if (!world().root()) return g;
  std::size_t at_rank = 0;
  for (std::size_t r = 0; r < sizes.size(); ++r) {
    const char* at = all.data() + at_rank;
    const auto nt = take<std::int64_t>(at), ne = take<std::int64_t>(at), nr = take<std::int64_t>(at);
    const int offset = static_cast<int>(g.tasks.size());
    for (std::int64_t k = 0; k < nt; ++k) {
      tasks::Task t;
      t.type.shape = static_cast<tasks::Shape>(take<std::int32_t>(at));
      const int id = take<std::int32_t>(at);
      for (const tasks::Pass* ps : passes)
        if (ps->id == id) t.type.pass = ps;
      t.ci = take<std::int32_t>(at), t.cj = take<std::int32_t>(at), t.pair = take<std::int32_t>(at);
      t.depth = take<std::int32_t>(at), t.count = take<std::int32_t>(at), t.slot = take<std::int32_t>(at);
      g.tasks.push_back(t);
      g.rank_of.push_back(static_cast<int>(r));
    }
    for (std::int64_t k = 0; k < ne; ++k) {
      const auto e = take<std::array<std::int32_t, 2>>(at);
      g.edges.push_back({offset + e[0], offset + e[1]});
    }
    for (std::int64_t k = 0; k < nr; ++k) {
      tasks::TaskRecord rec = take<tasks::TaskRecord>(at);
      rec.task += offset;
      g.records.push_back(rec);
    }
    at_rank += static_cast<std::size_t>(sizes[r]);
  }
  return g;
}

Particles own_particles(const Particles& p, const Cells& cs, const Domain& dom) {
  std::vector<std::uint32_t> idx;
  for (int c = 0; c < cs.n_top; ++c)
    if (dom.local(c))
      for (int k = 0; k < cs.cells[c].count; ++k) idx.push_back(static_cast<std::uint32_t>(cs.cells[c].first + k));
  std::vector<char> buf;
  pack_indices(p, idx, buf);
  Particles q = empty_like(p);
  q.resize(idx.size());
  const char* at = buf.data();
  unpack_range(q, 0, static_cast<int>(idx.size()), true, at);
  return q;
}

}  // namespace vpmhd::parallel
