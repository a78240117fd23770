// flsim: forward-looking sonar simulation and sonar-based AUV localization.
#include <tbb/global_control.h>

#include <iostream>
#include <memory>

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

  std::unique_ptr<tbb::global_control> limit;
  app.parse_complete_callback([&] {
    if (threads > 0)
      limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(threads));
  });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const flsim::Error& e) {
    std::cerr << "flsim: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "flsim: internal error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
