#pragma once
// The OSMesa implementation of GlContext (Mesa's software llvmpipe driver, no display needed).

#include "render/gl_context.hpp"

#include <array>
#include <cstdint>

namespace hybridnav::render {

/// An OSMesa core-profile context bound to a 1x1 dummy buffer; all drawing goes to FBOs.
class OsMesaContext final : public GlContext {
 public:
  /// Creates a core-profile context of at least GL major.minor (default 3.3) and makes it current;
  /// throws std::runtime_error when OSMesa cannot provide it.
  explicit OsMesaContext(int major_version = 3, int minor_version = 3);
  ~OsMesaContext() override;

  /// Makes the context current on this thread (OSMesaMakeCurrent); throws on failure.
  void make_current() override;
  /// OSMesaGetProcAddress(name).
  Proc proc_address(const char* name) const override;
  /// "OSMesa (core profile M.m)".
  std::string backend_name() const override;

 private:
  void* context_{nullptr};  // OSMesaContext, kept opaque so that osmesa.h stays out of this header
  std::array<std::uint8_t, 4> dummy_buffer_{};
  int major_{3};
  int minor_{3};
};

}  // namespace hybridnav::render
