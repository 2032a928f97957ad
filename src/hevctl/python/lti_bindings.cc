// SPDX-License-Identifier: GPL-3.0-or-later
// hevctl.lti: TransferFunction, StateSpace, DiscreteStateSpace and the functions of
// hevctl::lti over them, with python-control's names. Each function calls the C++ function of
// the same name; nothing numerical is done here.
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/operators.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "hevctl/lti/discretize.h"
#include "hevctl/lti/disk_margin.h"
#include "hevctl/lti/frequency.h"
#include "hevctl/lti/norms.h"
#include "hevctl/lti/reduction.h"
#include "hevctl/lti/state_space.h"
#include "hevctl/lti/step_info.h"
#include "hevctl/lti/time_response.h"
#include "hevctl/lti/transfer_function.h"
#include "hevctl/python/bindings.h"
#include "hevctl/study/controller_spec.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::python {

py::array_t<std::complex<double>> complex_array(std::vector<std::complex<double>> v) {
  return to_numpy(std::move(v));
}

lti::TransferFunction transfer_function_of(const py::handle& sys, const char* what) {
  if (py::isinstance<lti::TransferFunction>(sys)) return sys.cast<lti::TransferFunction>();
  if (py::isinstance<lti::StateSpace>(sys)) return lti::tf(sys.cast<const lti::StateSpace&>());
  if (py::isinstance<py::str>(sys)) return study::resolve_system(sys.cast<std::string>(), what);
  if (py::isinstance<py::float_>(sys) || py::isinstance<py::int_>(sys)) {
    return lti::TransferFunction(sys.cast<double>());
  }
  throw py::type_error(std::string(what) +
                       ": expected a TransferFunction, a StateSpace, a number or a string");
}

lti::StateSpace state_space_of(const py::handle& sys, const char* what) {
  if (py::isinstance<lti::StateSpace>(sys)) return sys.cast<lti::StateSpace>();
  return lti::ss(transfer_function_of(sys, what));
}

study::ControllerSpec controller_spec_of(const py::handle& controller, const char* what) {
  if (py::isinstance<py::str>(controller)) {
    return study::parse_controller_spec(controller.cast<std::string>(), what);
  }
  const lti::TransferFunction c = transfer_function_of(controller, what);
  return study::lti_controller_spec(c, c.to_string());
}

lti::TransferFunction controller_transfer_function_of(const py::handle& controller,
                                                      const char* what) {
  return study::controller_transfer_function(controller_spec_of(controller, what), what);
}

std::string label_of(const py::handle& sys) {
  if (py::isinstance<py::str>(sys)) return sys.cast<std::string>();
  return transfer_function_of(sys).to_string();
}

py::dict disk_margin_dict(const lti::DiskMargin& d) {
  py::dict out;
  out["alpha"] = d.alpha;
  out["frequency_rad_s"] = d.frequency_rad_s;
  out["gain_min"] = d.gain_min;
  out["gain_max"] = d.gain_max;
  out["phase_margin_deg"] = d.phase_margin_deg;
  out["skew"] = d.skew;
  out["closed_loop_stable"] = d.closed_loop_stable;
  out["message"] = d.message;
  return out;
}

namespace {

using lti::StateSpace;
using lti::TransferFunction;

py::array_t<double> coefficients(const lti::Polynomial& p) { return to_numpy(p.coefficients()); }

// y of a response as numpy: 1-D (N) for one output, else N x p.
py::object response_output(Eigen::MatrixXd&& y) {
  if (y.cols() == 1) {
    Eigen::VectorXd col = y.col(0);
    return py::cast(std::move(col));
  }
  return py::cast(std::move(y));
}

py::tuple time_response(lti::TimeResponse&& r) {
  return py::make_tuple(py::cast(std::move(r.t)), response_output(std::move(r.y)));
}

void check_step_info(const lti::StepInfo& s) {
  if (s.status != lti::StepStatus::kOk) {
    raise_numerical_error(lti::to_string(s.status), "step_info: " + s.message);
  }
}

std::string margins_repr(const lti::StabilityMargins& m) {
  return repr_of("StabilityMargins", {{"gain_margin", py::float_(m.gain_margin)},
                                      {"gain_margin_db", py::float_(m.gain_margin_db)},
                                      {"phase_margin_deg", py::float_(m.phase_margin_deg)},
                                      {"phase_crossover", py::float_(m.phase_crossover)},
                                      {"gain_crossover", py::float_(m.gain_crossover)},
                                      {"stability_margin", py::float_(m.stability_margin)},
                                      {"sm_frequency", py::float_(m.sm_frequency)},
                                      {"closed_loop_stable", py::bool_(m.closed_loop_stable)}});
}

void register_transfer_function(py::module_& m) {
  py::class_<TransferFunction> tf(m, "TransferFunction", R"doc(
A SISO transfer function num(s)/den(s), coefficients highest power first (as MATLAB and the
paper). Construct from a string in the CLI's grammar ('5e7/(s^5+691.7s^4+...)',
'(100s+1)/(s+100)', 'paper:G_N', 'gain:1e-4'), from numpy coefficient arrays (num, den), or
from a number (a static gain). Supports + - * / with systems and numbers, unary -, and
calling at a complex s. Time in s, frequency in rad/s.)doc");
  tf.def(py::init([](const std::string& text) {
           return study::resolve_system(text, "TransferFunction");
         }),
         py::arg("text"),
         "From a string: a transfer function, paper:NAME (eqs 17, 27-30, 55, 56) or gain:K. "
         "Raises ValueError with the parser's message (the column of the error) for bad text.")
      .def(py::init([](const std::vector<double>& num, const std::vector<double>& den) {
             return TransferFunction(lti::Polynomial(num), lti::Polynomial(den));
           }),
           py::arg("num"), py::arg("den"),
           "From coefficient arrays (highest power first). Raises ValueError for a zero "
           "denominator.")
      .def(py::init<double>(), py::arg("gain"), "A static gain.")
      .def_property_readonly(
          "num", [](const TransferFunction& g) { return coefficients(g.num()); },
          "Numerator coefficients, highest power first (a new float64 array).")
      .def_property_readonly(
          "den", [](const TransferFunction& g) { return coefficients(g.den()); },
          "Denominator coefficients, highest power first (a new float64 array).")
      .def(
          "poles", [](const TransferFunction& g) { return complex_array(g.poles()); },
          "Roots of the denominator, rad/s (complex128 array).")
      .def(
          "zeros", [](const TransferFunction& g) { return complex_array(g.zeros()); },
          "Roots of the numerator, rad/s (complex128 array).")
      .def("dcgain", &TransferFunction::dcgain,
           "G(0); inf for a pole at the origin (units of the system's output per input).")
      .def("is_proper", &TransferFunction::is_proper, "deg num <= deg den.")
      .def("is_strictly_proper", &TransferFunction::is_strictly_proper, "deg num < deg den.")
      .def(
          "feedback",
          [](const TransferFunction& a, const py::object& b, int sign) {
            return lti::feedback(a, transfer_function_of(b, "sys2"), sign);
          },
          py::arg("sys2") = 1.0, py::arg("sign") = -1,
          "The closed loop of this system with sys2 in the feedback path (sign -1: negative "
          "feedback), without cancellation.")
      .def("minreal", &lti::minreal, py::arg("tol") = 1.4901161193847656e-08,
           "The transfer function with common pole-zero pairs (within tol, relative) removed.")
      .def("__call__", &TransferFunction::operator(), py::arg("s"),
           "G(s) at the complex frequency s (rad/s).")
      .def(py::self + py::self)
      .def(py::self - py::self)
      .def(py::self * py::self)
      .def(py::self / py::self)
      .def(-py::self)
      .def("__add__", [](const TransferFunction& a, double k) { return a + TransferFunction(k); })
      .def("__radd__", [](const TransferFunction& a, double k) { return TransferFunction(k) + a; })
      .def("__sub__", [](const TransferFunction& a, double k) { return a - TransferFunction(k); })
      .def("__rsub__", [](const TransferFunction& a, double k) { return TransferFunction(k) - a; })
      .def("__mul__", [](const TransferFunction& a, double k) { return a * TransferFunction(k); })
      .def("__rmul__", [](const TransferFunction& a, double k) { return TransferFunction(k) * a; })
      .def("__truediv__",
           [](const TransferFunction& a, double k) { return a / TransferFunction(k); })
      .def("__rtruediv__",
           [](const TransferFunction& a, double k) { return TransferFunction(k) / a; })
      .def("__str__", &TransferFunction::to_string)
      .def("__repr__",
           [](const TransferFunction& g) { return "TransferFunction('" + g.to_string() + "')"; });
}

void register_state_space(py::module_& m) {
  py::class_<StateSpace>(m, "StateSpace", R"doc(
A continuous-time state-space system dx/dt = A x + B u, y = C x + D u (time in s). A, B, C and
D are read-only float64 views of the C++ matrices (Fortran order, no copy; the view keeps the
system alive).)doc")
      .def(py::init<Eigen::MatrixXd, Eigen::MatrixXd, Eigen::MatrixXd, Eigen::MatrixXd>(),
           py::arg("A"), py::arg("B"), py::arg("C"), py::arg("D"),
           "From numpy arrays (2-D; copied). Raises ValueError when the sizes disagree.")
      .def_property_readonly("A", &StateSpace::a, py::return_value_policy::reference_internal,
                             "n x n (read-only view)")
      .def_property_readonly("B", &StateSpace::b, py::return_value_policy::reference_internal,
                             "n x m (read-only view)")
      .def_property_readonly("C", &StateSpace::c, py::return_value_policy::reference_internal,
                             "p x n (read-only view)")
      .def_property_readonly("D", &StateSpace::d, py::return_value_policy::reference_internal,
                             "p x m (read-only view)")
      .def_property_readonly("nstates", &StateSpace::nstates, "n")
      .def_property_readonly("ninputs", &StateSpace::ninputs, "m")
      .def_property_readonly("noutputs", &StateSpace::noutputs, "p")
      .def(
          "poles", [](const StateSpace& s) { return complex_array(s.poles()); },
          "Eigenvalues of A, rad/s (complex128 array).")
      .def("dcgain", &StateSpace::dcgain, "D - C A^-1 B (p x m).")
      .def("is_stable", &StateSpace::is_stable, "Every pole has Re < 0.")
      .def("__call__", &StateSpace::operator(), py::arg("s"),
           "The p x m frequency response matrix at the complex frequency s (rad/s).")
      .def("__repr__", [](const StateSpace& s) {
        return "StateSpace(nstates=" + std::to_string(s.nstates()) +
               ", ninputs=" + std::to_string(s.ninputs()) +
               ", noutputs=" + std::to_string(s.noutputs()) + ")";
      });

  py::class_<lti::DiscreteStateSpace>(m, "DiscreteStateSpace", R"doc(
A discrete-time system x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k] with sample period dt
(s), as c2d returns it. A, B, C, D are read-only views (no copy).)doc")
      .def_property_readonly("A", &lti::DiscreteStateSpace::a,
                             py::return_value_policy::reference_internal, "n x n")
      .def_property_readonly("B", &lti::DiscreteStateSpace::b,
                             py::return_value_policy::reference_internal, "n x m")
      .def_property_readonly("C", &lti::DiscreteStateSpace::c,
                             py::return_value_policy::reference_internal, "p x n")
      .def_property_readonly("D", &lti::DiscreteStateSpace::d,
                             py::return_value_policy::reference_internal, "p x m")
      .def_property_readonly("dt", &lti::DiscreteStateSpace::sample_period, "sample period, s")
      .def_property_readonly("nstates", &lti::DiscreteStateSpace::nstates, "n")
      .def(
          "poles", [](const lti::DiscreteStateSpace& s) { return complex_array(s.poles()); },
          "Eigenvalues of A (complex128 array; stable inside the unit circle).")
      .def("dcgain", &lti::DiscreteStateSpace::dcgain, "D + C (I - A)^-1 B.")
      .def("is_stable", &lti::DiscreteStateSpace::is_stable,
           "Every pole strictly inside the unit circle.")
      .def("__repr__", [](const lti::DiscreteStateSpace& s) {
        return "DiscreteStateSpace(nstates=" + std::to_string(s.nstates()) +
               ", dt=" + py::repr(py::float_(s.sample_period())).cast<std::string>() + ")";
      });
}

void register_results(py::module_& m) {
  py::class_<lti::StabilityMargins>(m, "StabilityMargins", R"doc(
Gain and phase margins of a loop L under unity negative feedback (MATLAB margin, python-control
stability_margins): inf where a margin does not exist (no crossover), NaN for its frequency.)doc")
      .def_readonly("gain_margin", &lti::StabilityMargins::gain_margin,
                    "factor at the phase crossover (inf: none)")
      .def_readonly("gain_margin_db", &lti::StabilityMargins::gain_margin_db, "dB")
      .def_readonly("phase_crossover", &lti::StabilityMargins::phase_crossover, "rad/s (NaN: none)")
      .def_readonly("phase_margin_deg", &lti::StabilityMargins::phase_margin_deg,
                    "degrees at the gain crossover (inf: none)")
      .def_readonly("gain_crossover", &lti::StabilityMargins::gain_crossover, "rad/s (NaN: none)")
      .def_readonly("stability_margin", &lti::StabilityMargins::stability_margin,
                    "min |1 + L(jw)| (the vector margin)")
      .def_readonly("sm_frequency", &lti::StabilityMargins::sm_frequency, "rad/s")
      .def_readonly("all_phase_crossovers", &lti::StabilityMargins::all_phase_crossovers, "rad/s")
      .def_readonly("all_gain_margins", &lti::StabilityMargins::all_gain_margins, "factors")
      .def_readonly("all_gain_crossovers", &lti::StabilityMargins::all_gain_crossovers, "rad/s")
      .def_readonly("all_phase_margins_deg", &lti::StabilityMargins::all_phase_margins_deg,
                    "degrees")
      .def_readonly("closed_loop_stable", &lti::StabilityMargins::closed_loop_stable,
                    "the unity-feedback loop is stable")
      .def(
          "as_tuple",
          [](const lti::StabilityMargins& s) {
            return py::make_tuple(s.gain_margin, s.phase_margin_deg, s.stability_margin,
                                  s.phase_crossover, s.gain_crossover, s.sm_frequency);
          },
          "python-control's order: (gm, pm [deg], sm, wpc [rad/s], wgc [rad/s], wms [rad/s]).")
      .def("__repr__", &margins_repr);

  py::class_<lti::BalancedTruncation>(m, "BalancedTruncation",
                                      "The result of balred (balanced truncation).")
      .def_readonly("reduced", &lti::BalancedTruncation::reduced, "the reduced StateSpace")
      .def_readonly("reduced_tf", &lti::BalancedTruncation::reduced_tf, "its TransferFunction")
      .def_property_readonly(
          "hankel_singular_values",
          [](const lti::BalancedTruncation& b) { return to_numpy(b.hankel_singular_values); },
          "of the stable part, descending (float64 array)")
      .def_readonly("unstable_states", &lti::BalancedTruncation::unstable_states, "kept unreduced")
      .def_readonly("stable_order", &lti::BalancedTruncation::stable_order,
                    "order kept of the stable part")
      .def_readonly("error_bound", &lti::BalancedTruncation::error_bound,
                    "2 sum of the discarded Hankel singular values (H-inf bound)")
      .def_readonly("message", &lti::BalancedTruncation::message, "notes, if any");
}

py::dict step_info_dict(const lti::StepInfo& s) {
  py::dict d;
  d["RiseTime"] = s.rise_time;
  d["SettlingTime"] = s.settling_time;
  d["SettlingMin"] = s.settling_min;
  d["SettlingMax"] = s.settling_max;
  d["Overshoot"] = s.overshoot;
  d["Undershoot"] = s.undershoot;
  d["Peak"] = s.peak;
  d["PeakTime"] = s.peak_time;
  d["SteadyStateValue"] = s.final_value;
  return d;
}

void register_functions(py::module_& m) {
  m.def(
      "tf",
      [](const py::object& sys, const py::object& den) {
        if (!den.is_none()) {
          return TransferFunction(lti::Polynomial(sys.cast<std::vector<double>>()),
                                  lti::Polynomial(den.cast<std::vector<double>>()));
        }
        return transfer_function_of(sys);
      },
      py::arg("sys"), py::arg("den") = py::none(),
      "tf(sys) -> TransferFunction: of a StateSpace (SISO), a string or a number; tf(num, den) "
      "from coefficient arrays.");
  m.def(
      "ss",
      [](const py::object& a, const py::object& b, const py::object& c, const py::object& d) {
        if (!b.is_none()) {
          return StateSpace(a.cast<Eigen::MatrixXd>(), b.cast<Eigen::MatrixXd>(),
                            c.cast<Eigen::MatrixXd>(), d.cast<Eigen::MatrixXd>());
        }
        return state_space_of(a);
      },
      py::arg("sys"), py::arg("B") = py::none(), py::arg("C") = py::none(),
      py::arg("D") = py::none(),
      "ss(sys) -> StateSpace: the controllable canonical realization of a TransferFunction "
      "(or string); ss(A, B, C, D) from arrays.");
  m.def(
      "feedback",
      [](const py::object& a, const py::object& b, int sign) -> py::object {
        if (py::isinstance<StateSpace>(a) || py::isinstance<StateSpace>(b)) {
          return py::cast(
              lti::feedback(state_space_of(a, "sys1"), state_space_of(b, "sys2"), sign));
        }
        return py::cast(
            lti::feedback(transfer_function_of(a, "sys1"), transfer_function_of(b, "sys2"), sign));
      },
      py::arg("sys1"), py::arg("sys2") = 1.0, py::arg("sign") = -1,
      "sys1 / (1 - sign sys1 sys2): the closed loop (negative feedback by default), without "
      "cancellation; a StateSpace when either system is one (the interconnection of the "
      "realizations), else a TransferFunction.");
  m.def(
      "series",
      [](const py::object& a, const py::object& b) -> py::object {
        if (py::isinstance<StateSpace>(a) || py::isinstance<StateSpace>(b)) {
          return py::cast(lti::series(state_space_of(a, "sys1"), state_space_of(b, "sys2")));
        }
        return py::cast(
            lti::series(transfer_function_of(a, "sys1"), transfer_function_of(b, "sys2")));
      },
      py::arg("sys1"), py::arg("sys2"),
      "sys2 * sys1 (sys1 first in the signal path); a StateSpace when either is one.");
  m.def(
      "parallel",
      [](const py::object& a, const py::object& b) -> py::object {
        if (py::isinstance<StateSpace>(a) || py::isinstance<StateSpace>(b)) {
          return py::cast(lti::parallel(state_space_of(a, "sys1"), state_space_of(b, "sys2")));
        }
        return py::cast(
            lti::parallel(transfer_function_of(a, "sys1"), transfer_function_of(b, "sys2")));
      },
      py::arg("sys1"), py::arg("sys2"), "sys1 + sys2; a StateSpace when either is one.");
  m.def(
      "minreal",
      [](const py::object& sys, double tol) {
        return lti::minreal(transfer_function_of(sys), tol);
      },
      py::arg("sys"), py::arg("tol") = 1.4901161193847656e-08,
      "Common pole-zero pairs (within tol, relative) cancelled.");
  m.def(
      "poles",
      [](const py::object& sys) {
        // A state space's poles are the eigenvalues of A; anything else is a transfer function,
        // whose poles (the denominator's roots) are defined whether or not it is proper: no
        // realization is needed, so none is made (an improper one has none).
        if (py::isinstance<StateSpace>(sys))
          return complex_array(sys.cast<const StateSpace&>().poles());
        return complex_array(transfer_function_of(sys).poles());
      },
      py::arg("sys"), "Poles, rad/s (complex128 array); of an improper transfer function too.");
  m.def(
      "zeros",
      [](const py::object& sys) { return complex_array(transfer_function_of(sys).zeros()); },
      py::arg("sys"), "Zeros of a SISO system, rad/s (complex128 array).");
  m.def(
      "dcgain", [](const py::object& sys) { return transfer_function_of(sys).dcgain(); },
      py::arg("sys"), "G(0) of a SISO system (inf for a pole at the origin).");

  // The step and the impulse response: one signature (system, final time, input, samples).
  struct FreeResponse {
    const char* name;
    lti::TimeResponse (*response)(const StateSpace&, double, int, int);
    const char* doc;
  };
  const FreeResponse free_responses[] = {
      {"step_response", &lti::step_response,
       "Unit-step response from rest, exact at the samples: returns (t [s], y) as float64 "
       "arrays, y of shape (N,) for one output, (N, p) else. T: final time, s (0: chosen from "
       "the poles); npoints: samples (0: automatic)."},
      {"impulse_response", &lti::impulse_response,
       "Unit-impulse response (x(0+) = B e_input; D delta(t) not sampled): (t [s], y) as "
       "step_response."}};
  for (const FreeResponse& f : free_responses) {
    m.def(
        f.name,
        [response = f.response](const py::object& sys, double tfinal, int input, int npoints) {
          const StateSpace s = state_space_of(sys);
          lti::TimeResponse r;
          {
            const py::gil_scoped_release release;
            r = response(s, tfinal, input, npoints);
          }
          return time_response(std::move(r));
        },
        py::arg("sys"), py::arg("T") = 0.0, py::arg("input") = 0, py::arg("npoints") = 0, f.doc);
  }
  m.def(
      "forced_response",
      [](const py::object& sys, const Eigen::VectorXd& t, const py::array_t<double>& u,
         const py::object& x0) {
        const StateSpace s = state_space_of(sys);
        Eigen::MatrixXd um;
        if (u.ndim() == 1) {
          um = py::cast<Eigen::VectorXd>(u);
        } else {
          um = py::cast<Eigen::MatrixXd>(u);
        }
        const Eigen::VectorXd x = x0.is_none() ? Eigen::VectorXd() : x0.cast<Eigen::VectorXd>();
        lti::TimeResponse r;
        {
          const py::gil_scoped_release release;
          r = lti::forced_response(s, t, um, x);
        }
        return time_response(std::move(r));
      },
      py::arg("sys"), py::arg("T"), py::arg("U"), py::arg("X0") = py::none(),
      "Response to the input U (N or N x m) on the uniform time grid T (s), zero-order hold "
      "between samples, from X0 (default 0): (t [s], y). Raises ValueError for a non-uniform "
      "grid or sizes that disagree.");

  m.def(
      "frequency_response",
      [](const py::object& sys, const Eigen::VectorXd& omega) {
        return lti::frequency_response(transfer_function_of(sys), omega);
      },
      py::arg("sys"), py::arg("omega"),
      "G(j omega) of a SISO system at the frequencies omega (rad/s): a complex128 array.");
  m.def(
      "bode",
      [](const py::object& sys, const py::object& omega) {
        const TransferFunction g = transfer_function_of(sys);
        const Eigen::VectorXd w =
            omega.is_none() ? lti::default_frequencies(g) : omega.cast<Eigen::VectorXd>();
        lti::Bode b = lti::bode(g, w);
        return py::make_tuple(py::cast(std::move(b.magnitude)), py::cast(std::move(b.phase_deg)),
                              py::cast(std::move(b.omega)));
      },
      py::arg("sys"), py::arg("omega") = py::none(),
      "Bode data (mag, phase_deg, omega): |G(j omega)| (absolute, not dB), the unwrapped phase "
      "in degrees, and omega in rad/s (default: 1000 points spanning the poles and zeros), "
      "float64 arrays.");
  m.def(
      "stability_margins",
      [](const py::object& loop) {
        const TransferFunction l = transfer_function_of(loop, "loop");
        lti::StabilityMargins r;
        {
          const py::gil_scoped_release release;
          r = lti::stability_margins(l);
        }
        if (!r.ok) raise_numerical_error("solver_failure", r.message, py::cast(r));
        return r;
      },
      py::arg("loop"),
      "Gain and phase margins of the loop L (unity negative feedback), MATLAB margin "
      "definitions: a StabilityMargins (gain margin factor and dB, phase margin in degrees, "
      "crossovers in rad/s). Raises NumericalError('solver_failure') when a crossover "
      "refinement does not converge.");
  m.def(
      "margin",
      [](const py::object& loop) {
        const lti::StabilityMargins r = lti::stability_margins(transfer_function_of(loop, "loop"));
        if (!r.ok) raise_numerical_error("solver_failure", r.message, py::cast(r));
        return py::make_tuple(r.gain_margin, r.phase_margin_deg, r.phase_crossover,
                              r.gain_crossover);
      },
      py::arg("loop"), "MATLAB margin: (gm [factor], pm [deg], wpc [rad/s], wgc [rad/s]).");
  m.def(
      "disk_margin",
      [](const py::object& loop, double skew) {
        const StateSpace l = state_space_of(loop, "loop");
        lti::DiskMargin d;
        {
          const py::gil_scoped_release release;
          d = lti::disk_margin(l, skew);
        }
        return disk_margin_dict(d);
      },
      py::arg("loop"), py::arg("skew") = 0.0,
      "Disk margin of the loop L (a system; a TransferFunction is realized by ss) for the skew "
      "sigma (MATLAB diskmargin; 0 balanced, 1: "
      "alpha = 1/||S||inf, -1: alpha = 1/||T||inf): a dict with alpha, frequency_rad_s, "
      "gain_min, gain_max (inf when the disk reaches infinity), phase_margin_deg, skew. An "
      "unstable closed loop has alpha 0 (closed_loop_stable False, message says why).");
  m.def(
      "step_info",
      [](const py::object& sys, double settling_threshold,
         const std::pair<double, double>& rise_time_limits, double tfinal) {
        lti::StepInfoOptions o;
        o.settling_threshold = settling_threshold;
        o.rise_low = rise_time_limits.first;
        o.rise_high = rise_time_limits.second;
        o.tfinal = tfinal;
        const TransferFunction g = transfer_function_of(sys);
        lti::StepInfo s;
        {
          const py::gil_scoped_release release;
          s = lti::step_info(g, o);
        }
        check_step_info(s);
        return step_info_dict(s);
      },
      py::arg("sys"), py::arg("SettlingTimeThreshold") = 0.02,
      py::arg("RiseTimeLimits") = std::pair<double, double>(0.1, 0.9), py::arg("T") = 0.0,
      "Step characteristics with MATLAB stepinfo's keys (python-control's): RiseTime, "
      "SettlingTime, PeakTime (s), SettlingMin, SettlingMax, Peak, SteadyStateValue (output "
      "units), Overshoot, Undershoot (%). Crossings refined on the exact response. Raises "
      "NumericalError with status 'unstable', 'not_settled', 'zero_final_value' or "
      "'solver_failure'.");
  m.def(
      "hinf_norm",
      [](const py::object& sys, double tol) {
        const StateSpace s = state_space_of(sys);
        lti::HinfNorm n;
        {
          const py::gil_scoped_release release;
          n = lti::hinf_norm(s, tol);
        }
        if (!n.ok) raise_numerical_error("solver_failure", "hinf_norm: " + n.message);
        return py::make_tuple(n.value, n.peak_frequency);
      },
      py::arg("sys"), py::arg("tol") = 1e-10,
      "The H-inf norm (SLICOT AB13DD): (norm, peak frequency in rad/s); inf for an unstable "
      "system. Raises NumericalError when AB13DD fails.");
  m.def(
      "c2d",
      [](const py::object& sys, double dt, const std::string& method, double prewarp) {
        lti::C2dOptions o;
        o.method = lti::parse_c2d_method(method);
        o.prewarp_rad_s = prewarp;
        StateSpace s;
        if (py::isinstance<StateSpace>(sys)) {
          s = sys.cast<StateSpace>();
        } else if (py::isinstance<py::str>(sys)) {
          // The CLI's controller grammar (a controller file too), realized as discretize does.
          s = *study::parse_controller_spec(sys.cast<std::string>(), "--controller").law;
        } else {
          s = lti::balanced_realization(transfer_function_of(sys));
        }
        return lti::c2d(s, dt, o);
      },
      py::arg("sys"), py::arg("Ts"), py::arg("method") = "tustin", py::arg("prewarp") = 0.0,
      "Discretization in state space (hevctl discretize): method zoh, foh, tustin (default), "
      "matched or backward-euler; prewarp in rad/s (tustin only, 0: none). Ts in s. A "
      "TransferFunction is realized by balanced_realization first, as the CLI does. Raises "
      "ValueError for bad input, with the CLI's message.");
  m.def(
      "balanced_realization",
      [](const py::object& sys) {
        if (py::isinstance<StateSpace>(sys)) {
          return lti::balanced_realization(sys.cast<const StateSpace&>());
        }
        return lti::balanced_realization(transfer_function_of(sys));
      },
      py::arg("sys"), "A balanced realization (a StateSpace) of a stable system.");
  m.def(
      "routh_reduction",
      [](const py::object& sys, int order) {
        return lti::routh_table_reduction(transfer_function_of(sys), order).reduced;
      },
      py::arg("sys"), py::arg("order"),
      "Routh approximation (Krishnamurthy-Seshadri, hevctl reduce --method routh) to the "
      "given order: a TransferFunction.");
  m.def(
      "hutton_friedland_reduction",
      [](const py::object& sys, int order) {
        return lti::hutton_friedland_reduction(transfer_function_of(sys), order).reduced;
      },
      py::arg("sys"), py::arg("order"),
      "Hutton-Friedland Routh approximation to the given order: a TransferFunction.");
  m.def(
      "balred",
      [](const py::object& sys, int order) {
        return lti::balanced_truncation(state_space_of(sys), order);
      },
      py::arg("sys"), py::arg("order"),
      "Balanced truncation (SLICOT AB09AD) to the given order: a BalancedTruncation.");
  m.def(
      "hankel_singular_values",
      [](const py::object& sys) {
        return to_numpy(lti::hankel_singular_values(state_space_of(sys)));
      },
      py::arg("sys"), "Hankel singular values of a stable system, descending (float64).");
  m.def(
      "stable_gain_ranges",
      [](const py::object& sys) {
        const lti::StableGainRanges r = lti::stable_gain_ranges(transfer_function_of(sys));
        py::list intervals;
        for (const lti::GainInterval& i : r.intervals) intervals.append(py::make_tuple(i.lo, i.hi));
        return py::make_tuple(intervals, r.max_stable_gain);
      },
      py::arg("sys"),
      "The proportional gains K > 0 with K*G stable under unity negative feedback: "
      "([(lo, hi), ...], largest stable gain); hi is inf when unbounded.");
}

}  // namespace

void register_lti(py::module_& m) {
  register_transfer_function(m);
  register_state_space(m);
  register_results(m);
  register_functions(m);
}

}  // namespace hevctl::python
