#include "render/gl_raster.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

namespace hexplan::render {

namespace {

// The process-wide context. OSMesa needs a colour buffer to make a context current; all
// drawing goes to framebuffer objects, so a 16x16 dummy suffices.
struct Context {
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> dummy = std::vector<unsigned char>(16 * 16 * 4);
  ~Context() {
    if (ctx) OSMesaDestroyContext(ctx);
  }
};

std::mutex& gl_mutex() {
  static std::mutex m;
  return m;
}

Context& context() {
  static Context c;
  if (!c.ctx) {
    c.ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
    if (!c.ctx) throw std::runtime_error("OSMesa: cannot create an off-screen GL context");
  }
  return c;
}

// Pictures up to this many pixels keep the GL context for the next one (larger ones drop it).
constexpr long kKeepContextPixels = 1024L * 1024L;

// Framebuffer with colour and depth-stencil renderbuffers.
struct Target {
  GLuint fbo = 0, color = 0, depth = 0;
  Target(int w, int h, int samples, bool with_depth) {
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glGenRenderbuffers(1, &color);
    glBindRenderbuffer(GL_RENDERBUFFER, color);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
    if (with_depth) {
      glGenRenderbuffers(1, &depth);
      glBindRenderbuffer(GL_RENDERBUFFER, depth);
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH24_STENCIL8, w, h);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth);
    }
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("OSMesa: framebuffer of " + std::to_string(w) + "x" + std::to_string(h) + " px is incomplete");
  }
  ~Target() {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (depth) glDeleteRenderbuffers(1, &depth);
    glDeleteRenderbuffers(1, &color);
    glDeleteFramebuffers(1, &fbo);
  }
  Target(const Target&) = delete;
  Target& operator=(const Target&) = delete;
};

// Integer GL rectangle (origin bottom-left) of a pixel rectangle (origin top-left).
void gl_rect(const Rect& r, int height, GLint out[4]) {
  const double x0 = std::floor(r.x), y0 = std::floor(r.y), x1 = std::ceil(r.right()), y1 = std::ceil(r.bottom());
  out[0] = static_cast<GLint>(x0);
  out[1] = static_cast<GLint>(height - y1);
  out[2] = static_cast<GLint>(std::max(0.0, x1 - x0));
  out[3] = static_cast<GLint>(std::max(0.0, y1 - y0));
}

void set_stencil(Stencil s) {
  if (s == Stencil::Off) {
    glDisable(GL_STENCIL_TEST);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    return;
  }
  glEnable(GL_STENCIL_TEST);
  if (s == Stencil::Mark) {
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    glDepthMask(GL_FALSE);
    glStencilFunc(GL_ALWAYS, 1, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
  } else {
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glStencilFunc(GL_EQUAL, s == Stencil::Inside ? 1 : 0, 0xFF);
    glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
  }
}

void draw(const Picture& pic, std::map<const AlphaTexture*, GLuint>& textures) {
  const int w = pic.width, h = pic.height;
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDisable(GL_CULL_FACE);
  glDisable(GL_LIGHTING);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_COLOR_ARRAY);
  glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glEnable(GL_TEXTURE_2D);
  glEnableClientState(GL_TEXTURE_COORD_ARRAY);
  AlphaTexture white;
  white.width = white.height = 1;
  white.alpha = {255};
  for (const Batch& b : pic.batches) {
    if (b.triangles.empty()) continue;
    GLint vp[4] = {0, 0, w, h};
    if (b.space == Space::Camera) gl_rect(pic.viewport, h, vp);
    glViewport(vp[0], vp[1], vp[2], vp[3]);
    glMatrixMode(GL_PROJECTION);
    if (b.space == Space::Pixels) {
      glLoadIdentity();
      glOrtho(0, w, h, 0, -1, 1);
      glMatrixMode(GL_MODELVIEW);
      glLoadIdentity();
    } else {
      glLoadMatrixf(pic.camera.projection.data());
      glMatrixMode(GL_MODELVIEW);
      glLoadMatrixf(pic.camera.view.data());
    }
    GLint sc[4] = {vp[0], vp[1], vp[2], vp[3]};
    if (b.clip) gl_rect(b.clip_rect, h, sc);
    glEnable(GL_SCISSOR_TEST);
    glScissor(sc[0], sc[1], sc[2], sc[3]);
    if (b.depth) {
      glEnable(GL_DEPTH_TEST);
      glDepthFunc(GL_LEQUAL);
      glDepthMask(GL_TRUE);
    } else {
      glDisable(GL_DEPTH_TEST);
      glDepthMask(GL_FALSE);
    }
    set_stencil(b.stencil);
    // Every batch samples a texture (untextured ones a 1x1 white one), so that all 2-D
    // drawing uses one pipeline state: llvmpipe compiles a shader per state.
    const AlphaTexture* tex = b.texture ? b.texture.get() : &white;
    {
      GLuint& name = textures[tex];
      if (!name) {
        glGenTextures(1, &name);
        glBindTexture(GL_TEXTURE_2D, name);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_ALPHA, tex->width, tex->height, 0, GL_ALPHA, GL_UNSIGNED_BYTE, tex->alpha.data());
      }
      glBindTexture(GL_TEXTURE_2D, name);
      glTexCoordPointer(2, GL_FLOAT, sizeof(Vertex), &b.triangles[0].u);
    }
    glVertexPointer(3, GL_FLOAT, sizeof(Vertex), &b.triangles[0].x);
    glColorPointer(4, GL_UNSIGNED_BYTE, sizeof(Vertex), &b.triangles[0].color);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(b.triangles.size() / 3 * 3));
  }
  set_stencil(Stencil::Off);
  glDisable(GL_TEXTURE_2D);
  glDisableClientState(GL_TEXTURE_COORD_ARRAY);
  glDisable(GL_SCISSOR_TEST);
}

}  // namespace

Image rasterize(const Picture& pic) {
  if (pic.width < 1 || pic.height < 1 || pic.width > kMaxRasterSide || pic.height > kMaxRasterSide)
    throw std::invalid_argument("picture size " + std::to_string(pic.width) + "x" + std::to_string(pic.height) +
                                " px is outside 1.." + std::to_string(kMaxRasterSide));
  const int w = pic.width, h = pic.height;
  std::lock_guard<std::mutex> lock(gl_mutex());
  Context& c = context();
  if (!OSMesaMakeCurrent(c.ctx, c.dummy.data(), GL_UNSIGNED_BYTE, 16, 16))
    throw std::runtime_error("OSMesa: cannot make the context current");
  // Whatever happens below, leave no context current on this thread. After a large
  // picture the context goes too (it is made again, in a few ms, for the next picture):
  // Mesa keeps the last framebuffers it drew into (128 MiB at 4096x4096, at 2048x2048 with
  // 4x multisampling) for as long as the context lives, whatever is deleted.
  struct Release {
    Context& c;
    bool drop = false;
    ~Release() {
      OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
      if (drop) {
        OSMesaDestroyContext(c.ctx);
        c.ctx = nullptr;
      }
    }
  } release{c};
  release.drop = static_cast<long>(w) * h > kKeepContextPixels;
  while (glGetError() != GL_NO_ERROR) {
  }
  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  const int samples = static_cast<long>(w) * h <= kMaxMultisamplePixels ? std::min(4, static_cast<int>(max_samples)) : 0;

  Image img;
  img.width = w;
  img.height = h;
  img.rgba.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
  std::map<const AlphaTexture*, GLuint> textures;
  {
    Target ms(w, h, samples, true);
    Target resolved(w, h, 0, false);
    glBindFramebuffer(GL_FRAMEBUFFER, ms.fbo);
    glViewport(0, 0, w, h);
    glDisable(GL_SCISSOR_TEST);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthMask(GL_TRUE);
    glStencilMask(0xFF);
    glClearColor(pic.background.r / 255.0f, pic.background.g / 255.0f, pic.background.b / 255.0f, 1.0f);
    glClearDepth(1.0);
    glClearStencil(0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    draw(pic, textures);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, ms.fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolved.fbo);
    glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, resolved.fbo);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    std::vector<std::uint8_t> bottom_up(img.rgba.size());
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
    const std::size_t row = static_cast<std::size_t>(w) * 4;
    for (int y = 0; y < h; ++y)
      std::copy_n(bottom_up.data() + static_cast<std::size_t>(h - 1 - y) * row, row, img.rgba.data() + static_cast<std::size_t>(y) * row);
    for (auto& t : textures) glDeleteTextures(1, &t.second);
  }
  const GLenum err = glGetError();
  if (err != GL_NO_ERROR) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "0x%04x", static_cast<unsigned>(err));
    throw std::runtime_error(std::string("GL error ") + buf + " while rendering");
  }
  for (std::size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;  // the pictures are opaque
  return img;
}

}  // namespace hexplan::render
