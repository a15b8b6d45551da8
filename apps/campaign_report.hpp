#pragma once
// The campaign's report: OUT/summary.csv (one line per run, from its /analysis record) and
// OUT/summary.md (what ran, then the seed-averaged table of apps/figures/campaign_table.py), and
// the figures (apps/figures/make_all.py).
#include <string>
#include <vector>

#include "campaign.hpp"
#include "process_pool.hpp"

namespace rods {

// "1h02m03s", "4m05s" or "6.0s".
std::string clockTime(double seconds);

// summary.csv, summary.md and the figures of every analysed run (this time's and earlier ones');
// `campaign_wall` is NAN where the runs were not this process's children (a Slurm array). Returns
// the runs summarised; an unreadable analysis is added to `failed`, the exit code of the table
// (apps/figures/campaign_table.py) or figure (make_all.py) script that failed put in `figures`.
std::size_t writeSummary(const CampaignSpec& c, const std::vector<PlannedRun>& plan, double campaign_wall,
                         const SignalScope& signals, int& stop_signal, std::vector<std::string>& failed,
                         int& figures);

}  // namespace rods
