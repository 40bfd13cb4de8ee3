#include "core/particles.hpp"

namespace vpmhd {

void Particles::resize(std::size_t count) {
  n = count;
  for_each_field([&](std::vector<double>& a, int k) { a.assign(count * static_cast<std::size_t>(k), 0.0); });
  id.assign(count, 0);
  bin.assign(count, 0);
  ti_begin.assign(count, 0);
  ti_end.assign(count, 0);
  ti_drift.assign(count, 0);
  min_ngb_bin.assign(count, 0);
  flags.assign(count, 0);
}

namespace {
template <class T>
void permute_array(std::vector<T>& a, const std::vector<std::uint32_t>& order, std::size_t k, std::vector<T>& tmp) {
  if (k == 0 || a.empty()) return;
  tmp.resize(a.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    for (std::size_t c = 0; c < k; ++c) tmp[i * k + c] = a[order[i] * k + c];
  a.swap(tmp);
}
}  // namespace

void Particles::permute(const std::vector<std::uint32_t>& order) {
  std::vector<double> tmp;
  for_each_field([&](std::vector<double>& a, int k) { permute_array(a, order, static_cast<std::size_t>(k), tmp); });
  std::vector<std::uint64_t> t64;
  std::vector<std::int64_t> t64s;
  permute_array(id, order, 1, t64);
  std::vector<int> ti;
  permute_array(bin, order, 1, ti);
  permute_array(min_ngb_bin, order, 1, ti);
  permute_array(ti_begin, order, 1, t64s);
  permute_array(ti_end, order, 1, t64s);
  permute_array(ti_drift, order, 1, t64s);
  std::vector<std::uint8_t> t8;
  permute_array(flags, order, 1, t8);
}

std::size_t Particles::bytes_per_particle() const {
  std::size_t b = 0;
  const_cast<Particles*>(this)->for_each_field([&](std::vector<double>&, int k) { b += sizeof(double) * k; });
  return b + sizeof(std::uint64_t) + 2 * sizeof(int) + 2 * sizeof(std::int64_t) + sizeof(std::uint8_t);
}

}  // namespace vpmhd
