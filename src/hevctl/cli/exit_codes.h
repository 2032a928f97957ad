// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <exception>
#include <ostream>
#include <string>

namespace hevctl::cli {

/// The first line of an error message: the contract is one error line (a parser's caret line
/// is cut).
std::string first_line(const char* what);

/// The exit code for a command that ended with `error`, after printing its one line on `err`
/// (../shared/DESIGN.md, "Command-line contract"; docs/cli.md):
///  - 1, "hevctl: numerical failure: ...": NumericalFailure, std::domain_error, and the other
///    std::exception kinds (runtime_error: a computation that could not be completed);
///  - 1, "hevctl: I/O failure: cannot write 'FILE': ...": report::OutputIoError (a full disk,
///    a quota, an I/O error: the output could not be stored);
///  - 2, "hevctl: ...": std::invalid_argument (bad input: a value, a file, --out);
///  - 3, "hevctl: internal error (please report it): ...": a bug in hevctl, i.e. any other
///    std::logic_error (out_of_range, length_error, ...), std::bad_alloc, or an exception that
///    is not a std::exception.
int exit_code_for(const std::exception_ptr& error, std::ostream& err);

/// Whether `error` is a numerical outcome (exit 1, "numerical failure": NumericalFailure,
/// std::domain_error, std::runtime_error and kin), as opposed to bad input, a bug, or an I/O
/// failure (report::OutputIoError). main keeps the outputs a command wrote whole before such an
/// outcome (report::outputs_intact) and discards them after anything else.
bool is_numerical_outcome(const std::exception_ptr& error);

}  // namespace hevctl::cli
