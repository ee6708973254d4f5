# engine/campaigns/: sweeps of many runs (plan, parallel runner and shards, merge into tables).
add_library(hybridnav_campaigns STATIC campaign_plan.cpp campaign_runner.cpp campaign_collect.cpp campaign_statistics.cpp
  campaign_report.cpp)
target_link_libraries(hybridnav_campaigns PUBLIC hybridnav_engine hybridnav_options)
