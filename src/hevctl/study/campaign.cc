// SPDX-License-Identifier: GPL-3.0-or-later
#include "hevctl/study/campaign.h"

#include <cmath>
#include <iterator>
#include <stdexcept>
#include <utility>

namespace hevctl::study {

namespace {

const std::vector<std::string>& figure_names(MonteCarloMode mode) {
  static const std::vector<std::string> kLtiFigures = {"overshoot_pct",    "rise_time_s",
                                                       "settling_time_s",  "gain_margin_db",
                                                       "phase_margin_deg", "spectral_abscissa"};
  static const std::vector<std::string> kNonlinearFigures = {
      "iae", "ise", "rmsse_mps", "dr_pct", "ascr_pct", "trace_violations"};
  return mode == MonteCarloMode::kLti ? kLtiFigures : kNonlinearFigures;
}

}  // namespace

std::size_t samples_held(std::size_t samples, const std::optional<ShardIndex>& shard) {
  if (!shard) return samples;
  const auto [first, last] = shard_range(samples, shard->shard, shard->shards);
  return last - first;
}

void check_same_campaign(const ShardHeader& first, const std::string& first_source,
                         const ShardHeader& h, const std::string& source) {
  if (h.numerics != first.numerics) {
    throw std::invalid_argument(
        "merge: " + source + " and " + first_source +
        " were computed with different numerical libraries (their last digits differ): " +
        clipped_text(h.numerics, 200) + " against " + clipped_text(first.numerics, 200));
  }
  if (h.inputs != first.inputs) {
    std::string name;
    for (const auto& [k, v] : h.inputs) {
      const auto it = first.inputs.find(k);
      if (it == first.inputs.end() || it->second != v) name = k;
    }
    for (const auto& [k, v] : first.inputs) {
      if (h.inputs.find(k) == h.inputs.end()) name = k;
    }
    throw std::invalid_argument("merge: " + source + " belongs to another '" + clipped_text(name) +
                                "' (the file's contents differ) than " + first_source);
  }
  const char* what = h.digest != first.digest     ? "another command (options digest)"
                     : h.seed != first.seed       ? "another seed"
                     : h.samples != first.samples ? "another number of samples"
                     : h.shards != first.shards   ? "another number of shards"
                     : h.version != first.version ? "another hevctl version"
                                                  : nullptr;
  if (what != nullptr) {
    throw std::invalid_argument("merge: " + source + " belongs to " + what + " than " +
                                first_source);
  }
}

void Campaign::add(Shard shard) {
  if (!shards_.empty()) {
    check_same_campaign(shards_.front().header, shards_.front().source, shard.header, shard.source);
  }
  held_ += shard.header.last - shard.header.first;
  shards_.push_back(std::move(shard));
  if (held_ > max_samples_) {
    throw std::invalid_argument("merge: the shards hold more than --max-mc-samples " +
                                std::to_string(max_samples_) +
                                " samples (about 2 kB each): merge --streaming holds one "
                                "shard at a time, or raise --max-mc-samples");
  }
}

MergedSamples Campaign::merge(bool allow_missing) && {
  if (shards_.empty()) throw std::invalid_argument("merge: no shards");
  MergedSamples m;
  m.campaign = shards_.front().header;
  m.campaign_source = shards_.front().source;
  std::vector<Shard*> by_shard(m.campaign.shards, nullptr);
  for (Shard& s : shards_) {
    Shard*& slot = by_shard[s.header.shard];
    if (slot != nullptr) {
      throw std::invalid_argument("merge: shard " + std::to_string(s.header.shard) +
                                  " given twice: " + slot->source + " and " + s.source);
    }
    slot = &s;
  }
  std::string list;
  for (std::size_t i = 0; i < by_shard.size(); ++i) {
    if (by_shard[i] == nullptr) {
      if (m.missing_shards.size() < 20) list += (list.empty() ? "" : ", ") + std::to_string(i);
      m.missing_shards.push_back(i);
    } else {
      m.present_samples += by_shard[i]->header.last - by_shard[i]->header.first;
    }
  }
  const std::size_t missing = m.missing_shards.size();
  if (missing > 0) {
    if (missing > 20) list += " and " + std::to_string(missing - 20) + " more";
    if (!allow_missing) {
      throw std::invalid_argument("merge: shard" + std::string(missing > 1 ? "s " : " ") + list +
                                  " of " + std::to_string(m.campaign.shards) +
                                  " missing (--allow-missing merges the others)");
    }
    m.coverage = std::to_string(m.present_samples) + "/" + std::to_string(m.campaign.samples) +
                 " samples, " + std::to_string(m.campaign.shards - missing) + "/" +
                 std::to_string(m.campaign.shards) + " shards (missing: " + list + ")";
  }
  for (Shard* s : by_shard) {
    if (s == nullptr) continue;
    m.lti.insert(m.lti.end(), std::make_move_iterator(s->lti.begin()),
                 std::make_move_iterator(s->lti.end()));
    m.nonlinear.insert(m.nonlinear.end(), std::make_move_iterator(s->nonlinear.begin()),
                       std::make_move_iterator(s->nonlinear.end()));
    *s = Shard{};
  }
  shards_.clear();
  return m;
}

StreamingMerge::StreamingMerge(double alpha) : alpha_(alpha) {
  robust::QuantileSketch check(alpha);  // throws for alpha outside (0, 1)
}

void StreamingMerge::add(const Shard& shard) {
  const ShardHeader& h = shard.header;
  if (!first_) {
    first_ = h;
    first_source_ = shard.source;
    for (const std::string& n : figure_names(h.mode)) sketches_.emplace(n, alpha_);
  } else {
    check_same_campaign(*first_, first_source_, h, shard.source);
  }
  if (!seen_.insert(h.shard).second) {
    throw std::invalid_argument("merge: shard " + std::to_string(h.shard) + " given twice");
  }
  present_ += h.last - h.first;
  for (const LtiSample& s : shard.lti) {
    const LoopFigures& x = s.figures;
    sketches_.at("spectral_abscissa").add(x.spectral_abscissa);
    if (!x.stable) continue;
    ++good_;
    sketches_.at("overshoot_pct").add(x.overshoot_pct);
    sketches_.at("rise_time_s").add(x.rise_time_s);
    sketches_.at("settling_time_s").add(x.settling_time_s);
    sketches_.at("gain_margin_db").add(x.gain_margin_db);
    sketches_.at("phase_margin_deg").add(x.phase_margin_deg);
  }
  for (const NonlinearSample& s : shard.nonlinear) {
    if (!s.ok) continue;
    ++good_;
    sketches_.at("iae").add(s.iae);
    sketches_.at("ise").add(s.ise);
    if (!std::isnan(s.rmsse_mps)) {
      sketches_.at("rmsse_mps").add(s.rmsse_mps);
      sketches_.at("dr_pct").add(s.dr_pct);
      sketches_.at("ascr_pct").add(s.ascr_pct);
      sketches_.at("trace_violations").add(s.trace_violations);
    }
  }
}

StreamingMergeResult StreamingMerge::result(bool allow_missing) const {
  if (!first_) throw std::invalid_argument("merge: no shards");
  if (seen_.size() != first_->shards && !allow_missing) {
    throw std::invalid_argument("merge: " + std::to_string(first_->shards - seen_.size()) + " of " +
                                std::to_string(first_->shards) +
                                " shards missing (--allow-missing merges the others)");
  }
  StreamingMergeResult r;
  r.mode = first_->mode;
  r.samples = present_;
  r.of_samples = first_->samples;
  r.shards = seen_.size();
  r.of_shards = first_->shards;
  r.good = good_;
  r.alpha = alpha_;
  for (const auto& [name, sketch] : sketches_) r.figures.emplace(name, sketch.statistics());
  return r;
}

}  // namespace hevctl::study
