// vpmhd_reference: writes the finite-volume reference solutions (reference/fv_mhd_1d.hpp) that
// the meshless scenes are plotted and scored against.
//   vpmhd_reference brio_wu OUT.csv [ncell]
#include <cstdio>
#include <cstdlib>
#include <string>

#include "reference/fv_mhd_1d.hpp"

int main(int argc, char** argv) {
  if (argc < 3 || std::string(argv[1]) != "brio_wu") {
    std::fprintf(stderr, "usage: %s brio_wu OUT.csv [ncell]\n", argv[0]);
    return 2;
  }
  int ncell = 8192;
  if (argc > 3) {
    char* end = nullptr;
    const long n = std::strtol(argv[3], &end, 10);
    if (!end || *end != '\0' || n < 16 || n > (1L << 24)) {
      std::fprintf(stderr, "%s: ncell must be an integer in [16, 2^24], got '%s'\n", argv[0],
                   argv[3]);
      return 2;
    }
    ncell = static_cast<int>(n);
  }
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
