// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/plant/linearize.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "hevctl/plant/paper_models.h"

namespace hevctl::plant {
namespace {

constexpr double kLinmodDelta = 1e-5;
constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;

std::string printf_text(const char* spec, double x) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, spec, x);
  return buffer;
}

// A subsystem as a function of its own states and single input, over the full model.
struct Channel {
  int first_state;  // index of its first state in HevModel::State
  int nstates;
  int output;  // index of the output state within the subsystem
};

Channel channel(Subsystem subsystem) {
  switch (subsystem) {
    case Subsystem::kThrottle:
      return {HevModel::kCurrent, ThrottleModel::kStateSize, ThrottleModel::kAngle};
    case Subsystem::kVehicle:
      return {HevModel::kSpeed, VehicleModel::kStateSize, VehicleModel::kSpeed};
    case Subsystem::kPlant:
      break;
  }
  return {0, HevModel::kStateSize, HevModel::kSpeed};
}

// f(x_sub, u) of a subsystem: the full model's derivative rows of the subsystem's states, with
// the other states held at the point and the input substituted.
class SubsystemFunction {
 public:
  SubsystemFunction(const HevModel& model, Subsystem subsystem, const OperatingPoint& point)
      : model_(model), subsystem_(subsystem), point_(point), channel_(channel(subsystem)) {}

  int nstates() const { return channel_.nstates; }

  double input() const {
    return subsystem_ == Subsystem::kVehicle ? point_.x[HevModel::kAngle] : point_.u.e_a;
  }
  double state(int i) const { return point_.x[channel_.first_state + i]; }

  void operator()(const double* xs, double u, double* dx) const {
    HevModel::State x = point_.x;
    for (int i = 0; i < channel_.nstates; ++i) x[channel_.first_state + i] = xs[i];
    HevInput in = point_.u;
    if (subsystem_ == Subsystem::kVehicle) {
      x[HevModel::kAngle] = u;
    } else {
      in.e_a = u;
    }
    HevModel::State full;
    model_.derivatives(x, in, full);
    for (int i = 0; i < channel_.nstates; ++i) dx[i] = full[channel_.first_state + i];
  }

 private:
  const HevModel& model_;
  Subsystem subsystem_;
  const OperatingPoint& point_;
  Channel channel_;
};

// Columns of [A B] by differences: forward (one-sided) or central.
void difference_jacobian(const SubsystemFunction& f, bool central, Eigen::MatrixXd& a,
                         Eigen::MatrixXd& b) {
  const int n = f.nstates();
  a.resize(n, n);
  b.resize(n, 1);
  std::array<double, HevModel::kStateSize> x0{}, xp{}, xm{}, f0{}, fp{}, fm{};
  for (int i = 0; i < n; ++i) x0[i] = f.state(i);
  const double u0 = f.input();
  f(x0.data(), u0, f0.data());
  const double central_scale = std::cbrt(std::numeric_limits<double>::epsilon());
  // Column j < n perturbs state j; column n perturbs the input.
  for (int j = 0; j <= n; ++j) {
    const double value = j < n ? x0[j] : u0;
    const double h = (central ? central_scale : kLinmodDelta) * (1.0 + std::abs(value));
    xp = x0;
    xm = x0;
    double up = u0, um = u0;
    if (j < n) {
      xp[j] = value + h;
      xm[j] = value - h;
    } else {
      up = value + h;
      um = value - h;
    }
    f(xp.data(), up, fp.data());
    // The step actually taken, as represented in floating point.
    const double hp = (j < n ? xp[j] : up) - value;
    if (central) {
      f(xm.data(), um, fm.data());
      const double span = hp + (value - (j < n ? xm[j] : um));
      for (int i = 0; i < n; ++i) {
        const double d = (fp[i] - fm[i]) / span;
        (j < n ? a(i, j) : b(i, 0)) = d;
      }
    } else {
      for (int i = 0; i < n; ++i) {
        const double d = (fp[i] - f0[i]) / hp;
        (j < n ? a(i, j) : b(i, 0)) = d;
      }
    }
  }
}

void exact_jacobian(const HevModel& model, Subsystem subsystem, const OperatingPoint& point,
                    Eigen::MatrixXd& a, Eigen::MatrixXd& b) {
  const HevModel::Jacobian jac = model.jacobian(point.x, point.u);
  const Channel ch = channel(subsystem);
  a = jac.a.block(ch.first_state, ch.first_state, ch.nstates, ch.nstates);
  if (subsystem == Subsystem::kVehicle) {
    b = jac.a.block(ch.first_state, HevModel::kAngle, ch.nstates, 1);
  } else {
    b = jac.b.block(ch.first_state, HevModel::kVoltageInput, ch.nstates, 1);
  }
  if (!a.allFinite() || !b.allFinite()) {
    throw std::invalid_argument(
        "linearize: the exact Jacobian of the " + to_string(subsystem) +
        " does not exist at theta = " + printf_text("%.10g", point.x[HevModel::kAngle]) +
        " rad (dF_e1/dtheta = gamma/(2 sqrt(theta)) is infinite at theta = 0); use method "
        "'linmod' (as the paper's eq 27) or a point with theta > 0");
  }
}

}  // namespace

std::string to_string(Subsystem subsystem) {
  return std::string(core::name_of(kSubsystemNames, subsystem));
}

Subsystem subsystem_from_string(std::string_view name) {
  return core::parse_name(kSubsystemNames, name, "subsystem");
}

std::string to_string(LinearizationMethod method) {
  return std::string(core::name_of(kLinearizationMethodNames, method));
}

LinearizationMethod linearization_method_from_string(std::string_view name) {
  return core::parse_name(kLinearizationMethodNames, name, "linearization method");
}

OperatingPoint origin_point() { return {}; }

OperatingPoint trim_point(const TrimResult& trim) {
  if (!trim.feasible()) throw std::invalid_argument("trim_point: " + trim.message);
  OperatingPoint point;
  point.x = trim.state;
  point.u = trim.input;
  point.label = "trim: V = " + printf_text("%.6g", trim.speed) +
                " m/s, grade = " + printf_text("%.6g", trim.grade / kRadiansPerDegree) + " deg";
  return point;
}

Linearization linearize(const HevModel& model, Subsystem subsystem, const OperatingPoint& point,
                        LinearizationMethod method) {
  for (int i = 0; i < HevModel::kStateSize; ++i) {
    if (!std::isfinite(point.x[i])) {
      throw std::invalid_argument("linearize: state " + HevModel::state_names()[i] + " = " +
                                  printf_text("%.10g", point.x[i]) + " is not finite");
    }
  }
  if (!std::isfinite(point.u.e_a) || !std::isfinite(point.u.beta)) {
    throw std::invalid_argument("linearize: inputs e_a = " + printf_text("%.10g", point.u.e_a) +
                                " V, beta = " + printf_text("%.10g", point.u.beta) +
                                " rad must be finite");
  }
  Eigen::MatrixXd a, b;
  if (method == LinearizationMethod::kExact) {
    exact_jacobian(model, subsystem, point, a, b);
  } else {
    const SubsystemFunction f(model, subsystem, point);
    difference_jacobian(f, method == LinearizationMethod::kCentral, a, b);
  }
  const Channel ch = channel(subsystem);
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(1, ch.nstates);
  c(0, ch.output) = 1.0;
  Linearization lin;
  lin.subsystem = subsystem;
  lin.method = method;
  lin.point = point;
  lin.ss = lti::StateSpace(a, b, c, Eigen::MatrixXd::Zero(1, 1));
  lin.tf = lti::tf(lin.ss);
  for (int i = 0; i < ch.nstates; ++i) {
    lin.state_names.push_back(HevModel::state_names()[ch.first_state + i]);
  }
  lin.input_name = subsystem == Subsystem::kVehicle ? "theta [rad]" : "e_a [V]";
  lin.output_name = subsystem == Subsystem::kThrottle ? "theta [rad]" : "V [m/s]";
  return lin;
}

lti::TransferFunction paper_vehicle_transfer_function(const Parameters& p,
                                                      const VehicleOptions& options) {
  HevOptions hev;
  hev.vehicle = options;
  return linmod(HevModel(p, hev), Subsystem::kVehicle, origin_point()).tf;
}

lti::TransferFunction paper_plant_transfer_function(const Parameters& p, const LumpedMechanics& jb,
                                                    const VehicleOptions& options) {
  return etcs_transfer_function(p, jb) * paper_vehicle_transfer_function(p, options);
}

lti::TransferFunction paper_plant_transfer_function(TableColumn column) {
  return paper_plant_transfer_function(table1_parameters(column), printed_lumped_mechanics(column));
}

}  // namespace hevctl::plant
