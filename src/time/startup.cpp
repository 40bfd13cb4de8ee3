#include "time/startup.hpp"

#include "parallel/comm.hpp"
#include "parallel/domain.hpp"

namespace vpmhd {

StartupFields send_startup_fields(StartupFields su, const std::vector<int>& sent_to) {
  const parallel::Comm& w = parallel::world();
  struct Row {
    std::uint64_t id;
    double u;
    std::array<double, 3> B;
  };
  std::vector<std::vector<char>> out(w.size);
  for (const auto& [id, k] : su.index) parallel::put(out[sent_to[k]], Row{id, su.u[k], su.B[k]});
  const auto in = parallel::alltoall_bytes(out);
  StartupFields mine;
  for (const auto& b : in)
    for (const char* at = b.data(); at < b.data() + b.size();) {
      const Row r = parallel::take<Row>(at);
      mine.index[r.id] = mine.u.size();
      mine.u.push_back(r.u);
      mine.B.push_back(r.B);
    }
  return mine;
}

}  // namespace vpmhd
