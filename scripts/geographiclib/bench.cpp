// Times GeographicLib's Geocentric::Reverse (WGS84) on the point sets written by
// `cargo bench -p geodetic --bench anchor -- write DIR`, with the clock the Rust side uses: the
// calling thread's CPU time (CLOCK_THREAD_CPUTIME_ID), best of PASSES passes over all points.
// Usage: geographiclib_bench DIR PASSES SET...   (driven by run.sh beside this file)
#include <GeographicLib/Geocentric.hpp>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

static long long thread_cpu_ns() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<long long>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s DIR PASSES SET...\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  const int passes = std::atoi(argv[2]);
  const GeographicLib::Geocentric& earth = GeographicLib::Geocentric::WGS84();
  for (int s = 3; s < argc; ++s) {
    const std::string path = dir + "/" + argv[s] + ".f64";
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      std::fprintf(stderr, "error: cannot read %s\n", path.c_str());
      return 1;
    }
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t n = bytes.size() / (3 * sizeof(double));
    std::vector<double> xyz(3 * n);
    std::memcpy(xyz.data(), bytes.data(), xyz.size() * sizeof(double));
    // The outputs go to arrays, as the Rust side writes its output slice.
    std::vector<double> lat(n), lon(n), h(n);
    long long best = -1;
    for (int pass = 0; pass < passes; ++pass) {
      const long long t0 = thread_cpu_ns();
      for (size_t i = 0; i < n; ++i) {
        earth.Reverse(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2], lat[i], lon[i], h[i]);
      }
      const long long dt = thread_cpu_ns() - t0;
      if (best < 0 || dt < best) best = dt;
    }
    double check = 0;
    for (size_t i = 0; i < n; i += 997) check += lat[i] + lon[i] + h[i];
    std::printf("geographiclib Geocentric::Reverse %s %.2f ns/pt (checksum %.6e)\n", argv[s],
                static_cast<double>(best) / n, check);
  }
  return 0;
}
