// vpmhd_reference: writes the finite-volume reference solutions that the meshless scenes are
// plotted and scored against (docs/reference.md).
//   vpmhd_reference SCENE [--resolution N] [--time T] --out FILE.h5 [--B0 X] [--amp A]
//                   [--cfl C] [--pfloor P] [--eta E] [--limiter mc|minmod]   2D mesh solver (fv_mhd_2d.hpp)
//   vpmhd_reference brio_wu OUT.csv [ncell]                  1D solver (fv_mhd_1d.hpp)
// Bad arguments: one line naming the argument and what is allowed, exit status 2.
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "reference/fv_mhd_1d.hpp"
#include "reference/fv_mhd_2d.hpp"
#include "reference/h5_grid.hpp"
#include "reference/scenes_2d.hpp"

namespace {

namespace r2 = vpmhd::reference2d;

struct Usage : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

long parse_long(const std::string& arg, const char* v, long lo, long hi) {
  char* end = nullptr;
  const long n = std::strtol(v, &end, 10);
  if (!*v || *end != '\0' || n < lo || n > hi)
    throw Usage(arg + " must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                "], got '" + v + "'");
  return n;
}

double parse_double(const std::string& arg, const char* v, double lo, double hi) {
  char* end = nullptr;
  const double x = std::strtod(v, &end);
  if (!*v || *end != '\0' || !(x >= lo && x <= hi))
    throw Usage(arg + " must be a number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                "], got '" + v + "'");
  return x;
}

int run_1d(int argc, char** argv) {
  int ncell = 8192;
  if (argc > 4) throw Usage("the 1D form takes brio_wu OUT.csv [ncell], got extra '" + std::string(argv[4]) + "'");
  if (argc > 3) ncell = static_cast<int>(parse_long("ncell", argv[3], 16, 1L << 24));
  const double gamma = 2.0;  // brio_wu_reference's
  const vpmhd::reference::FVResult r = vpmhd::reference::brio_wu_reference(ncell);
  const std::string tmp = std::string(argv[2]) + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) {
    std::perror(tmp.c_str());
    return 1;
  }
  std::fprintf(f, "x,rho,vx,vy,vz,Bx,By,Bz,P,u\n");
  for (size_t i = 0; i < r.x.size(); ++i) {
    const auto& q = r.q[i];
    std::fprintf(f, "%.10g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g\n", r.x[i], q.rho,
                 q.vx, q.vy, q.vz, r.Bx, q.By, q.Bz, q.P, q.P / ((gamma - 1.0) * q.rho));
  }
  if (std::fclose(f) != 0 || std::rename(tmp.c_str(), argv[2]) != 0) {
    std::perror(argv[2]);
    return 1;
  }
  return 0;
}

struct Args2D {
  std::string scene, out;
  r2::SceneArgs scene_args;
  r2::Options opt;
  double time = -1;  // < 0: the scene's t_end
};

Args2D parse_2d(int argc, char** argv) {
  Args2D a;
  a.scene = argv[1];
  r2::make_scene(a.scene, {16});  // rejects an unknown scene before anything runs
  for (int k = 2; k < argc; ++k) {
    const std::string arg = argv[k];
    if (k + 1 >= argc) throw Usage(arg + " needs a value");
    const char* v = argv[++k];
    if (arg == "--resolution") a.scene_args.resolution = static_cast<int>(parse_long(arg, v, 4, 16384));
    else if (arg == "--time") a.time = parse_double(arg, v, 0.0, 1e6);
    else if (arg == "--out") a.out = v;
    else if (arg == "--B0") a.scene_args.B0 = parse_double(arg, v, 0.0, 1e3);
    else if (arg == "--amp") a.scene_args.amp = parse_double(arg, v, 0.0, 0.5);
    else if (arg == "--cfl") a.opt.cfl = parse_double(arg, v, 0.01, 0.5);
    else if (arg == "--pfloor") a.opt.p_floor = parse_double(arg, v, 0.0, 1.0);
    else if (arg == "--eta")
      a.opt.eta = parse_double(arg, v, 0.0, 1.0);
    else if (arg == "--limiter") {
      const std::string l = v;
      if (l != "mc" && l != "minmod") throw Usage("--limiter must be mc or minmod, got '" + l + "'");
      a.opt.limiter = l == "mc" ? r2::Limiter::mc : r2::Limiter::minmod;
    } else {
      throw Usage("unknown argument '" + arg +
                  "'; allowed: --resolution N, --time T, --out FILE.h5, "
                  "--B0 X, --amp A, --cfl C, --pfloor P, --eta E, --limiter mc|minmod");
    }
  }
  if (a.out.empty()) throw Usage("--out FILE.h5 is required");
  return a;
}

int run_2d(const Args2D& a) {
  const r2::Scene2D s = r2::make_scene(a.scene, a.scene_args);
  r2::Grid2D g = r2::make_grid(s);
  const double t_end = a.time >= 0 ? a.time : s.t_end;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();  // CPU time of all threads: the cost on a shared machine
  r2::run(g, t_end, a.opt);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  const int res = a.scene_args.resolution > 0 ? a.scene_args.resolution : r2::default_resolution(a.scene);
  r2::write_h5(a.out, g,
               {a.scene, a.opt.limiter == r2::Limiter::mc ? "mc" : "minmod", s.gamma, a.scene_args.B0, a.opt.cfl,
                a.opt.p_floor, a.opt.eta, res});
  std::printf("%s %dx%d t=%g steps=%ld hll_fallbacks=%ld floor_resets=%ld first_order_cells=%ld max|divB|=%.3e wall=%.1fs cpu=%.1fs -> %s\n",
              a.scene.c_str(), g.nx, g.ny, g.t, g.steps, g.hll_fallbacks, g.floor_resets, g.first_order_cells, r2::max_div_b(g),
              wall, cpu, a.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 3)
      throw Usage(
          "usage: vpmhd_reference SCENE [--resolution N] [--time T] --out FILE.h5 [--B0 X] "
          "[--amp A] [--cfl C] [--pfloor P] [--eta E] [--limiter mc|minmod] | vpmhd_reference brio_wu OUT.csv [ncell]");
    if (std::string(argv[2]).rfind("--", 0) != 0) {
      if (std::string(argv[1]) != "brio_wu")
        throw Usage("SCENE '" + std::string(argv[1]) + "' with a positional OUT.csv: only brio_wu has the 1D form");
      return run_1d(argc, argv);
    }
    return run_2d(parse_2d(argc, argv));
  } catch (const std::invalid_argument& e) {  // Usage, or make_scene's unknown scene
    std::fprintf(stderr, "vpmhd_reference: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vpmhd_reference: %s\n", e.what());
    return 1;
  }
}
