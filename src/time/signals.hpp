#pragma once
// SIGTERM, SIGINT and SIGUSR1 during a run (docs/user_guide.md, "Restarts"): the handler only
// records the signal; the step loop looks at it between steps, so a step is never cut in half.
// A batch system's SIGTERM at the time limit thus ends with a checkpoint instead of lost work.
namespace vpmhd::signals {

// Installs the handlers for its lifetime and restores the previous ones after. SIGTERM and
// SIGINT are taken once: a second one while the checkpoint is written ends the process at once.
class Watch {
 public:
  Watch();
  ~Watch();
  Watch(const Watch&) = delete;
  Watch& operator=(const Watch&) = delete;
};

// The signal received since the last call (SIGTERM, SIGINT or SIGUSR1), or 0; clears it.
int take();
// The same without clearing it (ranks tell each other what they received, then take it).
int peek();

// "SIGTERM", "SIGINT", "SIGUSR1" or "signal N".
const char* name(int sig);

}  // namespace vpmhd::signals
