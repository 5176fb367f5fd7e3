#include "view/http_server.h"

// Before httplib.h: it brings in <resolv.h>, whose macro _res breaks Eigen (through cli.h).
#include "cli.h"

#include <httplib.h>
#include <sys/socket.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <set>

#include "multimorph/core/errors.h"

namespace mm::cli::view {

namespace {

void send(httplib::Response& res, const Resource& r) {
  res.set_content(r.bytes, r.content_type.starts_with("text/") ? r.content_type + "; charset=utf-8" : r.content_type);
  if (!r.attachment.empty()) res.set_header("Content-Disposition", "attachment; filename=\"" + r.attachment + "\"");
}

void send_error(httplib::Response& res, int status, std::string message) {
  for (char& c : message)
    if (c == '\n' || c == '\r') c = ' ';  // one line, whatever the exception said
  res.status = status;
  res.set_content(message + "\n", "text/plain; charset=utf-8");
}

}  // namespace

struct ViewServer::Impl {
  httplib::Server server;
  std::map<std::string, Resource> resources;
  std::map<std::string, ApiHandler> api;
  std::string host;
  int port = 0;
  std::set<std::string> own_hosts;    // Host header values that name this server
  std::set<std::string> own_origins;  // Origin header values of its own pages

  // 403 unless the request names this server (DNS rebinding: a foreign name resolving to
  // 127.0.0.1 still sends its own Host, and a foreign page its own Origin).
  [[nodiscard]] bool foreign(const httplib::Request& req) const {
    if (!own_hosts.contains(req.get_header_value("Host"))) return true;
    return req.has_header("Origin") && !own_origins.contains(req.get_header_value("Origin"));
  }

  void serve(const httplib::Request& req, httplib::Response& res) const {
    const auto it = resources.find(req.path == "/" ? std::string("/index.html") : req.path);
    if (it == resources.end()) {
      res.status = 404;
      res.set_content("not found\n", "text/plain; charset=utf-8");
      return;
    }
    send(res, it->second);
  }

  void answer(const httplib::Request& req, httplib::Response& res) const {
    const auto it = api.find(req.path);
    if (it == api.end()) {
      res.status = 405;
      res.set_header("Allow", "GET, HEAD");
      return;
    }
    ApiRequest request;
    for (const auto& [key, value] : req.params) request.query.try_emplace(key, value);
    request.body = req.body;
    try {
      const auto start = std::chrono::steady_clock::now();
      const Resource answer = it->second(request);
      // The handler's own time (the page reports it beside the round trip).
      const std::chrono::duration<double, std::milli> took = std::chrono::steady_clock::now() - start;
      send(res, answer);
      char timing[64];
      std::snprintf(timing, sizeof timing, "app;dur=%.3f", took.count());
      res.set_header("Server-Timing", timing);
    } catch (...) {
      std::string message;
      const int code = classify_exception(message);
      send_error(res, code == kInternal ? 500 : 400, message);
    }
  }
};

ViewServer::ViewServer(std::map<std::string, Resource> resources, std::map<std::string, ApiHandler> api,
                       const ServerOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.resources = std::move(resources);
  s.api = std::move(api);
  s.host = options.host;
  s.server.set_payload_max_length(options.max_body_bytes);
  // SO_REUSEADDR only: cpp-httplib's default adds SO_REUSEPORT, which would let a second
  // process listen on the same port and take some of the connections.
  s.server.set_socket_options([](int sock) {
    const int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  s.server.set_default_headers({{"X-Content-Type-Options", "nosniff"},
                                {"Cache-Control", "no-store"},
                                {"Referrer-Policy", "no-referrer"},
                                {"Content-Security-Policy",
                                 "default-src 'self'; img-src 'self' blob: data:; connect-src 'self' blob: data:"}});
  // Runs before any body is read. cpp-httplib 0.11 limits only bodies with a Content-Length,
  // so a chunked body (no length given) is refused here as too large as well.
  s.server.set_pre_routing_handler([&s, limit = options.max_body_bytes](const httplib::Request& req, httplib::Response& res) {
    const auto refuse = [&](int status, const char* why) {
      res.status = status;
      res.set_header("Connection", "close");
      res.set_content(why, "text/plain; charset=utf-8");
      return httplib::Server::HandlerResponse::Handled;
    };
    if (s.foreign(req)) return refuse(403, "forbidden: Host or Origin is not this server\n");
    if (req.has_header("Transfer-Encoding") || req.get_header_value<std::uint64_t>("Content-Length") > limit)
      return refuse(413, "request body too large\n");
    return httplib::Server::HandlerResponse::Unhandled;
  });
  s.server.Get(".*", [&s](const httplib::Request& req, httplib::Response& res) { s.serve(req, res); });
  s.server.Post(".*", [&s](const httplib::Request& req, httplib::Response& res) { s.answer(req, res); });
  const auto refuse = [](const httplib::Request&, httplib::Response& res) {
    res.status = 405;
    res.set_header("Allow", "GET, HEAD");
  };
  s.server.Put(".*", refuse);
  s.server.Patch(".*", refuse);
  s.server.Delete(".*", refuse);

  s.port = options.port == 0 ? s.server.bind_to_any_port(s.host) : (s.server.bind_to_port(s.host, options.port) ? options.port : -1);
  if (s.port <= 0) {
    std::string where = s.host;
    if (options.port != 0) where += std::string(":") += std::to_string(options.port);
    throw IoError("cannot listen on " + where + " (is the port taken?)");
  }
  const std::string p = std::string(":").append(std::to_string(s.port));  // (GCC 12 warns on "..." + string)
  for (const std::string& name : {s.host, std::string("localhost")}) {
    s.own_hosts.insert(name + p);
    s.own_origins.insert("http://" + name + p);
    if (s.port == 80) s.own_hosts.insert(name);  // a browser leaves out the default port
  }
}

ViewServer::~ViewServer() = default;

int ViewServer::port() const { return impl_->port; }

std::string ViewServer::url() const { return "http://" + impl_->host + ":" + std::to_string(impl_->port) + "/"; }

void ViewServer::run() {
  if (!impl_->server.listen_after_bind()) throw IoError("the viewer's server stopped on a socket error");
}

void ViewServer::stop() { impl_->server.stop(); }

}  // namespace mm::cli::view
