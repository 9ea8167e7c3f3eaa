#include "engine/core/Catalogue.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>

namespace e2e {

std::string BuildContext::Resolve(const std::string& name) const {
  const std::filesystem::path p(name);
  return (p.is_absolute() ? p : std::filesystem::path(dir) / p).string();
}

void BuildContext::Warn(const SourceLocation& where, const std::string& message) const {
  if (warnings) warnings->push_back({where, message});
}

Catalogue::Catalogue(std::vector<const PrimitiveType*> types) : types_(std::move(types)) {
  for (size_t i = 1; i < types_.size(); ++i)
    if (!(types_[i - 1]->type < types_[i]->type))
      throw std::logic_error("primitive table out of order at '" + types_[i]->type + "'");
}

const PrimitiveType* Catalogue::Find(const std::string& type) const {
  auto it =
      std::lower_bound(types_.begin(), types_.end(), type,
                       [](const PrimitiveType* p, const std::string& t) { return p->type < t; });
  return it != types_.end() && (*it)->type == type ? *it : nullptr;
}

std::vector<std::string> Catalogue::Names() const {
  std::vector<std::string> names;
  for (const PrimitiveType* p : types_) names.push_back(p->type);
  return names;
}

namespace {
size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (same ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}
}  // namespace

std::string NearestName(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_d = std::max<size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const size_t d = EditDistance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

}  // namespace e2e
