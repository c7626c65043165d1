// Native timings of Pinocchio's code-generated algorithms: RNEA, CRBA and ABA taped on
// CppAD::AD<CppAD::cg::CG<double>> scalars by Pinocchio's own generators (CodeGenRNEA,
// CodeGenCRBA, CodeGenABA in pinocchio/codegen/cppadcg-algo.hpp), turned into C by CppADCodeGen,
// compiled at run time into shared libraries by the system C compiler and loaded back.
//
//   pinocchio_codegen MODEL CALLS REPEATS [OP]
//
// MODEL, CALLS, REPEATS and the inputs are those of pinocchio_bench.cpp (the same seed, so the same
// state). The libraries go to MODEL's folder/codegen, named by a hash of MODEL's text and the
// compiler flags, and are reused while both are unchanged. Prints "nv N"; per algorithm one line
// "cg_gen_OP tape_s compile_s cached" (seconds to tape, seconds to generate and compile the C,
// 1 if the library was reused), "cg_check_OP maxabs" (the largest difference to the plain
// algorithm over three seeded states) and "cg_OP median_ns min_ns max_ns" (time per call over
// REPEATS timings of CALLS calls, through CppADCodeGen's GenericModel::ForwardZero, inputs and
// outputs in place). cg_crba includes unpacking the generated upper triangle into the full
// symmetric matrix, as pinocchio_bench's crba includes filling the lower triangle. With OP
// (rnea, crba, aba or none), only that one is timed; the three are always generated and checked.
// The generated C is compiled with CG_FLAGS below; CG_CC (default /usr/bin/gcc) picks the compiler.
#include <pinocchio/codegen/cppadcg-algo.hpp>

#include "pinocchio_model.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iterator>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

static const char* only = nullptr;
static const std::vector<std::string> CG_FLAGS = {"-O3", "-march=native"};

template <class F>
static void time_op(const char* name, F&& f, int calls, int repeats) {
  if (only != nullptr && std::string(only) != name + 3) return;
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

static double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// One of Pinocchio's generators, without the Jacobian (only the function is timed), compiled with
// our flags into our folder, its loaded function exposed.
template <class Generator>
struct Generated : Generator {
  Generated(const pin::Model& model, const char* function, const std::string& library)
  : Generator(model, function, library) {
    this->build_jacobian = false;
  }

  // Tapes (always: the loaded library needs the generator), then compiles unless cached.
  void build(const char* name) {
    auto t0 = std::chrono::steady_clock::now();
    this->initLib();
    const double tape = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    const bool cached = this->existLib();
    if (!cached) {
      const char* cc = std::getenv("CG_CC");
      CppAD::cg::GccCompiler<double> compiler(cc != nullptr ? cc : "/usr/bin/gcc");
      compiler.setCompileFlags(CG_FLAGS);
      std::vector<std::string> lib_flags = CG_FLAGS;
      lib_flags.insert(lib_flags.end(), {"-shared", "-rdynamic"});
      compiler.setCompileLibFlags(lib_flags);
      const std::string stem = this->dynamicLibManager_ptr->getLibraryName();
      compiler.setTemporaryFolder(stem + ".tmp");
      compiler.setSourcesFolder(stem + ".src");  // the generated C, kept for reading
      compiler.setSaveToDiskFirst(true);
      // Built under a temporary name and renamed: an interrupted build leaves no library behind.
      const std::string ext = CppAD::cg::system::SystemInfo<>::DYNAMIC_LIB_EXTENSION;
      this->dynamicLibManager_ptr->setLibraryName(stem + ".partial");
      this->dynamicLibManager_ptr->createDynamicLibrary(compiler, false);
      this->dynamicLibManager_ptr->setLibraryName(stem);
      if (std::rename((stem + ".partial" + ext).c_str(), (stem + ext).c_str()) != 0)
        throw std::runtime_error("cannot rename " + stem + ".partial" + ext);
    }
    this->loadLib(false);
    std::printf("cg_gen_%s %.3f %.3f %d\n", name, tape, seconds_since(t0), cached ? 1 : 0);
  }

  CppAD::cg::GenericModel<double>& fun() { return *this->generatedFun_ptr; }
};

using View = CppAD::cg::ArrayView<double>;
using ConstView = CppAD::cg::ArrayView<const double>;

static std::string cache_key(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  for (const auto& f : CG_FLAGS) text += " " + f;
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

static std::string folder_of(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

int main(int argc, char** argv) try {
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
  const std::string folder = folder_of(argv[1]) + "/codegen";
  CppAD::cg::system::createFolder(folder);
  model.name = cache_key(argv[1]);  // the generators append it to the library names
  pin::Data data(model);
  const int nq = model.nq, nv = model.nv;
  std::printf("nv %d\n", nv);

  Generated<pin::CodeGenRNEA<double>> rnea(model, "rnea", folder + "/rnea");
  Generated<pin::CodeGenCRBA<double>> crba(model, "crba", folder + "/crba");
  Generated<pin::CodeGenABA<double>> aba(model, "aba", folder + "/aba");
  rnea.build("rnea");
  crba.build("crba");
  aba.build("aba");

  // The inputs of pinocchio_bench, in the generated functions' layouts: [q v a], [q], [q v tau].
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::VectorXd q(nq), v(nv), a(nv), tau(nv);
  auto draw = [&] {
    for (int i = 0; i < nq; ++i) q[i] = 2.0 * unit(rng) - 1.0;
    for (int i = 0; i < nv; ++i) v[i] = unit(rng) - 0.5, a[i] = unit(rng) - 0.5, tau[i] = unit(rng) - 0.5;
  };
  Eigen::VectorXd x_rnea(nq + 2 * nv), x_aba(nq + 2 * nv), y_rnea(nv), y_aba(nv), y_crba(nv * (nv + 1) / 2);
  Eigen::MatrixXd M(nv, nv);
  auto fill = [&] {
    x_rnea << q, v, a;
    x_aba << q, v, tau;
  };
  auto unpack = [&] {
    int k = 0;
    for (int i = 0; i < nv; ++i)
      for (int j = i; j < nv; ++j) M(i, j) = M(j, i) = y_crba[k++];
  };
  auto call_rnea = [&] { rnea.fun().ForwardZero(ConstView(x_rnea.data(), x_rnea.size()), View(y_rnea.data(), nv)); };
  auto call_crba = [&] {
    crba.fun().ForwardZero(ConstView(q.data(), nq), View(y_crba.data(), y_crba.size()));
    unpack();
  };
  auto call_aba = [&] { aba.fun().ForwardZero(ConstView(x_aba.data(), x_aba.size()), View(y_aba.data(), nv)); };

  // Checked against the plain algorithms on three seeded states; the first is the timed one.
  double err_rnea = 0.0, err_crba = 0.0, err_aba = 0.0;
  Eigen::VectorXd q0, v0, a0, tau0;
  for (int s = 0; s < 3; ++s) {
    draw();
    if (s == 0) q0 = q, v0 = v, a0 = a, tau0 = tau;
    fill();
    call_rnea();
    call_crba();
    call_aba();
    err_rnea = std::max(err_rnea, (y_rnea - pin::rnea(model, data, q, v, a)).cwiseAbs().maxCoeff());
    pin::crba(model, data, q);
    data.M.triangularView<Eigen::StrictlyLower>() = data.M.transpose().triangularView<Eigen::StrictlyLower>();
    err_crba = std::max(err_crba, (M - data.M).cwiseAbs().maxCoeff());
    err_aba = std::max(err_aba, (y_aba - pin::aba(model, data, q, v, tau)).cwiseAbs().maxCoeff());
  }
  std::printf("cg_check_rnea %.3g\ncg_check_crba %.3g\ncg_check_aba %.3g\n", err_rnea, err_crba, err_aba);
  q = q0, v = v0, a = a0, tau = tau0;
  fill();

  volatile double sink = 0.0;
  time_op("cg_rnea", [&] { call_rnea(); sink = sink + y_rnea[0]; }, calls, repeats);
  time_op("cg_crba", [&] { call_crba(); sink = sink + M(nv - 1, 0); }, calls, repeats);
  time_op("cg_aba", [&] { call_aba(); sink = sink + y_aba[0]; }, calls, repeats);
  return 0;
} catch (const std::exception& e) {
  std::fflush(stdout);
  std::fprintf(stderr, "code generation failed: %s\n", e.what());
  return 3;
}
