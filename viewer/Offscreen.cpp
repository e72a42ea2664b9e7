#include "Offscreen.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace quadcage::viewer {

namespace {

bool makeTarget(int width, int height, int samples, bool withDepth, GLuint* fbo, GLuint* colour, GLuint* depth) {
  glGenFramebuffers(1, fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, *fbo);
  glGenRenderbuffers(1, colour);
  glBindRenderbuffer(GL_RENDERBUFFER, *colour);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, *colour);
  if (withDepth) {
    glGenRenderbuffers(1, depth);
    glBindRenderbuffer(GL_RENDERBUFFER, *depth);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, *depth);
  }
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  const bool complete = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return complete && glGetError() == GL_NO_ERROR;
}

}  // namespace

Offscreen::Offscreen(int width, int height, int samples) : width_(width), height_(height) {
  GLint maxSize = 0, maxSamples = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxSize);
  glGetIntegerv(GL_MAX_SAMPLES, &maxSamples);
  if (width <= 0 || height <= 0 || width > maxSize || height > maxSize)
    throw std::runtime_error("image size " + std::to_string(width) + "x" + std::to_string(height) +
                             " is not supported by the GL driver (max " + std::to_string(maxSize) + ")");
  while (glGetError() != GL_NO_ERROR) {
  }
  samples = std::min(samples, static_cast<int>(maxSamples));
  if (samples < 0) samples = 0;
  bool ok = makeTarget(width, height, samples, true, &drawFbo_, &drawColour_, &drawDepth_);
  if (!ok && samples > 0) {
    release();
    ok = makeTarget(width, height, 0, true, &drawFbo_, &drawColour_, &drawDepth_);
  }
  GLuint unused = 0;
  ok = ok && makeTarget(width, height, 0, false, &readFbo_, &readColour_, &unused);
  if (!ok) {
    release();
    throw std::runtime_error("cannot create an off-screen framebuffer of " + std::to_string(width) + "x" +
                             std::to_string(height));
  }
}

Offscreen::~Offscreen() { release(); }

void Offscreen::release() {
  if (drawFbo_) glDeleteFramebuffers(1, &drawFbo_);
  if (readFbo_) glDeleteFramebuffers(1, &readFbo_);
  if (drawColour_) glDeleteRenderbuffers(1, &drawColour_);
  if (drawDepth_) glDeleteRenderbuffers(1, &drawDepth_);
  if (readColour_) glDeleteRenderbuffers(1, &readColour_);
  drawFbo_ = drawColour_ = drawDepth_ = readFbo_ = readColour_ = 0;
}

void Offscreen::bindForDrawing() const {
  glBindFramebuffer(GL_FRAMEBUFFER, drawFbo_);
  glViewport(0, 0, width_, height_);
}

void Offscreen::resolve() const {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, drawFbo_);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, readFbo_);
  glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, readFbo_);
}

}  // namespace quadcage::viewer
