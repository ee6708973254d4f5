#include "render/osmesa_context.hpp"

#include <GL/osmesa.h>

#include <stdexcept>
#include <string>

namespace hybridnav::render {

OsMesaContext::OsMesaContext(int major_version, int minor_version) : major_(major_version), minor_(minor_version) {
  if (major_version < 3 || (major_version == 3 && minor_version < 2)) {
    throw std::invalid_argument("OSMesa core profile needs GL 3.2 or newer, got " + std::to_string(major_version) +
                                "." + std::to_string(minor_version));
  }
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            0,
                            OSMESA_STENCIL_BITS,
                            0,
                            OSMESA_ACCUM_BITS,
                            0,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            major_version,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            minor_version,
                            0};
  OSMesaContext context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (context == nullptr) {
    throw std::runtime_error("cannot create an OSMesa core-profile GL " + std::to_string(major_version) + "." +
                             std::to_string(minor_version) +
                             " context (OSMesaCreateContextAttribs returned null; is the Mesa llvmpipe driver "
                             "installed, and is libGL kept out of the link?)");
  }
  context_ = context;
  try {
    make_current();
  } catch (...) {
    OSMesaDestroyContext(context);
    throw;
  }
}

OsMesaContext::~OsMesaContext() {
  if (context_ != nullptr) OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
}

void OsMesaContext::make_current() {
  if (OSMesaMakeCurrent(static_cast<OSMesaContext>(context_), dummy_buffer_.data(), GL_UNSIGNED_BYTE, 1, 1) !=
      GL_TRUE) {
    throw std::runtime_error("OSMesaMakeCurrent failed: cannot make the offscreen GL context current");
  }
}

GlContext::Proc OsMesaContext::proc_address(const char* name) const {
  return reinterpret_cast<Proc>(OSMesaGetProcAddress(name));
}

std::string OsMesaContext::backend_name() const {
  return "OSMesa (core profile " + std::to_string(major_) + "." + std::to_string(minor_) + ")";
}

std::unique_ptr<GlContext> create_offscreen_gl_context() { return std::make_unique<OsMesaContext>(3, 3); }

}  // namespace hybridnav::render

#if defined(__SANITIZE_ADDRESS__)
// LeakSanitizer (HYBRIDNAV_SANITIZE builds): Mesa's OSMesa keeps a small framebuffer record per
// context (allocated in OSMesaMakeCurrent) that OSMesaDestroyContext never frees; it is not ours.
// Defined here so that every program that renders gets it.
extern "C" const char* __lsan_default_suppressions();  // NOLINT: the LSan hook has this exact name
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
#endif
