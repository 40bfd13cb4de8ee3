#include "core/failpoint.hpp"

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace vpmhd::failpoint {

namespace {

struct Target {
  std::string place;
  long count = 0;  // 0: none armed
};

Target parse() {
  Target t;
  const char* env = std::getenv("VPMHD_KILL_AT");
  if (!env || !*env) return t;
  const char* colon = std::strchr(env, ':');
  char* end = nullptr;
  const long n = colon ? std::strtol(colon + 1, &end, 10) : 0;
  if (!colon || colon == env || *end != '\0' || n < 1) {
    std::fprintf(stderr, "vpmhd: VPMHD_KILL_AT=%s: expected <place>:<n> with n >= 1\n", env);
    std::exit(2);
  }
  t.place = std::string(env, static_cast<std::size_t>(colon - env));
  t.count = n;
  return t;
}

}  // namespace

void reach(const char* place) {
  static Target target = parse();
  if (target.count == 0 || target.place != place) return;
  if (--target.count == 0) std::raise(SIGKILL);
}

}  // namespace vpmhd::failpoint
