// Native timings of Pinocchio, the reference C++ library: our harness, compiled with -O3
// -march=native against the headers the `pin` wheel ships (header-only use: every algorithm is
// instantiated here, for this CPU).
//
//   pinocchio_bench MODEL CALLS REPEATS [OP]
//
// MODEL is the chain as benches/native.py exports it from Pinocchio's own URDF parser (in Python,
// reduced to the joints that support the tip), read by pinocchio_model.hpp. Prints one line
// per operation, "op median_ns min_ns max_ns": time per call over REPEATS timings of CALLS calls.
// Inputs are seeded and uniform in [-1, 1]; results are kept alive so no call is optimised away.
// With OP (fk, jacobian, rnea, crba, aba, rnea_derivatives or aba_derivatives), only that
// operation is timed.
#include <pinocchio/algorithm/aba-derivatives.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/model.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>

#include "pinocchio_model.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

static const char* only = nullptr;

template <class F>
static void time_op(const char* name, F&& f, int calls, int repeats) {
  if (only != nullptr && std::string(only) != name) return;
  std::vector<double> per_call;
  for (int w = 0; w < calls; ++w) f();  // warm up
  for (int r = 0; r < repeats; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < calls; ++i) f();
    auto t1 = std::chrono::steady_clock::now();
    per_call.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / calls);
  }
  std::sort(per_call.begin(), per_call.end());
  std::printf("%s %.2f %.2f %.2f\n", name, per_call[per_call.size() / 2], per_call.front(), per_call.back());
}

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s MODEL CALLS REPEATS [OP]\n", argv[0]);
    return 2;
  }
  if (argc > 4) only = argv[4];
  const int calls = std::atoi(argv[2]), repeats = std::atoi(argv[3]);
  pin::FrameIndex frame = 0;
  pin::Model model = read_model(argv[1], frame);
  if (frame == 0 || model.nv == 0) {
    std::fprintf(stderr, "%s: no joints or no tip\n", argv[1]);
    return 2;
  }
  pin::Data data(model);

  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::VectorXd q(model.nq), v(model.nv), a(model.nv), tau(model.nv);
  for (int i = 0; i < model.nq; ++i) q[i] = 2.0 * unit(rng) - 1.0;
  for (int i = 0; i < model.nv; ++i) v[i] = unit(rng) - 0.5, a[i] = unit(rng) - 0.5, tau[i] = unit(rng) - 0.5;
  pin::Data::Matrix6x J(6, model.nv);
  J.setZero();
  volatile double sink = 0.0;
  std::printf("nv %d\n", model.nv);
  time_op("fk", [&] {
    pin::forwardKinematics(model, data, q);
    sink = sink + pin::updateFramePlacement(model, data, frame).translation()[0];
  }, calls, repeats);
  time_op("jacobian", [&] {
    pin::computeFrameJacobian(model, data, q, frame, pin::LOCAL, J);
    sink = sink + J(0, 0);
  }, calls, repeats);
  time_op("rnea", [&] { sink = sink + pin::rnea(model, data, q, v, a)[0]; }, calls, repeats);
  time_op("crba", [&] {
    pin::crba(model, data, q);
    data.M.triangularView<Eigen::StrictlyLower>() = data.M.transpose().triangularView<Eigen::StrictlyLower>();
    sink = sink + data.M(0, 0);
  }, calls, repeats);
  time_op("aba", [&] { sink = sink + pin::aba(model, data, q, v, tau)[0]; }, calls, repeats);
  // The analytic derivatives (Carpentier and Mansard, RSS 2018): ∂τ/∂q, ∂τ/∂v, M; ∂a/∂q, ∂a/∂v, M⁻¹.
  time_op("rnea_derivatives", [&] {
    pin::computeRNEADerivatives(model, data, q, v, a);
    sink = sink + data.dtau_dq(0, 0) + data.dtau_dv(0, 0) + data.M(0, 0);
  }, calls, repeats);
  time_op("aba_derivatives", [&] {
    pin::computeABADerivatives(model, data, q, v, tau);
    sink = sink + data.ddq_dq(0, 0) + data.ddq_dv(0, 0) + data.Minv(0, 0);
  }, calls, repeats);
  return 0;
}
