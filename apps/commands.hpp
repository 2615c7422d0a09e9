// Subcommand registration for the single `frlio` executable; each cmd_*.cpp adds one family.
#pragma once

#include <CLI/CLI.hpp>

namespace frlio::apps {

/// Exit status a subcommand's callback reports back to main().
struct CommandStatus {
  int exit_code = 0;
};

void add_bag_commands(CLI::App& app, CommandStatus& status);    // cmd_bag.cpp
void add_sim_command(CLI::App& app, CommandStatus& status);     // cmd_sim.cpp
void add_eval_command(CLI::App& app, CommandStatus& status);    // cmd_eval.cpp
void add_replay_command(CLI::App& app, CommandStatus& status);  // cmd_replay.cpp
void add_dds_commands(CLI::App& app, CommandStatus& status);    // cmd_dds.cpp (play, topic)
void add_run_command(CLI::App& app, CommandStatus& status);     // cmd_run.cpp (the live node)

}  // namespace frlio::apps
