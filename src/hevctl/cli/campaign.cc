// SPDX-License-Identifier: GPL-3.0-or-later
// `hevctl campaign slurm|parallel --shards N --out DIR [montecarlo options]`: prints a bash
// script that runs the N shards of a sharded Monte Carlo (`montecarlo --shard I/N`) on a batch
// engine and then their merge, leaving the unsharded run's files in DIR/merged/. One contract
// for both engines; see docs/campaigns.md.
#include "hevctl/study/campaign.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "hevctl/cli/commands.h"
#include "hevctl/cli/common_options.h"
#include "hevctl/core/name_table.h"
#include "hevctl/report/montecarlo_shard.h"
#include "hevctl/study/system_spec.h"

namespace hevctl::cli {

namespace {

// campaign's flags as typed; parse_campaign() checks them into a CampaignRequest.
struct CampaignOptions {
  std::string engine;
  std::string shards;
  std::string out;
  std::vector<std::string> sshlogin;  // parallel: --sshlogin, passed through
  std::string partition;              // slurm: --partition, passed through
  std::vector<std::string> montecarlo;
};

enum class Engine { kSlurm, kParallel };
constexpr core::NameTable<Engine, 2> kEngineNames = {{
    {Engine::kSlurm, "slurm"},
    {Engine::kParallel, "parallel"},
}};

struct CampaignRequest {
  Engine engine = Engine::kParallel;
  std::size_t shards = 1;
  std::string out;                         // absolute, normalized
  const CampaignOptions* flags = nullptr;  // the pass-through texts, as given
};

bool has_control_character(const std::string& s) {
  return std::any_of(s.begin(), s.end(),
                     [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; });
}

// `s` as one bash word: in single quotes, or, when it holds a control character (only the
// binary's own path can: arguments with one are refused), as $'...' with every byte that is
// not printable ASCII escaped, so that no newline ever reaches the script's text.
std::string quoted(const std::string& s) {
  if (!has_control_character(s)) {
    std::string q = "'";
    for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  }
  std::string q = "$'";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u >= 0x7f || c == '\'' || c == '\\') {
      constexpr const char* kHex = "0123456789abcdef";
      q += std::string("\\x") + kHex[u >> 4] + kHex[u & 15];
    } else {
      q += c;
    }
  }
  return q + "'";
}

// Throws std::invalid_argument naming the option unless `value` is free of control
// characters (a newline in a generated script's comment or command would run as a command).
void check_printable(const std::string& what, const std::string& value) {
  if (has_control_character(value)) {
    throw std::invalid_argument("campaign: " + what + " " + quoted(report::clipped(value)) +
                                " holds a control character (a newline, a tab, ...): refused, "
                                "it would break out of the script's quoting");
  }
}

std::string joined(const std::vector<std::string>& words) {
  std::string s;
  for (const std::string& w : words) s += (s.empty() ? "" : " ") + quoted(w);
  return s;
}

// The binary that prints the script, so that the script runs the same hevctl.
std::string this_binary() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("hevctl") : self.string();
}

// Refuses the montecarlo options the campaign sets itself, then checks the rest as montecarlo
// checks them for every shard, before it starts (check_montecarlo_shards: the same code; bad
// input is exit 2 with montecarlo's message).
void check_montecarlo_options(const std::vector<std::string>& args, std::size_t shards,
                              const std::string& out) {
  for (const std::string& a : args) {
    check_printable("montecarlo option", a);
    for (const char* own : {"--shard", "--out", "--json", "--worst-case", "--threads"}) {
      if (a == own || a.rfind(std::string(own) + "=", 0) == 0) {
        throw std::invalid_argument(
            "campaign: " + std::string(own) +
            " is the campaign's own (each shard writes DIR/shards/ with --threads 1 on GNU "
            "parallel, SLURM_CPUS_PER_TASK on Slurm; the merge DIR/merged/); leave it out");
      }
    }
  }
  check_montecarlo_shards(args, shards, (std::filesystem::path(out) / "shards").string());
}

CampaignRequest parse_campaign(const CampaignOptions& o) {
  check_printable("--shards", o.shards);
  check_printable("--out", o.out);
  check_printable("--partition", o.partition);
  for (const std::string& l : o.sshlogin) check_printable("--sshlogin", l);
  const std::optional<std::uint64_t> n = study::unsigned_number(o.shards);
  if (!n || *n == 0 || *n > study::kMaxShards) {
    throw std::invalid_argument("--shards '" + report::clipped(o.shards) +
                                "': expected 1 <= N <= " + std::to_string(study::kMaxShards));
  }
  if (o.out.empty()) throw std::invalid_argument("--out '': expected a campaign directory");
  CampaignRequest r;
  if (!core::is_name(kEngineNames, o.engine)) {
    throw std::invalid_argument("campaign '" + report::clipped(o.engine) +
                                "': expected slurm or parallel");
  }
  r.engine = core::parse_name(kEngineNames, o.engine, "engine");
  if (r.engine == Engine::kSlurm && !o.sshlogin.empty()) {
    throw std::invalid_argument("--sshlogin: GNU parallel's; Slurm places the shards itself");
  }
  if (r.engine == Engine::kParallel && !o.partition.empty()) {
    throw std::invalid_argument("--partition: Slurm's; GNU parallel has none");
  }
  r.shards = static_cast<std::size_t>(*n);
  r.out = std::filesystem::absolute(o.out).lexically_normal().string();
  r.flags = &o;
  check_montecarlo_options(o.montecarlo, r.shards, r.out);
  return r;
}

int run_campaign(const CampaignOptions& flags) {
  const CampaignRequest r = parse_campaign(flags);
  const CampaignOptions& o = *r.flags;
  const std::string& out = r.out;
  const std::string shards = std::to_string(r.shards);
  const std::string_view engine = core::name_of(kEngineNames, r.engine);
  std::ostream& s = std::cout;
  s << "#!/usr/bin/env bash\n"
    << "# hevctl campaign " << engine << ": the " << shards
    << " shards of one Monte Carlo, then their merge into $OUT/merged/ (the files of the "
       "unsharded\n"
    << "# `hevctl montecarlo ... --out`). Re-running it resumes: a shard whose file exists is "
       "not run\n"
    << "# again (shard files are written atomically, so an existing one is complete).\n"
    << "# Generated by: hevctl campaign " << engine << " --shards " << shards << " --out "
    << quoted(o.out) << (o.montecarlo.empty() ? "" : " ") << joined(o.montecarlo) << "\n"
    << "set -euo pipefail\n"
    << "HEVCTL=${HEVCTL:-" << quoted(this_binary()) << "}\n"
    << "OUT=" << quoted(out) << "\n"
    << "N=" << shards << "\n"
    << "ARGS=(" << joined(o.montecarlo) << ")\n"
    << "mkdir -p \"$OUT/shards\" \"$OUT/logs\"\n"
    << "# The merge reads the shard files from a list, not from its command line (which the\n"
    << "# kernel limits to a few thousand shard paths).\n"
    << "for ((i = 0; i < N; i++)); do printf '%s\\n' \"$OUT/shards/shard-$i-of-$N.json\"; done \\\n"
    << "  > \"$OUT/shards.list\"\n";
  if (r.engine == Engine::kParallel) {
    std::vector<std::string> logins;
    for (const std::string& l : o.sshlogin) {
      logins.push_back("--sshlogin");
      logins.push_back(l);
    }
    s << "# One job per shard on this machine's cores"
      << (o.sshlogin.empty() ? "" : " and the --sshlogin hosts (which see $OUT and $HEVCTL)")
      << "; a failed shard stops the campaign.\n"
      << "seq 0 $((N - 1)) | parallel --will-cite --halt now,fail=1 "
      << (logins.empty() ? "" : joined(logins) + " ") << "--joblog \"$OUT/logs/parallel.log\" \\\n"
      << "  \"test -f ${OUT@Q}/shards/shard-{}-of-$N.json || ${HEVCTL@Q} montecarlo "
         "${ARGS[*]@Q} --threads 1 --shard {}/$N --out ${OUT@Q}/shards > "
         "${OUT@Q}/logs/shard-{}.out\"\n"
      << "\"$HEVCTL\" merge --list \"$OUT/shards.list\" --out \"$OUT/merged\"\n";
  } else {
    s << "WAIT=()\n"
      << "if [[ \"${1:-}\" == --wait ]]; then WAIT=(--wait); fi\n"
      << "PARTITION=(" << (o.partition.empty() ? "" : joined({"--partition", o.partition})) << ")\n"
      << "# The shards as job arrays of at most the cluster's MaxArraySize tasks (the shard is\n"
      << "# SLURM_ARRAY_TASK_ID + the array's offset), the merge as a job that runs after every\n"
      << "# shard succeeded; with --wait the script returns when the merge ends.\n"
      << "MAX_ARRAY=$(scontrol show config 2> /dev/null | awk '$1 == \"MaxArraySize\" "
         "{ print $3 }' || true)\n"
      << "[[ \"$MAX_ARRAY\" =~ ^[0-9]+$ && \"$MAX_ARRAY\" -gt 1 ]] || MAX_ARRAY=1001\n"
      << "ARRAYS=()\n"
      << "for ((off = 0; off < N; off += MAX_ARRAY)); do\n"
      << "  size=$((N - off < MAX_ARRAY ? N - off : MAX_ARRAY))\n"
      << "  shard_cmd=\"I=\\$((SLURM_ARRAY_TASK_ID + $off)); test -f "
         "${OUT@Q}/shards/shard-\\$I-of-$N.json "
         "|| ${HEVCTL@Q} montecarlo ${ARGS[*]@Q} --threads \\${SLURM_CPUS_PER_TASK:-1} --shard "
         "\\$I/$N --out ${OUT@Q}/shards\"\n"
      << "  array=$(sbatch --parsable \"${PARTITION[@]}\" --job-name=hevctl-shards "
         "--array=0-$((size - 1)) \\\n"
      << "    --output=\"$OUT/logs/shards-from-$off-task-%a.out\" --wrap=\"$shard_cmd\")\n"
      << "  ARRAYS+=(\"${array%%;*}\")\n"
      << "done\n"
      << "merge_cmd=\"${HEVCTL@Q} merge --list ${OUT@Q}/shards.list --out ${OUT@Q}/merged\"\n"
      << "sbatch --parsable \"${WAIT[@]}\" \"${PARTITION[@]}\" --job-name=hevctl-merge "
         "--dependency=afterok:\"$(IFS=:; echo \"${ARRAYS[*]}\")\" \\\n"
      << "  --output=\"$OUT/logs/merge.out\" --wrap=\"$merge_cmd\"\n";
  }
  return kExitOk;
}

}  // namespace

void register_campaign(CLI::App& app, std::function<int()>& run) {
  const auto [cmd, options] = add_command<CampaignOptions>(
      app, run, "campaign",
      "Print a bash script that runs a sharded montecarlo on Slurm or GNU parallel and merges it",
      [](CampaignOptions& o, const CLI::App& c) {
        o.montecarlo = c.remaining();
        return run_campaign(o);
      });
  cmd.add_option("engine", options.engine, "slurm | parallel")->required();
  cmd.add_option("--shards", options.shards, "number of shards N")->required();
  cmd.add_option("--out", options.out, "campaign directory: shards/, logs/, merged/")->required();
  cmd.add_option("--sshlogin", options.sshlogin,
                 "parallel: GNU parallel's --sshlogin (repeatable), e.g. 4/host1,8/host2");
  cmd.add_option("--partition", options.partition, "slurm: the partition to submit to");
  cmd.allow_extras();
}

}  // namespace hevctl::cli
