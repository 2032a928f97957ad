// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The bounds every request is checked against before it starts (DESIGN.md: "every request is
// bounded before it starts"), in one place; docs/cli.md's "Limits" table lists them with the
// flag that lifts each where a user may really want more. Also the two helpers every input
// reader shares: an excerpt of offending input for an error line, and opening an input file
// with a directory, a missing file and a size limit refused by name.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

namespace hevctl::core {

/// Controller samples (and RK4 steps) one closed-loop run may take, t_final / h: 1e8 is the
/// longest run the scenario's own bounds allowed at the default h = 1 ms (t_final = 1e5 s:
/// 44 s and 1.75 GB peak RSS measured). Checked by study::PreparedScenario (simulate,
/// montecarlo --mode nonlinear, reproduce, Python); `--max-steps N` (TOML max-steps) lifts it.
inline constexpr double kMaxRunSteps = 1e8;
/// Rows of codegen's test vectors (one a sample over the paper's 20 s scenario): 200,001 is
/// T = 0.1 ms (about 10 MB of CSV); `codegen --max-samples N` lifts it.
inline constexpr double kMaxCodegenVectorSamples = 200'001;
/// Grid points of a drive-quality evaluation (the EPA tolerance grid, the finer of its two):
/// 1e7 is 27.7 hours of trace at 0.01 s (about 240 MB); `drive-quality --max-samples N`
/// lifts it.
inline constexpr double kMaxDriveQualitySamples = 1e7;
/// Data rows of a CSV profile, grade or trace file: 1e7 rows (160 MB of knots; 11.6 days at
/// 10 Hz, beyond what drive-quality's grid takes anyway). Not a flag: a longer trace is split.
inline constexpr std::size_t kMaxCsvRows = 10'000'000;
/// Bytes of one line of a CSV profile, grade or trace file: its lines hold two numbers.
inline constexpr std::size_t kMaxCsvLineBytes = 1024;
/// Bytes of a JSON or TOML input read whole (controller file, --params, --config): 64 MiB.
inline constexpr std::uintmax_t kMaxTextFileBytes = 64ULL << 20;
/// Nesting depth of a JSON controller file (it has 4: document, realization, matrix, row).
inline constexpr int kMaxJsonDepth = 16;
/// The smallest relative tolerance a scenario's adaptive integrators take: 1e-13, about 500
/// double-precision ulps (2.2e-16). Nearer the rounding of the states a tolerance cannot be
/// met: CVODE refuses it as too much accuracy (CV_TOO_MUCH_ACC) and an explicit RK's error
/// estimate is round-off. At 1e-13 the paper run finishes with dopri5, bs32 and cvode alike
/// (0.04, 0.10 and 0.67 s measured).
inline constexpr double kMinRtol = 1e-13;
/// Characters of offending input an error line quotes.
inline constexpr std::size_t kMaxQuotedChars = 100;

/// `text` as an error line quotes it: whole if it has at most kMaxQuotedChars characters,
/// else its first kMaxQuotedChars followed by "... (N bytes)". Control characters (a NUL, a
/// newline) are shown as '?', so that the quote stays on one line.
inline std::string excerpt(std::string_view text) {
  std::string out;
  const std::size_t shown = text.size() <= kMaxQuotedChars ? text.size() : kMaxQuotedChars;
  out.reserve(shown + 32);
  for (std::size_t i = 0; i < shown; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    out += c < 0x20 || c == 0x7f ? '?' : static_cast<char>(c);
  }
  if (shown < text.size()) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

/// Opens `path` for reading in binary mode. Throws std::invalid_argument "WHAT 'PATH': ..."
/// when it does not exist, is a directory or cannot be opened.
inline std::ifstream open_input_file(const std::filesystem::path& path, std::string_view what) {
  const std::string where = std::string(what) + " '" + excerpt(path.string()) + "': ";
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (st.type() == std::filesystem::file_type::not_found) {
    throw std::invalid_argument(where + "cannot open file: no such file");
  }
  if (st.type() == std::filesystem::file_type::directory) {
    throw std::invalid_argument(where + "is a directory, not a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(where + "cannot open file");
  return in;
}

/// The whole of `path` (open_input_file's checks), refused beyond `max_bytes` bytes (counted
/// as read, so that /dev/zero or a pipe is refused too). Throws std::invalid_argument.
inline std::string read_text_file(const std::filesystem::path& path, std::string_view what,
                                  std::uintmax_t max_bytes = kMaxTextFileBytes) {
  std::ifstream in = open_input_file(path, what);
  std::string text;
  char buffer[1 << 16];
  while (in) {
    in.read(buffer, sizeof buffer);
    const auto got = static_cast<std::size_t>(in.gcount());
    if (text.size() + got > max_bytes) {
      throw std::invalid_argument(std::string(what) + " '" + excerpt(path.string()) +
                                  "': larger than " + std::to_string(max_bytes) +
                                  " bytes (core::kMaxTextFileBytes); not an input hevctl reads");
    }
    text.append(buffer, got);
  }
  if (in.bad()) {
    throw std::invalid_argument(std::string(what) + " '" + excerpt(path.string()) +
                                "': cannot read the file");
  }
  return text;
}

}  // namespace hevctl::core
