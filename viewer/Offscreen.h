#pragma once
// An off-screen render target of any size (independent of the window, which may be
// hidden or smaller than the requested image): a multisampled colour + depth
// framebuffer that resolves into a single-sampled one for reading back.
#include "GL.h"

namespace quadcage::viewer {

class Offscreen {
 public:
  // Throws std::runtime_error when the size is unsupported or the framebuffer is
  // incomplete. Falls back to no multisampling when the driver refuses it.
  Offscreen(int width, int height, int samples = 4);
  ~Offscreen();
  Offscreen(const Offscreen&) = delete;
  Offscreen& operator=(const Offscreen&) = delete;

  void bindForDrawing() const;  // binds the (multisampled) framebuffer and sets the viewport
  void resolve() const;         // blits into the single-sampled one and binds it for reading

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void release();

  int width_, height_;
  GLuint drawFbo_ = 0, drawColour_ = 0, drawDepth_ = 0;
  GLuint readFbo_ = 0, readColour_ = 0;
};

}  // namespace quadcage::viewer
