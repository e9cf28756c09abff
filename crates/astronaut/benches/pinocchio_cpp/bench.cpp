// Pinocchio C++ timing of RNEA, CRBA and ABA on the STS-49 models exported by export_models.py, for the
// ratios against our criterion benchmarks in docs/benchmarks.md (run both back to back: see run.sh).
// Timing: 31 batches of 20000 calls each at one seeded random state; prints the median batch (comparable
// with criterion's estimate) and the fastest batch (least disturbed by other load on the machine).
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace pin = pinocchio;

static pin::Model load(const std::string& path) {
  pin::Model model;
  model.gravity.setZero();
  std::ifstream in(path);
  std::string line;
  int k = 0;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string typ;
    int parent;
    double v[3 + 9 + 3 + 1 + 3 + 9];
    s >> typ >> parent;
    for (double& x : v) s >> x;
    Eigen::Matrix3d r;
    r << v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10], v[11];
    pin::SE3 place(r, Eigen::Vector3d(v[12], v[13], v[14]));
    Eigen::Matrix3d inertia;
    inertia << v[19], v[20], v[21], v[22], v[23], v[24], v[25], v[26], v[27];
    pin::Inertia y(v[15], Eigen::Vector3d(v[16], v[17], v[18]), inertia);
    std::string name = "j" + std::to_string(++k);
    pin::JointIndex id;
    if (typ == "R")
      id = model.addJoint(parent, pin::JointModelRevoluteUnaligned(v[0], v[1], v[2]), place, name);
    else if (typ == "S")
      id = model.addJoint(parent, pin::JointModelSpherical(), place, name);
    else
      id = model.addJoint(parent, pin::JointModelFreeFlyer(), place, name);
    model.appendBodyToJoint(id, y, pin::SE3::Identity());
  }
  return model;
}

struct Timing {
  double median, min;
};

template <typename F>
static Timing time_us(F f) {
  // BENCH_CALLS / BENCH_BATCHES override the defaults (e.g. to count instructions under callgrind).
  const char* env_calls = std::getenv("BENCH_CALLS");
  const char* env_batches = std::getenv("BENCH_BATCHES");
  const int calls = env_calls ? std::atoi(env_calls) : 20000;
  const int batches = env_batches ? std::atoi(env_batches) : 31;
  std::vector<double> t;
  for (int b = 0; b < batches; ++b) {
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < calls; ++i) f();
    auto t1 = std::chrono::steady_clock::now();
    t.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / calls);
  }
  std::sort(t.begin(), t.end());
  return {t[t.size() / 2], t.front()};
}

int main(int argc, char** argv) {
  std::printf("Pinocchio %s (C++), microseconds per call, median (min) of 31 batches x 20000\n",
              PINOCCHIO_VERSION);
  for (int a = 1; a < argc; ++a) {
    pin::Model model = load(argv[a]);
    pin::Data data(model);
    std::srand(12345);
    Eigen::VectorXd lo = Eigen::VectorXd::Constant(model.nq, -1.2), hi = -lo;
    Eigen::VectorXd q = pin::randomConfiguration(model, lo, hi);
    Eigen::VectorXd v = Eigen::VectorXd::Random(model.nv), acc = Eigen::VectorXd::Random(model.nv);
    Eigen::VectorXd tau = 10.0 * Eigen::VectorXd::Random(model.nv);
    double sink = 0;
    Timing r = time_us([&] { sink += pin::rnea(model, data, q, v, acc)[0]; });
    Timing c = time_us([&] { sink += pin::crba(model, data, q)(0, 0); });
    Timing b = time_us([&] { sink += pin::aba(model, data, q, v, tau)[0]; });
    std::printf("%-40s nv=%2d: rnea %.3f (%.3f)  crba %.3f (%.3f)  aba %.3f (%.3f)%s\n", argv[a], model.nv,
                r.median, r.min, c.median, c.min, b.median, b.min, sink == 12345.0 ? " " : "");
  }
  return 0;
}
