#include "apps/servopneu/serve_handover.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "apps/servopneu/commands.hpp"

namespace servopneu::app {

void add_serve_listing(CLI::App& app) {
  app.add_subcommand("serve", "run the real-time twin with the PLC link (Modbus TCP/RTU)")
      ->allow_extras();
}

int hand_over_to_serve(int argc, char** argv) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) {
    std::cerr << "servopneu: error: serve: cannot find this program's folder (/proc/self/exe: "
              << ec.message() << ")\n";
    return kExitRunFailed;
  }
  std::string program = (self.parent_path() / "servopneu-serve").string();
  std::vector<std::string> all{program};
  all.insert(all.end(), argv + 1, argv + argc);  // "serve" and its arguments
  std::vector<char*> args;
  for (auto& arg : all) args.push_back(arg.data());
  args.push_back(nullptr);
  ::execv(program.c_str(), args.data());
  std::cerr << "servopneu: error: serve needs " << program << ": " << std::strerror(errno)
            << " (this build has no serve: it needs libmodbus and cpp-httplib; build the "
               "target servopneu-serve)\n";
  return kExitRunFailed;
}

}  // namespace servopneu::app
