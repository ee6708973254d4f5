#include "render/gl_api.hpp"

#include <stdexcept>
#include <string>

namespace hybridnav::render {

GlApi::GlApi(const GlContext& context) {
#define HYBRIDNAV_GL_LOAD(type, name)                                                          \
  name = reinterpret_cast<type>(context.proc_address("gl" #name));                             \
  if (name == nullptr) {                                                                       \
    throw std::runtime_error("the GL driver (" + context.backend_name() + ") lacks gl" #name); \
  }
  HYBRIDNAV_GL_FUNCTIONS(HYBRIDNAV_GL_LOAD)
#undef HYBRIDNAV_GL_LOAD
}

}  // namespace hybridnav::render
