// vpmhd command line: run, restart, check, scenes, info (docs/user_guide.md).
// Under mpirun every rank runs the same command; only rank 0 prints. Bad input (2) and a stop
// by a signal (128 + N, agreed between the ranks at the end of a step) end all ranks alike; a
// rank that fails on its own (1) prints its error and aborts the job, since the others would
// wait for it forever.
#include <cstdio>
#include <exception>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli.hpp"
#include "parallel/comm.hpp"

int main(int argc, char** argv) {
  // Line-buffered stdout even when redirected: a log file or a pipe sees each progress line
  // as it is printed, and a killed run loses at most the current line.
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  vpmhd::parallel::init(&argc, &argv);
  const vpmhd::parallel::Comm& w = vpmhd::parallel::world();
  std::vector<std::string> args(argv + 1, argv + argc);
  int rc = 0;
  if (w.root()) {
    rc = vpmhd::app::main_with_args(args, std::cout, std::cerr);
  } else {
    std::ostringstream out, err;
    rc = vpmhd::app::main_with_args(args, out, err);
    if (rc == 1) {
      std::istringstream lines(err.str());
      for (std::string line; std::getline(lines, line);) std::cerr << "rank " << w.rank << ": " << line << "\n";
    }
  }
  if (w.on() && rc == 1) {
    std::cerr.flush();
    vpmhd::parallel::abort(rc);
  }
  vpmhd::parallel::finalize();
  return rc;
}
