// SPDX-License-Identifier: GPL-3.0-or-later
// The generated C compiled by the system C compiler (cc, C99, -Wall -Wextra -Werror -pedantic
// -Wconversion), loaded with dlopen and run: on the vectors (against hevctl's own controller,
// the source of the vectors), in the nonlinear loop in place of the in-process controller
// (software in the loop), and for the eq (56) controller's step response against GNU Octave's
// c2d + lsim (tools/reference/codegen_step_reference.m).
#include <dlfcn.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hevctl/codegen/codegen.h"
#include "hevctl/codegen/kernel.h"
#include "hevctl/control/controller.h"
#include "hevctl/core/format.h"
#include "hevctl/study/scenario.h"
#include "hevctl/test_support/source_tree.h"
#include "hevctl/test_support/test_name.h"

namespace hevctl::codegen {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& tag) {
  const fs::path dir =
      fs::temp_directory_path() / ("hevctl-codegen-" + tag + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

// Runs the system C compiler; returns its diagnostics ("" when it succeeded).
std::string compile(const fs::path& dir, const std::string& name, const std::string& what) {
  const std::string flags = "-std=c99 -Wall -Wextra -Werror -pedantic -Wconversion -O2";
  const fs::path log = dir / (name + ".log");
  const std::string command =
      what == "object" ? "cc " + flags + " -c '" + (dir / (name + ".c")).string() + "' -o '" +
                             (dir / (name + ".o")).string() + "'"
                       : "cc " + flags + " -fPIC -shared '" + (dir / (name + ".c")).string() +
                             "' -o '" + (dir / ("lib" + name + ".so")).string() + "'";
  const int status = std::system((command + " > '" + log.string() + "' 2>&1").c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  return status == 0 ? std::string() : command + "\n" + text.str();
}

// A compiled controller, loaded.
class Library {
 public:
  Library(const fs::path& so, std::string name) : name_(std::move(name)) {
    handle_ = ::dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
  }
  ~Library() {
    if (handle_ != nullptr) ::dlclose(handle_);
  }
  Library(const Library&) = delete;
  Library& operator=(const Library&) = delete;
  bool loaded() const { return handle_ != nullptr; }
  template <typename F>
  F symbol(const std::string& suffix) const {
    return reinterpret_cast<F>(::dlsym(handle_, (name_ + "_" + suffix).c_str()));
  }

 private:
  std::string name_;
  void* handle_ = nullptr;
};

// Storage for any generated NAME_state (a 7-state law needs 64 bytes; the cascade 56).
struct alignas(16) StateBuffer {
  std::array<unsigned char, 4096> bytes{};
  void* get() { return bytes.data(); }
};

// A generated module written to a scratch directory, compiled (an object and a shared
// object, every warning an error) and loaded; the directory is removed with it.
struct Built {
  CodegenResult res;
  fs::path dir;
  std::unique_ptr<Library> lib;
  std::string error;  // "" when it compiled and loaded
  Built() = default;
  Built(const Built&) = delete;
  Built& operator=(const Built&) = delete;
  ~Built() {
    lib.reset();
    if (!dir.empty()) fs::remove_all(dir);
  }
};

std::unique_ptr<Built> build(const CodegenRequest& request, const std::string& tag) {
  auto b = std::make_unique<Built>();
  b->res = generate(request);
  b->dir = scratch(tag);
  write(b->dir / "ctl.h", b->res.code.header);
  write(b->dir / "ctl.c", b->res.code.source);
  b->error = compile(b->dir, "ctl", "object") + compile(b->dir, "ctl", "shared");
  if (b->error.empty()) {
    b->lib = std::make_unique<Library>(b->dir / "libctl.so", "ctl");
    if (!b->lib->loaded()) b->error = ::dlerror();
  }
  return b;
}

struct Case {
  std::string label;
  CodegenRequest request;
};
// ctest's listing and gtest's failure lines name a case by its label, not as a byte dump of
// the struct (issue 28: "GetParam() = 272-byte object <...>").
void PrintTo(const Case& c, std::ostream* os) { *os << c.label; }

CodegenRequest request(const std::string& controller, Precision precision,
                       std::optional<RealizationKind> realization = std::nullopt) {
  CodegenRequest r;
  r.controller = controller;
  r.sample_period = 1e-3;
  r.precision = precision;
  r.realization = realization;
  r.name = "ctl";
  r.version = "test";
  return r;
}

// The compiled outputs over the vectors (double), through the float or double entry points.
template <typename T>
std::vector<double> replay(const Library& lib, const CodegenResult& res) {
  StateBuffer s;
  const Vectors& v = res.vectors;
  std::vector<double> out(v.output.size());
  if (res.kind == ModuleKind::kCascade) {
    auto init = lib.symbol<void (*)(void*, T, T)>("init");
    auto step = lib.symbol<T (*)(void*, T, T, T)>("step");
    EXPECT_NE(init, nullptr);
    EXPECT_NE(step, nullptr);
    if (init == nullptr || step == nullptr) return {};
    init(s.get(), static_cast<T>(v.init[0]), static_cast<T>(v.init[1]));
    for (std::size_t k = 0; k < out.size(); ++k) {
      out[k] =
          static_cast<double>(step(s.get(), static_cast<T>(v.inputs[0][k]),
                                   static_cast<T>(v.inputs[1][k]), static_cast<T>(v.inputs[2][k])));
    }
  } else {
    auto init = lib.symbol<void (*)(void*, T)>("init");
    auto step = lib.symbol<T (*)(void*, T)>("step");
    EXPECT_NE(init, nullptr);
    EXPECT_NE(step, nullptr);
    if (init == nullptr || step == nullptr) return {};
    init(s.get(), static_cast<T>(v.init[0]));
    for (std::size_t k = 0; k < out.size(); ++k)
      out[k] = static_cast<double>(step(s.get(), static_cast<T>(v.inputs[0][k])));
  }
  return out;
}

// The kernel's outputs over the vectors in T (what the compiled code in T must give).
template <typename T>
std::vector<double> kernel_outputs(const CodegenResult& res) {
  const Vectors& v = res.vectors;
  std::vector<double> out(v.output.size());
  if (res.kind == ModuleKind::kCascade) {
    CascadeKernel<T> k(std::get<CascadeModule>(res.module));
    k.init(static_cast<T>(v.init[0]), static_cast<T>(v.init[1]));
    for (std::size_t i = 0; i < out.size(); ++i) {
      out[i] =
          static_cast<double>(k.step(static_cast<T>(v.inputs[0][i]), static_cast<T>(v.inputs[1][i]),
                                     static_cast<T>(v.inputs[2][i])));
    }
  } else if (res.kind == ModuleKind::kLti) {
    LtiKernel<T> k(std::get<LtiModule>(res.module));
    k.init(static_cast<T>(v.init[0]));
    for (std::size_t i = 0; i < out.size(); ++i)
      out[i] = static_cast<double>(k.step(static_cast<T>(v.inputs[0][i])));
  } else {
    PidKernel<T> k(std::get<PidModule>(res.module));
    k.init(static_cast<T>(v.init[0]));
    for (std::size_t i = 0; i < out.size(); ++i)
      out[i] = static_cast<double>(k.step(static_cast<T>(v.inputs[0][i])));
  }
  return out;
}

class CompiledController : public testing::TestWithParam<Case> {};

// Compiles cleanly as C99 with every warning an error and replays the vectors:
// - bit for bit with the kernel of its precision (the same IEEE operations in the same order;
//   C99 mode compiles without contraction into FMAs): the kernel is what hevctl reports the
//   float error from;
// - double: to 1e-12 of max |u| against the vectors (hevctl's own controller gave them) for the
//   state space the loop runs, the PID laws and the cascade; to 1e-9 for the modal and SOS
//   realizations, whose transformation moves the law by that much;
// - float: within the derived bound where one is derived.
TEST_P(CompiledController, CompilesAndReplaysTheVectors) {
  const Case& c = GetParam();
  const std::unique_ptr<Built> b = build(c.request, c.label);
  ASSERT_EQ(b->error, "");
  const CodegenResult& res = b->res;
  const Library& lib = *b->lib;
  const Vectors& v = res.vectors;
  ASSERT_GT(v.output.size(), 10000u);
  double scale = 0.0;
  for (const double u : v.output) scale = std::max(scale, std::abs(u));
  ASSERT_GT(scale, 0.0);
  const bool single = c.request.precision == Precision::kFloat;
  const std::vector<double> out = single ? replay<float>(lib, res) : replay<double>(lib, res);
  const std::vector<double> kernel =
      single ? kernel_outputs<float>(res) : kernel_outputs<double>(res);
  ASSERT_EQ(out.size(), v.output.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < out.size(); ++k) {
    ASSERT_EQ(out[k], kernel[k]) << c.label << " sample " << k;
    worst = std::max(worst, std::abs(out[k] - v.output[k]));
  }
  if (single) {
    EXPECT_EQ(worst, res.precision.float_max_abs_error) << c.label;
    if (std::isfinite(res.precision.float_bound)) {
      EXPECT_LE(worst, res.precision.float_bound) << c.label;
    }
  } else {
    const bool transformed = res.choice && res.choice->chosen.kind != RealizationKind::kStateSpace;
    EXPECT_LE(worst, (transformed ? 1e-9 : 1e-12) * scale) << c.label;
    EXPECT_EQ(worst, res.precision.double_max_abs_error) << c.label;
  }
  RecordProperty("max_abs_error", core::format_number(worst, 3));
}

std::vector<Case> cases() {
  return {
      {"c_hinf_double", request("paper:C_hinf", Precision::kDouble)},
      {"c_hinf_float", request("paper:C_hinf", Precision::kFloat)},
      {"c_hinf_float_modal", request("paper:C_hinf", Precision::kFloat, RealizationKind::kModal)},
      {"c_hinf_float_sos", request("paper:C_hinf", Precision::kFloat, RealizationKind::kSos)},
      {"c_hinf_double_modal", request("paper:C_hinf", Precision::kDouble, RealizationKind::kModal)},
      {"c_hinf_double_sos", request("paper:C_hinf", Precision::kDouble, RealizationKind::kSos)},
      {"c_hinf_r2_double", request("paper:C_hinf_r2", Precision::kDouble)},
      {"gain_float", request("gain:1e-4", Precision::kFloat)},
      {"cascade_double", request("cascade", Precision::kDouble)},
      {"cascade_float", request("cascade", Precision::kFloat)},
      {"pid_float", request("pid", Precision::kFloat)},
      {"throttle_pi_double", request("throttle-pi", Precision::kDouble)},
  };
}

INSTANTIATE_TEST_SUITE_P(Controllers, CompiledController, testing::ValuesIn(cases()),
                         test_support::ParamName<&Case::label>());

// The modal and SOS realizations in double are the same law as the state space to their
// transformation's conditioning: 1e-9 of max |u| over the vectors.
TEST(CompiledController, OtherRealizationsStayCloseInDouble) {
  for (const RealizationKind kind : {RealizationKind::kModal, RealizationKind::kSos}) {
    const CodegenResult res = generate(request("paper:C_hinf", Precision::kDouble, kind));
    EXPECT_LE(res.precision.double_max_abs_error, 1e-9 * res.precision.max_abs_output)
        << to_string(kind);
  }
}

// Software in the loop: the compiled controller is a control::Controller of the nonlinear loop.
class CompiledLaw final : public control::Controller {
 public:
  CompiledLaw(const Library& lib, double h) : h_(h) {
    init_ = lib.symbol<void (*)(void*, double)>("init");
    step_ = lib.symbol<double (*)(void*, double)>("step");
  }
  void reset(const control::ControllerInit& init) override { init_(state_.get(), init.output); }
  double update(const control::ControllerInput& in) override {
    return step_(state_.get(), in.reference - in.measurement);
  }
  double sample_period() const override { return h_; }
  std::string name() const override { return "compiled"; }
  std::unique_ptr<control::Controller> clone() const override {
    return std::make_unique<CompiledLaw>(*this);
  }

 private:
  double h_;
  void (*init_)(void*, double) = nullptr;
  double (*step_)(void*, double) = nullptr;
  StateBuffer state_;
};

// The compiled cascade as the loop's two laws: the speed law passes (v_ref, v) on, the
// throttle law calls NAME_step(s, v_ref, v, theta) and returns e_a.
struct CompiledCascade {
  void (*init)(void*, double, double) = nullptr;
  double (*step)(void*, double, double, double) = nullptr;
  double (*theta_ref)(const void*) = nullptr;
  StateBuffer state;
  double v_ref = 0.0, v = 0.0, theta_ref0 = 0.0;
};

// One half of the compiled cascade as a control::Controller; the halves share its state. The
// outer (speed) half hands its sample to the inner half, which steps the compiled law.
class CascadeHalf final : public control::Controller {
 public:
  enum class Half { kOuter, kInner };
  CascadeHalf(CompiledCascade& c, double h, Half half) : c_(c), h_(h), half_(half) {}
  void reset(const control::ControllerInit& init) override {
    if (half_ == Half::kOuter) {
      c_.theta_ref0 = init.output;
    } else {
      c_.init(c_.state.get(), c_.theta_ref0, init.output);
    }
  }
  double update(const control::ControllerInput& in) override {
    if (half_ == Half::kInner) return c_.step(c_.state.get(), c_.v_ref, c_.v, in.measurement);
    c_.v_ref = in.reference;
    c_.v = in.measurement;
    return c_.theta_ref(c_.state.get());  // the previous sample's θ_ref (only logged)
  }
  double sample_period() const override { return h_; }
  std::string name() const override {
    return half_ == Half::kOuter ? "compiled-outer" : "compiled-inner";
  }
  std::unique_ptr<control::Controller> clone() const override {
    return std::make_unique<CascadeHalf>(*this);
  }

 private:
  CompiledCascade& c_;
  double h_;
  Half half_;
};

void expect_same_run(const study::ScenarioRun& in_process, const study::ScenarioRun& compiled) {
  ASSERT_EQ(compiled.result.status, sim::RunStatus::kOk) << compiled.result.message;
  const double iae = in_process.result.integral.iae, ise = in_process.result.integral.ise;
  EXPECT_NEAR(compiled.result.integral.iae, iae, 1e-9 * iae);
  EXPECT_NEAR(compiled.result.integral.ise, ise, 1e-9 * ise);
  testing::Test::RecordProperty(
      "iae_relative_difference",
      core::format_number(std::abs(compiled.result.integral.iae - iae) / iae, 3));
}

TEST(SoftwareInTheLoop, CompiledHinfControllerRunsTheNonlinearLoop) {
  const std::unique_ptr<Built> b = build(request("paper:C_hinf", Precision::kDouble), "sil-hinf");
  ASSERT_EQ(b->error, "");
  const Library& lib = *b->lib;
  study::Scenario s;
  hevctl::study::set_option(s, "controller", "paper:C_hinf");
  const study::PreparedScenario prepared(s);
  CompiledLaw law(lib, s.sample_period);
  expect_same_run(prepared.run(), prepared.run_with({&law, nullptr}));
}

TEST(SoftwareInTheLoop, CompiledCascadeRunsTheNonlinearLoop) {
  const std::unique_ptr<Built> b = build(request("cascade", Precision::kDouble), "sil-cascade");
  ASSERT_EQ(b->error, "");
  const Library& lib = *b->lib;
  CompiledCascade compiled;
  compiled.init = lib.symbol<void (*)(void*, double, double)>("init");
  compiled.step = lib.symbol<double (*)(void*, double, double, double)>("step");
  compiled.theta_ref = lib.symbol<double (*)(const void*)>("theta_ref");
  ASSERT_NE(compiled.theta_ref, nullptr);
  study::Scenario s;  // the paper's PID cascade
  const study::PreparedScenario prepared(s);
  CascadeHalf outer(compiled, s.sample_period, CascadeHalf::Half::kOuter);
  CascadeHalf inner(compiled, s.sample_period, CascadeHalf::Half::kInner);
  expect_same_run(prepared.run(), prepared.run_with({&outer, &inner}));
}

// The eq (56) controller at 1 ms (tustin), generated in double: its step response from rest
// (init(s, 0), e = 1) against GNU Octave's c2d + lsim of the same balanced realization.
TEST(CompiledController, HinfStepResponseMatchesOctave) {
  const nlohmann::json& ref =
      test_support::reference_json("tools/reference/codegen_step_reference.json");
  const std::vector<double> y = ref.at("y").get<std::vector<double>>();
  ASSERT_EQ(ref.at("sample_period").get<double>(), 1e-3);
  const std::unique_ptr<Built> b =
      build(request("paper:C_hinf", Precision::kDouble), "octave-step");
  ASSERT_EQ(b->error, "");
  const Library& lib = *b->lib;
  auto init = lib.symbol<void (*)(void*, double)>("init");
  auto step = lib.symbol<double (*)(void*, double)>("step");
  StateBuffer s;
  init(s.get(), 0.0);
  double scale = 0.0, worst = 0.0;
  for (const double yk : y) {
    const double u = step(s.get(), 1.0);
    scale = std::max(scale, std::abs(yk));
    worst = std::max(worst, std::abs(u - yk));
  }
  // Two implementations of c2d (hevctl's LU-based Tustin map, SLICOT AB04MD) on the same
  // realization, two recursions: 1e-12 of the peak (measured 1.3e-14 absolute, 5.6e-14 relative).
  EXPECT_LE(worst, 1e-12 * scale);
  RecordProperty("max_abs_difference", core::format_number(worst, 3));
}

TEST(Codegen, DesignRecordAndFloatBound) {
  const CodegenResult res = generate(request("paper:C_hinf", Precision::kFloat));
  ASSERT_GE(res.design.size(), 5u);
  std::string all;
  for (const std::string& line : res.design) all += line + "\n";
  for (const char* needle :
       {"paper:C_hinf", "T = 0.001 s", "tustin", "hevctl test", "G_N",
        "W1 = ", "W3 = ", "eqs 54-56", "Realization: state-space", "anti-windup hanus"}) {
    EXPECT_NE(all.find(needle), std::string::npos) << needle << " in\n" << all;
  }
  EXPECT_NE(res.code.source.find(" * Generated by hevctl test"), std::string::npos);
  // The paper scenario does not saturate the H-inf loop: the bound applies, and is not vacuous.
  EXPECT_EQ(res.precision.saturated_samples, 0);
  EXPECT_GT(res.precision.float_max_abs_error, 0.0);
  EXPECT_LE(res.precision.float_max_abs_error, res.precision.float_bound);
  EXPECT_LT(res.precision.float_bound, 1e-3 * res.precision.max_abs_output);
}

TEST(Codegen, BadRequestsAreRefused) {
  auto bad = [](CodegenRequest r) {
    EXPECT_THROW(generate(r), std::invalid_argument) << r.controller;
  };
  CodegenRequest r = request("stf-pid", Precision::kDouble);
  bad(r);
  r = request("pid", Precision::kDouble);
  r.method = "zoh";
  bad(r);
  r = request("cascade", Precision::kDouble);
  r.limits = std::make_pair(0.0, 1.0);
  bad(r);
  r = request("paper:C_hinf", Precision::kDouble);
  r.name = "1abc";
  bad(r);
  r = request("paper:C_hinf", Precision::kDouble);
  r.limits = std::make_pair(1.0, -1.0);
  bad(r);
  r = request("paper:C_hinf", Precision::kDouble);
  r.sample_period = 0.0;
  bad(r);
  r = request("paper:NOPE", Precision::kDouble);
  bad(r);
}

}  // namespace
}  // namespace hevctl::codegen
