// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/sim/ode/cvode.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <sstream>
#include <stdexcept>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "hevctl/sim/ode/ode_support.h"

// This file is hevctl's one adapter to SUNDIALS: CVODE's integer return flags become
// OdeStatus values here, its error messages are captured (not printed), and C++ exceptions
// thrown by the right-hand side are carried across CVODE's C frames and rethrown.

namespace hevctl::sim {
namespace {

// The name of a CVODE return flag (CVodeGetReturnFlagName allocates; this does not).
std::string_view cvode_flag_name(int flag) {
  switch (flag) {
    case CV_SUCCESS:
      return "CV_SUCCESS";
    case CV_TSTOP_RETURN:
      return "CV_TSTOP_RETURN";
    case CV_ROOT_RETURN:
      return "CV_ROOT_RETURN";
    case CV_WARNING:
      return "CV_WARNING";
    case CV_TOO_MUCH_WORK:
      return "CV_TOO_MUCH_WORK";
    case CV_TOO_MUCH_ACC:
      return "CV_TOO_MUCH_ACC";
    case CV_ERR_FAILURE:
      return "CV_ERR_FAILURE";
    case CV_CONV_FAILURE:
      return "CV_CONV_FAILURE";
    case CV_LINIT_FAIL:
      return "CV_LINIT_FAIL";
    case CV_LSETUP_FAIL:
      return "CV_LSETUP_FAIL";
    case CV_LSOLVE_FAIL:
      return "CV_LSOLVE_FAIL";
    case CV_RHSFUNC_FAIL:
      return "CV_RHSFUNC_FAIL";
    case CV_FIRST_RHSFUNC_ERR:
      return "CV_FIRST_RHSFUNC_ERR";
    case CV_REPTD_RHSFUNC_ERR:
      return "CV_REPTD_RHSFUNC_ERR";
    case CV_UNREC_RHSFUNC_ERR:
      return "CV_UNREC_RHSFUNC_ERR";
    case CV_RTFUNC_FAIL:
      return "CV_RTFUNC_FAIL";
    case CV_NLS_INIT_FAIL:
      return "CV_NLS_INIT_FAIL";
    case CV_NLS_SETUP_FAIL:
      return "CV_NLS_SETUP_FAIL";
    case CV_CONSTR_FAIL:
      return "CV_CONSTR_FAIL";
    case CV_NLS_FAIL:
      return "CV_NLS_FAIL";
    case CV_MEM_FAIL:
      return "CV_MEM_FAIL";
    case CV_MEM_NULL:
      return "CV_MEM_NULL";
    case CV_ILL_INPUT:
      return "CV_ILL_INPUT";
    case CV_NO_MALLOC:
      return "CV_NO_MALLOC";
    case CV_BAD_K:
      return "CV_BAD_K";
    case CV_BAD_T:
      return "CV_BAD_T";
    case CV_BAD_DKY:
      return "CV_BAD_DKY";
    case CV_TOO_CLOSE:
      return "CV_TOO_CLOSE";
    case CV_VECTOROP_ERR:
      return "CV_VECTOROP_ERR";
    case CV_PROJ_MEM_NULL:
      return "CV_PROJ_MEM_NULL";
    case CV_PROJFUNC_FAIL:
      return "CV_PROJFUNC_FAIL";
    case CV_REPTD_PROJFUNC_ERR:
      return "CV_REPTD_PROJFUNC_ERR";
    case CV_CONTEXT_ERR:
      return "CV_CONTEXT_ERR";
    default:
      return "CV_UNRECOGNIZED_ERR";
  }
}

OdeStatus cvode_status(int flag) {
  switch (flag) {
    case CV_TOO_MUCH_WORK:
      return OdeStatus::kTooMuchWork;
    case CV_TOO_MUCH_ACC:
      return OdeStatus::kTooMuchAccuracy;
    case CV_ERR_FAILURE:
      return OdeStatus::kErrorTestFailure;
    case CV_CONV_FAILURE:
    case CV_NLS_FAIL:
      return OdeStatus::kConvergenceFailure;
    case CV_LINIT_FAIL:
    case CV_LSETUP_FAIL:
    case CV_LSOLVE_FAIL:
      return OdeStatus::kLinearSolverFailure;
    case CV_RHSFUNC_FAIL:
    case CV_FIRST_RHSFUNC_ERR:
    case CV_REPTD_RHSFUNC_ERR:
    case CV_UNREC_RHSFUNC_ERR:
      return OdeStatus::kRhsFailure;
    default:
      return OdeStatus::kSolverError;
  }
}

}  // namespace

struct CvodeIntegrator::Impl {
  int n = 0;
  CvodeOptions options;
  SUNContext context = nullptr;
  N_Vector y = nullptr;     // the state at the integrator's time
  N_Vector work = nullptr;  // dense output buffer
  N_Vector atol = nullptr;  // per-component tolerances, when given
  N_Vector ewt = nullptr;   // error weights, for difference-quotient Jacobians
  SUNMatrix matrix = nullptr;
  SUNLinearSolver solver = nullptr;
  void* mem = nullptr;

  // The callables of the advance_to() call in progress.
  RhsFunction rhs;
  JacobianFunction jacobian;
  RootFunction roots;
  std::vector<int> root_directions;  // CVodeGetRootInfo after a root return
  long root_returns = 0;
  std::exception_ptr pending;  // thrown by rhs/jacobian inside CVODE, rethrown after

  long rhs_evals = 0;         // counted by the trampoline: includes difference-quotient Jacobians
  OdeCounters before_reinit;  // CVODE's counters from before its last ReInit
  long restarts = 0;
  double last_nonfinite_t = std::numeric_limits<double>::quiet_NaN();
  std::array<char, 512> error_text{};  // CVODE's last error message, captured

  ~Impl() {
    if (mem != nullptr) CVodeFree(&mem);
    if (solver != nullptr) SUNLinSolFree(solver);
    if (matrix != nullptr) SUNMatDestroy(matrix);
    if (atol != nullptr) N_VDestroy(atol);
    if (ewt != nullptr) N_VDestroy(ewt);
    if (work != nullptr) N_VDestroy(work);
    if (y != nullptr) N_VDestroy(y);
    if (context != nullptr) SUNContext_Free(&context);
  }

  static int rhs_trampoline(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
    auto* self = static_cast<Impl*>(user_data);
    ++self->rhs_evals;
    double* dxdt = N_VGetArrayPointer(ydot);
    try {
      self->rhs(t, N_VGetArrayPointer(y), dxdt);
    } catch (...) {
      self->pending = std::current_exception();
      return -1;  // unrecoverable: CVode returns CV_RHSFUNC_FAIL
    }
    for (int i = 0; i < self->n; ++i) {
      if (!std::isfinite(dxdt[i])) {
        self->last_nonfinite_t = t;
        return 1;  // recoverable: CVODE retries with a smaller step
      }
    }
    return 0;
  }

  // Installed as CVODE's Jacobian function in every case: the user's Jacobian when one is
  // given, else hevctl's own difference quotients. (CVODE 6.4's built-in dense
  // difference-quotient Jacobian allocates a column vector wrapper on every call, which
  // would break the no-allocation guarantee.)
  static int jacobian_trampoline(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix jac,
                                 void* user_data, N_Vector tmp1, N_Vector tmp2, N_Vector /*tmp3*/) {
    auto* self = static_cast<Impl*>(user_data);
    double* data = SUNDenseMatrix_Data(jac);  // column-major, leading dimension n
    const int n = self->n;
    std::fill(data, data + static_cast<std::ptrdiff_t>(n) * n, 0.0);
    try {
      if (self->jacobian) {
        self->jacobian(t, N_VGetArrayPointer(y), data);
        return 0;
      }
      return self->difference_quotients(t, N_VGetArrayPointer(y), N_VGetArrayPointer(fy), data,
                                        N_VGetArrayPointer(tmp1), N_VGetArrayPointer(tmp2));
    } catch (...) {
      self->pending = std::current_exception();
      return -1;
    }
  }

  // Forward differences, column by column, with CVODE's increments (CVODE 6.4 user guide,
  // §2.1 "the difference quotient Jacobian"): column j perturbs x_j by
  //   σ_j = max(√U |x_j|, σ_0 / w_j),  σ_0 = 1000 |h| U n ‖f‖_WRMS (1 when ‖f‖ = 0),
  // U the unit roundoff, w the error weights and h the current step; n evaluations of f.
  int difference_quotients(double t, const double* x, const double* fx, double* jac, double* x_pert,
                           double* f_pert) {
    CVodeGetErrWeights(mem, ewt);
    double h = 0.0;
    CVodeGetCurrentStep(mem, &h);
    const double* w = N_VGetArrayPointer(ewt);
    const double unit_roundoff = std::numeric_limits<double>::epsilon();
    const double srur = std::sqrt(unit_roundoff);
    double sum = 0.0;
    for (int i = 0; i < n; ++i) sum += (fx[i] * w[i]) * (fx[i] * w[i]);
    const double fnorm = std::sqrt(sum / n);
    const double min_inc = fnorm != 0.0 ? 1000.0 * std::abs(h) * unit_roundoff * n * fnorm : 1.0;
    std::copy(x, x + n, x_pert);
    for (int j = 0; j < n; ++j) {
      const double inc = std::max(srur * std::abs(x[j]), min_inc / w[j]);
      x_pert[j] = x[j] + inc;
      ++rhs_evals;
      rhs(t, x_pert, f_pert);
      x_pert[j] = x[j];
      double* column = jac + static_cast<std::ptrdiff_t>(j) * n;
      for (int i = 0; i < n; ++i) {
        if (!std::isfinite(f_pert[i])) {
          last_nonfinite_t = t;
          return 1;  // recoverable: CVODE retries with a smaller step
        }
        column[i] = (f_pert[i] - fx[i]) / inc;
      }
    }
    return 0;
  }

  // Root functions of the call in progress; none (g = 1) outside advance_to_event().
  static int roots_trampoline(sunrealtype t, N_Vector y, sunrealtype* g, void* user_data) {
    auto* self = static_cast<Impl*>(user_data);
    const int m = static_cast<int>(self->root_directions.size());
    if (!self->roots) {
      std::fill(g, g + m, 1.0);
      return 0;
    }
    try {
      self->roots(t, N_VGetArrayPointer(y), g);
    } catch (...) {
      self->pending = std::current_exception();
      return -1;  // CVode returns CV_RTFUNC_FAIL
    }
    return 0;
  }

  static void error_handler(int /*error_code*/, const char* module, const char* function, char* msg,
                            void* user_data) {
    auto* self = static_cast<Impl*>(user_data);
    std::snprintf(self->error_text.data(), self->error_text.size(), "%s (%s): %s",
                  function != nullptr ? function : "", module != nullptr ? module : "",
                  msg != nullptr ? msg : "");
  }

  void check(int flag, const char* what) const {
    if (flag < 0) {
      throw std::runtime_error(std::string("CVODE setup failed in ") + what + ": " +
                               std::string(cvode_flag_name(flag)) + " " + error_text.data());
    }
  }

  OdeCounters cvode_counters() const {
    OdeCounters c;
    long value = 0;
    CVodeGetNumSteps(mem, &value);
    c.steps = value;
    CVodeGetNumJacEvals(mem, &value);
    c.jacobian_evals = value;
    CVodeGetNumErrTestFails(mem, &value);
    c.error_test_failures = value;
    CVodeGetNumNonlinSolvConvFails(mem, &value);
    c.convergence_failures = value;
    return c;
  }

  void reinit(double t) {
    const OdeCounters c = cvode_counters();
    before_reinit.steps += c.steps;
    before_reinit.jacobian_evals += c.jacobian_evals;
    before_reinit.error_test_failures += c.error_test_failures;
    before_reinit.convergence_failures += c.convergence_failures;
    check(CVodeReInit(mem, t, y), "CVodeReInit");
    ++restarts;
  }
};

CvodeIntegrator::CvodeIntegrator(int n, double t0, std::span<const double> x0,
                                 const CvodeOptions& options)
    : impl_(std::make_unique<Impl>()), n_(n), t_(t0) {
  detail::check_state("CvodeIntegrator", n, x0);
  detail::check_time("CvodeIntegrator", t0);
  const auto bad = [](const std::string& what) {
    throw std::invalid_argument("CvodeIntegrator: " + what);
  };
  if (!(options.rtol >= 0.0) || !std::isfinite(options.rtol)) {
    bad("rtol = " + detail::number(options.rtol) + " must be finite and >= 0");
  }
  if (!(options.atol >= 0.0) || !std::isfinite(options.atol)) {
    bad("atol = " + detail::number(options.atol) + " must be finite and >= 0");
  }
  if (!options.atol_per_state.empty()) {
    if (options.atol_per_state.size() != static_cast<std::size_t>(n)) {
      bad("atol_per_state has " + std::to_string(options.atol_per_state.size()) +
          " entries, expected n = " + std::to_string(n));
    }
    for (std::size_t i = 0; i < options.atol_per_state.size(); ++i) {
      const double a = options.atol_per_state[i];
      if (!(a >= 0.0) || !std::isfinite(a)) {
        bad("atol_per_state[" + std::to_string(i) + "] = " + detail::number(a) +
            " must be finite and >= 0");
      }
    }
  }
  if (options.rtol == 0.0 && options.atol_per_state.empty() && options.atol == 0.0) {
    bad("rtol and atol are both 0");
  }
  if (options.max_steps < 1) bad("max_steps = " + std::to_string(options.max_steps) + " < 1");
  if (options.max_order < 1 || options.max_order > 5) {
    bad("max_order = " + std::to_string(options.max_order) + " is outside 1..5");
  }
  if (!(options.max_step >= 0.0)) bad("max_step = " + detail::number(options.max_step) + " < 0");
  if (!(options.initial_step >= 0.0) || !std::isfinite(options.initial_step)) {
    bad("initial_step = " + detail::number(options.initial_step) + " must be finite and >= 0");
  }
  if (!(options.state_limit > 0.0)) {
    bad("state_limit = " + detail::number(options.state_limit) + " must be > 0");
  }
  if (options.root_count < 0) {
    bad("root_count = " + std::to_string(options.root_count) + " < 0");
  }

  Impl& m = *impl_;
  m.n = n;
  m.options = options;
  if (SUNContext_Create(nullptr, &m.context) != 0) {
    throw std::runtime_error("CvodeIntegrator: SUNContext_Create failed");
  }
  m.y = N_VNew_Serial(n, m.context);
  m.work = N_VNew_Serial(n, m.context);
  m.ewt = N_VNew_Serial(n, m.context);
  m.matrix = SUNDenseMatrix(n, n, m.context);
  if (m.y == nullptr || m.work == nullptr || m.ewt == nullptr || m.matrix == nullptr) {
    throw std::runtime_error("CvodeIntegrator: out of memory allocating SUNDIALS vectors");
  }
  std::copy(x0.begin(), x0.end(), N_VGetArrayPointer(m.y));
  m.solver = SUNLinSol_Dense(m.y, m.matrix, m.context);
  m.mem = CVodeCreate(CV_BDF, m.context);
  if (m.solver == nullptr || m.mem == nullptr) {
    throw std::runtime_error("CvodeIntegrator: out of memory creating CVODE");
  }
  m.check(CVodeSetErrHandlerFn(m.mem, &Impl::error_handler, &m), "CVodeSetErrHandlerFn");
  m.check(CVodeInit(m.mem, &Impl::rhs_trampoline, t0, m.y), "CVodeInit");
  m.check(CVodeSetUserData(m.mem, &m), "CVodeSetUserData");
  if (options.atol_per_state.empty()) {
    m.check(CVodeSStolerances(m.mem, options.rtol, options.atol), "CVodeSStolerances");
  } else {
    m.atol = N_VNew_Serial(n, m.context);
    if (m.atol == nullptr) throw std::runtime_error("CvodeIntegrator: out of memory");
    std::copy(options.atol_per_state.begin(), options.atol_per_state.end(),
              N_VGetArrayPointer(m.atol));
    m.check(CVodeSVtolerances(m.mem, options.rtol, m.atol), "CVodeSVtolerances");
  }
  m.check(CVodeSetLinearSolver(m.mem, m.solver, m.matrix), "CVodeSetLinearSolver");
  m.check(CVodeSetJacFn(m.mem, &Impl::jacobian_trampoline), "CVodeSetJacFn");
  // One step per CVode call (CV_ONE_STEP): the step limit is counted here, per advance_to().
  m.check(CVodeSetMaxNumSteps(m.mem, options.max_steps), "CVodeSetMaxNumSteps");
  m.check(CVodeSetMaxOrd(m.mem, options.max_order), "CVodeSetMaxOrd");
  if (options.max_step > 0.0 && std::isfinite(options.max_step)) {
    m.check(CVodeSetMaxStep(m.mem, options.max_step), "CVodeSetMaxStep");
  }
  if (options.initial_step > 0.0) {
    m.check(CVodeSetInitStep(m.mem, options.initial_step), "CVodeSetInitStep");
  }
  if (options.root_count > 0) {
    m.root_directions.assign(static_cast<std::size_t>(options.root_count), 0);
    m.check(CVodeRootInit(m.mem, options.root_count, &Impl::roots_trampoline), "CVodeRootInit");
    // A root function that is identically zero over a step (an inactive event surface) is
    // not an error here.
    m.check(CVodeSetNoInactiveRootWarn(m.mem), "CVodeSetNoInactiveRootWarn");
  }
  // CVODE allocates its saved copy of the Jacobian lazily, in the first CVode call. One
  // throw-away step of dx/dt = 0, then a ReInit back to (t0, x0), moves that allocation into
  // the constructor, so that no advance_to() allocates. Its outcome does not matter: a
  // problem it meets (e.g. a zero error weight) meets the first real step too.
  const auto zero = [n](double, const double*, double* dxdt) { std::fill(dxdt, dxdt + n, 0.0); };
  m.rhs = zero;
  m.jacobian = {};
  double t_warm = t0;
  CVodeSetStopTime(m.mem, t0 + 1.0);
  CVode(m.mem, t0 + 1.0, m.y, &t_warm, CV_ONE_STEP);
  m.rhs = {};
  m.pending = nullptr;
  std::copy(x0.begin(), x0.end(), N_VGetArrayPointer(m.y));
  m.check(CVodeReInit(m.mem, t0, m.y), "CVodeReInit");
  m.rhs_evals = 0;
  m.error_text[0] = '\0';
}

CvodeIntegrator::~CvodeIntegrator() = default;
CvodeIntegrator::CvodeIntegrator(CvodeIntegrator&&) noexcept = default;
CvodeIntegrator& CvodeIntegrator::operator=(CvodeIntegrator&&) noexcept = default;

std::span<const double> CvodeIntegrator::state() const {
  return {N_VGetArrayPointer(impl_->y), static_cast<std::size_t>(n_)};
}

OdeResult CvodeIntegrator::advance_to(RhsFunction rhs, double t_out, StepObserver observer) {
  return advance(rhs, {}, {}, t_out, observer);
}

OdeResult CvodeIntegrator::advance_to(RhsFunction rhs, JacobianFunction jacobian, double t_out,
                                      StepObserver observer) {
  return advance(rhs, jacobian, {}, t_out, observer);
}

OdeResult CvodeIntegrator::advance_to_event(RhsFunction rhs, JacobianFunction jacobian,
                                            RootFunction roots, double t_out,
                                            StepObserver observer) {
  if (impl_->root_directions.empty()) {
    throw std::invalid_argument(
        "CvodeIntegrator::advance_to_event: no root functions (CvodeOptions::root_count = 0)");
  }
  if (!roots) throw std::invalid_argument("CvodeIntegrator::advance_to_event: empty roots");
  return advance(rhs, jacobian, roots, t_out, observer);
}

std::span<const int> CvodeIntegrator::root_directions() const { return impl_->root_directions; }

long CvodeIntegrator::root_returns() const { return impl_->root_returns; }

OdeResult CvodeIntegrator::advance(RhsFunction rhs, JacobianFunction jacobian, RootFunction roots,
                                   double t_out, StepObserver observer) {
  if (!rhs) throw std::invalid_argument("CvodeIntegrator::advance_to: empty right-hand side");
  detail::check_forward("CvodeIntegrator::advance_to", t_, t_out);
  Impl& m = *impl_;
  if (t_out == t_) return {.t = t_};

  m.rhs = rhs;
  m.jacobian = jacobian;
  m.roots = roots;
  // Outside advance_to_event() the root functions read g = 1: no roots.
  struct ClearRoots {
    Impl& m;
    ~ClearRoots() { m.roots = {}; }
  } clear_roots{m};
  m.check(CVodeSetStopTime(m.mem, t_out), "CVodeSetStopTime");

  const auto failure = [&](OdeStatus status, std::string_view flag_name, int flag,
                           std::string message) {
    OdeResult r;
    r.status = status;
    r.flag_name = flag_name;
    r.flag = flag;
    r.t = t_;
    const std::span<const double> x = state();
    r.state.assign(x.begin(), x.end());
    r.message = std::move(message);
    return r;
  };

  m.error_text[0] = '\0';
  m.last_nonfinite_t = std::numeric_limits<double>::quiet_NaN();
  const auto nonfinite_note = [&] {
    return std::isfinite(m.last_nonfinite_t)
               ? "; the right-hand side was not finite at t = " + detail::number(m.last_nonfinite_t)
               : std::string();
  };
  long steps = 0;
  double* y = N_VGetArrayPointer(m.y);
  const std::span<const double> x(y, static_cast<std::size_t>(n_));
  while (true) {
    if (steps >= m.options.max_steps) {
      return failure(OdeStatus::kTooMuchWork, "CV_TOO_MUCH_WORK", CV_TOO_MUCH_WORK,
                     "CVODE took max_steps = " + std::to_string(m.options.max_steps) +
                         " steps in this interval and stands at t = " + detail::number(t_) +
                         " short of t_out = " + detail::number(t_out) + nonfinite_note() +
                         "; state " + detail::format_state(x));
    }
    const double t_begin = t_;
    double t_reached = t_;
    const int flag = CVode(m.mem, t_out, m.y, &t_reached, CV_ONE_STEP);
    if (m.pending) {
      // The right-hand side or Jacobian threw: CVODE has left y at its last step.
      std::exception_ptr e = std::exchange(m.pending, nullptr);
      t_ = t_reached;
      std::rethrow_exception(e);
    }
    if (flag == CV_TOO_CLOSE) {
      // t_out lies within roundoff of t: nothing to integrate.
      t_ = t_out;
      return {.t = t_};
    }
    if (flag < 0) {
      t_ = t_reached;
      std::string message = "CVODE failed at t = " + detail::number(t_) + " (" +
                            std::string(cvode_flag_name(flag)) + ")";
      message += nonfinite_note();
      if (m.error_text[0] != '\0') message += ": " + std::string(m.error_text.data());
      message += "; state " + detail::format_state(x);
      return failure(cvode_status(flag), cvode_flag_name(flag), flag, std::move(message));
    }
    ++steps;
    t_ = t_reached;
    const int bad = detail::first_bad_entry(x, m.options.state_limit);
    if (bad >= 0) {
      const bool finite = std::isfinite(x[static_cast<std::size_t>(bad)]);
      return failure(finite ? OdeStatus::kStateLimit : OdeStatus::kNonFiniteState,
                     finite ? "STATE_LIMIT" : "NON_FINITE_STATE", 0,
                     "state entry x[" + std::to_string(bad) +
                         "] = " + detail::number(x[static_cast<std::size_t>(bad)]) +
                         (finite ? " exceeds state_limit = " + detail::number(m.options.state_limit)
                                 : std::string(" is not finite")) +
                         " at t = " + detail::number(t_) + "; state " + detail::format_state(x));
    }
    if (observer) observer(t_begin, t_);
    if (flag == CV_ROOT_RETURN) {
      // Outside advance_to_event() (g = 1), a root can only be a sign change against the
      // values of an earlier advance_to_event() call: not an event of this one.
      if (!roots) continue;
      CVodeGetRootInfo(m.mem, m.root_directions.data());
      ++m.root_returns;
      return {.t = t_, .root_found = true};
    }
    if (flag == CV_TSTOP_RETURN || t_ >= t_out) break;
  }
  t_ = t_out;  // CVODE returns exactly tstop with CV_TSTOP_RETURN
  return {.t = t_};
}

void CvodeIntegrator::restart() { impl_->reinit(t_); }

void CvodeIntegrator::reinit(double t, std::span<const double> x) {
  detail::check_state("CvodeIntegrator::reinit", n_, x);
  detail::check_time("CvodeIntegrator::reinit", t);
  std::copy(x.begin(), x.end(), N_VGetArrayPointer(impl_->y));
  t_ = t;
  impl_->reinit(t);
}

DenseInterval CvodeIntegrator::dense_interval() const {
  double t_cur = t_;
  double h_last = 0.0;
  CVodeGetCurrentTime(impl_->mem, &t_cur);
  CVodeGetLastStep(impl_->mem, &h_last);
  return {t_cur - h_last, t_cur};
}

void CvodeIntegrator::dense(double t, std::span<double> out, int k) const {
  if (out.size() != static_cast<std::size_t>(n_)) {
    throw std::invalid_argument("CvodeIntegrator::dense: output has " + std::to_string(out.size()) +
                                " entries, expected n = " + std::to_string(n_));
  }
  Impl& m = *impl_;
  const int flag = CVodeGetDky(m.mem, t, k, m.work);
  if (flag != CV_SUCCESS) {
    const DenseInterval iv = dense_interval();
    throw std::invalid_argument(
        "CvodeIntegrator::dense: t = " + detail::number(t) + ", k = " + std::to_string(k) + " (" +
        std::string(cvode_flag_name(flag)) + "): dense output is valid for t in [" +
        detail::number(iv.begin) + ", " + detail::number(iv.end) + "] and 0 <= k <= order " +
        std::to_string(current_order()));
  }
  const double* w = N_VGetArrayPointer(m.work);
  std::copy(w, w + n_, out.begin());
}

OdeCounters CvodeIntegrator::counters() const {
  const Impl& m = *impl_;
  const OdeCounters c = m.cvode_counters();
  OdeCounters total = m.before_reinit;
  total.rhs_evals = m.rhs_evals;
  total.steps += c.steps;
  total.jacobian_evals += c.jacobian_evals;
  total.error_test_failures += c.error_test_failures;
  total.convergence_failures += c.convergence_failures;
  total.restarts = m.restarts;
  return total;
}

int CvodeIntegrator::current_order() const {
  int q = 0;
  CVodeGetCurrentOrder(impl_->mem, &q);
  return q;
}

double CvodeIntegrator::last_step() const {
  double h = 0.0;
  CVodeGetLastStep(impl_->mem, &h);
  return h;
}

}  // namespace hevctl::sim
