#pragma once
// Out-of-tree estimators and observers (docs/plugins.md). A plugin is a shared
// library built against an installed mubench (find_package(mubench CONFIG),
// target mubench::mubench) with one C entry point, which MUBENCH_PLUGIN
// defines:
//
//   #include "estimators/plugin.h"
//   void Register(mubench::PluginRegistrar& r) { r.AddEstimator({"mine", ...}); }
//   MUBENCH_PLUGIN("my_plugin", Register)
//
// `mubench --plugin PATH.so` (or MUBENCH_PLUGIN_PATH) loads it, compares its
// ABI tag with its own before it calls any C++ in it, and calls Register. The
// names it adds are then like the built-in ones everywhere: list, estimate,
// observe, suites, the conformance tests, the leaderboards.
#include <string>
#include <vector>

#include "core/build_config.h"
#include "estimators/observers/observer_registry.h"
#include "estimators/registry.h"

// What must match between mubench and a plugin for C++ objects to cross: the
// version (the interfaces may change with any release), the build flavour of
// the installation the plugin was built against (sanitizer builds lay out and
// instrument memory differently), whether the plugin's own code is compiled
// with AddressSanitizer, and the standard library's ABI switches.
#if defined(__SANITIZE_ADDRESS__)
#define MUBENCH_PLUGIN_ASAN_ "1"
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MUBENCH_PLUGIN_ASAN_ "1"
#endif
#endif
#ifndef MUBENCH_PLUGIN_ASAN_
#define MUBENCH_PLUGIN_ASAN_ "0"
#endif
#if defined(_GLIBCXX_DEBUG)
#define MUBENCH_PLUGIN_GLIBCXX_DEBUG_ "1"
#else
#define MUBENCH_PLUGIN_GLIBCXX_DEBUG_ "0"
#endif
#if defined(_GLIBCXX_USE_CXX11_ABI) && _GLIBCXX_USE_CXX11_ABI == 0
#define MUBENCH_PLUGIN_CXX11_ABI_ "0"
#else
#define MUBENCH_PLUGIN_CXX11_ABI_ "1"
#endif
#define MUBENCH_PLUGIN_ABI_TAG                                                                  \
  "mubench " MUBENCH_VERSION " flavour=" MUBENCH_BUILD_FLAVOUR " asan=" MUBENCH_PLUGIN_ASAN_ \
  " glibcxx_debug=" MUBENCH_PLUGIN_GLIBCXX_DEBUG_ " cxx11_abi=" MUBENCH_PLUGIN_CXX11_ABI_

namespace mubench {

/// What a plugin's Register function adds to. The loader registers it all
/// once Register returns, or nothing when a name is taken.
class PluginRegistrar {
 public:
  void AddEstimator(EstimatorInfo info) { estimators_.push_back(std::move(info)); }
  void AddObserver(ObserverInfo info) { observers_.push_back(std::move(info)); }
  std::vector<EstimatorInfo>& estimators() { return estimators_; }
  std::vector<ObserverInfo>& observers() { return observers_; }

 private:
  std::vector<EstimatorInfo> estimators_;
  std::vector<ObserverInfo> observers_;
};

}  // namespace mubench

/// The one entry point's answer. Only `abi_tag` is read before the tags match.
struct mubench_plugin_v1 {
  const char* abi_tag;  ///< MUBENCH_PLUGIN_ABI_TAG as the plugin was compiled
  const char* name;     ///< the plugin's name, for messages and `mubench list`
  void (*register_fn)(mubench::PluginRegistrar&);
};

/// The entry point's symbol name.
#define MUBENCH_PLUGIN_ENTRY "mubench_plugin_v1_entry"

/// Defines the plugin's entry point: NAME a string, REGISTER a function
/// void(mubench::PluginRegistrar&).
#define MUBENCH_PLUGIN(NAME, REGISTER)                                                      \
  extern "C" __attribute__((visibility("default"))) const mubench_plugin_v1* mubench_plugin_v1_entry() { \
    static const mubench_plugin_v1 plugin{MUBENCH_PLUGIN_ABI_TAG, NAME, REGISTER};           \
    return &plugin;                                                                        \
  }
