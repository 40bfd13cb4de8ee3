#include "core/particles.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <cstdint>
#include <type_traits>

namespace vpmhd {

namespace {

// A fresh array is faulted in one 4 KiB page at a time on first touch; on a virtual machine each
// fault costs microseconds, and those of the particle arrays were a third of a 256^2 run's
// start-up. Transparent huge pages, asked for before the first touch, make them 512 times fewer
// (where the kernel grants them on request: THP "madvise" or "always").
void advise_huge_pages(void* data, std::size_t bytes) {
#ifdef MADV_HUGEPAGE
  constexpr std::uintptr_t huge = std::uintptr_t{2} << 20;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(data) + huge - 1) & ~(huge - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(huge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

// `count` value-initialised elements in fresh memory, advised before it is touched.
template <class V>
V fresh_array(std::size_t count) {
  V a;
  a.reserve(count);
  advise_huge_pages(a.data(), count * sizeof(typename V::value_type));
  a.resize(count);
  return a;
}

}  // namespace

void Particles::resize(std::size_t count) {
  n = count;
  fields([&](auto& a, const FieldInfo& f) {
    a = fresh_array<std::remove_reference_t<decltype(a)>>(count * static_cast<std::size_t>(f.width));
  });
}

// Each field's values are gathered into a scratch array and copied back, so every field keeps
// its memory: fresh arrays for each field made a rebuild of the cells take 1.6 to 8 ms at 128^2,
// most of it in page faults, and a rebuild runs on one thread (docs/performance.md, "Two
// threads on this code"). The fields of doubles, nearly all the bytes, share one scratch array.
void Particles::permute(const std::vector<std::uint32_t>& order) {
  std::vector<double> scratch;
  fields([&](auto& a, const FieldInfo& f) {
    using T = typename std::remove_reference_t<decltype(a)>::value_type;
    const std::size_t k = static_cast<std::size_t>(f.width);
    if (k == 0 || a.empty()) return;
    const std::size_t moved = order.size() * k;
    std::vector<T> own;
    T* tmp;
    if constexpr (std::is_same_v<T, double>) {
      if (scratch.size() < moved) scratch.resize(moved);
      tmp = scratch.data();
    } else {
      own.resize(moved);
      tmp = own.data();
    }
    for (std::size_t i = 0; i < order.size(); ++i)
      for (std::size_t c = 0; c < k; ++c) tmp[i * k + c] = a[order[i] * k + c];
    std::copy(tmp, tmp + moved, a.begin());
    std::fill(a.begin() + static_cast<std::ptrdiff_t>(moved), a.end(), T{});
  });
}

std::size_t Particles::bytes_per_particle() const {
  std::size_t b = 0;
  fields([&](const auto& a, const FieldInfo& f) { b += sizeof(a[0]) * static_cast<std::size_t>(f.width); });
  return b;
}

}  // namespace vpmhd
