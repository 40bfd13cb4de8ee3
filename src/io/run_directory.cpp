#include "io/run_directory.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <regex>
#include <set>
#include <sstream>

#include "config/params.hpp"
#include "io/checkpoint.hpp"
#include "io/xdmf.hpp"

namespace vpmhd::io {

namespace fs = std::filesystem;

namespace {

// The snapshot basenames whose files count as a run's: this run's, and the one the previous
// run recorded in its used_parameters.yml (it may have used another).
std::set<std::string> basenames(const config::Params& prm, const std::string& dir) {
  std::set<std::string> names{prm.get_string("Snapshots.basename")};
  std::ifstream used(dir + "/used_parameters.yml");
  const std::regex line(R"re(^\s+basename:\s*"?([^"#\s]+)"?)re");
  bool in_snapshots = false;
  for (std::string s; std::getline(used, s);) {
    if (!s.empty() && s[0] != ' ' && s[0] != '#') in_snapshots = s.rfind("Snapshots:", 0) == 0;
    std::smatch m;
    if (in_snapshots && std::regex_search(s, m, line)) names.insert(m[1]);
  }
  return names;
}

bool is_run_file(const std::string& name, const std::set<std::string>& bases) {
  static const std::set<std::string> logs{"used_parameters.yml", "statistics.csv", "timesteps.txt", "restart"};
  if (logs.count(name) || name.rfind("tasks_step_", 0) == 0) return true;
  for (const auto& b : bases) {
    if (name == b + "s.xmf" || name == b + "s.xmf.tmp") return true;
    const std::regex snap(std::regex_replace(b, std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)") +
                          R"(_\d{4,}\.(hdf5|xmf)(\.tmp)?)");
    if (std::regex_match(name, snap)) return true;
  }
  return false;
}

void list_run_files(const std::string& dir, const std::set<std::string>& bases, std::vector<std::string>& out) {
  std::error_code ec;
  if (dir.empty() || !fs::is_directory(dir, ec)) return;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (is_run_file(name, bases) && std::find(out.begin(), out.end(), e.path().string()) == out.end())
      out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
}

}  // namespace

std::vector<std::string> previous_outputs(const config::Params& prm) {
  const std::string dir = prm.get_string("Snapshots.directory");
  std::string dump = prm.get_string("TaskDump.directory");
  const auto bases = basenames(prm, dir);
  std::vector<std::string> out;
  list_run_files(dir, bases, out);
  if (!dump.empty() && dump != dir) {
    std::vector<std::string> dumps;
    list_run_files(dump, {}, dumps);
    for (const auto& f : dumps)
      if (fs::path(f).filename().string().rfind("tasks_step_", 0) == 0) out.push_back(f);
  }
  return out;
}

void refuse_used_directory(const config::Params& prm, bool overwrite) {
  if (overwrite) return;
  const auto files = previous_outputs(prm);
  if (files.empty()) return;
  throw config::ParamError("Snapshots.directory=" + prm.get_string("Snapshots.directory") +
                           " holds another run's outputs (" + fs::path(files.front()).filename().string() +
                           (files.size() > 1 ? " and " + std::to_string(files.size() - 1) + " more" : "") +
                           "); choose another Snapshots.directory, continue it with vpmhd restart, or pass "
                           "--overwrite to remove them first");
}

void clear_previous_outputs(const config::Params& prm) {
  for (const auto& f : previous_outputs(prm)) {
    std::error_code ec;
    fs::remove_all(f, ec);
    if (ec) throw std::runtime_error(f + ": cannot remove the previous run's file: " + ec.message());
  }
}

void remove_snapshots_from(const std::string& dir, const std::string& basename, int from) {
  std::error_code ec;
  const std::regex snap(R"(_(\d{4,})\.(hdf5|xmf)(\.tmp)?$)");
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    std::smatch m;
    if (name.rfind(basename + "_", 0) != 0 || !std::regex_search(name, m, snap) ||
        m.position(0) != static_cast<long>(basename.size()))
      continue;
    if (std::stol(m[1]) >= from) fs::remove(e.path(), ec);
  }
}

std::string checkpoint_directory(const std::string& output_dir) { return output_dir + "/restart"; }

std::string checkpoint_path(const std::string& output_dir, int number) {
  std::ostringstream s;
  s << checkpoint_directory(output_dir) << "/checkpoint_" << std::setw(4) << std::setfill('0') << number << ".h5";
  return s.str();
}

void publish_checkpoint(const std::string& output_dir, const std::string& path) {
  const std::string dir = checkpoint_directory(output_dir);
  const std::string name = fs::path(path).filename().string();
  write_file_atomically(dir + "/latest", name + "\n");
  // Older checkpoints go but the one before the newest, with the other ranks' parts
  // (checkpoint_NNNN.h5.rankR).
  std::vector<std::string> older;
  std::error_code ec;
  const std::regex ckpt(R"(checkpoint_\d{4,}\.h5)"), part(R"((checkpoint_\d{4,}\.h5)\.rank\d+)");
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string f = e.path().filename().string();
    if (std::regex_match(f, ckpt) && f < name) older.push_back(f);
  }
  std::sort(older.begin(), older.end());
  if (!older.empty()) older.pop_back();
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string f = e.path().filename().string();
    std::smatch m;
    const std::string base = std::regex_match(f, m, part) ? m[1].str() : f;
    if (std::binary_search(older.begin(), older.end(), base)) fs::remove(e.path(), ec);
  }
}

std::string find_checkpoint(const std::string& arg) {
  std::error_code ec;
  if (fs::is_regular_file(arg, ec)) {
    if (!is_checkpoint(arg)) throw config::ParamError(arg + ": not a vpmhd checkpoint (vpmhd info describes it)");
    return arg;
  }
  if (!fs::is_directory(arg, ec)) throw config::ParamError(arg + ": no such directory or checkpoint file");
  for (const std::string& dir : {checkpoint_directory(arg), arg}) {
    std::ifstream latest(dir + "/latest");
    std::string name;
    if (latest && std::getline(latest, name) && !name.empty()) {
      const std::string path = dir + "/" + name;
      if (!fs::is_regular_file(path, ec))
        throw config::ParamError(dir + "/latest names " + name + ", which does not exist");
      return path;
    }
  }
  throw config::ParamError(
      arg + ": no checkpoint found (expected " + checkpoint_directory(arg) +
      "/latest; checkpoints are written with Restarts.enabled: true or on SIGTERM/SIGINT/SIGUSR1)");
}

}  // namespace vpmhd::io
