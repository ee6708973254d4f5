#include "render/rasterizer.hpp"

#include "render/gl_api.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace hybridnav::render {

namespace {

constexpr const char* vertex_shader_source = R"(#version 330 core
layout(location = 0) in vec2 a_position;  // px, y down
layout(location = 1) in vec2 a_texel;     // atlas texel, x < 0 for solid colour
layout(location = 2) in vec4 a_color;
uniform vec2 u_viewport;                  // image size, px
out vec2 v_texel;
out vec4 v_color;
void main() {
  v_texel = a_texel;
  v_color = a_color;
  gl_Position = vec4(2.0 * a_position.x / u_viewport.x - 1.0, 1.0 - 2.0 * a_position.y / u_viewport.y, 0.0, 1.0);
}
)";

constexpr const char* fragment_shader_source = R"(#version 330 core
in vec2 v_texel;
in vec4 v_color;
uniform sampler2D u_atlas;
out vec4 o_color;
void main() {
  float coverage = 1.0;
  if (v_texel.x >= 0.0) coverage = texture(u_atlas, v_texel / vec2(textureSize(u_atlas, 0))).r;
  o_color = vec4(v_color.rgb, v_color.a * coverage);
}
)";

std::string gl_error_name(GLenum e) {
  switch (e) {
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    default:
      return "GL error " + std::to_string(e);
  }
}

std::string framebuffer_status_name(GLenum status) {
  switch (status) {
    case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT:
      return "incomplete attachment (out of memory?)";
    case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT:
      return "missing attachment";
    case GL_FRAMEBUFFER_UNSUPPORTED:
      return "unsupported format";
    case GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE:
      return "incomplete multisample";
    default:
      return "framebuffer status " + std::to_string(status);
  }
}

}  // namespace

struct Rasterizer::Impl {
  std::unique_ptr<GlContext> context;
  GlApi gl;
  int max_side{0};
  int samples{1};
  GLuint program{0};
  GLint viewport_uniform{-1};
  GLuint vao{0};
  GLuint vbo{0};
  GLuint atlas_texture{0};
  std::uint64_t atlas_revision{0};
  const FontAtlas* atlas_owner{nullptr};
  GLuint msaa_fbo{0};
  GLuint msaa_color{0};
  GLuint resolve_fbo{0};
  GLuint resolve_color{0};
  ImageSize fbo_size{0, 0};
  std::vector<std::uint8_t> readback;

  explicit Impl(std::unique_ptr<GlContext> ctx) : context(std::move(ctx)), gl((context->make_current(), *context)) {}

  ~Impl() {
    try {
      context->make_current();
      release_framebuffers();
      if (atlas_texture != 0) gl.DeleteTextures(1, &atlas_texture);
      if (vbo != 0) gl.DeleteBuffers(1, &vbo);
      if (vao != 0) gl.DeleteVertexArrays(1, &vao);
      if (program != 0) gl.DeleteProgram(program);
    } catch (...) {  // the context goes away with everything in it anyway
    }
  }

  void check(const char* what) {
    const GLenum e = gl.GetError();
    if (e != GL_NO_ERROR)
      throw std::runtime_error(std::string("OpenGL error during ") + what + ": " + gl_error_name(e));
  }

  GLuint compile(GLenum type, const char* source) {
    const GLuint shader = gl.CreateShader(type);
    gl.ShaderSource(shader, 1, &source, nullptr);
    gl.CompileShader(shader);
    GLint ok = GL_FALSE;
    gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
      char log[1024] = {};
      gl.GetShaderInfoLog(shader, sizeof log, nullptr, log);
      gl.DeleteShader(shader);
      throw std::runtime_error(std::string("cannot compile the render shader: ") + log);
    }
    return shader;
  }

  void build_program() {
    const GLuint vs = compile(GL_VERTEX_SHADER, vertex_shader_source);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment_shader_source);
    program = gl.CreateProgram();
    gl.AttachShader(program, vs);
    gl.AttachShader(program, fs);
    gl.LinkProgram(program);
    gl.DeleteShader(vs);
    gl.DeleteShader(fs);
    GLint ok = GL_FALSE;
    gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
      char log[1024] = {};
      gl.GetProgramInfoLog(program, sizeof log, nullptr, log);
      throw std::runtime_error(std::string("cannot link the render shader: ") + log);
    }
    gl.UseProgram(program);
    viewport_uniform = gl.GetUniformLocation(program, "u_viewport");
    gl.Uniform1i(gl.GetUniformLocation(program, "u_atlas"), 0);

    gl.GenVertexArrays(1, &vao);
    gl.BindVertexArray(vao);
    gl.GenBuffers(1, &vbo);
    gl.BindBuffer(GL_ARRAY_BUFFER, vbo);
    const auto stride = static_cast<GLsizei>(sizeof(Vertex));
    gl.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(offsetof(Vertex, x)));
    gl.VertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(offsetof(Vertex, u)));
    gl.VertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, stride, reinterpret_cast<const void*>(offsetof(Vertex, r)));
    gl.EnableVertexAttribArray(0);
    gl.EnableVertexAttribArray(1);
    gl.EnableVertexAttribArray(2);

    gl.GenTextures(1, &atlas_texture);
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(GL_TEXTURE_2D, atlas_texture);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    const std::uint8_t empty = 0;
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_R8, 1, 1, 0, GL_RED, GL_UNSIGNED_BYTE, &empty);
    check("shader and buffer setup");
  }

  void release_framebuffers() {
    if (msaa_fbo != 0) gl.DeleteFramebuffers(1, &msaa_fbo);
    if (msaa_color != 0) gl.DeleteRenderbuffers(1, &msaa_color);
    if (resolve_fbo != 0) gl.DeleteFramebuffers(1, &resolve_fbo);
    if (resolve_color != 0) gl.DeleteRenderbuffers(1, &resolve_color);
    msaa_fbo = msaa_color = resolve_fbo = resolve_color = 0;
    fbo_size = {0, 0};
  }

  GLuint make_target(int sample_count, ImageSize size, GLuint& color) {
    GLuint fbo = 0;
    gl.GenFramebuffers(1, &fbo);
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo);
    gl.GenRenderbuffers(1, &color);
    gl.BindRenderbuffer(GL_RENDERBUFFER, color);
    if (sample_count > 1) {
      gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, sample_count, GL_RGBA8, size.width, size.height);
    } else {
      gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, size.width, size.height);
    }
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
    const GLenum error = gl.GetError();
    const GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
    if (error != GL_NO_ERROR || status != GL_FRAMEBUFFER_COMPLETE) {
      const std::string reason = error != GL_NO_ERROR ? gl_error_name(error) : framebuffer_status_name(status);
      release_framebuffers();
      gl.DeleteFramebuffers(1, &fbo);
      throw std::runtime_error("cannot create a " + std::to_string(size.width) + "x" + std::to_string(size.height) +
                               " px framebuffer with " + std::to_string(sample_count) + " samples: " + reason);
    }
    return fbo;
  }

  void ensure_framebuffers(ImageSize size) {
    if (size == fbo_size) return;
    release_framebuffers();
    resolve_fbo = make_target(1, size, resolve_color);
    if (samples > 1) msaa_fbo = make_target(samples, size, msaa_color);
    fbo_size = size;
  }

  void upload_atlas(const FontAtlas& atlas) {
    if (atlas_owner == &atlas && atlas_revision == atlas.revision()) return;
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(GL_TEXTURE_2D, atlas_texture);
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_R8, atlas.width(), atlas.height(), 0, GL_RED, GL_UNSIGNED_BYTE,
                  atlas.pixels().data());
    check("glyph atlas upload");
    atlas_owner = &atlas;
    atlas_revision = atlas.revision();
  }
};

Rasterizer::Rasterizer(std::unique_ptr<GlContext> context, int msaa_samples) {
  if (!context) throw std::invalid_argument("Rasterizer needs a GL context, got null");
  impl_ = std::make_unique<Impl>(std::move(context));
  auto& gl = impl_->gl;
  if (gl.GetString(GL_VERSION) == nullptr) {
    throw std::runtime_error("the GL context reports no GL_VERSION (is libGL linked besides OSMesa?)");
  }
  GLint max_renderbuffer = 0;
  GLint max_samples = 0;
  gl.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_renderbuffer);
  gl.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
  impl_->max_side = std::min(max_image_side_px, static_cast<int>(max_renderbuffer));
  impl_->samples = std::clamp(msaa_samples, 1, std::max(1, static_cast<int>(max_samples)));
  impl_->build_program();
  gl.Enable(GL_BLEND);
  gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  impl_->check("context setup");
}

Rasterizer::~Rasterizer() = default;

int Rasterizer::max_image_side() const { return impl_->max_side; }

int Rasterizer::msaa_samples() const { return impl_->samples; }

std::string Rasterizer::gl_description() const {
  impl_->context->make_current();
  const auto* version = reinterpret_cast<const char*>(impl_->gl.GetString(GL_VERSION));
  const auto* renderer = reinterpret_cast<const char*>(impl_->gl.GetString(GL_RENDERER));
  return std::string(version != nullptr ? version : "?") + " / " + (renderer != nullptr ? renderer : "?");
}

void Rasterizer::rasterize(const DrawList& list, FontAtlas& atlas, ImageSize size, Color background, Image& out) {
  validate_image_size(size, impl_->max_side);
  Impl& r = *impl_;
  GlApi& gl = r.gl;
  r.context->make_current();
  r.ensure_framebuffers(size);
  r.upload_atlas(atlas);

  gl.BindFramebuffer(GL_FRAMEBUFFER, r.samples > 1 ? r.msaa_fbo : r.resolve_fbo);
  gl.Viewport(0, 0, size.width, size.height);
  gl.ClearColor(background.r, background.g, background.b, background.a);
  gl.Clear(GL_COLOR_BUFFER_BIT);
  if (!list.vertices.empty()) {
    gl.UseProgram(r.program);
    gl.Uniform2f(r.viewport_uniform, static_cast<float>(size.width), static_cast<float>(size.height));
    gl.BindVertexArray(r.vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, r.vbo);
    gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(list.vertices.size() * sizeof(Vertex)), list.vertices.data(),
                  GL_STREAM_DRAW);
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(GL_TEXTURE_2D, r.atlas_texture);
    gl.DrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(list.vertices.size()));
  }
  if (r.samples > 1) {
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, r.msaa_fbo);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, r.resolve_fbo);
    gl.BlitFramebuffer(0, 0, size.width, size.height, 0, 0, size.width, size.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, r.resolve_fbo);
  gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  const std::size_t row_bytes = static_cast<std::size_t>(size.width) * 4;
  r.readback.resize(row_bytes * static_cast<std::size_t>(size.height));
  gl.ReadPixels(0, 0, size.width, size.height, GL_RGBA, GL_UNSIGNED_BYTE, r.readback.data());
  r.check("drawing and read-back");

  out.width = size.width;
  out.height = size.height;
  out.rgba.resize(r.readback.size());
  for (int y = 0; y < size.height; ++y) {  // GL rows start at the bottom; Image rows at the top
    std::memcpy(out.rgba.data() + static_cast<std::size_t>(y) * row_bytes,
                r.readback.data() + static_cast<std::size_t>(size.height - 1 - y) * row_bytes, row_bytes);
  }
}

}  // namespace hybridnav::render
