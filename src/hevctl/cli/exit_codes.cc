// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/cli/exit_codes.h"

#include <new>
#include <stdexcept>
#include <string>
#include <utility>

#include "hevctl/cli/commands.h"
#include "hevctl/report/atomic_file.h"

namespace hevctl::cli {

std::string first_line(const char* what) {
  std::string s(what);
  const auto nl = s.find('\n');
  if (nl != std::string::npos) s.resize(nl);
  // A backstop for every error line (issue 28: a 100 MB header line made a 100 MB stderr
  // line): the readers quote at most core::kMaxQuotedChars of an input, so a message past
  // kMaxErrorLineBytes is a reader that does not; cut it at a UTF-8 character boundary.
  constexpr std::size_t kMaxErrorLineBytes = 1000;
  if (s.size() > kMaxErrorLineBytes) {
    const std::size_t total = s.size();
    std::size_t cut = kMaxErrorLineBytes;
    while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0U) == 0x80U) --cut;
    s.resize(cut);
    s += "... (" + std::to_string(total) + " bytes)";
  }
  return s;
}

namespace {

// What an error is (../shared/DESIGN.md, "Command-line contract"): the exit code, the words
// before its message, and whether it is a numerical outcome, by the one order of the catches.
struct ErrorKind {
  int code;
  const char* prefix;  // "" for bad input, whose line is its message
  bool numerical;
};
constexpr ErrorKind kNumerical{kExitNumericalFailure, "numerical failure: ", true};
constexpr ErrorKind kIoFailure{kExitNumericalFailure, "I/O failure: ", false};
constexpr ErrorKind kBadInput{kExitBadInput, "", false};
constexpr ErrorKind kInternal{kExitInternalError, "internal error (please report it): ", false};

// The kind of `error` and its message (the first line: first_line).
std::pair<ErrorKind, std::string> classify(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const NumericalFailure& e) {
    return {kNumerical, first_line(e.what())};
  } catch (const report::OutputIoError& e) {
    // A full disk or a failing device: the command's work is lost, but the input was fine.
    return {kIoFailure, first_line(e.what())};
  } catch (const std::invalid_argument& e) {
    return {kBadInput, first_line(e.what())};
  } catch (const std::domain_error& e) {
    return {kNumerical, first_line(e.what())};
  } catch (const std::logic_error& e) {
    // out_of_range, length_error, a failed precondition: hevctl's bug, not the user's input.
    return {kInternal, first_line(e.what())};
  } catch (const std::bad_alloc&) {
    return {kInternal, "out of memory"};
  } catch (const std::exception& e) {
    // std::runtime_error and its kin: a computation that could not be completed.
    return {kNumerical, first_line(e.what())};
  } catch (...) {
    return {kInternal, "an exception of unknown type"};
  }
}

}  // namespace

int exit_code_for(const std::exception_ptr& error, std::ostream& err) {
  const auto [kind, message] = classify(error);
  err << "hevctl: " << kind.prefix << message << "\n";
  return kind.code;
}

bool is_numerical_outcome(const std::exception_ptr& error) {
  return classify(error).first.numerical;
}

}  // namespace hevctl::cli
