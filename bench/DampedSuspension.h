// The damped suspension both suspension benchmarks run: a SuspendedMirror
// (boxes/suspension.xml) with its three damping loops, as a <block>.
#pragma once

#include <string>

#include "engine/model/Model.h"
#include "primitives/Registry.h"

namespace e2e::bench {

// A SuspendedMirror block named `name`, its damping filters `filter` (a
// design string or a diagram parameter's name).
inline std::string DampedSuspension(const std::string& name, const std::string& filter) {
  std::string b = "<block name=\"" + name + "\" type=\"SuspendedMirror\">" +
                  "<param name=\"pitch0\" value=\"1e-6\"/><param name=\"yaw0\" value=\"1e-6\"/>" +
                  "<param name=\"g_x\" value=\"12\"/><param name=\"g_pitch\" value=\"9.7\"/>" +
                  "<param name=\"g_yaw\" value=\"10.7\"/>";
  for (const char* dof : {"x", "pitch", "yaw"})
    b += std::string("<param name=\"filter_") + dof + "\" value='" + filter + "'/>";
  return b + "</block>\n";
}

// The damping filter: a velocity damper rolled off at 30 and 300 Hz.
constexpr const char* kDamper = "zpk([0],[30;30;300;300],6.283185307179586,\"n\")";

// A benchmark's diagram file, loaded for one simulated second.
inline Model LoadOneSecond(const std::string& path) {
  ModelOptions o;
  o.duration = 1;
  return LoadModel(path, StandardPrimitives(), o);
}

}  // namespace e2e::bench
