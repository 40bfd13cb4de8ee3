#include "time/signals.hpp"

#include <atomic>
#include <csignal>

namespace vpmhd::signals {
namespace {

// The one mutable global of vpmhd: a signal handler can reach nothing else. A lock-free atomic
// int is async-signal-safe to store to.
std::atomic<int> pending{0};
static_assert(std::atomic<int>::is_always_lock_free);

struct sigaction previous[3];
constexpr int watched[3] = {SIGTERM, SIGINT, SIGUSR1};

extern "C" void record(int sig) { pending.store(sig); }

}  // namespace

Watch::Watch() {
  pending.store(0);
  for (int k = 0; k < 3; ++k) {
    struct sigaction sa {};
    sa.sa_handler = record;
    sigemptyset(&sa.sa_mask);
    // SIGTERM/SIGINT fall back to the default action after the first: a second one kills.
    sa.sa_flags = watched[k] == SIGUSR1 ? SA_RESTART : (SA_RESTART | SA_RESETHAND);
    sigaction(watched[k], &sa, &previous[k]);
  }
}

Watch::~Watch() {
  for (int k = 0; k < 3; ++k) sigaction(watched[k], &previous[k], nullptr);
}

int take() { return pending.exchange(0); }
int peek() { return pending.load(); }

const char* name(int sig) {
  switch (sig) {
    case SIGTERM: return "SIGTERM";
    case SIGINT: return "SIGINT";
    case SIGUSR1: return "SIGUSR1";
    default: return "a signal";
  }
}

}  // namespace vpmhd::signals
