#pragma once
// Crash-consistency trials (docs/user_guide.md, "Restarts"): a kill -9 lands anywhere, so the
// places where it would do the most harm — half-way through a step, a snapshot or a checkpoint,
// and between a checkpoint's rename and its publication — are named, and the environment
// variable VPMHD_KILL_AT=<place>:<n> ends the process with SIGKILL the n-th time it reaches
// <place>. A test can then hit each of them deterministically instead of by the luck of a timer.
// Unset, reach() is one load and one compare.
namespace vpmhd::failpoint {

// The places: "start" (output opened, before the first step), "step" (after a step's passes,
// before its kick is recorded), "snapshot" (a snapshot's particle data written, not its rest),
// "checkpoint" (a checkpoint's contents written, no checksum yet), "publish" (a checkpoint renamed
// to its final name, restart/latest not yet pointing at it).
void reach(const char* place);

}  // namespace vpmhd::failpoint
