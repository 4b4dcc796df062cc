#pragma once
// `servopneu serve ...` runs the program servopneu-serve beside this one (apps/servopneu/
// serve/main.cpp): the Modbus, HTTP and TLS libraries stay out of every other command's
// start-up.
#include <CLI/CLI.hpp>

namespace servopneu::app {

// Lists "serve" among the commands (help, the unknown-command message); the command itself
// never parses here: main hands argv over with hand_over_to_serve first.
void add_serve_listing(CLI::App& app);

// Replaces this process by servopneu-serve with argv[2..]; returns only if that fails (the
// exit code, the reason said on stderr).
int hand_over_to_serve(int argc, char** argv);

}  // namespace servopneu::app
