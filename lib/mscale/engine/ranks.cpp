#include "mscale/engine/ranks.h"

#include <exception>
#include <new>

#include "mscale/core/error.h"

namespace mscale::engine {

void agreeOn(const Ranks& ranks, const std::function<void()>& step) {
  int code = 0;
  std::exception_ptr failure;
  try {
    step();
  } catch (const Error& e) {
    code = e.exitCode();
    failure = std::current_exception();
  } catch (...) {
    code = 1;  // bad_alloc and the like: main reports them as failures while running
    failure = std::current_exception();
  }
  const int worst = ranks.maxOver(code);
  if (failure) std::rethrow_exception(failure);
  if (worst != 0) throw StoppedByPeer(worst);
}

}  // namespace mscale::engine
