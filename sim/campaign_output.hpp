#pragma once
// What `servopneu campaign` writes: campaign.csv (one row per twin: its parameters, every
// identified value beside the truth and the relative error, the fault cases, the law's
// passes), campaign.json (the summary against the goals, then every twin in full)
// and campaign.md (the tables a reader looks at first).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/campaign.hpp"

namespace servopneu::sim {

// An identified figure of identified.json's "figures": its name in the table and where it is.
struct CampaignFigure {
  const char* name;
  const char* key;  // in figures
  int point;        // index into figures.natural_frequency, -1 otherwise
  bool pressures_only;
};
const std::vector<CampaignFigure>& campaign_figures();

// The accuracy goals: a twin meets one when every listed figure is within the limit.
enum class GoalTwins { all, with_pressures, without_pressures };
struct CampaignGoal {
  const char* label;
  std::vector<const char*> figures;
  double limit;  // relative
  GoalTwins twins;
};
const std::vector<CampaignGoal>& campaign_goals();

const std::vector<std::string>& campaign_columns();
std::string campaign_csv(const CampaignResult& result);
nlohmann::json campaign_summary(const CampaignResult& result);
std::string campaign_markdown(const CampaignResult& result, const nlohmann::json& summary);
// Writes dir/campaign.csv, dir/campaign.json and dir/campaign.md atomically.
void write_campaign(const std::string& dir, const CampaignResult& result);

}  // namespace servopneu::sim
