// vpmhd command line: run, check, scenes (DESIGN.md, Interfaces).
#include <cstdio>
#include <exception>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  return vpmhd::app::main_with_args(args, std::cout, std::cerr);
}
