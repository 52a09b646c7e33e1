#pragma once
// Named options of a registered component (estimator, observer): each Options
// struct lists its fields once with Bind(), which gives `--set KEY=VALUE`
// parsing with readable errors and `mubench list --json` with every default.
#include <map>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

namespace mubench {

class OptionBinder {
 public:
  void Add(const std::string& key, double* value, const std::string& help);
  void Add(const std::string& key, int* value, const std::string& help);
  void Add(const std::string& key, bool* value, const std::string& help);
  void Add(const std::string& key, std::string* value, const std::string& help, std::vector<std::string> choices);

  /// Sets the named options; an unknown key or a bad value is an InputError
  /// naming `owner`, the key, and what is valid.
  void Apply(const std::map<std::string, std::string>& values, const std::string& owner) const;
  /// Every option with its current value (the defaults, on a fresh struct) and help.
  nlohmann::ordered_json Describe() const;
  std::vector<std::string> Keys() const;

 private:
  struct Entry {
    std::string key;
    std::variant<double*, int*, bool*, std::string*> target;
    std::string help;
    std::vector<std::string> choices;
  };
  std::vector<Entry> entries_;
};

using OptionMap = std::map<std::string, std::string>;

/// An Options struct (with Bind and IsValid) from named values; errors name `owner`.
template <class Options>
Options ParseOptions(const OptionMap& values, const std::string& owner);

/// A registry name (estimators, observers): 1-64 characters of a-z, 0-9, '_' and '-'.
bool IsValidRegistryName(const std::string& name);

}  // namespace mubench

#include "core/error.h"

template <class Options>
Options mubench::ParseOptions(const OptionMap& values, const std::string& owner) {
  Options o;
  OptionBinder b;
  o.Bind(b);
  b.Apply(values, owner);
  std::string err;
  if (!o.IsValid(&err)) throw InputError(owner + ": " + err);
  return o;
}
