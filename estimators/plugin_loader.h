#pragma once
// Loads plugins (estimators/plugin.h): shared libraries that register
// estimators and observers by name into the one registry of this process.
#include <string>
#include <vector>

namespace mubench {

struct LoadedPlugin {
  std::string path;                     ///< as given
  std::string name;                     ///< the plugin's own name
  std::vector<std::string> estimators;  ///< the names it registered
  std::vector<std::string> observers;
};

/// Loads one plugin and registers what it adds. InputError (one line, naming
/// the file) when the file is missing, cannot be loaded, has no mubench entry
/// point, was built against another mubench version or build flavour (its ABI
/// tag differs from this build's), registers nothing, or registers a name that
/// is taken (built in, by another plugin, or twice by itself); nothing is
/// registered then. The same file (by its real path) twice is loaded once.
const LoadedPlugin& LoadPlugin(const std::string& path);

/// Loads every plugin that MUBENCH_PLUGIN_PATH names: a ':'-separated list of
/// files, or of folders whose *.so files are loaded in name order. Unset or
/// empty: nothing. An entry that is neither a file nor a folder is an InputError.
void LoadPluginsFromEnvironment();

/// The plugins loaded so far, in order.
const std::vector<LoadedPlugin>& LoadedPlugins();

/// This build's ABI tag (MUBENCH_PLUGIN_ABI_TAG as mubench was compiled).
const char* MubenchAbiTag();

}  // namespace mubench
