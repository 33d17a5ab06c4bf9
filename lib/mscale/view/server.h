// `mscale view`: the local HTTP server of the browser equalizer (seed 002 §5). One analysis, one
// page, binary endpoints for the per-point data, and the guards of a server that edits files:
// a per-run token, the Host header against DNS rebinding, size-limited requests, no path ever
// taken from a request.
#pragma once
#include <functional>
#include <memory>
#include <string>

#include "mscale/view/session.h"

namespace mscale::view {

struct ServerOptions {
  std::string host = "127.0.0.1";  // bound address: loopback unless told otherwise
  int port = 0;                    // 0: a free port
  std::string token;               // "" = 128 random bits from /dev/urandom, as hex
  size_t maxBody = 1 << 20;        // larger request bodies get 413
  SessionOptions session;
};

/// The HTTP API (every /api/ call needs ?token= or the X-Mscale-Token header, else 403; a Host
/// header other than HOST:PORT, localhost:PORT or an IP address with :PORT gets 403 on every
/// path; unknown paths 404):
///   GET  /?token=T, /index.html, /viewer.js, /style.css   the page (web/, embedded)
///   GET  /api/meta                       JSON (Session::metaJson)
///   GET  /api/positions                  float32 LE, shown x 3, local frame
///   GET  /api/bands?region=ID            float32 LE, shown x bands x 3: S_b of the region's bands
///   GET  /api/field?name=N&level=L       float32 LE, shown (x 3 for rgb)
///   POST /api/region   body: sphere:x,y,z,r | box:... | ""   JSON {id, roi, scales}
///   GET  /api/region?id=ID               the same JSON
///   GET  /api/figure?region=ID           image/svg+xml, the figure of `scales --plot`
///   POST /api/save     body: JSON {"edits": [{"region": ID, "gains": [...], "falloff": W}], "h5": false}
///                                        JSON {ply, h5, points, seconds}
/// Bad parameters get 400 with the message as text; the library's failures 500.
class Server {
 public:
  /// Opens the analysis (InputError naming it otherwise) and binds: UsageError for a host that
  /// is empty, does not resolve or is not this machine's, and for a port in use; IoError else.
  /// The saves run in `context` (borrowed: it must outlive the server).
  Server(const RunContext& context, const std::string& analysisPath, ServerOptions options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  int port() const;
  const std::string& token() const;
  /// http://HOST:PORT/?token=TOKEN (an IPv6 HOST in brackets)
  std::string url() const;
  Session& session();

  /// Serves until stop() or until `stopRequested` (polled every 50 ms; e.g. the interrupt flag)
  /// returns true.
  void run(const std::function<bool()>& stopRequested = {});
  /// Thread-safe; run() returns soon after.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// 128 bits from /dev/urandom as 32 hex digits (IoError when it cannot be read).
std::string randomToken();

}  // namespace mscale::view
