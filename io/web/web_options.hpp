#pragma once
// Where the operating window listens and what it serves.
#include <cstdint>
#include <string>

namespace servopneu::io::web {

struct WebOptions {
  std::string address = "127.0.0.1";  // loopback by default: the page can move the axis
  std::uint16_t port = 8080;
  std::string static_dir;  // the built page (web/dist); empty: the API only
  std::string report_dir;  // served under /report/ when set
  // Stream batches per second (server-sent events); 25 Hz keeps plots smooth (>= 20 Hz).
  unsigned batch_rate_hz = 25;
  // Samples kept for /api/record and for pages that fall behind: 60 s of 2 ms ticks.
  std::size_t history_samples = 30'000;
};

// web/dist of the source tree this binary was built from (scripts/build-web.sh makes it).
const char* default_static_dir();

}  // namespace servopneu::io::web
