// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/cli/exit_codes.h"

#include <new>
#include <stdexcept>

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

int exit_code_for(const std::exception_ptr& error, std::ostream& err) {
  try {
    std::rethrow_exception(error);
  } catch (const NumericalFailure& e) {
    err << "hevctl: numerical failure: " << first_line(e.what()) << "\n";
    return kExitNumericalFailure;
  } catch (const report::OutputIoError& e) {
    // A full disk or a failing device: the command's work is lost, but the input was fine.
    err << "hevctl: I/O failure: " << first_line(e.what()) << "\n";
    return kExitNumericalFailure;
  } catch (const std::invalid_argument& e) {
    err << "hevctl: " << first_line(e.what()) << "\n";
    return kExitBadInput;
  } catch (const std::domain_error& e) {
    err << "hevctl: numerical failure: " << first_line(e.what()) << "\n";
    return kExitNumericalFailure;
  } catch (const std::logic_error& e) {
    // out_of_range, length_error, a failed precondition: hevctl's bug, not the user's input.
    err << "hevctl: internal error (please report it): " << first_line(e.what()) << "\n";
    return kExitInternalError;
  } catch (const std::bad_alloc&) {
    err << "hevctl: internal error (please report it): out of memory\n";
    return kExitInternalError;
  } catch (const std::exception& e) {
    // std::runtime_error and its kin: a computation that could not be completed.
    err << "hevctl: numerical failure: " << first_line(e.what()) << "\n";
    return kExitNumericalFailure;
  } catch (...) {
    err << "hevctl: internal error (please report it): an exception of unknown type\n";
    return kExitInternalError;
  }
}

bool is_numerical_outcome(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const NumericalFailure&) {
    return true;
  } catch (const report::OutputIoError&) {
    return false;
  } catch (const std::invalid_argument&) {
    return false;
  } catch (const std::domain_error&) {
    return true;
  } catch (const std::logic_error&) {
    return false;
  } catch (const std::bad_alloc&) {
    return false;
  } catch (const std::exception&) {
    return true;
  } catch (...) {
    return false;
  }
}

}  // namespace hevctl::cli
