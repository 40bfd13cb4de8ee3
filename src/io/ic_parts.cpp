#include "io/ic_parts.hpp"

#include <algorithm>
#include <cstring>
#include <tuple>

#include "core/exact_sum.hpp"
#include "parallel/comm.hpp"
#include "parallel/domain.hpp"

namespace vpmhd::io {
namespace {

template <class Key>
struct Item {
  Key key;
  std::int64_t index, label;
};

std::uint64_t mix(std::uint64_t h) {  // splitmix64's finaliser: spreads nearby keys over the ranks
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ull;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebull;
  return h ^ (h >> 31);
}
std::uint64_t hash_of(const std::array<double, 3>& x) {
  std::uint64_t h = 0;
  for (double v : x) {
    const double z = v + 0.0;  // -0 and +0 are the same position
    std::uint64_t b;
    std::memcpy(&b, &z, sizeof b);
    h = mix(h ^ b);
  }
  return h;
}
std::uint64_t hash_of(std::uint64_t id) { return mix(id); }

// The lowest rank whose `key` is the smallest over the ranks, or -1 when every key is `none`.
int holder_of_least(std::int64_t key) {
  std::int64_t least = key;
  parallel::allreduce_min_i64(&least, 1);
  if (least == none) return -1;
  std::int64_t who = key == least ? parallel::world().rank : none;
  parallel::allreduce_min_i64(&who, 1);
  return static_cast<int>(who);
}

// Each item to the rank its key's hash names, so equal keys meet on one rank; then, there, the
// first repeat; then the smallest over the ranks.
template <class Key>
Repeat first_repeat(std::vector<Item<Key>> items) {
  const parallel::Comm& w = parallel::world();
  if (w.on()) {
    std::vector<std::vector<char>> out(w.size);
    for (const auto& it : items) parallel::put(out[hash_of(it.key) % static_cast<std::uint64_t>(w.size)], it);
    const auto in = parallel::alltoall_bytes(out);
    items.clear();
    for (const auto& b : in)
      for (const char* at = b.data(); at < b.data() + b.size();) items.push_back(parallel::take<Item<Key>>(at));
  }
  std::sort(items.begin(), items.end(),
            [](const Item<Key>& p, const Item<Key>& q) { return std::tie(p.key, p.index) < std::tie(q.key, q.index); });
  Repeat r;
  for (std::size_t k = 1; k < items.size(); ++k) {
    const Item<Key>& first_of_key = items[k - 1];
    if (items[k].key != first_of_key.key) continue;
    if (k >= 2 && items[k - 2].key == first_of_key.key) continue;  // a third copy: its b is larger
    if (r.b < 0 || items[k].index < r.b) {
      r.a = first_of_key.index;
      r.b = items[k].index;
      r.label_a = first_of_key.label;
      r.label_b = items[k].label;
      if constexpr (std::is_same_v<Key, std::array<double, 3>>)
        r.x = first_of_key.key;
      else
        r.id = first_of_key.key;
    }
  }
  if (!w.on()) return r;
  const int who = holder_of_least(r.b < 0 ? none : r.b);
  if (who < 0) return Repeat{};
  std::string bytes(reinterpret_cast<const char*>(&r), sizeof r);
  parallel::broadcast(bytes, who);
  std::memcpy(&r, bytes.data(), sizeof r);
  return r;
}

}  // namespace

std::string first_defect(std::int64_t at, const std::string& message) {
  const parallel::Comm& w = parallel::world();
  if (!w.on()) return at == none ? std::string() : message;
  const int who = holder_of_least(at);
  if (who < 0) return {};
  std::string m = message;
  parallel::broadcast(m, who);
  return m;
}

Repeat first_repeated_position(const std::vector<double>& x, std::size_t offset, const std::vector<long long>& labels) {
  std::vector<Item<std::array<double, 3>>> items(x.size() / 3);
  for (std::size_t k = 0; k < items.size(); ++k)
    items[k] = {{x[3 * k], x[3 * k + 1], x[3 * k + 2]},
                static_cast<std::int64_t>(offset + k),
                k < labels.size() ? labels[k] : -1};
  return first_repeat(std::move(items));
}

Repeat first_repeated_id(const std::vector<std::uint64_t>& id, std::size_t offset) {
  std::vector<Item<std::uint64_t>> items(id.size());
  for (std::size_t k = 0; k < id.size(); ++k) items[k] = {id[k], static_cast<std::int64_t>(offset + k), -1};
  return first_repeat(std::move(items));
}

double sum_all(const std::vector<double>& v) {
  ExactSum s;
  for (double x : v) s.add(x);
  parallel::allreduce_combine(&s, sizeof s, [](const void* from, void* into) {
    static_cast<ExactSum*>(into)->merge(*static_cast<const ExactSum*>(from));
  });
  return s.value();
}

bool all_ranks(bool flag) {
  std::int64_t v = flag ? 1 : 0;
  parallel::allreduce_min_i64(&v, 1);
  return v != 0;
}

double max_all(double v) {
  parallel::allreduce_max(&v, 1);
  return v;
}

}  // namespace vpmhd::io
