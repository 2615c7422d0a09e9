// The `frlio` command line: one executable, one subcommand per job (see README "CLI reference").
#include <cstdio>
#include <exception>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"fr-lio: flight-ready LiDAR-inertial odometry"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "frlio 0.1.0");
  frlio::apps::CommandStatus status;
#ifdef FRLIO_HAS_BAG_CMD
  frlio::apps::add_bag_commands(app, status);
#endif
#ifdef FRLIO_HAS_SIM_CMD
  frlio::apps::add_sim_command(app, status);
#endif
#ifdef FRLIO_HAS_EVAL_CMD
  frlio::apps::add_eval_command(app, status);
#endif
#ifdef FRLIO_HAS_REPLAY_CMD
  frlio::apps::add_replay_command(app, status);
#endif
#ifdef FRLIO_HAS_DDS_CMD
  frlio::apps::add_dds_commands(app, status);
#endif
#ifdef FRLIO_HAS_RUN_CMD
  frlio::apps::add_run_command(app, status);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "frlio: error: %s\n", e.what());
    return 1;
  }
  return status.exit_code;
}
