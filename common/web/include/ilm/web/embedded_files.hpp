#pragma once
// The files a target embedded at build time (ilm_embed_web_files in common/web/CMakeLists.txt),
// by their path relative to the embedded folder ("index.html"). Defined in the generated source.

#include <map>
#include <string>

namespace ilm::web {

const std::map<std::string, std::string>& embedded_files();

}  // namespace ilm::web
