#include "mscale/igss/igss_params.h"

#include "mscale/core/error.h"
#include "mscale/core/param_text.h"

namespace mscale::igss {

const char* IgssOptions::configKeys() { return "steps,dt,save_every,partitions,scheme,step_tolerance,min_t,min_response"; }

Config IgssOptions::loadConfig(const std::string& path) { return Config::load(path, kTable, configKeys()); }

ricci::TimeScheme IgssOptions::parseScheme(const std::string& name) {
  if (name == "implicit") return ricci::TimeScheme::LinearlyImplicit;
  if (name == "explicit") return ricci::TimeScheme::Explicit;
  throw UsageError("--scheme must be implicit or explicit");
}

std::string IgssOptions::schemeName() const {
  return flow.scheme == ricci::TimeScheme::LinearlyImplicit ? "implicit" : "explicit";
}

IgssOptions IgssOptions::fromConfig(const Config& c) {
  IgssOptions o;
  // Whole numbers: a fraction is refused rather than cut (steps = 2.5 is no step count).
  if (auto v = c.number("steps"))
    o.flow.steps = c.checked("steps", [&] { return size_t(wholeNumberIn(*v, 2, 1LL << 40, "--steps must be >= 2")); });
  if (auto v = c.number("save_every"))
    o.flow.saveEvery = c.checked(
        "save_every", [&] { return size_t(wholeNumberIn(*v, 1, 1LL << 40, "--save-every must be in [1, --steps]")); });
  if (auto v = c.number("partitions"))
    o.flow.partitions = c.checked(
        "partitions", [&] { return size_t(wholeNumberIn(*v, 1, 1024, "--partitions must be in [1, 1024]")); });
  if (auto v = c.number("dt")) o.flow.dt = *v;
  if (auto v = c.text("scheme")) o.flow.scheme = parseScheme(*v);
  if (auto v = c.number("step_tolerance")) o.flow.stepTolerance = *v;
  if (auto v = c.number("min_t")) o.keypoints.minT = *v;
  if (auto v = c.number("min_response")) o.keypoints.minResponse = *v;
  return o;
}

void IgssOptions::validate() const {
  if (flow.steps < 2) throw UsageError("--steps must be >= 2");
  if (flow.saveEvery < 1 || flow.saveEvery > flow.steps)
    throw UsageError("--save-every must be in [1, --steps] (it is " + std::to_string(flow.saveEvery) + ", --steps " +
                     std::to_string(flow.steps) + ")");
  if (flow.steps / flow.saveEvery < 2)
    throw UsageError("--steps / --save-every must be >= 2: keypoints need a saved scale on either side");
  if (!(flow.dt > 0) || !(flow.dt < 10)) throw UsageError("--dt must be in (0, 10)");
  if (flow.partitions < 1 || flow.partitions > 1024) throw UsageError("--partitions must be in [1, 1024]");
  if (!(flow.stepTolerance >= 0) || !(flow.stepTolerance < 1))
    throw UsageError("--step-tolerance must be in [0, 1) (0: every step of --dt)");
  if (!(keypoints.minT >= 0)) throw UsageError("--min-t must be >= 0");
  if (!(keypoints.minResponse >= 0)) throw UsageError("--min-response must be >= 0");
}

std::string IgssOptions::toToml() const {
  // exactNumber, not std::to_string: "%f" would echo dt = 1e-7 as 0.000000.
  return "[igss]\nsteps = " + std::to_string(flow.steps) + "\ndt = " + exactNumber(flow.dt) + "\nsave_every = " +
         std::to_string(flow.saveEvery) + "\npartitions = " + std::to_string(flow.partitions) + "\nscheme = \"" +
         schemeName() + "\"\nstep_tolerance = " + exactNumber(flow.stepTolerance) + "\nmin_t = " + exactNumber(keypoints.minT) + "\nmin_response = " +
         exactNumber(keypoints.minResponse) + "\n";
}

bool IgssOptions::operator==(const IgssOptions& o) const {
  return flow.steps == o.flow.steps && flow.dt == o.flow.dt && flow.saveEvery == o.flow.saveEvery &&
         flow.scheme == o.flow.scheme && flow.partitions == o.flow.partitions &&
         flow.stepTolerance == o.flow.stepTolerance && keypoints.minT == o.keypoints.minT &&
         keypoints.minResponse == o.keypoints.minResponse;
}

}  // namespace mscale::igss
