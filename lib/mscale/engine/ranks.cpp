#include "mscale/engine/ranks.h"

#include <exception>
#include <new>
#include <string>
#include <vector>

#include "mscale/core/error.h"

namespace mscale::engine {

void agreeOn(const Ranks& ranks, const std::function<void()>& step) {
  int code = 0;
  std::string message;
  std::exception_ptr failure;
  try {
    step();
  } catch (const StoppedByPeer& e) {
    code = e.exitCode();  // a nested agreement stopped already: say nothing twice
    failure = std::current_exception();
  } catch (const Error& e) {
    code = e.exitCode();
    message = e.what();
    failure = std::current_exception();
  } catch (const std::bad_alloc&) {
    code = 1;
    message = "out of memory (try a smaller --memory or --tile-points)";
    failure = std::current_exception();
  } catch (const std::exception& e) {
    code = 1;
    message = e.what();
    failure = std::current_exception();
  }
  const int worst = ranks.maxOver(code);
  if (worst == 0) return;
  const std::vector<std::string> messages = ranks.allGather(message);
  if (!ranks.root()) throw StoppedByPeer(worst, "");  // every rank exits with the same code
  if (failure) std::rethrow_exception(failure);
  for (size_t r = 0; r < messages.size(); ++r)
    if (!messages[r].empty()) throw StoppedByPeer(worst, "rank " + std::to_string(r) + ": " + messages[r]);
  throw StoppedByPeer(worst, "");
}

}  // namespace mscale::engine
