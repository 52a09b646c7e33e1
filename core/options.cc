#include <cctype>
#include "core/options.h"

#include <charconv>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "core/friction_range.h"

namespace mubench {

void OptionBinder::Add(const std::string& key, double* value, const std::string& help) { entries_.push_back({key, value, help, {}}); }
void OptionBinder::Add(const std::string& key, int* value, const std::string& help) { entries_.push_back({key, value, help, {}}); }
void OptionBinder::Add(const std::string& key, bool* value, const std::string& help) { entries_.push_back({key, value, help, {}}); }
void OptionBinder::Add(const std::string& key, std::string* value, const std::string& help, std::vector<std::string> choices) {
  entries_.push_back({key, value, help, std::move(choices)});
}

std::vector<std::string> OptionBinder::Keys() const {
  std::vector<std::string> keys;
  for (const auto& e : entries_) keys.push_back(e.key);
  return keys;
}

void OptionBinder::Apply(const std::map<std::string, std::string>& values, const std::string& owner) const {
  for (const auto& kv : values) {
    const std::string& key = kv.first;
    const std::string& text = kv.second;
    const Entry* entry = nullptr;
    for (const auto& e : entries_)
      if (e.key == key) entry = &e;
    if (!entry) {
      std::string valid;
      for (const auto& e : entries_) valid += (valid.empty() ? "" : ", ") + e.key;
      throw InputError(fmt::format("{}: unknown option '{}'; valid: {}", owner, key, valid));
    }
    auto bad = [&](const char* want) {
      return InputError(fmt::format("{}: option '{}': expected {}, found '{}'", owner, key, want, text));
    };
    if (auto* d = std::get_if<double*>(&entry->target)) {
      double v = 0;
      auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
      if (text.empty() || ec != std::errc() || p != text.data() + text.size() || !std::isfinite(v)) throw bad("a number");
      // The ends and start of a friction search lie in the project's one
      // friction range (core/friction_range.h).
      if ((key == "mu_min" || key == "mu_max" || key == "mu_init") && !InFrictionRange(v))
        throw InputError(fmt::format("{}: option '{}': expected a friction value in [{}, {}] (core/friction_range.h), found '{}'", owner, key,
                                     kMuMin, kMuMax, text));
      **d = v;
    } else if (auto* i = std::get_if<int*>(&entry->target)) {
      int v = 0;
      auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
      if (text.empty() || ec != std::errc() || p != text.data() + text.size()) throw bad("an integer");
      **i = v;
    } else if (auto* b = std::get_if<bool*>(&entry->target)) {
      // YAML 1.2's booleans; yes/no/on/off/1/0 are not booleans here (YAML 1.1
      // read them so, and a suite would then mean something else elsewhere).
      if (text == "true" || text == "True" || text == "TRUE") **b = true;
      else if (text == "false" || text == "False" || text == "FALSE") **b = false;
      else throw bad("true or false");
    } else if (auto* s = std::get_if<std::string*>(&entry->target)) {
      bool ok = entry->choices.empty();
      for (const auto& c : entry->choices) ok = ok || c == text;
      if (!ok) {
        std::string valid;
        for (const auto& c : entry->choices) valid += (valid.empty() ? "" : ", ") + c;
        throw InputError(fmt::format("{}: option '{}': expected one of {}, found '{}'", owner, key, valid, text));
      }
      **s = text;
    }
  }
}

nlohmann::ordered_json OptionBinder::Describe() const {
  auto out = nlohmann::ordered_json::array();
  for (const auto& e : entries_) {
    nlohmann::ordered_json o;
    o["key"] = e.key;
    std::visit([&](auto* p) { o["default"] = *p; }, e.target);
    o["help"] = e.help;
    if (!e.choices.empty()) o["choices"] = e.choices;
    out.push_back(o);
  }
  return out;
}

bool IsValidRegistryName(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (char c : name)
    if (!(std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '_' || c == '-'))
      return false;
  return true;
}

}  // namespace mubench
