// geograsp-lccp.so: lccp_clusters behind one C entry point, for the CLI to load
// with dlopen() when cluster.method = lccp is asked for. Linking PCL into the
// CLI itself cost every run about 70 ms at start (Debian builds PCL's libraries
// with BIND_NOW: the loader resolves their 130,000 symbol relocations first),
// twice what the method takes on a 640x480 scene.
#include "lccp/lccp.hpp"
#include "lccp/plugin.hpp"

extern "C" __attribute__((visibility("default"))) geograsp::LccpFunction geograsp_lccp_clusters() {
  return &geograsp::lccp_clusters;
}
