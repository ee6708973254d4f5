#include "cli/commands.hpp"
#include "engine/campaigns/campaign_plan.hpp"
#include "engine/controller_setup.hpp"
#include "engine/physics_run.hpp"
#include "worlds/scenario_fields.hpp"
#include "worlds/scenario_loader.hpp"

#include <iostream>
#include <memory>

namespace hybridnav::cli {

namespace {

struct ValidateOptions {
  std::vector<std::string> files;
  bool describe{false};
  bool schema_only{false};
  bool keys{false};
  bool summary_keys{false};
  bool plan_keys{false};
};

// The settings of one section that differ from its defaults, from its field table: "key = value unit".
template <class T>
void describe_changed(std::ostream& out, const char* section, const worlds::FieldTable<T>& table, const T& value) {
  const T defaults{};
  std::string line;
  for (const auto& f : table) {
    if (f.type == worlds::FieldType::Custom) continue;
    const std::string v = worlds::field_value_text(f, value);
    if (v == worlds::field_value_text(f, defaults)) continue;
    line += std::string(line.empty() ? "" : ", ") + std::string(f.key) + " = " + v +
            (f.unit.empty() ? "" : " " + std::string(f.unit));
  }
  if (!line.empty()) out << "  " << section << ": " << line << "\n";
}

void describe_scenario(const worlds::Scenario& s, std::ostream& out) {
  const controller::VariableSet xy = controller::VariableSet::planar();
  out << "  " << (s.description.empty() ? s.name : s.description) << "\n";
  out << "  robots (pose of the point P: x m, y m, theta rad; collision radius; look-ahead L):\n";
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const auto& r = s.robots[i];
    out << "    " << i + 1 << ": (" << r.initial.x_m << ", " << r.initial.y_m << ", " << r.initial.theta_rad
        << ")  r = " << r.collision_radius_m << " m  L = " << r.lookahead_m << " m\n";
  }
  for (const auto& p : s.patrol) {
    out << "  patrol, robots";
    for (auto i : p.robots) out << " " << i + 1;
    out << ":";
    for (const auto& q : p.polynomials) out << "  " << q.polynomial.to_string(xy) << " = 0";
    out << "\n";
  }
  const auto agents = controller::VariableSet::agents(s.robots.size());
  for (const auto& q : s.formation) out << "  formation: " << q.polynomial.to_string(agents) << " = 0\n";
  for (const auto& o : s.obstacles) {
    out << "  obstacle " << o.name << ": " << o.boundary.polynomial.to_string(xy) << " = 0\n";
  }
  for (std::size_t k = 0; k < s.segments.size(); ++k) {
    const auto& w = s.segments[k];
    out << "  segment " << k + 1 << ": (" << w.x0_m << ", " << w.y0_m << ") to (" << w.x1_m << ", " << w.y1_m << ")\n";
  }
  const auto& c = s.controller;
  if (c.type == controller::ControllerType::External) {
    out << "  controller: external (the robots are commanded from Python; the built-in command is standstill)\n";
  } else {
    out << "  controller: mu = " << c.hybrid.mu << ", gamma1 in [" << c.hybrid.gamma1.min << ", " << c.hybrid.gamma1.max
        << "], gamma2 in [" << c.hybrid.gamma2.min << ", " << c.hybrid.gamma2.max << "], k(0) = ("
        << c.hybrid.gamma1.initial << ", " << c.hybrid.gamma2.initial;
    for (const auto& chi : c.hybrid.chi) out << ", " << chi.initial;
    out << ")" << (c.explicit_design ? ", explicit f_b, g, Lambda" : ", closed-form design") << "\n";
    if (c.type == controller::ControllerType::Hybrid) {
      out << "  tuning: "
          << (c.tuning == worlds::Tuning::Auto
                  ? (c.tuning_defaulted
                         ? "auto (the default: the file writes none of controller.tuning, gamma1, gamma2, "
                           "chi, chi_mode, b_min, mu, explicit; the values above are replaced by the "
                           "scales of the scenario, and kinematic.limit_speed is on unless written)"
                         : "auto (controller.tuning: auto)")
                  : "manual (the values written and the defaults)")
          << "\n";
    }
  }
  out << "  settings other than the defaults (docs/scenarios.md):\n";
  describe_changed(out, "arena", worlds::arena_fields(), s.arena);
  describe_changed(out, "controller", worlds::controller_fields(), s.controller);
  describe_changed(out, "timing", worlds::timing_fields(), s.timing);
  describe_changed(out, "kinematic", worlds::kinematic_fields(), s.kinematic);
  describe_changed(out, "noise", worlds::noise_fields(), s.noise);
  describe_changed(out, "estimation", worlds::estimation_fields(), s.estimation);
  describe_changed(out, "ground", worlds::ground_fields(), s.ground);
  describe_changed(out, "snapshots", worlds::snapshot_fields(), s.snapshots);
  describe_changed(out, "metrics", worlds::metrics_fields(), s.metrics);
}

}  // namespace

CommandRunner add_validate_command(CLI::App& app) {
  auto opts = std::make_shared<ValidateOptions>();
  CLI::App* cmd =
      app.add_subcommand("validate",
                         "Check scenario files strictly (unknown, missing, mistyped, duplicate or out-of-range keys,\n"
                         "polynomial syntax), then build each controller (Algorithm 1, the exact identity checks,\n"
                         "feasibility) and check its physics world. Exits 0 when every file is valid, 2 otherwise,\n"
                         "printing every error as file:line:col: error: key.path: message.");
  cmd->add_option("FILE", opts->files, "scenario files (YAML, schema version 1)");
  cmd->add_flag("--describe", opts->describe,
                "also describe each valid scenario: robots, targets, obstacles and every setting that differs from "
                "its default");
  cmd->add_flag("--keys", opts->keys, "print the key tables of every section (docs/scenarios.md) and exit");
  cmd->add_flag("--summary-keys", opts->summary_keys,
                "print the key tables of summary.json (docs/outputs.md) and exit");
  cmd->add_flag("--plan-keys", opts->plan_keys,
                "print the key tables of a campaign's plan.json (docs/campaigns.md) and exit");
  cmd->add_flag("--schema-only", opts->schema_only, "check the files only, without building the controllers");
  return [opts]() {
    if (opts->keys) {
      for (const auto& section : worlds::schema_markdown()) {
        std::cout << "### " << section.heading << "\n\n" << section.markdown << "\n";
      }
      return static_cast<int>(kOk);
    }
    if (opts->summary_keys || opts->plan_keys) {
      std::vector<engine::JsonKeyDoc> tables;
      if (opts->summary_keys) tables = engine::summary_key_docs();
      if (opts->plan_keys) {
        for (auto& t : engine::plan_key_docs()) tables.push_back(std::move(t));
      }
      for (const auto& table : tables) std::cout << "### " << table.heading << "\n\n" << table.markdown << "\n";
      return static_cast<int>(kOk);
    }
    if (opts->files.empty()) {
      std::cerr << "hybridnav validate: FILE is required (or --keys, --summary-keys, --plan-keys)\n";
      return static_cast<int>(kInvalidInput);
    }
    int status = kOk;
    for (const auto& file : opts->files) {
      try {
        const worlds::Scenario s = worlds::load_scenario_file(file);
        for (const auto& w : s.load_warnings) std::cerr << w << "\n";
        if (!opts->schema_only) {
          const engine::ControllerSetup setup = engine::build_controller(s);
          for (const auto& w : setup.feasibility.warnings) std::cerr << file << ": warning: " << w << "\n";
          robots::validate_config(engine::physics_config(s));
        }
        std::cout << file << ": ok (" << s.robots.size() << " robots, " << worlds::target_polynomial_count(s)
                  << " target polynomials, " << s.obstacles.size() << " obstacles)\n";
        if (opts->describe) describe_scenario(s, std::cout);
      } catch (const worlds::ScenarioError& e) {
        std::cerr << e.what() << "\n";
        status = kInvalidInput;
      } catch (const std::invalid_argument& e) {
        std::cerr << file << ": error: physics: " << e.what() << "\n";
        status = kInvalidInput;
      }
    }
    return status;
  };
}

}  // namespace hybridnav::cli
