#include "app/cli.hpp"

#include <exception>
#include <new>
#include <optional>
#include <ostream>
#include <sstream>

#include "hydro/config.hpp"
#include "io/info.hpp"
#include "io/run_directory.hpp"
#include "scenes/scenes.hpp"
#include "time/memory.hpp"
#include "time/simulation.hpp"

namespace vpmhd::app {

namespace {

constexpr const char* usage =
    "usage: vpmhd run PARAMS.yml [--set Section.key=value ...] [--threads N] [--dump-tasks S1,S2] [--quiet]\n"
    "                 [--overwrite]\n"
    "       vpmhd run --scene NAME [options as above]\n"
    "       vpmhd restart DIR [--threads N] [--quiet]   (DIR: a run's output directory or a checkpoint)\n"
    "       vpmhd check PARAMS.yml [--set Section.key=value ...]\n"
    "       vpmhd scenes\n"
    "       vpmhd info FILE   (a snapshot, IC file or checkpoint)\n"
    "exit status: 0 done, 1 the run failed, 2 bad input, 128+N stopped by signal N (SIGINT 130, SIGTERM 143)\n"
    "after writing a checkpoint\n";

struct Cli {
  std::string command, file, scene;
  std::vector<std::string> sets;
  int threads = 0;
  bool quiet = false, overwrite = false;
  std::vector<long> dump_steps;
};

Cli parse(const std::vector<std::string>& a) {
  Cli c;
  if (a.empty()) throw config::ParamError("no command given");
  c.command = a[0];
  for (std::size_t k = 1; k < a.size(); ++k) {
    const std::string& s = a[k];
    auto value = [&](const char* flag) {
      if (k + 1 >= a.size()) throw config::ParamError(std::string(flag) + " needs a value");
      return a[++k];
    };
    if (s == "--set")
      c.sets.push_back(value("--set"));
    else if (s.rfind("--set=", 0) == 0)
      c.sets.push_back(s.substr(6));
    else if (s == "--scene")
      c.scene = value("--scene");
    else if (s == "--threads") {
      const std::string v = value("--threads");
      try {
        std::size_t used = 0;
        c.threads = std::stoi(v, &used);
        if (used != v.size() || c.threads < 1) throw std::invalid_argument(v);
      } catch (const std::exception&) { throw config::ParamError("--threads " + v + ": expected a positive integer"); }
    } else if (s == "--dump-tasks") {
      std::stringstream ss(value("--dump-tasks"));
      std::string item;
      while (std::getline(ss, item, ',')) {
        try {
          c.dump_steps.push_back(std::stol(item));
        } catch (const std::exception&) {
          throw config::ParamError("--dump-tasks " + item + ": expected step numbers like 5,6");
        }
      }
    } else if (s == "--quiet" || s == "-q")
      c.quiet = true;
    else if (s == "--overwrite")
      c.overwrite = true;
    else if (!s.empty() && s[0] == '-')
      throw config::ParamError("unknown option " + s);
    else if (c.file.empty())
      c.file = s;
    else
      throw config::ParamError("unexpected argument " + s);
  }
  return c;
}

// Bad input is exit 2, a run that fails 1; the message is one line either way.
template <class Make>
int run_guarded(Make&& make, std::ostream& err) {
  try {
    auto sim = make();
    return sim->run();
  } catch (const config::ParamError& e) {
    err << "vpmhd: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    err << "vpmhd: run failed: out of memory (see Runtime.max_memory)\n";
    return 1;
  } catch (const std::exception& e) {
    err << "vpmhd: run failed: " << e.what() << "\n";
    return 1;
  }
}

int restart(const Cli& cli, std::ostream& out, std::ostream& err) {
  if (cli.file.empty() || !cli.sets.empty() || !cli.scene.empty() || cli.overwrite || !cli.dump_steps.empty()) {
    err << "vpmhd: restart takes a run directory (or a checkpoint) and only --threads, --quiet; the parameters "
           "are the checkpoint's\n"
        << usage;
    return 2;
  }
  std::string path;
  try {
    path = io::find_checkpoint(cli.file);
  } catch (const config::ParamError& e) {
    err << "vpmhd: " << e.what() << "\n";
    return 2;
  }
  if (!cli.quiet) out << "# restarting from " << path << "\n";
  RunOptions opts;
  opts.quiet = cli.quiet;
  opts.threads = cli.threads;
  return run_guarded([&] { return make_restarted_simulation(path, opts); }, err);
}

}  // namespace

config::Params load_params(const std::string& path, std::vector<std::string> sets, const std::string& scene) {
  if (!scene.empty()) sets.insert(sets.begin(), "Scene.name=" + scene);
  config::Params prm = config::Params::load(path, sets);
  const std::string name = prm.get_string("Scene.name");
  if (name.empty())
    throw config::ParamError((path.empty() ? std::string("<command line>") : path) +
                             ": Scene.name is not set (vpmhd scenes lists them)");
  prm.set_scene_defaults(scene_info(name).defaults);
  prm.validate();
  return prm;
}

int main_with_args(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  Cli cli;
  try {
    cli = parse(args);
  } catch (const config::ParamError& e) {
    err << "vpmhd: " << e.what() << "\n" << usage;
    return 2;
  }
  if (cli.command == "scenes") {
    for (const auto& s : scene_list())
      out << s.name << (s.dim ? "  (" + std::to_string(s.dim) + "D)" : std::string("")) << "  " << s.description
          << "\n";
    return 0;
  }
  if (cli.command == "info") {
    if (cli.file.empty()) {
      err << "vpmhd: info needs a snapshot or IC file\n" << usage;
      return 2;
    }
    return io::describe_file(cli.file, out, err);
  }
  if (cli.command == "restart") return restart(cli, out, err);
  if (cli.command != "run" && cli.command != "check") {
    err << "vpmhd: unknown command '" << cli.command << "'; allowed: run, restart, check, scenes, info\n" << usage;
    return 2;
  }
  if (cli.file.empty() && cli.scene.empty()) {
    err << "vpmhd: " << cli.command << " needs PARAMS.yml or --scene NAME\n" << usage;
    return 2;
  }
  std::optional<config::Params> prm;
  try {
    prm = load_params(cli.file, cli.sets, cli.scene);
    // Values the schema's ranges cannot judge alone (a reach or a damping between -1 and 0) are
    // refused here, so that `check` names them too; they do not depend on the dimension.
    physics_from_params(*prm, 2);
  } catch (const config::ParamError& e) {
    err << "vpmhd: " << e.what() << "\n";
    return 2;
  }
  try {
    // The memory the run needs, before anything is allocated; an IC file is part of the input:
    // `check` reads it as the run would, before anything is written.
    const MemoryEstimate mem = estimate_memory(*prm);
    refuse_unsupported(*prm, mem.dim);
    if (cli.command == "check" || !cli.quiet) out << (cli.command == "check" ? "" : "# ") << mem.describe() << "\n";
    refuse_too_large(mem, *prm);
    if (cli.command == "check") {
      if (prm->get_string("Scene.name") == "ic_file") make_scene(*prm);
      out << (cli.file.empty() ? cli.scene : cli.file) << ": ok\n";
      return 0;
    }
  } catch (const config::ParamError& e) {
    err << "vpmhd: " << e.what() << "\n";
    return 2;
  }
  RunOptions opts;
  opts.quiet = cli.quiet;
  opts.threads = cli.threads;
  opts.dump_steps = cli.dump_steps;
  opts.overwrite = cli.overwrite;
  return run_guarded([&] { return make_simulation(*prm, opts); }, err);
}

}  // namespace vpmhd::app
