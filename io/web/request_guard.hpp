#pragma once
// Who may talk to the operating window. It listens on the loopback and can move the axis,
// so two kinds of page on another site must be kept out:
//   - DNS rebinding: the other site's name re-resolves to 127.0.0.1, and its page then
//     reads and commands this server as "same origin". The browser still sends the other
//     site's name as Host, so every request (reads too) must name this server itself:
//     localhost, 127.0.0.1, [::1] or the address the connection came in on, with the port.
//   - Cross-site writes: a page on another origin may POST a "simple" request without a
//     preflight. A write must be JSON (which forces a CORS preflight, never granted here)
//     and, when the browser names its origin, come from this server's own origin.
// The check runs on the headers alone, before the body is read.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace servopneu::io::web {

struct RequestHeaders {
  std::string_view method;
  std::string_view host;          // Host header
  std::string_view origin;        // Origin header, empty when the browser sent none
  std::string_view content_type;  // Content-Type header
  std::string_view local_addr;    // the address the connection came in on (IPv4 or IPv6)
};

struct Refusal {
  int status = 403;
  std::string message;
};

// Whether `host` (a Host header) names this server on `port`.
bool host_is_this_server(std::string_view host, std::string_view local_addr, std::uint16_t port);

// Nothing when the request may proceed; else the status and the reason for the client.
std::optional<Refusal> refuse_request(const RequestHeaders& request, std::uint16_t port);

}  // namespace servopneu::io::web
