#include "estimators/plugin_loader.h"

#include <dlfcn.h>
#include <link.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <set>
#include <system_error>

#include <fmt/format.h>

#include "core/error.h"
#include "estimators/elf_check.h"
#include "estimators/plugin.h"

namespace mubench {

namespace {

std::vector<LoadedPlugin>& Loaded() {
  static std::vector<LoadedPlugin> loaded;
  return loaded;
}

std::set<std::string>& LoadedRealPaths() {
  static std::set<std::string> paths;
  return paths;
}

// dlerror's text on one line.
std::string LastDlError() {
  const char* e = dlerror();
  std::string s = e ? e : "unknown error";
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

}  // namespace

const char* MubenchAbiTag() { return MUBENCH_PLUGIN_ABI_TAG; }

const std::vector<LoadedPlugin>& LoadedPlugins() { return Loaded(); }

const LoadedPlugin& LoadPlugin(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) throw InputError(fmt::format("plugin '{}': no such file", path));
  if (!fs::is_regular_file(st)) throw InputError(fmt::format("plugin '{}': not a regular file", path));
  const std::string real = fs::canonical(path, ec).string();
  if (!ec && LoadedRealPaths().count(real)) {
    for (const auto& p : Loaded())
      if (fs::canonical(p.path, ec).string() == real) return p;
  }
  // A truncated or foreign file would crash dlopen (SIGBUS on a page past its end).
  CheckElfSharedObject(path);
  // A path without '/' would make dlopen search the library path instead.
  const std::string open_path = path.find('/') == std::string::npos ? "./" + path : path;
  dlerror();
  void* handle = dlopen(open_path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw InputError(fmt::format("plugin '{}': cannot load it: {}", path, LastDlError()));
  using Entry = const mubench_plugin_v1* (*)();
  dlerror();
  auto entry = reinterpret_cast<Entry>(dlsym(handle, MUBENCH_PLUGIN_ENTRY));
  if (!entry) {
    dlclose(handle);
    throw InputError(fmt::format("plugin '{}' is not a mubench plugin: it has no {} function", path, MUBENCH_PLUGIN_ENTRY));
  }
  // The entry must be a function: calling a data symbol jumps into data.
  Dl_info info{};
  void* extra = nullptr;
  const bool found = dladdr1(reinterpret_cast<void*>(entry), &info, &extra, RTLD_DL_SYMENT) != 0;
  const auto* sym = static_cast<const ElfW(Sym)*>(extra);
  if (!found || !sym ||
      (ELF64_ST_TYPE(sym->st_info) != STT_FUNC && ELF64_ST_TYPE(sym->st_info) != STT_GNU_IFUNC)) {
    dlclose(handle);
    throw InputError(fmt::format("plugin '{}' is not a mubench plugin: its {} is not a function", path, MUBENCH_PLUGIN_ENTRY));
  }
  const mubench_plugin_v1* plugin = entry();
  if (!plugin || !plugin->abi_tag) {
    dlclose(handle);
    throw InputError(fmt::format("plugin '{}' is not a mubench plugin: its entry point gives no ABI tag", path));
  }
  const std::string tag(plugin->abi_tag, strnlen(plugin->abi_tag, 256));
  if (tag != MubenchAbiTag()) {
    dlclose(handle);
    throw InputError(fmt::format("plugin '{}' was built against '{}', this is '{}': rebuild it against this mubench", path,
                                 tag, MubenchAbiTag()));
  }
  // From here the plugin's C++ is trusted to share this build's ABI. Its
  // functions stay referenced by the registry: the library is never closed.
  if (!plugin->register_fn) throw InputError(fmt::format("plugin '{}' has no register function", path));
  const std::string name = plugin->name ? plugin->name : "";
  PluginRegistrar registrar;
  plugin->register_fn(registrar);
  if (registrar.estimators().empty() && registrar.observers().empty())
    throw InputError(fmt::format("plugin '{}' registers no estimator and no observer", path));
  // Every name is checked before any is registered, so a refused plugin leaves nothing.
  std::set<std::string> estimator_names, observer_names;
  for (const auto& e : registrar.estimators()) {
    if (FindEstimator(e.name) || !estimator_names.insert(e.name).second) {
      const EstimatorInfo* taken = FindEstimator(e.name);
      throw InputError(fmt::format("plugin '{}' registers estimator '{}', a name already taken ({})", path, e.name,
                                   !taken ? "twice by this plugin" : taken->origin.empty() ? "built in" : "by " + taken->origin));
    }
    if (!IsValidRegistryName(e.name))
      throw InputError(fmt::format("plugin '{}' registers estimator '{}': a name is 1-64 characters of a-z, 0-9, '_' and '-'", path, e.name));
  }
  for (const auto& o : registrar.observers()) {
    bool taken = !observer_names.insert(o.name).second;
    std::string by = "twice by this plugin";
    for (const auto& existing : Observers())
      if (existing.name == o.name) {
        taken = true;
        by = existing.origin.empty() ? "built in" : "by " + existing.origin;
      }
    if (taken) throw InputError(fmt::format("plugin '{}' registers observer '{}', a name already taken ({})", path, o.name, by));
    if (!IsValidRegistryName(o.name))
      throw InputError(fmt::format("plugin '{}' registers observer '{}': a name is 1-64 characters of a-z, 0-9, '_' and '-'", path, o.name));
  }
  LoadedPlugin loaded{path, name, {}, {}};
  const std::string origin = fmt::format("plugin {}", path);
  for (auto& e : registrar.estimators()) {
    e.origin = origin;
    loaded.estimators.push_back(e.name);
    try {
      RegisterEstimator(std::move(e));
    } catch (const InputError& err) {
      throw InputError(fmt::format("plugin '{}': {}", path, err.what()));
    }
  }
  for (auto& o : registrar.observers()) {
    o.origin = origin;
    loaded.observers.push_back(o.name);
    try {
      RegisterObserver(std::move(o));
    } catch (const InputError& err) {
      throw InputError(fmt::format("plugin '{}': {}", path, err.what()));
    }
  }
  if (!ec) LoadedRealPaths().insert(real);
  Loaded().push_back(std::move(loaded));
  return Loaded().back();
}

void LoadPluginsFromEnvironment() {
  namespace fs = std::filesystem;
  const char* env = std::getenv("MUBENCH_PLUGIN_PATH");
  if (!env || !*env) return;
  const std::string list = env;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t colon = std::min(list.find(':', start), list.size());
    const std::string entry = list.substr(start, colon - start);
    start = colon + 1;
    if (entry.empty()) continue;
    std::error_code ec;
    if (fs::is_directory(entry, ec)) {
      std::vector<std::string> files;
      for (const auto& f : fs::directory_iterator(entry, ec))
        if (f.path().extension() == ".so" && f.is_regular_file(ec)) files.push_back(f.path().string());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) LoadPlugin(f);
    } else if (fs::exists(entry, ec)) {
      LoadPlugin(entry);
    } else {
      throw InputError(fmt::format("MUBENCH_PLUGIN_PATH: '{}' is neither a file nor a folder", entry));
    }
  }
}

}  // namespace mubench
