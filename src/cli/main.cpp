// flsim: forward-looking sonar simulation and sonar-based AUV localization.
#include <tbb/global_control.h>

#include <algorithm>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "flsim/util/error.h"

int main(int argc, char** argv) {
  CLI::App app{"flsim " FLSIM_VERSION ": forward-looking sonar simulator and localization toolkit"};
  app.require_subcommand(1);
  int threads = 0;
  app.add_option("--threads", threads, "worker threads (0 = all cores); results do not depend on it")
      ->check(CLI::Range(0, 1024));
  app.set_version_flag("--version", FLSIM_VERSION);
  flsim::cli::addRegisteredCommands(app);
  flsim::cli::rejectEmptyValues(app);

  std::unique_ptr<tbb::global_control> limit;
  app.parse_complete_callback([&] {
    if (threads > 0)
      limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(threads));
  });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);  // --help, --version
    // A bad flag is bad input like any other: one line, exit code 2.
    std::string line = e.what();
    std::replace(line.begin(), line.end(), '\n', ' ');
    std::string command = "flsim";
    for (std::vector<CLI::App*> subs = app.get_subcommands(); !subs.empty(); subs = subs.front()->get_subcommands())
      command += " " + subs.front()->get_name();
    std::cerr << "flsim: error: " << line << " (" << command << " --help lists the options)\n";
    return 2;
  } catch (const flsim::Error& e) {
    std::cerr << "flsim: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "flsim: internal error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
