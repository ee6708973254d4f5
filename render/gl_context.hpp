#pragma once
// An offscreen OpenGL (3.3+ core profile) context, behind an interface so the backend can change:
// OSMesa today (osmesa_context.hpp); EGL surfaceless is its successor once OSMesa is gone (Mesa 25.1).
// The rasterizer draws into its own framebuffer objects, so a context needs no window or surface size.

#include <memory>
#include <string>

namespace hybridnav::render {

/// A headless OpenGL context able to run GL 3.3 core-profile code; not thread-safe.
class GlContext {
 public:
  /// A GL entry point, cast to its real signature by the loader.
  using Proc = void (*)();

  GlContext() = default;
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;
  virtual ~GlContext() = default;

  /// Makes this context current on the calling thread; throws std::runtime_error if the backend refuses.
  virtual void make_current() = 0;
  /// Address of a GL function by its name (e.g. "glClear"), or nullptr when the driver lacks it.
  virtual Proc proc_address(const char* name) const = 0;
  /// Short backend description for logs, e.g. "OSMesa (core profile 3.3)".
  virtual std::string backend_name() const = 0;
};

/// Creates the default headless context (currently OSMesa, core profile 3.3 or newer) and makes it
/// current; throws std::runtime_error with the reason when no such context can be made.
std::unique_ptr<GlContext> create_offscreen_gl_context();

}  // namespace hybridnav::render
