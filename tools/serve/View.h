// What the page of e2esim serve shows: a diagram file, read with the
// editor's unsaved changes, as JSON — one level of its hierarchy at a time,
// the primitive catalogue, and what `check` says of it.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>

namespace e2e {

// How the page names files: relative to the folder served (`root`, a
// canonical path) when under it; otherwise the absolute path.
std::string ShownPath(const std::string& path, const std::string& root);

// The level of `file`'s hierarchy at instance path `at` ("" the diagram
// itself, "arm" the box instance arm, "arm.itm" …): its parameters, ports,
// blocks (their types, given parameters, ports; box instances marked),
// connections and probes, each with its file and line; the breadcrumb; and
// the first error `check` finds in the whole diagram, with its file and
// line, and the warnings. `unsaved` maps canonical paths to edited texts.
nlohmann::json LevelView(const std::string& file, const std::string& at,
                         const std::map<std::string, std::string>& unsaved,
                         const std::string& root);

// Every primitive type: summary, parameters (default, unit, documentation)
// and the ports of a sample instance, as `e2esim list` prints them.
nlohmann::json CatalogueView();

}  // namespace e2e
