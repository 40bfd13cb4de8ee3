#pragma once
// The memory a run will need, estimated from the parameters before anything is allocated, so that
// a resolution too large for the machine is refused in a second by `check` and `run` instead of
// failing with std::bad_alloc minutes later.
#include <string>

namespace vpmhd {
namespace config {
class Params;
}

struct MemoryEstimate {
  double particles = 0;
  double bytes_per_particle = 0;  // the registry's arrays for this scheme and dimension + start-up
  int dim = 2;                    // the scene's dimension
  double bytes = 0;
  double limit = 0;              // Runtime.max_memory, or the memory available now
  bool limit_given = false;      // Runtime.max_memory was set
  std::string key;               // the parameter that sets the particle count
  std::string describe() const;  // "memory: about X GiB for N particles (B B each); limit Y GiB (...)"
};

MemoryEstimate estimate_memory(const config::Params& prm);

// Throws config::ParamError naming the key when the estimate exceeds the limit.
void refuse_too_large(const MemoryEstimate& m, const config::Params& prm);

// MemAvailable of /proc/meminfo, else the free physical pages; in bytes.
double available_memory();

}  // namespace vpmhd
