#include "io/web/request_guard.hpp"

#include <algorithm>
#include <cctype>

namespace servopneu::io::web {
namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

// The connection's own address as a Host name: IPv6 literals are bracketed.
std::string address_as_host(std::string_view local_addr) {
  if (local_addr.find(':') != std::string_view::npos) {
    return "[" + lower(local_addr) + "]";
  }
  return std::string(local_addr);
}

}  // namespace

bool host_is_this_server(std::string_view host, std::string_view local_addr, std::uint16_t port) {
  const std::string h = lower(host);
  const std::string suffix = ":" + std::to_string(port);
  std::string names[] = {"localhost", "127.0.0.1", "[::1]", address_as_host(local_addr)};
  for (const std::string& name : names) {
    if (name.empty() || name == "[]") continue;
    if (h == name + suffix) return true;
    if (port == 80 && h == name) return true;  // the default port may be left out
  }
  return false;
}

std::optional<Refusal> refuse_request(const RequestHeaders& r, std::uint16_t port) {
  if (!host_is_this_server(r.host, r.local_addr, port)) {
    const std::string p = std::to_string(port);
    return Refusal{403, "refused: Host '" + std::string(r.host) +
                            "' is not this server (use http://localhost:" + p +
                            " or http://127.0.0.1:" + p + ")"};
  }
  if (!r.origin.empty() && lower(r.origin) != "http://" + lower(r.host)) {
    return Refusal{403, "refused: cross-origin request from '" + std::string(r.origin) + "'"};
  }
  const bool write =
      r.method == "POST" || r.method == "PUT" || r.method == "DELETE" || r.method == "PATCH";
  if (write && lower(r.content_type).rfind("application/json", 0) != 0) {
    return Refusal{403, "refused: the body must be application/json"};
  }
  return std::nullopt;
}

}  // namespace servopneu::io::web
