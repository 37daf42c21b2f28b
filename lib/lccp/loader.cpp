#include "lccp/plugin.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>

#include "geograsp/errors.hpp"
#include "geograsp/pipeline.hpp"

namespace geograsp {

void load_lccp_plugin(const std::vector<std::string>& usual_paths) {
  static std::once_flag once;
  static std::string error;
  std::call_once(once, [&] {
    std::vector<std::string> paths = usual_paths;
    if (const char* named = std::getenv("GEOGRASP_LCCP_PLUGIN"); named && *named) paths = {named};
    std::string tried;
    for (const std::string& path : paths) {
      std::error_code ec;
      if (path.empty() || !std::filesystem::exists(path, ec)) {
        tried += (tried.empty() ? "" : ", ") + path;
        continue;
      }
      void* plugin = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!plugin) {
        const char* why = dlerror();
        error = "cluster.method: lccp needs its plugin, which does not load: " + (why ? std::string(why) : path);
        return;
      }
      using Entry = LccpFunction (*)();
      const auto entry = reinterpret_cast<Entry>(dlsym(plugin, kLccpEntryPoint));
      if (!entry) {
        error = "cluster.method: " + path + " is not geograsp's LCCP plugin (no " + kLccpEntryPoint + ")";
        return;
      }
      register_cluster_method("lccp", entry());
      return;
    }
    error = "cluster.method: lccp is not in this build (no geograsp-lccp.so, the plugin built with PCL's "
            "segmentation module, at " + (tried.empty() ? std::string("any place") : tried) +
            "; GEOGRASP_LCCP_PLUGIN may name one)";
  });
  if (!error.empty()) throw ConfigError(error);
}

}  // namespace geograsp
