#include "mscale/view/server.h"

#include <arpa/inet.h>
#include <httplib.h>
#include <netdb.h>
#include <nlohmann/json.hpp>
#include <sys/socket.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <thread>

#include "mscale/core/error.h"
#include "mscale/view/assets.h"

namespace mscale::view {

std::string randomToken() {
  std::ifstream in("/dev/urandom", std::ios::binary);
  unsigned char b[16];
  if (!in.read(reinterpret_cast<char*>(b), sizeof b)) throw IoError("/dev/urandom", "cannot read random bytes for the token");
  std::string s;
  char h[3];
  for (unsigned char c : b) std::snprintf(h, sizeof h, "%02x", c), s += h;
  return s;
}

namespace {

/// Compares in time independent of where the strings differ: the token is the one secret.
bool sameSecret(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char d = 0;
  for (size_t i = 0; i < a.size(); ++i) d |= static_cast<unsigned char>(a[i] ^ b[i]);
  return d == 0;
}

void sendFloats(httplib::Response& res, const std::vector<float>& v) {
  // x86 and every browser platform are little-endian: the bytes go as they are in memory.
  res.set_content(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float), "application/octet-stream");
}

size_t sizeParam(const httplib::Request& req, const char* name) {
  if (!req.has_param(name)) throw UsageError(std::string("missing parameter ") + name);
  const std::string v = req.get_param_value(name);
  size_t used = 0;
  unsigned long long x = 0;
  try {
    x = std::stoull(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != v.size()) throw UsageError(std::string("parameter ") + name + " is not a count: " + v);
  return size_t(x);
}

/// The host as a URL and a Host header spell it: an IPv6 address in brackets.
std::string hostInUrl(const std::string& host) {
  return host.find(':') != std::string::npos ? "[" + host + "]" : host;
}

/// An IPv4 address, or an IPv6 one in brackets, as a Host header carries them.
bool isAddressLiteral(const std::string& h) {
  unsigned char buf[sizeof(in6_addr)];
  if (h.size() > 2 && h.front() == '[' && h.back() == ']')
    return inet_pton(AF_INET6, h.substr(1, h.size() - 2).c_str(), buf) == 1;
  return inet_pton(AF_INET, h.c_str(), buf) == 1;
}

/// Refuses (UsageError, exit 2) a host that is empty or that names no address.
void checkHost(const std::string& host) {
  if (host.empty()) throw UsageError("--host must not be empty (127.0.0.1, ::1 or 0.0.0.0, or a name of this machine)");
  addrinfo hints{};
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const int r = getaddrinfo(host.c_str(), nullptr, &hints, &found);
  if (found) freeaddrinfo(found);
  if (r != 0)
    throw UsageError("--host '" + host + "' is not an address and does not resolve (" + gai_strerror(r) +
                     "): give an address of this machine, e.g. 127.0.0.1, ::1 or 0.0.0.0");
}

}  // namespace

struct Server::Impl {
  ServerOptions o;
  Session session;
  httplib::Server http;
  std::mutex lock;  // one request at a time reaches the session (HDF5 is not thread-safe)
  int port = 0;
  std::atomic<bool> stopping{false};

  Impl(const RunContext& context, const std::string& path, ServerOptions options)
      : o(std::move(options)), session(context, path, o.session) {}

  /// Runs a handler under the lock; the library's refusals (UsageError, InputError: exit code
  /// 2) are the request's fault, 400; anything else 500.
  void guarded(httplib::Response& res, const std::function<void()>& f) {
    std::lock_guard<std::mutex> g(lock);
    try {
      f();
    } catch (const Error& e) {
      res.status = e.exitCode() == 2 ? 400 : 500;
      res.set_content(std::string(e.what()) + "\n", "text/plain");
    } catch (const nlohmann::json::exception& e) {
      res.status = 400;
      res.set_content(std::string("bad JSON: ") + e.what() + "\n", "text/plain");
    } catch (const std::exception& e) {
      res.status = 500;
      res.set_content(std::string(e.what()) + "\n", "text/plain");
    }
  }

  /// A DNS rebinding attack reaches this server under the attacker's own name, so a Host of
  /// any name but localhost and the bound host is refused. An address literal names no one:
  /// it is what a browser on another machine sends to a server bound to 0.0.0.0.
  /// Names compare as DNS compares them, without case; a browser leaves out the port 80.
  bool hostAllowed(const httplib::Request& req) const {
    auto lower = [](std::string s) {
      for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
      return s;
    };
    const std::string h = lower(req.get_header_value("Host"));
    const std::string p = ":" + std::to_string(port);
    std::string name;
    if (h.size() > p.size() && h.compare(h.size() - p.size(), p.size(), p) == 0) name = h.substr(0, h.size() - p.size());
    else if (port == 80 && h.find(':') == std::string::npos) name = h;
    else if (port == 80 && !h.empty() && h.front() == '[' && h.back() == ']') name = h;
    else return false;
    return name == lower(hostInUrl(o.host)) || name == "localhost" || isAddressLiteral(name);
  }

  bool tokenGiven(const httplib::Request& req) const {
    if (req.has_param("token")) return sameSecret(req.get_param_value("token"), o.token);
    return req.has_header("X-Mscale-Token") && sameSecret(req.get_header_value("X-Mscale-Token"), o.token);
  }

  void routes() {
    http.set_payload_max_length(o.maxBody);
    // Small answers (a region's JSON) go out at once: without it, a response written as headers
    // then body waited for the browser's delayed ACK, 40 ms a request.
    http.set_tcp_nodelay(true);
    http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      // Every path, assets included, checks the Host: a page of another origin that rebinds its
      // name to 127.0.0.1 sends its own name here.
      const bool page = req.path == "/" || req.path == "/index.html";
      if (!hostAllowed(req) || ((page || req.path.rfind("/api/", 0) == 0) && !tokenGiven(req))) {
        res.status = 403;
        res.set_content("forbidden\n", "text/plain");
        return httplib::Server::HandlerResponse::Handled;
      }
      return httplib::Server::HandlerResponse::Unhandled;
    });
    auto asset = [](const std::string& path, httplib::Response& res) {
      const Asset* a = findAsset(path);
      if (!a) {
        res.status = 404;
        return;
      }
      res.set_content(reinterpret_cast<const char*>(a->data), a->size, a->type);
      res.set_header("Cache-Control", "no-store");
    };
    http.Get("/", [asset](const httplib::Request&, httplib::Response& res) { asset("/index.html", res); });
    for (const char* p : {"/index.html", "/viewer.js", "/style.css"})
      http.Get(p, [asset, p](const httplib::Request&, httplib::Response& res) { asset(p, res); });
    http.Get("/api/meta", [this](const httplib::Request&, httplib::Response& res) {
      guarded(res, [&] { res.set_content(session.metaJson(), "application/json"); });
    });
    http.Get("/api/positions", [this](const httplib::Request&, httplib::Response& res) {
      guarded(res, [&] { sendFloats(res, session.positions()); });
    });
    http.Get("/api/bands", [this](const httplib::Request& req, httplib::Response& res) {
      guarded(res, [&] { sendFloats(res, session.bandSums(sizeParam(req, "region"))); });
    });
    http.Get("/api/field", [this](const httplib::Request& req, httplib::Response& res) {
      guarded(res, [&] {
        if (!req.has_param("name")) throw UsageError("missing parameter name");
        const std::string name = req.get_param_value("name");
        sendFloats(res, session.field(name, name == "rgb" ? 0 : sizeParam(req, "level")));
      });
    });
    http.Post("/api/region", [this](const httplib::Request& req, httplib::Response& res) {
      guarded(res, [&] { res.set_content(session.regionJson(session.addRegion(req.body)), "application/json"); });
    });
    http.Get("/api/region", [this](const httplib::Request& req, httplib::Response& res) {
      guarded(res, [&] { res.set_content(session.regionJson(sizeParam(req, "id")), "application/json"); });
    });
    http.Get("/api/figure", [this](const httplib::Request& req, httplib::Response& res) {
      guarded(res, [&] { res.set_content(session.figureSvg(sizeParam(req, "region")), "image/svg+xml"); });
    });
    http.Post("/api/save", [this](const httplib::Request& req, httplib::Response& res) {
      guarded(res, [&] {
        const auto j = nlohmann::json::parse(req.body);
        std::vector<SessionEdit> edits;
        for (const auto& e : j.at("edits")) {
          SessionEdit s;
          // nlohmann would read 1.5 (or -1) as a region number: an id is a whole number.
          const auto& id = e.at("region");
          if (!id.is_number_unsigned()) throw UsageError("region must be a region id (a whole number >= 0), got " + id.dump());
          s.region = id.get<size_t>();
          s.gains = e.at("gains").get<std::vector<double>>();
          if (e.contains("falloff") && !e["falloff"].is_null()) {
            s.falloff = e["falloff"].get<double>();
            if (!(s.falloff >= 0)) throw UsageError("falloff must be >= 0");
          }
          edits.push_back(std::move(s));
        }
        const bool h5 = j.contains("h5") && j["h5"].get<bool>();
        const auto saved = session.save(edits, h5);
        nlohmann::json out = {{"ply", saved.ply}, {"h5", saved.h5}, {"points", saved.points}, {"seconds", saved.seconds}};
        res.set_content(out.dump(), "application/json");
      });
    });
  }
};

Server::Server(const RunContext& context, const std::string& path, ServerOptions options) {
  if (options.token.empty()) options.token = randomToken();
  impl_ = std::make_unique<Impl>(context, path, std::move(options));
  impl_->routes();
  auto& o = impl_->o;
  checkHost(o.host);
  // httplib's default options add SO_REUSEPORT, with which a second server binds a port in use
  // and the kernel splits the connections between the two.
  impl_->http.set_socket_options([](socket_t sock) {
    const int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  errno = 0;
  const bool bound = o.port == 0 ? (impl_->port = impl_->http.bind_to_any_port(o.host)) >= 0
                                 : impl_->http.bind_to_port(o.host, o.port);
  if (!bound) {
    const int err = errno;
    const std::string where = hostInUrl(o.host) + ":" + std::to_string(o.port);
    if (err == EADDRINUSE)
      throw UsageError("--port " + std::to_string(o.port) + ": " + where +
                       " is in use (another program or `mscale view` listens there); choose another, or 0 for a free one");
    if (err == EADDRNOTAVAIL)
      throw UsageError("--host '" + o.host + "' is not an address of this machine (give 127.0.0.1, ::1, 0.0.0.0 or one of its own)");
    throw IoError(where, std::string("cannot listen there") + (err ? std::string(": ") + std::strerror(err) : std::string()));
  }
  if (o.port != 0) impl_->port = o.port;
}

Server::~Server() {
  stop();
}

int Server::port() const { return impl_->port; }
const std::string& Server::token() const { return impl_->o.token; }
std::string Server::url() const {
  return "http://" + hostInUrl(impl_->o.host) + ":" + std::to_string(impl_->port) + "/?token=" + impl_->o.token;
}
Session& Server::session() { return impl_->session; }

void Server::run(const std::function<bool()>& stopRequested) {
  std::atomic<bool> done{false};
  std::thread watch([&] {
    while (!done) {
      // Again and again until listen returns: a stop() before the listen loop began is lost.
      if (impl_->stopping || (stopRequested && stopRequested())) impl_->stopping = true, impl_->http.stop();
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  });
  // The page's first requests find their answers made (they wait for the lock meanwhile).
  std::thread prepare([this] {
    std::lock_guard<std::mutex> g(impl_->lock);
    try {
      impl_->session.prepare();
    } catch (const std::exception&) {
      // The request that needs it gets the error.
    }
  });
  if (!impl_->stopping) impl_->http.listen_after_bind();
  done = true;
  prepare.join();
  watch.join();
}

void Server::stop() {
  impl_->stopping = true;
  impl_->http.stop();
}

}  // namespace mscale::view
