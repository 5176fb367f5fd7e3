#pragma once
// The local HTTP server of `multimorph view`: serves a fixed set of resources (the page's assets
// and the files it was given) and nothing else, on loopback.
//
// Security (issue 9): only the listed paths exist (anything else, ../ and absolute paths
// included, is 404); a request whose Host, or Origin when present, is not this server's own
// address is refused with 403 (a DNS-rebinding guard, and what keeps a foreign page from
// POSTing); a request body over max_body_bytes (or sent chunked, without a length) is refused
// with 413; resources are served to GET and HEAD, the API paths to POST, anything else is 405.
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <string>

namespace mm::cli::view {

struct Resource {
  std::string content_type;  //!< "text/..." types are sent as UTF-8
  std::string bytes;
  std::string attachment{};  //!< non-empty: sent as a download (Content-Disposition) of this file name
};

//! A POST to an API path: its query parameters (the first value of each) and its body.
struct ApiRequest {
  std::map<std::string, std::string> query;
  std::string body;
};
//! Answers an API request. A bad request throws (InvalidInput, IoError, TopologyError): 400 with
//! the message as one line of text; any other exception is 500. An answer carries the handler's
//! time as `Server-Timing: app;dur=MILLISECONDS`.
using ApiHandler = std::function<Resource(const ApiRequest&)>;

struct ServerOptions {
  std::string host = "127.0.0.1";       //!< the address bound
  int port = 0;                         //!< 0: a free port chosen by the system
  std::size_t max_body_bytes = 1 << 20; //!< settings files and weights: far less than this
};

class ViewServer {
 public:
  //! Binds at once. `resources` maps URL paths ("/index.html") to what they serve; "/" serves
  //! "/index.html". `api` maps URL paths ("/api/blend") to their POST handlers, which may run on
  //! several threads at once. \throw IoError when the address cannot be bound (e.g. the port is taken).
  ViewServer(std::map<std::string, Resource> resources, std::map<std::string, ApiHandler> api = {},
             const ServerOptions& options = {});
  ~ViewServer();
  ViewServer(const ViewServer&) = delete;
  ViewServer& operator=(const ViewServer&) = delete;

  [[nodiscard]] int port() const;
  //! "http://127.0.0.1:PORT/"
  [[nodiscard]] std::string url() const;
  //! Serves until stop() (from another thread). \throw IoError when serving fails.
  void run();
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mm::cli::view
