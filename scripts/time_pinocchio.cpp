// Pinocchio's own C++ timings of crba, nonLinearEffects and rnea on the
// robots under robots/, for comparison with `cargo bench --bench urdf`
// (docs/ROBOTS.md). Built and run by scripts/time_pinocchio.sh against the
// Pinocchio of the `pin` wheel. Prints one line per robot and algorithm:
// the median over 21 batches of the ns per call.
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

template <class F> double ns_per_call(F f) {
  const int calls = 20000;
  std::vector<double> batches;
  for (int b = 0; b < 21; ++b) {
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < calls; ++i) f();
    auto t1 = std::chrono::steady_clock::now();
    batches.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / calls);
  }
  std::sort(batches.begin(), batches.end());
  return batches[batches.size() / 2];
}

int main(int argc, char **argv) {
  for (int a = 1; a < argc; ++a) {
    pinocchio::Model model;
    pinocchio::urdf::buildModel(argv[a], model);
    pinocchio::Data data(model);
    Eigen::VectorXd q = pinocchio::neutral(model);
    Eigen::VectorXd v(model.nv), qdd(model.nv);
    for (int i = 0; i < model.nv; ++i) {
      v[i] = 0.7 - 0.23 * i;
      qdd[i] = 1.0 - 0.3 * i;
    }
    for (int j = 1; j < model.njoints; ++j) {  // the same angles as the Rust bench
      const auto &jm = model.joints[j];
      double angle = 0.3 + 0.41 * (jm.idx_v());
      if (jm.nq() == 2) {
        q[jm.idx_q()] = std::cos(angle);
        q[jm.idx_q() + 1] = std::sin(angle);
      } else {
        q[jm.idx_q()] = angle;
      }
    }
    double t_crba = ns_per_call([&] { pinocchio::crba(model, data, q); });
    double t_nle = ns_per_call([&] { pinocchio::nonLinearEffects(model, data, q, v); });
    double t_rnea = ns_per_call([&] { pinocchio::rnea(model, data, q, v, qdd); });
    std::printf("%s nv=%d crba %.1f ns, nonLinearEffects %.1f ns, rnea %.1f ns\n", argv[a],
                (int)model.nv, t_crba, t_nle, t_rnea);
  }
  return 0;
}
