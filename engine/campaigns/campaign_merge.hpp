#pragma once
// Merging a campaign's folders (shards) and summarising it (docs/campaigns.md): checks that every
// planned run is present exactly once with the same plan hash, then writes campaign.csv (one row
// per run, no wall-clock columns: the same bytes however the campaign was run), timings.csv (wall
// times), cells.csv (per-cell statistics) and report.md. The plots are drawn by the cli/ glue
// (pictures/campaign_plots.hpp) from the series computed here.

#include "engine/campaigns/campaign_collect.hpp"     // collect_campaign: the runs of every shard
#include "engine/campaigns/campaign_report.hpp"      // campaign.csv, cells.csv, timings.csv, report.md
#include "engine/campaigns/campaign_statistics.hpp"  // per-cell statistics, plot series, controllers
