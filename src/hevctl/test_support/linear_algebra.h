// SPDX-License-Identifier: GPL-3.0-or-later
// Dense decompositions that tests use as independent references (the largest singular value of
// a frequency response, the eigenvalues of a random matrix). Eigen's JacobiSVD and EigenSolver
// instantiated in a test's own translation unit cost about 6 s of compilation each at the
// tests' -O0 and run a 60,000-point frequency grid 20 times slower under ASan; here they are
// compiled once, optimized (CMakeLists.txt).
#pragma once

#include <Eigen/Dense>

namespace hevctl::test_support {

/// σ̄(m), the largest singular value (Eigen::JacobiSVD, two-sided Jacobi: accurate to the
/// last digits also for ill-conditioned m); 0 for an empty matrix.
double largest_singular_value(const Eigen::MatrixXcd& m);

/// The eigenvalues of a square real matrix (Eigen::EigenSolver, no eigenvectors), in Eigen's
/// order.
Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& a);

}  // namespace hevctl::test_support
